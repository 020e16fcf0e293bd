//! The readable form on hand-built expressions (each rewrite, by the text it prints) and on
//! random models (its value equals the DAG's; the proven bound holds and is tight).

use eqln_core::domain::{grid_points, Interval};
use eqln_core::expr::random::random_model;
use eqln_core::expr::{model_dag, Dag, Func, Id};
use rand::SeedableRng;

use super::*;

/// A DAG over `(g1, s)` with one root per output that `build` returns.
fn dag_of(build: impl FnOnce(&mut Dag, Id, Id) -> Vec<Id>) -> Dag {
    let mut d = Dag::new(2);
    let (g, s) = (d.input(0), d.input(1));
    d.roots = build(&mut d, g, s);
    d
}

fn names(outputs: &[&str]) -> Names {
    Names {
        inputs: vec!["g1".into(), "s".into()],
        outputs: outputs.iter().map(|s| s.to_string()).collect(),
    }
}

const REGION: [Interval; 2] = [[0.06, 0.6], [0.0, 1.0]];

fn text(d: &Dag, digits: Option<usize>, outputs: &[&str]) -> String {
    print_readable(
        &shown(d, &REGION, digits, true).form,
        &names(outputs),
        Format::Text,
    )
}

/// The largest `|form − dag|` over a grid that reaches outside `REGION`.
fn worst_difference(form: &Readable, d: &Dag) -> f64 {
    let wide = [[-1.0, 1.5], [-0.5, 1.5]];
    grid_points(&wide, 40)
        .iter()
        .flat_map(|x| {
            let want = d.root_values(x);
            let got = form.output_values(x);
            want.into_iter()
                .zip(got)
                .map(|(a, b)| (a - b).abs() / a.abs().max(1.0))
                .collect::<Vec<_>>()
        })
        .fold(0.0, f64::max)
}

#[test]
fn a_product_of_sums_keeps_its_factors_and_a_quarter_turn_turns_sin_into_cos() {
    // −1·(−2·γ₁ − 0.3)·(0.5 − 0.5·sin(π/2 − π/2·s)), as a pruned network computes it.
    let d = dag_of(|d, g, s| {
        let arg = d.sum(
            &[(s, -std::f64::consts::FRAC_PI_2)],
            std::f64::consts::FRAC_PI_2,
        );
        let sin = d.apply(Func::Sin, arg);
        let a = d.sum(&[(g, -2.0)], -0.3);
        let b = d.sum(&[(sin, -0.5)], 0.5);
        let p = d.product(&[(a, 1), (b, 1)]);
        vec![d.sum(&[(p, -1.0)], 0.0)]
    });
    assert_eq!(text(&d, None, &["y"]), "y = (γ₁ + 0.15)·(1 − cos(π·s/2))\n");
    let form = readable(&d);
    assert!(worst_difference(&form, &d) <= 1e-14);
}

#[test]
fn a_squared_sum_in_an_exponential_is_a_gaussian_and_its_normalisation_is_recognised() {
    // 1.9·γ₁·exp(−(1.6836 − 3.3672·s)²): centre 0.5, width 0.21.
    let k = 1.0 / (2.0 * 0.21f64 * 0.21);
    let a = k.sqrt();
    let gaussian = |d: &mut Dag, factor: Id, s: Id, amplitude: f64| {
        let inner = d.sum(&[(s, -a)], 0.5 * a);
        let sq = d.product(&[(inner, 2)]);
        let arg = d.sum(&[(sq, -1.0)], 0.0);
        let e = d.apply(Func::Exp, arg);
        let p = d.product(&[(factor, 1), (e, 1)]);
        d.sum(&[(p, amplitude)], 0.0)
    };
    let density = 1.0 / (0.21 * (2.0 * std::f64::consts::PI).sqrt());
    let d = dag_of(|d, g, s| vec![gaussian(d, g, s, 1.9), gaussian(d, s, s, 2.0 * density)]);
    assert_eq!(
        text(&d, None, &["z", "w"]),
        "z = 1.9·γ₁·exp(−(s − 0.5)²/(2·0.21²))\n\
         w = 2·s·exp(−(s − 0.5)²/(2·0.21²))/(0.21·√(2π))\n"
    );
    // Without snapping, the same shape with the numbers as computed.
    let plain = print_readable(&readable(&d), &names(&["z", "w"]), Format::Text);
    assert!(plain.starts_with("z = 1.9·γ₁·exp(−(s − 0.5"), "{plain}");
    assert!(worst_difference(&readable(&d), &d) <= 1e-13);
}

#[test]
fn phases_reduce_to_the_form_with_a_recognisable_constant() {
    // 0.5·sin(−0.15·g + 1.2·s − 3.3708) = −0.5·cos(0.15·g − 1.2·s + 1.8), and
    // 0.2·cos(1.4·g − (π/2 − 0.8)) = 0.2·sin(1.4·g + 0.8).
    let d = dag_of(|d, g, s| {
        let a1 = d.sum(
            &[(g, -0.15), (s, 1.2)],
            -(std::f64::consts::FRAC_PI_2 + 1.8),
        );
        let a2 = d.sum(&[(g, 1.4)], -(std::f64::consts::FRAC_PI_2 - 0.8));
        let (sin, cos) = (d.apply(Func::Sin, a1), d.apply(Func::Cos, a2));
        vec![d.sum(&[(sin, 0.5), (cos, 0.2)], 0.0)]
    });
    assert_eq!(
        text(&d, None, &["f"]),
        "f = 0.2·sin(1.4·γ₁ + 0.8) − 0.5·cos(0.15·γ₁ − 1.2·s + 1.8)\n"
    );
    assert!(worst_difference(&readable(&d), &d) <= 1e-14);
}

#[test]
fn a_shared_node_prints_once_as_a_definition_in_every_format() {
    let d = dag_of(|d, g, s| {
        let arg = d.sum(&[(g, 0.7311), (s, -1.235)], 0.4321);
        let e = d.apply(Func::Exp, arg);
        let inner = d.sum(&[(e, 0.3), (s, 1.1)], 0.2);
        let c = d.apply(Func::Cos, inner);
        let a = d.sum(&[(c, 2.0), (e, 0.5)], 0.0);
        let b = d.product(&[(c, 1), (g, 1)]);
        vec![a, b]
    });
    let n = names(&["a", "b"]);
    let form = readable(&d);
    // The cosine is long enough to name; the exponential inside it is not.
    assert_eq!(form.defs.len(), 1, "{form:?}");
    let text = print_readable(&form.rounded(4), &n, Format::Text);
    assert!(
        text.contains("where\n  u₁ = cos(1.1·s + 0.2 + 0.4621·exp(0.7311·γ₁ − 1.235·s))"),
        "{text}"
    );
    assert!(
        text.starts_with("a = 2·u₁ + 0.7702·exp(0.7311·γ₁ − 1.235·s)"),
        "{text}"
    );
    assert!(text.contains("b = γ₁·u₁\n"), "{text}");
    let py = print_readable(&form, &n, Format::Sympy);
    let def = py.find("u1 = cos(").unwrap();
    assert!(def < py.find("a = ").unwrap(), "{py}");
    let tex = print_readable(&form, &n, Format::Latex);
    assert!(tex.contains("\\text{where } u_{1} &= \\cos"), "{tex}");
    assert!(worst_difference(&form, &d) <= 1e-14);
}

#[test]
fn random_models_read_as_their_dag_and_the_proven_bound_holds() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(26);
    for _ in 0..40 {
        let model = random_model(&mut rng);
        let d = model_dag(&model);
        let region = vec![[-1.0, 1.0]; model.params.len() + 1];
        let exact = readable(&d);
        let points = grid_points(&region, 6);
        let ranges = ranges(&d, &points);
        // Exact up to the round-off of the rewrites.
        let dev = sampled_deviation(&exact, &d, &points);
        for (v, r) in dev.iter().zip(&ranges) {
            assert!(*v <= 1e-10 * r.max(1.0), "{dev:?} {ranges:?}");
        }
        let proven = proven_deviation(&exact, &region);
        for (v, r) in proven.iter().zip(&ranges) {
            assert!(
                *v <= 1e-8 * r.max(1.0),
                "exact form: proven {proven:?}, ranges {ranges:?}"
            );
        }
        // Rounded: the proof encloses every sampled deviation.
        for digits in [2, 3, 5] {
            let shown = shown(&d, &region, Some(digits), true).form;
            let sampled = sampled_deviation(&shown, &d, &grid_points(&region, 9));
            let proven = proven_deviation(&shown, &region);
            for (s, p) in sampled.iter().zip(&proven) {
                assert!(
                    s <= p,
                    "{digits} digits: sampled {s:e} above the proven {p:e}"
                );
            }
        }
        // All the printers accept every form.
        let n = Names {
            inputs: (0..=model.params.len()).map(|i| format!("x{i}")).collect(),
            outputs: model.outputs.clone(),
        };
        for format in [Format::Text, Format::Latex, Format::Sympy] {
            assert!(!print_readable(&exact, &n, format).is_empty());
        }
    }
}

#[test]
fn fewest_digits_stay_within_the_tolerance() {
    let d = dag_of(|d, g, s| {
        let arg = d.sum(&[(g, 1.2345678), (s, -0.87654321)], 0.1234567);
        let e = d.apply(Func::Sin, arg);
        vec![d.sum(&[(e, 0.98765432), (s, 0.3456789)], 0.0)]
    });
    let form = readable(&d);
    let points = sample_points(&REGION, 4096);
    let range = ranges(&d, &points);
    for rel in [1e-2, 1e-3, 1e-5] {
        let tol: Vec<f64> = range.iter().map(|r| rel * r).collect();
        let (shown, digits, bound) = fewest_digits(&form, &REGION, &tol);
        assert!(bound[0] <= tol[0], "{rel}: {bound:?} {tol:?}");
        assert!(sampled_deviation(&shown, &d, &points)[0] <= bound[0]);
        // One digit fewer on any constant breaks the tolerance (or it is at one already).
        for k in 0..digits.len() {
            if digits[k] == 1 {
                continue;
            }
            let mut fewer = digits.clone();
            fewer[k] -= 1;
            let b = proven_deviation(&form.rounded_each(|j| fewer[j]), &REGION);
            assert!(
                b[0] > tol[0],
                "{rel}: constant {k} could have {} digits",
                fewer[k]
            );
        }
    }
}

#[test]
fn a_polynomial_the_network_split_across_terms_prints_expanded() {
    // −0.064·(γ + 0.25·t − 2/3)·(γ + 1.5·t) + 0.21333·γ + sin(t): the toy law's polynomial,
    // as one training run factored it.
    let d = dag_of(|d, g, t| {
        let a = d.sum(&[(g, 1.0), (t, 0.25)], -2.0 / 3.0);
        let b = d.sum(&[(g, 1.0), (t, 1.5)], 0.0);
        let p = d.product(&[(a, 1), (b, 1)]);
        let s = d.apply(Func::Sin, t);
        vec![d.sum(
            &[(p, -0.064), (g, 0.256 - 0.064 * 2.0 / 3.0), (s, 1.0)],
            0.0,
        )]
    });
    assert_eq!(
        text(&d, Some(3), &["f"]),
        "f = −0.064·γ₁² − 0.112·γ₁·s − 0.024·s² + 0.256·γ₁ + 0.064·s + sin(s)\n"
    );
}

#[test]
fn an_expanded_quadratic_in_an_exponential_has_its_square_completed() {
    // 1.9·γ₁·exp(−k·s² + k·s − k/4 + 0.1), k = 1/(2·0.21²): the square of a network that
    // squared `s` and added the linear terms separately.
    let k = 1.0 / (2.0 * 0.21f64 * 0.21);
    let d = dag_of(|d, g, s| {
        let s2 = d.product(&[(s, 2)]);
        let arg = d.sum(&[(s2, -k), (s, k)], -k / 4.0 + 0.1);
        let e = d.apply(Func::Exp, arg);
        let p = d.product(&[(g, 1), (e, 1)]);
        vec![d.sum(&[(p, 1.9)], 0.0)]
    });
    assert_eq!(
        text(&d, Some(3), &["z"]),
        "z = 2.1·γ₁·exp(−(s − 0.5)²/(2·0.21²))\n"
    );
    assert!(worst_difference(&readable(&d), &d) <= 1e-13);
}

#[test]
fn a_reciprocal_of_a_quotient_sum_prints_its_snapped_denominators_bare() {
    // 1/(γ₂/t + 1/γ₁) as a reciprocal finalist computes it, every weight a round-off from 1
    // (here γ₁ is g1 and s stands for γ₂'s place: 1/(g1/(1.0000000000000002·s) + 1/g1)).
    let one = 1.0000000000000002;
    let d = dag_of(|d, g, s| {
        let scaled = d.sum(&[(s, one)], 0.0);
        let rs = d.apply(Func::Recip, scaled);
        let rg = d.apply(Func::Recip, g);
        let q = d.product(&[(g, 1), (rs, 1)]);
        let sum = d.sum(&[(q, one), (rg, 1.0)], 0.0);
        vec![d.apply(Func::Recip, sum)]
    });
    // Over a region away from the poles (`REGION`'s s reaches 0, where 1/γ₁ is negligible).
    let region = [[0.5, 3.0], [1.0, 2.0]];
    let form = shown(&d, &region, None, true).form;
    let printed = print_readable(&form, &names(&["y"]), Format::Text);
    assert_eq!(printed, "y = 1/(γ₁/s + 1/γ₁)\n");
    // Away from the poles (the grid of `worst_difference` crosses them) it is the DAG.
    for x in [[0.5, 1.25], [1.5, 2.0], [3.0, 1.75]] {
        let (want, got) = (d.root_values(&x)[0], form.output_values(&x)[0]);
        assert!(
            (want - got).abs() <= 1e-14 * want.abs(),
            "{x:?}: {got} against {want}"
        );
    }
}

#[test]
fn a_reciprocal_of_one_term_that_divides_prints_as_its_quotient() {
    // 1/(2·(s + 1)·(1/g1)), as a reciprocal finalist of g1/(2·(s + 1)) computes it.
    let d = dag_of(|d, g, s| {
        let s1 = d.sum(&[(s, 1.0)], 1.0);
        let rg = d.apply(Func::Recip, g);
        let p = d.product(&[(s1, 1), (rg, 1)]);
        let arg = d.sum(&[(p, 2.0)], 0.0);
        vec![d.apply(Func::Recip, arg)]
    });
    assert_eq!(text(&d, None, &["y"]), "y = γ₁/(2·(s + 1))\n");
    let form = readable(&d);
    for x in [[0.5, 0.25], [1.5, 2.0], [3.0, 0.75]] {
        let (want, got) = (d.root_values(&x)[0], form.output_values(&x)[0]);
        assert!(
            (want - got).abs() <= 1e-14 * want.abs(),
            "{x:?}: {got} against {want}"
        );
    }
}

#[test]
fn a_fraction_over_pi_joins_the_division_it_multiplies() {
    // 1/(4π)·γ₁/s² (Coulomb's shape) and 3/(2π)·γ₁ with the fitted coefficient a round-off
    // away from the constant.
    let coulomb = 1.0 / (4.0 * std::f64::consts::PI) * (1.0 + 2e-15);
    let d = dag_of(|d, g, s| {
        let rs = d.apply(Func::Recip, s);
        let q = d.product(&[(g, 1), (rs, 2)]);
        let y = d.sum(&[(q, coulomb)], 0.0);
        let z = d.sum(&[(g, 3.0 / (2.0 * std::f64::consts::PI))], 0.0);
        vec![y, z]
    });
    let region = [[0.5, 3.0], [1.0, 2.0]];
    let form = shown(&d, &region, None, true).form;
    let n = names(&["y", "z"]);
    assert_eq!(
        print_readable(&form, &n, Format::Text),
        "y = γ₁/(4π·s²)\nz = 3·γ₁/(2π)\n"
    );
    let sympy = print_readable(&form, &n, Format::Sympy);
    assert!(sympy.contains("g1/(4*pi*s**2)"), "{sympy}");
    assert!(sympy.contains("3*g1/(2*pi)"), "{sympy}");
    let latex = print_readable(&form, &n, Format::Latex);
    assert!(
        latex.contains("\\frac{\\gamma_{1}}{4\\pi s^{2}}"),
        "{latex}"
    );
    assert!(latex.contains("\\frac{3 \\gamma_{1}}{2\\pi}"), "{latex}");
    for x in [[0.5, 1.25], [1.5, 2.0], [3.0, 1.75]] {
        let (want, got) = (d.root_values(&x), form.output_values(&x));
        for (w, g) in want.iter().zip(&got) {
            assert!((w - g).abs() <= 1e-14 * w.abs(), "{x:?}: {g} against {w}");
        }
    }
}
