//! The C backend: C99 `void traj(const double gamma[N], double t, double out[D])`, its time
//! derivatives, the partially evaluated `traj_state` with `traj_init` / `traj_eval`, and the
//! model's domains; as a header and a source file, or one header of `static inline`
//! definitions. The source includes only `<math.h>` (std math) or `<stdint.h>` (built-in math).

use std::fmt::Write;

use eqln_core::expr::Func;

use crate::error::CodegenError;
use crate::escape::{c_comment, c_header_name};
use crate::eval::{MathLib, Precision};
use crate::rust::{builtin_sections, check_name, literal_text, needed, CodeOptions, Needs};
use crate::schedule::{Function, Op, Operand, Plan};

const BUILTIN_F64: &str = include_str!("math/builtin_f64.c");
const BUILTIN_F32: &str = include_str!("math/builtin_f32.c");

/// Where a continued line breaks.
const LINE: usize = 96;

/// The generated C: a header and, unless header-only, a source file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CFiles {
    /// The header (for header-only output, everything).
    pub header: String,
    /// The source file, `None` for header-only output.
    pub source: Option<String>,
}

struct Printer<'a> {
    opts: &'a CodeOptions,
    ty: &'static str,
    suffix: &'static str,
}

impl Printer<'_> {
    fn lit(&self, v: f64) -> Result<String, CodegenError> {
        Ok(format!(
            "{}{}",
            literal_text(v, self.opts.precision)?,
            self.suffix
        ))
    }

    fn operand(&self, o: &Operand) -> Result<String, CodegenError> {
        Ok(match o {
            Operand::Const(c) => self.lit(*c)?,
            Operand::Param(i) => format!("gamma[{i}]"),
            Operand::Time => "t".into(),
            Operand::State(k) => format!("state->s[{k}]"),
            Operand::Local(k) => format!("v{k}"),
        })
    }

    fn math(&self, name: &str) -> String {
        match (self.opts.math, self.opts.precision) {
            (MathLib::Builtin, _) => format!("eqln_{name}"),
            (MathLib::Std, Precision::F64) => name.to_string(),
            (MathLib::Std, Precision::F32) => format!("{name}f"),
        }
    }

    fn expression(&self, op: &Op, indent: usize) -> Result<String, CodegenError> {
        let mut parts: Vec<String> = Vec::new();
        match op {
            Op::Sum(k, terms) => {
                if *k != 0.0 || terms.is_empty() {
                    parts.push(self.lit(*k)?);
                }
                for (c, o) in terms {
                    let a = self.operand(o)?;
                    let term = if c.abs() == 1.0 {
                        a
                    } else {
                        format!("{} * {a}", self.lit(c.abs())?)
                    };
                    parts.push(match (parts.is_empty(), *c < 0.0) {
                        (true, false) => term,
                        (true, true) => format!("-{term}"),
                        (false, false) => format!("+ {term}"),
                        (false, true) => format!("- {term}"),
                    });
                }
            }
            Op::Product(factors) => {
                for (o, p) in factors {
                    let a = self.operand(o)?;
                    for _ in 0..*p {
                        parts.push(if parts.is_empty() {
                            a.clone()
                        } else {
                            format!("* {a}")
                        });
                    }
                }
                if parts.is_empty() {
                    parts.push(self.lit(1.0)?);
                }
            }
            Op::Call(f, o) => {
                let a = self.operand(o)?;
                parts.push(match f {
                    Func::Sin => format!("{}({a})", self.math("sin")),
                    Func::Cos => format!("{}({a})", self.math("cos")),
                    Func::Tanh => format!("{}({a})", self.math("tanh")),
                    Func::Exp => format!("{}({a})", self.math("exp")),
                    Func::InvSqrt => format!("{} / {}({a})", self.lit(1.0)?, self.math("sqrt")),
                    Func::Sigmoid => format!("eqln_sigmoid({a})"),
                    Func::Sech => format!("eqln_sech({a})"),
                });
            }
        }
        // Continuation lines for long sums, for people reading the file.
        let mut out = String::new();
        let mut width = indent;
        for (i, p) in parts.iter().enumerate() {
            if i > 0 {
                if width + 1 + p.len() > LINE {
                    out.push('\n');
                    out.push_str(&" ".repeat(indent + 4));
                    width = indent + 4;
                } else {
                    out.push(' ');
                    width += 1;
                }
            }
            out.push_str(p);
            width += p.len();
        }
        Ok(out)
    }

    /// Statements of `f`, each output stored through `store(i, value)`.
    fn body(
        &self,
        s: &mut String,
        f: &Function,
        store: &dyn Fn(usize, String) -> Result<String, CodegenError>,
    ) -> Result<(), CodegenError> {
        for (k, op) in f.stmts.iter().enumerate() {
            let head = format!("    const {} v{k} = ", self.ty);
            let e = self.expression(op, head.len())?;
            let _ = writeln!(s, "{head}{e};");
        }
        for (i, o) in f.outputs.iter().enumerate() {
            let v = self.operand(o)?;
            let _ = writeln!(s, "    {}", store(i, v)?);
        }
        Ok(())
    }

    fn rows(&self, rows: &[[f64; 2]]) -> Result<String, CodegenError> {
        let items = rows
            .iter()
            .map(|[lo, hi]| Ok(format!("{{{}, {}}}", self.lit(*lo)?, self.lit(*hi)?)))
            .collect::<Result<Vec<_>, CodegenError>>()?;
        Ok(format!("{{{}}}", items.join(", ")))
    }
}

fn helpers(p: &Printer<'_>, needs: &Needs, storage: &str) -> Result<String, CodegenError> {
    let (ty, one, two, half, zero) = (p.ty, p.lit(1.0)?, p.lit(2.0)?, p.lit(0.5)?, p.lit(0.0)?);
    let exp = p.math("exp");
    let mut s = String::new();
    if needs.sigmoid {
        let _ = writeln!(
            s,
            "/* 1 / (1 + e^-z), evaluated so that e^... never overflows. */\n\
             {storage}{ty} eqln_sigmoid({ty} z) {{\n    if (z >= {zero}) {{\n        return {one} / ({one} + {exp}(-z));\n    }}\n    {{\n        const {ty} e = {exp}(z);\n        return e / ({one} + e);\n    }}\n}}\n"
        );
    }
    if needs.sech {
        let _ = writeln!(
            s,
            "/* 2 / (e^z + e^-z), evaluated so that e^... never overflows. */\n\
             {storage}{ty} eqln_sech({ty} z) {{\n    const {ty} e = {exp}(z < {zero} ? z : -z);\n    return {two} * e / ({one} + e * e);\n}}\n"
        );
    }
    if needs.tanh && p.opts.math == MathLib::Builtin {
        let _ = writeln!(
            s,
            "/* tanh z from one e^(-2|z|). */\n\
             {storage}{ty} eqln_tanh({ty} z) {{\n    const {ty} e = eqln_exp(-({two} * (z < {zero} ? -z : z)));\n    const {ty} r = ({one} - e) / ({one} + e);\n    return z < {zero} ? -r : r;\n}}\n"
        );
    }
    if p.opts.clamp {
        let _ = writeln!(
            s,
            "/* y limited to [lo, hi]; NaN becomes the middle of the range. */\n\
             {storage}{ty} eqln_saturate({ty} y, {ty} lo, {ty} hi) {{\n    if (y != y) {{\n        return {half} * (lo + hi);\n    }}\n    return y < lo ? lo : (y > hi ? hi : y);\n}}\n\n\
             /* y if finite, else 0. */\n\
             {storage}{ty} eqln_finite_or_zero({ty} y) {{\n    return y - y == {zero} ? y : {zero};\n}}\n"
        );
    }
    Ok(s)
}

/// The generated C for `plan`; `header_name` is what the source `#include`s.
pub fn generate(
    plan: &Plan,
    opts: &CodeOptions,
    header_only: bool,
    header_name: &str,
) -> Result<CFiles, CodegenError> {
    check_name(&opts.name)?;
    if !header_only {
        c_header_name(header_name)?;
    }
    let d = &opts.domains;
    if opts.clamp && d.workspace.is_none() {
        return Err(CodegenError::NoWorkspace);
    }
    let (ty, suffix) = match opts.precision {
        Precision::F64 => ("double", ""),
        Precision::F32 => ("float", "f"),
    };
    let p = Printer { opts, ty, suffix };
    let name = &opts.name;
    let upper = name.to_uppercase();
    let (n, dim, k) = (plan.params, plan.outputs(), plan.state_len());
    let gamma = if n == 0 {
        format!("const {ty} *gamma")
    } else {
        format!("const {ty} gamma[{n}]")
    };
    let storage = if header_only { "static inline " } else { "" };
    let helper_storage = if header_only {
        "static inline "
    } else {
        "static "
    };
    let konst = if header_only { "static const" } else { "const" };

    // Declarations: constants and prototypes.
    let suffixes = ["", "_dt", "_dt2"];
    let protos: Vec<String> = suffixes[..plan.direct.len()]
        .iter()
        .map(|suffix| format!("void {name}{suffix}({gamma}, {ty} t, {ty} out[{dim}])"))
        .collect();
    let init_proto = format!("void {name}_init({name}_state *state, {gamma})");
    let eval_protos: Vec<String> = (0..plan.staged.len())
        .map(|order| {
            format!(
                "void {name}_eval{}(const {name}_state *state, {ty} t, {ty} out[{dim}])",
                suffixes[order]
            )
        })
        .collect();
    let domain_proto = format!("int {name}_in_training_domain({gamma})");
    let mut constants: Vec<(String, String, String)> = Vec::new();
    if n > 0 {
        constants.push((
            "[lo, hi] per task parameter: where the training demonstrations lie.".into(),
            format!("{name}_training_box[{n}][2]"),
            p.rows(&d.training_box)?,
        ));
        constants.push((
            "[lo, hi] per task parameter: the whole feature space of the task.".into(),
            format!("{name}_feature_box[{n}][2]"),
            p.rows(&d.feature_box)?,
        ));
    }
    constants.push((
        "[lo, hi] of time.".into(),
        format!("{name}_time[2]"),
        format!("{{{}, {}}}", p.lit(d.time[0])?, p.lit(d.time[1])?),
    ));
    if let Some(ws) = &d.workspace {
        constants.push((
            "[lo, hi] per output: the workspace bounds of the demonstrations.".into(),
            format!("{name}_workspace[{dim}][2]"),
            p.rows(ws)?,
        ));
    }

    // Definitions.
    let mut defs = String::new();
    let store_for = |order: usize| {
        let ws = d.workspace.clone().unwrap_or_default();
        let clamp = opts.clamp;
        let p = &p;
        move |i: usize, v: String| -> Result<String, CodegenError> {
            Ok(if !clamp {
                format!("out[{i}] = {v};")
            } else if order == 0 {
                let [lo, hi] = ws.get(i).copied().unwrap_or([0.0, 0.0]);
                format!(
                    "out[{i}] = eqln_saturate({v}, {}, {});",
                    p.lit(lo)?,
                    p.lit(hi)?
                )
            } else {
                format!("out[{i}] = eqln_finite_or_zero({v});")
            })
        }
    };
    let what = [
        "",
        "First time derivative of ",
        "Second time derivative of ",
    ];
    // One definition: the prototype, `(void)` for inputs it does not read (`first` is the
    // gamma or state argument), the statements.
    let function = |defs: &mut String,
                    proto: &str,
                    f: &Function,
                    first: &str,
                    store: &dyn Fn(usize, String) -> Result<String, CodegenError>|
     -> Result<(), CodegenError> {
        let _ = writeln!(defs, "{storage}{proto} {{");
        if !f.reads(|o| matches!(o, Operand::Param(_) | Operand::State(_))) {
            let _ = writeln!(defs, "    (void){first};");
        }
        if !f.reads(|o| matches!(o, Operand::Time)) {
            let _ = writeln!(defs, "    (void)t;");
        }
        p.body(defs, f, store)?;
        let _ = writeln!(defs, "}}\n");
        Ok(())
    };
    for (order, f) in plan.direct.iter().enumerate() {
        if order > 0 {
            let _ = writeln!(
                defs,
                "/* {}{name} (exact, by symbolic differentiation). */",
                what[order]
            );
        }
        function(&mut defs, &protos[order], f, "gamma", &store_for(order))?;
    }
    let _ = writeln!(
        defs,
        "/* Computes the time-independent part of every output for gamma. */"
    );
    let _ = writeln!(defs, "{storage}{init_proto} {{");
    if !plan.init.reads(|o| matches!(o, Operand::Param(_))) {
        let _ = writeln!(defs, "    (void)gamma;");
    }
    if k == 0 {
        let _ = writeln!(defs, "    state->s[0] = {};", p.lit(0.0)?);
    }
    p.body(&mut defs, &plan.init, &|i, v| {
        Ok(format!("state->s[{i}] = {v};"))
    })?;
    let _ = writeln!(defs, "}}\n");
    for (order, f) in plan.staged.iter().enumerate() {
        let _ = writeln!(
            defs,
            "/* {name}{} at time t for the gamma given to {name}_init. */",
            suffixes[order]
        );
        function(
            &mut defs,
            &eval_protos[order],
            f,
            "state",
            &store_for(order),
        )?;
    }
    let _ = writeln!(
        defs,
        "/* Whether gamma lies in the training box (outside it the model extrapolates). */"
    );
    let _ = writeln!(defs, "{storage}{domain_proto} {{");
    if n == 0 {
        let _ = writeln!(defs, "    (void)gamma;\n    return 1;");
    } else {
        let _ = writeln!(
            defs,
            "    int i;\n    for (i = 0; i < {n}; i++) {{\n        if (!(gamma[i] >= {name}_training_box[i][0] && gamma[i] <= {name}_training_box[i][1])) {{\n            return 0;\n        }}\n    }}\n    return 1;"
        );
    }
    let _ = writeln!(defs, "}}");

    let needs = needed(plan, opts.math);
    let mut support = String::new();
    let includes = match opts.math {
        MathLib::Std => "#include <math.h>\n".to_string(),
        MathLib::Builtin => {
            let text = match opts.precision {
                Precision::F64 => BUILTIN_F64,
                Precision::F32 => BUILTIN_F32,
            };
            let mut m = builtin_sections(text, "/* eqln:section", &needs);
            if header_only {
                m = m.replace("static ", "static inline ");
            }
            support.push_str(&m);
            if !m.is_empty() {
                support.push('\n');
            }
            "#include <stdint.h>\n".to_string()
        }
    };
    support.push_str(&helpers(&p, &needs, helper_storage)?);

    let mut comment = String::from("/*\n");
    for l in &opts.doc {
        // The doc lines hold the model's names and file name: untrusted text.
        let l = c_comment(l);
        let _ = writeln!(comment, " *{}{l}", if l.is_empty() { "" } else { " " });
    }
    comment.push_str(" */\n");
    let guard = format!("EQLN_{upper}_H");
    let mut h = comment.clone();
    let _ = writeln!(h, "#ifndef {guard}\n#define {guard}\n");
    if header_only {
        h.push_str(&includes);
        h.push('\n');
    }
    let _ = writeln!(h, "#ifdef __cplusplus\nextern \"C\" {{\n#endif\n");
    let _ = writeln!(
        h,
        "/* Number of task parameters and of outputs. */\n#define {upper}_PARAMS {n}\n#define {upper}_OUTPUTS {dim}\n"
    );
    let _ = writeln!(
        h,
        "/* {name} partially evaluated on a fixed gamma: {name}_init computes every sub-expression\n * that does not depend on time once, so that {name}_eval computes only what does. */\ntypedef struct {name}_state {{\n    {ty} s[{}];\n}} {name}_state;\n",
        k.max(1)
    );
    for (doc, decl, value) in &constants {
        if header_only {
            let _ = writeln!(h, "/* {doc} */\n{konst} {ty} {decl} = {value};");
        } else {
            let _ = writeln!(h, "/* {doc} */\nextern const {ty} {decl};");
        }
    }
    h.push('\n');
    if header_only {
        h.push_str(&support);
        h.push_str(&defs);
    } else {
        for proto in protos
            .iter()
            .chain([&init_proto])
            .chain(&eval_protos)
            .chain([&domain_proto])
        {
            let _ = writeln!(h, "{proto};");
        }
    }
    let _ = writeln!(
        h,
        "\n#ifdef __cplusplus\n}}\n#endif\n\n#endif /* {guard} */"
    );
    if header_only {
        return Ok(CFiles {
            header: h,
            source: None,
        });
    }
    let mut c = comment;
    let _ = writeln!(c, "#include \"{header_name}\"\n\n{includes}");
    for (_, decl, value) in &constants {
        let _ = writeln!(c, "const {ty} {decl} = {value};");
    }
    c.push('\n');
    c.push_str(&support);
    c.push_str(&defs);
    Ok(CFiles {
        header: h,
        source: Some(c),
    })
}
