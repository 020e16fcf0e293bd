//! The baselines on functions with known answers.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use eqln_core::data::BuiltinTask;
use eqln_reproduce::baselines::cnmp::{Cnmp, CnmpConfig};
use eqln_reproduce::baselines::gmr::{Gmr, GmrConfig};
use eqln_reproduce::baselines::gp::{Gp, GpConfig};
use eqln_reproduce::baselines::tpgmm::{FramedConfig, FramedTpGmm, TpGmmConfig};
use eqln_reproduce::baselines::{Baseline, Predictor, TrainingData};

#[test]
fn gmr_regresses_a_smooth_two_input_function() {
    let f = |g: f64, t: f64| [(3.0 * t).sin() * (1.0 + g), g - t * t];
    let mut x = Vec::new();
    let mut y = Vec::new();
    for i in 0..20 {
        for j in 0..50 {
            let (g, t) = (f64::from(i) / 19.0, f64::from(j) / 49.0);
            x.push(vec![g, t]);
            y.push(f(g, t).to_vec());
        }
    }
    let config = GmrConfig {
        components: 12,
        iterations: 100,
        seed: 3,
    };
    let gmr = Gmr::fit_rows(&x, &y, &config);
    let mut worst = 0.0f64;
    for i in 0..10 {
        for j in 0..10 {
            let (g, t) = (
                0.05 + 0.9 * f64::from(i) / 9.0,
                0.05 + 0.9 * f64::from(j) / 9.0,
            );
            let want = f(g, t);
            let got = gmr.predict(&[g, t]);
            for (a, b) in want.iter().zip(&got) {
                worst = worst.max((a - b).abs());
            }
        }
    }
    assert!(worst < 0.05, "max error {worst}");
    // Deterministic for a seed.
    let again = Gmr::fit_rows(&x, &y, &config);
    assert_eq!(gmr.predict(&[0.3, 0.4]), again.predict(&[0.3, 0.4]));
}

/// The mean square error of `rival`'s predictions over the training demonstrations of
/// `data`, after checking each prediction's length and finiteness.
fn training_mse(rival: &dyn Predictor, data: &TrainingData<'_>) -> f64 {
    let (mut sq, mut n) = (0.0, 0usize);
    for demo in &data.demos {
        let pred = rival.predict_demo(demo);
        assert_eq!(pred.len(), demo.values.len());
        assert!(pred.iter().all(|v| v.is_finite()));
        sq += pred
            .iter()
            .zip(&demo.values)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>();
        n += pred.len();
    }
    sq / n as f64
}

#[test]
fn every_rival_fits_and_predicts_through_one_interface() {
    let task = BuiltinTask::Phi1.task();
    let data = TrainingData::of(&task);
    let (_, y) = data.rows();
    let mean = y.iter().flatten().sum::<f64>() / (y.len() * data.outputs) as f64;
    let variance = y.iter().flatten().map(|v| (v - mean).powi(2)).sum::<f64>()
        / (y.len() * data.outputs) as f64;
    let gp_config = GpConfig {
        fit_points: 150,
        predict_points: 400,
        iterations: 30,
        ..GpConfig::default()
    };
    let gmr_config = GmrConfig {
        components: 5,
        iterations: 20,
        seed: 0,
    };
    let frames = FramedConfig {
        frames: BuiltinTask::Phi1.tp_gmm_frames().expect("Φ1 has frames"),
        mixture: TpGmmConfig {
            components: 5,
            ..TpGmmConfig::default()
        },
    };
    let fitted: Vec<(&str, Box<dyn Predictor>)> = vec![
        ("GP", Box::new(Gp::fit(&data, &gp_config).unwrap())),
        ("GMR", Box::new(Gmr::fit(&data, &gmr_config).unwrap())),
        (
            "TP-GMM",
            Box::new(FramedTpGmm::fit(&data, &frames).unwrap()),
        ),
    ];
    for (name, rival) in &fitted {
        let mse = training_mse(rival.as_ref(), &data);
        assert!(mse < 0.1 * variance, "{name}: {mse:e} against {variance:e}");
        assert!(rival.loss_curve().is_none());
    }
    let cnmp = Cnmp::fit(&data, &CnmpConfig::paper_network(50)).unwrap();
    training_mse(&cnmp, &data);
    assert!(Predictor::loss_curve(&cnmp).is_some_and(|c| !c.is_empty()));
    // Where a rival cannot be fitted it says so rather than predicting nonsense.
    let none = TrainingData {
        demos: Vec::new(),
        outputs: data.outputs,
    };
    assert!(Gmr::fit(&none, &gmr_config).is_err());
    assert!(FramedTpGmm::fit(&none, &frames).is_err());
    let frameless = FramedConfig {
        frames: Vec::new(),
        ..frames
    };
    assert!(FramedTpGmm::fit(&data, &frameless).is_err());
}
