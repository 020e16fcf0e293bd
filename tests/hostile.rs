//! Hostile inputs, round two (issue 28): one regression test per defect found by attacking the
//! landed binary, each with the case that broke. The f32 property test is in `export.rs`, the
//! C pair under SIGKILL in `reliability.rs`, the SymPy names in codegen's unit tests and the
//! function-name property test in `untrusted_names.rs`.

use std::path::Path;
use std::process::{Command, Stdio};

use crate::binary::{eqln, files_in, quick, refused, train_csv, words, QUICK_SEARCH};

const EXP_MODEL: &str = r#"{"format":"eqln-model","version":1,"params":["g"],"time":"t","outputs":["f"],"domain":{"feature_box":[[0.0,3.0]],"training_box":[[1.0,2.0]],"time":[0.0,10.0]},"workspace":null,"networks":[{"outputs":[0],"hidden":[{"units":{"exp":1},"weights":[[0,10]],"bias":[0]}],"output":{"weights":[[1]],"bias":[0]}}]}"#;

/// Defect 1: `exp(10 t)` over t in [0, 10] was exported to f32 with exit 0 and gave inf; a
/// `sin` of weight 3.4e38 gave NaN. Both are refused now in f32 (and still exported in f64).
#[test]
fn f32_export_that_would_overflow_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let sin_model = EXP_MODEL
        .replace(r#""exp":1"#, r#""sin":1"#)
        .replace("[[0,10]]", "[[0,3.4e38]]");
    std::fs::write(d.join("exp.json"), EXP_MODEL).unwrap();
    std::fs::write(d.join("sin.json"), sin_model).unwrap();
    for model in ["exp.json", "sin.json"] {
        for (lang, math) in [("c", "std"), ("rust", "std"), ("c", "builtin")] {
            let line =
                format!("export {model} --lang {lang} --precision f32 --math {math} -o out.c");
            let out = eqln(&words(&line), d);
            let e = refused(&out);
            assert!(e.contains("f32") && e.contains("--precision f64"), "{e}");
            // The bound is in scientific notation, not 300 digits.
            assert!(e.len() < 600, "{e}");
        }
    }
    assert_eq!(files_in(d), ["exp.json", "sin.json"]);
    let out = eqln(&words("export exp.json --lang c -o out.c"), d);
    assert!(out.status.success(), "{out:?}");
}

/// Defect 3: two hidden layers of n `sin` units took 42 s to export at n = 400 (a 0.33 MB
/// file) and over 120 s at n = 1000: the deviation grid, the rounding of the printed
/// equations and the finiteness proof each did a fixed number of points times the model's
/// size. Each now has a budget: the header says how many points were measured.
#[test]
fn export_work_is_bounded_for_a_large_model() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let n = 300;
    let row = |cols: usize, k: usize| -> String {
        let v: Vec<String> = (0..cols)
            .map(|j| ((j * 7 + k * 3) % 9 + 1).to_string())
            .collect();
        format!("[{}]", v.join(","))
    };
    let layer = |rows: usize, cols: usize| -> String {
        let v: Vec<String> = (0..rows).map(|k| row(cols, k)).collect();
        format!("[{}]", v.join(","))
    };
    let zeros = format!("[{}]", vec!["0"; n].join(","));
    let model = format!(
        r#"{{"format":"eqln-model","version":1,"params":["g"],"time":"t","outputs":["f"],"domain":{{"feature_box":[[0.0,1.0]],"training_box":[[0.2,0.8]],"time":[0.0,1.0]}},"workspace":null,"networks":[{{"outputs":[0],"hidden":[{{"units":{{"sin":{n}}},"weights":{},"bias":{zeros}}},{{"units":{{"sin":{n}}},"weights":{},"bias":{zeros}}}],"output":{{"weights":{},"bias":[0]}}}}]}}"#,
        layer(n, 2),
        layer(n, n),
        layer(1, n)
    );
    std::fs::write(d.join("big.json"), model).unwrap();
    let out = eqln(&words("export big.json --lang c -o big.c"), d);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let header = std::fs::read_to_string(d.join("big.h")).unwrap();
    let points: usize = header
        .split("measured at export over ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|s| s.parse().ok())
        .unwrap();
    assert!(points < 10_000, "{points} points: no budget applied");
}

/// A sharded search of phi4 in `d/shards` (3 shards).
fn shards(d: &Path) {
    for k in 0..3 {
        let line = format!("train --task phi4 --seed 3 -q --shard {k}/3 --out shards");
        let out = eqln(&quick(&line), d);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

fn edit_shard(d: &Path, k: usize, edit: impl FnOnce(&mut serde_json::Value)) -> String {
    let path = d.join(format!("shards/shard-{k}-of-3.json"));
    let pristine = std::fs::read_to_string(&path).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&pristine).unwrap();
    edit(&mut v);
    std::fs::write(&path, v.to_string()).unwrap();
    pristine
}

/// Defects 4, 5, 8 and 9 on `eqln select`: a crafted shard count made it exit 101 (capacity
/// overflow, 2^63) or 134 (allocation failure, 2^60); a link to /dev/zero grew until killed
/// and a FIFO hung; a bracket moved into another shard silently replaced the real one, and
/// altered demonstrations in any shard but the first were accepted; a task name's escape
/// sequence reached the terminal raw.
#[test]
fn select_refuses_crafted_shards_with_their_place() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    shards(d);
    let select = |d: &Path| eqln(&words("select shards -o m.json"), d);
    assert!(select(d).status.success());
    std::fs::remove_file(d.join("m.json")).unwrap();

    for count in [9_223_372_036_854_775_808u64, 1 << 60, 100_001] {
        let mut pristine = Vec::new();
        for k in 0..3 {
            pristine.push(edit_shard(d, k, |v| {
                v["shard"][1] = serde_json::json!(count)
            }));
        }
        let e = refused(&select(d));
        assert!(e.contains("1 to 100000 shards"), "{e}");
        for (k, text) in pristine.iter().enumerate() {
            std::fs::write(d.join(format!("shards/shard-{k}-of-3.json")), text).unwrap();
        }
    }

    // A bracket of shard 0 placed in shard 1.
    let shard0: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("shards/shard-0-of-3.json")).unwrap())
            .unwrap();
    let moved = shard0["brackets"][0].clone();
    let pristine = edit_shard(d, 1, |v| v["brackets"][0] = moved);
    let e = refused(&select(d));
    assert!(
        e.contains("shard 1/3") && e.contains("belongs to shard 0/3"),
        "{e}"
    );
    std::fs::write(d.join("shards/shard-1-of-3.json"), &pristine).unwrap();

    // Altered demonstrations in shard 2 (not the first).
    let pristine = edit_shard(d, 2, |v| {
        let y = v["demos"][0]["values"][1].as_f64().unwrap();
        v["demos"][0]["values"][1] = serde_json::json!(y + 1e-3);
    });
    let e = refused(&select(d));
    assert!(e.contains("shard 2/3") && e.contains("demos"), "{e}");
    std::fs::write(d.join("shards/shard-2-of-3.json"), &pristine).unwrap();

    // A task name with terminal escapes, in every shard (it is then the same search): the
    // message shows them escaped.
    let mut pristine = Vec::new();
    for k in 0..3 {
        pristine.push(edit_shard(d, k, |v| {
            v["header"]["task"] = serde_json::json!("\u{1b}]0;pwned\u{7}\u{1b}[2J")
        }));
    }
    let out = select(d);
    let all = [out.stdout.as_slice(), out.stderr.as_slice()].concat();
    assert!(!all.contains(&0x1b), "{}", String::from_utf8_lossy(&all));
    for (k, text) in pristine.iter().enumerate() {
        std::fs::write(d.join(format!("shards/shard-{k}-of-3.json")), text).unwrap();
    }
    let _ = std::fs::remove_file(d.join("m.json"));

    // Not regular files: a link to /dev/zero and a FIFO.
    std::os::unix::fs::symlink("/dev/zero", d.join("shards/shard-7-of-2.json")).unwrap();
    let e = refused(&select(d));
    assert!(e.contains("not a regular file but a device"), "{e}");
    std::fs::remove_file(d.join("shards/shard-7-of-2.json")).unwrap();
    let fifo = d.join("shards/shard-8-of-2.json");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let e = refused(&select(d));
    assert!(e.contains("not a regular file but a FIFO"), "{e}");
    assert!(!d.join("m.json").exists());
}

/// Defect 5: `show /dev/zero` reached 2.1 GB; `train --csv /dev/zero` and `eval --csv
/// /dev/zero` exited 134.
#[test]
fn devices_are_refused_as_model_and_csv_files() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("m.json"), EXP_MODEL).unwrap();
    let cases: [&[&str]; 4] = [
        &["show", "/dev/zero"],
        &words("export /dev/zero --lang c"),
        &words("train --csv /dev/zero --params g --time t --outputs f -o x.json"),
        &words("eval m.json --csv /dev/zero --params g --time t --outputs f"),
    ];
    for args in cases {
        let e = refused(&eqln(args, d));
        assert!(
            e.contains("/dev/zero") && e.contains("not a regular file"),
            "{args:?}: {e}"
        );
    }
}

/// Defects 6 and 7: `--name _1` (and `_1x`) panicked on the struct name `1`; `--lang c --name
/// int` (or `double`, `sin`, `eqln_sigmoid`, `main`) wrote code that does not compile or that
/// defines `main`.
#[test]
fn function_names_that_cannot_be_emitted_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("m.json"), EXP_MODEL).unwrap();
    for name in [
        "_1",
        "_1x",
        "int",
        "double",
        "sin",
        "eqln_sigmoid",
        "main",
        "__x",
    ] {
        for lang in ["rust", "c"] {
            let out = eqln(
                &[
                    "export", "m.json", "--lang", lang, "--name", name, "-o", "o.c",
                ],
                d,
            );
            let e = refused(&out);
            assert!(e.contains("not a valid function name"), "{name}: {e}");
        }
    }
    assert_eq!(files_in(d), ["m.json"]);
}

/// Defect 9: errors for `--box`, `--pick` and `--train-box` echoed ESC and U+202E, and `train`
/// printed the CSV file's stem raw.
#[test]
fn messages_never_carry_raw_control_characters() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("m.json"), EXP_MODEL).unwrap();
    let csv = "g\u{1b}[2J\u{202e}.csv";
    std::fs::write(
        d.join(csv),
        "g,t,f\n1,0,1\n1,1,2\n1.5,0,1\n1.5,1,2\n2,0,1\n2,1,3\n",
    )
    .unwrap();
    let hostile = "g=\u{1b}[2J\u{202e}:1";
    let cases: Vec<Vec<&str>> = vec![
        vec!["show", "m.json", "--pick", "\u{1b}[2J\u{202e}"],
        vec!["show", "m.json", "--bounds", "--box", hostile],
        [train_csv(csv, "-o x.json"), vec!["--train-box", hostile]].concat(),
        train_csv(csv, "--preset paper --epochs 20 --restarts 1 -o x.json"),
    ];
    for args in cases {
        let out = eqln(&args, d);
        for stream in [&out.stdout, &out.stderr] {
            let bad = stream.iter().any(|&b| b == 0x1b || b == 0x07)
                || String::from_utf8_lossy(stream).contains('\u{202e}');
            assert!(!bad, "{args:?}: {}", String::from_utf8_lossy(stream));
        }
    }
}

/// Defect 10: `eqln export nonexist.json --lang c` with stderr closed (or full) exited 101
/// instead of 1; so did `show --format sympy|latex`, whose notes go to stderr.
#[test]
fn a_closed_or_full_stderr_never_panics() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("m.json"), EXP_MODEL).unwrap();
    let full = || {
        std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap()
    };
    let cases: [(&[&str], i32); 3] = [
        (&words("export nonexist.json --lang c"), 1),
        (&words("show m.json --format sympy"), 0),
        (&words("show m.json --format latex"), 0),
    ];
    for (args, code) in cases {
        for closed in [true, false] {
            let mut cmd = Command::new(env!("CARGO_BIN_EXE_eqln"));
            cmd.args(args).current_dir(d).stdout(Stdio::null());
            if closed {
                // A pipe whose reading end is gone: writes fail with EPIPE.
                let (reader, writer) = std::io::pipe().unwrap();
                drop(reader);
                cmd.stderr(writer);
            } else {
                cmd.stderr(full());
            }
            let status = cmd.status().unwrap();
            assert_eq!(status.code(), Some(code), "{args:?} (closed: {closed})");
        }
    }
    let status = Command::new(env!("CARGO_BIN_EXE_eqln-export"))
        .args(["nonexist.json", "--lang", "c"])
        .current_dir(d)
        .stderr(full())
        .status()
        .unwrap();
    assert_eq!(status.code(), Some(1));
}

/// Defect 12, the smaller items.
#[test]
fn smaller_items_say_what_is_wrong() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let csv_args = |csv: &'static str, out: &'static str| -> Vec<&'static str> {
        [train_csv(csv, "-q -o"), vec![out, "--config", QUICK_SEARCH]].concat()
    };
    // A 1e308 output: said plainly, not as shards that do not fit.
    std::fs::write(
        d.join("huge.csv"),
        "g,t,f\n1,0,1e308\n1,1,2\n1.5,0,1\n1.5,1,2\n2,0,1\n2,1,3\n",
    )
    .unwrap();
    let e = refused(&eqln(&csv_args("huge.csv", "m.json"), d));
    assert!(
        e.contains("no finite loss can fit") && !e.contains("shard"),
        "{e}"
    );
    // The --shard cap is named.
    let e = refused(&eqln(
        &words("train --task toy --shard 0/100001 --out s"),
        d,
    ));
    assert!(e.contains("100000"), "{e}");
    // A 10 MB cell is not echoed in full.
    let cell = "x".repeat(10_000_000);
    std::fs::write(d.join("cell.csv"), format!("g,t,f\n1,0,{cell}\n1,1,2\n")).unwrap();
    let e = refused(&eqln(&csv_args("cell.csv", "m.json"), d));
    assert!(
        e.len() < 2_000 && e.contains("10000000 characters"),
        "{}",
        &e[..200.min(e.len())]
    );
    // The output's folder is checked before training.
    std::fs::write(
        d.join("ok.csv"),
        "g,t,f\n1,0,1\n1,1,2\n1.5,0,1\n1.5,1,2\n2,0,1\n2,1,3\n",
    )
    .unwrap();
    let start = std::time::Instant::now();
    let mut args = csv_args("ok.csv", "/nonexistent/m.json");
    args.retain(|a| *a != "-q");
    let out = eqln(&args, d);
    let e = refused(&out);
    assert!(
        e.contains("/nonexistent") && e.contains("does not exist"),
        "{e}"
    );
    assert!(out.stdout.is_empty(), "trained before failing");
    assert!(start.elapsed().as_secs() < 30);
    // Epochs and search spaces have documented caps.
    let e = refused(&eqln(
        &words("train --task toy --epochs 1000000000000 -o m.json"),
        d,
    ));
    assert!(e.contains("epochs") && e.contains("2000000"), "{e}");
    let sets = vec![r#"{"units": ["id"], "shapes": [[1, 1]]}"#; 100_000].join(",");
    std::fs::write(
        d.join("huge-space.json"),
        format!(r#"{{"space": {{"unit_sets": [{sets}], "l1": [0], "starts": 1}}}}"#),
    )
    .unwrap();
    let e = refused(&eqln(
        &words("train --task toy --config huge-space.json -o m.json"),
        d,
    ));
    assert!(e.contains("at most 64"), "{e}");
}

/// Defect 12: `training.search.selection` was not validated, and a 66 MB `meta` array took
/// 1.1 GB of memory.
#[test]
fn model_files_with_a_bad_selection_or_a_huge_meta_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let models = concat!(env!("CARGO_MANIFEST_DIR"), "/generated/models");
    let text = std::fs::read_to_string(format!("{models}/phi4.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["training"]["search"]["selection"] = serde_json::json!("whatever");
    std::fs::write(d.join("sel.json"), v.to_string()).unwrap();
    let e = refused(&eqln(&["show", "sel.json"], d));
    assert!(e.contains("training.search.selection"), "{e}");
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["meta"] = serde_json::json!(vec![0; 100_000]);
    std::fs::write(d.join("meta.json"), v.to_string()).unwrap();
    let e = refused(&eqln(&["show", "meta.json"], d));
    assert!(e.contains("meta") && e.contains("65536"), "{e}");
}
