//! MSE per γ, or per distance outside the training box, with the extrapolation region shaded.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{colour, draw_legend, legend_line, range_of, Figure, FAMILY, SHADE};
use crate::score::{distance_outside, Case, Region, Scored};
use eqln_core::data::Task;

/// MSE per γ (one task parameter) or per distance outside the training box (several), with
/// the extrapolation region shaded and the edge of the paper's γ range drawn grey.
pub(super) struct MsePerGamma<'a> {
    pub(super) task: &'a Task,
    pub(super) cases: &'a [Case],
    pub(super) scored: Vec<&'a Scored>,
}

impl MsePerGamma<'_> {
    fn one_axis(&self) -> bool {
        self.task.params.len() == 1
    }

    fn x_of(&self, c: &Case) -> f64 {
        if self.one_axis() {
            c.demo.gamma[0]
        } else {
            distance_outside(&c.demo.gamma, self.task)
        }
    }

    /// Mean MSE per distinct x, in increasing x.
    fn curve(&self, s: &Scored) -> Vec<(f64, f64)> {
        let mut points: Vec<(f64, f64)> = self
            .cases
            .iter()
            .zip(&s.mse)
            .map(|(c, m)| (self.x_of(c), *m))
            .collect();
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut out: Vec<(f64, f64, usize)> = Vec::new();
        for (x, m) in points {
            match out.last_mut() {
                Some(last) if (last.0 - x).abs() <= 1e-9 * (1.0 + x.abs()) => {
                    last.1 += m;
                    last.2 += 1;
                }
                _ => out.push((x, m, 1)),
            }
        }
        out.into_iter()
            .map(|(x, m, n)| (x, (m / n as f64).max(MSE_FLOOR)))
            .collect()
    }
}

/// MSEs below this are drawn at it (a log axis has no zero): round-off of an exact law.
pub(super) const MSE_FLOOR: f64 = 1e-32;

impl Figure for MsePerGamma<'_> {
    fn size(&self) -> (u32, u32) {
        (960, 540)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        root.fill(&WHITE)?;
        let curves: Vec<Vec<(f64, f64)>> = self.scored.iter().map(|s| self.curve(s)).collect();
        let (x0, x1) = range_of(curves.iter().flatten().map(|p| p.0));
        let xpad = 0.03 * (x1 - x0);
        let (x0, x1) = (x0 - xpad, x1 + xpad);
        let (ylo, yhi) = range_of(curves.iter().flatten().map(|p| p.1.log10()));
        let (y0, y1) = (10f64.powf(ylo.floor()), 10f64.powf(yhi.ceil()));
        let (title, x_desc) = if self.one_axis() {
            (
                format!(
                    "{}: MSE per {} (shaded: extrapolation)",
                    self.task.name, self.task.params[0]
                ),
                self.task.params[0].clone(),
            )
        } else {
            (
                format!("{}: MSE per demonstration's distance outside the training box", self.task.name),
                "distance outside the training box (largest excess over any axis, in feature-box widths)".to_string(),
            )
        };
        let mut chart = ChartBuilder::on(root)
            .caption(title, (FAMILY, 20))
            .margin(12)
            .x_label_area_size(42)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, (y0..y1).log_scale())?;
        chart
            .configure_mesh()
            .x_desc(x_desc)
            .y_desc("MSE")
            .label_style((FAMILY, 13))
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .draw()?;
        // The extrapolation region, and where the paper's γ range ends.
        let (shaded, edges): (Vec<(f64, f64)>, Vec<f64>) = if self.one_axis() {
            let t = self.task.domain.training_box[0];
            let f = self.task.domain.feature_box[0];
            (vec![(x0, t[0]), (t[1], x1)], vec![f[0], f[1]])
        } else {
            let paper_edge = self
                .cases
                .iter()
                .filter(|c| c.region == Region::Extrapolation)
                .map(|c| distance_outside(&c.demo.gamma, self.task))
                .fold(0.0, f64::max);
            (vec![(0.0, x1)], vec![paper_edge])
        };
        chart.draw_series(
            shaded
                .iter()
                .map(|&(a, b)| Rectangle::new([(a, y0), (b, y1)], SHADE.mix(0.5).filled())),
        )?;
        for e in edges {
            chart.draw_series(LineSeries::new(
                vec![(e, y0), (e, y1)],
                RGBColor(150, 150, 150).stroke_width(1),
            ))?;
        }
        for (s, curve) in self.scored.iter().zip(&curves) {
            let c = colour(s.method);
            chart
                .draw_series(LineSeries::new(curve.clone(), c.stroke_width(2)))?
                .label(s.label.as_str())
                .legend(legend_line(c.stroke_width(2)));
            chart.draw_series(curve.iter().map(|&p| Circle::new(p, 3, c.filled())))?;
        }
        draw_legend(&mut chart, 12, SeriesLabelPosition::LowerRight)
    }
}
