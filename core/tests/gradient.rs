//! Analytical gradients of the full loss (data + L1 + penalty) against central differences.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use eqln_core::domain::Workspace;
use eqln_core::network::{Architecture, BatchWorkspace, Network};
use eqln_core::train::loss::{data_term, l1_term, penalty_term};
use eqln_core::units::UnitCounts;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

struct Problem {
    x: Vec<f64>,
    y: Vec<f64>,
    px: Vec<f64>,
    n: usize,
    pn: usize,
    ws: Workspace,
    l1: f64,
    penalty: f64,
}

/// Total loss and its gradient.
fn objective(net: &Network, p: &Problem, grad: &mut [f64]) -> f64 {
    let d = net.outputs();
    let mut ws = BatchWorkspace::new(net, p.n.max(p.pn));
    let mut g_out = vec![0.0; p.n.max(p.pn) * d];
    grad.fill(0.0);
    let pred = net.forward_batch(&p.x, p.n, &mut ws);
    let mut loss = data_term(pred, &p.y, p.n, &mut g_out[..p.n * d]);
    net.backward_batch(&p.x, p.n, &mut ws, &g_out[..p.n * d], grad);
    if p.penalty > 0.0 {
        let pred = net.forward_batch(&p.px, p.pn, &mut ws);
        loss += penalty_term(pred, &p.ws, p.penalty, &mut g_out[..p.pn * d]);
        net.backward_batch(&p.px, p.pn, &mut ws, &g_out[..p.pn * d], grad);
    }
    if p.l1 > 0.0 {
        loss += l1_term(net.params(), p.l1, grad);
    }
    loss
}

#[allow(clippy::needless_range_loop)] // i indexes the network parameters and the gradient alike
fn check(hidden: Vec<UnitCounts>, l1: f64, penalty: f64, seed: u64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (inputs, outputs, n, pn) = (3, 2, 7, 5);
    let arch = Architecture {
        inputs,
        hidden: hidden.clone(),
        outputs,
    };
    let mut net = Network::zeros(arch);
    for w in net.params_mut() {
        *w = rng.random_range(-1.0..1.0);
    }
    let mut sample =
        |len: usize| -> Vec<f64> { (0..len).map(|_| rng.random_range(-1.5..1.5)).collect() };
    let problem = Problem {
        x: sample(n * inputs),
        y: sample(n * outputs),
        px: sample(pn * inputs),
        n,
        pn,
        // Tight bounds so that many penalty outputs are outside and the term is active.
        ws: Workspace {
            min: vec![-0.1; outputs],
            max: vec![0.1; outputs],
        },
        l1,
        penalty,
    };
    let mut grad = vec![0.0; net.params().len()];
    objective(&net, &problem, &mut grad);
    let mut kinks = 0;
    let mut scratch = vec![0.0; grad.len()];
    // A fourth-order stencil with a moderate step: the random 3-layer objectives reach the
    // hundreds, so a tiny step drowns the difference in rounding.
    let h = 1e-4;
    for i in 0..grad.len() {
        let orig = net.params()[i];
        let mut at = |offset: f64| {
            net.params_mut()[i] = orig + offset;
            objective(&net, &problem, &mut scratch)
        };
        let (up, down, up2, down2) = (at(h), at(-h), at(2.0 * h), at(-2.0 * h));
        net.params_mut()[i] = orig;
        let fd = (8.0 * (up - down) - (up2 - down2)) / (12.0 * h);
        // The hinge and |p| terms have kinks: where the one-sided differences disagree, the
        // loss is not differentiable within ±h and a central difference is no derivative.
        // Smooth: central differences at h and 2h agree to O(h²); across a kink they do not.
        let (near, far) = ((up - down) / (2.0 * h), (up2 - down2) / (4.0 * h));
        if (near - far).abs() > 1e-3 * (near.abs() + far.abs()) + 1e-9 {
            kinks += 1;
            continue;
        }
        let rel = (grad[i] - fd).abs() / (grad[i].abs() + fd.abs()).max(1e-8);
        assert!(
            rel < 1e-6,
            "layers {hidden:?}, l1 {l1}, penalty {penalty}: parameter {i}: analytic {} vs \
             finite difference {fd} (relative error {rel:e})",
            grad[i]
        );
    }
    assert!(
        kinks * 50 <= grad.len(),
        "{kinks} of {} parameters sit at kinks: the test checks too little",
        grad.len()
    );
}

fn architectures() -> Vec<Vec<UnitCounts>> {
    let mixed = UnitCounts {
        id: 2,
        sin: 1,
        cos: 2,
        sigmoid: 1,
        mul: 2,
        sech: 1,
        tanh: 2,
        exp: 1,
        square: 1,
        div: 2,
        gauss: 1,
        recip: 0,
    };
    let sparse = UnitCounts {
        id: 0,
        sin: 0,
        cos: 1,
        sigmoid: 0,
        mul: 1,
        sech: 2,
        tanh: 0,
        exp: 0,
        square: 1,
        div: 1,
        gauss: 2,
        recip: 0,
    };
    let mlp = UnitCounts {
        tanh: 3,
        ..UnitCounts::default()
    };
    vec![
        vec![UnitCounts::uniform(1)],
        vec![mixed],
        vec![mixed, UnitCounts::uniform(1)],
        vec![UnitCounts::uniform(1), sparse, mixed],
        vec![mlp, mlp],
    ]
}

#[test]
fn gradient_of_data_term_matches_finite_differences() {
    for (k, hidden) in architectures().into_iter().enumerate() {
        check(hidden, 0.0, 0.0, k as u64);
    }
}

#[test]
fn gradient_with_l1_and_penalty_matches_finite_differences() {
    for (k, hidden) in architectures().into_iter().enumerate() {
        check(hidden.clone(), 0.03, 0.0, 10 + k as u64);
        check(hidden.clone(), 0.0, 0.5, 20 + k as u64);
        check(hidden, 0.03, 0.5, 30 + k as u64);
    }
}

#[test]
fn every_unit_type_alone_has_correct_gradients() {
    for kind in eqln_core::units::UnitKind::ALL {
        let mut c = UnitCounts::default();
        *c.get_mut(kind) = 2;
        check(vec![c, c], 0.0, 0.0, 40 + kind as u64);
    }
}
