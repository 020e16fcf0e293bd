//! `eqln show`: the model's equations for people, what rounding them costs, and guaranteed
//! bounds of every output over a box.

use std::io::Write;
use std::process::ExitCode;

use anyhow::{anyhow, bail, Result};
use eqln_codegen::equations::{
    fewest_digits, model_equations, print, print_number, print_readable, proven_deviation, ranges,
    sample_points, sampled_deviation, shown, without_small_terms, Form, Format, Names, Num,
    Readable, Shown, Snap, SAMPLE_POINTS,
};
use eqln_core::domain::{grid_points, Interval};
use eqln_core::expr::interval::{pieces_for, BOUND_CELLS};
use eqln_core::expr::poly::{expand, Expansion};
use eqln_core::expr::{model_dag, Dag};
use eqln_core::model::Model;

use crate::args::{Digits, ShowArgs};
use crate::source::parse_ranges;

/// Grid points per check (the rounding deviation and the sampled range of --bounds).
const CHECK_POINTS: usize = 20_000;

pub fn run(args: ShowArgs) -> Result<ExitCode> {
    let format = args.format.format();
    if !(args.tolerance > 0.0 && args.tolerance < 1.0) {
        bail!(
            "--tolerance {}: must be a fraction of each output's range, above 0 and below 1",
            args.tolerance
        );
    }
    let model = crate::export::load_model(&args.model, args.pick.as_deref())?;
    if args.pareto {
        return pareto(&model, &args, format);
    }
    let dag = model_dag(&model);
    let mut names: Vec<String> = model.params.clone();
    names.push(model.time.clone());
    let region = region(&model, &names, args.region.as_deref())?;
    let printing = Names {
        inputs: names.clone(),
        outputs: model.outputs.clone(),
    };
    let mut notes = Vec::new();
    let printed = if args.expanded {
        expanded(&args, &model, &dag, &region, &printing, format, &mut notes)?
    } else {
        factored(&args, &dag, &region, &printing, format, &mut notes)
    };
    // `eqln show … | head` closes the pipe early: a write error, which main treats as success,
    // rather than print!'s panic.
    let mut out = std::io::stdout().lock();
    write!(out, "{printed}")?;
    if args.bounds {
        notes.extend(bounds_report(&model, &dag, &names, &region));
    }
    // Diagnostics go to stdout for text, to stderr otherwise, so LaTeX and SymPy stay clean.
    for line in notes {
        if format == Format::Text {
            writeln!(out, "{line}")?;
        } else {
            eqln_cli::exit::tell(&line);
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// The factored equations (the default), with notes on what was recognised and what rounding
/// costs.
fn factored(
    args: &ShowArgs,
    dag: &Dag,
    region: &[Interval],
    names: &Names,
    format: Format,
    notes: &mut Vec<String>,
) -> String {
    let fixed = match args.digits {
        Some(Digits::Fixed(d)) => Some(d),
        _ => None,
    };
    let Shown { form, snaps } = shown(dag, region, fixed, !args.no_snap);
    let points = sample_points(region, SAMPLE_POINTS);
    let range = ranges(dag, &points);
    let (form, proof) = match args.digits {
        Some(Digits::Auto) => {
            let tolerance: Vec<f64> = range.iter().map(|r| args.tolerance * r).collect();
            // Terms far below what the tolerance lets show are left out first.
            let form = without_small_terms(&form, &points, args.tolerance * 1e-3);
            let (form, digits, bound) = fewest_digits(&form, region, &tolerance);
            notes.push(format!(
                "digits chosen per constant (--digits auto): {}",
                if digits.is_empty() {
                    "no constant to round".to_string()
                } else {
                    digits
                        .iter()
                        .map(usize::to_string)
                        .collect::<Vec<_>>()
                        .join(" ")
                }
            ));
            (form, Some((bound, tolerance)))
        }
        _ => (form, None),
    };
    notes.extend(size_notes(&form, dag, names));
    notes.extend(snap_note(&snaps));
    let place = describe(&names.inputs, region);
    if let Some(d) = fixed {
        notes.extend(rounding_report(
            d, &form, dag, region, &range, names, &place,
        ));
    }
    if let Some((bound, tolerance)) = proof {
        notes.extend(proof_report(
            args.tolerance,
            &bound,
            &tolerance,
            names,
            &place,
        ));
    }
    print_readable(&form, names, format)
}

/// The terms of every output, and the printed size against the DAG's.
fn size_notes(form: &Readable, dag: &Dag, names: &Names) -> [String; 2] {
    let terms = names
        .outputs
        .iter()
        .zip(&form.outputs)
        .map(|(n, f)| format!("{n} {}", top_terms(f)))
        .collect::<Vec<_>>()
        .join(", ");
    let size = print_readable(form, names, Format::Text).chars().count();
    [
        format!("terms: {terms}"),
        format!(
            "size: {size} characters printed for {} DAG nodes ({:.1} per node)",
            dag.len(),
            size as f64 / dag.len().max(1) as f64
        ),
    ]
}

/// The recognised constants, one entry per constant with every number taken for it.
fn snap_note(snaps: &[Snap]) -> Option<String> {
    if snaps.is_empty() {
        return None;
    }
    let mut grouped: Vec<(String, Vec<f64>)> = Vec::new();
    for s in snaps {
        let name = constant_text(s);
        match grouped.iter_mut().find(|(n, _)| *n == name) {
            Some((_, was)) => was.push(s.was),
            None => grouped.push((name, vec![s.was])),
        }
    }
    let list: Vec<String> = grouped
        .iter()
        .map(|(name, was)| {
            let was: Vec<String> = was.iter().map(f64::to_string).collect();
            format!("{name} (was {})", was.join(", "))
        })
        .collect();
    Some(format!(
        "recognised constants (equal to round-off; --no-snap prints them as computed): {}",
        list.join("; ")
    ))
}

/// `--digits N`: per output, the largest deviation on a grid and the proven bound.
fn rounding_report(
    digits: usize,
    form: &Readable,
    dag: &Dag,
    region: &[Interval],
    range: &[f64],
    names: &Names,
    place: &str,
) -> Vec<String> {
    let grid = grid_points(region, per_dim(region.len()));
    let dev = sampled_deviation(form, dag, &grid);
    let bound = proven_deviation(form, region);
    let mut lines = vec![format!(
        "rounded to {digits} significant digits: |deviation| from the network over {place} \
         (largest at {} grid points; proven bound):",
        grid.len()
    )];
    for (o, name) in names.outputs.iter().enumerate() {
        lines.push(format!(
            "  {name}: {:.3e} ({:.1e} of its range); proven ≤ {:.3e} ({:.1e} of its range)",
            dev[o],
            dev[o] / range[o],
            bound[o],
            bound[o] / range[o],
        ));
    }
    lines
}

/// `--digits auto`: per output, the proven bound against its tolerance.
fn proof_report(
    fraction: f64,
    bound: &[f64],
    tolerance: &[f64],
    names: &Names,
    place: &str,
) -> Vec<String> {
    let mut lines = vec![format!(
        "proven over {place}: |deviation| from the network within {fraction} of each output's range"
    )];
    for ((name, b), tol) in names.outputs.iter().zip(bound).zip(tolerance) {
        if *tol <= f64::MIN_POSITIVE {
            // An output that is 0 over the box has no range to be a fraction of.
            lines.push(format!(
                "  {name}: ≤ {b:.3e} (the output is 0 over the box)"
            ));
        } else {
            let verdict = if b <= tol {
                ""
            } else {
                ": NOT within the tolerance"
            };
            lines.push(format!(
                "  {name}: ≤ {b:.3e} (tolerance {tol:.3e}){verdict}"
            ));
        }
    }
    lines
}

/// A recognised constant as text prints it.
fn constant_text(s: &Snap) -> String {
    print_number(
        Num::new(s.value).printed_as(s.value, Some(s.known)),
        Format::Text,
    )
}

/// Additive terms at the top of an output.
fn top_terms(f: &Form) -> usize {
    match f {
        Form::Sum(ts) => ts.iter().filter(|t| !t.prints_as_zero()).count(),
        Form::Num(n) if n.value == 0.0 => 0,
        _ => 1,
    }
}

/// `--expanded`: the paper's eq. 8 form, every product of sums multiplied out.
fn expanded(
    args: &ShowArgs,
    model: &Model,
    dag: &Dag,
    region: &[Interval],
    names: &Names,
    format: Format,
    notes: &mut Vec<String>,
) -> Result<String> {
    let expansion = expand(dag).map_err(|_| {
        anyhow!(
            "{}: the expanded equations would have more than {} terms",
            args.model.display(),
            eqln_core::expr::poly::MAX_TERMS
        )
    })?;
    let digits = match args.digits {
        Some(Digits::Fixed(d)) => Some(d),
        Some(Digits::Auto) => bail!("--digits auto works on the factored form; drop --expanded"),
        None => None,
    };
    let shown = match digits {
        Some(d) => expansion.rounded_over(d, region),
        None => expansion.clone(),
    };
    let printed = print(&shown, names, format);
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
    if let Some(d) = digits {
        let (dev, n) = max_deviation(model, &shown, region);
        notes.push(format!(
            "rounded to {d} significant digits: max |deviation| from the network {dev:.3e} \
             ({n} grid points over {})",
            describe(&names.inputs, region)
        ));
    }
    Ok(printed)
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
        match (record.selection.as_str(), record.edge.len()) {
            (_, 0) => "held-out time steps".to_string(),
            ("vertices", n) => format!(
                "{n} hull vertices held out one at a time, refitted on the rest; the worst, or the held-out time steps where larger"
            ),
            (_, n) => format!("{n} held-out edge demonstrations"),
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
            let check = if record.selection == "vertices" {
                "vertex-fold"
            } else {
                "level"
            };
            let level = e
                .level_mse
                .map_or_else(String::new, |v| format!(", {check} MSE {v:.3e}"));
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
            let digits = match args.digits {
                Some(Digits::Fixed(d)) => d,
                _ => 3,
            };
            let text = model_equations(
                &model.candidate(f, e),
                &model.input_region(),
                Some(digits),
                !args.no_snap,
                format,
            );
            // Indented for text; LaTeX and SymPy stay as they would be pasted.
            let indent = if format == Format::Text { "     " } else { "" };
            for line in text.lines() {
                writeln!(out, "{indent}{line}")?;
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
