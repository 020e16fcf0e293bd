//! Kill-safety and determinism of the command line: an output file is always the old one or a
//! complete new one, whenever the process dies; the same seed gives the same model file byte
//! for byte, whatever the number of threads.

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::Duration;

use eqln_core::model::Model;

use crate::binary::{quick, words};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn eqln(dir: &Path) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_eqln"));
    c.current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::null());
    c
}

fn train_args(seed: &str, epochs: &str, out: &str) -> Vec<String> {
    let line =
        format!("train --task phi4 --epochs {epochs} --restarts 3 --seed {seed} -q -o {out}");
    quick(&line).into_iter().map(str::to_string).collect()
}

/// Sends SIGINT, as Ctrl-C in a terminal does.
fn interrupt(child: &Child) {
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
}

#[test]
fn same_seed_gives_the_same_model_file_for_any_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for (threads, out) in [("1", "a.json"), ("2", "b.json"), ("2", "c.json")] {
        let status = eqln(d)
            .args(train_args("7", "80", out))
            .env("RAYON_NUM_THREADS", threads)
            .status()
            .unwrap();
        assert!(status.success());
    }
    let a = std::fs::read(d.join("a.json")).unwrap();
    assert_eq!(
        a,
        std::fs::read(d.join("b.json")).unwrap(),
        "1 vs 2 threads"
    );
    assert_eq!(
        a,
        std::fs::read(d.join("c.json")).unwrap(),
        "two runs with 2 threads"
    );
    // And a different seed gives a different model.
    let status = eqln(d)
        .args(train_args("8", "80", "d.json"))
        .status()
        .unwrap();
    assert!(status.success());
    assert_ne!(a, std::fs::read(d.join("d.json")).unwrap());
}

/// Kills the command at `delays` after its start; after each kill `out` must be the old file
/// or a complete new one that `valid` accepts.
fn kill_repeatedly(
    dir: &Path,
    cmd: &dyn Fn() -> Command,
    out: &str,
    delays: &[u64],
    valid: &dyn Fn(&[u8]) -> bool,
) -> (usize, usize) {
    let old = std::fs::read(dir.join(out)).unwrap();
    let (mut kept, mut replaced) = (0, 0);
    for &ms in delays {
        let mut child = cmd().spawn().unwrap();
        std::thread::sleep(Duration::from_millis(ms));
        // SIGKILL: no destructor, no handler runs.
        let _ = child.kill();
        let _ = child.wait();
        let now = std::fs::read(dir.join(out)).unwrap();
        if now == old {
            kept += 1;
        } else {
            assert!(
                valid(&now),
                "after a kill at {ms} ms, {out} is neither the old file nor a complete new one"
            );
            replaced += 1;
            std::fs::write(dir.join(out), &old).unwrap();
        }
    }
    (kept, replaced)
}

#[test]
fn killing_train_or_export_never_leaves_a_partial_output() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let status = eqln(d)
        .args(train_args("1", "40", "m.json"))
        .status()
        .unwrap();
    assert!(status.success());
    let mut rng = ChaCha8Rng::seed_from_u64(99);

    // Training long enough that kills land before, during and (rarely) after the write.
    let delays: Vec<u64> = (0..20).map(|_| rng.random_range(0..600)).collect();
    let valid_model = |bytes: &[u8]| {
        std::str::from_utf8(bytes)
            .ok()
            .and_then(|t| Model::from_json(t, Path::new("m.json")).ok())
            .is_some()
    };
    let train = || {
        let mut c = eqln(d);
        c.args(train_args("2", "400", "m.json"));
        c
    };
    let (kept, replaced) = kill_repeatedly(d, &train, "m.json", &delays, &valid_model);
    eprintln!("train: {kept} kills left the old model, {replaced} a complete new one");

    // Export: milliseconds, so the kills are spread over a few of them.
    std::fs::write(d.join("traj.rs"), "// an older export\n").unwrap();
    let delays: Vec<u64> = (0..20).map(|_| rng.random_range(0..40)).collect();
    let export = || {
        let mut c = Command::new(env!("CARGO_BIN_EXE_eqln-export"));
        c.args(["m.json", "--lang", "rust", "--derivatives", "-o", "traj.rs"])
            .current_dir(d)
            .stdout(Stdio::null())
            .stderr(Stdio::null());
        c
    };
    let reference = {
        let out = Command::new(env!("CARGO_BIN_EXE_eqln-export"))
            .args(["m.json", "--lang", "rust", "--derivatives"])
            .current_dir(d)
            .output()
            .unwrap();
        out.stdout
    };
    let complete = |bytes: &[u8]| bytes == reference.as_slice();
    let (kept, replaced) = kill_repeatedly(d, &export, "traj.rs", &delays, &complete);
    eprintln!("export: {kept} kills left the old file, {replaced} the complete new one");
}

#[test]
fn ctrl_c_during_training_exits_130_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let mut child = eqln(d)
        .args(train_args("3", "100000", "m.json"))
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(700));
    interrupt(&child);
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130));
    let left: Vec<_> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert!(left.is_empty(), "files left behind: {left:?}");
}

#[test]
fn checkpoint_keeps_a_usable_model_through_an_interrupted_run() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // 24 small brackets (8 families for each of the three outputs) of a few hundred
    // milliseconds each; interrupted well before all have finished.
    std::fs::write(
        d.join("many-brackets.json"),
        r#"{"space": {"unit_sets": [
            {"units": ["id", "sin", "cos", "sigmoid", "mul", "sech"], "shapes": [[1, 1], [2, 1]]},
            {"units": ["id", "sin", "cos", "mul"], "shapes": [[1, 1], [1, 2], [2, 1]]},
            {"units": ["id", "mul", "gauss"], "shapes": [[1, 1], [2, 1], [3, 1]]}],
            "l1": [0.00004], "starts": 1}, "epochs": 300, "polish_iterations": [20],
            "term_attempts": 2}"#,
    )
    .unwrap();
    let args = words(
        "train --task phi4 --config many-brackets.json --seed 4 -q -o m.json \
         --checkpoint best.json",
    );
    let mut child = eqln(d).args(args).spawn().unwrap();
    let start = std::time::Instant::now();
    while !d.join("best.json").exists() {
        if start.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            panic!("no checkpoint within 60 s");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(100));
    interrupt(&child);
    assert_eq!(child.wait().unwrap().code(), Some(130));
    assert!(
        !d.join("m.json").exists(),
        "the final model was not written"
    );
    let best = Model::load(&d.join("best.json")).unwrap();
    assert_eq!(best.training["checkpoint"], true);
    let y = best.predict(&[0.3], 0.5);
    assert!(y.iter().all(|v| v.is_finite()));
    // A finished run with a checkpoint leaves both files.
    let mut args = train_args("5", "40", "done.json");
    args.extend(["--checkpoint".to_string(), "cp.json".to_string()]);
    assert!(eqln(d).args(&args).status().unwrap().success());
    assert!(d.join("done.json").exists() && d.join("cp.json").exists());
}

/// The pair id a generated C header defines, or its source checks.
fn pair_id(text: &str) -> Option<String> {
    text.lines()
        .find_map(|l| {
            l.strip_prefix("#define EQLN_TRAJ_PAIR ")
                .or_else(|| l.split_once("EQLN_TRAJ_PAIR != ").map(|(_, id)| id))
        })
        .map(str::to_string)
}

/// Issue 28, defect 2: the header and the source were renamed into place one after the other
/// with the source's write in between, so a kill could leave a new header beside an old
/// source (which compiles, with the header's sizes wrong for it). Now both are written before
/// either is renamed, the source first, and each carries the pair's id: whatever moment the
/// kill comes, the pair is old, new, or a new source beside an old header, which refuses to
/// compile.
#[test]
fn killing_a_c_export_never_leaves_a_new_header_beside_an_old_source() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let models = concat!(env!("CARGO_MANIFEST_DIR"), "/generated/models");
    let export = |model: &str| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_eqln-export"));
        c.args([&format!("{models}/{model}"), "--lang", "c", "-o", "traj.c"])
            .current_dir(d)
            .stdout(Stdio::null())
            .stderr(Stdio::null());
        c
    };
    let read = |f: &str| std::fs::read_to_string(d.join(f)).unwrap();
    assert!(export("toy.json").status().unwrap().success());
    let (old_c, old_h) = (read("traj.c"), read("traj.h"));
    let start = std::time::Instant::now();
    assert!(export("phi4.json").status().unwrap().success());
    let took = start.elapsed().as_micros() as u64;
    let (new_c, new_h) = (read("traj.c"), read("traj.h"));
    let old_id = pair_id(&old_h).unwrap();
    let new_id = pair_id(&new_h).unwrap();
    assert_ne!(old_id, new_id);
    assert_eq!(pair_id(&old_c).as_ref(), Some(&old_id));
    assert_eq!(pair_id(&new_c).as_ref(), Some(&new_id));

    let restore = || {
        std::fs::write(d.join("traj.c"), &old_c).unwrap();
        std::fs::write(d.join("traj.h"), &old_h).unwrap();
    };
    let mut rng = ChaCha8Rng::seed_from_u64(28);
    let (mut old, mut new, mut mixed) = (0, 0, 0);
    let mut mixed_compiled = false;
    for _ in 0..200 {
        restore();
        let mut child = export("phi4.json").spawn().unwrap();
        std::thread::sleep(Duration::from_micros(
            rng.random_range(0..took + took / 4 + 1),
        ));
        let _ = child.kill();
        let _ = child.wait();
        let (c, h) = (read("traj.c"), read("traj.h"));
        assert!(c == old_c || c == new_c, "a partial traj.c");
        assert!(h == old_h || h == new_h, "a partial traj.h");
        match (c == new_c, h == new_h) {
            (false, false) => old += 1,
            (true, true) => new += 1,
            (true, false) => {
                mixed += 1;
                if !mixed_compiled {
                    // The one mismatch a kill can leave is refused by the compiler.
                    let out = compile_pair(d);
                    assert!(!out.status.success(), "a mismatched pair compiled");
                    let err = String::from_utf8_lossy(&out.stderr);
                    assert!(err.contains("export both again"), "{err}");
                    mixed_compiled = true;
                }
            }
            (false, true) => panic!("a new traj.h beside an old traj.c"),
        }
    }
    eprintln!("C export under 200 kills: {old} old pairs, {new} new pairs, {mixed} new sources beside old headers (refused by the compiler)");
    // A mismatched pair built by hand is refused the same way.
    std::fs::write(d.join("traj.c"), &new_c).unwrap();
    std::fs::write(d.join("traj.h"), &old_h).unwrap();
    let out = compile_pair(d);
    assert!(!out.status.success(), "a mismatched pair compiled");
    // And a matched pair compiles.
    std::fs::write(d.join("traj.h"), &new_h).unwrap();
    let out = compile_pair(d);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Issue 28, defect 2: `-o` naming a folder left `somedir.h` behind.
/// Compiles `d/traj.c` (which includes `traj.h`).
fn compile_pair(d: &Path) -> std::process::Output {
    Command::new("cc")
        .args(["-c", "traj.c", "-o", "traj.o"])
        .current_dir(d)
        .output()
        .unwrap()
}

#[test]
fn a_c_export_that_fails_writes_neither_file() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir(d.join("somedir")).unwrap();
    let model = concat!(env!("CARGO_MANIFEST_DIR"), "/generated/models/toy.json");
    let out = Command::new(env!("CARGO_BIN_EXE_eqln-export"))
        .args([model, "--lang", "c", "-o", "somedir"])
        .current_dir(d)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("somedir") && err.contains("folder"), "{err}");
    let left: Vec<_> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left, vec![std::ffi::OsString::from("somedir")], "{left:?}");
}
