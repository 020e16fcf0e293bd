//! The paper's synthetic tasks (§3.5 toy example, §4 Φ1–Φ4; Tables 1 and 2), generated exactly.
//!
//! Every number in this file is the paper's unless a comment says otherwise. The training split
//! of each task is given by grid *indices*: the paper's rounded ranges (e.g. Φ3's
//! `0.15 ≤ γ1 ≤ 0.29` against a grid point at 0.295) would otherwise drop grid points the paper
//! counts as training. The training box written to a model is the box spanned by those points.

use std::f64::consts::PI;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::frames::FramePoint;
use super::task::{Demonstration, Task};
use crate::domain::{Domain, Workspace};
use crate::error::{Error, Result};
use crate::units::UnitCounts;

/// The built-in tasks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BuiltinTask {
    /// §3.5: the 1-D toy function of eq. 7.
    Toy,
    /// §4.1: variable obstacle height.
    Phi1,
    /// §4.2: variable height and goal.
    Phi2,
    /// §4.3: variable height, obstacle position and goal.
    Phi3,
    /// §4.4: opening boxes of different sizes.
    Phi4,
}

/// Network shape and schedule of a task, from the paper's Table 2.
#[derive(Clone, Debug, PartialEq)]
pub struct NetworkPreset {
    /// Hidden layers.
    pub hidden: Vec<UnitCounts>,
    /// Mini-batch size.
    pub batch_size: usize,
    /// Total epochs `E`.
    pub epochs: usize,
}

impl NetworkPreset {
    /// The paper preset's network and schedule for a user's own demonstrations: `layers`
    /// hidden layers (default 1) of `units` × {I, sin, cos, σ, ×, sech} each (default 2),
    /// batch 150, 20 000 epochs (Table 2's values for the paper's smaller real-robot tasks).
    pub fn for_demonstrations(layers: Option<usize>, units: Option<usize>) -> NetworkPreset {
        NetworkPreset {
            hidden: vec![UnitCounts::uniform(units.unwrap_or(2)); layers.unwrap_or(1)],
            batch_size: 150,
            epochs: 20_000,
        }
    }
}

/// Seed of the toy task's random time samples (ours: the paper does not give one).
pub const TOY_DATA_SEED: u64 = 0x7079_2022;

/// The paper's workspace bounds `delta_min`, `delta_max` (§3.3), in metres.
pub const PAPER_WORKSPACE_MIN: [f64; 3] = [-0.9, -0.9, -0.1];
/// See [`PAPER_WORKSPACE_MIN`].
pub const PAPER_WORKSPACE_MAX: [f64; 3] = [0.9, 0.9, 1.2];

/// Start point of Φ1–Φ3's path, `[x0, y0, z0]` in metres (§4, eq. 9).
const PATH_START: [f64; 3] = [0.57, -0.41, 0.0];
/// Rotation of Φ1–Φ3's path with respect to the world frame (§4): 100 degrees.
const PATH_THETA_DEG: f64 = 100.0;
/// Samples per demonstration for Φ1–Φ4 (§4) and per gamma for the toy task (§3.5).
const SAMPLES: usize = 200;

/// One task parameter's grid: `linspace(lo, hi, n)`, training on indices `first..=last`.
struct Axis {
    lo: f64,
    hi: f64,
    n: usize,
    first: usize,
    last: usize,
}

impl Axis {
    fn point(&self, i: usize) -> f64 {
        linspace_point(self.lo, self.hi, self.n, i)
    }
}

fn linspace_point(lo: f64, hi: f64, n: usize, i: usize) -> f64 {
    if i + 1 == n {
        hi
    } else {
        lo + (hi - lo) * i as f64 / (n - 1) as f64
    }
}

impl BuiltinTask {
    /// All built-in tasks, in paper order.
    pub const ALL: [BuiltinTask; 5] = [
        BuiltinTask::Toy,
        BuiltinTask::Phi1,
        BuiltinTask::Phi2,
        BuiltinTask::Phi3,
        BuiltinTask::Phi4,
    ];

    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            BuiltinTask::Toy => "toy",
            BuiltinTask::Phi1 => "phi1",
            BuiltinTask::Phi2 => "phi2",
            BuiltinTask::Phi3 => "phi3",
            BuiltinTask::Phi4 => "phi4",
        }
    }

    /// Looks a task up by its command-line name.
    pub fn from_name(name: &str) -> Result<BuiltinTask> {
        BuiltinTask::ALL
            .into_iter()
            .find(|t| t.name() == name)
            .ok_or_else(|| Error::Unknown {
                what: "task",
                name: name.to_string(),
                known: BuiltinTask::ALL.map(BuiltinTask::name).join(", "),
            })
    }

    /// Network and schedule from the paper's Table 2. The toy task's epochs are not given in the
    /// paper (§3.5 gives only the layer and batch size); we use the 20 000 that §4 calls enough
    /// for its other tasks (at 10 000 the best-fitting starts extrapolate worse:
    /// docs/training.md).
    pub fn network_preset(self) -> NetworkPreset {
        let (layers, k, batch_size, epochs) = match self {
            BuiltinTask::Toy => (1, 1, 150, 20_000),
            BuiltinTask::Phi1 | BuiltinTask::Phi2 | BuiltinTask::Phi3 => (3, 1, 150, 20_000),
            BuiltinTask::Phi4 => (1, 2, 50, 5_000),
        };
        NetworkPreset {
            hidden: vec![UnitCounts::uniform(k); layers],
            batch_size,
            epochs,
        }
    }

    /// The range of the network's time input: the toy task's t ∈ [0, 10] (§3.5), the path
    /// parameter s ∈ [0, 1] of Φ1–Φ4.
    fn time_range(self) -> [f64; 2] {
        match self {
            BuiltinTask::Toy => [0.0, 10.0],
            _ => [0.0, 1.0],
        }
    }

    fn axes(self) -> Vec<Axis> {
        let axis = |lo, hi, n, first, last| Axis {
            lo,
            hi,
            n,
            first,
            last,
        };
        match self {
            // g = linspace(0, 3, 20); training 0.789 ≤ g ≤ 2.210 are indices 5..=14.
            BuiltinTask::Toy => vec![axis(0.0, 3.0, 20, 5, 14)],
            // Table 1: 0.085 ≤ g1 ≤ 0.4 (10), training 0.155 ≤ g1 ≤ 0.33 (6).
            BuiltinTask::Phi1 => vec![axis(0.085, 0.4, 10, 2, 7)],
            // Table 1: 6 × 6 grid, training 0.12 ≤ g1 ≤ 0.225, -0.54 ≤ g2 ≤ -0.36 (16).
            BuiltinTask::Phi2 => vec![axis(0.085, 0.26, 6, 1, 4), axis(-0.6, -0.3, 6, 1, 4)],
            // Table 1: 5 × 5 × 5 grid, training the inner 3 × 3 × 3 cube (27).
            BuiltinTask::Phi3 => vec![
                axis(0.085, 0.365, 5, 1, 3),
                axis(-0.6, -0.35, 5, 1, 3),
                axis(-0.2, 0.0, 5, 1, 3),
            ],
            // Table 1: 0.06 ≤ g ≤ 0.6 (10), training 0.24 ≤ g ≤ 0.48 (5).
            BuiltinTask::Phi4 => vec![axis(0.06, 0.6, 10, 3, 7)],
        }
    }

    /// The reference frames the paper gives TP-GMM: for Φ1–Φ3 three, at the beginning, the
    /// middle (the highest point, the largest z) and the end of the motion (§4, §4.1, §4.3);
    /// for Φ4 two, at the beginning and the end (§4.4). The toy
    /// function has no positions to put a frame at, so `None`: TP-GMM is not run on it.
    pub fn tp_gmm_frames(self) -> Option<Vec<FramePoint>> {
        match self {
            BuiltinTask::Toy => None,
            BuiltinTask::Phi1 | BuiltinTask::Phi2 | BuiltinTask::Phi3 => Some(vec![
                FramePoint::Begin,
                FramePoint::Highest(2),
                FramePoint::End,
            ]),
            BuiltinTask::Phi4 => Some(vec![FramePoint::Begin, FramePoint::End]),
        }
    }

    /// Generates the task's demonstrations, domain and split.
    pub fn task(self) -> Task {
        let axes = self.axes();
        let domain = Domain {
            feature_box: axes.iter().map(|a| [a.lo, a.hi]).collect(),
            training_box: axes
                .iter()
                .map(|a| [a.point(a.first), a.point(a.last)])
                .collect(),
            time: self.time_range(),
        };
        let mut rng = ChaCha8Rng::seed_from_u64(TOY_DATA_SEED);
        let demos = grid(&axes)
            .into_iter()
            .map(|gamma| self.demonstration(gamma, &mut rng))
            .collect();
        let (params, time, outputs, workspace) = match self {
            BuiltinTask::Toy => (vec!["g".to_string()], "t", vec!["f".to_string()], None),
            _ => (
                (1..=axes.len()).map(|i| format!("g{i}")).collect(),
                "s",
                ["x", "y", "z"].map(String::from).to_vec(),
                Some(Workspace {
                    min: PAPER_WORKSPACE_MIN.to_vec(),
                    max: PAPER_WORKSPACE_MAX.to_vec(),
                }),
            ),
        };
        let task = Task::new(self.name(), params, time, outputs, domain, workspace, demos);
        // The built-in definitions are fixed and consistent; a failure here is a bug in this file.
        match task {
            Ok(task) => task,
            Err(e) => unreachable!("built-in task {} is inconsistent: {e}", self.name()),
        }
    }

    /// Demonstrations further out than the paper's split (ours, not the paper's): on every axis
    /// the levels `lo − m·w`, `lo − m·w/2`, the middle, `hi + m·w/2` and `hi + m·w`, where
    /// `[lo, hi]` is the task's feature box, `w` its width and `m` = `margin`; every point of
    /// that grid with at least one coordinate outside the box, each with 200 evenly spaced
    /// time samples of the ground truth. The built-in equations stay physical out to
    /// `margin = 0.25` (positive bump heights, path lengths and lid radii).
    pub fn beyond(self, margin: f64) -> Vec<Demonstration> {
        let axes = self.axes();
        let levels: Vec<Vec<f64>> = axes
            .iter()
            .map(|a| {
                let w = a.hi - a.lo;
                vec![
                    a.lo - margin * w,
                    a.lo - 0.5 * margin * w,
                    0.5 * (a.lo + a.hi),
                    a.hi + 0.5 * margin * w,
                    a.hi + margin * w,
                ]
            })
            .collect();
        let [t0, t1] = self.time_range();
        grid_of(&levels)
            .into_iter()
            .filter(|g| g.iter().zip(&axes).any(|(v, a)| *v < a.lo || *v > a.hi))
            .map(|gamma| {
                let time = (0..SAMPLES)
                    .map(|i| linspace_point(t0, t1, SAMPLES, i))
                    .collect();
                self.demonstration_at(gamma, time)
            })
            .collect()
    }

    /// The `far` set (ours): [`BuiltinTask::beyond`] at 100 % of the range's width outside
    /// the feature box, keeping the demonstrations whose ground truth stays inside the
    /// workspace (every one for the toy task, which has no workspace). Used only to measure
    /// extrapolation, never by training or selection.
    pub fn far(self) -> Vec<Demonstration> {
        let task = self.task();
        self.beyond(1.0)
            .into_iter()
            .filter(|demo| match &task.workspace {
                None => true,
                Some(ws) => demo.values.chunks(ws.min.len()).all(|v| {
                    v.iter()
                        .zip(&ws.min)
                        .zip(&ws.max)
                        .all(|((y, lo), hi)| y >= lo && y <= hi)
                }),
            })
            .collect()
    }

    fn demonstration(self, gamma: Vec<f64>, rng: &mut ChaCha8Rng) -> Demonstration {
        let mut time: Vec<f64> = match self {
            // §3.5: t ~ U(0, 10), 200 samples per gamma; sorted so the CSV reads as a trajectory.
            BuiltinTask::Toy => (0..SAMPLES).map(|_| 10.0 * rng.random::<f64>()).collect(),
            _ => (0..SAMPLES)
                .map(|i| linspace_point(0.0, 1.0, SAMPLES, i))
                .collect(),
        };
        time.sort_by(f64::total_cmp);
        self.demonstration_at(gamma, time)
    }

    /// The ground truth at `gamma` sampled at `time`.
    fn demonstration_at(self, gamma: Vec<f64>, time: Vec<f64>) -> Demonstration {
        let values = time
            .iter()
            .flat_map(|&s| self.ground_truth(&gamma, s))
            .collect();
        Demonstration {
            gamma,
            time,
            values,
        }
    }

    /// The task's ground truth at task parameters `gamma` and network time `s`.
    pub fn ground_truth(self, gamma: &[f64], s: f64) -> Vec<f64> {
        match self {
            BuiltinTask::Toy => vec![toy(s, gamma[0])],
            BuiltinTask::Phi1 => path(s, gamma[0], 0.5, 0.21),
            // Φ2: the path parameter runs over 0 ≤ t ≤ 0.5 - g2 (Table 1); network time is s.
            BuiltinTask::Phi2 => path(s * (0.5 - gamma[1]), gamma[0], 0.5, 0.12),
            // Φ3: as Φ2 with the obstacle's position mu = 0.5 + g3.
            BuiltinTask::Phi3 => path(s * (0.5 - gamma[1]), gamma[0], 0.5 + gamma[2], 0.12),
            BuiltinTask::Phi4 => {
                // tau = 200 s over linspace(0, 200, 200); the lid turns through tau*pi/400.
                let angle = 200.0 * s * PI / 400.0;
                let r = 0.15 + gamma[0];
                vec![0.0, r * (1.0 - angle.cos()), r * angle.sin()]
            }
        }
    }
}

/// The toy function of the paper's §3.5 (eq. 7), printed like a learned one.
pub const TOY_GROUND_TRUTH: &str = "f = −0.112·γ·t − 0.064·γ² − 0.024·t² + 0.256·γ + 0.064·t \
                            − 0.5·cos(1.2·t − 0.15·γ − 1.8) − 0.2·sin(−1.4·γ − 0.8) \
                            + 1.3·σ(1.4·t + 0.5·γ)";

/// The toy function of §3.5, eq. 7.
pub fn toy(t: f64, g: f64) -> f64 {
    -0.024 * t * t - 0.064 * g * g + 0.064 * t - 0.112 * g * t + 0.256 * g
        - 0.5 * (1.2 * t - 0.15 * g - 1.8).cos()
        - 0.2 * (-1.4 * g - 0.8).sin()
        + 1.3 * crate::units::sigmoid(1.4 * t + 0.5 * g)
}

/// Φ1–Φ3's path (eq. 9): a straight line at angle theta with a Gaussian bump of height `g1`.
fn path(t: f64, g1: f64, mu: f64, sigma: f64) -> Vec<f64> {
    let theta = PATH_THETA_DEG.to_radians();
    let bump = g1 / (2.0 * PI * sigma * sigma).sqrt()
        * (-(t - mu) * (t - mu) / (2.0 * sigma * sigma)).exp();
    vec![
        PATH_START[0] + t * theta.cos(),
        PATH_START[1] + t * theta.sin(),
        PATH_START[2] + bump,
    ]
}

/// Full factorial grid, first parameter slowest.
fn grid(axes: &[Axis]) -> Vec<Vec<f64>> {
    let levels: Vec<Vec<f64>> = axes
        .iter()
        .map(|a| (0..a.n).map(|i| a.point(i)).collect())
        .collect();
    grid_of(&levels)
}

/// Full factorial grid of per-axis levels, first axis slowest.
fn grid_of(levels: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let mut points = vec![Vec::new()];
    for l in levels {
        points = points
            .into_iter()
            .flat_map(|p: Vec<f64>| {
                l.iter().map(move |&v| {
                    let mut q = p.clone();
                    q.push(v);
                    q
                })
            })
            .collect();
    }
    points
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::Split;

    #[test]
    fn beyond_lies_outside_the_feature_box() {
        for kind in BuiltinTask::ALL {
            let task = kind.task();
            let far = kind.beyond(0.25);
            let p = task.params.len();
            assert_eq!(far.len(), 5usize.pow(p as u32) - 1, "{}", kind.name());
            for d in &far {
                assert!(d
                    .gamma
                    .iter()
                    .zip(&task.domain.feature_box)
                    .any(|(g, b)| *g < b[0] || *g > b[1]));
                assert!(d.values.iter().all(|v| v.is_finite()));
                assert_eq!(d.values.len(), d.time.len() * task.outputs.len());
            }
        }
    }

    #[test]
    fn counts_match_table_1() {
        let expect = [
            (BuiltinTask::Toy, 20, 10),
            (BuiltinTask::Phi1, 10, 6),
            (BuiltinTask::Phi2, 36, 16),
            (BuiltinTask::Phi3, 125, 27),
            (BuiltinTask::Phi4, 10, 5),
        ];
        for (kind, total, training) in expect {
            let task = kind.task();
            assert_eq!(task.demos.len(), total, "{}", kind.name());
            assert_eq!(task.count(Split::Training), training, "{}", kind.name());
            for demo in &task.demos {
                assert_eq!(demo.len(), 200);
                assert_eq!(demo.values.len(), 200 * task.outputs.len());
            }
        }
    }

    #[test]
    fn hand_computed_values() {
        // Toy at t = 0, g = 0: -0.5 cos(-1.8) - 0.2 sin(-0.8) + 1.3 * 0.5.
        let v = toy(0.0, 0.0);
        let expect = -0.5 * (-1.8f64).cos() - 0.2 * (-0.8f64).sin() + 0.65;
        assert!((v - expect).abs() < 1e-15);
        // Φ1 at the bump's centre: z = g1 / (sqrt(2 pi) 0.21).
        let p = BuiltinTask::Phi1.ground_truth(&[0.4], 0.5);
        assert!((p[2] - 0.4 / ((2.0 * PI).sqrt() * 0.21)).abs() < 1e-12);
        assert!((p[0] - (0.57 + 0.5 * 100f64.to_radians().cos())).abs() < 1e-15);
        // Φ4 at s = 1: quarter turn, y = z = 0.15 + g.
        let q = BuiltinTask::Phi4.ground_truth(&[0.6], 1.0);
        assert!((q[1] - 0.75).abs() < 1e-12 && (q[2] - 0.75).abs() < 1e-12);
        // Φ3's ground truth peaks just above dmax_z = 1.2 at g1 = 0.365 (SPEC §4 note).
        let peak = BuiltinTask::Phi3
            .task()
            .demos
            .iter()
            .flat_map(|d| d.values.chunks(3).map(|v| v[2]).collect::<Vec<_>>())
            .fold(f64::MIN, f64::max);
        assert!((peak - 1.2135).abs() < 1e-3, "phi3 peak {peak}");
    }

    #[test]
    fn training_boxes_are_inner_grid_points() {
        let phi3 = BuiltinTask::Phi3.task();
        assert_eq!(phi3.domain.training_box[0], [0.155, 0.295]);
        assert!((phi3.domain.training_box[1][0] - -0.5375).abs() < 1e-15);
        let toy = BuiltinTask::Toy.task();
        let [lo, hi] = toy.domain.training_box[0];
        assert!((lo - 15.0 / 19.0).abs() < 1e-15 && (hi - 42.0 / 19.0).abs() < 1e-15);
        // The toy's times are seeded: the same on every call.
        assert_eq!(toy.demos[0].time, BuiltinTask::Toy.task().demos[0].time);
    }
}
