//! A model to finished source files: the plan, the chosen backend and the header comment with
//! the readable equations, the model's ranges, the deviation from the network measured at
//! export and the cost of a call. Used by `eqln-export`, `eqln export`, `eqln demo` and the
//! golden files of `eqln-generated`; the output is a function of the model and the options
//! only, so it is byte-identical from run to run.

use eqln_core::domain::grid_points;
use eqln_core::expr::interval::pieces_for;
use eqln_core::expr::model_dag;
use eqln_core::model::Model;

use crate::backend::Backend;
pub use crate::backend::Exported;
use crate::c::CBackend;
use crate::equations::Format;
use crate::error::CodegenError;
use crate::eval::run_function;
use crate::options::{CodeOptions, Domains, MathLib, Precision, ValidOptions};
use crate::range::prove_finite;
use crate::rust::{self, RustBackend};
use crate::schedule::{Cost, Plan};

/// Target language.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lang {
    /// One Rust file for `include!`.
    Rust,
    /// A C99 header and source file (or one header).
    C,
}

/// What to generate.
#[derive(Clone, Debug, PartialEq)]
pub struct ExportOptions {
    /// Target language.
    pub lang: Lang,
    /// Function name.
    pub name: String,
    /// Arithmetic precision.
    pub precision: Precision,
    /// Math library.
    pub math: MathLib,
    /// Also emit the first and second time derivatives.
    pub derivatives: bool,
    /// Saturate outputs to the workspace bounds.
    pub clamp: bool,
    /// C only: one header of `static inline` definitions.
    pub header_only: bool,
    /// Name of the model file, for the header comment.
    pub model_name: String,
    /// C only: the header's file name, which the source `#include`s.
    pub header_name: String,
}

impl ExportOptions {
    /// Defaults: Rust, `traj`, f64, std math, no derivatives, no clamping.
    pub fn new(lang: Lang) -> ExportOptions {
        ExportOptions {
            lang,
            name: "traj".into(),
            precision: Precision::F64,
            math: MathLib::Std,
            derivatives: false,
            clamp: false,
            header_only: false,
            model_name: "model.json".into(),
            header_name: "traj.h".into(),
        }
    }
}

/// Most scalar operations the deviation measurement spends (network and generated code
/// together): the grid gets coarser for larger models, so that export time stays linear in the
/// model's size.
pub const DEVIATION_BUDGET: usize = 50_000_000;

/// Most grid points of the deviation measurement.
const DEVIATION_POINTS: usize = 10_000;

/// The deviation of generated code from the network, measured on a grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Deviation {
    /// Largest `|generated − network| / max(1, |network|)` (infinite if some output is not
    /// finite or not a number in one but not the other).
    pub worst: f64,
    /// Grid points measured.
    pub points: usize,
    /// The first point where the deviation is not finite: γ, t, generated and network value.
    pub broken: Option<(Vec<f64>, f64, f64, f64)>,
}

/// `v` saturated as generated code with `--clamp` saturates it: into `[lo, hi]`, NaN to the
/// middle.
fn saturate(v: f64, [lo, hi]: [f64; 2]) -> f64 {
    if v.is_nan() {
        0.5 * (lo + hi)
    } else {
        v.clamp(lo, hi)
    }
}

/// Largest `|generated − network| / max(1, |network|)` over a grid of up to 10 000 points of
/// the feature box × time (training and extrapolation region; fewer points for large models,
/// see [`DEVIATION_BUDGET`]), with the generated code's own precision, math and order of
/// operations. With `clamp` (workspace bounds per output) both sides are saturated as the
/// generated code saturates its outputs.
pub fn measured_deviation(
    model: &Model,
    plan: &Plan,
    precision: Precision,
    math: MathLib,
    clamp: Option<&[[f64; 2]]>,
) -> Deviation {
    let mut region = model.domain.feature_box.clone();
    region.push(model.domain.time);
    let network: usize = model
        .networks
        .iter()
        .map(|n| n.network.params().len())
        .sum();
    let per_point = plan.direct[0].stmts.len() + 2 * network + 1;
    let budget = (DEVIATION_BUDGET / per_point.max(1)).clamp(1, DEVIATION_POINTS);
    let per_dim = pieces_for(region.len(), budget).max(2);
    let points = grid_points(&region, per_dim);
    let n = model.params.len();
    let mut worst = 0.0f64;
    let mut broken = None;
    for x in &points {
        let mut want = model.predict(&x[..n], x[n]);
        let mut got = run_function(&plan.direct[0], precision, math, &x[..n], x[n], &[]);
        if let Some(bounds) = clamp {
            for ((w, g), &b) in want.iter_mut().zip(got.iter_mut()).zip(bounds) {
                *w = saturate(*w, b);
                *g = saturate(*g, b);
            }
        }
        for (&a, &b) in want.iter().zip(&got) {
            let e = if a == b {
                0.0
            } else {
                (a - b).abs() / a.abs().max(1.0)
            };
            if e.is_finite() {
                worst = worst.max(e);
            } else {
                // A NaN or infinite deviation is the worst there is.
                worst = f64::INFINITY;
                if broken.is_none() {
                    broken = Some((x[..n].to_vec(), x[n], b, a));
                }
            }
        }
    }
    Deviation {
        worst,
        points: points.len(),
        broken,
    }
}

fn cost_text(c: Cost) -> String {
    let plural = |n: usize, word: &str| format!("{n} {word}{}", if n == 1 { "" } else { "s" });
    format!(
        "{}, {} of sin/cos/exp/tanh/sqrt",
        plural(c.arithmetic, "arithmetic operation"),
        plural(c.transcendental, "call")
    )
}

fn doc_lines(model: &Model, plan: &Plan, opts: &ExportOptions, dev: &Deviation) -> Vec<String> {
    let name = &opts.name;
    let mut inputs = model.params.clone();
    inputs.push(model.time.clone());
    let precision = match opts.precision {
        Precision::F64 => "f64",
        Precision::F32 => "f32",
    };
    let math = match opts.math {
        MathLib::Std => "the platform's math library",
        MathLib::Builtin => "built-in sin/cos/exp/sqrt (no dependency)",
    };
    let mut lines = vec![
        format!(
            "`{name}(gamma, t)`: TP-EQLN model `{}`, generated by eqln.",
            opts.model_name
        ),
        String::new(),
        format!(
            "gamma = [{}], t = {}; outputs [{}]. Arithmetic in {precision}, {math}.",
            model.params.join(", "),
            model.time,
            model.outputs.join(", ")
        ),
    ];
    for (p, [lo, hi]) in model.params.iter().zip(&model.domain.training_box) {
        lines.push(format!("- trained on {p} in [{lo}, {hi}]"));
    }
    for (p, [lo, hi]) in model.params.iter().zip(&model.domain.feature_box) {
        lines.push(format!("- feature range {p} in [{lo}, {hi}]"));
    }
    let [lo, hi] = model.domain.time;
    lines.push(format!("- time {} in [{lo}, {hi}]", model.time));
    lines.push(String::new());
    lines.push("Equations (constants rounded to 4 significant digits or recognised, terms under 1e-7 of their sum over the feature range left out):".into());
    lines.push(String::new());
    lines.push("```text".into());
    let text = crate::equations::model_equations(
        model,
        &model.input_region(),
        Some(4),
        true,
        Format::Text,
    );
    lines.extend(text.lines().map(str::to_string));
    lines.push("```".into());
    lines.push(String::new());
    lines.push(format!(
        "Max |{name} - network| / max(1, |network|) = {:.1e}, measured at export over {} grid points of the feature range x time.",
        dev.worst, dev.points
    ));
    if opts.clamp {
        lines.push("Outputs are saturated to the workspace bounds (NaN to their middle); non-finite derivatives become 0.".into());
        lines.push("So every output is finite and inside the workspace for any input, NaN and infinities included.".into());
        lines.push(
            "(The deviation above compares with the network's outputs saturated the same way.)"
                .into(),
        );
    } else {
        lines.push("Inputs are not checked: NaN or infinite gamma or t give NaN outputs, and very large ones may give".into());
        lines.push("infinite or NaN outputs; export with --clamp to saturate outputs to the workspace bounds instead.".into());
    }
    lines.push(String::new());
    lines.push("Cost per call:".into());
    let labels = ["", "_dt", "_dt2"];
    for (order, f) in plan.direct.iter().enumerate() {
        lines.push(format!(
            "- {name}{}: {}",
            labels[order],
            cost_text(f.cost())
        ));
    }
    lines.push(format!(
        "- init (once per gamma): {}",
        cost_text(plan.init.cost())
    ));
    for (order, f) in plan.staged.iter().enumerate() {
        lines.push(format!("- eval{}: {}", labels[order], cost_text(f.cost())));
    }
    lines
}

/// Proves with interval bounds that every value the generated code computes (the outputs,
/// their time derivatives if asked for, the partially evaluated functions, and every partial
/// sum and product) is finite in the target precision for every input in the feature box ×
/// time range ([`crate::range`]).
fn check_finite(model: &Model, plan: &Plan, precision: Precision) -> Result<(), CodegenError> {
    let mut region = model.domain.feature_box.clone();
    region.push(model.domain.time);
    let label = |p: Precision| match p {
        Precision::F64 => "f64",
        Precision::F32 => "f32",
    };
    match prove_finite(plan, &region, precision) {
        Ok(()) => Ok(()),
        Err(o) => Err(CodegenError::Unbounded {
            what: o.what,
            function: o.function,
            precision: label(precision),
            alternative: if precision == Precision::F32
                && prove_finite(plan, &region, Precision::F64).is_ok()
            {
                ", export with --precision f64,"
            } else {
                ""
            },
            lo: o.bound[0],
            hi: o.bound[1],
        }),
    }
}

/// Largest proven difference, as a fraction of an output's range over the feature box × time
/// range (at least 1), at which the code computes the factored form instead of the network's
/// own DAG: round-off.
const FACTORED_TOLERANCE: f64 = 1e-12;

/// The DAG the code computes: the factored form `eqln show` prints, its constants recognised
/// and no term left out, when it has
/// fewer DAG nodes than the network's (or as many, with a constant recognised) and is proven
/// equal to it to round-off ([`FACTORED_TOLERANCE`]) over the feature box × time range; the
/// network's own DAG otherwise.
pub fn code_dag(model: &Model) -> eqln_core::expr::Dag {
    use crate::equations::{
        proven_deviation, ranges, readable, sample_points, snapped, SAMPLE_POINTS,
    };
    let network = model_dag(model);
    let region = model.input_region();
    let (factored, snaps) = snapped(&readable(&network));
    let range = ranges(&network, &sample_points(&region, SAMPLE_POINTS));
    let close = proven_deviation(&factored, &region)
        .iter()
        .zip(&range)
        .all(|(b, r)| *b <= FACTORED_TOLERANCE * r.max(1.0));
    let dag = factored.to_dag(network.inputs);
    let cheaper = dag.len() < network.len() || (dag.len() == network.len() && !snaps.is_empty());
    if close && cheaper {
        dag
    } else {
        network
    }
}

/// The plan and backend options for `model`.
fn prepare(model: &Model, opts: &ExportOptions) -> Result<(Plan, ValidOptions), CodegenError> {
    let plan = Plan::new(&code_dag(model), opts.derivatives)
        .map_err(|e| CodegenError::Unsupported(e.0))?;
    if !opts.clamp {
        check_finite(model, &plan, opts.precision)?;
    }
    let domains = Domains {
        params: model.params.clone(),
        outputs: model.outputs.clone(),
        training_box: model.domain.training_box.clone(),
        feature_box: model.domain.feature_box.clone(),
        time: model.domain.time,
        workspace: model.workspace.as_ref().map(|w| {
            w.min
                .iter()
                .zip(&w.max)
                .map(|(&lo, &hi)| [lo, hi])
                .collect()
        }),
    };
    let code = CodeOptions {
        name: opts.name.clone(),
        precision: opts.precision,
        math: opts.math,
        clamp: opts.clamp,
        doc: Vec::new(),
        domains,
    }
    .validate()?;
    let clamp_bounds = code.domains.workspace.clone().filter(|_| opts.clamp);
    let dev = measured_deviation(
        model,
        &plan,
        opts.precision,
        opts.math,
        clamp_bounds.as_deref(),
    );
    // A file whose own accuracy line is not finite is never written.
    if let Some((gamma, t, got, want)) = dev.broken.clone() {
        return Err(CodegenError::Inaccurate {
            gamma,
            t,
            got,
            want,
        });
    }
    let code = code.with_doc(doc_lines(model, &plan, opts, &dev));
    Ok((plan, code))
}

/// The Rust items for `model` as tokens: what `eqln_macros::traj!` expands to, and exactly
/// what [`export`] formats for `Lang::Rust`.
pub fn rust_tokens(
    model: &Model,
    opts: &ExportOptions,
) -> Result<proc_macro2::TokenStream, CodegenError> {
    let (plan, code) = prepare(model, opts)?;
    rust::tokens(&plan, &code)
}

/// Generates the code for `model`.
pub fn export(model: &Model, opts: &ExportOptions) -> Result<Exported, CodegenError> {
    let (plan, code) = prepare(model, opts)?;
    let backend: Box<dyn Backend> = match opts.lang {
        Lang::Rust => Box::new(RustBackend),
        Lang::C => Box::new(CBackend {
            header_only: opts.header_only,
            header_name: opts.header_name.clone(),
        }),
    };
    backend.emit(&plan, &code)
}

#[cfg(test)]
mod tests {
    use super::*;
    use eqln_core::domain::{Domain, Workspace};
    use eqln_core::network::{Architecture, Network};
    use eqln_core::units::UnitCounts;

    /// y = e^(10·g) − 1 over g in `[0, hi]`.
    fn exp_model(hi: f64) -> Model {
        let arch = Architecture {
            inputs: 2,
            hidden: vec![UnitCounts {
                exp: 1,
                ..UnitCounts::default()
            }],
            outputs: 1,
        };
        let network = Network::from_params(arch, vec![10.0, 0.0, 0.0, 1.0, -1.0]).unwrap();
        let domain = Domain {
            feature_box: vec![[0.0, hi]],
            training_box: vec![[0.0, hi / 2.0]],
            time: [0.0, 1.0],
        };
        let model = Model::single(vec!["g".into()], "t", vec!["y".into()], domain, network);
        Model {
            workspace: Some(Workspace {
                min: vec![-1.0],
                max: vec![1e3],
            }),
            ..model
        }
    }

    #[test]
    fn an_exp_that_can_overflow_in_the_feature_box_needs_clamp() {
        let opts = ExportOptions::new(Lang::C);
        // e^(10·100) overflows: refused, naming the exp.
        let err = export(&exp_model(100.0), &opts).unwrap_err().to_string();
        assert!(err.contains("exp(…)") && err.contains("--clamp"), "{err}");
        // With clamped outputs the code is finite by construction.
        let clamped = ExportOptions {
            clamp: true,
            ..opts.clone()
        };
        assert!(export(&exp_model(100.0), &clamped).is_ok());
        // Over g in [0, 1] e^10 is finite: the proof goes through.
        assert!(export(&exp_model(1.0), &opts).is_ok());
        // So do the derivatives: 10 e^(10 g) and 100 e^(10 g).
        let with_derivatives = ExportOptions {
            derivatives: true,
            ..opts
        };
        assert!(export(&exp_model(1.0), &with_derivatives).is_ok());
    }
}
