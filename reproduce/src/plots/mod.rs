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
use eqln_core::model::Model;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::methods::Method;
use super::score::{Case, Scored};

mod fronts;
mod mse;
mod trajectories;

use fronts::{LossCurve, ParetoFronts};
use mse::MsePerGamma;
pub use trajectories::chosen_cases;
use trajectories::Trajectories;

static FONT: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");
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
