//! C spelling of literals, operands, calls and lowered statements, and the private helpers
//! (`eqln_sigmoid`, `eqln_sech`, `eqln_tanh`, `eqln_saturate`) generated code calls.

use eqln_core::expr::Func;

use super::writer::{CWriter, Storage};
use crate::error::CodegenError;
use crate::literal::literal_text;
use crate::lower::{lower, Join, Lowered, Term};
use crate::options::{MathLib, Precision, ValidOptions};
use crate::runtime::Needs;
use crate::schedule::{Op, Operand};

/// How the C backend spells values in one precision and math library.
pub struct CSyntax<'a> {
    /// The options being printed.
    pub opts: &'a ValidOptions,
    /// `double` or `float`.
    pub ty: &'static str,
    suffix: &'static str,
}

impl<'a> CSyntax<'a> {
    /// The spelling for `opts`.
    pub fn new(opts: &'a ValidOptions) -> CSyntax<'a> {
        let (ty, suffix) = match opts.precision {
            Precision::F64 => ("double", ""),
            Precision::F32 => ("float", "f"),
        };
        CSyntax { opts, ty, suffix }
    }

    /// A literal with the precision's suffix.
    pub fn lit(&self, v: f64) -> Result<String, CodegenError> {
        Ok(format!(
            "{}{}",
            literal_text(v, self.opts.precision)?,
            self.suffix
        ))
    }

    /// What a statement reads.
    pub fn operand(&self, o: &Operand) -> Result<String, CodegenError> {
        Ok(match o {
            Operand::Const(c) => self.lit(*c)?,
            Operand::Param(i) => format!("gamma[{i}]"),
            Operand::Time => "t".into(),
            Operand::State(k) => format!("state->s[{k}]"),
            Operand::Local(k) => format!("v{k}"),
        })
    }

    /// The math library's name for `name` (`sin`, `sinf` or `eqln_sin`).
    pub fn math(&self, name: &str) -> String {
        match (self.opts.math, self.opts.precision) {
            (MathLib::Builtin, _) => format!("eqln_{name}"),
            (MathLib::Std, Precision::F64) => name.to_string(),
            (MathLib::Std, Precision::F32) => format!("{name}f"),
        }
    }

    fn term(&self, t: &Term) -> Result<String, CodegenError> {
        let a = self.operand(&t.operand)?;
        let v = match t.coefficient {
            Some(c) => format!("{} * {a}", self.lit(c)?),
            None => a,
        };
        Ok(if t.negated { format!("-{v}") } else { v })
    }

    /// The expression of `op` as the parts [`CWriter::statement`] lays out: each term with
    /// the operator that joins it.
    pub fn parts(&self, op: &Op) -> Result<Vec<String>, CodegenError> {
        match lower(op) {
            Lowered::Chain { first, rest } => {
                let mut parts = vec![self.term(&first)?];
                for (join, t) in &rest {
                    let sign = match join {
                        Join::Add => '+',
                        Join::Sub => '-',
                        Join::Mul => '*',
                    };
                    parts.push(format!("{sign} {}", self.term(t)?));
                }
                Ok(parts)
            }
            Lowered::Call(f, o) => {
                let a = self.operand(&o)?;
                Ok(vec![match f {
                    Func::Sin => format!("{}({a})", self.math("sin")),
                    Func::Cos => format!("{}({a})", self.math("cos")),
                    Func::Tanh => format!("{}({a})", self.math("tanh")),
                    Func::Exp => format!("{}({a})", self.math("exp")),
                    Func::InvSqrt => format!("{} / {}({a})", self.lit(1.0)?, self.math("sqrt")),
                    Func::Recip => format!("{} / {a}", self.lit(1.0)?),
                    Func::Sigmoid => format!("eqln_sigmoid({a})"),
                    Func::Sech => format!("eqln_sech({a})"),
                }])
            }
        }
    }

    /// `{{lo, hi}, …}` for a constant table.
    pub fn rows(&self, rows: &[[f64; 2]]) -> Result<String, CodegenError> {
        let items = rows
            .iter()
            .map(|r| self.pair(*r))
            .collect::<Result<Vec<_>, CodegenError>>()?;
        Ok(format!("{{{}}}", items.join(", ")))
    }

    /// `{lo, hi}`.
    pub fn pair(&self, [lo, hi]: [f64; 2]) -> Result<String, CodegenError> {
        Ok(format!("{{{}, {}}}", self.lit(lo)?, self.lit(hi)?))
    }

    /// The private helpers `needs` calls (and the clamp helpers with `clamp`), each followed
    /// by an empty line.
    pub fn helpers(
        &self,
        w: &mut CWriter,
        needs: &Needs,
        storage: Storage,
    ) -> Result<(), CodegenError> {
        let ty = self.ty;
        let (one, two, half, zero) = (
            self.lit(1.0)?,
            self.lit(2.0)?,
            self.lit(0.5)?,
            self.lit(0.0)?,
        );
        let exp = self.math("exp");
        // The helpers cannot fail; this names the error type `definition` passes through.
        let done = || Ok::<(), CodegenError>(());
        if needs.sigmoid {
            let comment = "1 / (1 + e^-z), evaluated so that e^... never overflows.";
            w.definition(
                comment,
                storage,
                &format!("{ty} eqln_sigmoid({ty} z)"),
                |w| {
                    w.open(&format!("if (z >= {zero})"));
                    w.line(&format!("return {one} / ({one} + {exp}(-z));"));
                    w.close();
                    w.open_scope();
                    w.line(&format!("const {ty} e = {exp}(z);"));
                    w.line(&format!("return e / ({one} + e);"));
                    w.close();
                    done()
                },
            )?;
        }
        if needs.sech {
            let comment = "2 / (e^z + e^-z), evaluated so that e^... never overflows.";
            w.definition(comment, storage, &format!("{ty} eqln_sech({ty} z)"), |w| {
                w.line(&format!("const {ty} e = {exp}(z < {zero} ? z : -z);"));
                w.line(&format!("return {two} * e / ({one} + e * e);"));
                done()
            })?;
        }
        if needs.tanh && self.opts.math == MathLib::Builtin {
            let comment = "tanh z from one e^(-2|z|).";
            w.definition(comment, storage, &format!("{ty} eqln_tanh({ty} z)"), |w| {
                w.line(&format!(
                    "const {ty} e = eqln_exp(-({two} * (z < {zero} ? -z : z)));"
                ));
                w.line(&format!("const {ty} r = ({one} - e) / ({one} + e);"));
                w.line(&format!("return z < {zero} ? -r : r;"));
                done()
            })?;
        }
        if self.opts.clamp {
            let comment = "y limited to [lo, hi]; NaN becomes the middle of the range.";
            let head = format!("{ty} eqln_saturate({ty} y, {ty} lo, {ty} hi)");
            w.definition(comment, storage, &head, |w| {
                w.open("if (y != y)");
                w.line(&format!("return {half} * (lo + hi);"));
                w.close();
                w.line("return y < lo ? lo : (y > hi ? hi : y);");
                done()
            })?;
            let head = format!("{ty} eqln_finite_or_zero({ty} y)");
            w.definition("y if finite, else 0.", storage, &head, |w| {
                w.line(&format!("return y - y == {zero} ? y : {zero};"));
                done()
            })?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::options::{CodeOptions, Domains};

    fn options(precision: Precision, math: MathLib, clamp: bool) -> ValidOptions {
        CodeOptions {
            name: "traj".into(),
            precision,
            math,
            clamp,
            doc: Vec::new(),
            domains: Domains {
                workspace: clamp.then(|| vec![[0.0, 1.0]]),
                ..Domains::default()
            },
        }
        .validate()
        .unwrap()
    }

    fn parts(op: Op, precision: Precision, math: MathLib) -> Vec<String> {
        CSyntax::new(&options(precision, math, false))
            .parts(&op)
            .unwrap()
    }

    #[test]
    fn each_term_is_one_part_with_its_operator() {
        let sum = vec![
            (2.0, Operand::Time),
            (-1.0, Operand::State(1)),
            (-0.25, Operand::Local(3)),
        ];
        assert_eq!(
            parts(Op::Sum(0.5, sum), Precision::F64, MathLib::Std),
            ["0.5", "+ 2.0 * t", "- state->s[1]", "- 0.25 * v3"]
        );
        let sum = vec![(-3.0, Operand::Param(0)), (1.0, Operand::Time)];
        assert_eq!(
            parts(Op::Sum(0.0, sum), Precision::F32, MathLib::Std),
            ["-3.0f * gamma[0]", "+ t"]
        );
        let product = vec![(Operand::Local(0), 2), (Operand::Const(0.1), 1)];
        assert_eq!(
            parts(Op::Product(product), Precision::F32, MathLib::Std),
            ["v0", "* v0", "* 0.1f"]
        );
    }

    #[test]
    fn calls_name_the_math_of_the_precision_and_library() {
        let call = |f, precision, math| parts(Op::Call(f, Operand::Local(2)), precision, math);
        assert_eq!(call(Func::Sin, Precision::F64, MathLib::Std), ["sin(v2)"]);
        assert_eq!(call(Func::Sin, Precision::F32, MathLib::Std), ["sinf(v2)"]);
        assert_eq!(
            call(Func::Exp, Precision::F32, MathLib::Builtin),
            ["eqln_exp(v2)"]
        );
        assert_eq!(
            call(Func::InvSqrt, Precision::F32, MathLib::Std),
            ["1.0f / sqrtf(v2)"]
        );
        assert_eq!(
            call(Func::Sigmoid, Precision::F64, MathLib::Std),
            ["eqln_sigmoid(v2)"]
        );
    }

    #[test]
    fn helpers_are_written_only_when_called() {
        let o = options(Precision::F32, MathLib::Std, false);
        let mut w = CWriter::new();
        let sech = Needs {
            sech: true,
            ..Needs::default()
        };
        CSyntax::new(&o)
            .helpers(&mut w, &sech, Storage::Static)
            .unwrap();
        assert_eq!(
            w.finish(),
            "/* 2 / (e^z + e^-z), evaluated so that e^... never overflows. */\n\
             static float eqln_sech(float z) {\n    const float e = expf(z < 0.0f ? z : -z);\n    \
             return 2.0f * e / (1.0f + e * e);\n}\n\n"
        );
        let clamped = options(Precision::F64, MathLib::Std, true);
        let mut w = CWriter::new();
        CSyntax::new(&clamped)
            .helpers(&mut w, &Needs::default(), Storage::StaticInline)
            .unwrap();
        let text = w.finish();
        assert!(
            text.contains("static inline double eqln_saturate(double y, double lo, double hi) {")
        );
        assert!(text.contains("static inline double eqln_finite_or_zero(double y) {"));
        assert!(!text.contains("sigmoid") && !text.contains("sech"));
    }

    #[test]
    fn tables_are_c_initialisers() {
        let o = options(Precision::F32, MathLib::Std, false);
        let p = CSyntax::new(&o);
        assert_eq!(
            p.rows(&[[0.1, 0.2], [-1.0, 1.0]]).unwrap(),
            "{{0.1f, 0.2f}, {-1.0f, 1.0f}}"
        );
        assert_eq!(p.pair([0.0, 1.0]).unwrap(), "{0.0f, 1.0f}");
    }
}
