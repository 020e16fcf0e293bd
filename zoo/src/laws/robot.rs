//! Robot skills of our own, over normalised time s ∈ [0, 1].

use std::f64::consts::PI;

use super::{min_jerk, sigmoid, Half, Law, Source, UNIT};

/// The robot skills, in the zoo's order.
pub(super) const LAWS: &[Law] = &[
    // Robot skills, over s ∈ [0, 1].
    law!(
        "robot-reach-min-jerk",
        Test,
        Robot,
        "x = γ (10s³ − 15s⁴ + 6s⁵)",
        "g1*(10*t**3 - 15*t**4 + 6*t**5)",
        1,
        1,
        [0.1, 0.7],
        UNIT,
        true,
        |g, s| vec![g[0] * min_jerk(s)]
    ),
    law!(
        "robot-reach-2d",
        Dev,
        Robot,
        "x = γ₁ mj(s), y = γ₂ mj(s)",
        "g1*(10*t**3 - 15*t**4 + 6*t**5); g2*(10*t**3 - 15*t**4 + 6*t**5)",
        2,
        2,
        [0.1, 0.7],
        UNIT,
        true,
        |g, s| vec![g[0] * min_jerk(s), g[1] * min_jerk(s)]
    ),
    law!(
        "robot-via-point",
        Test,
        Robot,
        "z = 4 γ s (1 − s)",
        "4*g1*t*(1 - t)",
        1,
        1,
        [0.05, 0.5],
        UNIT,
        true,
        |g, s| vec![4.0 * g[0] * s * (1.0 - s)]
    ),
    law!(
        "robot-wipe",
        Test,
        Robot,
        "x = γ sin(2πs), y = 0.1 cos(2πs)",
        "g1*sin(2*pi*t); cos(2*pi*t)/10",
        1,
        2,
        [0.05, 0.4],
        UNIT,
        true,
        |g, s| vec![g[0] * (2.0 * PI * s).sin(), 0.1 * (2.0 * PI * s).cos()]
    ),
    law!(
        "robot-damped",
        Test,
        Robot,
        "x = γ e^(−3s) cos(6s)",
        "g1*exp(-3*t)*cos(6*t)",
        1,
        1,
        [0.1, 0.5],
        UNIT,
        true,
        |g, s| vec![g[0] * (-3.0 * s).exp() * (6.0 * s).cos()]
    ),
    law!(
        "robot-approach",
        Dev,
        Robot,
        "z = γ e^(−4s)",
        "g1*exp(-4*t)",
        1,
        1,
        [0.1, 0.6],
        UNIT,
        true,
        |g, s| vec![g[0] * (-4.0 * s).exp()]
    ),
    law!(
        "robot-arc",
        Dev,
        Robot,
        "x = γ cos(πs), y = γ sin(πs)",
        "g1*cos(pi*t); g1*sin(pi*t)",
        1,
        2,
        [0.2, 0.6],
        UNIT,
        true,
        |g, s| vec![g[0] * (PI * s).cos(), g[0] * (PI * s).sin()]
    ),
    law!(
        "robot-throw",
        Dev,
        Robot,
        "x = γ₁ cos(γ₂) s, z = γ₁ sin(γ₂) s − 4.9 s²",
        "g1*cos(g2)*t; g1*sin(g2)*t - Rational(49, 10)*t**2",
        2,
        2,
        [0.3, 1.2],
        UNIT,
        true,
        |g, s| vec![g[0] * g[1].cos() * s, g[0] * g[1].sin() * s - 4.9 * s * s]
    ),
    law!(
        "robot-pulse",
        Test,
        Robot,
        "y = γ (σ(10(s − 0.3)) − σ(10(s − 0.7)))",
        "g1*(1/(1 + exp(-10*(t - Rational(3, 10)))) - 1/(1 + exp(-10*(t - Rational(7, 10)))))",
        1,
        1,
        [0.1, 0.5],
        UNIT,
        true,
        |g, s| vec![g[0] * (sigmoid(10.0 * (s - 0.3)) - sigmoid(10.0 * (s - 0.7)))]
    ),
    law!(
        "robot-spiral",
        Test,
        Robot,
        "x = (0.1 + γ s) cos(4s), y = (0.1 + γ s) sin(4s)",
        "(Rational(1, 10) + g1*t)*cos(4*t); (Rational(1, 10) + g1*t)*sin(4*t)",
        1,
        2,
        [0.1, 0.5],
        UNIT,
        true,
        |g, s| vec![
            (0.1 + g[0] * s) * (4.0 * s).cos(),
            (0.1 + g[0] * s) * (4.0 * s).sin()
        ]
    ),
    law!(
        "robot-lift-place",
        Test,
        Robot,
        "x = γ₁ mj(s), z = γ₂ sin(πs)",
        "g1*(10*t**3 - 15*t**4 + 6*t**5); g2*sin(pi*t)",
        2,
        2,
        [0.1, 0.5],
        UNIT,
        true,
        |g, s| vec![g[0] * min_jerk(s), g[1] * (PI * s).sin()]
    ),
    law!(
        "robot-circle-3d",
        Dev,
        Robot,
        "x = γ₁ cos(2πs), y = γ₁ sin(2πs), z = γ₂ s",
        "g1*cos(2*pi*t); g1*sin(2*pi*t); g2*t",
        2,
        3,
        [0.1, 0.4],
        UNIT,
        true,
        |g, s| vec![
            g[0] * (2.0 * PI * s).cos(),
            g[0] * (2.0 * PI * s).sin(),
            g[1] * s
        ]
    ),
    law!(
        "robot-bump-3",
        Dev,
        Robot,
        "z = γ₁ exp(−(s − γ₂)² / (2·0.1²)) + γ₃ s",
        "g1*exp(-(t - g2)**2*50) + g3*t",
        3,
        1,
        [0.2, 0.6],
        UNIT,
        true,
        |g, s| vec![g[0] * (-(s - g[1]).powi(2) / 0.02).exp() + g[2] * s]
    ),
    law!(
        "robot-pendulum",
        Dev,
        Robot,
        "θ = γ₁ cos(γ₂ s) (small swings)",
        "g1*cos(g2*t)",
        2,
        1,
        [1.0, 4.0],
        UNIT,
        true,
        |g, s| vec![g[0] * (g[1] * s).cos()]
    ),
];
