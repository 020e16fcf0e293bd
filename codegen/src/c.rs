//! The C backend: C99 `void traj(const double gamma[N], double t, double out[D])`, as one
//! self-contained translation unit (`<math.h>` only; sigmoid and sech as private `static` helpers) with an optional header.

use std::fmt::Write;

use eqln_core::expr::Func;

use crate::error::CodegenError;
use crate::schedule::{Op, Operand, Program};

/// Options of the C backend.
#[derive(Clone, Debug)]
pub struct COptions {
    /// Function name.
    pub name: String,
    /// Comment lines placed above the function.
    pub doc: Vec<String>,
}

/// The one place C float literals are made: shortest round-trip text (`{:?}` always has a
/// `.` or an exponent, so it is a double literal); negative values parenthesised.
fn literal(v: f64) -> Result<String, CodegenError> {
    if !v.is_finite() {
        return Err(CodegenError::NonFinite(v));
    }
    Ok(if v.is_sign_negative() {
        format!("(-{:?})", v.abs())
    } else {
        format!("{v:?}")
    })
}

fn operand(o: &Operand) -> Result<String, CodegenError> {
    Ok(match o {
        Operand::Const(c) => literal(*c)?,
        Operand::Param(i) => format!("gamma[{i}]"),
        Operand::Time => "t".into(),
        Operand::Local(k) => format!("v{k}"),
    })
}

fn expression(op: &Op) -> Result<String, CodegenError> {
    Ok(match op {
        Op::Sum(k, terms) => {
            let mut acc: Option<String> = (*k != 0.0 || terms.is_empty())
                .then(|| literal(*k))
                .transpose()?;
            for (c, o) in terms {
                let a = operand(o)?;
                let term = if c.abs() == 1.0 {
                    a
                } else {
                    format!("{} * {a}", literal(c.abs())?)
                };
                acc = Some(match (acc, *c < 0.0) {
                    (None, false) => term,
                    (None, true) => format!("-({term})"),
                    (Some(acc), false) => format!("{acc} + {term}"),
                    (Some(acc), true) => format!("{acc} - {term}"),
                });
            }
            acc.unwrap_or_else(|| "0.0".into())
        }
        Op::Product(factors) => {
            let mut parts = Vec::new();
            for (o, p) in factors {
                let a = operand(o)?;
                parts.push(if *p == 1 {
                    a
                } else {
                    format!("({})", vec![a; *p as usize].join(" * "))
                });
            }
            parts.join(" * ")
        }
        Op::Call(f, o) => {
            let a = operand(o)?;
            match f {
                Func::Sin => format!("sin({a})"),
                Func::Cos => format!("cos({a})"),
                Func::Sigmoid => format!("eqln_sigmoid({a})"),
                Func::Sech => format!("eqln_sech({a})"),
            }
        }
    })
}

fn signature(program: &Program, name: &str) -> String {
    let gamma = if program.params == 0 {
        "const double *gamma".to_string()
    } else {
        format!("const double gamma[{}]", program.params)
    };
    format!(
        "void {name}({gamma}, double t, double out[{}])",
        program.outputs.len()
    )
}

/// The header: include guard, `extern "C"` guard and the prototype.
pub fn header(program: &Program, opts: &COptions) -> String {
    let guard = format!("EQLN_{}_H", opts.name.to_uppercase());
    let mut s = String::new();
    let _ = writeln!(s, "/*");
    for l in &opts.doc {
        let _ = writeln!(s, " * {l}");
    }
    let _ = writeln!(s, " */");
    let _ = writeln!(s, "#ifndef {guard}\n#define {guard}\n");
    let _ = writeln!(s, "#ifdef __cplusplus\nextern \"C\" {{\n#endif\n");
    let _ = writeln!(s, "{};\n", signature(program, &opts.name));
    let _ = writeln!(s, "#ifdef __cplusplus\n}}\n#endif\n\n#endif /* {guard} */");
    s
}

/// The source file: the function definition, including only `<math.h>`.
pub fn source(program: &Program, opts: &COptions) -> Result<String, CodegenError> {
    if !opts
        .name
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || c == '_')
        || opts.name.starts_with(|c: char| c.is_ascii_digit())
        || opts.name.is_empty()
    {
        return Err(CodegenError::BadName(opts.name.clone()));
    }
    let mut s = String::new();
    let _ = writeln!(s, "/*");
    for l in &opts.doc {
        let _ = writeln!(s, " * {l}");
    }
    let _ = writeln!(s, " */\n#include <math.h>\n");
    // One exp per call, computed once; `static` keeps the helpers private to this file.
    if program
        .stmts
        .iter()
        .any(|op| matches!(op, Op::Call(Func::Sigmoid, _)))
    {
        let _ = writeln!(
            s,
            "static double eqln_sigmoid(double z) {{\n    if (z >= 0.0) {{\n        return 1.0 / (1.0 + exp(-z));\n    }}\n    {{\n        const double e = exp(z);\n        return e / (1.0 + e);\n    }}\n}}\n"
        );
    }
    if program
        .stmts
        .iter()
        .any(|op| matches!(op, Op::Call(Func::Sech, _)))
    {
        let _ = writeln!(
            s,
            "static double eqln_sech(double z) {{\n    const double e = exp(-fabs(z));\n    return 2.0 * e / (1.0 + e * e);\n}}\n"
        );
    }
    let _ = writeln!(s, "{} {{", signature(program, &opts.name));
    let _ = writeln!(s, "    (void)gamma;\n    (void)t;");
    for (k, op) in program.stmts.iter().enumerate() {
        let _ = writeln!(s, "    const double v{k} = {};", expression(op)?);
    }
    for (i, o) in program.outputs.iter().enumerate() {
        let _ = writeln!(s, "    out[{i}] = {};", operand(o)?);
    }
    let _ = writeln!(s, "}}");
    Ok(s)
}
