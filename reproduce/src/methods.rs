//! The methods `eqln reproduce` compares, how each is fitted on a task's training split, and
//! the predictor each leaves behind.

use std::time::Instant;

use crate::baselines::cnmp::{Cnmp, CnmpConfig, LossPoint, PAPER_LAYERS, PAPER_WIDTH};
use crate::baselines::gmr::{Gmr, GmrConfig};
use crate::baselines::gp::{Gp, GpConfig};
use crate::baselines::mlp::{mlp_config, MLP_LAYERS, MLP_MAX_RESTARTS, MLP_WIDTH};
use crate::baselines::tpgmm::{FramedConfig, FramedTpGmm, TpGmmConfig};
use crate::baselines::{Baseline, Predictor, TrainingData};
use anyhow::{Context, Result};
use eqln_core::data::{BuiltinTask, Demonstration, Task};
use eqln_core::model::Model;
use eqln_core::search::{SearchConfig, SearchSpace, UnitSet};
use eqln_core::train::{Preset, TrainConfig};
use eqln_core::units::UnitKind;
use indicatif::{MultiProgress, ProgressBar, ProgressStyle};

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
    /// One of the rivals that are not networks.
    Rival(Box<dyn Predictor + Send>),
}

impl Fitted {
    /// Predictions for every time step of `demo`, flattened like its values. TP-GMM reads the
    /// demonstration's frames and CNMP its start point, as in the paper; a demonstration
    /// without them gets NaN.
    pub fn predict_demo(&self, demo: &Demonstration) -> Vec<f64> {
        let network = |m: &Model, gamma: &[f64]| -> Vec<f64> {
            demo.time
                .iter()
                .flat_map(|&t| m.predict(gamma, t))
                .collect()
        };
        match self {
            Fitted::Network(m) => network(m, &demo.gamma),
            Fitted::TimeOnly(m) => network(m, &[]),
            Fitted::Rival(r) => r.predict_demo(demo),
        }
    }

    /// CNMP's training-loss curve.
    pub fn loss_curve(&self) -> Option<&[LossPoint]> {
        match self {
            Fitted::Rival(r) => r.loss_curve(),
            _ => None,
        }
    }

    /// The trained model, for the methods that have one.
    pub fn model(&self) -> Option<&Model> {
        match self {
            Fitted::Network(m) | Fitted::TimeOnly(m) => Some(m),
            Fitted::Rival(_) => None,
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

impl FitContext<'_> {
    /// A run of the trainers on `task`, with this context's bars.
    fn run<'t>(&'t self, task: &'t Task) -> crate::Run<'t> {
        crate::Run {
            task,
            bars: self.bars,
            quiet: self.quiet,
        }
    }
}

fn schedule(mut config: TrainConfig, ctx: &FitContext) -> TrainConfig {
    if ctx.quick {
        config.schedule.epochs = 300;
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
        let d = GmrConfig::default();
        (d.components, d.iterations)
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
    let (report, _) = ctx.trainers.train(&ctx.run(task), config)?;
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
        config.schedule.epochs = 300;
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
    let data = TrainingData::of(task);
    let default = || schedule(TrainConfig::tuned_for_task(ctx.kind), ctx);
    // The ablation and the network without γ get the MLP's cap on starts: they are measured
    // against the search, not tuned, and it keeps `--task all` inside its time budget.
    let capped = || {
        let mut c = default();
        c.restarts = c.restarts.min(MLP_MAX_RESTARTS);
        c
    };
    let fitted = match method {
        Method::TpEqln(Preset::Default) => {
            let (model, _) = ctx.trainers.search(&ctx.run(task), &search_config(ctx))?;
            Fitted::Network(model)
        }
        Method::TpEqln(Preset::Paper) => {
            let config = schedule(TrainConfig::paper_for_task(ctx.kind), ctx);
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
            let gp = Gp::fit(&data, &gp_config(ctx.quick))
                .with_context(|| format!("fitting the Gaussian process on {}", task.name))?;
            Fitted::Rival(Box::new(gp))
        }
        Method::Gmr => {
            let (components, iterations) = gmr_schedule(ctx.quick);
            let config = GmrConfig {
                components,
                iterations,
                seed: ctx.seed.unwrap_or(0),
            };
            let gmr = Gmr::fit(&data, &config)
                .with_context(|| format!("fitting GMR on {}", task.name))?;
            Fitted::Rival(Box::new(gmr))
        }
        Method::TpGmm => {
            let config = FramedConfig {
                frames: ctx.kind.tp_gmm_frames().unwrap_or_default(),
                mixture: TpGmmConfig {
                    components: gmr_schedule(ctx.quick).0,
                    ..TpGmmConfig::default()
                },
            };
            let model = FramedTpGmm::fit(&data, &config)
                .with_context(|| format!("fitting TP-GMM on {}", task.name))?;
            Fitted::Rival(Box::new(model))
        }
        Method::Cnmp => {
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
            let model =
                Cnmp::fit_with_progress(&data, &config, &mut |s| bar.set_position(s as u64))
                    .with_context(|| format!("training CNMP on {}", task.name));
            bar.finish_and_clear();
            ctx.bars.remove(&bar);
            Fitted::Rival(Box::new(model?))
        }
    };
    Ok((fitted, start.elapsed().as_secs_f64()))
}
