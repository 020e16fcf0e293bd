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
