//! Reference frames of a demonstration, as TP-GMM's users give them (paper §4): points of the
//! motion, each the origin of a frame whose axes are the world's.
//!
//! The paper gives the frames' positions only ("the position of the frames is provided also for
//! parameter values in the extrapolation domain"), so every frame here is a translation.

use super::task::Demonstration;

/// Which point of a demonstration a frame sits at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FramePoint {
    /// The first sample.
    Begin,
    /// The sample where output `index` is largest (the first such sample): the paper's
    /// "middle" frame, "the highest point" of an obstacle-avoiding motion.
    Highest(usize),
    /// The last sample.
    End,
}

impl FramePoint {
    /// The frame's origin in `demo` (one value per output), or `None` if `demo` has no samples
    /// or `Highest` names an output it does not have.
    pub fn origin(self, demo: &Demonstration, outputs: usize) -> Option<Vec<f64>> {
        if demo.is_empty() || outputs == 0 || demo.values.len() != demo.len() * outputs {
            return None;
        }
        let i = match self {
            FramePoint::Begin => 0,
            FramePoint::End => demo.len() - 1,
            FramePoint::Highest(o) if o < outputs => {
                let mut best = 0;
                for i in 1..demo.len() {
                    if demo.value(i, outputs)[o] > demo.value(best, outputs)[o] {
                        best = i;
                    }
                }
                best
            }
            FramePoint::Highest(_) => return None,
        };
        Some(demo.value(i, outputs).to_vec())
    }

    /// A short name for reports.
    pub fn name(self) -> &'static str {
        match self {
            FramePoint::Begin => "begin",
            FramePoint::Highest(_) => "highest point",
            FramePoint::End => "end",
        }
    }
}

/// The origins of `points` in `demo`, or `None` if any is undefined.
pub fn origins(
    points: &[FramePoint],
    demo: &Demonstration,
    outputs: usize,
) -> Option<Vec<Vec<f64>>> {
    points.iter().map(|p| p.origin(demo, outputs)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn origins_are_the_first_highest_and_last_samples() {
        let demo = Demonstration {
            gamma: vec![],
            time: vec![0.0, 0.5, 1.0],
            values: vec![0.0, 1.0, 2.0, 5.0, 3.0, 0.5],
        };
        let pts = [FramePoint::Begin, FramePoint::Highest(1), FramePoint::End];
        assert_eq!(
            origins(&pts, &demo, 2),
            Some(vec![vec![0.0, 1.0], vec![2.0, 5.0], vec![3.0, 0.5]])
        );
        assert_eq!(FramePoint::Highest(2).origin(&demo, 2), None);
        let empty = Demonstration {
            gamma: vec![],
            time: vec![],
            values: vec![],
        };
        assert_eq!(FramePoint::Begin.origin(&empty, 2), None);
    }
}
