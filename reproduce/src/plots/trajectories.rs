//! The trajectory figure: demonstrations against each method's prediction for one training and
//! three extrapolation γ (the paper's Figs. 6–9).

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{colour, draw_legend, gamma_text, legend_line, range_of, Figure, FAMILY};
use crate::score::{distance_outside, Case, Region, Scored};
use eqln_core::data::Task;

/// The demonstrations the trajectory figure shows: the training one nearest the middle of the
/// training box, the paper's extrapolation one furthest out, and the ones of the beyond and
/// far sets furthest out and furthest from the second.
pub fn chosen_cases(task: &Task, cases: &[Case]) -> Vec<usize> {
    let normalised = |g: &[f64]| -> Vec<f64> {
        g.iter()
            .zip(&task.domain.feature_box)
            .map(|(v, f)| v / (f[1] - f[0]).max(f64::MIN_POSITIVE))
            .collect()
    };
    let apart = |a: &[f64], b: &[f64]| -> f64 {
        normalised(a)
            .iter()
            .zip(normalised(b))
            .map(|(x, y)| (x - y) * (x - y))
            .sum()
    };
    let centre: Vec<f64> = task
        .domain
        .training_box
        .iter()
        .map(|b| 0.5 * (b[0] + b[1]))
        .collect();
    let of = |r: Region| cases.iter().enumerate().filter(move |(_, c)| c.region == r);
    let mut chosen = Vec::new();
    if let Some((i, _)) = of(Region::Training)
        .min_by(|a, b| apart(&a.1.demo.gamma, &centre).total_cmp(&apart(&b.1.demo.gamma, &centre)))
    {
        chosen.push(i);
    }
    let furthest = |r: Region| {
        of(r)
            .map(|(i, c)| (i, distance_outside(&c.demo.gamma, task)))
            .fold(0.0, |m: f64, (_, d)| m.max(d))
    };
    let far_extrapolation = furthest(Region::Extrapolation);
    let extrapolation = of(Region::Extrapolation)
        .find(|(_, c)| distance_outside(&c.demo.gamma, task) >= far_extrapolation - TIE)
        .map(|(i, _)| i);
    chosen.extend(extrapolation);
    let far_beyond = furthest(Region::Beyond);
    let reference = extrapolation.map(|i| cases[i].demo.gamma.clone());
    let beyond = of(Region::Beyond)
        .filter(|(_, c)| distance_outside(&c.demo.gamma, task) >= far_beyond - TIE)
        .max_by(|a, b| match &reference {
            Some(r) => apart(&a.1.demo.gamma, r).total_cmp(&apart(&b.1.demo.gamma, r)),
            None => std::cmp::Ordering::Equal,
        })
        .map(|(i, _)| i);
    chosen.extend(beyond);
    let furthest_far = furthest(Region::Far);
    let far = of(Region::Far)
        .filter(|(_, c)| distance_outside(&c.demo.gamma, task) >= furthest_far - TIE)
        .max_by(|a, b| match &reference {
            Some(r) => apart(&a.1.demo.gamma, r).total_cmp(&apart(&b.1.demo.gamma, r)),
            None => std::cmp::Ordering::Equal,
        })
        .map(|(i, _)| i);
    chosen.extend(far);
    chosen
}

/// Distances closer than this count as equal (the grids put points symmetrically, up to
/// rounding).
const TIE: f64 = 1e-9;

/// Demonstration against predictions: one row per chosen case, one column per output.
pub(super) struct Trajectories<'a> {
    pub(super) task: &'a Task,
    pub(super) cases: &'a [Case],
    pub(super) chosen: Vec<usize>,
    pub(super) scored: Vec<&'a Scored>,
}

impl Figure for Trajectories<'_> {
    fn size(&self) -> (u32, u32) {
        let cols = self.task.outputs.len().max(1) as u32;
        // One output still gets a panel wide enough for the title.
        (
            (380 * cols).max(720) + 20,
            290 * self.chosen.len().max(1) as u32 + 50,
        )
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        root.fill(&WHITE)?;
        let title = format!("{}: demonstration (black) and predictions", self.task.name);
        let root = root.titled(&title, (FAMILY, 22))?;
        let d = self.task.outputs.len().max(1);
        let panels = root.split_evenly((self.chosen.len().max(1), d));
        for (row, &ci) in self.chosen.iter().enumerate() {
            let case = &self.cases[ci];
            let demo = &case.demo;
            let region = match case.region {
                Region::Training => "training",
                Region::Extrapolation => "extrapolation",
                Region::Beyond => "beyond the paper's range",
                Region::Far => "far beyond the paper's range",
            };
            for (o, name) in self.task.outputs.iter().enumerate() {
                let area = &panels[row * d + o];
                let truth = || demo.values.iter().skip(o).step_by(d).copied();
                let (lo, hi) = range_of(truth());
                // Predictions that leave the demonstration's range by more than its span are
                // cut at the frame, so one diverging method does not flatten the others.
                let span = hi - lo;
                let (ylo, yhi) = range_of(
                    self.scored
                        .iter()
                        .flat_map(|s| s.predictions[ci].iter().skip(o).step_by(d).copied())
                        .chain(truth())
                        .map(|v| v.clamp(lo - span, hi + span)),
                );
                let pad = 0.05 * (yhi - ylo);
                let (t0, t1) = range_of(demo.time.iter().copied());
                let caption = format!("{name}, {region} ({})", gamma_text(self.task, &demo.gamma));
                let mut chart = ChartBuilder::on(area)
                    .caption(caption, (FAMILY, 14))
                    .margin(6)
                    .x_label_area_size(28)
                    .y_label_area_size(52)
                    .build_cartesian_2d(t0..t1, ylo - pad..yhi + pad)?;
                chart
                    .configure_mesh()
                    .x_desc(self.task.time.as_str())
                    .label_style((FAMILY, 11))
                    .light_line_style(WHITE.mix(0.0))
                    .draw()?;
                let series = |values: Vec<f64>| -> Vec<(f64, f64)> {
                    demo.time
                        .iter()
                        .copied()
                        .zip(values.into_iter().map(|v| v.clamp(ylo - pad, yhi + pad)))
                        .collect()
                };
                chart
                    .draw_series(LineSeries::new(
                        series(truth().collect()),
                        BLACK.stroke_width(3),
                    ))?
                    .label("demonstration")
                    .legend(legend_line(BLACK.stroke_width(3)));
                for s in &self.scored {
                    let c = colour(s.method);
                    let v = s.predictions[ci]
                        .iter()
                        .skip(o)
                        .step_by(d)
                        .copied()
                        .collect();
                    chart
                        .draw_series(LineSeries::new(series(v), c.stroke_width(2)))?
                        .label(s.label.as_str())
                        .legend(legend_line(c.stroke_width(2)));
                }
                if row == 0 && o == 0 {
                    draw_legend(&mut chart, 10, SeriesLabelPosition::UpperLeft)?;
                }
            }
        }
        Ok(())
    }
}
