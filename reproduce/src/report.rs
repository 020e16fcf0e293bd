//! The Markdown report of `eqln reproduce` and the per-demonstration score files.

use std::fmt::Write as _;
use std::path::Path;

use crate::baselines::cnmp::LossPoint;
use anyhow::{Context, Result};
use eqln_codegen::equations::{print_readable, shown, Format, Names};
use eqln_core::data::{BuiltinTask, Task};
use eqln_core::expr::model_dag;
use eqln_core::model::Model;
use eqln_core::train::Preset;

use super::methods::{Method, CNMP_STEPS};
use super::plots::Figures;
use super::score::{distance_outside, Case, Region, Scored, BEYOND_MARGIN};
use super::structure::Finding;

/// Everything the report needs of one task.
pub struct TaskResult {
    /// The task.
    pub kind: BuiltinTask,
    /// The demonstrations scored.
    pub cases: Vec<Case>,
    /// Every method's scores, in [`Method::all`] order.
    pub scored: Vec<Scored>,
    /// The figures' file names.
    pub figures: Figures,
    /// The TP-EQLN (default preset) model.
    pub default_model: Option<Model>,
    /// Whether its equations have the generating structure.
    pub structure: Vec<Finding>,
    /// CNMP's training-loss curve.
    pub cnmp_curve: Option<Vec<LossPoint>>,
}

/// The mean loss over the second-to-last and the last fifth of a curve's points.
fn last_fifths(curve: &[LossPoint]) -> Option<[f64; 2]> {
    let k = curve.len() / 5;
    if k == 0 {
        return None;
    }
    let mean = |p: &[LossPoint]| p.iter().map(|p| p.loss).sum::<f64>() / p.len() as f64;
    let n = curve.len();
    Some([mean(&curve[n - 2 * k..n - k]), mean(&curve[n - k..])])
}

fn region_name(r: Region) -> &'static str {
    match r {
        Region::Training => "training",
        Region::Extrapolation => "extrapolation",
        Region::Beyond => "beyond",
        Region::Far => "far",
    }
}

fn sci(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.2e}")
    } else {
        format!("{v}")
    }
}

fn equation(model: &Model) -> Option<String> {
    let names = Names {
        inputs: vec!["g".into(), "t".into()],
        outputs: vec!["f".into()],
    };
    let shown = shown(&model_dag(model), &model.input_region(), Some(3), true);
    Some(
        print_readable(&shown.form, &names, Format::Text)
            .trim_end()
            .to_string(),
    )
}

fn table(out: &mut String, r: &TaskResult) {
    let phi1 = r.kind == BuiltinTask::Phi1;
    let _ = write!(
        out,
        "| method | training MSE | extrapolation MSE | beyond MSE | far MSE |"
    );
    if phi1 {
        let _ = write!(
            out,
            " highest-point error, training | extrapolation | beyond | far |"
        );
    }
    let _ = writeln!(out, " fit s |");
    let columns = if phi1 { 10 } else { 6 };
    let _ = writeln!(out, "|{}", "---|".repeat(columns));
    for s in &r.scored {
        let mse = Region::ALL.map(|g| sci(s.mean_mse(&r.cases, g)));
        let _ = write!(out, "| {} | {} |", s.label, mse.join(" | "));
        if phi1 {
            let h = Region::ALL.map(|g| sci(s.mean(&s.highest_point, &r.cases, g)));
            let _ = write!(out, " {} |", h.join(" | "));
        }
        let _ = writeln!(out, " {:.1} |", s.seconds);
    }
}

/// The sets the verdicts compare on.
const VERDICT_SETS: [Region; 3] = [Region::Extrapolation, Region::Beyond, Region::Far];

/// Whether TP-EQLN (default) has the lower mean MSE than each rival, in the paper's
/// extrapolation split, beyond it and far beyond; written out plainly either way.
fn verdict(out: &mut String, r: &TaskResult) -> (usize, usize) {
    let Some(ours) = r
        .scored
        .iter()
        .find(|s| s.method == Method::TpEqln(Preset::Default))
    else {
        return (0, 0);
    };
    let mut beaten = 0;
    let mut total = 0;
    let _ = writeln!(
        out,
        "| TP-EQLN (default) against | extrapolation MSE: theirs / ours | lower? | beyond MSE: theirs / ours | lower? | far MSE: theirs / ours | lower? |\n|---|---|---|---|---|---|---|"
    );
    for s in r.scored.iter().filter(|s| s.method.is_rival()) {
        let mut cells = Vec::new();
        for g in VERDICT_SETS {
            let (a, b) = (s.mean_mse(&r.cases, g), ours.mean_mse(&r.cases, g));
            let won = b < a;
            total += 1;
            beaten += usize::from(won);
            cells.push(format!(
                "{} / {} ({}×) | {} |",
                sci(a),
                sci(b),
                sci(a / b),
                if won { "yes" } else { "**no**" }
            ));
        }
        let _ = writeln!(out, "| {} | {}", s.label, cells.join(" "));
    }
    (beaten, total)
}

fn structure(out: &mut String, r: &TaskResult) {
    if r.structure.is_empty() {
        return;
    }
    let _ = writeln!(
        out,
        "\nRecovered structure (TP-EQLN default; the rule of each output, read at 3 significant \
         digits; measured after training, never used by it):\n\n| output | recovered? | rule: what was found | equation |\n|---|---|---|---|"
    );
    for f in &r.structure {
        let _ = writeln!(
            out,
            "| {} | {} | {} | `{}` |",
            f.output,
            if f.recovered { "yes" } else { "**no**" },
            f.note,
            f.equation
        );
    }
}

/// The schedule every method ran, as the report states it.
fn schedule(quick: bool) -> String {
    if quick {
        "`--quick` (a two-family search of 300 epochs, the trainers at 300 epochs and 2 \
         starts; GMR and TP-GMM with 5 components, GMR in 20 EM steps; the GP fitted on 150 \
         samples in 30 steps; CNMP 300 steps): a smoke test, not the paper's numbers"
            .to_string()
    } else {
        format!(
            "full (TP-EQLN default: the structure search of docs/training.md; the paper \
             preset: the Table 2 network and epochs; the ablation and the network without \
             γ: the Table 2 network and epochs with eqln's schedule and at most {starts} \
             starts; MLP 2×16 tanh on the same schedule with at most {starts} starts; GP \
             hyper-parameters by 120 Adam steps on 500 samples, conditioned on 2 000; GMR 30 \
             components, 100 EM steps; TP-GMM (§4) 30 components by EM from a time-based \
             start, frames at the beginning, the highest point and the end of Φ1–Φ3 and at \
             the beginning and end of Φ4, not run on the toy task, which has no positions to \
             put a frame at; CNMP (§4) 4×128 encoder and decoder, Adam at 1e-4, {CNMP_STEPS} \
             steps instead of the paper's 3·10⁶, each reproduction conditioned on the \
             demonstration's start point)",
            starts = crate::baselines::mlp::MLP_MAX_RESTARTS
        )
    }
}

/// One task's section: its table, verdict, structure, equation and figures; the verdict's
/// count of rivals beaten and of comparisons.
fn task_section(body: &mut String, r: &TaskResult) -> (usize, usize) {
    let _ = writeln!(body, "## {}\n", r.kind.name());
    table(body, r);
    body.push('\n');
    let (beaten, total) = verdict(body, r);
    structure(body, r);
    if let (BuiltinTask::Toy, Some(model)) = (r.kind, &r.default_model) {
        if let Some(eq) = equation(model) {
            let _ = writeln!(
                body,
                "\nLearned (TP-EQLN, default preset, 3 significant digits): `{eq}`\n\n\
                 Ground truth (§3.5, eq. 7): `{}`",
                eqln_core::data::builtin::TOY_GROUND_TRUTH
            );
        }
    }
    let _ = writeln!(
        body,
        "\n![{0} trajectories]({1})\n\n![{0} MSE per γ]({2})\n",
        r.kind.name(),
        r.figures.trajectories,
        r.figures.mse
    );
    if !r.figures.pareto.is_empty() {
        let _ = writeln!(
            body,
            "![{0} Pareto fronts of TP-EQLN default]({1})\n",
            r.kind.name(),
            r.figures.pareto
        );
    }
    if !r.figures.cnmp_loss.is_empty() {
        if let Some([before, last]) = r.cnmp_curve.as_deref().and_then(last_fifths) {
            let _ = writeln!(
                body,
                "CNMP's training loss (mean negative log-likelihood per target output, \
                 standardised units): {last:.3} over the last fifth of its steps, {before:.3} \
                 over the fifth before.\n"
            );
        }
        let _ = writeln!(
            body,
            "![{0} CNMP training loss]({1})\n",
            r.kind.name(),
            r.figures.cnmp_loss
        );
    }
    (beaten, total)
}

/// The whole report.
pub fn render(results: &[TaskResult], quick: bool, noise: &str, wall_seconds: f64) -> String {
    let mut out = String::from("# eqln reproduce\n\n");
    let _ = writeln!(
        out,
        "Schedule: {}.\n\nTraining outputs: {noise}.\n\nEvery method is fitted on the task's training \
         demonstrations only and scored on four sets: *training*, the paper's *extrapolation* \
         demonstrations (inside the paper's γ range, outside the training box), *beyond*: \
         demonstrations up to {:.0} % of the range's width further out on every axis \
         (`BuiltinTask::beyond`), and *far*: up to 100 % of the width further out, where the \
         ground truth stays inside the workspace (`BuiltinTask::far`). Scores are against the \
         noise-free ground truth. MSE is over time steps and outputs, averaged over a set's \
         demonstrations. `fit s` is the fit's wall time.\n",
        schedule(quick),
        BEYOND_MARGIN * 100.0
    );
    let mut summary = String::from(
        "## Summary: does TP-EQLN (default) have the lowest MSE?\n\n| task | extrapolation: ours | best rival | beyond: ours | best rival | far: ours | best rival | rivals beaten | structure recovered |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    let mut body = String::new();
    for r in results {
        let (beaten, total) = task_section(&mut body, r);
        let ours = r
            .scored
            .iter()
            .find(|s| s.method == Method::TpEqln(Preset::Default));
        let best = |g: Region| {
            r.scored
                .iter()
                .filter(|s| s.method.is_rival())
                .map(|s| (s.mean_mse(&r.cases, g), s.label.as_str()))
                .min_by(|a, b| a.0.total_cmp(&b.0))
                .map_or("—".to_string(), |(v, l)| format!("{} ({l})", sci(v)))
        };
        let recovered = r.structure.iter().filter(|f| f.recovered).count();
        if let Some(ours) = ours {
            let _ = writeln!(
                summary,
                "| {} | {} | {} | {} | {} | {} | {} | {beaten} of {total} | {recovered} of {} outputs |",
                r.kind.name(),
                sci(ours.mean_mse(&r.cases, Region::Extrapolation)),
                best(Region::Extrapolation),
                sci(ours.mean_mse(&r.cases, Region::Beyond)),
                best(Region::Beyond),
                sci(ours.mean_mse(&r.cases, Region::Far)),
                best(Region::Far),
                r.structure.len(),
            );
        }
    }
    out.push_str(&summary);
    let _ = writeln!(
        out,
        "\n\"Rivals beaten\" counts (rival, set) pairs, sets extrapolation, beyond and far, rivals \
         EQLN without γ, MLP, GP, GMR, TP-GMM (Φ1–Φ4) and CNMP.\n\n\
         **TP-GMM sees more than the others.** As in the paper, it is given the frames of every \
         demonstration it is scored on (the extrapolation, beyond and far ones too): the \
         motion's highest point and end, which the other methods must infer from γ. Its label \
         says so in every table.\n"
    );
    out.push_str(&body);
    let _ = writeln!(out, "Wall time: {wall_seconds:.0} s.");
    out
}

/// Writes `<task>-scores.csv`: one row per scored demonstration (its set, γ and distance
/// outside the training box), one MSE column per method.
pub fn write_scores_csv(dir: &Path, task: &Task, cases: &[Case], scored: &[Scored]) -> Result<()> {
    let path = dir.join(format!("{}-scores.csv", task.name));
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["set".to_string()];
    header.extend(task.params.iter().cloned());
    header.push("distance_outside_training_box".into());
    header.extend(scored.iter().map(|s| format!("mse {}", s.label)));
    let csv_error = |e: csv::Error| anyhow::anyhow!("formatting {}: {e}", path.display());
    w.write_record(&header).map_err(csv_error)?;
    for (i, c) in cases.iter().enumerate() {
        let mut row = vec![region_name(c.region).to_string()];
        row.extend(c.demo.gamma.iter().map(|g| g.to_string()));
        row.push(distance_outside(&c.demo.gamma, task).to_string());
        row.extend(scored.iter().map(|s| s.mse[i].to_string()));
        w.write_record(&row).map_err(csv_error)?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| anyhow::anyhow!("formatting {}: {e}", path.display()))?;
    eqln_core::atomic_file::write_atomically(&path, |out| out.write_all(&bytes))
        .with_context(|| format!("writing {}", path.display()))
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use eqln_core::units::UnitKind;

    use super::*;
    use crate::score::cases;

    /// A fake method on `cases` whose MSE in each region is `per_region` (training,
    /// extrapolation, beyond, far).
    fn fake(method: Method, cases: &[Case], per_region: [f64; 4], seconds: f64) -> Scored {
        let mse = cases
            .iter()
            .map(|c| per_region[Region::ALL.iter().position(|r| *r == c.region).unwrap()])
            .collect();
        Scored {
            method,
            label: method.label(false),
            seconds,
            predictions: vec![Vec::new(); cases.len()],
            mse,
            highest_point: vec![0.0; cases.len()],
        }
    }

    /// The toy task with TP-EQLN (default), the GP (a rival: lower than ours on the
    /// extrapolation split only) and an ablation (not a rival, and lower everywhere).
    fn result() -> TaskResult {
        let kind = BuiltinTask::Toy;
        let cases = cases(kind, &kind.task());
        let scored = vec![
            fake(
                Method::TpEqln(Preset::Default),
                &cases,
                [1e-6, 1e-5, 1e-4, 1e-3],
                2.0,
            ),
            fake(Method::Gp, &cases, [1e-7, 1e-6, 1e-3, 1e-2], 0.5),
            fake(
                Method::Ablation(UnitKind::Cos),
                &cases,
                [1e-9, 1e-9, 1e-9, 1e-9],
                1.0,
            ),
        ];
        TaskResult {
            kind,
            cases,
            scored,
            figures: Figures {
                trajectories: "toy-trajectories.png".into(),
                mse: "toy-mse.png".into(),
                pareto: String::new(),
                cnmp_loss: String::new(),
            },
            default_model: None,
            structure: Vec::new(),
            cnmp_curve: None,
        }
    }

    #[test]
    fn every_region_is_scored_by_its_own_cases() {
        let r = result();
        for (region, want) in Region::ALL.iter().zip([1e-6, 1e-5, 1e-4, 1e-3]) {
            assert!(r.cases.iter().any(|c| c.region == *region), "{region:?}");
            let mean = r.scored[0].mean_mse(&r.cases, *region);
            assert!((mean - want).abs() <= 1e-12 * want, "{region:?}: {mean:e}");
        }
    }

    #[test]
    fn the_table_has_one_row_per_method_with_its_four_scores_and_time() {
        let mut out = String::new();
        table(&mut out, &result());
        let rows: Vec<&str> = out.lines().collect();
        assert_eq!(rows.len(), 2 + 3, "{out}");
        assert_eq!(
            rows[2],
            "| TP-EQLN (default preset) | 1.00e-6 | 1.00e-5 | 1.00e-4 | 1.00e-3 | 2.0 |"
        );
        assert_eq!(
            rows[3],
            "| GP (RBF, ARD) | 1.00e-7 | 1.00e-6 | 1.00e-3 | 1.00e-2 | 0.5 |"
        );
    }

    #[test]
    fn the_verdict_counts_rivals_only_and_says_a_loss_plainly() {
        let mut out = String::new();
        let (beaten, total) = verdict(&mut out, &result());
        // The GP on three sets; the ablation is not a rival.
        assert_eq!((beaten, total), (2, 3), "{out}");
        let gp = out.lines().find(|l| l.starts_with("| GP")).unwrap();
        assert_eq!(
            gp,
            "| GP (RBF, ARD) | 1.00e-6 / 1.00e-5 (1.00e-1×) | **no** | \
             1.00e-3 / 1.00e-4 (1.00e1×) | yes | 1.00e-2 / 1.00e-3 (1.00e1×) | yes |"
        );
        assert!(!out.contains("without cos"), "{out}");
    }

    #[test]
    fn the_report_summarises_each_task_against_its_best_rival() {
        let text = render(&[result()], true, "the noise-free ground truth", 12.0);
        assert!(text.starts_with("# eqln reproduce\n"), "{text}");
        assert!(text.contains("`--quick`"), "{text}");
        assert!(
            text.contains(
                "| toy | 1.00e-5 | 1.00e-6 (GP (RBF, ARD)) | 1.00e-4 | 1.00e-3 (GP (RBF, ARD)) \
                 | 1.00e-3 | 1.00e-2 (GP (RBF, ARD)) | 2 of 3 | 0 of 0 outputs |"
            ),
            "{text}"
        );
        assert!(
            text.contains("![toy trajectories](toy-trajectories.png)"),
            "{text}"
        );
        // No front and no CNMP: neither figure is linked.
        assert!(!text.contains("Pareto fronts of"), "{text}");
        assert!(!text.contains("CNMP training loss]"), "{text}");
        assert!(text.trim_end().ends_with("Wall time: 12 s."), "{text}");
    }
}
