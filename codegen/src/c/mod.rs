//! The C backend: C99 `void traj(const double gamma[N], double t, double out[D])`, its time
//! derivatives, the partially evaluated `traj_state` with `traj_init` / `traj_eval`, and the
//! model's domains; as a header and a source file, or one header of `static inline`
//! definitions. The source includes only `<math.h>` (std math) or `<stdint.h>` (built-in math).
//!
//! [`syntax`] spells values and statements, [`writer`] lays the text out; this file decides
//! what goes where.

pub mod syntax;
pub mod writer;

use crate::backend::{Backend, Exported};
use crate::error::CodegenError;
use crate::escape::{c_comment, c_header_name};
use crate::options::{MathLib, Precision, ValidOptions};
use crate::outline::ORDERS;
use crate::runtime::{builtin_sections, needed};
use crate::schedule::{Function, Operand, Plan};
use syntax::CSyntax;
use writer::{CWriter, Storage};

const BUILTIN_F64: &str = include_str!("../math/builtin_f64.c");
const BUILTIN_F32: &str = include_str!("../math/builtin_f32.c");

/// The generated C: a header and, unless header-only, a source file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CFiles {
    /// The header (for header-only output, everything).
    pub header: String,
    /// The source file, `None` for header-only output.
    pub source: Option<String>,
}

/// One constant table: its comment, declarator and initialiser.
struct Table {
    doc: &'static str,
    decl: String,
    value: String,
}

/// The prototypes of every function, in definition order.
struct Prototypes {
    direct: Vec<String>,
    init: String,
    staged: Vec<String>,
    domain: String,
}

impl Prototypes {
    fn new(plan: &Plan, p: &CSyntax<'_>) -> Prototypes {
        let (name, ty, dim) = (&p.opts.name, p.ty, plan.outputs());
        let gamma = if plan.params == 0 {
            format!("const {ty} *gamma")
        } else {
            format!("const {ty} gamma[{}]", plan.params)
        };
        Prototypes {
            direct: ORDERS[..plan.direct.len()]
                .iter()
                .map(|o| format!("void {}({gamma}, {ty} t, {ty} out[{dim}])", o.direct(name)))
                .collect(),
            init: format!("void {name}_init({name}_state *state, {gamma})"),
            staged: ORDERS[..plan.staged.len()]
                .iter()
                .map(|o| {
                    format!(
                        "void {name}_{}(const {name}_state *state, {ty} t, {ty} out[{dim}])",
                        o.eval
                    )
                })
                .collect(),
            domain: format!("int {name}_in_training_domain({gamma})"),
        }
    }

    fn all(&self) -> impl Iterator<Item = &String> {
        self.direct
            .iter()
            .chain([&self.init])
            .chain(&self.staged)
            .chain([&self.domain])
    }
}

fn tables(plan: &Plan, p: &CSyntax<'_>) -> Result<Vec<Table>, CodegenError> {
    let (name, d) = (&p.opts.name, &p.opts.domains);
    let n = plan.params;
    let mut tables = Vec::new();
    if n > 0 {
        tables.push(Table {
            doc: "[lo, hi] per task parameter: where the training demonstrations lie.",
            decl: format!("{name}_training_box[{n}][2]"),
            value: p.rows(&d.training_box)?,
        });
        tables.push(Table {
            doc: "[lo, hi] per task parameter: the whole feature space of the task.",
            decl: format!("{name}_feature_box[{n}][2]"),
            value: p.rows(&d.feature_box)?,
        });
    }
    tables.push(Table {
        doc: "[lo, hi] of time.",
        decl: format!("{name}_time[2]"),
        value: p.pair(d.time)?,
    });
    if let Some(ws) = &d.workspace {
        tables.push(Table {
            doc: "[lo, hi] per output: the workspace bounds of the demonstrations.",
            decl: format!("{name}_workspace[{}][2]", plan.outputs()),
            value: p.rows(ws)?,
        });
    }
    Ok(tables)
}

/// How output `i` of a function of derivative order `order` is stored from `value`.
fn store(p: &CSyntax<'_>, order: usize, i: usize, value: &str) -> Result<String, CodegenError> {
    let ws = p.opts.domains.workspace.as_deref().unwrap_or_default();
    Ok(if !p.opts.clamp {
        format!("out[{i}] = {value};")
    } else if order == 0 {
        let [lo, hi] = ws.get(i).copied().unwrap_or([0.0, 0.0]);
        format!(
            "out[{i}] = eqln_saturate({value}, {}, {});",
            p.lit(lo)?,
            p.lit(hi)?
        )
    } else {
        format!("out[{i}] = eqln_finite_or_zero({value});")
    })
}

/// The statements of `f`, then each output stored through `store`.
fn body(
    w: &mut CWriter,
    p: &CSyntax<'_>,
    f: &Function,
    store: &dyn Fn(usize, &str) -> Result<String, CodegenError>,
) -> Result<(), CodegenError> {
    for (k, op) in f.stmts.iter().enumerate() {
        w.statement(&format!("const {} v{k} =", p.ty), &p.parts(op)?);
    }
    for (i, o) in f.outputs.iter().enumerate() {
        w.line(&store(i, &p.operand(o)?)?);
    }
    Ok(())
}

/// One function definition: `(void)` for the inputs it does not read (`first` is the gamma
/// or state argument), the statements.
fn function(
    w: &mut CWriter,
    p: &CSyntax<'_>,
    (comment, storage, proto): (&str, Storage, &str),
    (f, first, order): (&Function, &str, usize),
) -> Result<(), CodegenError> {
    w.definition(comment, storage, proto, |w| {
        if !f.reads(|o| matches!(o, Operand::Param(_) | Operand::State(_))) {
            w.line(&format!("(void){first};"));
        }
        if !f.reads(|o| matches!(o, Operand::Time)) {
            w.line("(void)t;");
        }
        body(w, p, f, &|i, v| store(p, order, i, v))
    })
}

/// Every definition: helpers excluded, functions in prototype order.
fn definitions(
    w: &mut CWriter,
    plan: &Plan,
    p: &CSyntax<'_>,
    protos: &Prototypes,
    storage: Storage,
) -> Result<(), CodegenError> {
    let name = &p.opts.name;
    for (order, f) in plan.direct.iter().enumerate() {
        let comment = ORDERS[order].derivative_doc(name).unwrap_or_default();
        let head = (comment.as_str(), storage, protos.direct[order].as_str());
        function(w, p, head, (f, "gamma", order))?;
    }
    let comment = "Computes the time-independent part of every output for gamma.";
    w.definition(comment, storage, &protos.init, |w| {
        if !plan.init.reads(|o| matches!(o, Operand::Param(_))) {
            w.line("(void)gamma;");
        }
        if plan.state_len() == 0 {
            w.line(&format!("state->s[0] = {};", p.lit(0.0)?));
        }
        body(w, p, &plan.init, &|i, v| {
            Ok(format!("state->s[{i}] = {v};"))
        })
    })?;
    for (order, f) in plan.staged.iter().enumerate() {
        let comment = format!(
            "{} at time t for the gamma given to {name}_init.",
            ORDERS[order].direct(name)
        );
        let head = (comment.as_str(), storage, protos.staged[order].as_str());
        function(w, p, head, (f, "state", order))?;
    }
    w.comment("Whether gamma lies in the training box (outside it the model extrapolates).");
    w.open_definition(storage, &protos.domain);
    if plan.params == 0 {
        w.line("(void)gamma;");
    } else {
        w.line("int i;");
        w.open(&format!("for (i = 0; i < {}; i++)", plan.params));
        w.open(&format!(
            "if (!(gamma[i] >= {name}_training_box[i][0] && gamma[i] <= {name}_training_box[i][1]))"
        ));
        w.line("return 0;");
        w.close();
        w.close();
    }
    w.line("return 1;");
    w.close();
    Ok(())
}

/// The built-in math sections and the helpers the plan calls, each followed by an empty line.
fn support(
    w: &mut CWriter,
    plan: &Plan,
    p: &CSyntax<'_>,
    storage: Storage,
) -> Result<(), CodegenError> {
    let needs = needed(plan, p.opts.math);
    if p.opts.math == MathLib::Builtin {
        let text = match p.opts.precision {
            Precision::F64 => BUILTIN_F64,
            Precision::F32 => BUILTIN_F32,
        };
        let math = builtin_sections(text, "/* eqln:section", &needs);
        if !math.is_empty() {
            w.builtin_math(&math, storage);
            w.blank();
        }
    }
    p.helpers(w, &needs, storage)
}

/// The file comment: the doc lines, which hold the model's names and file name (untrusted
/// text, escaped).
fn file_comment(w: &mut CWriter, doc: &[String]) {
    w.line("/*");
    for l in doc {
        let l = c_comment(l);
        w.line(&format!(" *{}{l}", if l.is_empty() { "" } else { " " }));
    }
    w.line(" */");
}

fn includes(math: MathLib) -> &'static str {
    match math {
        MathLib::Std => "#include <math.h>",
        MathLib::Builtin => "#include <stdint.h>",
    }
}

/// The C backend: a header and a source file, or one header.
#[derive(Clone, Debug)]
pub struct CBackend {
    /// One header of `static inline` definitions instead of a header and a source.
    pub header_only: bool,
    /// The header's file name, which the source `#include`s.
    pub header_name: String,
}

impl Backend for CBackend {
    fn emit(&self, plan: &Plan, opts: &ValidOptions) -> Result<Exported, CodegenError> {
        let files = generate(plan, opts, self.header_only, &self.header_name)?;
        Ok(match files.source {
            Some(source) => Exported {
                main: source,
                header: Some(files.header),
            },
            None => Exported {
                main: files.header,
                header: None,
            },
        })
    }
}

/// The generated C for `plan`; `header_name` is what the source `#include`s.
pub fn generate(
    plan: &Plan,
    opts: &ValidOptions,
    header_only: bool,
    header_name: &str,
) -> Result<CFiles, CodegenError> {
    if !header_only {
        c_header_name(header_name)?;
    }
    let p = CSyntax::new(opts);
    let protos = Prototypes::new(plan, &p);
    let tables = tables(plan, &p)?;
    let (storage, helper_storage) = if header_only {
        (Storage::StaticInline, Storage::StaticInline)
    } else {
        (Storage::External, Storage::Static)
    };

    let parts = Parts {
        plan,
        opts,
        p: &p,
        protos: &protos,
        tables: &tables,
        storage,
        helper_storage,
    };
    let h = header(&parts, header_only)?;
    if header_only {
        return Ok(CFiles {
            header: h.finish(),
            source: None,
        });
    }

    let c = source(&parts, header_name)?;
    let (header, source) = (h.finish(), c.finish());
    let id = pair_id(&header, &source);
    Ok(CFiles {
        header: header.replace(PAIR_PLACEHOLDER, &id),
        source: Some(source.replace(PAIR_PLACEHOLDER, &id)),
    })
}

/// What both files of a C export are written from.
struct Parts<'a> {
    plan: &'a Plan,
    opts: &'a ValidOptions,
    p: &'a CSyntax<'a>,
    protos: &'a Prototypes,
    tables: &'a [Table],
    /// Of the functions the export exports.
    storage: Storage,
    /// Of the math helpers.
    helper_storage: Storage,
}

/// The header: guard, pair id, sizes, the state type, the tables' declarations and the
/// prototypes; with `header_only`, every definition too.
fn header(parts: &Parts<'_>, header_only: bool) -> Result<CWriter, CodegenError> {
    let Parts {
        plan,
        opts,
        p,
        protos,
        tables,
        ..
    } = *parts;
    let (name, ty) = (&opts.name, p.ty);
    let upper = name.to_uppercase();
    let guard = format!("EQLN_{upper}_H");
    let pair = format!("EQLN_{upper}_PAIR");
    let mut h = CWriter::new();
    file_comment(&mut h, &opts.doc);
    h.line(&format!("#ifndef {guard}"));
    h.line(&format!("#define {guard}"));
    h.blank();
    if header_only {
        h.line(includes(opts.math));
        h.blank();
    }
    if !header_only {
        h.comment(
            "Identifies this export: its source refuses to compile beside another export's header.",
        );
        h.line(&format!("#define {pair} {PAIR_PLACEHOLDER}"));
        h.blank();
    }
    for l in ["#ifdef __cplusplus", "extern \"C\" {", "#endif", ""] {
        h.line(l);
    }
    h.comment("Number of task parameters and of outputs.");
    h.line(&format!("#define {upper}_PARAMS {}", plan.params));
    h.line(&format!("#define {upper}_OUTPUTS {}", plan.outputs()));
    h.blank();
    h.line(&format!(
        "/* {name} partially evaluated on a fixed gamma: {name}_init computes every sub-expression"
    ));
    h.line(&format!(
        " * that does not depend on time once, so that {name}_eval computes only what does. */"
    ));
    h.open(&format!("typedef struct {name}_state"));
    h.line(&format!("{ty} s[{}];", plan.state_len().max(1)));
    h.close_with(&format!(" {name}_state;"));
    h.blank();
    for t in tables {
        h.comment(t.doc);
        if header_only {
            h.line(&format!("static const {ty} {} = {};", t.decl, t.value));
        } else {
            h.line(&format!("extern const {ty} {};", t.decl));
        }
    }
    h.blank();
    if header_only {
        parts.bodies(&mut h)?;
    } else {
        for proto in protos.all() {
            h.line(&format!("{proto};"));
        }
    }
    for l in ["", "#ifdef __cplusplus", "}", "#endif", ""] {
        h.line(l);
    }
    h.line(&format!("#endif /* {guard} */"));
    Ok(h)
}

/// The source: the pair check against its header, the tables' definitions, the helpers and
/// every definition.
fn source(parts: &Parts<'_>, header_name: &str) -> Result<CWriter, CodegenError> {
    let (opts, ty) = (parts.opts, parts.p.ty);
    let pair = format!("EQLN_{}_PAIR", opts.name.to_uppercase());
    let mut c = CWriter::new();
    file_comment(&mut c, &opts.doc);
    c.line(&format!("#include \"{header_name}\""));
    c.line(&format!(
        "#if !defined({pair}) || {pair} != {PAIR_PLACEHOLDER}"
    ));
    c.line(&format!(
        "#error \"{header_name} is not the header exported with this source: export both again\""
    ));
    c.line("#endif");
    c.blank();
    c.line(includes(opts.math));
    c.blank();
    for t in parts.tables {
        c.line(&format!("const {ty} {} = {};", t.decl, t.value));
    }
    c.blank();
    parts.bodies(&mut c)?;
    Ok(c)
}

impl Parts<'_> {
    /// The math helpers and every function's definition, into `w`.
    fn bodies(&self, w: &mut CWriter) -> Result<(), CodegenError> {
        support(w, self.plan, self.p, self.helper_storage)?;
        definitions(w, self.plan, self.p, self.protos, self.storage)
    }
}

/// Stands for the pair id until both files are complete (no generated text contains it).
const PAIR_PLACEHOLDER: &str = "EQLN_PAIR_ID_PLACEHOLDER";

/// The id a header and its source share: 60 bits of an FNV-1a hash of both texts (before the
/// id is filled in), as a hexadecimal literal that `#if` compares as a signed integer.
fn pair_id(header: &str, source: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in header.bytes().chain([0]).chain(source.bytes()) {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("0x{:015x}", h >> 4)
}
