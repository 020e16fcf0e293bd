//! The laws of the zoo: f(γ, t) from the Feynman symbolic-regression database (AI Feynman,
//! Udrescu & Tegmark 2020: its equations with 2–3 variables, the last variable as time and the
//! others as task parameters, each over the database's range U(1, 5) as the feature box), the
//! 2-variable Nguyen and Keijzer benchmarks, and robot skills of our own.
//!
//! Every law carries its half, `dev` or `test`, as written text: [`half_of`] is the rule
//! that chose it (a hash of the name), and a test checks that the table still follows it, so
//! that no law can be moved between halves after the fact. Decisions about the search are made
//! on `dev`; `test` is run to report.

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
#[derive(Clone, Copy)]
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
    /// products, `sech`, `exp`, square, the analytic quotient, the Gaussian, and the reciprocal
    /// of a quantity that keeps one sign over the feature box and time range): judged by hand,
    /// from the formula alone. (Before the reciprocal joined the library, 2026-12-24, the
    /// quotients of the Feynman laws and `keijzer-14` were not.)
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

mod benchmarks;
mod feynman;
mod robot;

/// Every law of the zoo: Feynman, then Nguyen and Keijzer, then the robot skills.
pub fn all() -> Vec<Law> {
    (feynman::LAWS.iter())
        .chain(benchmarks::LAWS)
        .chain(robot::LAWS)
        .copied()
        .collect()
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
