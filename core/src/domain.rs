//! The ranges a model knows about: the feature box, the training box, time, and the workspace.

use rand::RngExt;

/// A closed interval `[lo, hi]`.
pub type Interval = [f64; 2];

/// Where a model's task parameters and time live (SPEC §2, `"domain"`).
#[derive(Clone, Debug, PartialEq)]
pub struct Domain {
    /// `[lo, hi]` per task parameter: the whole feature space.
    pub feature_box: Vec<Interval>,
    /// `[lo, hi]` per task parameter: where the demonstrations used for training lie.
    pub training_box: Vec<Interval>,
    /// Range of the network's time input.
    pub time: Interval,
}

/// Axis-aligned workspace bounds of the outputs (the paper's `[delta_min, delta_max]`).
#[derive(Clone, Debug, PartialEq)]
pub struct Workspace {
    /// Lower bound per output.
    pub min: Vec<f64>,
    /// Upper bound per output.
    pub max: Vec<f64>,
}

/// Whether `x` lies in `b`, allowing a relative slack of `1e-9` of each interval's width, so
/// that grid points computed with rounding still count as on the boundary.
pub fn in_box(b: &[Interval], x: &[f64]) -> bool {
    b.iter().zip(x).all(|(&[lo, hi], &v)| {
        let slack = 1e-9 * (hi - lo).abs().max(1e-300);
        v >= lo - slack && v <= hi + slack
    })
}

impl Domain {
    /// Whether a task-parameter vector lies in the training box.
    pub fn in_training_box(&self, gamma: &[f64]) -> bool {
        in_box(&self.training_box, gamma)
    }

    /// Whether the extrapolation region (feature box minus training box) has any volume.
    pub fn has_extrapolation_region(&self) -> bool {
        self.feature_box
            .iter()
            .zip(&self.training_box)
            .any(|(f, t)| f[0] < t[0] || f[1] > t[1])
    }

    /// Draws one network input `[gamma..., t]` with gamma uniform over the extrapolation region
    /// and t uniform over the time range (the paper's unlabeled penalty inputs, §3.3).
    ///
    /// Gamma is drawn uniformly in the feature box and redrawn while it falls inside the
    /// training box, at most 64 times; when the extrapolation region is empty (or very thin) the
    /// last draw is kept, so the penalty then covers the whole feature box.
    pub fn sample_extrapolation_input<R: rand::Rng>(&self, rng: &mut R, out: &mut [f64]) {
        let n = self.feature_box.len();
        let outside = self.has_extrapolation_region();
        for _ in 0..64 {
            for (o, &[lo, hi]) in out[..n].iter_mut().zip(&self.feature_box) {
                *o = lo + (hi - lo) * rng.random::<f64>();
            }
            if !outside || !strictly_inside(&self.training_box, &out[..n]) {
                break;
            }
        }
        let [lo, hi] = self.time;
        out[n] = lo + (hi - lo) * rng.random::<f64>();
    }
}

fn strictly_inside(b: &[Interval], x: &[f64]) -> bool {
    b.iter().zip(x).all(|(&[lo, hi], &v)| v > lo && v < hi)
}

/// Bounding box of a set of points (each of the same length); `None` for an empty set.
pub fn bounding_box<'a>(points: impl IntoIterator<Item = &'a [f64]>) -> Option<Vec<Interval>> {
    let mut bb: Option<Vec<Interval>> = None;
    for p in points {
        match &mut bb {
            None => bb = Some(p.iter().map(|&v| [v, v]).collect()),
            Some(b) => {
                for (iv, &v) in b.iter_mut().zip(p) {
                    iv[0] = iv[0].min(v);
                    iv[1] = iv[1].max(v);
                }
            }
        }
    }
    bb
}

/// A grid of `per_dim` evenly spaced points per dimension over `b` (boundaries included).
pub fn grid_points(b: &[Interval], per_dim: usize) -> Vec<Vec<f64>> {
    let per_dim = per_dim.max(2);
    let mut points = vec![Vec::new()];
    for &[lo, hi] in b {
        points = points
            .into_iter()
            .flat_map(|p| {
                (0..per_dim).map(move |i| {
                    let mut q = p.clone();
                    q.push(if i + 1 == per_dim {
                        hi
                    } else {
                        lo + (hi - lo) * i as f64 / (per_dim - 1) as f64
                    });
                    q
                })
            })
            .collect();
    }
    points
}
