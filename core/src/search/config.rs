//! The search's configuration: everything that, with the demonstrations, determines a search
//! and so its model; the presets and their unit lists.

use serde::{Deserialize, Serialize};

use super::allocator::SecondRound;
use super::rule::SpaceRule;
use super::space::{Family, SearchSpace, UnitSet};
use crate::error::{Error, Result};
use crate::train::{Schedule, TrainConfig, DEFAULT_INIT, PAPER_LEARNING_RATE, PAPER_PHASE_ENDS};
use crate::train::{DEFAULT_FINAL_LR_FRACTION, DEFAULT_HOLDOUT_EVERY, PAPER_PRUNE_THRESHOLD};

/// Everything that determines a search (with the demonstrations, it determines the model).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SearchConfig {
    /// The candidate space.
    pub space: SearchSpace,
    /// Adam's schedule of every candidate (the three phases of §3.4 over its epochs).
    #[serde(flatten)]
    pub schedule: Schedule,
    /// Seed of every random stream.
    pub seed: u64,
    /// Levenberg–Marquardt iterations per rung of the successive halving.
    pub polish_iterations: Vec<usize>,
    /// Each rung keeps the best `1/eta` of the candidates.
    pub eta: usize,
    /// Candidates per bracket that are pruned, refitted and compared across brackets.
    pub finalists: usize,
    /// Most samples per fitted or validation set (every k-th time step beyond it).
    pub max_samples: usize,
    /// Every `holdout_every`-th time step of the inner demonstrations is held out.
    pub holdout_every: usize,
    /// Largest contribution of a term pruning tries (fraction of the outputs' RMS).
    pub term_tolerance: f64,
    /// Relative growth of the validation score a pruned term may cost.
    pub term_slack: f64,
    /// Most terms tried per finalist.
    pub term_attempts: usize,
    /// Candidates within this factor of the lowest validation score compete in the pick.
    pub pick_window: f64,
    /// Levenberg–Marquardt iterations of each face's refit in the level check
    /// ([`levels`]); 0 turns the check off (and is what model files written before it read
    /// as).
    #[serde(default)]
    pub level_iterations: usize,
    /// After the brackets, start every network once more from each other network's pick
    /// ([`seeded`]); off in model files written before it.
    #[serde(default)]
    pub sibling_seeds: bool,
    /// Finalists per network that symbolic refinement edits after the brackets and sibling
    /// seeds ([`refine`]); 0 turns it off (and is what model files written before it read as).
    #[serde(default)]
    pub refine_candidates: usize,
    /// Most term drops refinement tries per candidate.
    #[serde(default)]
    pub refine_attempts: usize,
    /// The simplest points of each network's front that symbolic refinement then tries to
    /// multiply a term of by an input ([`refine`]); 0 turns it off (and is what model files
    /// written before it read as).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub multiply_candidates: usize,
    /// Candidates whose output terms cancel by more than this ratio ([`super::conditioning`]) score
    /// ∞ at every stage; 0 turns the check off (the default, and what model files written
    /// before it read as). An experiment on the zoo's dev half.
    #[serde(default, skip_serializing_if = "is_zero_f64")]
    pub cancellation_limit: f64,
    /// Highest degree of the polynomial finalists ([`super::polynomial`]), lowered for many
    /// inputs until the basis fits; 0 turns them off (and is what model files written before
    /// them read as).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub polynomial_degree: usize,
    /// Polynomial finalists per network: the backward elimination's subsets of this many
    /// monomials down to one.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub polynomial_terms: usize,
    /// Whether the closed forms include the scaled bases ([`super::scaled`]): polynomials in
    /// the inputs and in `sin`/`cos` or `exp` of one input at a fitted scale (off in model
    /// files written before them).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub scaled_factors: bool,
    /// The allocator's second round ([`super::allocator`]): more starts for each network's
    /// best families after the brackets; `None` (what model files written before it read as)
    /// runs the brackets only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub second_round: Option<SecondRound>,
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

fn is_zero_f64(v: &f64) -> bool {
    *v == 0.0
}

/// The paper's six units (§3.2, eq. 2).
pub const PAPER_UNITS: &[&str] = &["id", "sin", "cos", "sigmoid", "mul", "sech"];
/// The paper's units and the wider library (`exp`, square, division, Gaussian).
pub const WIDE_UNITS: &[&str] = &[
    "id", "sin", "cos", "sigmoid", "mul", "sech", "exp", "square", "div", "gauss",
];

impl SearchConfig {
    /// The `default` preset's search: the space the rule generates ([`SpaceRule::standard`]:
    /// every family of the unit library's groups at the same training cost) with the
    /// allocator's second round ([`super::allocator`]: one more start for each network's best
    /// third of the families), and [`SearchConfig::menu`]'s schedule and stages
    /// (docs/training.md gives the measurements behind them).
    pub fn standard() -> SearchConfig {
        SearchConfig {
            space: SpaceRule::standard().space(),
            second_round: Some(SecondRound { eta: 3, starts: 1 }),
            ..SearchConfig::menu()
        }
    }

    /// The `default` search before the rule: a menu of six unit sets, each added after
    /// diagnosing one built-in task (docs/training.md), without the second round. The
    /// committed models `generated/models/*.json` and the zoo runs before issue 25's rule came
    /// from it; `docs/configs/menu-space.json` is its `--config` file.
    pub fn menu() -> SearchConfig {
        SearchConfig {
            space: SearchSpace {
                unit_sets: vec![
                    UnitSet::new(PAPER_UNITS, &[[1, 1], [2, 1], [3, 1]]),
                    UnitSet::new(&["id", "sin", "cos", "sigmoid", "mul"], &[[1, 1], [1, 2]]),
                    UnitSet::new(&["id", "sin", "cos", "mul"], &[[1, 1], [1, 2], [2, 1]])
                        .with_starts(8),
                    UnitSet::new(
                        &["id", "mul", "exp", "square", "gauss"],
                        &[[1, 1], [2, 1], [3, 1]],
                    ),
                    UnitSet::new(WIDE_UNITS, &[[1, 1], [2, 1]]),
                    UnitSet::new(&["id", "mul", "gauss"], &[[2, 1], [3, 1]]).with_pass_through(),
                ],
                l1: vec![0.0, 4e-6, 4e-5, 4e-4],
                starts: 4,
            },
            schedule: Schedule {
                epochs: 3000,
                batch_size: 150,
                learning_rate: PAPER_LEARNING_RATE,
                final_lr_fraction: DEFAULT_FINAL_LR_FRACTION,
                phase_ends: PAPER_PHASE_ENDS,
                prune_threshold: PAPER_PRUNE_THRESHOLD,
                init: DEFAULT_INIT,
            },
            seed: 0,
            polish_iterations: vec![100, 400, 1500],
            eta: 3,
            finalists: 1,
            max_samples: 2000,
            holdout_every: DEFAULT_HOLDOUT_EVERY,
            term_tolerance: 0.01,
            term_slack: 0.02,
            term_attempts: 24,
            pick_window: 1.5,
            level_iterations: 100,
            sibling_seeds: true,
            refine_candidates: 3,
            refine_attempts: 64,
            multiply_candidates: 3,
            cancellation_limit: 0.0,
            polynomial_degree: 6,
            polynomial_terms: 8,
            scaled_factors: true,
            second_round: None,
        }
    }

    /// The first rule measured, with pairs of groups and one start per family and weight
    /// ([`SpaceRule::pairs`]), with the second round. Not adopted: docs/training.md gives what
    /// it was measured to do (`docs/configs/generated-space.json` is its `--config` file).
    pub fn pairs() -> SearchConfig {
        SearchConfig {
            space: SpaceRule::pairs().space(),
            ..SearchConfig::standard()
        }
    }

    /// The smaller search of `eqln demo`: one hidden layer, the paper's units with and without
    /// sech, two L1 weights, eight starts each, no second round.
    pub fn demo() -> SearchConfig {
        let mut c = SearchConfig::menu();
        c.space = SearchSpace {
            unit_sets: vec![
                UnitSet::new(PAPER_UNITS, &[[1, 1]]),
                UnitSet::new(&["id", "sin", "cos", "sigmoid", "mul"], &[[1, 1]]),
            ],
            l1: vec![0.0, 4e-6],
            starts: 8,
        };
        // The demo's one-layer toy search keeps its 26 s; products are for the full search.
        c.multiply_candidates = 0;
        c
    }

    /// This configuration with the keys of a JSON object merged over it (`--config FILE`).
    pub fn with_json_patch(self, text: &str) -> Result<SearchConfig> {
        crate::json_patch::json_patched(self, text)
    }

    /// The trainer's configuration for one candidate of `family` with L1 weight `l1`, for a
    /// network of `inputs` inputs: this search's schedule, seed and hold-out, one start, no
    /// penalty.
    pub fn train_config(&self, family: &Family, l1: f64, inputs: usize) -> TrainConfig {
        TrainConfig {
            hidden: family.hidden(inputs),
            schedule: self.schedule.clone(),
            l1,
            penalty: 0.0,
            penalty_every: 1,
            penalty_samples: 0,
            seed: self.seed,
            restarts: 1,
            holdout_every: self.holdout_every,
        }
    }

    /// Whether symbolic refinement runs ([`refine`]): it needs candidates and attempts.
    pub fn refines(&self) -> bool {
        self.refine_candidates > 0 && self.refine_attempts > 0
    }

    /// Whether the polynomial finalists run ([`super::polynomial`]).
    pub fn fits_polynomials(&self) -> bool {
        self.polynomial_degree > 0 && self.polynomial_terms > 0
    }

    /// Whether refinement's products with an input run ([`refine`]).
    pub fn multiplies(&self) -> bool {
        self.multiply_candidates > 0 && self.refine_attempts > 0
    }

    /// Checks every value.
    pub fn check(self) -> Result<SearchConfig> {
        let bad = |field, reason: String| Err(Error::InvalidConfig { field, reason });
        if let Err(e) = self.space.check() {
            return bad("space", e.0);
        }
        // The Adam part is checked as the trainer's configuration.
        if let Some(family) = self.space.families().first() {
            // The input count only sets pass-through identity units, which check() ignores.
            self.train_config(family, 0.0, 1).check()?;
        }
        if self.polish_iterations.is_empty() || self.polish_iterations.len() > 8 {
            return bad("polish_iterations", "needs 1 to 8 rungs".into());
        }
        if self.polish_iterations.iter().any(|&n| n > 100_000) {
            return bad("polish_iterations", "at most 100 000 per rung".into());
        }
        if self.eta < 2 {
            return bad("eta", format!("{} must be at least 2", self.eta));
        }
        let smallest = self.space.smallest_bracket();
        if self.finalists == 0 || self.finalists > smallest {
            return bad(
                "finalists",
                format!("must be 1 to {smallest} (candidates of the smallest bracket)"),
            );
        }
        if self.max_samples < 10 {
            return bad("max_samples", "must be at least 10".into());
        }
        for (field, v) in [
            ("term_tolerance", self.term_tolerance),
            ("term_slack", self.term_slack),
        ] {
            if v.is_nan() || v < 0.0 {
                return bad(field, format!("{v} is not a non-negative number"));
            }
        }
        if self.level_iterations > 100_000 {
            return bad("level_iterations", "at most 100 000".into());
        }
        if self.refine_candidates > 16 {
            return bad("refine_candidates", "at most 16".into());
        }
        if self.multiply_candidates > 16 {
            return bad("multiply_candidates", "at most 16".into());
        }
        if self.polynomial_degree > 12 {
            return bad("polynomial_degree", "at most 12".into());
        }
        if self.polynomial_terms > 32 {
            return bad("polynomial_terms", "at most 32".into());
        }
        if self.refine_attempts > 10_000 {
            return bad("refine_attempts", "at most 10 000".into());
        }
        let limit = self.cancellation_limit;
        if !(limit == 0.0 || (limit.is_finite() && limit >= 1.0)) {
            return bad(
                "cancellation_limit",
                format!("{limit} must be 0 (off) or at least 1"),
            );
        }
        if let Some(round) = self.second_round {
            if round.eta < 2 || round.starts == 0 || round.starts > 256 {
                return bad(
                    "second_round",
                    format!(
                        "eta {} must be at least 2 and starts {} 1 to 256",
                        round.eta, round.starts
                    ),
                );
            }
        }
        if !(self.pick_window.is_finite() && self.pick_window >= 1.0) {
            return bad(
                "pick_window",
                format!("{} must be at least 1", self.pick_window),
            );
        }
        Ok(self)
    }
}
