//! The equation printers on hand-built expressions.

use super::*;
use eqln_core::expr::poly::expand;
use eqln_core::expr::{Dag, Func, Id};

/// A DAG over two inputs `(g, t)` whose one root `build` returns, and its printing names.
fn two_inputs(inputs: [&str; 2], build: impl FnOnce(&mut Dag, Id, Id) -> Id) -> (Dag, Names) {
    let mut d = Dag::new(2);
    let (g, t) = (d.input(0), d.input(1));
    let root = build(&mut d, g, t);
    d.roots = vec![root];
    let names = Names {
        inputs: inputs.iter().map(|s| s.to_string()).collect(),
        outputs: vec!["f".into()],
    };
    (d, names)
}

/// f = 2 − γ₁·t² + 1e-7·t + sin(γ₁ − 0.5)
fn example() -> (Expansion, Names) {
    let (d, names) = two_inputs(["g1", "t"], |d, g, t| {
        let t2 = d.product(&[(t, 2)]);
        let gt2 = d.product(&[(g, 1), (t2, 1)]);
        let arg = d.sum(&[(g, 1.0)], -0.5);
        let s = d.apply(Func::Sin, arg);
        d.sum(&[(gt2, -1.0), (t, 1e-7), (s, 1.0)], 2.0)
    });
    (expand(&d).unwrap(), names)
}

/// `e` printed as text and LaTeX exactly, and as a SymPy script holding every line of `sympy`.
fn assert_printed(e: &Expansion, names: &Names, text: &str, latex: &str, sympy: &[&str]) {
    assert_eq!(print(e, names, Format::Text), text);
    assert_eq!(print(e, names, Format::Latex), latex);
    let py = print(e, names, Format::Sympy);
    for line in sympy {
        assert!(py.contains(line), "{line:?} not in\n{py}");
    }
}

#[test]
fn text_latex_and_sympy_order_terms_and_name_inputs() {
    let (e, n) = example();
    assert_printed(
        &e,
        &n,
        "f = −γ₁·t² + 1e-7·t + 2 + sin(γ₁ − 0.5)\n",
        "f(\\gamma_{1}, t) &= -\\gamma_{1} t^{2} + 1 \\cdot 10^{-7} t + 2 + \\sin\\left(\\gamma_{1} - 0.5\\right)\n",
        &["g1, t = symbols(\"g1 t\")", "f = -g1*t**2 + 1e-7*t + 2 + sin(g1 - 0.5)"],
    );
}

#[test]
fn sines_and_cosines_print_in_one_phase_convention() {
    // −0.2·sin(−1.4·g − 0.8) + 0.5·cos(0.15·g − 1.2·t + 4.94): what training found.
    let (d, names) = two_inputs(["g", "t"], |d, g, t| {
        let a1 = d.sum(&[(g, -1.4)], -0.8);
        let a2 = d.sum(&[(g, 0.15), (t, -1.2)], 4.94);
        let (s, c) = (d.apply(Func::Sin, a1), d.apply(Func::Cos, a2));
        d.sum(&[(s, -0.2), (c, 0.5)], 0.0)
    });
    let e = expand(&d).unwrap();
    assert_eq!(
        print(&e.rounded(3), &names, Format::Text),
        "f = 0.2·sin(1.4·γ + 0.8) + 0.5·cos(0.15·γ − 1.2·t − 1.34)\n"
    );
    for (x0, x1) in [(0.3, 2.0), (-4.0, 7.5), (2.2, -1.0)] {
        let (a, b) = (e.output_values(&[x0, x1])[0], d.root_values(&[x0, x1])[0]);
        assert!((a - b).abs() < 1e-14, "{a} vs {b}");
    }
}

#[test]
fn the_wider_library_prints_in_every_format() {
    // 1.9·g·exp(−11.3·t² + 11.3·t) + g/√(1 + t²)
    let (d, names) = two_inputs(["g", "t"], |d, g, t| {
        let t2 = d.product(&[(t, 2)]);
        let q = d.sum(&[(t2, -11.3), (t, 11.3)], 0.0);
        let e = d.apply(Func::Exp, q);
        let bump = d.product(&[(g, 1), (e, 1)]);
        let under = d.sum(&[(t2, 1.0)], 1.0);
        let r = d.apply(Func::InvSqrt, under);
        let quotient = d.product(&[(g, 1), (r, 1)]);
        d.sum(&[(bump, 1.9), (quotient, 1.0)], 0.0)
    });
    let x = expand(&d).unwrap();
    assert_printed(
        &x,
        &names,
        "f = 1.9·γ·exp(−11.3·t² + 11.3·t) + γ·1/√(t² + 1)\n",
        "f(\\gamma, t) &= 1.9 \\gamma \\exp\\left(-11.3 t^{2} + 11.3 t\\right) + \\gamma \\frac{1}{\\sqrt{t^{2} + 1}}\n",
        &[
            "f = 1.9*g*exp(-11.3*t**2 + 11.3*t) + g*(1/sqrt(t**2 + 1))",
            "import symbols, sin, cos, exp, sech, tanh, sqrt",
        ],
    );
}

#[test]
fn rounding_keeps_significant_digits() {
    use eqln_core::expr::poly::round_significant;
    assert_eq!(round_significant(0.123456, 3), 0.123);
    assert_eq!(round_significant(-1234.5, 2), -1200.0);
    assert_eq!(round_significant(0.0, 3), 0.0);
}

#[test]
fn names_for_each_format() {
    assert_eq!(greek("g"), "γ");
    assert_eq!(greek("g12"), "γ₁₂");
    assert_eq!(greek("gain"), "gain");
    assert_eq!(latex_name("g3"), "\\gamma_{3}");
    assert_eq!(latex_name("qw"), "\\mathrm{qw}");
    assert_eq!(identifier("2nd-x"), "_2nd_x");
    assert_eq!(identifier("lambda"), "lambda_");
    assert_eq!(identifier("exp"), "exp_");
    assert_eq!(latex_name("a_b"), "\\mathrm{a\\_b}");
    assert_eq!(
        latex_name("x}\\input{y"),
        "\\mathrm{x\\}\\textbackslash{}input\\{y}"
    );
    assert_eq!(latex_name("é"), "\\mathrm{é}");
    assert_eq!(superscript(12), "¹²");
}

/// Issue 28, defect 11: `g.1`, `g_1` and `g-1` all became `g_1`, and `γ` and `τ` both `_`.
#[test]
fn python_identifiers_are_distinct_and_valid() {
    let names = Names {
        inputs: vec!["g.1".into(), "γ".into(), "g_1".into()],
        outputs: vec!["g-1".into(), "τ".into(), "exp".into(), "x".into()],
    };
    let (inputs, outputs) = python_identifiers(&names);
    assert_eq!(inputs, ["g_1_2", "_", "g_1"]);
    assert_eq!(outputs, ["g_1_3", "__2", "exp_", "x"]);
}

fn valid_python(id: &str) -> bool {
    id.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
        && id.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !PYTHON_RESERVED.contains(&id)
}

proptest::proptest! {
    /// Any set of distinct model names maps to distinct, valid Python identifiers that are
    /// not keywords or names the script binds.
    #[test]
    fn python_identifiers_are_injective_on_random_name_sets(
        raw in proptest::collection::vec("[a-zγτ_][a-z0-9γ_.-]{0,4}", 1..12)
    ) {
        let mut distinct: Vec<String> = Vec::new();
        for n in raw {
            if !distinct.contains(&n) {
                distinct.push(n);
            }
        }
        let split = distinct.len() / 2;
        let names = Names {
            inputs: distinct[..split].to_vec(),
            outputs: distinct[split..].to_vec(),
        };
        let (inputs, outputs) = python_identifiers(&names);
        let all: Vec<&String> = inputs.iter().chain(&outputs).collect();
        let unique: std::collections::HashSet<&&String> = all.iter().collect();
        proptest::prop_assert_eq!(unique.len(), distinct.len(), "{:?} -> {:?}", distinct, all);
        for id in &all {
            proptest::prop_assert!(valid_python(id), "{id}");
        }
    }
}
