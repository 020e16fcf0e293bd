//! Generated Rust and C compiled with rustc and cc, run, and compared with the network.

use std::path::Path;
use std::process::Command;

use eqln_codegen::schedule::schedule;
use eqln_codegen::{c, rust};
use eqln_core::expr::model_dag;
use eqln_core::model::random::random_model;
use eqln_core::model::Model;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn models() -> Vec<Model> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    let mut out = vec![
        Model::load(&dir.join("toy-model.json")).unwrap(),
        Model::load(&dir.join("phi2-model.json")).unwrap(),
    ];
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    out.extend((0..50).map(|_| random_model(&mut rng)));
    out
}

/// 1 000 points per model over the feature box and time range widened by half their width on
/// each side: the training box, the extrapolation region and beyond.
fn points(model: &Model, rng: &mut ChaCha8Rng) -> Vec<Vec<f64>> {
    let mut region = model.domain.feature_box.clone();
    region.push(model.domain.time);
    (0..1000)
        .map(|_| {
            region
                .iter()
                .map(|&[lo, hi]| {
                    let w = (hi - lo).max(1e-3);
                    rng.random_range(lo - 0.5 * w..=hi + 0.5 * w)
                })
                .collect()
        })
        .collect()
}

fn run(bin: &Path, input: &str) -> String {
    use std::io::Write;
    let mut child = Command::new(bin)
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Feed stdin from another thread: the child's stdout fills its pipe long before it has
    // read all input.
    let mut stdin = child.stdin.take().unwrap();
    let input = input.to_string();
    let feeder = std::thread::spawn(move || stdin.write_all(input.as_bytes()).unwrap());
    let out = child.wait_with_output().unwrap();
    feeder.join().unwrap();
    assert!(out.status.success());
    String::from_utf8(out.stdout).unwrap()
}

fn compile(cmd: &mut Command) {
    let out = cmd.output().expect("compiler runs");
    assert!(
        out.status.success(),
        "compilation failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Input lines `model n_values v...`; output lines of the model's outputs in `{:e}` text.
fn check(lang: &str, models: &[Model], outputs: &str, pts: &[Vec<Vec<f64>>]) {
    let mut lines = outputs.lines();
    let mut worst = 0.0f64;
    for (k, (m, ps)) in models.iter().zip(pts).enumerate() {
        let n = m.params.len();
        for p in ps {
            let line = lines.next().expect("one line per point");
            let got: Vec<f64> = line
                .split_whitespace()
                .map(|v| v.parse().unwrap())
                .collect();
            let want = m.evaluate(&p[..n], p[n]);
            assert_eq!(got.len(), want.len());
            for (a, b) in want.iter().zip(&got) {
                let err = (a - b).abs() / a.abs().max(1.0);
                worst = worst.max(err);
                assert!(
                    err <= 1e-12,
                    "{lang} model {k} at {p:?}: network {a}, generated {b} ({err:e})"
                );
            }
        }
    }
    eprintln!("{lang}: max relative deviation {worst:e}");
}

#[test]
fn generated_rust_and_c_equal_the_network() {
    let models = models();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let pts: Vec<Vec<Vec<f64>>> = models.iter().map(|m| points(m, &mut rng)).collect();
    let mut input = String::new();
    for (k, ps) in pts.iter().enumerate() {
        for p in ps {
            input.push_str(&format!("{k}"));
            for v in p {
                input.push_str(&format!(" {v:e}"));
            }
            input.push('\n');
        }
    }
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();

    // Rust: one module per model, a driver that reads points and prints outputs.
    let mut main = String::from("use std::io::BufRead;\n");
    let mut arms = String::new();
    let mut csrc = String::from("#include <stdio.h>\n#include <stdlib.h>\n");
    let mut carms = String::new();
    for (k, m) in models.iter().enumerate() {
        let program = schedule(&model_dag(m)).unwrap();
        let name = format!("traj_{k}");
        let ropts = rust::RustOptions {
            name: name.clone(),
            doc: vec![],
        };
        let rs = match rust::source(&program, &ropts) {
            Ok(s) => s,
            Err(e) => panic!(
                "model {k}: {e}\n{}",
                rust::tokens(&program, &ropts).unwrap()
            ),
        };
        std::fs::write(d.join(format!("m{k}.rs")), rs).unwrap();
        main.push_str(&format!("mod m{k} {{ include!(\"m{k}.rs\"); }}\n"));
        let (n, o) = (m.params.len(), m.outputs.len());
        arms.push_str(&format!(
            "{k} => {{ let g: [f64; {n}] = core::array::from_fn(|i| v[i]); let y = m{k}::{name}(&g, v[{n}]); \
             println!(\"{{}}\", y.iter().map(|x| format!(\"{{x:e}}\")).collect::<Vec<_>>().join(\" \")); }}\n"
        ));
        let copts = c::COptions {
            name: name.clone(),
            doc: vec![],
        };
        std::fs::write(
            d.join(format!("m{k}.c")),
            c::source(&program, &copts).unwrap(),
        )
        .unwrap();
        std::fs::write(d.join(format!("m{k}.h")), c::header(&program, &copts)).unwrap();
        csrc.push_str(&format!("#include \"m{k}.h\"\n"));
        let gamma = if n == 0 {
            "NULL".to_string()
        } else {
            "v".to_string()
        };
        carms.push_str(&format!(
            "    case {k}: {{ double y[{o}]; {name}({gamma}, v[{n}], y); for (int i = 0; i < {o}; i++) printf(i ? \" %.17e\" : \"%.17e\", y[i]); printf(\"\\n\"); break; }}\n"
        ));
    }
    main.push_str(&format!(
        "fn main() {{ for line in std::io::stdin().lock().lines() {{ let line = line.unwrap(); \
         let mut it = line.split_whitespace(); let k: usize = it.next().unwrap().parse().unwrap(); \
         let v: Vec<f64> = it.map(|x| x.parse().unwrap()).collect(); match k {{ {arms} _ => unreachable!() }} }} }}\n"
    ));
    std::fs::write(d.join("main.rs"), main).unwrap();
    compile(
        Command::new("rustc")
            .args([
                "-O",
                "--edition",
                "2021",
                "-D",
                "warnings",
                "main.rs",
                "-o",
                "rust_bin",
            ])
            .current_dir(d),
    );
    let out = run(&d.join("rust_bin"), &input);
    check("rust", &models, &out, &pts);

    csrc.push_str(&format!(
        "int main(void) {{\n    int k; double v[8];\n    char line[4096];\n    while (fgets(line, sizeof line, stdin)) {{\n        char *p = line; k = (int)strtol(p, &p, 10);\n        for (int i = 0; i < 8; i++) v[i] = strtod(p, &p);\n        switch (k) {{\n{carms}        default: return 1;\n        }}\n    }}\n    return 0;\n}}\n"
    ));
    std::fs::write(d.join("main.c"), csrc).unwrap();
    let mut cc = Command::new("cc");
    cc.args([
        "-O2",
        "-std=c99",
        "-Wall",
        "-Wextra",
        "-Wpedantic",
        "-Werror",
        "-o",
        "c_bin",
        "main.c",
    ]);
    for k in 0..models.len() {
        cc.arg(format!("m{k}.c"));
    }
    cc.arg("-lm").current_dir(d);
    compile(&mut cc);
    let out = run(&d.join("c_bin"), &input);
    check("c", &models, &out, &pts);
}
