//! Rust spelling of literals, operands, calls and lowered statements, as tokens.

use std::str::FromStr;

use eqln_core::expr::Func;
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;

use crate::error::CodegenError;
use crate::literal::literal_text;
use crate::lower::{lower, Join, Lowered, Term};
use crate::options::{MathLib, Precision, ValidOptions};
use crate::schedule::{Function, Op, Operand};

/// How the Rust backend spells values in one precision and math library.
pub struct RustSyntax<'a> {
    /// The options being printed.
    pub opts: &'a ValidOptions,
    /// `f64` or `f32`.
    pub ty: TokenStream,
}

/// Local `k` of a function: `vK`.
pub fn local(k: usize) -> Ident {
    Ident::new(&format!("v{k}"), Span::call_site())
}

impl<'a> RustSyntax<'a> {
    /// The spelling for `opts`.
    pub fn new(opts: &'a ValidOptions) -> RustSyntax<'a> {
        let ty = match opts.precision {
            Precision::F64 => quote!(f64),
            Precision::F32 => quote!(f32),
        };
        RustSyntax { opts, ty }
    }

    /// A literal, shortest round trip in the precision (unsuffixed: the `let` gives its type).
    pub fn lit(&self, v: f64) -> Result<TokenStream, CodegenError> {
        let text = literal_text(v, self.opts.precision)?;
        let parse = |s: &str| Literal::from_str(s).map_err(|e| CodegenError::Parse(e.to_string()));
        Ok(match text.strip_prefix('-') {
            Some(magnitude) => {
                let l = parse(magnitude)?;
                quote!(-#l)
            }
            None => {
                let l = parse(&text)?;
                quote!(#l)
            }
        })
    }

    /// What a statement reads.
    pub fn operand(&self, o: &Operand) -> Result<TokenStream, CodegenError> {
        Ok(match o {
            Operand::Const(c) => self.lit(*c)?,
            Operand::Param(i) => {
                let i = Literal::usize_unsuffixed(*i);
                quote!(gamma[#i])
            }
            Operand::Time => quote!(t),
            Operand::State(k) => {
                let k = Literal::usize_unsuffixed(*k);
                quote!(self.state[#k])
            }
            Operand::Local(k) => {
                let v = local(*k);
                quote!(#v)
            }
        })
    }

    fn term(&self, t: &Term) -> Result<TokenStream, CodegenError> {
        let a = self.operand(&t.operand)?;
        let v = match t.coefficient {
            Some(c) => {
                let c = self.lit(c)?;
                quote!(#c * #a)
            }
            None => a,
        };
        Ok(if t.negated { quote!(-#v) } else { v })
    }

    /// The expression `op` computes.
    pub fn expression(&self, op: &Op) -> Result<TokenStream, CodegenError> {
        match lower(op) {
            Lowered::Chain { first, rest } => {
                let mut e = self.term(&first)?;
                for (join, t) in &rest {
                    let t = self.term(t)?;
                    e = match join {
                        Join::Add => quote!(#e + #t),
                        Join::Sub => quote!(#e - #t),
                        Join::Mul => quote!(#e * #t),
                    };
                }
                Ok(e)
            }
            Lowered::Call(f, o) => {
                let a = self.operand(&o)?;
                Ok(match (f, self.opts.math) {
                    (Func::Sin, MathLib::Std) => quote!(#a.sin()),
                    (Func::Cos, MathLib::Std) => quote!(#a.cos()),
                    (Func::Tanh, MathLib::Std) => quote!(#a.tanh()),
                    (Func::Exp, MathLib::Std) => quote!(#a.exp()),
                    (Func::InvSqrt, MathLib::Std) => quote!(1.0 / #a.sqrt()),
                    (Func::Sin, MathLib::Builtin) => quote!(eqln_sin(#a)),
                    (Func::Cos, MathLib::Builtin) => quote!(eqln_cos(#a)),
                    (Func::Tanh, MathLib::Builtin) => quote!(eqln_tanh(#a)),
                    (Func::Exp, MathLib::Builtin) => quote!(eqln_exp(#a)),
                    (Func::InvSqrt, MathLib::Builtin) => quote!(1.0 / eqln_sqrt(#a)),
                    (Func::Recip, _) => quote!(1.0 / #a),
                    (Func::Sigmoid, _) => quote!(eqln_sigmoid(#a)),
                    (Func::Sech, _) => quote!(eqln_sech(#a)),
                })
            }
        }
    }

    /// `let vK: T = …;` for every statement of `f`.
    pub fn statements(&self, f: &Function) -> Result<Vec<TokenStream>, CodegenError> {
        let ty = &self.ty;
        f.stmts
            .iter()
            .enumerate()
            .map(|(k, op)| {
                let v = local(k);
                let e = self.expression(op)?;
                Ok(quote!(let #v: #ty = #e;))
            })
            .collect()
    }

    /// The statements of `f`, then the array of its outputs, each passed through `wrap` when
    /// given (into `let yI: T = wrap(I, output);` first).
    pub fn body(
        &self,
        f: &Function,
        wrap: Option<&dyn Fn(usize, TokenStream) -> TokenStream>,
    ) -> Result<TokenStream, CodegenError> {
        let ty = &self.ty;
        let mut lines = self.statements(f)?;
        let mut outs = Vec::new();
        for (i, o) in f.outputs.iter().enumerate() {
            let o = self.operand(o)?;
            match wrap {
                Some(wrap) => {
                    let y = Ident::new(&format!("y{i}"), Span::call_site());
                    let e = wrap(i, o);
                    lines.push(quote!(let #y: #ty = #e;));
                    outs.push(quote!(#y));
                }
                None => outs.push(o),
            }
        }
        Ok(quote!(#(#lines)* [#(#outs),*]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::options::{CodeOptions, Domains};

    fn options(precision: Precision, math: MathLib) -> ValidOptions {
        CodeOptions {
            name: "traj".into(),
            precision,
            math,
            clamp: false,
            doc: Vec::new(),
            domains: Domains::default(),
        }
        .validate()
        .unwrap()
    }

    /// `op` printed as the statement `let v0: T = …;`, formatted.
    fn printed(op: Op, precision: Precision, math: MathLib) -> String {
        let o = options(precision, math);
        let f = Function {
            stmts: vec![op],
            outputs: vec![],
        };
        let stmts = RustSyntax::new(&o).statements(&f).unwrap();
        let file: syn::File = syn::parse2(quote!(fn f() { #(#stmts)* })).unwrap();
        let text = prettyplease::unparse(&file);
        text.lines().nth(1).unwrap().trim().to_string()
    }

    #[test]
    fn chains_print_in_the_lowered_order_with_literals_of_the_precision() {
        let (f64, f32) = (Precision::F64, Precision::F32);
        let sum = vec![
            (2.0, Operand::Time),
            (-1.0, Operand::Param(1)),
            (-0.25, Operand::Local(3)),
        ];
        for (op, precision, want) in [
            (
                Op::Sum(0.5, sum),
                f64,
                "0.5 + 2.0 * t - gamma[1] - 0.25 * v3",
            ),
            (
                Op::Sum(0.0, vec![(-3.0, Operand::State(0)), (1.0, Operand::Time)]),
                f64,
                "-3.0 * self.state[0] + t",
            ),
            (
                Op::Product(vec![(Operand::Local(0), 2), (Operand::Const(0.1), 1)]),
                f32,
                "v0 * v0 * 0.1",
            ),
            (
                Op::Product(vec![(Operand::Time, 1), (Operand::Const(-2.5), 1)]),
                f64,
                "t * -2.5",
            ),
            (Op::Sum(1.0 / 3.0, vec![]), f32, "0.33333334"),
            (Op::Sum(1.0 / 3.0, vec![]), f64, "0.3333333333333333"),
        ] {
            let ty = if precision == f64 { "f64" } else { "f32" };
            let want = format!("let v0: {ty} = {want};");
            assert_eq!(printed(op, precision, MathLib::Std), want);
        }
    }

    #[test]
    fn calls_use_methods_with_std_and_functions_with_builtin_math() {
        let call = |f| Op::Call(f, Operand::Local(2));
        let std = |f| printed(call(f), Precision::F64, MathLib::Std);
        let builtin = |f| printed(call(f), Precision::F64, MathLib::Builtin);
        assert_eq!(std(Func::Sin), "let v0: f64 = v2.sin();");
        assert_eq!(builtin(Func::Sin), "let v0: f64 = eqln_sin(v2);");
        assert_eq!(std(Func::InvSqrt), "let v0: f64 = 1.0 / v2.sqrt();");
        assert_eq!(builtin(Func::InvSqrt), "let v0: f64 = 1.0 / eqln_sqrt(v2);");
        assert_eq!(std(Func::Sigmoid), "let v0: f64 = eqln_sigmoid(v2);");
        assert_eq!(builtin(Func::Sech), "let v0: f64 = eqln_sech(v2);");
        assert_eq!(std(Func::Tanh), "let v0: f64 = v2.tanh();");
    }

    #[test]
    fn outputs_are_wrapped_only_when_asked() {
        let o = options(Precision::F64, MathLib::Std);
        let f = Function {
            stmts: vec![],
            outputs: vec![Operand::Time, Operand::Param(0)],
        };
        let s = RustSyntax::new(&o);
        assert_eq!(s.body(&f, None).unwrap().to_string(), "[t , gamma [0]]");
        let wrap = |_: usize, e: TokenStream| quote!(w(#e));
        let text = s.body(&f, Some(&wrap)).unwrap().to_string();
        assert_eq!(
            text,
            "let y0 : f64 = w (t) ; let y1 : f64 = w (gamma [0]) ; [y0 , y1]"
        );
    }
}
