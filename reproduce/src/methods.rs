//! The methods `eqln reproduce` compares, how each is fitted on a task's training split, and
//! the predictor each leaves behind.

use std::time::Instant;

use crate::baselines::cnmp::{Cnmp, CnmpConfig, LossPoint, PAPER_LAYERS, PAPER_WIDTH};
use crate::baselines::gmr::Gmr;
use crate::baselines::gp::{Gp, GpConfig};
use crate::baselines::mlp::{mlp_config, MLP_LAYERS, MLP_MAX_RESTARTS, MLP_WIDTH};
use crate::baselines::tpgmm::{FramedDemonstration, TpGmm, TpGmmConfig};
use anyhow::{Context, Result};
use eqln_core::data::{BuiltinTask, Demonstration, FramePoint, Split, Task};
use eqln_core::model::Model;
use eqln_core::search::{SearchConfig, SearchSpace, UnitSet};
use eqln_core::train::{Preset, TrainConfig};
use eqln_core::units::UnitKind;
use indicatif::{MultiProgress, ProgressBar, ProgressStyle};

/// The paper's TP-GMM uses 30 components (§4).
pub const GMR_COMPONENTS: usize = 30;
/// EM steps of the GMR baseline (ours).
pub const GMR_ITERATIONS: usize = 100;
/// CNMP's training steps here (ours; the paper's 3·10⁶ would take 33 minutes per task on this
/// machine): what fits `--task all` in its 50-minute budget. The loss-curve figures of
/// docs/results.md show how flat the loss is by then.
pub const CNMP_STEPS: usize = 120_000;
/// CNMP's steps under `--quick`.
const CNMP_QUICK_STEPS: usize = 300;

/// One method of the comparison.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// TP-EQLN with a preset's configuration.
    TpEqln(Preset),
    /// The paper's network (Table 2) on eqln's single-architecture schedule (at most
    /// [`MLP_MAX_RESTARTS`] starts), with the task parameters removed (Fig. 5).
    WithoutGamma,
    /// The paper's network (Table 2) on eqln's single-architecture schedule (at most
    /// [`MLP_MAX_RESTARTS`] starts) with one unit type
    /// removed from every hidden layer (§3.6).
    Ablation(UnitKind),
    /// Two tanh layers trained by the same trainer.
    Mlp,
    /// Gaussian-process regression.
    Gp,
    /// Gaussian Mixture Regression.
    Gmr,
    /// The paper's TP-GMM, given the frames of every demonstration it is scored on.
    TpGmm,
    /// The paper's CNMP, conditioned on the start point.
    Cnmp,
}

/// The unit types the activation ablation removes, with the label the report uses.
const ABLATED: [(UnitKind, &str); 4] = [
    (UnitKind::Cos, "cos"),
    (UnitKind::Sigmoid, "σ"),
    (UnitKind::Mul, "product"),
    (UnitKind::Sech, "sech"),
];

impl Method {
    /// Every method, in the order of the report.
    pub fn all() -> Vec<Method> {
        let mut v = vec![
            Method::TpEqln(Preset::Default),
            Method::TpEqln(Preset::Paper),
            Method::WithoutGamma,
        ];
        v.extend(ABLATED.iter().map(|(k, _)| Method::Ablation(*k)));
        v.extend([
            Method::Mlp,
            Method::Gp,
            Method::Gmr,
            Method::TpGmm,
            Method::Cnmp,
        ]);
        v
    }

    /// The methods run on `kind`: every one, but TP-GMM only where the task has frames
    /// ([`BuiltinTask::tp_gmm_frames`]; the toy function has none).
    pub fn all_for(kind: BuiltinTask) -> Vec<Method> {
        Method::all()
            .into_iter()
            .filter(|m| *m != Method::TpGmm || kind.tp_gmm_frames().is_some())
            .collect()
    }

    /// Whether the plots show this method (the ablations appear in the tables only).
    pub fn plotted(self) -> bool {
        !matches!(self, Method::Ablation(_))
    }

    /// Whether this is one of the comparison methods TP-EQLN (default) must beat.
    pub fn is_rival(self) -> bool {
        matches!(
            self,
            Method::WithoutGamma
                | Method::Mlp
                | Method::Gp
                | Method::Gmr
                | Method::TpGmm
                | Method::Cnmp
        )
    }

    /// The name used in tables and legends.
    pub fn label(self, quick: bool) -> String {
        match self {
            Method::TpEqln(p) => format!("TP-EQLN ({} preset)", p.name()),
            Method::WithoutGamma => "EQLN without γ".into(),
            Method::Ablation(kind) => {
                let label = ABLATED
                    .iter()
                    .find(|(k, _)| *k == kind)
                    .map_or(kind.name(), |(_, l)| l);
                format!("TP-EQLN without {label}")
            }
            Method::Mlp => format!("MLP ({MLP_LAYERS}×{MLP_WIDTH} tanh)"),
            Method::Gp => "GP (RBF, ARD)".into(),
            Method::Gmr => format!("GMR ({} components)", gmr_schedule(quick).0),
            Method::TpGmm => format!(
                "TP-GMM ({} components, given test frames)",
                gmr_schedule(quick).0
            ),
            Method::Cnmp => format!(
                "CNMP ({PAPER_LAYERS}×{PAPER_WIDTH}, {} steps)",
                cnmp_steps(quick)
            ),
        }
    }
}

/// A fitted method, ready to predict.
pub enum Fitted {
    /// A network that sees `[γ, t]`.
    Network(Model),
    /// A network that sees `t` only.
    TimeOnly(Model),
    /// A Gaussian process on `[γ, t]`.
    Gp(Box<Gp>),
    /// A Gaussian mixture on `[γ, t, outputs]`.
    Gmr(Gmr),
    /// A TP-GMM with the frames it reads from each demonstration.
    TpGmm(Box<TpGmm>, Vec<FramePoint>),
    /// A CNMP, which reads the start point of each demonstration.
    Cnmp(Box<Cnmp>),
}

impl Fitted {
    /// The prediction at task parameters `gamma` and time `t`, for the methods that need
    /// nothing but those.
    fn predict(&self, gamma: &[f64], t: f64, outputs: usize) -> Vec<f64> {
        let joined = || {
            let mut q = gamma.to_vec();
            q.push(t);
            q
        };
        match self {
            Fitted::Network(m) => m.predict(gamma, t),
            Fitted::TimeOnly(m) => m.predict(&[], t),
            Fitted::Gp(gp) => gp.predict(&joined()),
            Fitted::Gmr(gmr) => gmr.predict(&joined()),
            Fitted::TpGmm(..) | Fitted::Cnmp(_) => vec![f64::NAN; outputs],
        }
    }

    /// Predictions for every time step of `demo` (`outputs` values each), flattened like its
    /// values. TP-GMM reads the demonstration's frames and CNMP its start point, as in the
    /// paper; a demonstration without them gets NaN.
    pub fn predict_demo(&self, demo: &Demonstration, outputs: usize) -> Vec<f64> {
        let missing = || vec![f64::NAN; demo.len() * outputs];
        match self {
            Fitted::TpGmm(model, points) => {
                model.reproduce_demo(points, demo).unwrap_or_else(missing)
            }
            Fitted::Cnmp(model) => {
                if demo.is_empty() {
                    return missing();
                }
                let start = [(demo.time[0], demo.value(0, outputs))];
                model
                    .predict(&start, &demo.gamma, &demo.time)
                    .unwrap_or_else(missing)
            }
            _ => demo
                .time
                .iter()
                .flat_map(|&t| self.predict(&demo.gamma, t, outputs))
                .collect(),
        }
    }

    /// CNMP's training-loss curve.
    pub fn loss_curve(&self) -> Option<&[LossPoint]> {
        match self {
            Fitted::Cnmp(model) => Some(model.loss_curve()),
            _ => None,
        }
    }

    /// The trained model, for the methods that have one.
    pub fn model(&self) -> Option<&Model> {
        match self {
            Fitted::Network(m) | Fitted::TimeOnly(m) => Some(m),
            _ => None,
        }
    }
}

/// What a fit needs besides the task.
pub struct FitContext<'a> {
    /// The built-in task.
    pub kind: BuiltinTask,
    /// The short smoke-test schedule.
    pub quick: bool,
    /// Seed override.
    pub seed: Option<u64>,
    /// Hide progress bars.
    pub quiet: bool,
    /// Where training bars are drawn.
    pub bars: &'a MultiProgress,
    /// How TP-EQLN is trained.
    pub trainers: &'a dyn crate::Trainers,
}

fn schedule(mut config: TrainConfig, ctx: &FitContext) -> TrainConfig {
    if ctx.quick {
        config.epochs = 300;
        config.restarts = 2;
    }
    if let Some(s) = ctx.seed {
        config.seed = s;
    }
    config
}

/// GMR components and EM steps.
fn gmr_schedule(quick: bool) -> (usize, usize) {
    if quick {
        (5, 20)
    } else {
        (GMR_COMPONENTS, GMR_ITERATIONS)
    }
}

fn cnmp_steps(quick: bool) -> usize {
    if quick {
        CNMP_QUICK_STEPS
    } else {
        CNMP_STEPS
    }
}

fn gp_config(quick: bool) -> GpConfig {
    if quick {
        GpConfig {
            fit_points: 150,
            predict_points: 400,
            iterations: 30,
            ..GpConfig::default()
        }
    } else {
        GpConfig::default()
    }
}

/// The task with its task parameters removed: the network sees time only.
fn without_gamma(task: &Task) -> Task {
    let mut t = task.clone();
    t.params.clear();
    t.domain.feature_box.clear();
    t.domain.training_box.clear();
    for d in &mut t.demos {
        d.gamma.clear();
    }
    t
}

/// `[γ, t] → outputs` rows of the training demonstrations.
fn train(task: &Task, config: &TrainConfig, ctx: &FitContext) -> Result<Model> {
    let (report, _) = ctx.trainers.train(ctx.bars, task, config, ctx.quiet)?;
    Ok(report.model)
}

/// The default preset's search; with `--quick`, two small families and short schedules.
pub fn search_config(ctx: &FitContext) -> SearchConfig {
    let mut config = SearchConfig::standard();
    if ctx.quick {
        config.space = SearchSpace {
            unit_sets: vec![
                UnitSet::new(&["id", "sin", "cos", "mul"], &[[1, 1]]),
                UnitSet::new(&["id", "mul", "gauss"], &[[2, 1]]),
            ],
            l1: vec![4e-5],
            starts: 2,
        };
        config.epochs = 300;
        config.polish_iterations = vec![10, 30];
        config.term_attempts = 4;
    }
    if let Some(s) = ctx.seed {
        config.seed = s;
    }
    config
}

/// Fits `method` on the training split of `task`; returns the predictor and the seconds taken.
pub fn fit(method: Method, task: &Task, ctx: &FitContext) -> Result<(Fitted, f64)> {
    let start = Instant::now();
    let default = || schedule(TrainConfig::for_task(Preset::Default, ctx.kind), ctx);
    // The ablation and the network without γ get the MLP's cap on starts: they are measured
    // against the search, not tuned, and it keeps `--task all` inside its time budget.
    let capped = || {
        let mut c = default();
        c.restarts = c.restarts.min(MLP_MAX_RESTARTS);
        c
    };
    let fitted = match method {
        Method::TpEqln(Preset::Default) => {
            let (model, _) = ctx
                .trainers
                .search(ctx.bars, task, &search_config(ctx), ctx.quiet)?;
            Fitted::Network(model)
        }
        Method::TpEqln(preset) => {
            let config = schedule(TrainConfig::for_task(preset, ctx.kind), ctx);
            Fitted::Network(train(task, &config, ctx)?)
        }
        Method::WithoutGamma => Fitted::TimeOnly(train(&without_gamma(task), &capped(), ctx)?),
        Method::Ablation(kind) => {
            let mut config = capped();
            for layer in &mut config.hidden {
                *layer.get_mut(kind) = 0;
            }
            Fitted::Network(train(task, &config, ctx)?)
        }
        Method::Mlp => Fitted::Network(train(task, &mlp_config(&default()), ctx)?),
        Method::Gp => {
            let (x, y) = task.rows(Split::Training);
            let gp = Gp::fit(&x, &y, &gp_config(ctx.quick))
                .with_context(|| format!("fitting the Gaussian process on {}", task.name))?;
            Fitted::Gp(Box::new(gp))
        }
        Method::Gmr => {
            let (x, y) = task.rows(Split::Training);
            let (k, iterations) = gmr_schedule(ctx.quick);
            Fitted::Gmr(Gmr::fit(&x, &y, k, iterations, ctx.seed.unwrap_or(0)))
        }
        Method::TpGmm => {
            let points = ctx.kind.tp_gmm_frames().unwrap_or_default();
            let outputs = task.outputs.len();
            let framed: Vec<FramedDemonstration> = task
                .demos_in(Split::Training)
                .filter_map(|(_, demo)| FramedDemonstration::new(demo, &points, outputs))
                .collect();
            let config = TpGmmConfig {
                components: gmr_schedule(ctx.quick).0,
                ..TpGmmConfig::default()
            };
            let model = TpGmm::fit(&framed, outputs, config)
                .with_context(|| format!("fitting TP-GMM on {}", task.name))?;
            Fitted::TpGmm(Box::new(model), points)
        }
        Method::Cnmp => {
            let demos: Vec<&Demonstration> =
                task.demos_in(Split::Training).map(|(_, d)| d).collect();
            let config = CnmpConfig {
                seed: ctx.seed.unwrap_or(0),
                ..CnmpConfig::paper_network(cnmp_steps(ctx.quick))
            };
            let bar = ctx.bars.add(if ctx.quiet {
                ProgressBar::hidden()
            } else {
                ProgressBar::new(config.steps as u64)
            });
            bar.set_style(
                ProgressStyle::with_template("  CNMP {bar:30} {pos}/{len} steps {eta}")
                    .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            let model = Cnmp::fit_with_progress(&demos, task.outputs.len(), &config, &mut |s| {
                bar.set_position(s as u64)
            })
            .with_context(|| format!("training CNMP on {}", task.name));
            bar.finish_and_clear();
            ctx.bars.remove(&bar);
            Fitted::Cnmp(Box::new(model?))
        }
    };
    Ok((fitted, start.elapsed().as_secs_f64()))
}
