//! Prints a [`Readable`] form as Unicode text, LaTeX (`align`-ready) or a SymPy script. Named
//! definitions follow the outputs under `where` in text and LaTeX, and come first, as
//! assignments, in SymPy, so that the script runs.

use eqln_core::expr::Func;

use super::form::{Form, Num, Readable};
use super::known::{Known, Symbol};
use super::{
    call, greek, latex_name, layout, number, python_identifiers, superscript, Format, Names,
};

struct Renderer<'a> {
    names: &'a Names,
    format: Format,
    python_inputs: Vec<String>,
    def_names: Vec<String>,
}

/// The prefix of definition names: `u`, with `_` appended while an input or output name could
/// be read as one (`u1`).
fn def_prefix(names: &Names, python: &[String]) -> String {
    let mut prefix = "u".to_string();
    let clashes = |p: &str| {
        names
            .inputs
            .iter()
            .chain(&names.outputs)
            .chain(python)
            .any(|n| {
                n.strip_prefix(p).is_some_and(|rest| {
                    !rest.is_empty() && rest.chars().all(|c| c.is_ascii_digit())
                })
            })
    };
    while clashes(&prefix) {
        prefix.push('_');
    }
    prefix
}

fn gcd(a: u32, b: u32) -> u32 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

fn subscript(k: usize) -> String {
    k.to_string()
        .chars()
        .map(|c| char::from_u32(0x2080 + c.to_digit(10).unwrap_or(0)).unwrap_or(c))
        .collect()
}

impl Renderer<'_> {
    fn minus(&self) -> &'static str {
        match self.format {
            Format::Text => "−",
            _ => "-",
        }
    }

    fn times(&self) -> &'static str {
        match self.format {
            Format::Text => "·",
            Format::Latex => " ",
            Format::Sympy => "*",
        }
    }

    fn paren(&self, s: &str) -> String {
        match self.format {
            Format::Latex => format!("\\left({s}\\right)"),
            _ => format!("({s})"),
        }
    }

    fn symbol(&self, s: Symbol) -> String {
        if let Symbol::Sine(a) = s {
            // The smaller angle: sin 10°, and cos 10° rather than sin 80°.
            let (name, angle) = if a <= 45 { ("sin", a) } else { ("cos", 90 - a) };
            return match self.format {
                Format::Text => format!("{name}({angle}°)"),
                Format::Latex => format!("\\{name}{{{angle}^{{\\circ}}}}"),
                Format::Sympy => {
                    let g = gcd(angle, 180);
                    let (p, q) = (angle / g, 180 / g);
                    if p == 1 {
                        format!("{name}(pi/{q})")
                    } else {
                        format!("{name}({p}*pi/{q})")
                    }
                }
            };
        }
        let text = match (self.format, s) {
            (Format::Text, Symbol::Pi) => "π",
            (Format::Text, Symbol::Sqrt2) => "√2",
            (Format::Text, Symbol::E) => "e",
            (Format::Latex, Symbol::Pi) => "\\pi",
            (Format::Latex, Symbol::Sqrt2) => "\\sqrt{2}",
            (Format::Latex, Symbol::E) => "e",
            (Format::Sympy, Symbol::Pi) => "pi",
            (Format::Sympy, Symbol::Sqrt2) => "sqrt(2)",
            (Format::Sympy, Symbol::E) => "E",
            (_, Symbol::Sine(_)) => "",
        };
        text.to_string()
    }

    /// `|n|` times the factors `rest` (already printed), as `p·π·rest/q` for a recognised
    /// multiple or fraction.
    fn scaled(&self, n: &Num, rest: &[String]) -> String {
        let times = self.times();
        let parts = n.known.and_then(|k| k.parts());
        let Some((p, symbol, q)) = parts else {
            let mag = n.value.abs();
            if rest.is_empty() {
                return number(mag, self.format);
            }
            if mag == 1.0 {
                return rest.join(times);
            }
            return format!("{}{times}{}", number(mag, self.format), rest.join(times));
        };
        let p = p.unsigned_abs();
        // `p/(q·π)`: the symbol goes below, with q.
        let below = n.known.is_some_and(Known::symbol_below);
        let mut numerator: Vec<String> = Vec::new();
        match (symbol.filter(|_| !below), self.format) {
            // `3π` in text and LaTeX, `3*pi` in Python.
            (Some(s), Format::Sympy) => {
                if p != 1 {
                    numerator.push(p.to_string());
                }
                numerator.push(self.symbol(s));
            }
            (Some(s), _) => numerator.push(if p == 1 {
                self.symbol(s)
            } else {
                format!("{p}{}", self.symbol(s))
            }),
            (None, Format::Sympy) if q > 1 && !below => {
                numerator.push(format!("Rational({p}, {q})"));
            }
            (None, _) => {
                if p != 1 || rest.is_empty() {
                    numerator.push(p.to_string());
                }
            }
        }
        numerator.extend(rest.iter().cloned());
        let top = numerator.join(times);
        if below {
            let den = self.times_pi(q);
            return match (q, self.format) {
                (_, Format::Latex) => format!("\\frac{{{top}}}{{{den}}}"),
                (1, _) => format!("{top}/{den}"),
                _ => format!("{top}/({den})"),
            };
        }
        match (q, self.format, symbol) {
            (1, _, _) | (_, Format::Sympy, None) => top,
            (_, Format::Latex, _) => format!("\\frac{{{top}}}{{{q}}}"),
            _ => format!("{top}/{q}"),
        }
    }

    /// `q·π` as the denominator of a [`Known::OverPi`] prints it: `4π`, `π` for q = 1.
    fn times_pi(&self, q: i64) -> String {
        let pi = self.symbol(Symbol::Pi);
        match (q, self.format) {
            (1, _) => pi,
            (_, Format::Sympy) => format!("{q}*{pi}"),
            _ => format!("{q}{pi}"),
        }
    }

    fn power(&self, base: String, p: i32) -> String {
        if p == 1 {
            return base;
        }
        match self.format {
            Format::Text if p < 0 => format!("{base}⁻{}", superscript(p.unsigned_abs())),
            Format::Text => format!("{base}{}", superscript(p as u32)),
            Format::Latex => format!("{base}^{{{p}}}"),
            Format::Sympy if p < 0 => format!("{base}**({p})"),
            Format::Sympy => format!("{base}**{p}"),
        }
    }

    fn factor(&self, f: &Form, p: i32) -> String {
        if let Some(x) = lone_factor(f) {
            return self.factor(x, p);
        }
        let base = match f {
            Form::Sum(_) | Form::Spread(..) | Form::Product(_) => self.paren(&self.expr(f)),
            Form::Num(n) if n.value < 0.0 || n.known.is_some() => self.paren(&self.expr(f)),
            _ => self.expr(f),
        };
        self.power(base, p)
    }

    /// What a factor divides by, if it prints as a division: `w·√(2π)` for a normal
    /// density's factor, `√(x)` for `1/√x`.
    fn denominator(&self, f: &Form, p: i32) -> Option<String> {
        match f {
            Form::Normal(w) if p == 1 => {
                let root = match self.format {
                    Format::Text => "√(2π)",
                    Format::Latex => "\\sqrt{2\\pi}",
                    Format::Sympy => "sqrt(2*pi)",
                };
                Some(format!("{}{}{root}", self.scaled(w, &[]), self.times()))
            }
            Form::Call(Func::InvSqrt, a) if p == 1 => {
                let inner = self.expr(a);
                Some(match self.format {
                    Format::Text => format!("√({inner})"),
                    Format::Latex => format!("\\sqrt{{{inner}}}"),
                    Format::Sympy => format!("sqrt({inner})"),
                })
            }
            Form::Call(Func::Recip, a) if p == 1 && self.format == Format::Latex => {
                Some(self.expr(a))
            }
            Form::Call(Func::Recip, a) if p >= 1 => Some(self.factor(a, p)),
            _ => None,
        }
    }

    /// A term without its sign, and whether it is negative.
    fn term(&self, f: &Form) -> (bool, String) {
        match f {
            Form::Num(n) => (n.value < 0.0, self.scaled(n, &[])),
            Form::Product(fs) => {
                let (coef, rest) = match fs.first() {
                    Some((Form::Num(n), 1)) => (*n, &fs[1..]),
                    _ => (Num::new(1.0), &fs[..]),
                };
                // Normal-density and 1/√ factors print as one division at the end.
                let (below, rest): (Vec<_>, Vec<_>) = rest
                    .iter()
                    .partition(|(x, p)| self.denominator(x, *p).is_some());
                let rest: Vec<(Form, i32)> = rest.into_iter().cloned().collect();
                if !below.is_empty() {
                    // A `p/(q·π)` coefficient joins the division: `γ₁/(4π·γ₂·t)`.
                    let (coef, pi_below) = match coef.known.filter(|k| k.symbol_below()) {
                        Some(k) => {
                            let (p, _, q) = k.parts().unwrap_or((1, None, 1));
                            (Num::new(p as f64), Some(q))
                        }
                        None => (coef, None),
                    };
                    let plain =
                        Form::Product(std::iter::once((Form::Num(coef), 1)).chain(rest).collect());
                    let (negative, top) = self.term(&plain);
                    let den: Vec<String> = pi_below
                        .map(|q| self.times_pi(q))
                        .into_iter()
                        .chain(below.iter().filter_map(|(x, p)| self.denominator(x, *p)))
                        .collect();
                    let single_root = pi_below.is_none()
                        && below.len() == 1
                        && matches!(below[0].0, Form::Call(..));
                    let den = den.join(self.times());
                    return (
                        negative,
                        match self.format {
                            Format::Latex => format!("\\frac{{{top}}}{{{den}}}"),
                            _ if single_root => format!("{top}/{den}"),
                            _ => format!("{top}/({den})"),
                        },
                    );
                }
                let rest = &rest[..];
                // A lone Gaussian exponent needs no parentheses: `−q²/(2·w²)`.
                let unit = coef.value.abs() == 1.0 && coef.known.and_then(|k| k.parts()).is_none();
                let lone = rest.len() == 1 && unit;
                let rest: Vec<String> = rest
                    .iter()
                    .map(|(x, p)| match x {
                        Form::Spread(..) if lone && *p == 1 => self.expr(x),
                        _ => self.factor(x, *p),
                    })
                    .collect();
                if rest.is_empty() && unit {
                    return (coef.value < 0.0, "1".into());
                }
                (coef.value < 0.0, self.scaled(&coef, &rest))
            }
            other => (false, self.expr(other)),
        }
    }

    fn sum(&self, ts: &[Form]) -> String {
        let mut out = String::new();
        for (k, t) in ts.iter().filter(|t| !t.prints_as_zero()).enumerate() {
            let (negative, body) = self.term(t);
            match (k, negative) {
                (0, false) => out.push_str(&body),
                (0, true) => out.push_str(&format!("{}{body}", self.minus())),
                (_, false) => out.push_str(&format!(" + {body}")),
                (_, true) => out.push_str(&format!(" {} {body}", self.minus())),
            }
        }
        if out.is_empty() {
            out.push('0');
        }
        out
    }

    fn input(&self, i: usize) -> String {
        match self.format {
            Format::Text => greek(&self.names.inputs[i]),
            Format::Latex => latex_name(&self.names.inputs[i]),
            Format::Sympy => self.python_inputs[i].clone(),
        }
    }

    fn expr(&self, f: &Form) -> String {
        match f {
            Form::Input(i) => self.input(*i),
            Form::Def(k) => self.def_names[*k].clone(),
            Form::Sum(ts) => self.sum(ts),
            Form::Num(_) | Form::Product(_) => {
                let (negative, body) = self.term(f);
                if negative {
                    format!("{}{body}", self.minus())
                } else {
                    body
                }
            }
            Form::Call(g, a) => call(self.format, *g, &self.expr(a)),
            Form::Normal(_) => {
                let (negative, body) = self.term(&Form::Product(vec![(f.clone(), 1)]));
                if negative {
                    format!("{}{body}", self.minus())
                } else {
                    body
                }
            }
            Form::Spread(q, w) => {
                let q = match **q {
                    Form::Input(_) | Form::Def(_) => self.expr(q),
                    _ => self.paren(&self.expr(q)),
                };
                let w_text = self.scaled(w, &[]);
                let w_text = if w
                    .known
                    .and_then(|k| k.parts())
                    .is_some_and(|p| p.2 > 1 || p.0 != 1)
                {
                    self.paren(&w_text)
                } else {
                    w_text
                };
                match self.format {
                    Format::Text => format!("{q}²/(2·{w_text}²)"),
                    Format::Latex => format!("\\frac{{{q}^{{2}}}}{{2 \\cdot {w_text}^{{2}}}}"),
                    Format::Sympy => format!("{q}**2/(2*{w_text}**2)"),
                }
            }
        }
    }
}

/// One number as the printed equations write it (`π/2`, `−sin(10°)`, `0.15`).
pub fn print_number(n: Num, format: Format) -> String {
    let names = Names {
        inputs: Vec::new(),
        outputs: Vec::new(),
    };
    let pr = Renderer {
        names: &names,
        format,
        python_inputs: Vec::new(),
        def_names: Vec::new(),
    };
    pr.expr(&Form::Num(n))
}

/// Prints every output of `r`, and its definitions, in `format`.
pub fn print_readable(r: &Readable, names: &Names, format: Format) -> String {
    let (python_inputs, python_outputs) = python_identifiers(names);
    let python: Vec<String> = python_inputs
        .iter()
        .chain(&python_outputs)
        .cloned()
        .collect();
    let prefix = def_prefix(names, &python);
    let def_names = (1..=r.defs.len())
        .map(|k| match format {
            Format::Text => format!("{prefix}{}", subscript(k)),
            Format::Latex => format!("{}_{{{k}}}", prefix.replace('_', "\\_")),
            Format::Sympy => format!("{prefix}{k}"),
        })
        .collect();
    let pr = Renderer {
        names,
        format,
        python_inputs,
        def_names,
    };
    let outputs: Vec<String> = r.outputs.iter().map(|f| pr.expr(f)).collect();
    let defs: Vec<(String, String)> = pr
        .def_names
        .iter()
        .zip(&r.defs)
        .map(|(name, d)| (name.clone(), pr.expr(d)))
        .collect();
    layout(names, format, &outputs, &defs)
}

/// The one factor of a product whose coefficient is exactly 1 (a snapped `1.0000000000000002`),
/// which prints as that factor alone: `γ₂/t`, not `γ₂/(t)`.
fn lone_factor(f: &Form) -> Option<&Form> {
    let Form::Product(fs) = f else {
        return None;
    };
    match fs.as_slice() {
        [(x, 1)] => Some(x),
        [(Form::Num(n), 1), (x, 1)]
            if n.value == 1.0 && n.known.and_then(|k| k.parts()).is_none() =>
        {
            Some(x)
        }
        _ => None,
    }
}
