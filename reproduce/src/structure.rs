//! Whether the default preset's equations have the structure of the law that generated each
//! built-in task: one rule per task, applied to the printed form (3 significant digits). A
//! measurement for the report; training and selection never see it.

use eqln_codegen::equations::{print, Format, Names};
use eqln_core::data::BuiltinTask;
use eqln_core::expr::model_dag;
use eqln_core::expr::poly::{expand, Atom, Expansion, Monomial, Poly};
use eqln_core::expr::Func;
use eqln_core::model::Model;

/// The verdict on one output.
pub struct Finding {
    /// Output name.
    pub output: String,
    /// Whether the printed equation has the generating structure.
    pub recovered: bool,
    /// What the rule asked, and what was found.
    pub note: String,
    /// The equation, 3 significant digits.
    pub equation: String,
}

/// Digits the verdict reads the equations at.
const DIGITS: usize = 3;

/// Inputs an atom's argument (or a monomial) depends on, as a bit set over the model inputs.
fn inputs_of(e: &Expansion, m: &Monomial) -> u64 {
    m.iter().fold(0, |acc, &(a, _)| acc | atom_inputs(e, a))
}

fn atom_inputs(e: &Expansion, a: usize) -> u64 {
    match &e.atoms[a] {
        Atom::Input(i) => 1 << i,
        Atom::Apply(_, arg) => arg.terms.keys().fold(0, |acc, m| acc | inputs_of(e, m)),
    }
}

fn is_input(e: &Expansion, a: usize) -> bool {
    matches!(e.atoms[a], Atom::Input(_))
}

/// Degree of a monomial in the model's inputs (function atoms do not count).
fn degree(e: &Expansion, m: &Monomial) -> u32 {
    m.iter()
        .filter(|(a, _)| is_input(e, *a))
        .map(|(_, p)| p)
        .sum()
}

fn functions(e: &Expansion, m: &Monomial) -> Vec<(usize, u32)> {
    m.iter()
        .copied()
        .filter(|(a, _)| !is_input(e, *a))
        .collect()
}

fn func_of(e: &Expansion, a: usize) -> Option<Func> {
    match &e.atoms[a] {
        Atom::Apply(f, _) => Some(*f),
        Atom::Input(_) => None,
    }
}

/// The toy task (eq. 7): γ², t², γ·t, γ, t, a constant, one sinusoid of γ, one sinusoid of
/// t (and γ), one σ; nothing else, every function term alone and to the first power.
fn toy(e: &Expansion, p: &Poly) -> (bool, String) {
    let (g, t) = (1u64, 2u64);
    let mut poly: Vec<(u64, u32)> = Vec::new();
    let (mut trig_g, mut trig_t, mut sigma, mut other) = (0, 0, 0, 0);
    for m in p.terms.keys() {
        let fs = functions(e, m);
        if fs.is_empty() {
            poly.push((inputs_of(e, m), degree(e, m)));
            continue;
        }
        if fs.len() != 1 || fs[0].1 != 1 || degree(e, m) != 0 {
            other += 1;
            continue;
        }
        let a = fs[0].0;
        match func_of(e, a) {
            Some(Func::Sin | Func::Cos) if atom_inputs(e, a) == g => trig_g += 1,
            Some(Func::Sin | Func::Cos) if atom_inputs(e, a) & t != 0 => trig_t += 1,
            Some(Func::Sigmoid) => sigma += 1,
            _ => other += 1,
        }
    }
    let high = poly.iter().filter(|(_, d)| *d > 2).count();
    let want = [(g, 2), (t, 2), (g | t, 2), (g, 1), (t, 1)];
    let missing = want.iter().filter(|w| !poly.contains(w)).count();
    let ok = trig_g == 1 && trig_t == 1 && sigma == 1 && other == 0 && high == 0 && missing == 0;
    (
        ok,
        format!(
            "sinusoids of γ: {trig_g}, of t: {trig_t}, σ: {sigma}, other function terms: \
             {other}; polynomial terms above degree 2: {high}, generating ones missing: {missing}"
        ),
    )
}

/// No term involves any task parameter (Φ1's x and y).
fn free_of_gamma(e: &Expansion, p: &Poly, params: u64) -> (bool, String) {
    let n = p
        .terms
        .keys()
        .filter(|m| inputs_of(e, m) & params != 0)
        .count();
    (n == 0, format!("terms with γ: {n}"))
}

/// Polynomial, and γ only in the one monomial γ₂·s (Φ2's and Φ3's x and y).
fn path_line(e: &Expansion, p: &Poly, params: u64, g2: usize, s: usize) -> (bool, String) {
    let mut bad = 0;
    for m in p.terms.keys() {
        let spurious_gamma = inputs_of(e, m) & params != 0 && m.as_slice() != [(g2, 1), (s, 1)];
        if !functions(e, m).is_empty() || spurious_gamma {
            bad += 1;
        }
    }
    (
        bad == 0,
        format!("terms other than constant, s and γ₂·s: {bad}"),
    )
}

/// At most `limit` terms (Φ1–Φ3's z).
fn short(p: &Poly, limit: usize) -> (bool, String) {
    (
        p.len() <= limit,
        format!("{} terms (at most {limit})", p.len()),
    )
}

/// γ₁ times one Gaussian (Φ1–Φ3's z): a single term γ₁·exp(q) with q quadratic in s.
fn gamma_times_gaussian(e: &Expansion, p: &Poly, g1: usize, s: usize) -> bool {
    let [(m, _)] = p.terms.iter().collect::<Vec<_>>()[..] else {
        return false;
    };
    let fs = functions(e, m);
    let gamma_part: Vec<(usize, u32)> =
        m.iter().copied().filter(|(a, _)| is_input(e, *a)).collect();
    if gamma_part != [(g1, 1)] || fs.len() != 1 || fs[0].1 != 1 {
        return false;
    }
    match &e.atoms[fs[0].0] {
        Atom::Apply(Func::Exp, q) => q.terms.get(&vec![(s, 2)]).is_some_and(|c| *c < 0.0),
        _ => false,
    }
}

/// A linear function of γ times a trigonometric function of s (Φ4's y and z): sinusoids of
/// s only, no bare powers of s, and the same ratio of the constant to the γ coefficient in
/// every part.
fn linear_times_trig(e: &Expansion, p: &Poly, g: usize, s: usize) -> (bool, String) {
    let s_bit = 1u64 << s;
    let mut parts: std::collections::BTreeMap<Monomial, (f64, f64)> = Default::default();
    let mut bad = 0;
    for (m, c) in &p.terms {
        let fs = functions(e, m);
        if fs.iter().any(|&(a, _)| {
            !matches!(func_of(e, a), Some(Func::Sin | Func::Cos)) || atom_inputs(e, a) != s_bit
        }) || m.iter().any(|&(a, _)| a == s)
        {
            bad += 1;
            continue;
        }
        let gp = m.iter().find(|(a, _)| *a == g).map_or(0, |(_, p)| *p);
        if gp > 1 {
            bad += 1;
            continue;
        }
        let entry = parts.entry(fs).or_insert((0.0, 0.0));
        if gp == 1 {
            entry.1 = *c;
        } else {
            entry.0 = *c;
        }
    }
    let ratios: Vec<f64> = parts
        .values()
        .map(|(k, a)| if *a == 0.0 { f64::NAN } else { k / a })
        .collect();
    let consistent = ratios.iter().all(|r| r.is_finite())
        && ratios
            .iter()
            .all(|r| (r - ratios[0]).abs() <= 1e-2 * ratios[0].abs().max(1e-3));
    let has_trig = parts.keys().any(|k| !k.is_empty());
    (
        bad == 0 && consistent && has_trig,
        format!(
            "terms that are not (γ or 1) × sinusoids of s: {bad}; constant/γ ratio per part: {}",
            ratios
                .iter()
                .map(|r| format!("{r:.3}"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    )
}

/// The verdict for every output of `model` on `kind`.
pub fn judge(kind: BuiltinTask, model: &Model) -> Vec<Finding> {
    let Ok(full) = expand(&model_dag(model)) else {
        return model
            .outputs
            .iter()
            .map(|o| Finding {
                output: o.clone(),
                recovered: false,
                note: "too large to expand".into(),
                equation: String::new(),
            })
            .collect();
    };
    let e = full.rounded_over(DIGITS, &model.input_region());
    let n = model.params.len();
    let params: u64 = (1u64 << n) - 1;
    let s = n;
    let mut inputs = model.params.clone();
    inputs.push(model.time.clone());
    let names = Names {
        inputs,
        outputs: model.outputs.clone(),
    };
    let printed = print(&e, &names, Format::Text);
    let lines: Vec<&str> = printed.lines().collect();
    model
        .outputs
        .iter()
        .enumerate()
        .map(|(o, name)| {
            let p = &e.outputs[o];
            let (recovered, note) = match (kind, name.as_str()) {
                (BuiltinTask::Toy, _) => toy(&e, p),
                (BuiltinTask::Phi1, "x" | "y") => free_of_gamma(&e, p, params),
                (BuiltinTask::Phi2 | BuiltinTask::Phi3, "x" | "y") => {
                    path_line(&e, p, params, 1, s)
                }
                (BuiltinTask::Phi4, "x") => (p.is_empty(), format!("{} terms (x = 0)", p.len())),
                (BuiltinTask::Phi4, _) => linear_times_trig(&e, p, 0, s),
                (_, _) => {
                    let (ok, note) = short(p, 12);
                    let gauss = gamma_times_gaussian(&e, p, 0, s);
                    let note = format!(
                        "{note}; γ₁ times one Gaussian in {}: {}",
                        if kind == BuiltinTask::Phi1 {
                            "s"
                        } else {
                            "s and γ"
                        },
                        if gauss { "yes" } else { "no" }
                    );
                    (ok, note)
                }
            };
            Finding {
                output: name.clone(),
                recovered,
                note,
                equation: lines.get(o).map_or(String::new(), |l| l.to_string()),
            }
        })
        .collect()
}
