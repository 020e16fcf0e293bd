//! Reciprocal finalists: where every output of a network keeps one sign on the inner
//! demonstrations, (Laurent) polynomials fitted by least squares to the reciprocal of the
//! outputs, and the network that computes `1/q` of such a polynomial `q`.
//!
//! A quotient of sums (`1/(1/γ₁ + γ₂/t)`, `γ/(2(1 + t))`, `8/(2 + γ² + t²)`) is no sparse
//! polynomial, but its reciprocal is one of one to three monomials, so the polynomial stage's
//! least squares finds it exactly. The denominator must keep one sign wherever the model is
//! used: a finalist is kept only if interval arithmetic over the feature box × time range
//! proves every value it computes finite ([`finite_over`]), the proof the exporter will ask of
//! it.

use super::laurent::laurent_network;
use super::polynomial::Polynomial;
use crate::data::Samples;
use crate::domain::Interval;
use crate::expr::interval::{pieces_for, BOUND_CELLS};
use crate::expr::{network_into, Dag, Id};
use crate::network::{Architecture, Network};
use crate::units::UnitCounts;

/// `s` with every output replaced by its reciprocal, if each output keeps one sign (and is
/// never 0) over `s`; `None` otherwise or without samples.
pub fn reciprocal_samples(s: &Samples) -> Option<Samples> {
    let m = s.outputs;
    if s.is_empty() || m == 0 {
        return None;
    }
    let one_signed = (0..m).all(|o| {
        let column = || s.y.iter().skip(o).step_by(m);
        column().all(|&v| v > 0.0) || column().all(|&v| v < 0.0)
    });
    let y: Vec<f64> = s.y.iter().map(|v| 1.0 / v).collect();
    (one_signed && y.iter().all(|v| v.is_finite())).then(|| Samples { y, ..s.clone() })
}

/// A network of `inputs` inputs that computes `1/q` for each output's (Laurent) polynomial `q`
/// of `poly`: the network of [`laurent_network`], whose output layer becomes a layer of
/// reciprocal units, then an output layer that passes each through. `None` without terms.
pub fn rational_network(inputs: usize, poly: &Polynomial) -> Option<Network> {
    let inner = laurent_network(inputs, poly)?;
    let outputs = poly.intercepts.len();
    let mut hidden = inner.architecture().hidden.clone();
    hidden.push(UnitCounts {
        recip: outputs,
        ..UnitCounts::default()
    });
    let mut net = Network::zeros(Architecture {
        inputs,
        hidden,
        outputs,
    });
    // Inner layer l is layer l here, its output layer the reciprocals' pre-activations.
    net.copy_layers_from(&inner, 0);
    let out = net.shapes()[net.shapes().len() - 1];
    let p = net.params_mut();
    for o in 0..outputs {
        p[out.weights + o * out.cols + o] = 1.0;
    }
    Some(net)
}

/// Whether interval arithmetic over `domain` (one interval per network input), on the grid of
/// sub-boxes the guaranteed bounds use, proves every value `net` computes finite: in
/// particular that no reciprocal's argument reaches 0.
pub fn finite_over(net: &Network, domain: &[Interval]) -> bool {
    let mut dag = Dag::new(domain.len());
    let inputs: Vec<Id> = (0..domain.len()).map(|i| dag.input(i)).collect();
    dag.roots = network_into(&mut dag, net, &inputs);
    let pieces = pieces_for(domain.len(), BOUND_CELLS);
    dag.compact().first_unbounded(domain, pieces).is_none()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_outputs_of_one_sign_are_inverted() {
        let mut s = Samples::empty(1, 2);
        s.x.extend([0.0, 1.0]);
        s.y.extend([2.0, -4.0, 0.5, -0.25]);
        let r = reciprocal_samples(&s).unwrap();
        assert_eq!(r.y, vec![0.5, -0.25, 2.0, -4.0]);
        assert_eq!(r.x, s.x);
        s.y[3] = 0.25;
        assert!(reciprocal_samples(&s).is_none());
        s.y[3] = 0.0;
        assert!(reciprocal_samples(&s).is_none());
        assert!(reciprocal_samples(&Samples::empty(1, 2)).is_none());
    }

    #[test]
    fn a_rational_network_computes_the_reciprocal_and_is_proved_finite_only_away_from_its_pole() {
        // 1/(1/γ + 0.5·γ·t): finite where γ > 0, t ≥ 0.
        let poly = Polynomial {
            terms: vec![vec![-1, 0], vec![1, 1]],
            coefficients: vec![vec![1.0, 0.5]],
            intercepts: vec![0.0],
        };
        let net = rational_network(2, &poly).unwrap();
        for (g, t) in [(0.5, 0.0), (1.5, 2.0), (3.0, 0.25)] {
            let want = 1.0 / (1.0 / g + 0.5 * g * t);
            let got = net.forward(&[g, t])[0];
            assert!((got - want).abs() < 1e-12, "{g}, {t}: {got} against {want}");
        }
        assert!(finite_over(&net, &[[0.5, 3.0], [0.0, 2.0]]));
        // With t < 0 allowed the denominator 1/γ + 0.5·γ·t crosses 0.
        assert!(!finite_over(&net, &[[0.5, 3.0], [-4.0, 2.0]]));
    }
}
