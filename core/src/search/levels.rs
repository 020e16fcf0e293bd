//! The level check: whether a candidate's dependence on a task parameter is pinned by the
//! data, or only at the parameter's training levels.
//!
//! On a grid of training γ (three levels of γ₃, say) every hull vertex shares its level of
//! each parameter with inner demonstrations, so the edge cannot tell `γ₃` from any function
//! that equals it at the three levels (`0.76 + 1.5·gauss(…γ₃…)` does, to round-off). Both fit
//! every training demonstration; only one is the law. What tells them apart is whether the
//! rest of the data pins the dependence down: fitted without the demonstrations at one outer
//! level, the law still predicts them, while a structure with as many free constants as
//! levels has a direction left free, along which it drifts.
//!
//! The check therefore holds out one *face* at a time (the demonstrations at the lowest, then
//! the highest level of a parameter), moves every free constant of the candidate by a seeded
//! random factor `1 ± PERTURBATION`, polishes it with Levenberg–Marquardt on the rest, and
//! scores it on the face. The law polishes back to the same function and scores at round-off;
//! a structure that is only pinned at the training levels stays where the perturbation put it.
//! The level score is the worst face's MSE.
//!
//! Faces are used only for the parameters the edge cannot see: at least three training
//! levels, and every edge demonstration's level also held by an inner demonstration. A line of
//! γ (the edge holds out its two ends), or scattered γ whose values are all distinct, has none,
//! and the check is off.
//!
//! Where there is no edge at all (every γ a vertex, as on a 2 × 2 × 2 cube), the same
//! machinery holds out the vertices one at a time ([`Held::Vertex`]), without the perturbation:
//! plain leave-one-out, the only extrapolation those demonstrations hold (docs/training.md).

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::edge::{vertex_folds, EdgeSplit};
use super::polish::{nonzero_mask, polish, PolishConfig};
use crate::data::{Samples, Split, Task};
use crate::network::Network;
use crate::train::mse_on;

/// Relative size of the random move of every free constant before the refit.
pub const PERTURBATION: f64 = 0.01;

/// Levels of one parameter closer than this fraction of its training range are one level.
const SAME_LEVEL: f64 = 1e-9;

/// What a face holds out.
#[derive(Clone, Debug, PartialEq)]
pub enum Held {
    /// The demonstrations at an outer level of a parameter the edge cannot see.
    Level {
        /// Which parameter.
        param: usize,
        /// Its level on this face (the lowest or the highest of its training levels).
        level: f64,
    },
    /// One hull vertex's demonstrations, where there is no edge split
    /// ([`vertex_folds`](super::edge::vertex_folds)).
    Vertex {
        /// Its task parameters.
        gamma: Vec<f64>,
    },
}

/// One face: the demonstrations held out (an outer level of a parameter, or one hull vertex),
/// and the rest.
#[derive(Clone, Debug)]
pub struct Face {
    /// What it holds out.
    pub held: Held,
    /// Demonstrations on the face.
    pub demos: usize,
    /// The other training demonstrations (what the perturbed candidate is refitted to).
    pub rest: Samples,
    /// The face's demonstrations (what it is scored on).
    pub face: Samples,
}

/// The faces' demonstration indices: for every parameter the edge cannot see, its lowest
/// level first (the level is the first face demonstration's value); without an edge split,
/// the vertex folds.
pub fn face_demos(task: &Task, split: Option<&EdgeSplit>) -> Vec<(Held, Vec<usize>)> {
    let Some(split) = split else {
        return vertex_folds(task)
            .into_iter()
            .map(|fold| {
                let gamma = task.demos[fold[0]].gamma.clone();
                (Held::Vertex { gamma }, fold)
            })
            .collect();
    };
    let training: Vec<usize> = task.demos_in(Split::Training).map(|(i, _)| i).collect();
    let mut out = Vec::new();
    for j in 0..task.params.len() {
        let values: Vec<f64> = training.iter().map(|&k| task.demos[k].gamma[j]).collect();
        let (lo, hi) = values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        let tol = SAME_LEVEL * (hi - lo).max(f64::MIN_POSITIVE);
        let same = |a: f64, b: f64| (a - b).abs() <= tol;
        let mut levels: Vec<f64> = Vec::new();
        for &v in &values {
            if !levels.iter().any(|&l| same(l, v)) {
                levels.push(v);
            }
        }
        if levels.len() < 3 {
            continue;
        }
        let shared = split.edge.iter().all(|&e| {
            let v = task.demos[e].gamma[j];
            split.inner.iter().any(|&i| same(task.demos[i].gamma[j], v))
        });
        if !shared {
            continue;
        }
        for end in [lo, hi] {
            let face: Vec<usize> = training
                .iter()
                .copied()
                .filter(|&k| same(task.demos[k].gamma[j], end))
                .collect();
            let level = task.demos[face[0]].gamma[j];
            out.push((Held::Level { param: j, level }, face));
        }
    }
    out
}

/// The level score of `net`: the worst face's MSE after a perturbed refit on the rest, or
/// `None` without faces. `seed` fixes the perturbation.
pub fn level_score(net: &Network, faces: &[Face], iterations: usize, seed: u64) -> Option<f64> {
    if faces.is_empty() {
        return None;
    }
    let mask = nonzero_mask(net);
    let config = PolishConfig::with_iterations(iterations);
    let mut worst = 0.0f64;
    for (f, face) in faces.iter().enumerate() {
        let mix = 0x9e37_79b9_7f4a_7c15u64.wrapping_mul(f as u64 + 1);
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ mix);
        let mut moved = net.clone();
        // A vertex fold is plain leave-one-out: its rest already moves the fit (the held-out
        // demonstrations' residuals are gone), and a perturbation would only cost the law its
        // round-off on noise-free data, where time steps and the floor already rank.
        if matches!(face.held, Held::Level { .. }) {
            for p in moved.params_mut().iter_mut().filter(|p| **p != 0.0) {
                *p *= 1.0 + PERTURBATION * rng.random_range(-1.0..1.0);
            }
        }
        let refit = polish(&moved, &mask, &face.rest, &config);
        let s = mse_on(&refit.network, &face.face);
        worst = worst.max(if s.is_finite() { s } else { f64::INFINITY });
    }
    Some(worst)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::BuiltinTask;
    use crate::network::Architecture;
    use crate::search::data::SearchData;
    use crate::search::edge::edge_split;
    use crate::units::UnitCounts;
    use crate::units::UnitKind;

    /// A one-unit network `w·unit(a·γ₃ + b) + c` on Φ3's four inputs.
    fn one_unit(counts: UnitCounts, [a, b, w, c]: [f64; 4]) -> Network {
        let arch = Architecture {
            inputs: 4,
            hidden: vec![counts],
            outputs: 1,
        };
        let mut net = Network::zeros(arch);
        let shapes = net.shapes().to_vec();
        let p = net.params_mut();
        p[shapes[0].weights + 2] = a;
        p[shapes[0].bias] = b;
        p[shapes[1].weights] = w;
        p[shapes[1].bias] = c;
        net
    }

    #[test]
    fn the_law_passes_and_a_fit_pinned_only_at_the_levels_does_not() {
        // Φ3's demonstrations with z replaced by γ₃, which its three training levels
        // (−0.15, −0.1, −0.05) pin only for a structure that is linear in γ₃.
        let mut task = BuiltinTask::Phi3.task();
        for demo in &mut task.demos {
            let g3 = demo.gamma[2];
            for row in demo.values.chunks_mut(3) {
                row[2] = g3;
            }
        }
        let split = edge_split(&task);
        let data = SearchData::new(&task, split.as_ref(), &[2], 10, 2000);
        // Only γ₃'s data vary, so only γ₃'s faces can tell; γ₁'s and γ₂'s are there too.
        assert_eq!(data.faces.len(), 6);
        let law = one_unit(UnitCounts::of(&[UnitKind::Id]), [2.0, 0.1, 0.5, -0.05]);
        // cos(10·γ₃ + π/2 + 1) equals an affine function of γ₃ at exactly those three levels.
        let c = -0.05 / 0.5f64.sin();
        let pinned = one_unit(
            UnitCounts::of(&[UnitKind::Cos]),
            [10.0, std::f64::consts::FRAC_PI_2 + 1.0, c, -0.1],
        );
        for net in [&law, &pinned] {
            assert!(mse_on(net, &data.all) < 1e-28, "both fit every level");
        }
        let law_score = level_score(&law, &data.faces, 100, 1).unwrap();
        let pinned_score = level_score(&pinned, &data.faces, 100, 1).unwrap();
        assert!(law_score < 1e-26, "the law: {law_score:e}");
        assert!(
            pinned_score > 1e-10,
            "pinned only at the levels: {pinned_score:e}"
        );
        assert!(level_score(&law, &[], 100, 1).is_none());
    }

    #[test]
    fn a_vertex_fold_is_leave_one_out() {
        // Φ3's eight corners (no edge split) with z replaced by γ₃.
        let mut task = crate::search::edge::tests::phi3_corners();
        for demo in &mut task.demos {
            let g3 = demo.gamma[2];
            for row in demo.values.chunks_mut(3) {
                row[2] = g3;
            }
        }
        let data = SearchData::new(&task, None, &[2], 10, 2000);
        assert_eq!(data.faces.len(), 8);
        assert!(data
            .faces
            .iter()
            .all(|f| matches!(f.held, Held::Vertex { .. }) && f.demos == 1));
        let law = one_unit(UnitCounts::of(&[UnitKind::Id]), [2.0, 0.1, 0.5, -0.05]);
        // Unperturbed: the law keeps its round-off (a 1 % move of its constants, as the level
        // faces make, would leave it near 1e-8 after the refit).
        let score = level_score(&law, &data.faces, 100, 1).unwrap();
        assert!(score < 1e-26, "the law: {score:e}");
        // With noise on every sample, a flexible fit of all eight corners leans on each
        // corner's noise; refitted without a corner, it predicts that corner worse than the
        // law does.
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for demo in &mut task.demos {
            for row in demo.values.chunks_mut(3) {
                row[2] += 0.01 * rng.random_range(-1.0..1.0);
            }
        }
        let data = SearchData::new(&task, None, &[2], 10, 2000);
        let fitted = |net: &Network| {
            polish(
                net,
                &nonzero_mask(net),
                &data.all,
                &PolishConfig::with_iterations(500),
            )
            .network
        };
        let law = fitted(&law);
        let counts = UnitCounts::of(&[UnitKind::Id, UnitKind::Sin, UnitKind::Mul]);
        let mut flexible = Network::zeros(crate::network::Architecture {
            inputs: 4,
            hidden: vec![counts, counts],
            outputs: 1,
        });
        for p in flexible.params_mut() {
            *p = rng.random_range(-1.0..1.0);
        }
        let flexible = fitted(&flexible);
        let (l, f) = (
            level_score(&law, &data.faces, 100, 1).unwrap(),
            level_score(&flexible, &data.faces, 100, 1).unwrap(),
        );
        // Both fit the eight corners alike (3.3e-5); held out in turn, 3.7e-5 against 4.3e-4.
        let (fit_law, fit_flexible) = (mse_on(&law, &data.all), mse_on(&flexible, &data.all));
        assert!(fit_flexible < 1.1 * fit_law, "{fit_law:e} {fit_flexible:e}");
        assert!(f > 4.0 * l, "law {l:e}, flexible {f:e}");
    }

    #[test]
    fn faces_only_where_the_edge_shares_its_levels() {
        // A line of γ: the edge holds out its two ends, which no inner demonstration shares.
        for t in [BuiltinTask::Toy, BuiltinTask::Phi1, BuiltinTask::Phi4] {
            let task = t.task();
            assert!(face_demos(&task, edge_split(&task).as_ref()).is_empty());
        }
        // Φ3's 3 × 3 × 3 cube: two faces of 9 demonstrations per parameter.
        let task = BuiltinTask::Phi3.task();
        let faces = face_demos(&task, edge_split(&task).as_ref());
        assert_eq!(faces.len(), 6);
        for (f, (held, demos)) in faces.iter().enumerate() {
            let &Held::Level { param: j, level } = held else {
                panic!("a level face: {held:?}");
            };
            assert_eq!(demos.len(), 9);
            assert_eq!(level, task.demos[demos[0]].gamma[j]);
            let [lo, hi] = task.domain.training_box[j];
            let want = if f % 2 == 1 { hi } else { lo };
            assert!((level - want).abs() < 1e-12, "{level} {want}");
        }
        // Φ2's 4 × 4 grid: faces of 4.
        let task = BuiltinTask::Phi2.task();
        let faces = face_demos(&task, edge_split(&task).as_ref());
        assert_eq!(faces.len(), 4);
        assert!(faces.iter().all(|(_, d)| d.len() == 4));
    }
}
