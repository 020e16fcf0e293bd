//! The methods `eqln reproduce` compares, how each is fitted on a task's training split, and
//! the predictor each leaves behind.

use std::time::Instant;

use anyhow::{Context, Result};
use eqln_core::baselines::gmr::Gmr;
use eqln_core::baselines::gp::{Gp, GpConfig};
use eqln_core::baselines::mlp::{mlp_config, MLP_LAYERS, MLP_WIDTH};
use eqln_core::data::{BuiltinTask, Demonstration, Split, Task};
use eqln_core::model::Model;
use eqln_core::search::{SearchConfig, SearchSpace, UnitSet};
use eqln_core::train::{Preset, TrainConfig};
use eqln_core::units::UnitKind;
use indicatif::MultiProgress;

/// The paper's TP-GMM uses 30 components (§4).
pub const GMR_COMPONENTS: usize = 30;
/// EM steps of the GMR baseline (ours).
pub const GMR_ITERATIONS: usize = 100;

/// One method of the comparison.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// TP-EQLN with a preset's configuration.
    TpEqln(Preset),
    /// The paper's network (Table 2) on eqln's single-architecture schedule, with the task
    /// parameters removed (Fig. 5).
    WithoutGamma,
    /// The paper's network (Table 2) on eqln's single-architecture schedule with one unit type
    /// removed from every hidden layer (§3.6).
    Ablation(UnitKind),
    /// Two tanh layers trained by the same trainer.
    Mlp,
    /// Gaussian-process regression.
    Gp,
    /// Gaussian Mixture Regression.
    Gmr,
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
        v.extend([Method::Mlp, Method::Gp, Method::Gmr]);
        v
    }

    /// Whether the plots show this method (the ablations appear in the tables only).
    pub fn plotted(self) -> bool {
        !matches!(self, Method::Ablation(_))
    }

    /// Whether this is one of the comparison methods TP-EQLN (default) must beat.
    pub fn is_rival(self) -> bool {
        matches!(
            self,
            Method::WithoutGamma | Method::Mlp | Method::Gp | Method::Gmr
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
}

impl Fitted {
    /// The prediction at task parameters `gamma` and time `t`.
    pub fn predict(&self, gamma: &[f64], t: f64) -> Vec<f64> {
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
        }
    }

    /// Predictions for every time step of `demo`, flattened like its values.
    pub fn predict_demo(&self, demo: &Demonstration) -> Vec<f64> {
        demo.time
            .iter()
            .flat_map(|&t| self.predict(&demo.gamma, t))
            .collect()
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
    let (report, _) = super::super::train_in(ctx.bars, task, config, ctx.quiet)?;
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
    let fitted = match method {
        Method::TpEqln(Preset::Default) => {
            let (model, _) =
                super::super::search_in(ctx.bars, task, &search_config(ctx), ctx.quiet)?;
            Fitted::Network(model)
        }
        Method::TpEqln(preset) => {
            let config = schedule(TrainConfig::for_task(preset, ctx.kind), ctx);
            Fitted::Network(train(task, &config, ctx)?)
        }
        Method::WithoutGamma => Fitted::TimeOnly(train(&without_gamma(task), &default(), ctx)?),
        Method::Ablation(kind) => {
            let mut config = default();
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
    };
    Ok((fitted, start.elapsed().as_secs_f64()))
}
