//! The baselines on functions with known answers.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use eqln_reproduce::baselines::gmr::Gmr;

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
    let gmr = Gmr::fit(&x, &y, 12, 100, 3);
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
    let again = Gmr::fit(&x, &y, 12, 100, 3);
    assert_eq!(gmr.predict(&[0.3, 0.4]), again.predict(&[0.3, 0.4]));
}
