//! Trainer behaviour: pruning, determinism, divergence, selection, and that training fits.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use eqln_core::data::{BuiltinTask, Samples, Split};
use eqln_core::evaluate::mse_per_demonstration;
use eqln_core::train::{train, TrainConfig, TrainData, Trainer};
use eqln_core::Error;

fn short(task: BuiltinTask, epochs: usize, restarts: usize) -> TrainConfig {
    let mut c = TrainConfig::tuned_for_task(task);
    c.schedule.epochs = epochs;
    c.restarts = restarts;
    c
}

#[test]
fn phase_three_prunes_below_threshold_and_pruned_stay_zero() {
    let task = BuiltinTask::Phi1.task();
    let config = short(BuiltinTask::Phi1, 200, 1);
    let (fit, holdout) = Samples::training_split(&task, &[0, 1, 2], 10);
    let data = TrainData::whole(&task, &fit, &holdout);
    let mut trainer = Trainer::new(&data, &config, 0);
    let mut pruned: Vec<bool> = Vec::new();
    for epoch in 0..config.schedule.epochs {
        trainer.epoch();
        if config.schedule.phase(epoch) < 3 {
            continue;
        }
        let params = trainer.network().params();
        for (i, &p) in params.iter().enumerate() {
            assert!(
                p == 0.0 || p.abs() >= config.schedule.prune_threshold,
                "epoch {epoch}: parameter {i} = {p} survives below the threshold"
            );
        }
        let now: Vec<bool> = params.iter().map(|&p| p == 0.0).collect();
        for (i, (&was, &is)) in pruned.iter().zip(&now).enumerate() {
            assert!(!was || is, "epoch {epoch}: pruned parameter {i} came back");
        }
        pruned = now;
    }
    assert!(pruned.iter().any(|&z| z), "nothing was pruned");
}

#[test]
fn same_seed_same_model_different_seed_different_model() {
    let task = BuiltinTask::Toy.task();
    let config = short(BuiltinTask::Toy, 40, 3);
    let a = train(&task, &config, &[], &|_| {}).unwrap().model.to_json();
    let b = train(&task, &config, &[], &|_| {}).unwrap().model.to_json();
    assert_eq!(a, b);
    let other = TrainConfig { seed: 1, ..config };
    let c = train(&task, &other, &[], &|_| {}).unwrap().model.to_json();
    assert_ne!(a, c);
}

#[test]
fn result_does_not_depend_on_the_number_of_threads() {
    let task = BuiltinTask::Phi1.task();
    let config = short(BuiltinTask::Phi1, 30, 4);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| train(&task, &config, &[], &|_| {}).unwrap().model.to_json())
    };
    assert_eq!(run(1), run(2));
}

#[test]
fn diverging_run_is_an_error_naming_the_epoch() {
    let task = BuiltinTask::Phi1.task();
    let mut config = short(BuiltinTask::Phi1, 30, 2);
    config.schedule.learning_rate = 1e150;
    match train(&task, &config, &[], &|_| {}) {
        Err(Error::Diverged { epoch, .. }) => {
            let msg = train(&task, &config, &[], &|_| {}).unwrap_err().to_string();
            assert!(msg.contains(&format!("epoch {epoch}")), "{msg}");
        }
        other => panic!("expected divergence, got {:?}", other.map(|r| r.selected)),
    }
}

#[test]
fn selection_takes_the_lowest_holdout_error() {
    let task = BuiltinTask::Toy.task();
    let report = train(&task, &short(BuiltinTask::Toy, 60, 4), &[], &|_| {}).unwrap();
    let summaries = &report.restarts[0];
    let best = summaries
        .iter()
        .min_by(|a, b| a.score().total_cmp(&b.score()))
        .unwrap();
    assert_eq!(report.selected[0], best.restart);
    assert!(summaries.iter().all(|s| s.holdout_mse.is_some()));
}

#[test]
fn short_training_fits_phi4_much_better_than_a_constant() {
    // Phi4 is a quarter circle: one layer of 2x units fits it quickly.
    let task = BuiltinTask::Phi4.task();
    let report = train(&task, &short(BuiltinTask::Phi4, 300, 2), &[], &|_| {}).unwrap();
    let eval = mse_per_demonstration(&report.model, &task);
    let fit = eval.mean(Split::Training).unwrap();
    // Variance of the training targets: what predicting their mean would score.
    let (fitset, _) = Samples::training_split(&task, &[0, 1, 2], 0);
    let d = 3;
    let mut var = 0.0;
    for c in 0..d {
        let col: Vec<f64> = fitset.y.iter().skip(c).step_by(d).copied().collect();
        let mean = col.iter().sum::<f64>() / col.len() as f64;
        var += col.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / col.len() as f64;
    }
    var /= d as f64;
    assert!(
        fit < var / 100.0,
        "training MSE {fit} vs target variance {var}"
    );
}

#[test]
fn several_networks_split_the_outputs() {
    let task = BuiltinTask::Phi1.task();
    let report = train(
        &task,
        &short(BuiltinTask::Phi1, 10, 1),
        &[vec![2], vec![0, 1]],
        &|_| {},
    )
    .unwrap();
    let m = &report.model;
    assert_eq!(m.networks.len(), 2);
    assert_eq!(m.networks[0].outputs, vec![2]);
    assert_eq!(m.networks[1].network.outputs(), 2);
    assert_eq!(m.predict(&[0.2], 0.3).len(), 3);
    assert!(train(
        &task,
        &short(BuiltinTask::Phi1, 10, 1),
        &[vec![0, 1]],
        &|_| {}
    )
    .is_err());
}
