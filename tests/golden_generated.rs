//! The committed files of `eqln-generated` are exactly what exporting its models gives today.
//! `EQLN_BLESS=1 cargo test golden` rewrites them (review the diff before committing).

use std::path::Path;

use eqln_codegen::export::{export, ExportOptions, Lang};
use eqln_codegen::options::{MathLib, Precision};
use eqln_core::model::Model;

/// The built-in tasks whose models `generated/models/` holds.
pub const TASKS: [&str; 5] = ["toy", "phi1", "phi2", "phi3", "phi4"];

/// Every committed file: (path under `generated/`, language, precision, math, header-only).
fn files(task: &str) -> Vec<(String, Lang, Precision, MathLib, bool)> {
    vec![
        (
            format!("src/code/{task}_f64_std.rs"),
            Lang::Rust,
            Precision::F64,
            MathLib::Std,
            false,
        ),
        (
            format!("src/code/{task}_f64_builtin.rs"),
            Lang::Rust,
            Precision::F64,
            MathLib::Builtin,
            false,
        ),
        (
            format!("src/code/{task}_f32_builtin.rs"),
            Lang::Rust,
            Precision::F32,
            MathLib::Builtin,
            false,
        ),
        (
            format!("c/{task}.c"),
            Lang::C,
            Precision::F64,
            MathLib::Std,
            false,
        ),
        (
            format!("c/{task}_f32.h"),
            Lang::C,
            Precision::F32,
            MathLib::Builtin,
            true,
        ),
    ]
}

#[test]
fn golden_generated_crate_files_match_a_fresh_export() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("generated");
    let mut stale = Vec::new();
    for task in TASKS {
        let model = Model::load(&root.join(format!("models/{task}.json"))).unwrap();
        for (path, lang, precision, math, header_only) in files(task) {
            let mut o = ExportOptions::new(lang);
            o.precision = precision;
            o.math = math;
            o.derivatives = true;
            o.header_only = header_only;
            o.model_name = format!("{task}.json");
            o.header_name = format!("{task}.h");
            let out = export(&model, &o).unwrap();
            let mut expected = vec![(path.clone(), out.main)];
            if let Some(h) = out.header {
                expected.push((path.replace(".c", ".h"), h));
            }
            for (p, text) in expected {
                if let Some(diff) = crate::bless::compare(&root.join(&p), &text) {
                    stale.push(diff);
                }
            }
        }
    }
    assert!(
        stale.is_empty(),
        "generated files differ from a fresh export (EQLN_BLESS=1 regenerates; review the \
         diff before committing):\n{}",
        stale.join("\n")
    );
}

/// `eqln-generated` builds for a Cortex-M4 with `no_std` (`rustup target add
/// thumbv7em-none-eabihf`; `.ci/run` does).
#[test]
fn generated_crate_builds_for_thumbv7em_without_std() {
    if !target_installed("thumbv7em-none-eabihf") {
        crate::skip::skip(
            "the thumbv7em-none-eabihf target (rustup target add thumbv7em-none-eabihf)",
        );
        return;
    }
    let target_dir = tempfile::tempdir().unwrap();
    let out = std::process::Command::new(env!("CARGO"))
        .args([
            "build",
            "--offline",
            "-p",
            "eqln-generated",
            "--no-default-features",
        ])
        .args(["--target", "thumbv7em-none-eabihf", "--target-dir"])
        .arg(target_dir.path())
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "cargo build -p eqln-generated --target thumbv7em-none-eabihf --no-default-features:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Whether rustup has the standard library of `target` (its folder in the sysroot).
fn target_installed(target: &str) -> bool {
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    std::process::Command::new(rustc)
        .args(["--print", "target-libdir", "--target", target])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .is_some_and(|dir| std::path::Path::new(&dir).is_dir())
}
