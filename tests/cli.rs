//! The real binary: train → model file → eval, CSV training, and what bad input gets.

use std::path::Path;
use std::process::Command;

use crate::binary::{eqln, err, ok, quick, usage_err, words};

#[test]
fn train_then_eval_json_agrees_with_the_training_record() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let stdout = ok(&eqln(
        &quick("train --task phi4 --epochs 60 -o m.json -q"),
        d,
    ));
    assert!(stdout.contains("extrapolation MSE"), "{stdout}");
    let model: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("m.json")).unwrap()).unwrap();
    assert_eq!(model["format"], "eqln-model");
    assert_eq!(model["training"]["preset"], "default");
    assert_eq!(model["training"]["config"]["epochs"], 60);
    let json = ok(&eqln(&words("eval m.json --task phi4 --json"), d));
    let eval: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(eval["demos"].as_array().unwrap().len(), 10);
    assert_eq!(eval["training_demos"], 5);
    assert_eq!(eval["extrapolation_demos"], 5);
    // One network per output, each with its front; the picked candidates' training MSE (over
    // every training sample of their output) averages to what eval measures.
    let fronts = model["training"]["search"]["networks"].as_array().unwrap();
    assert_eq!(fronts.len(), 3);
    let mean: f64 = fronts
        .iter()
        .map(|f| {
            let picked = f["picked"].as_u64().unwrap() as usize;
            f["front"][picked]["training_mse"].as_f64().unwrap()
        })
        .sum::<f64>()
        / 3.0;
    let a = eval["training_mse"].as_f64().unwrap();
    assert!(
        (a - mean).abs() <= 1e-9 * mean.max(1e-300),
        "eval {a} vs record {mean}"
    );
    let table = ok(&eqln(&words("eval m.json --task phi4"), d));
    assert_eq!(
        table
            .lines()
            .filter(|l| l.contains("extrapolation ") && !l.contains("MSE:"))
            .count(),
        5
    );
}

#[test]
fn train_on_csv_written_by_dataset() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let hint = ok(&eqln(&words("dataset --task phi1 -o phi1.csv"), d));
    assert!(hint.contains("--train-box g1=0.155"), "{hint}");
    // `-` is not taken for a file name.
    let refused = err(&eqln(&words("dataset --task phi1 -o -"), d));
    assert!(refused.contains("not standard output"), "{refused}");
    assert!(!d.join("-").exists());
    ok(&eqln(
        &quick(
            "train --csv phi1.csv --demo-column demo --params g1 --time s --outputs x,y,z \
             --train-box g1=0.155:0.33 --feature-box g1=0.085:0.4 \
             --workspace x=-0.9:0.9,y=-0.9:0.9,z=-0.1:1.2 \
             --layers 1 --units 1 --epochs 20 --restarts 1 -o csv.json -q",
        ),
        d,
    ));
    // The CSV-trained model evaluates on the built-in task with the same split.
    let json = ok(&eqln(&words("eval csv.json --task phi1 --json"), d));
    let eval: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(eval["training_demos"], 6);
    // And on the CSV itself.
    let json = ok(&eqln(
        &words("eval csv.json --csv phi1.csv --demo-column demo --json"),
        d,
    ));
    let eval: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(eval["extrapolation_demos"], 4);

    // A CSV whose columns are named differently is read through --params/--time/--outputs.
    let text = std::fs::read_to_string(d.join("phi1.csv")).unwrap();
    let (header, rows) = text.split_once('\n').unwrap();
    assert_eq!(header, "demo,g1,s,x,y,z");
    std::fs::write(
        d.join("renamed.csv"),
        format!("run,height,time,px,py,pz\n{rows}"),
    )
    .unwrap();
    let e = err(&eqln(&words("eval csv.json --csv renamed.csv"), d));
    assert!(e.contains("renamed.csv") && e.contains("g1"), "{e}");
    let renamed = ok(&eqln(
        &words(
            "eval csv.json --csv renamed.csv --demo-column run --params height --time time \
             --outputs px,py,pz --json",
        ),
        d,
    ));
    let renamed: serde_json::Value = serde_json::from_str(&renamed).unwrap();
    assert_eq!(renamed["demos"], eval["demos"]);
    assert_eq!(renamed["outputs"], eval["outputs"]);
    let e = err(&eqln(
        &words("eval csv.json --csv renamed.csv --params height,time"),
        d,
    ));
    assert!(
        e.contains("--params names 2 columns, the model has 1 (g1)"),
        "{e}"
    );
}

#[test]
fn bad_inputs_name_the_file_and_leave_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(
        d.join("bad.json"),
        "{\"format\": \"eqln-model\", \"version\": 1, ",
    )
    .unwrap();
    let e = err(&eqln(&words("eval bad.json --task toy"), d));
    assert!(e.contains("bad.json:1:"), "{e}");

    std::fs::write(d.join("bad.csv"), "g,t,x\n0,0,1\n0,0.5,oops\n").unwrap();
    let e = err(&eqln(
        &words("train --csv bad.csv --params g --time t --outputs x -o out.json"),
        d,
    ));
    assert!(e.contains("bad.csv:line 3, column `x`"), "{e}");
    assert!(!d.join("out.json").exists());

    let e = usage_err(&eqln(&words("train --task phi9 -o out.json"), d));
    assert!(
        e.contains("invalid value 'phi9'") && e.contains("possible values: toy, phi1"),
        "{e}"
    );

    let e = err(&eqln(&words("train --task toy --epochs 0 -o out.json"), d));
    assert!(e.contains("epochs"), "{e}");

    // Divergence: an absurd learning rate; no model is written.
    let e = err(&eqln(
        &quick("train --task phi1 --epochs 20 --lr 1e150 -o out.json"),
        d,
    ));
    assert!(e.contains("diverged"), "{e}");
    // The paper preset's trainer names the epoch.
    let e = err(&eqln(
        &words("train --task phi1 --preset paper --epochs 20 --lr 1e150 -o out.json"),
        d,
    ));
    assert!(e.contains("diverged at epoch"), "{e}");
    assert!(!d.join("out.json").exists());

    let e = err(&eqln(&words("eval missing.json --task toy"), d));
    assert!(e.contains("missing.json"), "{e}");

    // A model from one task refuses another task's demonstrations.
    ok(&eqln(
        &quick("train --task toy --epochs 4 -o toy.json -q"),
        d,
    ));
    let e = err(&eqln(&words("eval toy.json --task phi1"), d));
    assert!(e.contains("parameters"), "{e}");

    std::fs::write(d.join("cfg.json"), "{\"epohcs\": 3}").unwrap();
    let e = err(&eqln(
        &words("train --task toy --config cfg.json -o out.json"),
        d,
    ));
    assert!(
        e.contains("cfg.json") && e.contains("unknown field `epohcs`"),
        "{e}"
    );
}

#[test]
fn demo_runs_with_a_short_schedule() {
    let dir = tempfile::tempdir().unwrap();
    let out = ok(&eqln(
        &words("demo --epochs 40 --restarts 2 --out demo -q"),
        dir.path(),
    ));
    assert!(
        out.contains("training MSE") && out.contains("extrapolation MSE"),
        "{out}"
    );
    assert!(dir.path().join("demo/model.json").exists());
}

#[test]
fn demo_writes_the_model_and_its_generated_code() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let stdout = ok(&eqln(
        &words("demo --out out --epochs 60 --restarts 2 -q"),
        d,
    ));
    assert!(stdout.contains("extrapolation MSE"), "{stdout}");
    for f in ["model.json", "traj.rs", "traj.c", "traj.h"] {
        assert!(d.join("out").join(f).is_file(), "{f} missing:\n{stdout}");
    }
    let rs = std::fs::read_to_string(d.join("out/traj.rs")).unwrap();
    assert!(rs.contains("pub fn traj(gamma: &[f64; 1], t: f64) -> [f64; 1]"));
    assert!(rs.contains("pub fn traj_dt2("));
    let c = std::fs::read_to_string(d.join("out/traj.c")).unwrap();
    assert!(c.contains("#include \"traj.h\""));
}

#[test]
fn reproduce_quick_writes_a_report_with_every_method_and_the_plots() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let stdout = ok(&eqln(&words("reproduce --task phi1 --quick --out r -q"), d));
    let report = std::fs::read_to_string(d.join("r/report.md")).unwrap();
    assert_eq!(
        stdout.trim_end().lines().last().unwrap_or(""),
        format!(
            "report written to {}",
            Path::new("r").join("report.md").display()
        )
    );
    let methods = [
        "TP-EQLN (default preset)",
        "TP-EQLN (paper preset)",
        "EQLN without γ",
        "TP-EQLN without cos",
        "TP-EQLN without σ",
        "TP-EQLN without product",
        "TP-EQLN without sech",
        "MLP (2×16 tanh)",
        "GP (RBF, ARD)",
        "GMR (5 components)",
        "TP-GMM (5 components, given test frames)",
        "CNMP (4×128, 300 steps)",
    ];
    // Every method has a row of finite scores: 4 MSEs, 4 highest-point errors (Φ1), seconds.
    for method in methods {
        let row = report
            .lines()
            .find(|l| l.starts_with(&format!("| {method} |")))
            .unwrap_or_else(|| panic!("{method} missing:\n{report}"));
        let cells: Vec<&str> = row.trim_matches('|').split('|').map(str::trim).collect();
        assert_eq!(cells.len(), 10, "{row}");
        for c in &cells[1..] {
            let v: f64 = c.parse().unwrap_or_else(|_| panic!("`{c}` in {row}"));
            assert!(v.is_finite() && v >= 0.0, "{row}");
        }
    }
    for rival in ["EQLN without γ", "MLP", "GP", "GMR", "TP-GMM", "CNMP"] {
        assert!(
            report.lines().any(|l| l.starts_with(&format!("| {rival}"))
                && (l.contains("| yes |") || l.contains("| **no** |"))),
            "no verdict for {rival}:\n{report}"
        );
    }
    for figure in [
        "phi1-trajectories",
        "phi1-mse",
        "phi1-pareto",
        "phi1-cnmp-loss",
    ] {
        assert!(report.contains(&format!("({figure}.png)")), "{report}");
        let png = std::fs::read(d.join(format!("r/{figure}.png"))).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{figure}.png is not a PNG");
        assert!(png.len() > 20_000, "{figure}.png is nearly empty");
        let svg = std::fs::read_to_string(d.join(format!("r/{figure}.svg"))).unwrap();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        if figure.ends_with("pareto") {
            // One curve per output, complexity against validation error.
            for output in ["x", "y", "z"] {
                assert!(
                    svg.contains(&format!("phi1: {output}")),
                    "{figure}.svg: {output}"
                );
            }
            continue;
        }
        if figure.ends_with("cnmp-loss") {
            assert!(
                svg.contains("training steps"),
                "{figure}.svg has no step axis"
            );
            continue;
        }
        for method in methods
            .iter()
            .filter(|m| !m.contains("without") || m.contains('γ'))
        {
            assert!(
                svg.contains(method),
                "{figure}.svg has no legend entry {method}"
            );
        }
    }
    // The score file: a header and one row per scored demonstration: 10 of the task's own,
    // 4 beyond and the far ones that stay inside the workspace.
    let csv = std::fs::read_to_string(d.join("r/phi1-scores.csv")).unwrap();
    let far = eqln_core::data::BuiltinTask::Phi1.far().len();
    assert!(far >= 1);
    assert_eq!(csv.lines().count(), 1 + 10 + 4 + far, "{csv}");
    assert!(csv
        .lines()
        .next()
        .unwrap_or("")
        .contains("mse GP (RBF, ARD)"));
    assert!(d.join("r/phi1-tp-eqln.json").is_file());
    // No temporary file is left behind.
    for entry in std::fs::read_dir(d.join("r")).unwrap() {
        let name = entry.unwrap().file_name();
        assert!(
            !name.to_string_lossy().starts_with('.'),
            "{name:?} left behind"
        );
    }
    // The toy task prints its learned equation beside the ground truth.
    ok(&eqln(&words("reproduce --task toy --quick --out t -q"), d));
    let toy = std::fs::read_to_string(d.join("t/report.md")).unwrap();
    assert!(toy.contains("Ground truth"), "{toy}");
    // TP-GMM needs positions to put frames at; the 1-D toy function has none.
    assert!(toy.contains("| CNMP (4×128, 300 steps) |"), "{toy}");
    assert!(!toy.contains("| TP-GMM"), "{toy}");
    let err = usage_err(&eqln(&words("reproduce --task phi9 --quick --out r2"), d));
    assert!(
        err.contains("phi9") && err.contains("possible values: all, toy"),
        "{err}"
    );
}

#[test]
fn sharded_search_merges_to_the_unsharded_model_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = quick("train --task phi4 --seed 3 -q");
    let mut whole = base.clone();
    whole.extend(["-o", "whole.json"]);
    ok(&eqln(&whole, d));
    // Three processes at once, one share each (as a job array would run them).
    let children: Vec<_> = (0..3)
        .map(|k| {
            let shard = format!("{k}/3");
            Command::new(env!("CARGO_BIN_EXE_eqln"))
                .args(&base)
                .args(["--shard", &shard, "--out", "shards"])
                .current_dir(d)
                .output()
        })
        .collect();
    for c in children {
        let out = c.unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let stdout = ok(&eqln(&words("select shards -o merged.json"), d));
    assert!(stdout.contains("merged 3 shards"), "{stdout}");
    let a = std::fs::read(d.join("whole.json")).unwrap();
    let b = std::fs::read(d.join("merged.json")).unwrap();
    assert!(a == b, "the merged model differs from the unsharded one");
    // The picked equations and the front are shown.
    let front = ok(&eqln(&words("show merged.json --pareto"), d));
    assert!(
        front.contains("network for y") && front.contains("* "),
        "{front}"
    );
    let shown = ok(&eqln(&words("show merged.json --pick 0"), d));
    assert!(shown.starts_with("x = "), "{shown}");
    // A missing share and a share of another search are refused.
    std::fs::rename(d.join("shards/shard-1-of-3.json"), d.join("s1.json")).unwrap();
    let e = err(&eqln(&words("select shards -o m2.json"), d));
    assert!(e.contains("shard 1/3 is missing"), "{e}");
    let other = quick("train --task phi4 --seed 4 -q --shard 1/3 --out shards");
    ok(&eqln(&other, d));
    let e = err(&eqln(&words("select shards -o m2.json"), d));
    assert!(e.contains("another search"), "{e}");
    assert!(!d.join("m2.json").exists());
    // Shards are untrusted input: demonstrations that are not the fingerprinted ones and a
    // finalist of the wrong shape are refused with the place, not merged or panicked on.
    std::fs::rename(d.join("s1.json"), d.join("shards/shard-1-of-3.json")).unwrap();
    let shard0 = d.join("shards/shard-0-of-3.json");
    let pristine = std::fs::read_to_string(&shard0).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&pristine).unwrap();
    let y = v["demos"][0]["values"][1].as_f64().unwrap();
    v["demos"][0]["values"][1] = serde_json::json!(y + 1e-3);
    std::fs::write(&shard0, v.to_string()).unwrap();
    let e = err(&eqln(&words("select shards -o m2.json"), d));
    assert!(e.contains("do not match their fingerprint"), "{e}");
    let mut v: serde_json::Value = serde_json::from_str(&pristine).unwrap();
    v["brackets"][0]["finalists"][0]["network"]["output"]["bias"] = serde_json::json!([]);
    std::fs::write(&shard0, v.to_string()).unwrap();
    let e = err(&eqln(&words("select shards -o m2.json"), d));
    assert!(
        e.contains("shard 0/3") && e.contains("brackets[0].finalists[0].network"),
        "{e}"
    );
    assert!(!d.join("m2.json").exists());
}

#[test]
fn a_builtin_task_and_its_training_rows_as_csv_give_the_same_search() {
    // The search may only use what a user's demonstrations hold: the built-in task and its
    // training rows exported to CSV (no boxes, no workspace, no task name) must agree.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    ok(&eqln(
        &quick("train --task phi4 -o builtin.json --seed 5 -q"),
        d,
    ));
    ok(&eqln(
        &words("dataset --task phi4 --split training -o rows.csv"),
        d,
    ));
    ok(&eqln(
        &quick(
            "train --csv rows.csv --demo-column demo --params g1 --time s --outputs x,y,z \
             -o csv.json --seed 5 -q",
        ),
        d,
    ));
    let read = |name: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(d.join(name)).unwrap()).unwrap()
    };
    let (a, b) = (read("builtin.json"), read("csv.json"));
    assert_eq!(a["networks"], b["networks"], "the networks differ");
    assert_eq!(
        a["training"]["search"], b["training"]["search"],
        "the fronts differ"
    );
}

#[test]
fn a_closed_pipe_is_not_an_error() {
    // `eqln show model.json | head`: the reader is gone before eqln writes anything.
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let model = root.join("generated/models/phi2.json");
    let model = model.to_str().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("toy.csv");
    let csv = csv.to_str().unwrap();
    let eqln = env!("CARGO_BIN_EXE_eqln");
    let export = env!("CARGO_BIN_EXE_eqln-export");
    for (program, args) in [
        (eqln, vec!["show", model]),
        (eqln, vec!["show", model, "--pareto"]),
        (eqln, vec!["eval", model, "--task", "phi2"]),
        (eqln, vec!["dataset", "--task", "toy", "-o", csv]),
        (eqln, vec!["export", model, "--lang", "c"]),
        (export, vec![model, "--lang", "rust"]),
        (export, vec![model, "--lang", "c"]),
    ] {
        let mut child = Command::new(program)
            .args(&args)
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let out = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{args:?}: {:?}\n{stderr}", out.status);
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
}

#[test]
fn an_io_error_names_its_cause_once() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing.json");
    for (path, cause) in [
        (missing.as_path(), "os error"),
        (dir.path(), "not a regular file but a folder"),
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_eqln"))
            .args(["show", path.to_str().unwrap()])
            .output()
            .unwrap();
        assert!(!out.status.success());
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains(path.to_str().unwrap()), "{stderr}");
        assert!(stderr.contains("reading"), "{stderr}");
        assert_eq!(stderr.matches(cause).count(), 1, "{stderr}");
    }
}

#[test]
fn a_time_budget_returns_the_best_model_found_when_it_runs_out() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // Two families per network, so that a budget can stop a search half-way.
    std::fs::write(
        d.join("two-families.json"),
        r#"{"space": {"unit_sets": [{"units": ["id", "sin", "cos", "mul"], "shapes": [[1, 1], [2, 1]]}],
            "l1": [0.00004], "starts": 2}, "epochs": 60, "polish_iterations": [10, 20],
            "term_attempts": 4}"#,
    )
    .unwrap();
    let base = words("train --task phi4 --config two-families.json --seed 2 -q");
    let run = |extra: &[&str], out: &str| {
        let mut args = base.clone();
        args.extend(extra);
        args.extend(["-o", out]);
        eqln(&args, d)
    };
    // A budget that does not run out changes nothing.
    ok(&run(&[], "plain.json"));
    ok(&run(&["--time-budget", "100000"], "roomy.json"));
    assert_eq!(
        std::fs::read(d.join("plain.json")).unwrap(),
        std::fs::read(d.join("roomy.json")).unwrap()
    );
    // One that has run out before the search starts still gives every network a candidate,
    // the closed forms, which come before any bracket, and says so.
    let stdout = ok(&run(&["--time-budget", "1e-9"], "short.json"));
    assert!(
        stdout.contains("the time budget ran out: the closed forms and 0 of 6 brackets"),
        "{stdout}"
    );
    let model = eqln_core::model::Model::load(&d.join("short.json")).unwrap();
    assert_eq!(model.training["time_budget"]["finished_brackets"], 0);
    assert_eq!(model.training["time_budget"]["brackets"], 6);
    // Not a number of seconds, and with --shard or the paper preset: refused.
    usage_err(&run(&["--time-budget", "0"], "x.json"));
    usage_err(&run(&["--time-budget", "-3"], "x.json"));
    let mut args: Vec<&str> = base.to_vec();
    args.extend(["--time-budget", "5", "--shard", "0/2", "--out", "s"]);
    usage_err(&eqln(&args, d));
    let e = err(&eqln(
        &words("train --task toy --preset paper --time-budget 5 -o p.json"),
        d,
    ));
    assert!(e.contains("--time-budget"), "{e}");
}
