//! Sibling seeds: after the brackets, every network is also started from the network picked
//! for each of the others.
//!
//! The outputs of one demonstration are often one law seen along different axes: Φ4's z is
//! `(γ + 0.15)·sin(π s/2)` and its y is `(γ + 0.15)·(1 − cos(π s/2))`, the same factor of γ
//! and the same frequency with another phase and an offset. Random starts reach such a
//! structure for one output and miss it, by a narrow basin, for the other, while the found
//! one is a few constants away from it. So each network gets one more finalist per other
//! network: that network's pick, with its output rows copied, its non-zero parameters and
//! every bias free (a pruned bias is where a phase or an offset has to grow back), polished by
//! Levenberg–Marquardt on this network's inner demonstrations and then finished like every
//! bracket finalist ([`super::bracket::finish`]). It competes on the same front by the same
//! validation score; nothing here knows the task.
//!
//! The seeds need every bracket's result, so they run where the shards are merged; the
//! shards carry the training demonstrations for that ([`super::ShardResult::demos`]).

use rayon::prelude::*;

use super::bracket::{finish, finite_by_network, Finalist};
use super::data::SearchData;
use super::polish::{nonzero_mask, polish, PolishConfig};
use super::SearchConfig;
use crate::model::FrontEntry;
use crate::network::Network;

/// `source`'s hidden layers with `outputs` output rows, row `j` a copy of source row
/// `j mod rows`.
fn seed_network(source: &Network, outputs: usize) -> Option<Network> {
    let mut arch = source.architecture().clone();
    let rows = arch.outputs;
    if rows == 0 || outputs == 0 {
        return None;
    }
    arch.outputs = outputs;
    let mut net = Network::zeros(arch);
    let (from, to) = (*source.shapes().last()?, *net.shapes().last()?);
    let hidden = from.weights;
    net.params_mut()[..hidden].copy_from_slice(&source.params()[..hidden]);
    for j in 0..outputs {
        let r = j % rows;
        let w = &source.params()[from.weights + r * from.cols..from.weights + (r + 1) * from.cols];
        let b = source.params()[from.bias + r];
        let p = net.params_mut();
        p[to.weights + j * to.cols..to.weights + (j + 1) * to.cols].copy_from_slice(w);
        p[to.bias + j] = b;
    }
    Some(net)
}

/// The parameters a seed may move: its non-zero ones and every bias.
fn seed_mask(net: &Network) -> Vec<bool> {
    let mut mask = nonzero_mask(net);
    for shape in net.shapes() {
        for i in shape.bias_range() {
            mask[i] = true;
        }
    }
    mask
}

/// Whether `net` computes anything beyond a constant (a seed from a constant is a constant).
fn has_hidden_terms(net: &Network) -> bool {
    net.shapes()
        .last()
        .is_some_and(|out| net.params()[out.weight_range()].iter().any(|&w| w != 0.0))
}

/// One network of the merged search: its data, outputs, round-off floor and pick.
pub(super) struct Sibling<'a> {
    /// The search's samples of the network.
    pub data: &'a SearchData,
    /// The model outputs it produces.
    pub outputs: &'a [usize],
    /// Output names, for the label of a seeded finalist.
    pub names: String,
    /// Its round-off floor.
    pub floor: f64,
    /// The front entry picked among its bracket finalists.
    pub picked: &'a FrontEntry,
    /// The picked network.
    pub network: Network,
}

/// The seeded finalists of every network, in network order; each network's are in the order
/// of the networks they were seeded from. `families` is the number of families in the space
/// (it keys the level check's random streams apart from every bracket's).
pub(super) fn seeded_finalists(
    siblings: &[Sibling<'_>],
    config: &SearchConfig,
    families: usize,
) -> Vec<Vec<FrontEntry>> {
    let pairs: Vec<(usize, usize)> = (0..siblings.len())
        .flat_map(|t| (0..siblings.len()).map(move |s| (t, s)))
        .filter(|&(t, s)| t != s && has_hidden_terms(&siblings[s].network))
        .collect();
    let iterations = config.polish_iterations.last().copied().unwrap_or(0);
    let entries: Vec<(usize, Option<FrontEntry>)> = pairs
        .par_iter()
        .map(|&(t, s)| {
            let (target, source) = (&siblings[t], &siblings[s]);
            let Some(seed) = seed_network(&source.network, target.outputs.len()) else {
                return (t, None);
            };
            let polished = polish(
                &seed,
                &seed_mask(&seed),
                &target.data.fit,
                &PolishConfig::with_iterations(iterations),
            );
            if !polished.mse.is_finite() {
                return (t, None);
            }
            let finalist = Finalist {
                outputs: target.outputs,
                floor: target.floor,
                restart: (families << 16) + s,
                family: format!("{}, seeded from {}", source.picked.family, source.names),
                l1: source.picked.l1,
                start: source.picked.start,
            };
            (
                t,
                Some(finish(&polished.network, target.data, config, &finalist)),
            )
        })
        .collect();
    finite_by_network(siblings.len(), entries)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::network::Architecture;
    use crate::units::UnitCounts;
    use crate::units::UnitKind;

    #[test]
    fn a_seed_copies_the_hidden_layers_and_cycles_the_output_rows() {
        let hidden = UnitCounts::of(&[UnitKind::Id, UnitKind::Sin]);
        let arch = Architecture {
            inputs: 2,
            hidden: vec![hidden],
            outputs: 2,
        };
        let params: Vec<f64> = (0..arch.parameter_count())
            .map(|i| i as f64 + 1.0)
            .collect();
        let source = Network::from_params(arch, params).unwrap();
        let seed = seed_network(&source, 3).unwrap();
        assert_eq!(seed.outputs(), 3);
        let x = [0.3, -0.7];
        let (a, b) = (source.forward(&x), seed.forward(&x));
        assert_eq!(b, vec![a[0], a[1], a[0]]);
        // Every bias may move, and so may every non-zero weight, but not a zero weight.
        let mut sparse = source.clone();
        sparse.params_mut()[0] = 0.0;
        let mask = seed_mask(&sparse);
        assert!(!mask[0]);
        assert!(sparse
            .shapes()
            .iter()
            .all(|s| s.bias_range().all(|i| mask[i])));
        // A network whose output ignores its hidden layer seeds nothing.
        let mut constant = source.clone();
        let out = *constant.shapes().last().unwrap();
        for i in out.weight_range() {
            constant.params_mut()[i] = 0.0;
        }
        assert!(!has_hidden_terms(&constant));
        assert!(has_hidden_terms(&source));
    }

    /// `z = (γ + 0.15)·sin(π s/2)` as a two-layer network: identity and sine units, then a
    /// product.
    fn z_law() -> Network {
        let arch = Architecture {
            inputs: 2,
            hidden: vec![
                UnitCounts::of(&[UnitKind::Id, UnitKind::Sin]),
                UnitCounts::of(&[UnitKind::Mul]),
            ],
            outputs: 1,
        };
        let half_pi = std::f64::consts::FRAC_PI_2;
        #[rustfmt::skip]
        let params = vec![
            // Layer 1: id(γ), sin(π s/2).
            1.0, 0.0, 0.0, half_pi, 0.0, 0.0,
            // Layer 2: (id + 0.15)·(sin + 0).
            1.0, 0.0, 0.0, 1.0, 0.15, 0.0,
            // Output.
            1.0, 0.0,
        ];
        Network::from_params(arch, params).unwrap()
    }

    #[test]
    fn a_sibling_seed_reaches_a_law_that_random_starts_rarely_find() {
        use crate::data::{Demonstration, Task};
        use crate::domain::Domain;
        let half_pi = std::f64::consts::FRAC_PI_2;
        let demos = (0..10)
            .map(|k| {
                let g = 0.06 + 0.03 * k as f64;
                let time: Vec<f64> = (0..60).map(|i| i as f64 / 59.0).collect();
                let values = time
                    .iter()
                    .flat_map(|s| {
                        let (z, y) = ((half_pi * s).sin(), 1.0 - (half_pi * s).cos());
                        [(g + 0.15) * z, (g + 0.15) * y]
                    })
                    .collect();
                Demonstration {
                    gamma: vec![g],
                    time,
                    values,
                }
            })
            .collect();
        let domain = Domain {
            feature_box: vec![[0.0, 0.6]],
            training_box: vec![[0.05, 0.35]],
            time: [0.0, 1.0],
        };
        let names = |v: &[&str]| v.iter().map(|s| s.to_string()).collect();
        let task = Task::new(
            "t",
            names(&["g"]),
            "s",
            names(&["z", "y"]),
            domain,
            None,
            demos,
        )
        .unwrap();
        let config = SearchConfig::standard();
        let split = SearchData::edge_split(&task);
        assert!(split.is_some());
        let data: Vec<SearchData> = (0..2)
            .map(|o| SearchData::new(&task, split.as_ref(), &[o], 10, 2000))
            .collect();
        let z = z_law();
        // y's own pick: a constant, which seeds nothing.
        let mut y = Network::zeros(z.architecture().clone());
        let out = *y.shapes().last().unwrap();
        y.params_mut()[out.bias] = 0.2;
        let entry = |o: usize, net: &Network| FrontEntry::scored(&[o], net, 0.0, "hand");
        let (ez, ey) = (entry(0, &z), entry(1, &y));
        let siblings = [
            Sibling {
                data: &data[0],
                outputs: &[0],
                names: "z".into(),
                floor: 0.0,
                picked: &ez,
                network: z.clone(),
            },
            Sibling {
                data: &data[1],
                outputs: &[1],
                names: "y".into(),
                floor: 0.0,
                picked: &ey,
                network: y,
            },
        ];
        let seeds = seeded_finalists(&siblings, &config, 1);
        assert!(seeds[0].is_empty(), "a constant seeded z");
        assert_eq!(seeds[1].len(), 1);
        let found = &seeds[1][0];
        assert_eq!(found.family, "hand, seeded from z");
        // The phase and the offset grew back from zero biases: y fits to round-off, and the
        // pruning keeps it sparse (the full network has 14 parameters).
        let edge = found.edge_mse.unwrap();
        assert!(edge < 1e-24, "edge MSE {edge:e}");
        assert!(found.training_mse < 1e-24, "{:e}", found.training_mse);
        assert!(
            found.complexity <= z.nonzero_count() + 4,
            "{}",
            found.complexity
        );
        // Without the free biases the seed stalls far from the law.
        let stuck = polish(
            &z,
            &nonzero_mask(&z),
            &data[1].fit,
            &PolishConfig::with_iterations(1500),
        );
        assert!(stuck.mse > 1e-6, "{:e}", stuck.mse);
    }
}
