//! `eqln show`: the SymPy output evaluates like the network (checked by Python's sympy), and
//! the text and LaTeX outputs of a committed model match their golden files.

use std::path::{Path, PathBuf};
use std::process::Command;

use eqln_core::model::Model;

fn eqln(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_eqln"))
        .args(args)
        .output()
        .expect("the eqln binary runs");
    assert!(
        out.status.success(),
        "eqln {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8 output")
}

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join(name)
}

fn sympy_available() -> bool {
    Command::new("python3")
        .args(["-c", "import sympy"])
        .status()
        .is_ok_and(|s| s.success())
}

/// Evaluates the SymPy script's outputs at `points` with sympy itself.
fn sympy_values(script: &str, points: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("eq.py");
    std::fs::write(&path, script).unwrap();
    // sympy parses and builds every expression; lambdify then evaluates them in floats
    // (exact evalf on a three-layer expansion takes minutes).
    let driver = format!(
        "import json, math, sys\nexec(open({:?}).read())\nfrom sympy import lambdify\n\
         sech_ = lambda x: 2 * math.exp(-abs(x)) / (1 + math.exp(-2 * abs(x)))\n\
         f = lambdify(inputs, outputs, modules=[{{'sech': sech_}}, 'math'])\n\
         points = json.loads(sys.stdin.read())\n\
         print(json.dumps([[float(v) for v in f(*p)] for p in points]))\n",
        path.display().to_string()
    );
    let mut child = Command::new("python3")
        .args(["-c", &driver])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    use std::io::Write;
    child
        .stdin
        .take()
        .unwrap()
        .write_all(serde_json::to_string(points).unwrap().as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "python failed");
    serde_json::from_slice(&out.stdout).unwrap()
}

fn check_sympy(model_path: &Path) {
    let model = Model::load(model_path).unwrap();
    let script = eqln(&["show", model_path.to_str().unwrap(), "--format", "sympy"]);
    let n = model.params.len();
    let mut points = Vec::new();
    for k in 0..200 {
        // Inside and outside the feature box and time range.
        let f = |i: usize, [lo, hi]: [f64; 2]| {
            let u = ((k * 7919 + i * 104729) % 1000) as f64 / 999.0;
            lo - 0.5 * (hi - lo) + 2.0 * (hi - lo) * u
        };
        let mut p: Vec<f64> = model
            .domain
            .feature_box
            .iter()
            .enumerate()
            .map(|(i, b)| f(i, *b))
            .collect();
        p.push(f(n, model.domain.time));
        points.push(p);
    }
    let got = sympy_values(&script, &points);
    for (p, g) in points.iter().zip(&got) {
        let want = model.predict(&p[..n], p[n]);
        for (a, b) in want.iter().zip(g) {
            let err = (a - b).abs() / a.abs().max(1.0);
            assert!(err <= 1e-9, "at {p:?}: network {a}, sympy {b} ({err:e})");
        }
    }
}

#[test]
fn sympy_output_evaluates_like_the_network() {
    if !sympy_available() {
        crate::skip::skip("Python's sympy (pip install sympy)");
        return;
    }
    check_sympy(&data("data/toy-model.json"));
    // A trained three-layer model with three outputs (`eqln train --task phi2 --seed 0`).
    check_sympy(&data("data/phi2-model.json"));
}

/// Compares with a golden file; `EQLN_BLESS=1` rewrites it instead.
fn golden(name: &str, actual: &str) {
    let path = data(&format!("golden/{name}"));
    if let Some(diff) = crate::bless::compare(&path, actual) {
        panic!(
            "{diff}\n(if the change is intended: EQLN_BLESS=1 cargo test, then review the diff)"
        );
    }
}

#[test]
fn text_and_latex_match_golden_files() {
    let model = data("data/toy-model.json");
    let m = model.to_str().unwrap();
    golden("toy-model.txt", &eqln(&["show", m, "--digits", "3"]));
    golden(
        "toy-model.tex",
        &eqln(&["show", m, "--format", "latex", "--digits", "4"]),
    );
}

#[test]
fn bounds_are_printed_and_enclose_the_samples() {
    let out = eqln(&[
        "show",
        data("data/toy-model.json").to_str().unwrap(),
        "--bounds",
        "--box",
        "g=1:2",
    ]);
    let line = out
        .lines()
        .find(|l| l.trim_start().starts_with("f ∈"))
        .unwrap();
    assert!(out.contains("g ∈ [1, 2], t ∈ [0, 10]"), "{out}");
    let nums: Vec<f64> = line
        .split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-' || c == 'e'))
        .filter_map(|s| s.parse().ok())
        .collect();
    let (lo, hi, slo, shi) = (nums[0], nums[1], nums[2], nums[3]);
    assert!(lo <= slo && shi <= hi, "{line}");
}

#[test]
fn a_constant_output_is_reported_as_enclosed_exactly() {
    // Φ4's x is exactly 0 (the lid turns in the y-z plane): no width to compare with.
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let model = root.join("generated/models/phi4.json");
    let out = eqln(&["show", model.to_str().unwrap(), "--bounds"]);
    let line = out
        .lines()
        .find(|l| l.trim_start().starts_with("x ∈"))
        .unwrap_or_else(|| panic!("{out}"));
    assert!(line.contains("constant, enclosed exactly"), "{line}");
    assert!(!out.contains("NaN"), "{out}");
}

fn committed(task: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("generated/models/{task}.json"))
}

const TASKS: [&str; 5] = ["toy", "phi1", "phi2", "phi3", "phi4"];

#[test]
fn the_committed_models_print_as_their_laws() {
    let show = |task: &str| eqln(&["show", committed(task).to_str().unwrap()]);
    let phi1 = show("phi1");
    // A Gaussian in completed-square form, centre 0.5 and width 0.21, normalised.
    assert!(
        phi1.contains("z = γ₁·exp(−(s − 0.5)²/(2·0.21²))/(0.21·√(2π))\n"),
        "{phi1}"
    );
    assert!(phi1.contains("x = −sin(10°)·s + 0.57\n"), "{phi1}");
    let phi4 = show("phi4");
    assert!(
        phi4.contains("y = (γ₁ + 0.15)·(1 − cos(π·s/2))\n"),
        "{phi4}"
    );
    assert!(phi4.contains("z = (γ₁ + 0.15)·sin(π·s/2)\n"), "{phi4}");
    assert!(phi4.contains("recognised constants"), "{phi4}");
    // The toy task's fit is the law to 1e-12 in some constants: they round to it.
    let toy = eqln(&["show", committed("toy").to_str().unwrap(), "--digits", "4"]);
    assert!(
        toy.contains("0.2·sin(1.4·γ + 0.8)") && toy.contains("− 0.5·cos(0.15·γ − 1.2·t + 1.8)"),
        "{toy}"
    );
    // --no-snap prints the numbers as computed.
    let raw = eqln(&["show", committed("phi4").to_str().unwrap(), "--no-snap"]);
    assert!(
        raw.contains("1.5707963267948966·s") && !raw.contains('π'),
        "{raw}"
    );
}

/// The numbers of the `  name: …` lines after the line starting with `heading`.
fn report(out: &str, heading: &str) -> Vec<(String, Vec<f64>)> {
    report_lines(out, heading)
        .into_iter()
        .map(|(name, nums, _)| (name, nums))
        .collect()
}

/// [`report`] with each line's text.
fn report_lines(out: &str, heading: &str) -> Vec<(String, Vec<f64>, String)> {
    let mut lines = out.lines().skip_while(|l| !l.starts_with(heading)).skip(1);
    let mut rows = Vec::new();
    while let Some(l) = lines.next().filter(|l| l.starts_with("  ")) {
        let (name, rest) = l.trim().split_once(':').unwrap();
        let nums = rest
            .split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-' || c == 'e'))
            .filter_map(|s| s.parse().ok())
            .collect();
        rows.push((name.to_string(), nums, l.to_string()));
    }
    rows
}

#[test]
fn rounding_every_committed_model_to_three_digits_is_proven_within_a_thousandth_of_its_range() {
    for task in TASKS {
        let out = eqln(&["show", committed(task).to_str().unwrap(), "--digits", "3"]);
        let rows = report(&out, "rounded to 3 significant digits");
        assert!(!rows.is_empty(), "{out}");
        for (name, nums) in rows {
            // sampled, its fraction of the range, proven, its fraction of the range
            let (sampled, proven, fraction) = (nums[0], nums[2], nums[3]);
            assert!(sampled <= proven, "{task} {name}: {out}");
            assert!(fraction <= 1e-3, "{task} {name}: {out}");
        }
    }
}

#[test]
fn digits_auto_proves_its_tolerance_on_every_committed_model() {
    for task in TASKS {
        for tolerance in ["1e-3", "1e-5"] {
            let out = eqln(&[
                "show",
                committed(task).to_str().unwrap(),
                "--digits",
                "auto",
                "--no-snap",
                "--tolerance",
                tolerance,
            ]);
            let rows = report_lines(&out, "proven over");
            assert!(!rows.is_empty(), "{out}");
            assert!(!out.contains("NOT within"), "{task}: {out}");
            for (name, nums, line) in rows {
                // `≤ bound (tolerance t)`, or `≤ bound (the output is 0 over the box)`.
                let tolerance = if line.contains("the output is 0") {
                    1e-300
                } else {
                    nums[1]
                };
                assert!(nums[0] <= tolerance, "{task} {name}: {out}");
            }
        }
    }
}

#[test]
fn printed_size_follows_the_dag() {
    // The committed models and, where present, the law zoo's saved models.
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut models: Vec<PathBuf> = TASKS.iter().map(|t| committed(t)).collect();
    for dir in [
        "docs/zoo/dev-clean-full",
        "docs/zoo/test-clean-full",
        "docs/zoo/runs/2-refinement/test-clean",
    ] {
        if let Ok(entries) = std::fs::read_dir(root.join(dir)) {
            models.extend(
                entries
                    .filter_map(|e| e.ok().map(|e| e.path()))
                    .filter(|p| p.to_string_lossy().ends_with(".model.json")),
            );
        }
    }
    assert!(models.len() > TASKS.len(), "the zoo's models are committed");
    for m in models {
        let out = eqln(&["show", m.to_str().unwrap(), "--digits", "4"]);
        let line = out.lines().find(|l| l.starts_with("size:")).unwrap();
        let per_node: f64 = line
            .split('(')
            .nth(1)
            .and_then(|s| s.split_whitespace().next())
            .and_then(|s| s.parse().ok())
            .unwrap();
        assert!(per_node <= 40.0, "{}: {line}", m.display());
    }
}

#[test]
fn bad_digits_and_tolerances_are_refused_by_name() {
    let model = committed("phi1");
    for (args, says) in [
        (
            vec!["--digits", "0"],
            "neither a number of digits from 1 to 17 nor `auto`",
        ),
        (vec!["--digits", "many"], "neither a number of digits"),
        (
            vec!["--digits", "auto", "--tolerance", "2"],
            "--tolerance 2",
        ),
        (
            vec!["--digits", "auto", "--expanded"],
            "--digits auto works on the factored form",
        ),
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_eqln"))
            .arg("show")
            .arg(&model)
            .args(&args)
            .output()
            .unwrap();
        assert!(!out.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(says), "{args:?}: {err}");
    }
}

#[test]
fn the_committed_models_sympy_scripts_evaluate_like_the_network() {
    if !sympy_available() {
        crate::skip::skip("Python's sympy (pip install sympy)");
        return;
    }
    // π, sin(10°) and the normal density's √(2π) as SymPy writes them.
    for task in TASKS {
        check_sympy(&committed(task));
    }
}
