//! The training progress bar: one bar over all starts, hidden when stderr is not a terminal.

use std::sync::atomic::{AtomicUsize, Ordering};

use eqln_core::train::Progress;
use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};

/// A progress bar fed by the trainer's callback from several threads.
pub struct TrainingBar {
    bar: ProgressBar,
    done: Vec<AtomicUsize>,
    restarts: usize,
}

impl TrainingBar {
    /// A bar for `networks × restarts` starts of `epochs` each, drawn on stderr or, with
    /// `within`, below the bars of a [`MultiProgress`].
    pub fn new(
        networks: usize,
        restarts: usize,
        epochs: usize,
        quiet: bool,
        within: Option<&MultiProgress>,
    ) -> TrainingBar {
        let starts = networks * restarts;
        let target = if quiet {
            ProgressDrawTarget::hidden()
        } else {
            ProgressDrawTarget::stderr()
        };
        let bar = ProgressBar::with_draw_target(Some((starts * epochs) as u64), target);
        let bar = match within {
            Some(multi) if !quiet => multi.add(bar),
            _ => bar,
        };
        let style = ProgressStyle::with_template("{elapsed_precise} [{bar:16}] {msg} eta {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> ");
        bar.set_style(style);
        TrainingBar {
            bar,
            done: (0..starts).map(|_| AtomicUsize::new(0)).collect(),
            restarts,
        }
    }

    /// Records a progress report.
    pub fn update(&self, p: &Progress) {
        let slot = p.network * self.restarts + p.restart;
        if let Some(done) = self.done.get(slot) {
            let before = done.swap(p.epoch + 1, Ordering::Relaxed);
            self.bar.inc((p.epoch + 1).saturating_sub(before) as u64);
        }
        // Short enough for an 80-column terminal, or every redraw wraps onto a new line.
        self.bar.set_message(format!(
            "phase {} epoch {}/{} loss {:.2e}",
            p.phase,
            p.epoch + 1,
            p.epochs,
            p.loss
        ));
    }

    /// Removes the bar from the terminal.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

/// The bars of a structure search: candidates decided (with the best validation score so
/// far), and below it the epochs of the candidates' training. Hidden when stderr is not a
/// terminal or with `quiet`.
pub struct SearchBars {
    _multi: Option<MultiProgress>,
    search: ProgressBar,
    training: ProgressBar,
    done: std::sync::Mutex<std::collections::HashMap<(usize, usize), usize>>,
}

impl SearchBars {
    /// Bars for `candidates` candidates of `epochs` epochs each, drawn on stderr or below the
    /// bars of `within`.
    pub fn new(
        candidates: usize,
        epochs: usize,
        quiet: bool,
        within: Option<&MultiProgress>,
    ) -> SearchBars {
        let own = match within {
            Some(_) => None,
            None => Some(MultiProgress::with_draw_target(if quiet {
                ProgressDrawTarget::hidden()
            } else {
                ProgressDrawTarget::stderr()
            })),
        };
        let multi = within.or(own.as_ref());
        let add = |bar: ProgressBar| match multi {
            Some(m) if !quiet => m.add(bar),
            _ => {
                bar.set_draw_target(ProgressDrawTarget::hidden());
                bar
            }
        };
        let search = add(ProgressBar::new(candidates as u64));
        search.set_style(
            ProgressStyle::with_template(
                "{elapsed_precise} [{bar:16}] candidates {pos}/{len} {msg}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        let training = add(ProgressBar::new((candidates * epochs) as u64));
        training.set_style(
            ProgressStyle::with_template("         training [{bar:16}] {msg} eta {eta}")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
        );
        SearchBars {
            _multi: own,
            search,
            training,
            done: std::sync::Mutex::new(std::collections::HashMap::new()),
        }
    }

    /// Records the search's progress.
    pub fn search(&self, p: &eqln_core::search::SearchProgress) {
        self.search.set_length(p.total as u64);
        self.search.set_position(p.done as u64);
        if p.best.is_finite() {
            self.search
                .set_message(format!("best validation MSE {:.2e}", p.best));
        }
    }

    /// Records a candidate's training progress.
    pub fn training(&self, p: &Progress) {
        if let Ok(mut done) = self.done.lock() {
            let slot = done.entry((p.network, p.restart)).or_insert(0);
            let before = std::mem::replace(slot, p.epoch + 1);
            self.training
                .inc((p.epoch + 1).saturating_sub(before) as u64);
        }
        self.training.set_message(format!(
            "phase {} epoch {}/{}",
            p.phase,
            p.epoch + 1,
            p.epochs
        ));
    }

    /// Removes the bars from the terminal.
    pub fn finish(&self) {
        self.training.finish_and_clear();
        self.search.finish_and_clear();
    }
}
