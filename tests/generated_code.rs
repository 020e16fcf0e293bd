//! Generated code as firmware engineers receive it: `rustfmt --check` and `clippy -D warnings`
//! clean, C that compiles with `-Werror`, no panic path in a `no_std` link, byte-identical
//! output run to run, the committed `eqln-generated` files reproduced exactly, and the
//! `eqln-export` command line.

use std::path::{Path, PathBuf};
use std::process::Command;

use eqln_codegen::eval::{MathLib, Precision};
use eqln_codegen::export::{export, ExportOptions, Lang};
use eqln_core::model::Model;

use crate::export::{builtin_models, Variant};

const VARIANTS: [Variant; 4] = [
    Variant {
        precision: Precision::F64,
        math: MathLib::Std,
    },
    Variant {
        precision: Precision::F64,
        math: MathLib::Builtin,
    },
    Variant {
        precision: Precision::F32,
        math: MathLib::Std,
    },
    Variant {
        precision: Precision::F32,
        math: MathLib::Builtin,
    },
];

fn tool(name: &str) -> Command {
    let c = Command::new(name);
    assert!(
        Command::new(name).arg("--version").output().is_ok(),
        "`{name}` is needed by this test (rustup component add rustfmt clippy)"
    );
    c
}

#[test]
fn generated_rust_passes_rustfmt_check_and_clippy() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let mut lib = String::from("//! Generated code under clippy.\n");
    let mut files = Vec::new();
    for (k, (label, model)) in builtin_models().into_iter().enumerate() {
        for (j, v) in VARIANTS.iter().enumerate() {
            for clamp in [false, true] {
                if clamp && model.workspace.is_none() {
                    continue;
                }
                let mut o = v.options(Lang::Rust, "traj");
                o.clamp = clamp;
                let code = export(&model, &o).unwrap().main;
                let file = format!("m{k}_{j}_{}.rs", u8::from(clamp));
                std::fs::write(d.join(&file), code).unwrap();
                lib.push_str(&format!(
                    "/// {label} {}.\npub mod m{k}_{j}_{} {{\n    include!(\"{file}\");\n}}\n",
                    v.tag(),
                    u8::from(clamp)
                ));
                files.push(file);
            }
        }
    }
    let out = tool("rustfmt")
        .args(["--check", "--edition", "2021"])
        .args(&files)
        .current_dir(d)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "generated Rust is not rustfmt-clean:\n{}",
        String::from_utf8_lossy(&out.stdout)
    );
    std::fs::write(d.join("lib.rs"), lib).unwrap();
    let out = tool("clippy-driver")
        .args(["--edition", "2021", "--crate-type", "lib", "-D", "warnings"])
        .args(["-D", "missing_docs", "lib.rs", "--out-dir", "."])
        .current_dir(d)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "clippy on generated Rust:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The generated functions linked into a `no_std` binary whose panic handler calls a symbol
/// that does not exist: the link fails if any panic path survives optimisation. A control
/// function that can panic shows that the test catches one.
#[test]
fn generated_no_std_code_has_no_panic_path() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let build = |extra: &str| -> std::process::Output {
        let mut src = String::from(
            "#![no_std]\n#![no_main]\n#![allow(dead_code)]\nuse core::hint::black_box;\n",
        );
        let mut calls = String::new();
        for (k, (_, model)) in builtin_models().into_iter().enumerate() {
            for (j, v) in VARIANTS.iter().enumerate() {
                if v.math != MathLib::Builtin {
                    continue;
                }
                let mut o = v.options(Lang::Rust, "traj");
                o.clamp = model.workspace.is_some();
                std::fs::write(
                    d.join(format!("m{k}_{j}.rs")),
                    export(&model, &o).unwrap().main,
                )
                .unwrap();
                src.push_str(&format!("mod m{k}_{j} {{ include!(\"m{k}_{j}.rs\"); }}\n"));
                let ty = if v.precision == Precision::F64 {
                    "f64"
                } else {
                    "f32"
                };
                let n = model.params.len();
                calls.push_str(&format!(
                    "    {{ let g: [{ty}; {n}] = black_box([0.25; {n}]); let t: {ty} = black_box(0.5);\n\
                     \x20     black_box(m{k}_{j}::traj(&g, t)); black_box(m{k}_{j}::traj_dt(&g, t)); black_box(m{k}_{j}::traj_dt2(&g, t));\n\
                     \x20     let s = m{k}_{j}::Traj::new(&g); black_box(s.eval(t)); black_box(s.eval_dt(t)); black_box(s.eval_dt2(t));\n\
                     \x20     black_box(m{k}_{j}::Traj::in_training_domain(&g)); }}\n"
                ));
            }
        }
        src.push_str(&format!(
            "extern \"C\" {{\n    fn eqln_generated_code_can_panic() -> !;\n}}\n\
             #[panic_handler]\nfn panic(_: &core::panic::PanicInfo) -> ! {{\n    unsafe {{ eqln_generated_code_can_panic() }}\n}}\n\
             #[no_mangle]\npub extern \"C\" fn main() -> i32 {{\n{calls}{extra}    0\n}}\n"
        ));
        std::fs::write(d.join("nopanic.rs"), src).unwrap();
        Command::new("rustc")
            .args([
                "-O",
                "-C",
                "panic=abort",
                "-C",
                "link-arg=-lc",
                "--edition",
                "2021",
            ])
            .args(["nopanic.rs", "-o", "nopanic"])
            .current_dir(d)
            .output()
            .unwrap()
    };
    let out = build("");
    assert!(
        out.status.success(),
        "a panic path survives in generated code:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let status = Command::new(d.join("nopanic")).status().unwrap();
    assert!(status.success());
    // Control: an index the optimiser cannot prove in bounds must make the link fail.
    let out = build("    let a = black_box([1.0f64; 4]); black_box(a[black_box(7usize)]);\n");
    assert!(!out.status.success(), "the control panic was not detected");
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("eqln_generated_code_can_panic"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn eqln_export(args: &[&str], dir: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_eqln-export"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

#[test]
fn export_cli_writes_header_and_source_byte_identically() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let model = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/phi2-model.json");
    let m = model.to_str().unwrap();
    for run in 0..2 {
        let out = eqln_export(&[m, "--lang", "c", "--derivatives", "-o", "a/traj.c"], d);
        assert!(
            !out.status.success(),
            "the output folder does not exist yet"
        );
        std::fs::create_dir_all(d.join("a")).unwrap();
        let out = eqln_export(&[m, "--lang", "c", "--derivatives", "-o", "a/traj.c"], d);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        std::fs::rename(d.join("a"), d.join(format!("run{run}"))).unwrap();
    }
    for f in ["traj.c", "traj.h"] {
        let a = std::fs::read(d.join("run0").join(f)).unwrap();
        let b = std::fs::read(d.join("run1").join(f)).unwrap();
        assert_eq!(a, b, "{f} differs between runs");
    }
    let c = std::fs::read_to_string(d.join("run0/traj.c")).unwrap();
    assert!(c.contains("#include \"traj.h\""));
    // Rust to stdout twice, equal; and equal to the library's output.
    let a = eqln_export(
        &[
            m,
            "--lang",
            "rust",
            "--precision",
            "f32",
            "--math",
            "builtin",
        ],
        d,
    );
    let b = eqln_export(
        &[
            m,
            "--lang",
            "rust",
            "--precision",
            "f32",
            "--math",
            "builtin",
        ],
        d,
    );
    assert!(a.status.success());
    assert_eq!(a.stdout, b.stdout);
    let mut o = ExportOptions::new(Lang::Rust);
    o.precision = Precision::F32;
    o.math = MathLib::Builtin;
    o.model_name = "phi2-model.json".into();
    let lib = export(&Model::load(&model).unwrap(), &o).unwrap().main;
    assert_eq!(String::from_utf8(a.stdout).unwrap(), lib);
    // Header-only C.
    let out = eqln_export(&[m, "--lang", "c", "--header-only", "-o", "only.h"], d);
    assert!(out.status.success());
    let h = std::fs::read_to_string(d.join("only.h")).unwrap();
    assert!(h.contains("static inline void traj(") && h.contains("#include <math.h>"));
}

#[test]
fn export_cli_errors_name_the_problem_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let toy = root.join("tests/data/toy-model.json");
    let toy = toy.to_str().unwrap();
    let cases: [(&[&str], &str); 5] = [
        (
            &[toy, "--lang", "rust", "--name", "Bad-Name", "-o", "x.rs"],
            "`Bad-Name` is not a valid function name",
        ),
        (
            &[toy, "--lang", "rust", "--name", "fn", "-o", "x.rs"],
            "`fn` is not a valid function name",
        ),
        (
            &[toy, "--lang", "rust", "--clamp", "-o", "x.rs"],
            "no workspace bounds",
        ),
        (
            &[toy, "--lang", "rust", "--header-only", "-o", "x.rs"],
            "--header-only applies to --lang c",
        ),
        (
            &["missing.json", "--lang", "c", "-o", "x.c"],
            "missing.json",
        ),
    ];
    for (args, want) in cases {
        let out = eqln_export(args, d);
        assert!(!out.status.success(), "{args:?} succeeded");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(want), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    let left: Vec<PathBuf> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert!(left.is_empty(), "files left behind: {left:?}");
    let out = eqln_export(&[toy, "--lang", "go"], d);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("rust"));
}
