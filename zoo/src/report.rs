//! The zoo's report: one Markdown table per half (dev and test, side by side in the summary,
//! never pooled) and a scatter plot of eqln's relative far error against the best rival's.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result};
use plotters::prelude::*;

use crate::data::Design;
use crate::laws::Half;
use crate::run::{LawResult, MethodResult};

static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
const FAMILY: &str = "sans-serif";

fn sci(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.1e}")
    } else {
        "∞".into()
    }
}

/// The best rival's relative far error on a law (GP, MLP, Operon), with its name.
fn best_rival(r: &LawResult) -> Option<(&'static str, f64)> {
    let rivals: [(&'static str, Option<&MethodResult>); 3] = [
        ("GP", r.gp.as_ref()),
        ("MLP", r.mlp.as_ref()),
        ("Operon", r.operon.as_ref().map(|o| &o.picked)),
    ];
    rivals
        .into_iter()
        .filter_map(|(n, m)| m.map(|m| (n, m.far_relative)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

/// The summary numbers of one half and variant.
struct Summary {
    laws: usize,
    recovered: usize,
    operon_ran: usize,
    operon_recovered: usize,
    checked: usize,
    symbolic: usize,
    with_rival: usize,
    at_most_best_rival: usize,
    noisy_expressible: usize,
    noisy_at_floor: usize,
    median_seconds: f64,
    max_seconds: f64,
    /// Per law both recover: eqln's time to the law (its first checkpoint at the law; in
    /// files from before the checkpoints, its wall time, an upper bound) and Operon's picked
    /// seed's.
    times_to_law: Vec<(f64, f64)>,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(0.0)
}

fn summary(rows: &[&LawResult]) -> Summary {
    let seconds: Vec<f64> = rows.iter().map(|r| r.eqln.seconds).collect();
    let max_seconds = seconds.iter().copied().fold(0.0, f64::max);
    let with_rival: Vec<(&&LawResult, f64)> = rows
        .iter()
        .filter_map(|r| best_rival(r).map(|(_, v)| (r, v)))
        .collect();
    Summary {
        laws: rows.len(),
        recovered: rows.iter().filter(|r| r.eqln.recovered).count(),
        operon_ran: rows.iter().filter(|r| r.operon.is_some()).count(),
        operon_recovered: rows
            .iter()
            .filter(|r| r.operon.as_ref().is_some_and(|o| o.picked.recovered))
            .count(),
        checked: rows.iter().filter(|r| r.symbolic.is_some()).count(),
        symbolic: rows.iter().filter(|r| r.symbolic == Some(true)).count(),
        with_rival: with_rival.len(),
        // Ties at round-off count as not behind.
        at_most_best_rival: with_rival
            .iter()
            .filter(|(r, v)| r.eqln.far_relative <= v.max(crate::run::RECOVERED))
            .count(),
        noisy_expressible: rows.iter().filter(|r| r.noisy && r.expressible).count(),
        noisy_at_floor: rows
            .iter()
            .filter(|r| r.noisy && r.expressible && r.eqln.far_mse <= r.noise_variance)
            .count(),
        median_seconds: median(seconds),
        max_seconds,
        times_to_law: rows
            .iter()
            .filter(|r| r.eqln.recovered)
            .filter_map(|r| {
                let o = r.operon.as_ref()?;
                Some((
                    r.eqln_extras.seconds_to_law.unwrap_or(r.eqln.seconds),
                    o.seconds_to_law.filter(|_| o.picked.recovered)?,
                ))
            })
            .collect(),
    }
}

fn percent(a: usize, b: usize) -> String {
    if b == 0 {
        "–".into()
    } else {
        format!("{a}/{b} ({:.0} %)", 100.0 * a as f64 / b as f64)
    }
}

/// The Markdown report of `results`.
/// A variant's name in the tables: `clean` (or `noise-free`) or `noisy`, and `, sparse` for
/// the sparse design.
fn variant_name(noisy: bool, design: Design, clean: &str) -> String {
    let noise = if noisy { "noisy" } else { clean };
    match design {
        Design::Grid => noise.to_string(),
        Design::Sparse => format!("{noise}, sparse"),
    }
}

/// One summary row: a half's variant.
fn summary_row(out: &mut String, half: Half, (noisy, design): (bool, Design), s: &Summary) {
    let _ = writeln!(
        out,
        "| {} | {} | {} | {} | {} | {} | {} | {} | {:.0} s / {:.0} s | {} |",
        half.name(),
        variant_name(noisy, design, "noise-free"),
        s.laws,
        percent(s.recovered, s.laws),
        if s.checked == 0 {
            "not run".to_string()
        } else {
            percent(s.symbolic, s.checked)
        },
        if s.operon_ran == 0 {
            "not run".to_string()
        } else {
            percent(s.operon_recovered, s.operon_ran)
        },
        percent(s.at_most_best_rival, s.with_rival),
        if noisy {
            percent(s.noisy_at_floor, s.noisy_expressible)
        } else {
            "–".into()
        },
        s.median_seconds,
        s.max_seconds,
        time_to_law(s),
    );
}

/// The time-to-law cell: on the laws both recover, the medians of eqln's and Operon's times
/// to the law, and on how many eqln is within 2× of Operon.
fn time_to_law(s: &Summary) -> String {
    let t = &s.times_to_law;
    if s.operon_ran == 0 {
        return "–".into();
    }
    if t.is_empty() {
        return "no law both recover".into();
    }
    format!(
        "{} laws: {} / {}; within 2× on {}",
        t.len(),
        duration(median(t.iter().map(|p| p.0).collect())),
        duration(median(t.iter().map(|p| p.1).collect())),
        t.iter().filter(|(e, o)| *e <= 2.0 * o).count()
    )
}

/// Seconds as a reader compares them: hundredths below 1 s (a closed form's 0.33 s is not
/// 0 s, nor Operon's 0.14 s 0.1 s), tenths below 10 s, whole seconds above.
pub fn duration(seconds: f64) -> String {
    if seconds < 1.0 {
        format!("{seconds:.2} s")
    } else if seconds < 10.0 {
        format!("{seconds:.1} s")
    } else {
        format!("{seconds:.0} s")
    }
}

/// One law variant's row of its half's table.
fn law_row(out: &mut String, r: &LawResult) {
    let rel = |m: Option<&MethodResult>| m.map_or("–".into(), |m| sci(m.far_relative));
    let best = match best_rival(r) {
        Some((_, v)) if r.eqln.far_relative <= v.max(crate::run::RECOVERED) => "eqln",
        Some((name, _)) => name,
        None => "–",
    };
    let _ = writeln!(
        out,
        "| `{}` | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.1} s{} |",
        r.law,
        variant_name(r.noisy, r.design, "clean"),
        if r.expressible { "yes" } else { "no" },
        if r.eqln.recovered { "**yes**" } else { "no" },
        match r.symbolic {
            Some(true) => "yes",
            Some(false) => "no",
            None => "–",
        },
        sci(r.eqln.far_relative),
        rel(r.gp.as_ref()),
        rel(r.mlp.as_ref()),
        r.operon.as_ref().map_or("–".into(), |o| format!(
            "{} ({}/{} seeds rec.{})",
            sci(o.picked.far_relative),
            o.seeds_recovered,
            o.seeds,
            o.seconds_to_law
                .filter(|_| o.picked.recovered)
                .map_or(String::new(), |t| format!(", law at {}", duration(t)))
        )),
        best,
        r.eqln_extras.edge_score.map_or("–".into(), sci),
        r.eqln_extras.terms.map_or("–".into(), |t| t.to_string()),
        r.eqln.seconds,
        match (r.eqln_extras.stopped_early, r.eqln_extras.seconds_to_law) {
            (true, _) => " (budget)".to_string(),
            (false, Some(t)) if t < r.eqln.seconds => format!(" (law at {})", duration(t)),
            _ => String::new(),
        }
    );
}

pub fn render(results: &[LawResult], title: &str) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "# {title}\n");
    let _ = writeln!(
        out,
        "Recovered: far MSE relative to the output's variance ≤ 1e-10. SymPy: the SRBench check of \
         eqln's equations where SymPy is installed (every constant snapped to the simplest number \
         within 1e-6, π and e allowed; the difference from the law simplifies to a constant or \
         the ratio to one; `zoo/srbench.py`). Rivals on the same \
         rows: the project's GP and MLP, and Operon (the seed with the lowest training MSE of \
         those run, each given eqln's wall time on one thread, two seeds at a time; its time to the \
         law is the picked seed's first checkpoint that recovers it (after 1, 2, 4, …, 32 \
         generations, then at 1, 2, 4, 8, … s; older files have only the seconds), from \
         the run scored or from a separate timing run, `eqln-zoo operon --timing-only`). \
         eqln's time to the law is its search's first checkpoint (one after each closed form, then \
         one after every bracket) that recovers it, or its wall time where the law came only with \
         the final model (or the file predates the checkpoints); the time-to-law cell compares \
         the two on the laws both recover. Far set: task parameters up to the training \
         box's width outside it. Decisions are made on the dev half; the test half is \
         reported, never chosen on.\n"
    );
    let _ = writeln!(out, "## Summary\n");
    let _ = writeln!(
        out,
        "| half | variant | laws | eqln recovered | eqln symbolic (SymPy) | Operon recovered | far ≤ best rival | noisy: far MSE ≤ σ² (expressible) | median / max wall time | time to law, eqln / Operon (median) |"
    );
    let _ = writeln!(out, "|---|---|---|---|---|---|---|---|---|---|");
    for half in [Half::Dev, Half::Test] {
        for design in [Design::Grid, Design::Sparse] {
            for noisy in [false, true] {
                let rows: Vec<&LawResult> = results
                    .iter()
                    .filter(|r| r.half == half && r.noisy == noisy && r.design == design)
                    .collect();
                if rows.is_empty() {
                    continue;
                }
                summary_row(&mut out, half, (noisy, design), &summary(&rows));
            }
        }
    }
    for half in [Half::Dev, Half::Test] {
        let rows: Vec<&LawResult> = results.iter().filter(|r| r.half == half).collect();
        if rows.is_empty() {
            continue;
        }
        let _ = writeln!(out, "\n## The {} half\n", half.name());
        let _ = writeln!(
            out,
            "| law | variant | expressible | recovered | SymPy | far (rel.) eqln | GP | MLP | Operon | best | edge score | terms | wall time |"
        );
        let _ = writeln!(out, "|---|---|---|---|---|---|---|---|---|---|---|---|---|");
        for r in rows {
            law_row(&mut out, r);
        }
    }
    out
}

/// Writes the scatter plot of eqln's relative far error against the best rival's.
pub fn plot(results: &[LawResult], path: &Path) -> Result<()> {
    let _ = plotters::style::register_font(FAMILY, FontStyle::Normal, FONT);
    let clamp = |v: f64| v.clamp(1e-32, 1e4).log10();
    let points: Vec<(f64, f64, Half)> = results
        .iter()
        .filter(|r| !r.noisy)
        .filter_map(|r| best_rival(r).map(|(_, v)| (clamp(v), clamp(r.eqln.far_relative), r.half)))
        .collect();
    let root = BitMapBackend::new(path, (720, 640)).into_drawing_area();
    let draw = || -> std::result::Result<(), Box<dyn std::error::Error>> {
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption("far MSE / variance (log10), noise-free", (FAMILY, 20))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(-32.0..4.0, -32.0..4.0)?;
        chart
            .configure_mesh()
            .x_desc("best rival (GP, MLP, Operon)")
            .y_desc("eqln default")
            .label_style((FAMILY, 14))
            .draw()?;
        chart.draw_series(LineSeries::new(
            [(-32.0, -32.0), (4.0, 4.0)],
            BLACK.mix(0.4),
        ))?;
        for (half, colour) in [
            (Half::Dev, RGBColor(31, 119, 180)),
            (Half::Test, RGBColor(214, 39, 40)),
        ] {
            chart
                .draw_series(
                    points
                        .iter()
                        .filter(|p| p.2 == half)
                        .map(|p| Circle::new((p.0, p.1), 5, colour.filled())),
                )?
                .label(half.name())
                .legend(move |(x, y)| Circle::new((x, y), 5, colour.filled()));
        }
        chart
            .configure_series_labels()
            .label_font((FAMILY, 14))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperLeft)
            .draw()?;
        root.present()?;
        Ok(())
    };
    draw()
        .map_err(|e| anyhow::anyhow!("drawing {}: {e}", path.display()))
        .context("the zoo's plot")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::laws::Source;
    use crate::operon::OperonResult;
    use crate::run::EqlnExtras;

    fn method(far_relative: f64, seconds: f64) -> MethodResult {
        MethodResult {
            far_mse: far_relative,
            far_relative,
            recovered: far_relative <= crate::run::RECOVERED,
            seconds,
        }
    }

    /// A noise-free test-half result: eqln's far error and time, Operon's and its time to law.
    fn result(eqln: (f64, f64), operon: Option<(f64, Option<f64>)>) -> LawResult {
        LawResult {
            law: "a-law".into(),
            half: Half::Test,
            source: Source::Robot,
            formula: "γ·t".into(),
            expressible: true,
            noisy: false,
            design: Design::Grid,
            noise_variance: 0.0,
            eqln: method(eqln.0, eqln.1),
            eqln_extras: EqlnExtras {
                edge_score: None,
                terms: None,
                parameters: 0,
                stopped_early: false,
                equations: String::new(),
                sympy: None,
                seconds_to_law: None,
            },
            gp: Some(method(1e-3, 1.0)),
            mlp: None,
            operon: operon.map(|(far, law)| OperonResult {
                picked: method(far, eqln.1),
                seconds_to_law: law,
                seeds_seconds_to_law: vec![law],
                seeds_recovered: usize::from(far <= crate::run::RECOVERED),
                seeds: 1,
                seconds_per_seed: eqln.1,
                concurrent_seeds: 1,
                timed_within: None,
            }),
            symbolic: None,
        }
    }

    #[test]
    fn time_to_law_compares_only_the_laws_both_recover() {
        let rows = [
            result((1e-30, 10.0), Some((1e-14, Some(4.0)))),
            result((1e-30, 6.0), Some((1e-14, Some(4.0)))),
            // Operon misses, eqln misses, and Operon not run: none of them count.
            result((1e-30, 50.0), Some((1e-2, Some(1.0)))),
            result((1e-2, 50.0), Some((1e-14, Some(1.0)))),
            result((1e-30, 50.0), None),
        ];
        let s = summary(&rows.iter().collect::<Vec<_>>());
        assert_eq!(time_to_law(&s), "2 laws: 10 s / 4.0 s; within 2× on 1");
        assert_eq!((s.operon_ran, s.operon_recovered, s.recovered), (4, 3, 4));
        let none = summary(&[&rows[2]]);
        assert_eq!(time_to_law(&none), "no law both recover");
        assert_eq!(time_to_law(&summary(&[&rows[4]])), "–");
        let text = render(&rows, "t");
        assert!(
            text.contains("1.0e-14 (1/1 seeds rec., law at 4.0 s)"),
            "{text}"
        );
    }

    #[test]
    fn eqln_s_time_to_law_is_its_first_checkpoint_at_the_law_where_recorded() {
        let mut early = result((1e-30, 10.0), Some((1e-14, Some(4.0))));
        early.eqln_extras.seconds_to_law = Some(2.5);
        let late = result((1e-30, 6.0), Some((1e-14, Some(2.0))));
        let s = summary(&[&early, &late]);
        // 2.5 s against 4 s, and the wall time (6 s, no checkpoint recorded) against 2 s.
        assert_eq!(s.times_to_law, vec![(2.5, 4.0), (6.0, 2.0)]);
        assert_eq!(time_to_law(&s), "2 laws: 6.0 s / 4.0 s; within 2× on 1");
        let text = render(&[early], "t");
        assert!(text.contains("10.0 s (law at 2.5 s) |"), "{text}");
    }
}
