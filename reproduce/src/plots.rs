//! The report's figures, drawn with plotters as SVG and PNG: demonstrations against each
//! method's prediction for one training and three extrapolation γ (the paper's Figs. 6–9),
//! MSE per γ with the extrapolation region shaded, the default model's Pareto fronts, and
//! CNMP's training-loss curve.
//!
//! PNG text is rendered with the DejaVu Sans font compiled into the binary, so no system font
//! is needed; both files of a figure are written atomically.

use std::path::{Path, PathBuf};
use std::sync::Once;

use crate::baselines::cnmp::LossPoint;
use anyhow::{anyhow, Context, Result};
use eqln_core::data::Task;
use eqln_core::model::{Model, SearchRecord};
use plotters::coord::Shift;
use plotters::prelude::*;

use super::methods::Method;
use super::score::{distance_outside, Case, Region, Scored};

static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
const FAMILY: &str = "sans-serif";

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // A failure shows up as a drawing error naming the figure, which is where it matters.
        let _ = plotters::style::register_font(FAMILY, FontStyle::Normal, FONT);
    });
}

/// Line colour of a plotted method.
fn colour(method: Method) -> RGBColor {
    use eqln_core::train::Preset;
    match method {
        Method::TpEqln(Preset::Default) => RGBColor(214, 39, 40),
        Method::TpEqln(Preset::Paper) => RGBColor(255, 127, 14),
        Method::WithoutGamma => RGBColor(148, 103, 189),
        Method::Mlp => RGBColor(31, 119, 180),
        Method::Gp => RGBColor(44, 160, 44),
        Method::Gmr => RGBColor(140, 86, 75),
        Method::TpGmm => RGBColor(23, 190, 207),
        Method::Cnmp => RGBColor(188, 189, 34),
        Method::Ablation(_) => RGBColor(127, 127, 127),
    }
}

const SHADE: RGBColor = RGBColor(255, 214, 214);

/// The legend's sample of a line series drawn in `style`.
fn legend_line(style: ShapeStyle) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> {
    move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style)
}

/// The series legend, framed on a translucent white background.
fn draw_legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    size: u32,
    position: SeriesLabelPosition,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    chart
        .configure_series_labels()
        .label_font((FAMILY, size))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(position)
        .draw()
}

/// A figure drawable on any plotters backend.
trait Figure {
    fn size(&self) -> (u32, u32);
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>>;
}

/// Writes `figure` to `<stem>.svg` and `<stem>.png`; returns both paths.
fn save(figure: &impl Figure, stem: &Path) -> Result<[PathBuf; 2]> {
    register_font();
    let svg = stem.with_extension("svg");
    let png = stem.with_extension("png");
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, figure.size()).into_drawing_area();
        figure
            .draw(&root)
            .and_then(|()| root.present())
            .map_err(|e| anyhow!("drawing {}: {e}", svg.display()))?;
    }
    eqln_core::atomic_file::write_atomically(&svg, |w| w.write_all(text.as_bytes()))
        .with_context(|| format!("writing {}", svg.display()))?;
    let dir = match png.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    // plotters picks the encoder from the extension, so the temporary file keeps `.png`.
    let tmp = tempfile::Builder::new()
        .prefix(".eqln-plot")
        .suffix(".png")
        .tempfile_in(&dir)
        .with_context(|| format!("creating a temporary file in {}", dir.display()))?;
    {
        let root = BitMapBackend::new(tmp.path(), figure.size()).into_drawing_area();
        figure
            .draw(&root)
            .and_then(|()| root.present())
            .map_err(|e| anyhow!("drawing {}: {e}", png.display()))?;
    }
    eqln_core::atomic_file::persist(tmp, &png)
        .with_context(|| format!("writing {}", png.display()))?;
    Ok([svg, png])
}

/// Finite values only, and a span that is never empty.
fn range_of(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if lo > hi {
        (0.0, 1.0)
    } else if hi - lo < 1e-12 * (1.0 + lo.abs()) {
        (lo - 0.5, hi + 0.5)
    } else {
        (lo, hi)
    }
}

fn gamma_text(task: &Task, gamma: &[f64]) -> String {
    task.params
        .iter()
        .zip(gamma)
        .map(|(n, g)| format!("{n}={g:.3}"))
        .collect::<Vec<_>>()
        .join(", ")
}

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
struct Trajectories<'a> {
    task: &'a Task,
    cases: &'a [Case],
    chosen: Vec<usize>,
    scored: Vec<&'a Scored>,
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

/// MSE per γ (one task parameter) or per distance outside the training box (several), with
/// the extrapolation region shaded and the edge of the paper's γ range drawn grey.
struct MsePerGamma<'a> {
    task: &'a Task,
    cases: &'a [Case],
    scored: Vec<&'a Scored>,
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
const MSE_FLOOR: f64 = 1e-32;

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

/// The default model's Pareto fronts: one panel per network, complexity against validation
/// score, the picked candidate ringed.
struct ParetoFronts<'a> {
    task: &'a Task,
    record: SearchRecord,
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
struct LossCurve<'a> {
    task: &'a Task,
    curve: &'a [LossPoint],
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

/// The task's figures: PNG file names for the report, the Pareto-front figure's empty when the
/// default model has no front and the loss curve's when CNMP was not run.
pub struct Figures {
    /// Demonstrations against predictions.
    pub trajectories: String,
    /// MSE per γ.
    pub mse: String,
    /// The default model's Pareto fronts.
    pub pareto: String,
    /// CNMP's training loss.
    pub cnmp_loss: String,
}

/// Draws the task's figures into `dir`.
pub fn draw(
    dir: &Path,
    task: &Task,
    cases: &[Case],
    scored: &[Scored],
    default: Option<&Model>,
    cnmp_curve: Option<&[LossPoint]>,
) -> Result<Figures> {
    let shown: Vec<&Scored> = scored.iter().filter(|s| s.method.plotted()).collect();
    let trajectories = Trajectories {
        task,
        cases,
        chosen: chosen_cases(task, cases),
        scored: shown.clone(),
    };
    let [_, a] = save(
        &trajectories,
        &dir.join(format!("{}-trajectories", task.name)),
    )?;
    let mse = MsePerGamma {
        task,
        cases,
        scored: shown,
    };
    let [_, b] = save(&mse, &dir.join(format!("{}-mse", task.name)))?;
    let name = |p: &Path| {
        p.file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default()
    };
    let pareto = match default.and_then(Model::search_record) {
        Some(record) => {
            let figure = ParetoFronts { task, record };
            let [_, c] = save(&figure, &dir.join(format!("{}-pareto", task.name)))?;
            name(&c)
        }
        None => String::new(),
    };
    let cnmp_loss = match cnmp_curve {
        Some(curve) if !curve.is_empty() => {
            let figure = LossCurve { task, curve };
            let [_, d] = save(&figure, &dir.join(format!("{}-cnmp-loss", task.name)))?;
            name(&d)
        }
        _ => String::new(),
    };
    Ok(Figures {
        trajectories: name(&a),
        mse: name(&b),
        pareto,
        cnmp_loss,
    })
}
