//! The plain-MLP baseline: tanh hidden units and a linear output, trained by eqln's own trainer
//! (same Adam schedule, batches, epochs and hold-out selection as TP-EQLN's `default` preset)
//! but without what makes TP-EQLN an equation learner — no L1 phase, no pruning, no
//! workspace penalty.

use eqln_core::train::{InitConfig, Schedule, TrainConfig};
use eqln_core::units::UnitCounts;

/// Units in each hidden layer of the MLP baseline (two layers): about three times TP-EQLN's
/// parameters on the Φ tasks, so capacity is not what holds it back.
pub const MLP_WIDTH: usize = 16;
/// Hidden layers of the MLP baseline.
pub const MLP_LAYERS: usize = 2;
/// Most starts of the MLP baseline: it varies far less from start to start than TP-EQLN
/// does, and each start costs about three times as much.
pub const MLP_MAX_RESTARTS: usize = 4;

/// The MLP baseline's configuration, derived from a TP-EQLN configuration `base` (its epochs,
/// batch size, learning-rate schedule, seed and hold-out carry over).
pub fn mlp_config(base: &TrainConfig) -> TrainConfig {
    TrainConfig {
        hidden: vec![
            UnitCounts {
                tanh: MLP_WIDTH,
                ..UnitCounts::default()
            };
            MLP_LAYERS
        ],
        l1: 0.0,
        penalty: 0.0,
        schedule: Schedule {
            prune_threshold: 0.0,
            // LeCun initialisation, the usual choice for tanh units.
            init: InitConfig {
                weight_gain: 1.0,
                bias_std: 0.0,
            },
            ..base.schedule.clone()
        },
        restarts: base.restarts.min(MLP_MAX_RESTARTS),
        ..base.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use eqln_core::data::BuiltinTask;

    #[test]
    fn keeps_the_schedule_and_drops_the_regularisers() {
        let base = TrainConfig::tuned_for_task(BuiltinTask::Phi1);
        let c = mlp_config(&base);
        assert_eq!(c.schedule.epochs, base.schedule.epochs);
        assert_eq!(c.schedule.batch_size, base.schedule.batch_size);
        assert_eq!(
            c.schedule.final_lr_fraction,
            base.schedule.final_lr_fraction
        );
        assert_eq!(
            (c.l1, c.penalty, c.schedule.prune_threshold),
            (0.0, 0.0, 0.0)
        );
        assert!(c
            .hidden
            .iter()
            .all(|h| h.tanh == MLP_WIDTH && h.outputs() == MLP_WIDTH));
        assert!(c.clone().check().is_ok());
    }
}
