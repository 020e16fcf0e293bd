//! The laws of the zoo: f(γ, t) from the Feynman symbolic-regression database (AI Feynman,
//! Udrescu & Tegmark 2020: its equations with 2–3 variables, the last variable as time and the
//! others as task parameters, each over the database's range U(1, 5) as the feature box), the
//! 2-variable Nguyen and Keijzer benchmarks, and robot skills of our own.
//!
//! Every law carries its half, `dev` or `test`, as written text: [`half_of`] is the rule
//! that chose it (a hash of the name), and a test checks that the table still follows it, so
//! that no law can be moved between halves after the fact. Decisions about the search are made
//! on `dev`; `test` is run to report.

use std::f64::consts::PI;

/// Which half of the zoo a law belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Half {
    /// Designed on.
    Dev,
    /// Reported on, never chosen on.
    Test,
}

impl Half {
    /// `dev` or `test`.
    pub fn name(self) -> &'static str {
        match self {
            Half::Dev => "dev",
            Half::Test => "test",
        }
    }
}

/// Where a law comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Source {
    /// The Feynman symbolic-regression database.
    Feynman,
    /// The Nguyen benchmarks.
    Nguyen,
    /// The Keijzer benchmarks.
    Keijzer,
    /// A robot skill of ours.
    Robot,
}

/// One law.
pub struct Law {
    /// Unique name (its hash picks the half).
    pub name: &'static str,
    /// The half, as written (checked against [`half_of`]).
    pub half: Half,
    /// Where it comes from.
    pub source: Source,
    /// The law in words, as a person writes it (γ are the task parameters, t is time).
    pub formula: &'static str,
    /// The law in SymPy's syntax over `g1, g2, g3, t` (robot skills' s is `t`), one
    /// expression per output separated by `;`: what the SRBench check compares with.
    pub sympy: &'static str,
    /// Number of task parameters (1–3).
    pub params: usize,
    /// Number of outputs (1–3).
    pub outputs: usize,
    /// Feature box per parameter; the training box is its middle third.
    pub feature_box: [f64; 2],
    /// Time range.
    pub time: [f64; 2],
    /// Whether eqln's unit library can state the law exactly (`id`, `sin`, `cos`, `sigmoid`,
    /// products, `sech`, `exp`, square, the analytic quotient, the Gaussian): judged by hand,
    /// from the formula alone.
    pub expressible: bool,
    /// The law: outputs at `(gamma, t)`.
    pub f: fn(&[f64], f64) -> Vec<f64>,
}

/// The half a law's name hashes to: FNV-1a of the name, even → dev, odd → test.
pub fn half_of(name: &str) -> Half {
    if name_seed(name) % 2 == 0 {
        Half::Dev
    } else {
        Half::Test
    }
}

/// A seed from a law's name (its noise stream).
pub fn name_seed(name: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in name.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

fn sigmoid(z: f64) -> f64 {
    1.0 / (1.0 + (-z).exp())
}

/// The minimum-jerk profile 10s³ − 15s⁴ + 6s⁵ on s ∈ [0, 1].
fn min_jerk(s: f64) -> f64 {
    s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
}

const FEYNMAN: [f64; 2] = [1.0, 5.0];
const UNIT: [f64; 2] = [0.0, 1.0];

macro_rules! law {
    ($name:literal, $half:ident, $source:ident, $formula:literal, $sympy:literal, $p:literal, $o:literal,
     $box:expr, $time:expr, $expressible:literal, |$g:ident, $t:ident| $body:expr) => {
        Law {
            name: $name,
            half: Half::$half,
            source: Source::$source,
            formula: $formula,
            sympy: $sympy,
            params: $p,
            outputs: $o,
            feature_box: $box,
            time: $time,
            expressible: $expressible,
            f: |$g: &[f64], $t: f64| $body,
        }
    };
}

/// Every law of the zoo.
pub fn all() -> Vec<Law> {
    vec![
        // Feynman, two variables (γ, t).
        law!(
            "feynman-I.6.2",
            Test,
            Feynman,
            "exp(-(t/γ)²/2) / (√(2π) γ)",
            "exp(-(t/g1)**2/2)/(sqrt(2*pi)*g1)",
            1,
            1,
            FEYNMAN,
            FEYNMAN,
            false,
            |g, t| vec![(-(t / g[0]).powi(2) / 2.0).exp() / ((2.0 * PI).sqrt() * g[0])]
        ),
        law!(
            "feynman-I.12.1",
            Test,
            Feynman,
            "γ t",
            "g1*t",
            1,
            1,
            FEYNMAN,
            FEYNMAN,
            true,
            |g, t| vec![g[0] * t]
        ),
        law!(
            "feynman-I.12.5",
            Test,
            Feynman,
            "γ t (q₂ E)",
            "g1*t",
            1,
            1,
            [1.0, 3.0],
            FEYNMAN,
            true,
            |g, t| vec![g[0] * t]
        ),
        law!(
            "feynman-I.14.4",
            Dev,
            Feynman,
            "γ t² / 2",
            "g1*t**2/2",
            1,
            1,
            FEYNMAN,
            FEYNMAN,
            true,
            |g, t| vec![g[0] * t * t / 2.0]
        ),
        law!(
            "feynman-I.25.13",
            Dev,
            Feynman,
            "γ / t",
            "g1/t",
            1,
            1,
            FEYNMAN,
            FEYNMAN,
            false,
            |g, t| vec![g[0] / t]
        ),
        law!(
            "feynman-I.26.2",
            Test,
            Feynman,
            "arcsin(γ sin t) (γ in [0, 1], t in [0, 1])",
            "asin(g1*sin(t))",
            1,
            1,
            [0.0, 0.9],
            UNIT,
            false,
            |g, t| vec![(g[0] * t.sin()).asin()]
        ),
        law!(
            "feynman-I.29.4",
            Dev,
            Feynman,
            "t / γ",
            "t/g1",
            1,
            1,
            FEYNMAN,
            FEYNMAN,
            false,
            |g, t| vec![t / g[0]]
        ),
        law!(
            "feynman-I.39.1",
            Dev,
            Feynman,
            "3/2 γ t",
            "Rational(3, 2)*g1*t",
            1,
            1,
            FEYNMAN,
            FEYNMAN,
            true,
            |g, t| vec![1.5 * g[0] * t]
        ),
        law!(
            "feynman-II.3.24",
            Test,
            Feynman,
            "γ / (4π t²)",
            "g1/(4*pi*t**2)",
            1,
            1,
            FEYNMAN,
            FEYNMAN,
            false,
            |g, t| vec![g[0] / (4.0 * PI * t * t)]
        ),
        law!(
            "feynman-II.8.31",
            Dev,
            Feynman,
            "γ t² / 2 (ε E²/2)",
            "g1*t**2/2",
            1,
            1,
            [1.0, 4.0],
            FEYNMAN,
            true,
            |g, t| vec![g[0] * t * t / 2.0]
        ),
        law!(
            "feynman-II.38.14",
            Dev,
            Feynman,
            "γ / (2 (1 + t))",
            "g1/(2*(1 + t))",
            1,
            1,
            FEYNMAN,
            FEYNMAN,
            false,
            |g, t| vec![g[0] / (2.0 * (1.0 + t))]
        ),
        // Feynman, three variables (γ₁, γ₂, t).
        law!(
            "feynman-I.14.3",
            Test,
            Feynman,
            "γ₁ γ₂ t (m g z)",
            "g1*g2*t",
            2,
            1,
            FEYNMAN,
            FEYNMAN,
            true,
            |g, t| vec![g[0] * g[1] * t]
        ),
        law!(
            "feynman-I.12.4",
            Dev,
            Feynman,
            "γ₁ / (4π γ₂ t²)",
            "g1/(4*pi*g2*t**2)",
            2,
            1,
            FEYNMAN,
            FEYNMAN,
            false,
            |g, t| vec![g[0] / (4.0 * PI * g[1] * t * t)]
        ),
        law!(
            "feynman-I.27.6",
            Dev,
            Feynman,
            "1 / (1/γ₁ + γ₂/t)",
            "1/(1/g1 + g2/t)",
            2,
            1,
            FEYNMAN,
            FEYNMAN,
            false,
            |g, t| vec![1.0 / (1.0 / g[0] + g[1] / t)]
        ),
        law!(
            "feynman-I.34.27",
            Test,
            Feynman,
            "γ₁ γ₂ t / (2π)",
            "g1*g2*t/(2*pi)",
            2,
            1,
            FEYNMAN,
            FEYNMAN,
            true,
            |g, t| vec![g[0] * g[1] * t / (2.0 * PI)]
        ),
        law!(
            "feynman-I.37.4",
            Test,
            Feynman,
            "γ₁ + γ₂ + 2 √(γ₁ γ₂) cos t",
            "g1 + g2 + 2*sqrt(g1*g2)*cos(t)",
            2,
            1,
            FEYNMAN,
            FEYNMAN,
            false,
            |g, t| vec![g[0] + g[1] + 2.0 * (g[0] * g[1]).sqrt() * t.cos()]
        ),
        law!(
            "feynman-I.43.31",
            Dev,
            Feynman,
            "γ₁ γ₂ t",
            "g1*g2*t",
            2,
            1,
            [1.0, 3.0],
            FEYNMAN,
            true,
            |g, t| vec![g[0] * g[1] * t]
        ),
        law!(
            "feynman-II.15.4",
            Dev,
            Feynman,
            "−γ₁ γ₂ cos t",
            "-g1*g2*cos(t)",
            2,
            1,
            FEYNMAN,
            FEYNMAN,
            true,
            |g, t| vec![-g[0] * g[1] * t.cos()]
        ),
        law!(
            "feynman-II.15.5",
            Test,
            Feynman,
            "−γ₁ γ₂ cos t (p E cos θ)",
            "-g1*g2*cos(t)",
            2,
            1,
            [1.0, 3.0],
            FEYNMAN,
            true,
            |g, t| vec![-g[0] * g[1] * t.cos()]
        ),
        law!(
            "feynman-I.18.12",
            Test,
            Feynman,
            "γ₁ γ₂ sin t",
            "g1*g2*sin(t)",
            2,
            1,
            FEYNMAN,
            FEYNMAN,
            true,
            |g, t| vec![g[0] * g[1] * t.sin()]
        ),
        law!(
            "feynman-II.4.23",
            Test,
            Feynman,
            "γ₁ / (4π γ₂ t)",
            "g1/(4*pi*g2*t)",
            2,
            1,
            FEYNMAN,
            FEYNMAN,
            false,
            |g, t| vec![g[0] / (4.0 * PI * g[1] * t)]
        ),
        law!(
            "feynman-III.7.38",
            Test,
            Feynman,
            "2 γ₁ γ₂ / t",
            "2*g1*g2/t",
            2,
            1,
            FEYNMAN,
            FEYNMAN,
            false,
            |g, t| vec![2.0 * g[0] * g[1] / t]
        ),
        law!(
            "feynman-I.39.22",
            Test,
            Feynman,
            "γ₁ t / γ₂ (n k T / V)",
            "g1*t/g2",
            2,
            1,
            FEYNMAN,
            FEYNMAN,
            false,
            |g, t| vec![g[0] * t / g[1]]
        ),
        law!(
            "feynman-I.47.23",
            Test,
            Feynman,
            "√(γ₁ γ₂ / t)",
            "sqrt(g1*g2/t)",
            2,
            1,
            FEYNMAN,
            FEYNMAN,
            false,
            |g, t| vec![(g[0] * g[1] / t).sqrt()]
        ),
        law!(
            "feynman-II.11.3-sin",
            Dev,
            Feynman,
            "γ₁ sin(γ₂ t) (a driven oscillator's response)",
            "g1*sin(g2*t)",
            2,
            1,
            FEYNMAN,
            [0.0, 2.0],
            true,
            |g, t| vec![g[0] * (g[1] * t).sin()]
        ),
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
            false,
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
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_halves_as_written_are_the_halves_the_names_hash_to() {
        for law in all() {
            assert_eq!(law.half, half_of(law.name), "{}", law.name);
        }
    }

    #[test]
    fn the_zoo_has_forty_laws_with_unique_names_and_both_halves() {
        let laws = all();
        assert!(laws.len() >= 40, "{} laws", laws.len());
        let mut names: Vec<&str> = laws.iter().map(|l| l.name).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), laws.len());
        let dev = laws.iter().filter(|l| l.half == Half::Dev).count();
        assert!(dev >= 15 && laws.len() - dev >= 15, "{dev} dev laws");
        assert!(laws.iter().filter(|l| l.source == Source::Robot).count() >= 10);
        for law in &laws {
            let g = vec![0.5 * (law.feature_box[0] + law.feature_box[1]); law.params];
            let t = 0.5 * (law.time[0] + law.time[1]);
            let y = (law.f)(&g, t);
            assert_eq!(y.len(), law.outputs, "{}", law.name);
            assert!(y.iter().all(|v| v.is_finite()), "{}", law.name);
        }
    }

    #[test]
    fn every_law_s_sympy_form_is_its_closure() {
        let python = std::process::Command::new("python3")
            .args(["-c", "import sympy"])
            .output();
        if !python.is_ok_and(|o| o.status.success()) {
            assert!(
                std::env::var("CI").is_err(),
                "CI installs sympy (.ci/run); this check must run there"
            );
            eprintln!("SKIPPED: the SymPy forms of the laws are not checked (pip install sympy)");
            return;
        }
        // Three points inside each law's box; SymPy evaluates the form, Rust the closure.
        let mut cases = Vec::new();
        for law in all() {
            for k in 0..3 {
                let f = 0.2 + 0.3 * k as f64;
                let at = |b: [f64; 2], shift: f64| b[0] + (b[1] - b[0]) * (f + shift).min(0.95);
                let g: Vec<f64> = (0..law.params)
                    .map(|j| at(law.feature_box, 0.1 * j as f64))
                    .collect();
                let t = at(law.time, 0.05);
                cases.push(serde_json::json!({
                    "name": law.name, "sympy": law.sympy, "g": g, "t": t, "y": (law.f)(&g, t),
                }));
            }
        }
        let script = r#"
import json, sys
import sympy as sp
bad = []
for c in json.load(sys.stdin):
    names = {n: sp.Symbol(n) for n in ("g1", "g2", "g3", "t")}
    values = {names["g%d" % (i + 1)]: v for i, v in enumerate(c["g"])}
    values[names["t"]] = c["t"]
    forms = [sp.sympify(e, locals=names) for e in c["sympy"].split(";")]
    got = [float(f.evalf(subs=values)) for f in forms]
    if len(got) != len(c["y"]) or any(abs(a - b) > 1e-9 * max(1.0, abs(b)) for a, b in zip(got, c["y"])):
        bad.append((c["name"], got, c["y"]))
print(json.dumps(bad))
"#;
        use std::io::Write;
        let mut child = std::process::Command::new("python3")
            .args(["-c", script])
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .spawn()
            .expect("python3 runs");
        let input = serde_json::to_string(&cases).expect("json");
        child
            .stdin
            .take()
            .expect("stdin")
            .write_all(input.as_bytes())
            .expect("write");
        let out = child.wait_with_output().expect("python3 finishes");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let bad = String::from_utf8_lossy(&out.stdout);
        assert_eq!(
            bad.trim(),
            "[]",
            "laws whose SymPy form is not their closure"
        );
    }
}
