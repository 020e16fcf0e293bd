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
