//! Equations for people, printed from an expanded model ([`Expansion`]): plain text (Unicode, as in the paper), LaTeX
//! (`align`-ready) and SymPy-parsable Python. One term order for all three: the polynomial part
//! by falling degree, then the constant, then the terms with a function atom (eq. 8's order).

mod canonical;
mod form;
mod known;
mod outward;
mod proof;
mod readable;
mod render;
mod tidy;

pub use form::{Form, Num, Readable};
pub use known::{recognise, recognise_within, Known, Symbol, SNAP_TOLERANCE};
pub use proof::{proven_deviation, PROOF_CELLS};
pub use readable::readable;
pub use render::{print_number, print_readable};
pub use tidy::{
    fewest_digits, ranges, sample_points, sampled_deviation, shown, snapped, snapped_within,
    without_small_terms, Shown, Snap, SAMPLE_POINTS,
};

use eqln_core::domain::Interval;
use eqln_core::expr::poly::{Atom, Expansion, Monomial, Poly};
use eqln_core::expr::{model_dag, Func};
use eqln_core::model::Model;

/// Output format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Unicode text: `x = 0.57 − 0.174·t + …`.
    Text,
    /// LaTeX for an `align` environment.
    Latex,
    /// A Python script that defines the outputs with SymPy.
    Sympy,
}

/// Input and output names for printing.
#[derive(Clone, Debug)]
pub struct Names {
    /// One per input: parameters, then time.
    pub inputs: Vec<String>,
    /// One per output.
    pub outputs: Vec<String>,
}

impl Names {
    /// A model's own names: its parameters and time, and its outputs.
    pub fn of(model: &Model) -> Names {
        let mut inputs = model.params.clone();
        inputs.push(model.time.clone());
        Names {
            inputs,
            outputs: model.outputs.clone(),
        }
    }
}

/// A model's equations as `eqln show` prints them (without its notes): the readable form over
/// `region` (inputs in model order), each constant to `digits` significant digits (`None`:
/// every digit) and recognised constants named when `snap`.
pub fn model_equations(
    model: &Model,
    region: &[Interval],
    digits: Option<usize>,
    snap: bool,
    format: Format,
) -> String {
    let Shown { form, .. } = shown(&model_dag(model), region, digits, snap);
    print_readable(&form, &Names::of(model), format)
}

/// Terms of a polynomial in print order.
fn ordered<'a>(p: &'a Poly, atoms: &[Atom]) -> Vec<(&'a Monomial, f64)> {
    let mut terms: Vec<(&Monomial, f64)> = p.terms.iter().map(|(m, c)| (m, *c)).collect();
    terms.sort_by(|a, b| {
        let (fa, da) = Poly::monomial_kind(a.0, atoms);
        let (fb, db) = Poly::monomial_kind(b.0, atoms);
        fa.cmp(&fb).then(db.cmp(&da)).then(a.0.cmp(b.0))
    });
    terms
}

/// `g` → `γ`, `g2` → `γ₂`; other names unchanged.
fn greek(name: &str) -> String {
    if let Some(rest) = name.strip_prefix('g') {
        if rest.chars().all(|c| c.is_ascii_digit()) {
            let sub: String = rest
                .chars()
                .map(|c| char::from_u32(0x2080 + c.to_digit(10).unwrap_or(0)).unwrap_or(c))
                .collect();
            return format!("γ{sub}");
        }
    }
    name.to_string()
}

fn superscript(p: u32) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    p.to_string()
        .chars()
        .map(|c| DIGITS[c.to_digit(10).unwrap_or(0) as usize])
        .collect()
}

/// A valid Python identifier for a name.
fn identifier(name: &str) -> String {
    let mut s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() || s.starts_with(|c: char| c.is_ascii_digit()) {
        s.insert(0, '_');
    }
    if PYTHON_RESERVED.contains(&s.as_str()) {
        s.push('_');
    }
    s
}

/// One Python identifier per name of `names` (inputs, then outputs), all distinct: each name's
/// [`identifier`], with `_2`, `_3`, … appended where that spelling is already taken (by an
/// earlier name, or by a name spelt exactly so, which keeps its spelling). The mapping is
/// injective, so `g.1`, `g_1` and `g-1` stay three symbols.
fn python_identifiers(names: &Names) -> (Vec<String>, Vec<String>) {
    let all: Vec<&String> = names.inputs.iter().chain(&names.outputs).collect();
    let bases: Vec<String> = all.iter().map(|n| identifier(n)).collect();
    // Names that are valid identifiers as they are claim their spelling first.
    let mut taken: std::collections::HashSet<String> = all
        .iter()
        .zip(&bases)
        .filter(|(n, b)| n.as_str() == b.as_str())
        .map(|(_, b)| b.clone())
        .collect();
    let mut ids = Vec::with_capacity(all.len());
    let mut exact_used = std::collections::HashSet::new();
    for (n, base) in all.iter().zip(&bases) {
        if n.as_str() == base.as_str() && exact_used.insert(base.clone()) {
            ids.push(base.clone());
            continue;
        }
        let mut k = 1;
        let id = loop {
            let candidate = if k == 1 {
                base.clone()
            } else {
                format!("{base}_{k}")
            };
            if !taken.contains(&candidate) && !PYTHON_RESERVED.contains(&candidate.as_str()) {
                break candidate;
            }
            k += 1;
        };
        taken.insert(id.clone());
        ids.push(id);
    }
    let outputs = ids.split_off(names.inputs.len());
    (ids, outputs)
}

/// Python keywords and the names the SymPy script itself binds: a name equal to one gets a
/// trailing `_`.
const PYTHON_RESERVED: [&str; 47] = [
    "False", "None", "True", "and", "as", "assert", "async", "await", "break", "class", "continue",
    "def", "del", "elif", "else", "except", "finally", "for", "from", "global", "if", "import",
    "in", "is", "lambda", "nonlocal", "not", "or", "pass", "raise", "return", "try", "while",
    "with", "yield", "symbols", "sin", "cos", "exp", "sech", "tanh", "outputs", "inputs", "sqrt",
    "pi", "E", "Rational",
];

/// `v` in `format`: the shortest round-trip text, so the rounded form prints as typed and the
/// exact form exactly; exponent form for very small or large magnitudes.
fn number(v: f64, format: Format) -> String {
    let s = if v != 0.0 && !(1e-4..1e16).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    };
    match format {
        Format::Latex if s.contains('e') => {
            let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
            format!("{m} \\cdot 10^{{{e}}}")
        }
        _ => s,
    }
}

struct Printer<'a> {
    atoms: &'a [Atom],
    names: &'a Names,
    format: Format,
    /// The inputs' Python identifiers ([`python_identifiers`]).
    python_inputs: Vec<String>,
}

impl Printer<'_> {
    fn number(&self, v: f64) -> String {
        number(v, self.format)
    }

    fn atom(&self, a: usize) -> String {
        match &self.atoms[a] {
            Atom::Input(i) => match self.format {
                Format::Text => greek(&self.names.inputs[*i]),
                Format::Latex => latex_name(&self.names.inputs[*i]),
                Format::Sympy => self.python_inputs[*i].clone(),
            },
            Atom::Apply(f, arg) => call(self.format, *f, &self.poly(arg)),
        }
    }

    fn factor(&self, a: usize, p: u32) -> String {
        let base = self.atom(a);
        if p == 1 {
            return base;
        }
        match self.format {
            Format::Text => format!("{base}{}", superscript(p)),
            Format::Latex => format!("{base}^{{{p}}}"),
            Format::Sympy => format!("{base}**{p}"),
        }
    }

    fn monomial(&self, m: &Monomial) -> String {
        let sep = match self.format {
            Format::Text => "·",
            Format::Latex => " ",
            Format::Sympy => "*",
        };
        m.iter()
            .map(|&(a, p)| self.factor(a, p))
            .collect::<Vec<_>>()
            .join(sep)
    }

    fn poly(&self, p: &Poly) -> String {
        let terms = ordered(p, self.atoms);
        if terms.is_empty() {
            return "0".into();
        }
        let (minus, times) = match self.format {
            Format::Text => ("−", "·"),
            Format::Latex => ("-", " "),
            Format::Sympy => ("-", "*"),
        };
        let mut out = String::new();
        for (k, (m, c)) in terms.iter().enumerate() {
            let negative = *c < 0.0;
            let mag = c.abs();
            let body = if m.is_empty() {
                self.number(mag)
            } else if mag == 1.0 {
                self.monomial(m)
            } else {
                format!("{}{times}{}", self.number(mag), self.monomial(m))
            };
            match (k, negative) {
                (0, false) => out.push_str(&body),
                (0, true) => out.push_str(&format!("{minus}{body}")),
                (_, false) => out.push_str(&format!(" + {body}")),
                (_, true) => out.push_str(&format!(" {minus} {body}")),
            }
        }
        out
    }
}

fn latex_name(name: &str) -> String {
    if let Some(rest) = name.strip_prefix('g') {
        if rest.chars().all(|c| c.is_ascii_digit()) {
            return if rest.is_empty() {
                "\\gamma".into()
            } else {
                format!("\\gamma_{{{rest}}}")
            };
        }
    }
    if name.chars().count() == 1 && name.chars().all(|c| c.is_ascii_alphabetic()) {
        name.to_string()
    } else {
        format!("\\mathrm{{{}}}", latex_text(name))
    }
}

/// `name` with LaTeX's special characters escaped, so that a name can never be a command
/// (`\\input`, `\\write18`) or unbalance a group; other characters outside letters and digits
/// are dropped into `\\text{?}`.
fn latex_text(name: &str) -> String {
    let mut out = String::new();
    for c in name.chars() {
        match c {
            '_' | '%' | '$' | '#' | '&' | '{' | '}' => {
                out.push('\\');
                out.push(c);
            }
            '\\' => out.push_str("\\textbackslash{}"),
            '^' => out.push_str("\\textasciicircum{}"),
            '~' => out.push_str("\\textasciitilde{}"),
            c if c.is_alphanumeric() || c == '.' || c == '-' => out.push(c),
            _ => out.push_str("\\text{?}"),
        }
    }
    out
}

/// Prints every output of `e` in `format`.
pub fn print(e: &Expansion, names: &Names, format: Format) -> String {
    let (python_inputs, _) = python_identifiers(names);
    let pr = Printer {
        atoms: &e.atoms,
        names,
        format,
        python_inputs,
    };
    let outputs: Vec<String> = e.outputs.iter().map(|p| pr.poly(p)).collect();
    layout(names, format, &outputs, &[])
}

/// The printed page: one line per output (`name = expression`) and the named definitions,
/// under `where` in text and LaTeX, as assignments before the outputs in a SymPy script.
fn layout(names: &Names, format: Format, outputs: &[String], defs: &[(String, String)]) -> String {
    let (python_inputs, python_outputs) = python_identifiers(names);
    let (python_inputs, python_outputs) = (python_inputs.as_slice(), python_outputs.as_slice());
    let mut out = String::new();
    match format {
        Format::Text => {
            for (name, e) in names.outputs.iter().zip(outputs) {
                out.push_str(&format!("{name} = {e}\n"));
            }
            if !defs.is_empty() {
                out.push_str("where\n");
                for (name, d) in defs {
                    out.push_str(&format!("  {name} = {d}\n"));
                }
            }
        }
        Format::Latex => {
            let args = names
                .inputs
                .iter()
                .map(|n| latex_name(n))
                .collect::<Vec<_>>()
                .join(", ");
            let mut lines: Vec<String> = names
                .outputs
                .iter()
                .zip(outputs)
                .map(|(name, e)| format!("{}({args}) &= {e}", latex_name(name)))
                .collect();
            for (k, (name, d)) in defs.iter().enumerate() {
                let lead = if k == 0 { "\\text{where } " } else { "" };
                lines.push(format!("{lead}{name} &= {d}"));
            }
            out.push_str(&lines.join(" \\\\\n"));
            out.push('\n');
        }
        Format::Sympy => {
            out.push_str(&sympy_preamble(names, python_inputs, python_outputs));
            for (name, d) in defs {
                out.push_str(&format!("{name} = {d}\n"));
            }
            for (name, e) in python_outputs.iter().zip(outputs) {
                out.push_str(&format!("{name} = {e}\n"));
            }
            out.push_str(&format!("outputs = [{}]\n", python_outputs.join(", ")));
            out.push_str(&format!("inputs = [{}]\n", python_inputs.join(", ")));
        }
    }
    out
}

/// The head of a SymPy script: the imports, which model name each respelt identifier stands
/// for, and the input symbols.
fn sympy_preamble(names: &Names, inputs: &[String], outputs: &[String]) -> String {
    let mut out = String::from(
        "from sympy import symbols, sin, cos, exp, sech, tanh, sqrt, pi, E, Rational\n\n",
    );
    for (name, id) in names
        .inputs
        .iter()
        .chain(&names.outputs)
        .zip(inputs.iter().chain(outputs))
    {
        if name != id {
            out.push_str(&format!(
                "# {id} is the model's {}\n",
                crate::escape::comment_text(&format!("\"{name}\""))
            ));
        }
    }
    out.push_str(&format!(
        "{} = symbols(\"{}\")\n",
        inputs.join(", ") + if inputs.len() == 1 { "," } else { "" },
        inputs.join(" ")
    ));
    out
}

/// `f(inner)` in `format`; SymPy's forms that are not one call are parenthesised, so that they
/// stay one factor wherever they stand.
fn call(format: Format, f: Func, inner: &str) -> String {
    match (format, f) {
        (Format::Text, Func::InvSqrt) => format!("1/√({inner})"),
        (Format::Text, Func::Recip) if is_atom(inner) => format!("1/{inner}"),
        (Format::Text, Func::Recip) => format!("1/({inner})"),
        (Format::Text, _) => format!("{}({inner})", f.name()),
        (Format::Latex, _) => latex_call(f, inner),
        (Format::Sympy, Func::InvSqrt) => format!("(1/sqrt({inner}))"),
        (Format::Sympy, Func::Recip) => format!("(1/({inner}))"),
        (Format::Sympy, Func::Sigmoid) => format!("(1/(1 + exp(-({inner}))))"),
        (Format::Sympy, _) => format!("{}({inner})", f.name()),
    }
}

/// Whether printed text is one name or number, which a division needs no parentheses around.
fn is_atom(text: &str) -> bool {
    !text.is_empty() && !text.contains([' ', '+', '-', '−', '·', '*', '/', '(', '^'])
}

/// `f(inner)` in LaTeX.
fn latex_call(f: Func, inner: &str) -> String {
    let command = match f {
        Func::InvSqrt => return format!("\\frac{{1}}{{\\sqrt{{{inner}}}}}"),
        Func::Recip => return format!("\\frac{{1}}{{{inner}}}"),
        Func::Sin => "\\sin",
        Func::Cos => "\\cos",
        Func::Sigmoid => "\\sigma",
        Func::Sech => "\\operatorname{sech}",
        Func::Tanh => "\\tanh",
        Func::Exp => "\\exp",
    };
    format!("{command}\\left({inner}\\right)")
}

#[cfg(test)]
mod tests;

#[cfg(test)]
mod readable_tests;
