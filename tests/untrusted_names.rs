//! Model files are untrusted input: a name in a model must never put code into what
//! `eqln-export` emits. Checked two ways, as docs/reliability.md describes:
//!
//! * the loader, the CSV route and the binary refuse names outside the rule of
//!   `eqln_core::names`, with the file, the place and the character;
//! * names that bypass the loader (a model built in memory) still come out inert: the generated
//!   C and Rust compile, define exactly the documented symbols (`nm`), and the Rust name
//!   constants hold the names byte for byte.
//!
//! The compiled checks need `cc`, `nm` and `rustc`; without them they say so and pass, except
//! under `CI=true`, where `.ci/run` guarantees them.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

use eqln_codegen::export::{export, ExportOptions, Lang};
use eqln_core::model::Model;
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::TestRunner;

use crate::export::{compile, strict_cc};

/// The issue's payload: closes the comment, defines an exported function in assembly, reopens.
const PAYLOAD: &str = "x */ __asm__(\".text\\n.ifndef injected\\n.globl injected\\ninjected: movl $42, %eax\\nret\\n.endif\"); /*";

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn phi1() -> Model {
    Model::load(&root().join("generated/models/phi1.json")).unwrap()
}

/// Whether the tools of the compiled checks exist; outside CI a missing one skips loudly.
fn tools_present(tools: &[&str]) -> bool {
    let missing: Vec<&str> = tools
        .iter()
        .copied()
        .filter(|t| Command::new(t).arg("--version").output().is_err())
        .collect();
    if missing.is_empty() {
        return true;
    }
    crate::skip::skip(&format!("{missing:?} (this check compiles generated code)"));
    false
}

/// Globally visible symbols an object file defines.
fn defined_symbols(object: &Path) -> BTreeSet<String> {
    let out = Command::new("nm")
        .args(["-g", "--defined-only"])
        .arg(object)
        .output()
        .expect("nm runs");
    assert!(out.status.success(), "nm {}", object.display());
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().nth(2).map(str::to_string))
        .collect()
}

/// What `traj.c` with derivatives must define and nothing more (docs/codegen.md).
fn documented_c_symbols(name: &str, workspace: bool) -> BTreeSet<String> {
    let mut s: BTreeSet<String> = [
        "",
        "_dt",
        "_dt2",
        "_init",
        "_eval",
        "_eval_dt",
        "_eval_dt2",
        "_in_training_domain",
        "_training_box",
        "_feature_box",
        "_time",
    ]
    .iter()
    .map(|suffix| format!("{name}{suffix}"))
    .collect();
    if workspace {
        s.insert(format!("{name}_workspace"));
    }
    s
}

fn options(lang: Lang, name: &str, model_name: &str) -> ExportOptions {
    let mut o = ExportOptions::new(lang);
    o.name = name.into();
    o.header_name = format!("{name}.h");
    o.derivatives = true;
    o.model_name = model_name.into();
    o
}

/// Writes the C of `model` as `<name>.c`/`<name>.h` in `dir`; returns the source path.
fn write_c(dir: &Path, model: &Model, name: &str, model_name: &str) -> PathBuf {
    let out = export(model, &options(Lang::C, name, model_name)).unwrap();
    std::fs::write(dir.join(format!("{name}.h")), out.header.unwrap()).unwrap();
    let source = dir.join(format!("{name}.c"));
    std::fs::write(&source, out.main).unwrap();
    source
}

/// Compiles every C source in one `cc -c` call and checks each object's defined symbols.
fn check_c_objects(dir: &Path, names: &[String], workspace: bool) {
    let mut cc = strict_cc(dir);
    cc.arg("-c");
    for n in names {
        cc.arg(format!("{n}.c"));
    }
    compile(&mut cc);
    for n in names {
        let got = defined_symbols(&dir.join(format!("{n}.o")));
        assert_eq!(got, documented_c_symbols(n, workspace), "{n}.o");
    }
}

/// The values of `pub const PARAMS`/`OUTPUTS` in generated Rust, read back with syn.
fn rust_name_constants(source: &str) -> (Vec<String>, Vec<String>) {
    let file = syn::parse_file(source).expect("generated Rust parses");
    let mut params = Vec::new();
    let mut outputs = Vec::new();
    for item in &file.items {
        let syn::Item::Impl(imp) = item else { continue };
        for it in &imp.items {
            let syn::ImplItem::Const(c) = it else {
                continue;
            };
            let slot = match c.ident.to_string().as_str() {
                "PARAMS" => &mut params,
                "OUTPUTS" => &mut outputs,
                _ => continue,
            };
            let syn::Expr::Array(a) = &c.expr else {
                panic!("{} is an array", c.ident)
            };
            for e in &a.elems {
                let syn::Expr::Lit(syn::ExprLit {
                    lit: syn::Lit::Str(s),
                    ..
                }) = e
                else {
                    panic!("{} holds string literals", c.ident)
                };
                slot.push(s.value());
            }
        }
    }
    (params, outputs)
}

/// Compiles the Rust of every model as one crate (a module each, called from one exported
/// probe) and checks that the object defines no unmangled symbol but the probe: code smuggled
/// out of a comment or literal (`global_asm!`, `#[no_mangle]`) would add one.
fn check_rust_crate(dir: &Path, models: &[(String, Model)], model_name: &str) {
    let mut modules = String::new();
    let mut calls = String::new();
    for (k, (name, model)) in models.iter().enumerate() {
        let source = export(model, &options(Lang::Rust, name, model_name))
            .unwrap()
            .main;
        let (params, outputs) = rust_name_constants(&source);
        assert_eq!(params, model.params, "{name}: PARAMS");
        assert_eq!(outputs, model.outputs, "{name}: OUTPUTS");
        let file = format!("{name}.rs");
        std::fs::write(dir.join(&file), source).unwrap();
        modules.push_str(&format!("mod m{k} {{ include!(\"{file}\"); }}\n"));
        let n = model.params.len();
        calls.push_str(&format!(
            "    y += m{k}::{name}(&[g; {n}], t)[0] + m{k}::{name}_dt(&[g; {n}], t)[0];\n"
        ));
    }
    let probe = format!(
        "#![allow(dead_code)]\n{modules}\n#[no_mangle]\npub extern \"C\" fn eqln_probe(g: f64, t: f64) -> f64 {{\n    let mut y = 0.0;\n{calls}    y\n}}\n"
    );
    std::fs::write(dir.join("probe.rs"), probe).unwrap();
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let mut cmd = Command::new(rustc);
    cmd.current_dir(dir).args([
        "--edition",
        "2021",
        "--crate-type",
        "lib",
        "--emit",
        "obj",
        "-O",
        "-D",
        "warnings",
        "-o",
        "probe.o",
        "probe.rs",
    ]);
    compile(&mut cmd);
    let unmangled: BTreeSet<String> = defined_symbols(&dir.join("probe.o"))
        .into_iter()
        .filter(|s| !(s.starts_with("_ZN") || s.starts_with("_R")))
        .collect();
    assert_eq!(
        unmangled,
        BTreeSet::from(["eqln_probe".to_string()]),
        "symbols of the Rust probe"
    );
}

#[test]
fn the_payload_in_a_model_file_is_refused_with_file_place_and_character() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root().join("generated/models/phi1.json")).unwrap();
    let mut json: serde_json::Value = serde_json::from_str(&text).unwrap();
    json["outputs"][0] = PAYLOAD.into();
    let evil = dir.path().join("evil.json");
    std::fs::write(&evil, serde_json::to_string(&json).unwrap()).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_eqln-export"))
        .arg(&evil)
        .args(["--lang", "c", "-o"])
        .arg(dir.path().join("traj.c"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    for part in ["evil.json", "outputs[0]", "U+0020", "at character 2"] {
        assert!(err.contains(part), "`{part}` missing from: {err}");
    }
    assert!(
        !err.contains('\u{1b}') && err.lines().count() == 1,
        "{err:?}"
    );
    assert!(!dir.path().join("traj.c").exists() && !dir.path().join("traj.h").exists());

    // The time name and a parameter name the same way.
    for (key, value) in [("time", "s */ evil(); /*"), ("params", "g\n#define")] {
        let mut j: serde_json::Value = serde_json::from_str(&text).unwrap();
        if key == "params" {
            j["params"][0] = value.into();
        } else {
            j["time"] = value.into();
        }
        let e = Model::from_json(&serde_json::to_string(&j).unwrap(), Path::new("m.json"))
            .unwrap_err()
            .to_string();
        let place = if key == "params" { "params[0]" } else { "time" };
        assert!(e.contains(place) && e.contains("U+00"), "{e}");
    }
}

#[test]
fn csv_column_names_that_break_the_rule_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("demos.csv");
    std::fs::write(&csv, "g,s,x */ y\n0.1,0,1\n0.1,1,2\n").unwrap();
    let model = dir.path().join("m.json");
    let out = Command::new(env!("CARGO_BIN_EXE_eqln"))
        .args(["train", "--csv"])
        .arg(&csv)
        .args([
            "--params",
            "g",
            "--time",
            "s",
            "--outputs",
            "x */ y",
            "-q",
            "-o",
        ])
        .arg(&model)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    for part in ["demos.csv", "line 1", "U+0020"] {
        assert!(err.contains(part), "`{part}` missing from: {err}");
    }
    assert!(!model.exists());
}

#[test]
fn the_payload_in_memory_compiles_to_exactly_the_documented_symbols() {
    // Bypassing the loader: what the backends' own escaping guarantees.
    let mut model = phi1();
    model.outputs[0] = PAYLOAD.into();
    model.outputs[1] = "y\\".into();
    model.time = "s */ evil(); /*".into();
    model.params[0] = "g??/\n#define traj evil".into();
    let model_name = "evil */ int x; /*.json\n#include <stdio.h>";
    let c = export(&model, &options(Lang::C, "traj", model_name)).unwrap();
    for text in [&c.main, c.header.as_ref().unwrap()] {
        let comments_closed = text.matches("*/").count();
        let comments_opened = text.matches("/*").count();
        assert_eq!(
            comments_opened, comments_closed,
            "every comment is the generator's"
        );
        assert!(!text.contains("??") && !text.contains("\n#define traj"));
    }
    if !tools_present(&["cc", "nm", "rustc"]) {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    write_c(dir.path(), &model, "traj", model_name);
    check_c_objects(dir.path(), &["traj".into()], true);
    check_rust_crate(dir.path(), &[("traj".into(), model)], model_name);
}

/// Names built from pieces that matter to C, Rust, Python, LaTeX and terminals.
fn hostile_name() -> impl Strategy<Value = String> {
    let pieces = prop::sample::select(vec![
        "*/",
        "/*",
        "//",
        "\n",
        "\r",
        "\\",
        "\"",
        "'",
        "??/",
        "??=",
        "\0",
        "\u{7}",
        "\u{1b}[31m",
        "\u{202e}",
        "\u{2066}",
        "\u{feff}",
        "\u{85}",
        "\u{2028}",
        "γ",
        "é",
        "x",
        "g",
        "_",
        ".",
        "-",
        "1",
        " ",
        "#",
        "`",
        "{",
        "}",
        "$",
        ";",
        "=",
        ",",
        ":",
        "r#",
        "#[",
        "]",
    ]);
    prop::collection::vec(pieces, 1..7).prop_map(|p| p.concat())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// The loader accepts a name exactly when it follows the rule.
    #[test]
    fn the_loader_refuses_every_name_outside_the_rule(name in hostile_name()) {
        let text = std::fs::read_to_string(root().join("tests/data/toy-model.json")).unwrap();
        let mut json: serde_json::Value = serde_json::from_str(&text).unwrap();
        json["outputs"][0] = name.clone().into();
        let loaded = Model::from_json(&serde_json::to_string(&json).unwrap(), Path::new("m.json"));
        let valid = eqln_core::names::check_name(&name).is_ok() && name != "g" && name != "t";
        prop_assert_eq!(loaded.is_ok(), valid, "{:?}: {:?}", name, loaded.err());
        if let Err(e) = loaded {
            let e = e.to_string();
            prop_assert!(e.contains("outputs[0]"), "{}", e);
            prop_assert!(!e.chars().any(|c| c.is_control()), "{:?}", e);
        }
    }
}

#[test]
fn hostile_names_in_memory_compile_to_exactly_the_documented_symbols() {
    // 24 models with random hostile names for every parameter, the time and every output,
    // compiled in one cc call and one rustc call.
    let mut runner = TestRunner::deterministic();
    let strategy = hostile_name();
    let mut draw = || strategy.new_tree(&mut runner).unwrap().current();
    let base = phi1();
    let models: Vec<(String, Model)> = (0..24)
        .map(|k| {
            let mut m = base.clone();
            // Distinct within a model, as any model's names are.
            m.params = vec![format!("{}0", draw())];
            m.time = format!("{}1", draw());
            m.outputs = (2..5).map(|i| format!("{}{i}", draw())).collect();
            (format!("traj{k}"), m)
        })
        .collect();
    let model_name = draw();
    if !tools_present(&["cc", "nm", "rustc"]) {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    for (name, m) in &models {
        write_c(dir.path(), m, name, &model_name);
    }
    let names: Vec<String> = models.iter().map(|(n, _)| n.clone()).collect();
    check_c_objects(dir.path(), &names, true);
    check_rust_crate(dir.path(), &models, &model_name);
}

/// Names a `--name` may be tried with: the words C, C++, Rust and the C library reserve and
/// the generated code's own locals, near misses of them, and random lower-case identifiers.
fn function_name() -> impl Strategy<Value = String> {
    let words = prop::sample::select(vec![
        "int", "double", "float", "sin", "sinf", "cosl", "exp", "main", "class", "fn", "gen",
        "state", "gamma", "out", "t", "s", "v0", "x", "y", "h", "k", "e", "tm", "time", "errno",
        "assert", "size_t", "uint32_t", "bool", "true", "eqln", "eqln_sin", "traj", "option",
        "nan", "inf", "pi", "sqrt", "printf", "abs", "div", "j0", "y1", "remove", "signal",
    ]);
    prop_oneof![
        words.clone().prop_map(str::to_string),
        (words, "[a-z0-9_]{0,3}").prop_map(|(w, tail)| format!("{w}{tail}")),
        "[a-z_][a-z0-9_]{0,10}",
    ]
}

/// Issue 28, defect 7: names that passed the old Rust-keyword check but wrote C that does not
/// compile or defines `main` (`int`, `double`, `sin`, `eqln_sigmoid`, `main`). Every name the
/// rule accepts must give C that compiles beside the standard headers (and as C++), and Rust
/// that compiles; the property runs on random and adversarial names.
#[test]
fn every_accepted_function_name_compiles_in_c_and_rust() {
    if !tools_present(&["cc", "c++", "nm", "rustc"]) {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let model = phi1();
    let mut runner = TestRunner::deterministic();
    let strategy = function_name();
    let mut accepted: Vec<String> = Vec::new();
    let mut refused = 0;
    while accepted.len() < 40 {
        let name = strategy.new_tree(&mut runner).unwrap().current();
        if accepted.contains(&name) {
            continue;
        }
        match export(&model, &options(Lang::C, &name, "phi1.json")) {
            Ok(_) => accepted.push(name),
            Err(e) => {
                assert!(
                    e.to_string().contains("not a valid function name"),
                    "{name}: {e}"
                );
                refused += 1;
            }
        }
        assert!(refused < 10_000, "the rule refuses almost everything");
    }
    assert!(refused > 0, "no name was refused: the strategy is too tame");
    let headers = "#include <assert.h>\n#include <ctype.h>\n#include <errno.h>\n#include <math.h>\n\
                   #include <stdbool.h>\n#include <stddef.h>\n#include <stdint.h>\n#include <stdio.h>\n\
                   #include <stdlib.h>\n#include <string.h>\n#include <time.h>\n";
    let mut cc = strict_cc(d);
    cc.arg("-c");
    for name in &accepted {
        write_c(d, &model, name, "phi1.json");
        // A controller's translation unit: the standard headers, then the generated one.
        let user = format!(
            "{headers}#include \"{name}.h\"\nvoid use_{name}(double *out) {{ const double g[1] = {{0.2}}; {name}(g, 0.5, out); }}\n"
        );
        std::fs::write(d.join(format!("use_{name}.c")), user).unwrap();
        cc.arg(format!("{name}.c")).arg(format!("use_{name}.c"));
    }
    compile(&mut cc);
    let mut cxx = Command::new("c++");
    cxx.current_dir(d)
        .args(["-fsyntax-only", "-Wall", "-Werror", "-x", "c++"]);
    for name in &accepted {
        cxx.arg(format!("use_{name}.c"));
    }
    compile(&mut cxx);
    let models: Vec<(String, Model)> = accepted
        .iter()
        .map(|n| (n.clone(), model.clone()))
        .collect();
    check_rust_crate(d, &models, "phi1.json");
}
