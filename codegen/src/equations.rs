//! Equations for people, printed from an expanded model ([`Expansion`]): plain text (Unicode, as in the paper), LaTeX
//! (`align`-ready) and SymPy-parsable Python. One term order for all three: the polynomial part
//! by falling degree, then the constant, then the terms with a function atom (eq. 8's order).

use eqln_core::expr::poly::{Atom, Expansion, Monomial, Poly};
use eqln_core::expr::Func;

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

impl Format {
    /// Parses `text`, `latex` or `sympy`.
    pub fn from_name(name: &str) -> Option<Format> {
        match name {
            "text" => Some(Format::Text),
            "latex" => Some(Format::Latex),
            "sympy" => Some(Format::Sympy),
            _ => None,
        }
    }
}

/// Input and output names for printing.
#[derive(Clone, Debug)]
pub struct Names {
    /// One per input: parameters, then time.
    pub inputs: Vec<String>,
    /// One per output.
    pub outputs: Vec<String>,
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

/// Python keywords and the names the SymPy script itself binds: a name equal to one gets a
/// trailing `_`.
const PYTHON_RESERVED: [&str; 44] = [
    "False", "None", "True", "and", "as", "assert", "async", "await", "break", "class", "continue",
    "def", "del", "elif", "else", "except", "finally", "for", "from", "global", "if", "import",
    "in", "is", "lambda", "nonlocal", "not", "or", "pass", "raise", "return", "try", "while",
    "with", "yield", "symbols", "sin", "cos", "exp", "sech", "tanh", "outputs", "inputs", "sqrt",
];

struct Printer<'a> {
    atoms: &'a [Atom],
    names: &'a Names,
    format: Format,
}

impl Printer<'_> {
    fn number(&self, v: f64) -> String {
        // Shortest round-trip text, so the rounded form prints as typed and the exact form
        // exactly; exponent form for very small or large magnitudes.
        let s = if v != 0.0 && !(1e-4..1e16).contains(&v.abs()) {
            format!("{v:e}")
        } else {
            format!("{v}")
        };
        match self.format {
            Format::Latex if s.contains('e') => {
                let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
                format!("{m} \\cdot 10^{{{e}}}")
            }
            _ => s,
        }
    }

    fn atom(&self, a: usize) -> String {
        match &self.atoms[a] {
            Atom::Input(i) => match self.format {
                Format::Text => greek(&self.names.inputs[*i]),
                Format::Latex => latex_name(&self.names.inputs[*i]),
                Format::Sympy => identifier(&self.names.inputs[*i]),
            },
            Atom::Apply(f, arg) => {
                let inner = self.poly(arg);
                match (self.format, f) {
                    (Format::Text, Func::InvSqrt) => format!("1/√({inner})"),
                    (Format::Text, _) => format!("{}({inner})", f.name()),
                    (Format::Latex, Func::Sin) => format!("\\sin\\left({inner}\\right)"),
                    (Format::Latex, Func::Cos) => format!("\\cos\\left({inner}\\right)"),
                    (Format::Latex, Func::Sigmoid) => format!("\\sigma\\left({inner}\\right)"),
                    (Format::Latex, Func::Sech) => {
                        format!("\\operatorname{{sech}}\\left({inner}\\right)")
                    }
                    (Format::Sympy, Func::Sin) => format!("sin({inner})"),
                    (Format::Sympy, Func::Cos) => format!("cos({inner})"),
                    (Format::Sympy, Func::Sigmoid) => format!("1/(1 + exp(-({inner})))"),
                    (Format::Sympy, Func::Sech) => format!("sech({inner})"),
                    (Format::Latex, Func::Tanh) => format!("\\tanh\\left({inner}\\right)"),
                    (Format::Sympy, Func::Tanh) => format!("tanh({inner})"),
                    (Format::Latex, Func::Exp) => format!("\\exp\\left({inner}\\right)"),
                    (Format::Sympy, Func::Exp) => format!("exp({inner})"),
                    (Format::Latex, Func::InvSqrt) => {
                        format!("\\frac{{1}}{{\\sqrt{{{inner}}}}}")
                    }
                    (Format::Sympy, Func::InvSqrt) => format!("(1/sqrt({inner}))"),
                }
            }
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
    let pr = Printer {
        atoms: &e.atoms,
        names,
        format,
    };
    let mut out = String::new();
    match format {
        Format::Text => {
            for (name, p) in names.outputs.iter().zip(&e.outputs) {
                out.push_str(&format!("{name} = {}\n", pr.poly(p)));
            }
        }
        Format::Latex => {
            let args = names
                .inputs
                .iter()
                .map(|n| latex_name(n))
                .collect::<Vec<_>>()
                .join(", ");
            let lines: Vec<String> = names
                .outputs
                .iter()
                .zip(&e.outputs)
                .map(|(name, p)| format!("{}({args}) &= {}", latex_name(name), pr.poly(p)))
                .collect();
            out.push_str(&lines.join(" \\\\\n"));
            out.push('\n');
        }
        Format::Sympy => {
            let ids: Vec<String> = names.inputs.iter().map(|n| identifier(n)).collect();
            out.push_str("from sympy import symbols, sin, cos, exp, sech, tanh, sqrt\n\n");
            out.push_str(&format!(
                "{} = symbols(\"{}\")\n",
                ids.join(", ") + if ids.len() == 1 { "," } else { "" },
                ids.join(" ")
            ));
            let outs: Vec<String> = names.outputs.iter().map(|n| identifier(n)).collect();
            for (name, p) in outs.iter().zip(&e.outputs) {
                out.push_str(&format!("{name} = {}\n", pr.poly(p)));
            }
            out.push_str(&format!("outputs = [{}]\n", outs.join(", ")));
            out.push_str(&format!("inputs = [{}]\n", ids.join(", ")));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use eqln_core::expr::poly::expand;
    use eqln_core::expr::{Dag, Func};

    /// f = 2 − γ₁·t² + 1e-7·t + sin(γ₁ − 0.5)
    fn example() -> (Expansion, Names) {
        let mut d = Dag::new(2);
        let (g, t) = (d.input(0), d.input(1));
        let t2 = d.product(&[(t, 2)]);
        let gt2 = d.product(&[(g, 1), (t2, 1)]);
        let arg = d.sum(&[(g, 1.0)], -0.5);
        let s = d.apply(Func::Sin, arg);
        let root = d.sum(&[(gt2, -1.0), (t, 1e-7), (s, 1.0)], 2.0);
        d.roots = vec![root];
        let names = Names {
            inputs: vec!["g1".into(), "t".into()],
            outputs: vec!["f".into()],
        };
        (expand(&d).unwrap(), names)
    }

    #[test]
    fn text_orders_terms_and_names_inputs() {
        let (e, n) = example();
        assert_eq!(
            print(&e, &n, Format::Text),
            "f = −γ₁·t² + 1e-7·t + 2 + sin(γ₁ − 0.5)\n"
        );
    }

    #[test]
    fn latex_and_sympy_forms() {
        let (e, n) = example();
        assert_eq!(
            print(&e, &n, Format::Latex),
            "f(\\gamma_{1}, t) &= -\\gamma_{1} t^{2} + 1 \\cdot 10^{-7} t + 2 + \\sin\\left(\\gamma_{1} - 0.5\\right)\n"
        );
        let py = print(&e, &n, Format::Sympy);
        assert!(py.contains("g1, t = symbols(\"g1 t\")"), "{py}");
        assert!(
            py.contains("f = -g1*t**2 + 1e-7*t + 2 + sin(g1 - 0.5)"),
            "{py}"
        );
    }

    #[test]
    fn sines_and_cosines_print_in_one_phase_convention() {
        // −0.2·sin(−1.4·g − 0.8) + 0.5·cos(0.15·g − 1.2·t + 4.94): what training found.
        let mut d = Dag::new(2);
        let (g, t) = (d.input(0), d.input(1));
        let a1 = d.sum(&[(g, -1.4)], -0.8);
        let a2 = d.sum(&[(g, 0.15), (t, -1.2)], 4.94);
        let (s, c) = (d.apply(Func::Sin, a1), d.apply(Func::Cos, a2));
        let root = d.sum(&[(s, -0.2), (c, 0.5)], 0.0);
        d.roots = vec![root];
        let e = expand(&d).unwrap();
        let names = Names {
            inputs: vec!["g".into(), "t".into()],
            outputs: vec!["f".into()],
        };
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
        let mut d = Dag::new(2);
        let (g, t) = (d.input(0), d.input(1));
        let t2 = d.product(&[(t, 2)]);
        let q = d.sum(&[(t2, -11.3), (t, 11.3)], 0.0);
        let e = d.apply(Func::Exp, q);
        let bump = d.product(&[(g, 1), (e, 1)]);
        let under = d.sum(&[(t2, 1.0)], 1.0);
        let r = d.apply(Func::InvSqrt, under);
        let quotient = d.product(&[(g, 1), (r, 1)]);
        let root = d.sum(&[(bump, 1.9), (quotient, 1.0)], 0.0);
        d.roots = vec![root];
        let x = expand(&d).unwrap();
        let names = Names {
            inputs: vec!["g".into(), "t".into()],
            outputs: vec!["f".into()],
        };
        assert_eq!(
            print(&x, &names, Format::Text),
            "f = 1.9·γ·exp(−11.3·t² + 11.3·t) + γ·1/√(t² + 1)\n"
        );
        assert_eq!(
            print(&x, &names, Format::Latex),
            "f(\\gamma, t) &= 1.9 \\gamma \\exp\\left(-11.3 t^{2} + 11.3 t\\right) + \\gamma \\frac{1}{\\sqrt{t^{2} + 1}}\n"
        );
        let py = print(&x, &names, Format::Sympy);
        assert!(
            py.contains("f = 1.9*g*exp(-11.3*t**2 + 11.3*t) + g*(1/sqrt(t**2 + 1))"),
            "{py}"
        );
        assert!(
            py.contains("import symbols, sin, cos, exp, sech, tanh, sqrt"),
            "{py}"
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
}
