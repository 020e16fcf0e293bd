//! The 2-variable Nguyen and Keijzer benchmarks, the second variable as time.

use super::{Half, Law, Source, UNIT};

/// The Nguyen and Keijzer laws, in the zoo's order.
pub(super) const LAWS: &[Law] = &[
    // Nguyen and Keijzer, two variables (γ, t).
    law!(
        "nguyen-9",
        Test,
        Nguyen,
        "sin γ + sin t²",
        "sin(g1) + sin(t**2)",
        1,
        1,
        [-1.0, 1.0],
        [-1.0, 1.0],
        true,
        |g, t| vec![g[0].sin() + (t * t).sin()]
    ),
    law!(
        "nguyen-10",
        Test,
        Nguyen,
        "2 sin γ cos t",
        "2*sin(g1)*cos(t)",
        1,
        1,
        [-1.0, 1.0],
        [-1.0, 1.0],
        true,
        |g, t| vec![2.0 * g[0].sin() * t.cos()]
    ),
    law!(
        "nguyen-11",
        Dev,
        Nguyen,
        "γ^t",
        "g1**t",
        1,
        1,
        [0.1, 1.0],
        UNIT,
        true,
        |g, t| vec![g[0].powf(t)]
    ),
    law!(
        "nguyen-12",
        Test,
        Nguyen,
        "γ⁴ − γ³ + t²/2 − t",
        "g1**4 - g1**3 + t**2/2 - t",
        1,
        1,
        [-1.0, 1.0],
        [-1.0, 1.0],
        true,
        |g, t| vec![g[0].powi(4) - g[0].powi(3) + t * t / 2.0 - t]
    ),
    law!(
        "keijzer-13",
        Dev,
        Keijzer,
        "6 sin γ cos t",
        "6*sin(g1)*cos(t)",
        1,
        1,
        [-3.0, 3.0],
        [-3.0, 3.0],
        true,
        |g, t| vec![6.0 * g[0].sin() * t.cos()]
    ),
    law!(
        "keijzer-14",
        Test,
        Keijzer,
        "8 / (2 + γ² + t²)",
        "8/(2 + g1**2 + t**2)",
        1,
        1,
        [-3.0, 3.0],
        [-3.0, 3.0],
        true,
        |g, t| vec![8.0 / (2.0 + g[0] * g[0] + t * t)]
    ),
    law!(
        "keijzer-15",
        Dev,
        Keijzer,
        "γ³/5 + t³/2 − t − γ",
        "g1**3/5 + t**3/2 - t - g1",
        1,
        1,
        [-3.0, 3.0],
        [-3.0, 3.0],
        true,
        |g, t| vec![g[0].powi(3) / 5.0 + t.powi(3) / 2.0 - t - g[0]]
    ),
];
