//! The default model's Pareto fronts and CNMP's training-loss curve.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::mse::MSE_FLOOR;
use super::{colour, range_of, Figure, FAMILY};
use crate::baselines::cnmp::LossPoint;
use crate::methods::Method;
use eqln_core::data::Task;
use eqln_core::model::SearchRecord;

/// The default model's Pareto fronts: one panel per network, complexity against validation
/// score, the picked candidate ringed.
pub(super) struct ParetoFronts<'a> {
    pub(super) task: &'a Task,
    pub(super) record: SearchRecord,
}

impl Figure for ParetoFronts<'_> {
    fn size(&self) -> (u32, u32) {
        (360 * self.record.networks.len().max(1) as u32, 380)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        root.fill(&WHITE)?;
        let panels = root.split_evenly((1, self.record.networks.len().max(1)));
        let red = colour(Method::TpEqln(eqln_core::train::Preset::Default));
        for (panel, f) in panels.iter().zip(&self.record.networks) {
            let names: Vec<&str> = f
                .outputs
                .iter()
                .map(|&o| self.task.outputs[o].as_str())
                .collect();
            let points: Vec<(f64, f64)> = f
                .front
                .iter()
                .map(|e| (e.complexity as f64, e.score.max(f.floor).max(MSE_FLOOR)))
                .collect();
            let (x0, x1) = range_of(points.iter().map(|p| p.0));
            let (ylo, yhi) = range_of(points.iter().map(|p| p.1.log10()));
            let (y0, y1) = (10f64.powf(ylo.floor() - 1.0), 10f64.powf(yhi.ceil() + 1.0));
            let mut chart = ChartBuilder::on(panel)
                .caption(
                    format!("{}: {}", self.task.name, names.join(", ")),
                    (FAMILY, 18),
                )
                .margin(10)
                .x_label_area_size(40)
                .y_label_area_size(62)
                .build_cartesian_2d((x0 - 1.0)..(x1 + 1.0), (y0..y1).log_scale())?;
            chart
                .configure_mesh()
                .x_desc("non-zero parameters")
                .y_desc(format!("{} MSE", self.record.score_name()))
                .label_style((FAMILY, 12))
                .y_label_formatter(&|v| format!("{v:.0e}"))
                .draw()?;
            chart.draw_series(LineSeries::new(points.clone(), red.stroke_width(1)))?;
            chart.draw_series(points.iter().map(|&p| Circle::new(p, 4, red.filled())))?;
            if let Some(&p) = points.get(f.picked) {
                chart.draw_series([Circle::new(p, 9, BLACK.stroke_width(2))])?;
            }
        }
        Ok(())
    }
}

/// CNMP's training loss against steps.
pub(super) struct LossCurve<'a> {
    pub(super) task: &'a Task,
    pub(super) curve: &'a [LossPoint],
}

impl Figure for LossCurve<'_> {
    fn size(&self) -> (u32, u32) {
        (640, 380)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        root.fill(&WHITE)?;
        let points: Vec<(f64, f64)> = self.curve.iter().map(|p| (p.step as f64, p.loss)).collect();
        let (x0, x1) = range_of(points.iter().map(|p| p.0));
        let (y0, y1) = range_of(points.iter().map(|p| p.1));
        let pad = 0.05 * (y1 - y0);
        let mut chart = ChartBuilder::on(root)
            .caption(
                format!("{}: CNMP training loss", self.task.name),
                (FAMILY, 18),
            )
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(56)
            .build_cartesian_2d(x0.min(0.0)..x1, (y0 - pad)..(y1 + pad))?;
        chart
            .configure_mesh()
            .x_desc("training steps")
            .y_desc("mean negative log-likelihood per target output")
            .label_style((FAMILY, 12))
            .x_label_formatter(&|v| format!("{v:.0}"))
            .draw()?;
        chart.draw_series(LineSeries::new(
            points,
            colour(Method::Cnmp).stroke_width(2),
        ))?;
        Ok(())
    }
}
