//! The expression DAG against the network it was built from, on random networks.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use eqln_core::expr::random::random_model;
use eqln_core::expr::{model_dag, Node};
use eqln_core::model::Model;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random_point(rng: &mut ChaCha8Rng, n: usize) -> Vec<f64> {
    // Inside and well outside the training box [-0.5, 0.5] and time range [0, 1].
    (0..n).map(|_| rng.random_range(-2.5..2.5)).collect()
}

#[test]
fn simplified_dag_equals_the_network_on_500_random_networks() {
    let mut rng = ChaCha8Rng::seed_from_u64(2022);
    let mut worst = 0.0f64;
    for case in 0..500 {
        let model = random_model(&mut rng);
        let dag = model_dag(&model);
        let n = model.params.len();
        for _ in 0..20 {
            let x = random_point(&mut rng, n + 1);
            let want = model.predict(&x[..n], x[n]);
            let got = dag.root_values(&x);
            for (o, (a, b)) in want.iter().zip(&got).enumerate() {
                let err = (a - b).abs() / a.abs().max(1.0);
                worst = worst.max(err);
                assert!(
                    err <= 1e-12,
                    "case {case}, output {o} at {x:?}: network {a}, DAG {b} (relative {err:e})"
                );
            }
        }
    }
    eprintln!("worst relative deviation {worst:e}");
}

#[test]
fn simplified_dag_has_no_zero_terms_constant_arguments_or_unused_nodes() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for case in 0..200 {
        let model = random_model(&mut rng);
        let dag = model_dag(&model);
        let mut used = vec![false; dag.len()];
        for r in &dag.roots {
            used[r.0 as usize] = true;
        }
        for (i, node) in dag.nodes().iter().enumerate().rev() {
            assert!(used[i], "case {case}: node {i} ({node:?}) is unused");
            for c in node.children() {
                assert!(c.0 < i as u32, "case {case}: node {i} has a later child");
                used[c.0 as usize] = true;
            }
            match node {
                Node::Sum(terms, _) => {
                    assert!(
                        terms.iter().all(|t| t.1 .0 != 0.0),
                        "case {case}: zero term"
                    );
                    for (id, _) in terms {
                        assert!(
                            !matches!(dag.node(*id), Node::Const(_) | Node::Sum(..)),
                            "case {case}: sum of a constant or nested sum"
                        );
                    }
                }
                Node::Product(factors) => {
                    for (id, p) in factors {
                        assert!(*p != 0, "case {case}: zero power");
                        assert!(dag.constant(*id).is_none(), "case {case}: constant factor");
                    }
                }
                Node::Apply(_, c) => {
                    assert!(
                        dag.constant(*c).is_none(),
                        "case {case}: unit of a constant"
                    );
                }
                Node::Const(_) | Node::Input(_) => {}
            }
        }
    }
}

#[test]
fn fully_pruned_network_is_its_output_bias() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut model = random_model(&mut rng);
    let net = &mut model.networks[0].network;
    let last = *net.shapes().last().unwrap();
    let bias_range = last.bias_range();
    for (i, p) in net.params_mut().iter_mut().enumerate() {
        if !bias_range.contains(&i) {
            *p = 0.0;
        }
    }
    let dag = model_dag(&model);
    // Only the output constants remain (equal biases share one node).
    assert!(dag.len() <= model.outputs.len(), "{} nodes", dag.len());
    for (r, &b) in dag.roots.iter().zip(&net_bias(&model)) {
        assert_eq!(dag.constant(*r), Some(b));
    }
}

fn net_bias(model: &Model) -> Vec<f64> {
    let net = &model.networks[0].network;
    net.bias(net.architecture().hidden.len()).to_vec()
}

#[test]
fn expanded_readable_form_equals_the_network_within_1e_9() {
    use eqln_core::expr::poly::expand;
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    let mut checked = 0;
    for case in 0..500 {
        let model = random_model(&mut rng);
        let dag = model_dag(&model);
        let Ok(e) = expand(&dag) else { continue };
        checked += 1;
        let n = model.params.len();
        for _ in 0..20 {
            let x = random_point(&mut rng, n + 1);
            let want = model.predict(&x[..n], x[n]);
            for (o, (a, b)) in want.iter().zip(e.output_values(&x)).enumerate() {
                let err = (a - b).abs() / a.abs().max(1.0);
                assert!(
                    err <= 1e-9,
                    "case {case}, output {o} at {x:?}: network {a}, expansion {b} ({err:e})"
                );
            }
        }
    }
    // Expansion may refuse a rare huge network, but not many.
    assert!(checked >= 480, "only {checked} of 500 networks expanded");
}

#[test]
fn interval_bounds_enclose_dense_samples() {
    use eqln_core::domain::grid_points;
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for case in 0..200 {
        let model = random_model(&mut rng);
        let dag = model_dag(&model);
        let n = model.params.len();
        let mut region: Vec<[f64; 2]> = (0..=n)
            .map(|_| {
                let a: f64 = rng.random_range(-2.0..1.0);
                [a, a + rng.random_range(0.01..2.0)]
            })
            .collect();
        if case % 5 == 0 {
            region[n] = [0.0, 0.0]; // a degenerate interval
        }
        let per_dim = match n + 1 {
            1 => 2000,
            2 => 60,
            3 => 16,
            _ => 8,
        };
        let pieces = if case % 2 == 0 { 1 } else { 3 };
        let bounds = dag.bounds_subdivided(&region, pieces);
        for x in grid_points(&region, per_dim) {
            for (o, (v, b)) in dag.root_values(&x).iter().zip(&bounds).enumerate() {
                assert!(
                    b[0] <= *v && *v <= b[1],
                    "case {case}, output {o} at {x:?}: {v} outside [{}, {}]",
                    b[0],
                    b[1]
                );
            }
        }
    }
}

#[test]
fn interval_bounds_enclose_every_built_in_task_model() {
    use eqln_core::data::BuiltinTask;
    use eqln_core::domain::grid_points;
    use eqln_core::train::{train, TrainConfig};
    for task in BuiltinTask::ALL {
        let mut config = TrainConfig::tuned_for_task(task);
        config.schedule.epochs = 60;
        config.restarts = 1;
        let model = train(&task.task(), &config, &[], &|_| {}).unwrap().model;
        let dag = model_dag(&model);
        let mut region = model.domain.feature_box.clone();
        region.push(model.domain.time);
        let bounds = dag.bounds_subdivided(&region, 2);
        let per_dim = if region.len() <= 2 { 80 } else { 9 };
        for x in grid_points(&region, per_dim) {
            let n = model.params.len();
            for (o, (v, b)) in model.predict(&x[..n], x[n]).iter().zip(&bounds).enumerate() {
                assert!(
                    b[0] <= *v && *v <= b[1],
                    "{}: output {o} at {x:?}: {v} outside [{}, {}]",
                    task.name(),
                    b[0],
                    b[1]
                );
            }
        }
    }
}

/// `Dag::derivative` against fourth-order central differences of the DAG itself, for time and
/// for every task parameter, on random networks.
#[test]
fn symbolic_derivatives_match_finite_differences() {
    let mut rng = ChaCha8Rng::seed_from_u64(77);
    let h = 2e-3;
    for case in 0..200 {
        let model = random_model(&mut rng);
        let mut dag = model_dag(&model);
        let roots = dag.roots.clone();
        let inputs = dag.inputs;
        for input in 0..inputs {
            let d1 = dag.derivative(&roots, input);
            let d2 = dag.derivative(&d1, input);
            for _ in 0..5 {
                let x = random_point(&mut rng, inputs);
                let at = |dx: f64| {
                    let mut y = x.clone();
                    y[input] += dx;
                    dag.root_values(&y)
                };
                // Fourth-order central differences at steps h and h/2; their difference
                // estimates the truncation error, which is large where higher derivatives are.
                let fd = |h: f64, o: usize| {
                    let (m2, m1, y0, p1, p2) = (
                        at(-2.0 * h)[o],
                        at(-h)[o],
                        at(0.0)[o],
                        at(h)[o],
                        at(2.0 * h)[o],
                    );
                    (
                        (m2 - 8.0 * m1 + 8.0 * p1 - p2) / (12.0 * h),
                        (-m2 + 16.0 * m1 - 30.0 * y0 + 16.0 * p1 - p2) / (12.0 * h * h),
                        y0,
                    )
                };
                let all = dag.node_values(&x);
                for o in 0..roots.len() {
                    let (a1, a2, y0) = fd(h, o);
                    let (b1, b2, _) = fd(0.5 * h, o);
                    let (s1, s2) = (all[d1[o].0 as usize], all[d2[o].0 as usize]);
                    let scale = 1f64.max(y0.abs()).max(s1.abs()).max(s2.abs());
                    assert!(
                        (b1 - s1).abs() <= 1e-6 * scale + 2.0 * (a1 - b1).abs(),
                        "case {case}, input {input}, output {o}: d/dx {s1} vs {b1}"
                    );
                    assert!(
                        (b2 - s2).abs() <= 1e-5 * scale + 2.0 * (a2 - b2).abs(),
                        "case {case}, input {input}, output {o}: d²/dx² {s2} vs {b2}"
                    );
                }
            }
        }
    }
}
