//! The sample sets one network's search works with, cut from a task's training
//! demonstrations: what candidates are fitted to, the two validation sets, and everything
//! (for the refit of the finalists).

use super::edge::{edge_split, EdgeSplit};
use super::levels::{face_demos, Face};
use super::SearchConfig;
use crate::data::{Samples, Split, Task};

/// The samples of one network's outputs (`columns`) that the search uses.
#[derive(Clone, Debug)]
pub struct SearchData {
    /// Fitted by every candidate: the inner demonstrations without their held-out time steps.
    pub fit: Samples,
    /// The held-out time steps of the inner demonstrations (the second signal).
    pub steps: Samples,
    /// The edge demonstrations, every time step (empty without an edge split).
    pub edge: Samples,
    /// Every time step of every training demonstration: what the finalists are refitted to.
    pub all: Samples,
    /// The faces of the level check: the levels the edge cannot see, or without an edge the
    /// vertex folds (empty when neither applies).
    pub faces: Vec<Face>,
    /// Candidates whose output terms cancel by more than this ratio score ∞ (0: off;
    /// [`super::conditioning`]).
    pub cancellation_limit: f64,
}

/// Time steps `i` of a demonstration that `holdout_every = k` holds out: `i mod k = k / 2`.
fn held_out(i: usize, every: usize) -> bool {
    every > 0 && i % every == every / 2
}

/// Adds the time steps of the demonstrations `demos` for which `keep(i)` holds, taking every
/// `stride`-th of them.
fn collect(
    task: &Task,
    demos: &[usize],
    columns: &[usize],
    stride: usize,
    keep: impl Fn(usize) -> bool,
) -> Samples {
    let d = task.outputs.len();
    let mut s = Samples::empty(task.params.len() + 1, columns.len());
    for &k in demos {
        let demo = &task.demos[k];
        let mut taken = 0usize;
        for i in 0..demo.len() {
            if keep(i) {
                if taken % stride == 0 {
                    s.push(demo, i, d, columns);
                }
                taken += 1;
            }
        }
    }
    s
}

/// Smallest stride that leaves at most `cap` of `n` samples.
fn stride_for(n: usize, cap: usize) -> usize {
    n.div_ceil(cap.max(1)).max(1)
}

impl SearchData {
    /// The search's samples for `columns`, with the edge split of the task (if it has one).
    ///
    /// Each set keeps at most `max_samples` samples, taking every k-th time step of each
    /// demonstration, so that dense recordings cost no more than sparse ones.
    pub fn new(
        task: &Task,
        split: Option<&EdgeSplit>,
        columns: &[usize],
        holdout_every: usize,
        max_samples: usize,
    ) -> SearchData {
        let training: Vec<usize> = task.demos_in(Split::Training).map(|(i, _)| i).collect();
        let (inner, edge): (&[usize], &[usize]) = match split {
            Some(s) => (&s.inner, &s.edge),
            None => (&training, &[]),
        };
        let count = |demos: &[usize], keep: &dyn Fn(usize) -> bool| -> usize {
            demos
                .iter()
                .map(|&k| (0..task.demos[k].len()).filter(|&i| keep(i)).count())
                .sum()
        };
        let fitted = |i: usize| !held_out(i, holdout_every);
        let held = |i: usize| held_out(i, holdout_every);
        let every = |_: usize| true;
        let capped = |demos: &[usize], keep: &dyn Fn(usize) -> bool, cap: usize| {
            let stride = stride_for(count(demos, keep), cap);
            collect(task, demos, columns, stride, keep)
        };
        let sized =
            |demos: &[usize], keep: &dyn Fn(usize) -> bool| capped(demos, keep, max_samples);
        let faces = face_demos(task, split)
            .into_iter()
            .map(|(held, face)| {
                let rest: Vec<usize> = training
                    .iter()
                    .copied()
                    .filter(|k| !face.contains(k))
                    .collect();
                // A quarter of the cap: the check refits every face of every ranked candidate.
                let small = (max_samples / 4).max(10);
                Face {
                    held,
                    demos: face.len(),
                    rest: capped(&rest, &every, small),
                    face: capped(&face, &every, small),
                }
            })
            .collect();
        SearchData {
            fit: sized(inner, &fitted),
            steps: sized(inner, &held),
            edge: sized(edge, &every),
            all: sized(&training, &every),
            faces,
            cancellation_limit: 0.0,
        }
    }

    /// The edge split of `task`, if holding out its hull vertices leaves enough to fit.
    pub fn edge_split(task: &Task) -> Option<EdgeSplit> {
        edge_split(task)
    }
}

/// The search's samples of every network, with the edge split they come from.
pub(super) fn search_data(
    task: &Task,
    groups: &[Vec<usize>],
    config: &SearchConfig,
) -> (Option<EdgeSplit>, Vec<SearchData>) {
    let split = SearchData::edge_split(task);
    let data = groups
        .iter()
        .map(|cols| SearchData {
            cancellation_limit: config.cancellation_limit,
            ..SearchData::new(
                task,
                split.as_ref(),
                cols,
                config.holdout_every,
                config.max_samples,
            )
        })
        .collect();
    (split, data)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::BuiltinTask;

    #[test]
    fn sets_are_disjoint_cover_the_training_demos_and_respect_the_cap() {
        let task = BuiltinTask::Toy.task();
        let split = edge_split(&task);
        let d = SearchData::new(&task, split.as_ref(), &[0], 10, 100_000);
        // 8 inner demonstrations of 200 steps, every 10th held out; 2 edge demonstrations.
        assert_eq!(d.fit.len(), 8 * 180);
        assert_eq!(d.steps.len(), 8 * 20);
        assert_eq!(d.edge.len(), 2 * 200);
        assert_eq!(d.all.len(), 10 * 200);
        let capped = SearchData::new(&task, split.as_ref(), &[0], 10, 500);
        assert!(
            capped.fit.len() <= 500 && capped.fit.len() >= 400,
            "{}",
            capped.fit.len()
        );
        assert!(capped.all.len() <= 500);
        // No edge γ among the fitted samples.
        let [lo, hi] = task.domain.training_box[0];
        for x in d.fit.x.chunks(2) {
            assert!(x[0] > lo && x[0] < hi);
        }
    }
}
