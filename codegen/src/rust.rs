//! The Rust backend: `pub fn traj(gamma: &[f64; N], t: f64) -> [f64; D]`, its time derivatives,
//! the partially evaluated `Traj` and the model's domains, built as tokens with `quote` (the
//! same tokens a proc-macro expands) and formatted with `prettyplease`.
//!
//! Every statement is kept short enough that `prettyplease` and `rustfmt` lay it out alike on
//! one line (long sums and products continue with `+=`, `-=`, `*=`, which keeps the order of
//! operations), so the output passes `rustfmt --check` as it is.

use std::str::FromStr;

use eqln_core::expr::Func;
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;

use crate::error::CodegenError;
use crate::escape::{rust_doc, rust_string};
use crate::literal::literal_text;
use crate::options::{struct_name, MathLib, Precision, ValidOptions};
use crate::runtime::{builtin_sections, needed, Needs};
use crate::schedule::{Function, Op, Operand, Plan};

/// Longest statement (without indentation) printed on one line.
const LINE: usize = 68;

/// Widest array literal printed on one line (`rustfmt` breaks arrays wider than 60).
const ARRAY: usize = 56;

struct Printer<'a> {
    opts: &'a ValidOptions,
    ty: TokenStream,
}

/// One printed statement: tokens and an estimate of its width in characters.
struct Piece {
    tokens: TokenStream,
    width: usize,
}

impl Printer<'_> {
    fn lit(&self, v: f64) -> Result<Piece, CodegenError> {
        let text = literal_text(v, self.opts.precision)?;
        let tokens = if let Some(abs) = text.strip_prefix('-') {
            let l = Literal::from_str(abs).map_err(|e| CodegenError::Parse(e.to_string()))?;
            quote!(-#l)
        } else {
            let l = Literal::from_str(&text).map_err(|e| CodegenError::Parse(e.to_string()))?;
            quote!(#l)
        };
        Ok(Piece {
            tokens,
            width: text.len(),
        })
    }

    fn operand(&self, o: &Operand) -> Result<Piece, CodegenError> {
        Ok(match o {
            Operand::Const(c) => self.lit(*c)?,
            Operand::Param(i) => {
                let l = Literal::usize_unsuffixed(*i);
                Piece {
                    tokens: quote!(gamma[#l]),
                    width: 8 + i.to_string().len(),
                }
            }
            Operand::Time => Piece {
                tokens: quote!(t),
                width: 1,
            },
            Operand::State(k) => {
                let l = Literal::usize_unsuffixed(*k);
                Piece {
                    tokens: quote!(self.state[#l]),
                    width: 13 + k.to_string().len(),
                }
            }
            Operand::Local(k) => {
                let v = local(*k);
                Piece {
                    tokens: quote!(#v),
                    width: 1 + k.to_string().len(),
                }
            }
        })
    }

    /// `let vK: T = …;`, continued with compound assignments when it would not fit one line.
    fn statement(&self, k: usize, op: &Op) -> Result<Vec<TokenStream>, CodegenError> {
        let v = local(k);
        let ty = &self.ty;
        let head = 12 + k.to_string().len() + 4;
        // (operator, operand tokens, width) in order; the first has no operator.
        let mut parts: Vec<(Option<char>, Piece)> = Vec::new();
        match op {
            Op::Sum(c0, terms) => {
                if *c0 != 0.0 || terms.is_empty() {
                    parts.push((None, self.lit(*c0)?));
                }
                for (c, o) in terms {
                    let a = self.operand(o)?;
                    let mag = c.abs();
                    let term = if mag == 1.0 {
                        a
                    } else {
                        let m = self.lit(mag)?;
                        let (mt, at) = (m.tokens, a.tokens);
                        Piece {
                            tokens: quote!(#mt * #at),
                            width: m.width + 3 + a.width,
                        }
                    };
                    let negative = *c < 0.0;
                    if parts.is_empty() {
                        let t = term.tokens;
                        parts.push((
                            None,
                            if negative {
                                Piece {
                                    tokens: quote!(-#t),
                                    width: term.width + 1,
                                }
                            } else {
                                Piece {
                                    tokens: t,
                                    width: term.width,
                                }
                            },
                        ));
                    } else {
                        parts.push((Some(if negative { '-' } else { '+' }), term));
                    }
                }
            }
            Op::Product(factors) => {
                for (o, p) in factors {
                    for _ in 0..*p {
                        let a = self.operand(o)?;
                        let op = if parts.is_empty() { None } else { Some('*') };
                        parts.push((op, a));
                    }
                }
                if parts.is_empty() {
                    parts.push((None, self.lit(1.0)?));
                }
            }
            Op::Call(f, o) => {
                let a = self.operand(o)?;
                let at = a.tokens;
                let (tokens, extra) = match (f, self.opts.math) {
                    (Func::Sin, MathLib::Std) => (quote!(#at.sin()), 6),
                    (Func::Cos, MathLib::Std) => (quote!(#at.cos()), 6),
                    (Func::Tanh, MathLib::Std) => (quote!(#at.tanh()), 7),
                    (Func::Sin, MathLib::Builtin) => (quote!(eqln_sin(#at)), 10),
                    (Func::Cos, MathLib::Builtin) => (quote!(eqln_cos(#at)), 10),
                    (Func::Tanh, MathLib::Builtin) => (quote!(eqln_tanh(#at)), 11),
                    (Func::Exp, MathLib::Std) => (quote!(#at.exp()), 6),
                    (Func::Exp, MathLib::Builtin) => (quote!(eqln_exp(#at)), 10),
                    (Func::InvSqrt, MathLib::Std) => (quote!(1.0 / #at.sqrt()), 13),
                    (Func::InvSqrt, MathLib::Builtin) => (quote!(1.0 / eqln_sqrt(#at)), 17),
                    (Func::Sigmoid, _) => (quote!(eqln_sigmoid(#at)), 14),
                    (Func::Sech, _) => (quote!(eqln_sech(#at)), 11),
                };
                parts.push((
                    None,
                    Piece {
                        tokens,
                        width: a.width + extra,
                    },
                ));
            }
        }
        // Greedy: as many parts on the first line as fit, then one compound assignment each
        // (each continuation line is short, so no further splitting is needed).
        let mut first: Vec<TokenStream> = Vec::new();
        let mut width = head;
        let mut rest = parts.into_iter().peekable();
        while let Some((op, piece)) =
            rest.next_if(|(_, p)| first.is_empty() || width + 3 + p.width <= LINE)
        {
            width += 3 + piece.width;
            let t = piece.tokens;
            first.push(match op {
                None => t,
                Some('+') => quote!(+ #t),
                Some('-') => quote!(- #t),
                Some(_) => quote!(* #t),
            });
        }
        let mut out = Vec::new();
        if rest.peek().is_none() {
            out.push(quote!(let #v: #ty = #(#first)*;));
        } else {
            out.push(quote!(let mut #v: #ty = #(#first)*;));
            for (op, piece) in rest {
                let t = piece.tokens;
                out.push(match op {
                    Some('+') => quote!(#v += #t;),
                    Some('-') => quote!(#v -= #t;),
                    _ => quote!(#v *= #t;),
                });
            }
        }
        Ok(out)
    }

    /// The statements of `f` followed by an array of its outputs, each passed through `wrap`.
    fn body(
        &self,
        f: &Function,
        wrap: &dyn Fn(usize, TokenStream) -> Result<TokenStream, CodegenError>,
        wrapped: bool,
    ) -> Result<TokenStream, CodegenError> {
        let ty = &self.ty;
        let mut lines = Vec::new();
        for (k, op) in f.stmts.iter().enumerate() {
            lines.extend(self.statement(k, op)?);
        }
        let mut outs = Vec::new();
        let mut width = 2;
        for (i, o) in f.outputs.iter().enumerate() {
            let p = self.operand(o)?;
            if wrapped {
                let y = Ident::new(&format!("y{i}"), Span::call_site());
                let e = wrap(i, p.tokens)?;
                lines.push(quote!(let #y: #ty = #e;));
                outs.push(quote!(#y));
                width += 4 + i.to_string().len();
            } else {
                width += 2 + p.width;
                outs.push(p.tokens);
            }
        }
        let array = if width <= ARRAY {
            quote!([#(#outs),*])
        } else {
            let d = Literal::usize_unsuffixed(outs.len());
            let sets = outs.iter().enumerate().map(|(i, o)| {
                let i = Literal::usize_unsuffixed(i);
                quote!(y[#i] = #o;)
            });
            quote!({ let mut y = [0.0; #d]; #(#sets)* y })
        };
        Ok(quote!(#(#lines)* #array))
    }
}

fn local(k: usize) -> Ident {
    Ident::new(&format!("v{k}"), Span::call_site())
}

const BUILTIN_F64: &str = include_str!("math/builtin_f64.rs");
const BUILTIN_F32: &str = include_str!("math/builtin_f32.rs");

fn helpers(p: &Printer<'_>, needs: &Needs) -> TokenStream {
    let ty = &p.ty;
    // A method receiver that is not a single identifier needs parentheses.
    let call_exp = |arg: TokenStream, simple: bool| match (p.opts.math, simple) {
        (MathLib::Std, true) => quote!(#arg.exp()),
        (MathLib::Std, false) => quote!((#arg).exp()),
        (MathLib::Builtin, _) => quote!(eqln_exp(#arg)),
    };
    let mut out = TokenStream::new();
    if needs.sigmoid {
        let a = call_exp(quote!(-z), false);
        let b = call_exp(quote!(z), true);
        out.extend(quote! {
            /// `1 / (1 + e^-z)`, evaluated so that `e^…` never overflows.
            #[inline]
            fn eqln_sigmoid(z: #ty) -> #ty {
                if z >= 0.0 {
                    1.0 / (1.0 + #a)
                } else {
                    let e = #b;
                    e / (1.0 + e)
                }
            }
        });
    }
    let (sign, abs) = match p.opts.precision {
        Precision::F64 => (
            quote!(0x8000_0000_0000_0000_u64),
            quote!(0x7fff_ffff_ffff_ffff_u64),
        ),
        Precision::F32 => (quote!(0x8000_0000_u32), quote!(0x7fff_ffff_u32)),
    };
    if needs.sech {
        // -|z|: with std, `abs`; without, by setting the sign bit (`abs` is not in `core` on
        // every toolchain this code supports).
        let e = match p.opts.math {
            MathLib::Std => quote!((-z.abs()).exp()),
            MathLib::Builtin => quote!(eqln_exp(#ty::from_bits(z.to_bits() | #sign))),
        };
        out.extend(quote! {
            /// `2 / (e^z + e^-z)`, evaluated so that `e^…` never overflows.
            #[inline]
            fn eqln_sech(z: #ty) -> #ty {
                let e = #e;
                2.0 * e / (1.0 + e * e)
            }
        });
    }
    if needs.tanh && p.opts.math == MathLib::Builtin {
        out.extend(quote! {
            /// `tanh z` from one `e^(-2|z|)`.
            #[inline]
            fn eqln_tanh(z: #ty) -> #ty {
                let e = eqln_exp(-(2.0 * #ty::from_bits(z.to_bits() & #abs)));
                let r = (1.0 - e) / (1.0 + e);
                if z < 0.0 {
                    return -r;
                }
                r
            }
        });
    }
    if p.opts.clamp {
        out.extend(quote! {
            /// `y` limited to `[lo, hi]`; NaN becomes the middle of the range.
            #[inline]
            fn eqln_saturate(y: #ty, [lo, hi]: [#ty; 2]) -> #ty {
                if y.is_nan() {
                    return 0.5 * (lo + hi);
                }
                y.max(lo).min(hi)
            }
            /// `y` if finite, else 0.
            #[inline]
            fn eqln_finite_or_zero(y: #ty) -> #ty {
                if !y.is_finite() {
                    return 0.0;
                }
                y
            }
        });
    }
    out
}

/// Items and trailing built-in math text of the generated file.
fn items(plan: &Plan, opts: &ValidOptions) -> Result<Parts, CodegenError> {
    let ty = match opts.precision {
        Precision::F64 => quote!(f64),
        Precision::F32 => quote!(f32),
    };
    let p = Printer { opts, ty };
    let ty = &p.ty;
    let n = Literal::usize_unsuffixed(plan.params);
    let dim = Literal::usize_unsuffixed(plan.outputs());
    let k = Literal::usize_unsuffixed(plan.state_len());
    let strukt = Ident::new(&struct_name(&opts.name), Span::call_site());
    let suffixes = ["", "_dt", "_dt2"];
    let what = ["", "First time derivative of", "Second time derivative of"];

    let wrap_for = |order: usize| {
        let strukt = strukt.clone();
        move |i: usize, e: TokenStream| -> Result<TokenStream, CodegenError> {
            Ok(if order == 0 {
                let i = Literal::usize_unsuffixed(i);
                quote!(eqln_saturate(#e, #strukt::WORKSPACE[#i]))
            } else {
                quote!(eqln_finite_or_zero(#e))
            })
        }
    };

    let mut out = TokenStream::new();
    for (order, f) in plan.direct.iter().enumerate() {
        let fname = Ident::new(
            &format!("{}{}", opts.name, suffixes[order]),
            Span::call_site(),
        );
        let body = p.body(f, &wrap_for(order), opts.clamp)?;
        let unused_gamma =
            (!f.reads(|o| matches!(o, Operand::Param(_)))).then(|| quote!(let _ = gamma;));
        let unused_t = (!f.reads(|o| matches!(o, Operand::Time))).then(|| quote!(let _ = t;));
        let doc: Vec<String> = if order == 0 {
            // The doc lines hold the model's names and file name: untrusted text.
            opts.doc
                .iter()
                .map(|l| {
                    if l.is_empty() {
                        String::new()
                    } else {
                        format!(" {}", rust_doc(l))
                    }
                })
                .collect()
        } else {
            vec![format!(
                " {} [`{}`] (exact, by symbolic differentiation).",
                what[order], opts.name
            )]
        };
        out.extend(quote! {
            #(#[doc = #doc])*
            #[inline]
            #[must_use]
            #[allow(clippy::approx_constant)]
            pub fn #fname(gamma: &[#ty; #n], t: #ty) -> [#ty; #dim] {
                #unused_gamma
                #unused_t
                #body
            }
        });
    }

    // The partially evaluated form.
    let init_body = {
        let mut lines = Vec::new();
        for (k, op) in plan.init.stmts.iter().enumerate() {
            lines.extend(p.statement(k, op)?);
        }
        let mut width = 14;
        let mut outs = Vec::new();
        for o in &plan.init.outputs {
            let pc = p.operand(o)?;
            width += 2 + pc.width;
            outs.push(pc.tokens);
        }
        let unused =
            (!plan.init.reads(|o| matches!(o, Operand::Param(_)))).then(|| quote!(let _ = gamma;));
        if width <= ARRAY {
            quote!(#unused #(#lines)* let state = [#(#outs),*]; Self { state })
        } else {
            let sets = outs.iter().enumerate().map(|(i, o)| {
                let i = Literal::usize_unsuffixed(i);
                quote!(state[#i] = #o;)
            });
            quote!(#unused #(#lines)* let mut state = [0.0; #k]; #(#sets)* Self { state })
        }
    };
    let mut methods = Vec::new();
    let eval_names = ["eval", "eval_dt", "eval_dt2"];
    let eval_docs = [
        format!(" [`{}`] at time `t` for this struct's `gamma`.", opts.name),
        format!(
            " [`{}_dt`] at time `t` for this struct's `gamma`.",
            opts.name
        ),
        format!(
            " [`{}_dt2`] at time `t` for this struct's `gamma`.",
            opts.name
        ),
    ];
    for (order, f) in plan.staged.iter().enumerate() {
        let m = Ident::new(eval_names[order], Span::call_site());
        let body = p.body(f, &wrap_for(order), opts.clamp)?;
        let unused_t = (!f.reads(|o| matches!(o, Operand::Time))).then(|| quote!(let _ = t;));
        let doc = &eval_docs[order];
        methods.push(quote! {
            #[doc = #doc]
            #[inline]
            #[must_use]
            pub fn #m(&self, t: #ty) -> [#ty; #dim] {
                #unused_t
                #body
            }
        });
    }
    let consts = constants_text(&p, plan, &struct_name(&opts.name))?;
    let struct_doc = [
        format!(
            " [`{}`] partially evaluated on a fixed `gamma`: [`{}::new`] computes every",
            opts.name,
            struct_name(&opts.name)
        ),
        " sub-expression that does not depend on time once, so that `eval` computes only".into(),
        " what does (the 1 kHz loop where gamma is fixed for a whole motion).".into(),
    ];
    out.extend(quote! {
        #(#[doc = #struct_doc])*
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct #strukt {
            state: [#ty; #k],
        }

        // A learned constant can equal π/2 or e to every printed digit (Φ4's lid turns by
        // π/2): it is a fitted number, not a misspelt `std` constant.
        #[allow(clippy::approx_constant)]
        impl #strukt {
            /// Whether `gamma` lies in the training box (outside it the model extrapolates).
            #[inline]
            #[must_use]
            pub fn in_training_domain(gamma: &[#ty; #n]) -> bool {
                let mut inside = true;
                for (g, [lo, hi]) in gamma.iter().zip(Self::TRAINING_BOX) {
                    inside &= (lo..=hi).contains(g);
                }
                inside
            }

            /// Computes the time-independent part of every output for `gamma`.
            #[inline]
            #[must_use]
            pub fn new(gamma: &[#ty; #n]) -> Self {
                #init_body
            }

            #(#methods)*
        }
    });
    let needs = needed(plan, opts.math);
    let helpers = helpers(&p, &needs);
    let math = match (opts.math, opts.precision) {
        (MathLib::Std, _) => String::new(),
        (MathLib::Builtin, Precision::F64) => {
            builtin_sections(BUILTIN_F64, "// eqln:section", &needs)
        }
        (MathLib::Builtin, Precision::F32) => {
            builtin_sections(BUILTIN_F32, "// eqln:section", &needs)
        }
    };
    Ok(Parts {
        items: out,
        consts,
        helpers,
        math,
    })
}

/// The generated file in the order it is written.
struct Parts {
    /// Functions, the struct and its methods.
    items: TokenStream,
    /// The constants, as formatted text.
    consts: String,
    /// Private helpers.
    helpers: TokenStream,
    /// Built-in math, as written in `math/`.
    math: String,
}

/// An array literal laid out as `rustfmt` does: on one line if it is at most 60 characters
/// wide and the line fits in 100 columns; else one element per line, or as many per line as
/// fit when every element is at most 10 characters wide.
fn array_text(prefix: &str, items: &[String], indent: usize) -> String {
    let one = format!("[{}]", items.join(", "));
    if one.len() <= 60 && indent + prefix.len() + one.len() < 100 {
        return format!("{}{prefix}{one};\n", " ".repeat(indent));
    }
    let pad = " ".repeat(indent + 4);
    let mut s = format!("{}{prefix}[\n", " ".repeat(indent));
    if items.iter().all(|i| i.len() <= 10) {
        let mut line = String::new();
        for it in items {
            if !line.is_empty() && pad.len() + line.len() + 1 + it.len() + 1 > 100 {
                s.push_str(&format!("{pad}{}\n", line.trim_end()));
                line.clear();
            }
            line.push_str(it);
            line.push_str(", ");
        }
        s.push_str(&format!(
            "{pad}{},\n",
            line.trim_end().trim_end_matches(',')
        ));
    } else {
        for it in items {
            s.push_str(&format!("{pad}{it},\n"));
        }
    }
    s.push_str(&format!("{}];\n", " ".repeat(indent)));
    s
}

/// The names and domains as associated constants, formatted like `rustfmt` would.
fn constants_text(p: &Printer<'_>, plan: &Plan, strukt: &str) -> Result<String, CodegenError> {
    let d = &p.opts.domains;
    let ty = match p.opts.precision {
        Precision::F64 => "f64",
        Precision::F32 => "f32",
    };
    let (n, dim) = (plan.params, plan.outputs());
    let names = |v: &[String]| -> Vec<String> { v.iter().map(|s| rust_string(s)).collect() };
    let rows = |r: &[[f64; 2]]| -> Result<Vec<String>, CodegenError> {
        r.iter()
            .map(|[lo, hi]| {
                Ok(format!(
                    "[{}, {}]",
                    literal_text(*lo, p.opts.precision)?,
                    literal_text(*hi, p.opts.precision)?
                ))
            })
            .collect()
    };
    let mut s = format!("#[allow(clippy::approx_constant)]\nimpl {strukt} {{\n");
    s.push_str("    /// Task parameter names, in `gamma` order.\n");
    s.push_str(&array_text(
        &format!("pub const PARAMS: [&str; {n}] = "),
        &names(&d.params),
        4,
    ));
    s.push_str("    /// Output names, in output order.\n");
    s.push_str(&array_text(
        &format!("pub const OUTPUTS: [&str; {dim}] = "),
        &names(&d.outputs),
        4,
    ));
    s.push_str("    /// `[lo, hi]` per task parameter: where the training demonstrations lie.\n");
    s.push_str(&array_text(
        &format!("pub const TRAINING_BOX: [[{ty}; 2]; {n}] = "),
        &rows(&d.training_box)?,
        4,
    ));
    s.push_str("    /// `[lo, hi]` per task parameter: the whole feature space of the task.\n");
    s.push_str(&array_text(
        &format!("pub const FEATURE_BOX: [[{ty}; 2]; {n}] = "),
        &rows(&d.feature_box)?,
        4,
    ));
    s.push_str("    /// `[lo, hi]` of time.\n");
    let time = vec![
        literal_text(d.time[0], p.opts.precision)?,
        literal_text(d.time[1], p.opts.precision)?,
    ];
    s.push_str(&array_text(
        &format!("pub const TIME: [{ty}; 2] = "),
        &time,
        4,
    ));
    if let Some(ws) = &d.workspace {
        s.push_str("    /// `[lo, hi]` per output: the workspace bounds of the demonstrations.\n");
        s.push_str(&array_text(
            &format!("pub const WORKSPACE: [[{ty}; 2]; {dim}] = "),
            &rows(ws)?,
            4,
        ));
    }
    s.push_str("}\n");
    Ok(s)
}

/// The file's tokens (also what a proc-macro expands to).
pub fn tokens(plan: &Plan, opts: &ValidOptions) -> Result<TokenStream, CodegenError> {
    let parts = items(plan, opts)?;
    let parse = |s: &str| TokenStream::from_str(s).map_err(|e| CodegenError::Parse(e.to_string()));
    let mut t = parts.items;
    t.extend(parse(&parts.consts)?);
    t.extend(parts.helpers);
    t.extend(parse(&parts.math)?);
    Ok(t)
}

/// The file as formatted Rust source (`prettyplease`, with the built-in math appended as
/// written, comments included).
pub fn source(plan: &Plan, opts: &ValidOptions) -> Result<String, CodegenError> {
    let parts = items(plan, opts)?;
    let pretty = |t: TokenStream| -> Result<String, CodegenError> {
        let file: syn::File = syn::parse2(t).map_err(|e| CodegenError::Parse(e.to_string()))?;
        Ok(prettyplease::unparse(&file))
    };
    let mut s = pretty(parts.items)?;
    s.push('\n');
    s.push_str(&parts.consts);
    let helpers = pretty(parts.helpers)?;
    if !helpers.is_empty() {
        s.push('\n');
        s.push_str(&helpers);
    }
    if !parts.math.is_empty() {
        s.push('\n');
        s.push_str(&parts.math);
    }
    Ok(s)
}
