//! `eqln show`: the model's equations for people, what rounding them costs, and guaranteed
//! bounds of every output over a box.

use std::io::Write;
use std::process::ExitCode;

use anyhow::{anyhow, bail, Result};
use eqln_codegen::equations::{print, Format, Names};
use eqln_core::domain::{grid_points, Interval};
use eqln_core::expr::interval::pieces_for;
use eqln_core::expr::poly::{expand, Expansion};
use eqln_core::expr::{model_dag, Dag};
use eqln_core::model::Model;

use crate::args::ShowArgs;
use crate::source::parse_ranges;

/// Grid points per check (the rounding deviation and the sampled range of --bounds).
const CHECK_POINTS: usize = 20_000;
/// Sub-boxes for --bounds.
const BOUND_CELLS: usize = 4_096;

pub fn run(args: ShowArgs) -> Result<ExitCode> {
    let format = args.format.format();
    if args.digits == Some(0) || args.digits.is_some_and(|d| d > 17) {
        bail!("--digits must be between 1 and 17");
    }
    let model = crate::export::load_model(&args.model, args.pick.as_deref())?;
    if args.pareto {
        return pareto(&model, &args, format);
    }
    let dag = model_dag(&model);
    let mut names: Vec<String> = model.params.clone();
    names.push(model.time.clone());
    let region = region(&model, &names, args.region.as_deref())?;
    let expansion = expand(&dag).map_err(|_| {
        anyhow!(
            "{}: the expanded equations would have more than {} terms",
            args.model.display(),
            eqln_core::expr::poly::MAX_TERMS
        )
    })?;
    let shown = match args.digits {
        Some(d) => expansion.rounded_over(d, &region),
        None => expansion.clone(),
    };
    let printed = print(
        &shown,
        &Names {
            inputs: names.clone(),
            outputs: model.outputs.clone(),
        },
        format,
    );
    // `eqln show … | head` closes the pipe early: a write error, which main treats as success,
    // rather than print!'s panic.
    let mut out = std::io::stdout().lock();
    write!(out, "{printed}")?;
    // Diagnostics go to stdout for text, to stderr otherwise, so LaTeX and SymPy stay clean.
    let mut notes = Vec::new();
    notes.push(format!(
        "terms: {}",
        model
            .outputs
            .iter()
            .zip(&shown.outputs)
            .map(|(n, p)| format!("{n} {}", p.len()))
            .collect::<Vec<_>>()
            .join(", ")
    ));
    if let Some(d) = args.digits {
        let (dev, n) = max_deviation(&model, &shown, &region);
        notes.push(format!(
            "rounded to {d} significant digits: max |deviation| from the network {dev:.3e} \
             ({n} grid points over {})",
            describe(&names, &region)
        ));
    }
    if args.bounds {
        notes.extend(bounds_report(&model, &dag, &names, &region));
    }
    for line in notes {
        if format == Format::Text {
            writeln!(out, "{line}")?;
        } else {
            eqln_cli::exit::tell(&line);
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// `--pareto`: every network's front, one candidate per block with its scores and equation.
fn pareto(model: &Model, args: &ShowArgs, format: Format) -> Result<ExitCode> {
    let Some(record) = model.search_record() else {
        bail!(
            "{}: the model has no Pareto front (it was not trained by the default search)",
            args.model.display()
        );
    };
    let mut out = std::io::stdout().lock();
    let inputs: Vec<String> = model.params.iter().chain([&model.time]).cloned().collect();
    writeln!(
        out,
        "selection on {} ({}); rule: {}",
        record.selection,
        if record.edge.is_empty() {
            "held-out time steps".to_string()
        } else {
            format!("{} held-out edge demonstrations", record.edge.len())
        },
        record.rule
    )?;
    if !record.levels.is_empty() {
        let faces: Vec<String> = record
            .levels
            .iter()
            .map(|f| {
                let name = inputs.get(f.param).map_or("?", String::as_str);
                format!("{name} = {} ({} demonstrations)", f.level, f.demos)
            })
            .collect();
        writeln!(
            out,
            "level check (the edge shares every level of these parameters with inner demonstrations): faces {}",
            faces.join(", ")
        )?;
    }
    for f in &record.networks {
        let names: Vec<String> = f
            .outputs
            .iter()
            .map(|&o| model.outputs[o].clone())
            .collect();
        writeln!(
            out,
            "\nnetwork for {}: {} candidates on the front of {} finalists (round-off floor {:.1e})",
            names.join(", "),
            f.front.len(),
            f.finalists,
            f.floor
        )?;
        for (k, e) in f.front.iter().enumerate() {
            let edge = e
                .edge_mse
                .map_or_else(|| "-".to_string(), |v| format!("{v:.3e}"));
            let level = e
                .level_mse
                .map_or_else(String::new, |v| format!(", level MSE {v:.3e}"));
            writeln!(
                out,
                "{} {k}: {} parameters, edge MSE {edge}{level}, time-step MSE {:.3e}, training MSE {:.3e}; {}, L1 {}, start {}",
                if k == f.picked { "*" } else { " " },
                e.complexity,
                e.steps_mse,
                e.training_mse,
                e.family,
                e.l1,
                e.start
            )?;
            let single = Model {
                outputs: names.clone(),
                networks: vec![eqln_core::model::SubNetwork {
                    outputs: (0..names.len()).collect(),
                    network: e.network_for(inputs.len()),
                }],
                ..model.clone()
            };
            match expand(&model_dag(&single)) {
                Ok(x) => {
                    let shown = x.rounded_over(args.digits.unwrap_or(3), &model.input_region());
                    let text = print(
                        &shown,
                        &Names {
                            inputs: inputs.clone(),
                            outputs: names.clone(),
                        },
                        format,
                    );
                    // Indented for text; LaTeX and SymPy stay as they would be pasted.
                    let indent = if format == Format::Text { "     " } else { "" };
                    for line in text.lines() {
                        writeln!(out, "{indent}{line}")?;
                    }
                }
                Err(_) => writeln!(out, "     (too large to expand)")?,
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// The feature box and time range, overridden by `--box`.
fn region(model: &Model, names: &[String], text: Option<&str>) -> Result<Vec<Interval>> {
    let mut r: Vec<Interval> = model.domain.feature_box.clone();
    r.push(model.domain.time);
    if let Some(text) = text {
        for (slot, given) in r.iter_mut().zip(parse_ranges("--box", text, names)?) {
            if let Some(iv) = given {
                *slot = iv;
            }
        }
    }
    Ok(r)
}

fn describe(names: &[String], region: &[Interval]) -> String {
    names
        .iter()
        .zip(region)
        .map(|(n, [lo, hi])| format!("{n} ∈ [{lo}, {hi}]"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn per_dim(dims: usize) -> usize {
    pieces_for(dims, CHECK_POINTS).max(2)
}

fn max_deviation(model: &Model, e: &Expansion, region: &[Interval]) -> (f64, usize) {
    let n = model.params.len();
    let points = grid_points(region, per_dim(region.len()));
    let mut worst = 0.0f64;
    for x in &points {
        let want = model.predict(&x[..n], x[n]);
        for (a, b) in want.iter().zip(e.output_values(x)) {
            worst = worst.max((a - b).abs());
        }
    }
    (worst, points.len())
}

fn bounds_report(model: &Model, dag: &Dag, names: &[String], region: &[Interval]) -> Vec<String> {
    let pieces = pieces_for(region.len(), BOUND_CELLS);
    let enclosure = dag.bounds_subdivided(region, pieces);
    let n = model.params.len();
    let mut sampled = vec![[f64::INFINITY, f64::NEG_INFINITY]; model.outputs.len()];
    for x in grid_points(region, per_dim(region.len())) {
        for (s, v) in sampled.iter_mut().zip(model.predict(&x[..n], x[n])) {
            s[0] = s[0].min(v);
            s[1] = s[1].max(v);
        }
    }
    let mut lines = vec![format!(
        "bounds over {} ({} sub-boxes; guaranteed):",
        describe(names, region),
        pieces.pow(region.len() as u32)
    )];
    for (o, name) in model.outputs.iter().enumerate() {
        let [lo, hi] = enclosure[o];
        let [slo, shi] = sampled[o];
        // A constant output has no sampled width to compare with: say whether the
        // enclosure is that constant instead of printing 0/0.
        let ratio = if shi > slo {
            format!("width ratio {:.3}", (hi - lo) / (shi - slo))
        } else if hi == lo {
            "constant, enclosed exactly".to_string()
        } else {
            format!("constant; enclosure width {:.3e}", hi - lo)
        };
        let mut line =
            format!("  {name} ∈ [{lo:.6}, {hi:.6}]  (sampled [{slo:.6}, {shi:.6}], {ratio})");
        if let Some(ws) = &model.workspace {
            let inside = lo >= ws.min[o] && hi <= ws.max[o];
            line.push_str(&format!(
                "  workspace [{}, {}]: {}",
                ws.min[o],
                ws.max[o],
                if inside {
                    "cannot leave it"
                } else {
                    "may leave it"
                }
            ));
        }
        lines.push(line);
    }
    lines
}
