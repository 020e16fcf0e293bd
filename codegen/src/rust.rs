//! The Rust backend: `pub fn traj(gamma: &[f64; N], t: f64) -> [f64; D]`, built as tokens with
//! `quote` (the same tokens a proc-macro can expand) and formatted with `prettyplease`.

use eqln_core::expr::Func;
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;

use crate::error::CodegenError;
use crate::schedule::{Op, Operand, Program};

/// Options of the Rust backend.
#[derive(Clone, Debug)]
pub struct RustOptions {
    /// Function name.
    pub name: String,
    /// Doc comment lines placed above the function.
    pub doc: Vec<String>,
}

/// The one place float literals are made: shortest round-trip text, unsuffixed.
fn literal(v: f64) -> Result<TokenStream, CodegenError> {
    if !v.is_finite() {
        return Err(CodegenError::NonFinite(v));
    }
    let lit = Literal::f64_unsuffixed(v.abs());
    Ok(if v.is_sign_negative() {
        quote!((-#lit))
    } else {
        quote!(#lit)
    })
}

fn local(k: usize) -> Ident {
    Ident::new(&format!("v{k}"), Span::call_site())
}

fn operand(o: &Operand) -> Result<TokenStream, CodegenError> {
    Ok(match o {
        Operand::Const(c) => literal(*c)?,
        Operand::Param(i) => {
            let i = Literal::usize_unsuffixed(*i);
            quote!(gamma[#i])
        }
        Operand::Time => quote!(t),
        Operand::Local(k) => {
            let v = local(*k);
            quote!(#v)
        }
    })
}

fn statement(op: &Op) -> Result<TokenStream, CodegenError> {
    Ok(match op {
        Op::Sum(k, terms) => {
            // Left to right from the constant: `k + c1 * a1 - c2 * a2 ...` (subtracting |c| is
            // exactly adding a negative c).
            let mut acc = if *k == 0.0 && !terms.is_empty() {
                None
            } else {
                Some(literal(*k)?)
            };
            for (c, o) in terms {
                let a = operand(o)?;
                // `literal` refuses NaN/inf before proc-macro2 could panic on them.
                let mag = literal(c.abs())?;
                let term = if c.abs() == 1.0 {
                    quote!(#a)
                } else {
                    quote!(#mag * #a)
                };
                acc = Some(match (acc, *c < 0.0) {
                    (None, false) => term,
                    (None, true) => quote!(-(#term)),
                    (Some(acc), false) => quote!(#acc + #term),
                    (Some(acc), true) => quote!(#acc - #term),
                });
            }
            acc.unwrap_or_else(|| quote!(0.0))
        }
        Op::Product(factors) => {
            let mut parts = Vec::new();
            for (o, p) in factors {
                let a = operand(o)?;
                let power = (1..*p).fold(a.clone(), |acc, _| quote!(#acc * #a));
                parts.push(if *p == 1 { a } else { quote!((#power)) });
            }
            let mut it = parts.into_iter();
            let first = it.next().unwrap_or_else(|| quote!(1.0));
            it.fold(first, |acc, p| quote!(#acc * #p))
        }
        Op::Call(f, o) => {
            let a = operand(o)?;
            match f {
                Func::Sin => quote!(#a.sin()),
                Func::Cos => quote!(#a.cos()),
                Func::Sigmoid => quote!({
                    let z: f64 = #a;
                    if z >= 0.0 { 1.0 / (1.0 + (-z).exp()) } else { let e = z.exp(); e / (1.0 + e) }
                }),
                Func::Sech => quote!({
                    let e = (-f64::abs(#a)).exp();
                    2.0 * e / (1.0 + e * e)
                }),
            }
        }
    })
}

/// The function's tokens (also what a proc-macro expands to).
pub fn tokens(program: &Program, opts: &RustOptions) -> Result<TokenStream, CodegenError> {
    let name: Ident =
        syn::parse_str(&opts.name).map_err(|_| CodegenError::BadName(opts.name.clone()))?;
    let n = Literal::usize_unsuffixed(program.params);
    let d = Literal::usize_unsuffixed(program.outputs.len());
    let mut body = Vec::with_capacity(program.stmts.len());
    for (k, op) in program.stmts.iter().enumerate() {
        let v = local(k);
        let e = statement(op)?;
        body.push(quote!(let #v: f64 = #e;));
    }
    let outs = program
        .outputs
        .iter()
        .map(operand)
        .collect::<Result<Vec<_>, _>>()?;
    let doc = opts.doc.iter().map(|l| format!(" {l}"));
    // A fully pruned input is never read; the signature stays the same all the same.
    let unused = quote!(let _ = gamma;);
    Ok(quote! {
        #(#[doc = #doc])*
        #[inline]
        #[must_use]
        #[allow(clippy::all, clippy::pedantic, unused_parens)]
        pub fn #name(gamma: &[f64; #n], t: f64) -> [f64; #d] {
            #unused
            let _ = t;
            #(#body)*
            [#(#outs),*]
        }
    })
}

/// The function as formatted Rust source.
pub fn source(program: &Program, opts: &RustOptions) -> Result<String, CodegenError> {
    let tokens = tokens(program, opts)?;
    let file: syn::File = syn::parse2(tokens).map_err(|e| CodegenError::Parse(e.to_string()))?;
    Ok(prettyplease::unparse(&file))
}
