//! Generated code as firmware engineers receive it: `rustfmt` changes only its layout,
//! `clippy -D warnings` clean, C that compiles with `-Werror`, no panic path in a `no_std` link, byte-identical
//! output run to run, the committed `eqln-generated` files reproduced exactly, and the
//! `eqln-export` command line.

use std::path::{Path, PathBuf};
use std::process::Command;

use eqln_codegen::export::{export, ExportOptions, Lang};
use eqln_codegen::options::{MathLib, Precision};
use eqln_core::model::Model;

use crate::binary::{eqln_export, words};
use crate::export::{builtin_models, compile, strict_cc, Variant};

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
fn generated_rust_is_unchanged_by_rustfmt_but_layout_and_passes_clippy() {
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
    // The layout is prettyplease's, not an imitation of rustfmt's: rustfmt may re-lay it out
    // (and add the trailing comma of a vertical list) but must change nothing else: the same
    // tokens, doc comments included.
    let formatted = tempfile::tempdir().unwrap();
    for file in &files {
        std::fs::copy(d.join(file), formatted.path().join(file)).unwrap();
    }
    let rustfmt = tool("rustfmt")
        .args(["--edition", "2021"])
        .args(&files)
        .current_dir(formatted.path())
        .output();
    succeeded(&rustfmt.unwrap(), "rustfmt refuses generated Rust");
    let tokens = |path: &Path| {
        let text = std::fs::read_to_string(path).unwrap();
        let file: syn::File = syn::parse_str(&text).unwrap();
        quote::ToTokens::to_token_stream(&file)
            .to_string()
            .replace(" ,]", "]")
            .replace(" ,}", "}")
            .replace(" ,)", ")")
    };
    for file in &files {
        let (ours, theirs) = (tokens(&d.join(file)), tokens(&formatted.path().join(file)));
        let at = ours
            .bytes()
            .zip(theirs.bytes())
            .position(|(a, b)| a != b)
            .unwrap_or(ours.len().min(theirs.len()));
        let near = |s: &str| {
            s.get(at.saturating_sub(60)..(at + 60).min(s.len()))
                .unwrap_or("")
                .to_string()
        };
        assert!(
            ours == theirs,
            "rustfmt changed more than the layout of {file}:\n ours: …{}…\n rustfmt: …{}…",
            near(&ours),
            near(&theirs)
        );
    }
    std::fs::write(d.join("lib.rs"), lib).unwrap();
    let clippy = tool("clippy-driver")
        .args(["--edition", "2021", "--crate-type", "lib", "-D", "warnings"])
        .args(["-D", "missing_docs", "lib.rs", "--out-dir", "."])
        .current_dir(d)
        .output();
    succeeded(&clippy.unwrap(), "clippy on generated Rust");
}

/// Asserts that a run succeeded, showing `what` and its standard error if not.
fn succeeded(out: &std::process::Output, what: &str) {
    assert!(
        out.status.success(),
        "{what}:\n{}",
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
    succeeded(&build(""), "a panic path survives in generated code");
    let status = Command::new(d.join("nopanic")).status().unwrap();
    assert!(status.success());
    // Control: an index the optimiser cannot prove in bounds must make the link fail.
    let out = build("    let a = black_box([1.0f64; 4]); black_box(a[black_box(7usize)]);\n");
    assert!(!out.status.success(), "the control panic was not detected");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("eqln_generated_code_can_panic"), "{stderr}");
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
    let rust_f32 = [
        m,
        "--lang",
        "rust",
        "--precision",
        "f32",
        "--math",
        "builtin",
    ];
    let a = eqln_export(&rust_f32, d);
    let b = eqln_export(&rust_f32, d);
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
        (&words("missing.json --lang c -o x.c"), "missing.json"),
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

/// With `--clamp`, hostile inputs (NaN, ±∞, ±1e300 in gamma or t) give finite outputs inside
/// the workspace bounds and finite derivatives, in Rust and C, for every precision and math.
#[test]
fn clamped_code_is_finite_and_inside_the_workspace_for_hostile_inputs() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let model = Model::load(&root.join("generated/models/phi2.json")).unwrap();
    let ws = model.workspace.clone().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let hostile = [
        "f64::NAN",
        "f64::INFINITY",
        "f64::NEG_INFINITY",
        "1e300",
        "-1e300",
        "0.2",
    ];
    let chostile = ["NAN", "INFINITY", "-INFINITY", "1e300", "-1e300", "0.2"];
    let mut rs = String::from("#![allow(dead_code)]\n");
    let mut c = String::from("#include <math.h>\n#include <stdio.h>\n");
    let mut body = String::new();
    let mut cbody = String::new();
    let mut cfiles = Vec::new();
    for (j, v) in VARIANTS.iter().enumerate() {
        let mut o = v.options(Lang::Rust, "traj");
        o.clamp = true;
        std::fs::write(d.join(format!("m{j}.rs")), export(&model, &o).unwrap().main).unwrap();
        rs.push_str(&format!("mod m{j} {{ include!(\"m{j}.rs\"); }}\n"));
        let ty = if v.precision == Precision::F64 {
            "f64"
        } else {
            "f32"
        };
        body.push_str(&format!(
            "for a in H {{ for b in H {{ for t in H {{ let g = [a as {ty}, b as {ty}]; let t = t as {ty}; \
             let s = m{j}::Traj::new(&g); \
             for y in [m{j}::traj(&g, t), s.eval(t)] {{ println!(\"P {{}}\", y.iter().map(|v| format!(\"{{v:e}}\")).collect::<Vec<_>>().join(\" \")); }} \
             for y in [m{j}::traj_dt(&g, t), m{j}::traj_dt2(&g, t), s.eval_dt(t), s.eval_dt2(t)] {{ println!(\"D {{}}\", y.iter().map(|v| format!(\"{{v:e}}\")).collect::<Vec<_>>().join(\" \")); }} }} }} }}\n"
        ));
        let name = format!("traj_{j}");
        let mut co = v.options(Lang::C, &name);
        co.clamp = true;
        let out = export(&model, &co).unwrap();
        std::fs::write(d.join(format!("{name}.c")), out.main).unwrap();
        std::fs::write(d.join(format!("{name}.h")), out.header.unwrap()).unwrap();
        c.push_str(&format!("#include \"{name}.h\"\n"));
        cfiles.push(format!("{name}.c"));
        let cty = if v.precision == Precision::F64 {
            "double"
        } else {
            "float"
        };
        cbody.push_str(&format!(
            "    for (i = 0; i < 6; i++) for (j = 0; j < 6; j++) for (k = 0; k < 6; k++) {{\n\
             \x20       {cty} g[2], y[3], t = ({cty})h[k]; {name}_state s; int n;\n\
             \x20       g[0] = ({cty})h[i]; g[1] = ({cty})h[j]; {name}_init(&s, g);\n\
             \x20       {name}(g, t, y); printf(\"P\"); for (n = 0; n < 3; n++) printf(\" %.17e\", (double)y[n]); printf(\"\\n\");\n\
             \x20       {name}_eval(&s, t, y); printf(\"P\"); for (n = 0; n < 3; n++) printf(\" %.17e\", (double)y[n]); printf(\"\\n\");\n\
             \x20       {name}_dt(g, t, y); printf(\"D\"); for (n = 0; n < 3; n++) printf(\" %.17e\", (double)y[n]); printf(\"\\n\");\n\
             \x20       {name}_eval_dt2(&s, t, y); printf(\"D\"); for (n = 0; n < 3; n++) printf(\" %.17e\", (double)y[n]); printf(\"\\n\");\n\
             \x20   }}\n"
        ));
    }
    rs.push_str(&format!(
        "const H: [f64; 6] = [{}];\nfn main() {{\n{body}}}\n",
        hostile.join(", ")
    ));
    std::fs::write(d.join("main.rs"), rs).unwrap();
    compile(
        Command::new("rustc")
            .args(["-O", "--edition", "2021", "main.rs", "-o", "rust_bin"])
            .current_dir(d),
    );
    c.push_str(&format!(
        "int main(void) {{\n    const double h[6] = {{{}}};\n    int i, j, k;\n{cbody}    return 0;\n}}\n",
        chostile.join(", ")
    ));
    std::fs::write(d.join("main.c"), c).unwrap();
    compile(
        strict_cc(d)
            .args(["-o", "c_bin", "main.c"])
            .args(&cfiles)
            .arg("-lm"),
    );
    // Per variant and point: Rust prints 2 value lines and 4 derivative lines, C 2 and 2.
    for (bin, per_point) in [("rust_bin", 6), ("c_bin", 4)] {
        let out = crate::export::run(&d.join(bin), "");
        let mut lines = 0;
        for line in out.lines() {
            let mut it = line.split_whitespace();
            let kind = it.next().unwrap();
            let v: Vec<f64> = it.map(|x| x.parse().unwrap()).collect();
            for (i, y) in v.iter().enumerate() {
                assert!(y.is_finite(), "{bin}: {line}");
                if kind == "P" {
                    // f32 bounds are the f64 ones rounded to f32.
                    let slack = 1e-6 * (ws.max[i] - ws.min[i]);
                    assert!(
                        *y >= ws.min[i] - slack && *y <= ws.max[i] + slack,
                        "{bin}: output {i} = {y} outside [{}, {}]",
                        ws.min[i],
                        ws.max[i]
                    );
                }
            }
            lines += 1;
        }
        assert_eq!(lines, VARIANTS.len() * 6 * 6 * 6 * per_point, "{bin}");
    }
}
