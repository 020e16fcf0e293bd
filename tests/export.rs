//! Generated Rust and C compiled with rustc and cc, run, and compared with the network: every
//! built-in model and 50 random networks, f64 with std and built-in math (and f32 for the
//! built-in models), with derivatives checked against finite differences of `traj` and the
//! partially evaluated `Traj::eval` / `traj_eval` checked against `traj`.

use std::path::{Path, PathBuf};
use std::process::Command;

use eqln_codegen::export::{export, ExportOptions, Lang};
use eqln_codegen::options::{MathLib, Precision};
use eqln_core::expr::random::random_model;
use eqln_core::model::Model;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The built-in tasks' models: the committed `generated/models/*.json` and the test fixtures.
pub fn builtin_models() -> Vec<(String, Model)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut out = Vec::new();
    let mut paths: Vec<PathBuf> = std::fs::read_dir(root.join("generated/models"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    paths.sort();
    assert!(
        paths.len() >= 5,
        "generated/models holds the built-in tasks' models"
    );
    paths.push(root.join("tests/data/toy-model.json"));
    paths.push(root.join("tests/data/phi2-model.json"));
    paths.push(root.join("tests/data/laurent-model.json"));
    paths.push(root.join("tests/data/rational-model.json"));
    for p in paths {
        let name = p.file_stem().unwrap().to_string_lossy().into_owned();
        out.push((name, Model::load(&p).unwrap()));
    }
    out
}

/// One code variant under test.
#[derive(Clone, Copy, Debug)]
pub struct Variant {
    pub precision: Precision,
    pub math: MathLib,
}

impl Variant {
    pub fn tag(&self) -> String {
        format!(
            "{}_{}",
            match self.precision {
                Precision::F64 => "f64",
                Precision::F32 => "f32",
            },
            match self.math {
                MathLib::Std => "std",
                MathLib::Builtin => "builtin",
            }
        )
    }

    pub fn options(&self, lang: Lang, name: &str) -> ExportOptions {
        let mut o = ExportOptions::new(lang);
        o.name = name.into();
        o.header_name = format!("{name}.h");
        o.precision = self.precision;
        o.math = self.math;
        o.derivatives = true;
        o
    }

    const fn new(precision: Precision, math: MathLib) -> Variant {
        Variant { precision, math }
    }

    fn ty(&self) -> &'static str {
        match self.precision {
            Precision::F64 => "f64",
            Precision::F32 => "f32",
        }
    }

    fn cty(&self) -> &'static str {
        match self.precision {
            Precision::F64 => "double",
            Precision::F32 => "float",
        }
    }
}

/// Every precision and math library, f64 first.
const VARIANTS: [Variant; 4] = [
    Variant::new(Precision::F64, MathLib::Std),
    Variant::new(Precision::F64, MathLib::Builtin),
    Variant::new(Precision::F32, MathLib::Std),
    Variant::new(Precision::F32, MathLib::Builtin),
];

/// Step of the finite differences (the time ranges are of order 1).
const H: f64 = 1e-3;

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

pub fn run(bin: &Path, input: &str) -> String {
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

/// `cc` with the flags generated C must pass: C99, every warning an error, optimised.
pub fn strict_cc(dir: &Path) -> Command {
    let mut cc = Command::new("cc");
    cc.args([
        "-O2",
        "-std=c99",
        "-Wall",
        "-Wextra",
        "-Wpedantic",
        "-Werror",
    ])
    .current_dir(dir);
    cc
}

pub fn compile(cmd: &mut Command) {
    let out = cmd.output().expect("compiler runs");
    assert!(
        out.status.success(),
        "compilation failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// One generated unit: a model in one variant.
struct Case {
    model: Model,
    label: String,
    variant: Variant,
    points: Vec<Vec<f64>>,
}

/// What a driver prints per point: traj, eval, then (f64 only) traj_dt, eval_dt, traj_dt2,
/// eval_dt2 and traj at t−2h, t−h, t+h, t+2h; vectors separated by `|`.
/// The Rust driver's function for case `k`. One function per case, never inlined: one
/// `main` holding every case made a single function so large that rustc took 50 s on it.
fn rust_case(k: usize, c: &Case) -> String {
    let (n, ty) = (c.model.params.len(), c.variant.ty());
    let mut s = format!(
        "#[inline(never)]\nfn case_{k}(x: &[f64]) {{ let g: [{ty}; {n}] = core::array::from_fn(|i| x[i] as {ty}); let t = x[{n}] as {ty}; \
         let s = m{k}::Traj::new(&g); let mut out = vec![m{k}::traj(&g, t).to_vec(), s.eval(t).to_vec()];"
    );
    if c.variant.precision == Precision::F64 {
        s.push_str(&format!(
            " out.push(m{k}::traj_dt(&g, t).to_vec()); out.push(s.eval_dt(t).to_vec()); \
             out.push(m{k}::traj_dt2(&g, t).to_vec()); out.push(s.eval_dt2(t).to_vec()); \
             for d in [-2.0, -1.0, 1.0, 2.0] {{ out.push(m{k}::traj(&g, t + d * {H:?}).to_vec()); }}"
        ));
    }
    s.push_str(&format!(
        " out.push(vec![if m{k}::Traj::in_training_domain(&g) {{ 1.0 }} else {{ 0.0 }}]);"
    ));
    s.push_str(
        " println!(\"{}\", out.iter().map(|v| v.iter().map(|y| format!(\"{y:e}\")).collect::<Vec<_>>().join(\" \")).collect::<Vec<_>>().join(\" | \")); }\n",
    );
    s
}

fn c_arm(k: usize, c: &Case) -> String {
    let (n, o, ty) = (c.model.params.len(), c.model.outputs.len(), c.variant.cty());
    let name = format!("traj_{k}");
    let gamma = "g";
    let mut s = format!(
        "    case {k}: {{ {ty} g[{}]; {ty} y[{o}]; {name}_state st; int i; {ty} t = ({ty})x[{n}]; for (i = 0; i < {n}; i++) g[i] = ({ty})x[i];\n\
         \x20       {name}({gamma}, t, y); put(y, {o}); {name}_init(&st, {gamma}); {name}_eval(&st, t, y); put(y, {o});\n",
        n.max(1)
    );
    if c.variant.precision == Precision::F64 {
        s.push_str(&format!(
            "        {name}_dt({gamma}, t, y); put(y, {o}); {name}_eval_dt(&st, t, y); put(y, {o});\n\
             \x20       {name}_dt2({gamma}, t, y); put(y, {o}); {name}_eval_dt2(&st, t, y); put(y, {o});\n\
             \x20       {{ const double d[4] = {{-2.0, -1.0, 1.0, 2.0}}; for (i = 0; i < 4; i++) {{ {name}({gamma}, t + d[i] * {H:?}, y); put(y, {o}); }} }}\n"
        ));
    }
    s.push_str(&format!(
        "        {{ {ty} in_box = {name}_in_training_domain({gamma}) ? 1 : 0; put(&in_box, 1); }}\n"
    ));
    s.push_str("        printf(\"\\n\"); break; }\n");
    s
}

fn parse(line: &str) -> Vec<Vec<f64>> {
    line.split('|')
        .map(|v| v.split_whitespace().map(|x| x.parse().unwrap()).collect())
        .collect()
}

/// Checks one language's output; returns the worst relative deviation per variant tag.
fn check(lang: &str, cases: &[Case], output: &str) -> std::collections::BTreeMap<String, f64> {
    let mut worst = std::collections::BTreeMap::new();
    let (mut exact, mut total) = (0usize, 0usize);
    let mut lines = output.lines();
    for c in cases {
        let n = c.model.params.len();
        let tol = match c.variant.precision {
            Precision::F64 => 1e-12,
            Precision::F32 => 1e-5,
        };
        let w = worst.entry(c.variant.tag()).or_insert(0.0f64);
        let (exact, total) = (&mut exact, &mut total);
        for p in &c.points {
            let v = parse(lines.next().expect("one line per point"));
            let want = c.model.predict(&p[..n], p[n]);
            let ctx = || format!("{lang} {} {} at {p:?}", c.label, c.variant.tag());
            for (a, b) in want.iter().zip(&v[0]) {
                let err = (a - b).abs() / a.abs().max(1.0);
                *w = w.max(err);
                assert!(
                    err <= tol,
                    "{}: network {a}, generated {b} ({err:e})",
                    ctx()
                );
            }
            assert_eq!(v[0].len(), want.len(), "{}", ctx());
            let inside = if c.model.domain.in_training_box(&p[..n]) {
                1.0
            } else {
                0.0
            };
            assert_eq!(
                v.last().unwrap(),
                &vec![inside],
                "{}: in_training_domain",
                ctx()
            );
            // The partially evaluated form: equal to rounding (bit for bit unless a hoisted
            // part of a sum reassociates it).
            let same = |a: &[f64], b: &[f64], what: &str| {
                assert_eq!(a.len(), b.len());
                for (x, y) in a.iter().zip(b) {
                    assert!(
                        (x - y).abs() <= tol * x.abs().max(1.0),
                        "{}: {what} {y} vs {x}",
                        ctx()
                    );
                }
            };
            same(&v[0], &v[1], "eval vs traj");
            *exact += usize::from(v[0] == v[1]);
            *total += 1;
            if c.variant.precision == Precision::F64 {
                // A derivative is a sum of products whose terms can cancel: hoisting
                // reassociates those sums, so the two forms agree to rounding relative to the
                // point's largest value, output or derivative, not to the derivative itself.
                let scale = v[0]
                    .iter()
                    .chain(&v[2])
                    .chain(&v[4])
                    .fold(1f64, |m, x| m.max(x.abs()));
                let close = |a: &[f64], b: &[f64], what: &str| {
                    assert_eq!(a.len(), b.len());
                    for (x, y) in a.iter().zip(b) {
                        assert!(
                            (x - y).abs() <= tol * scale,
                            "{}: {what} {y} vs {x} (scale {scale})",
                            ctx()
                        );
                    }
                };
                close(&v[2], &v[3], "eval_dt vs traj_dt");
                close(&v[4], &v[5], "eval_dt2 vs traj_dt2");
                #[allow(clippy::needless_range_loop)] // ten vectors indexed alike
                for i in 0..want.len() {
                    let (m2, m1, y0, p1, p2) = (v[6][i], v[7][i], v[0][i], v[8][i], v[9][i]);
                    // Fourth-order central differences; the gap to the second-order ones
                    // bounds their truncation error, which is large where higher derivatives
                    // are (an exp of an exp).
                    let d1 = (m2 - 8.0 * m1 + 8.0 * p1 - p2) / (12.0 * H);
                    let d2 = (-m2 + 16.0 * m1 - 30.0 * y0 + 16.0 * p1 - p2) / (12.0 * H * H);
                    let (c1, c2) = ((p1 - m1) / (2.0 * H), (m1 - 2.0 * y0 + p1) / (H * H));
                    let scale = 1f64.max(y0.abs()).max(v[2][i].abs()).max(v[4][i].abs());
                    assert!(
                        (d1 - v[2][i]).abs() <= 1e-6 * scale + (d1 - c1).abs(),
                        "{}: traj_dt {} vs finite difference {d1}",
                        ctx(),
                        v[2][i]
                    );
                    assert!(
                        (d2 - v[4][i]).abs() <= 1e-5 * scale + (d2 - c2).abs(),
                        "{}: traj_dt2 {} vs finite difference {d2}",
                        ctx(),
                        v[4][i]
                    );
                }
            }
        }
    }
    assert!(lines.next().is_none());
    eprintln!("{lang}: eval equal to traj bit for bit at {exact} of {total} points");
    worst
}

#[test]
fn generated_rust_and_c_equal_the_network() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let mut models: Vec<(String, Model, bool)> = builtin_models()
        .into_iter()
        .map(|(n, m)| (n, m, true))
        .collect();
    models.extend((0..50).map(|i| (format!("random-{i}"), random_model(&mut rng), false)));
    let mut prng = ChaCha8Rng::seed_from_u64(11);
    let mut cases = Vec::new();
    for (label, model, builtin) in &models {
        let pts = points(model, &mut prng);
        let variants: &[Variant] = if *builtin { &VARIANTS } else { &VARIANTS[..2] };
        for v in variants {
            cases.push(Case {
                model: model.clone(),
                label: label.clone(),
                variant: *v,
                points: pts.clone(),
            });
        }
    }
    let mut input = String::new();
    for (k, c) in cases.iter().enumerate() {
        for p in &c.points {
            input.push_str(&k.to_string());
            for v in p {
                input.push_str(&format!(" {v:e}"));
            }
            input.push('\n');
        }
    }
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();

    let mut main = String::from("#![allow(dead_code)]\nuse std::io::BufRead;\n");
    let mut arms = String::new();
    let mut csrc = String::from(
        "#include <stdio.h>\n#include <stdlib.h>\nstatic void put(const void *p, int n);\n",
    );
    let mut carms = String::new();
    let mut cfiles = Vec::new();
    for (k, c) in cases.iter().enumerate() {
        let rs = export(&c.model, &c.variant.options(Lang::Rust, "traj")).unwrap();
        std::fs::write(d.join(format!("m{k}.rs")), rs.main).unwrap();
        main.push_str(&format!("mod m{k} {{ include!(\"m{k}.rs\"); }}\n"));
        main.push_str(&rust_case(k, c));
        arms.push_str(&format!("{k} => case_{k}(&x), "));

        let name = format!("traj_{k}");
        let cc = export(&c.model, &c.variant.options(Lang::C, &name)).unwrap();
        std::fs::write(d.join(format!("{name}.c")), cc.main).unwrap();
        std::fs::write(d.join(format!("{name}.h")), cc.header.unwrap()).unwrap();
        csrc.push_str(&format!("#include \"{name}.h\"\n"));
        carms.push_str(&c_arm(k, c));
        cfiles.push(format!("{name}.c"));
    }
    main.push_str(&format!(
        "fn main() {{ for line in std::io::stdin().lock().lines() {{ let line = line.unwrap(); \
         let mut it = line.split_whitespace(); let k: usize = it.next().unwrap().parse().unwrap(); \
         let x: Vec<f64> = it.map(|x| x.parse().unwrap()).collect(); match k {{ {arms} _ => unreachable!() }} }} }}\n"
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
    let worst = check("rust", &cases, &run(&d.join("rust_bin"), &input));
    eprintln!("rust: max relative deviation from the network per variant: {worst:?}");

    // `put` prints doubles and floats alike (the case knows which it passed).
    let mut put = String::from(
        "static int is_float;\nstatic void put(const void *p, int n) {\n    int i;\n    printf(\" |\");\n    for (i = 0; i < n; i++) {\n        if (is_float) printf(\" %.9e\", (double)((const float *)p)[i]);\n        else printf(\" %.17e\", ((const double *)p)[i]);\n    }\n}\n",
    );
    let mut flags = String::new();
    for (k, c) in cases.iter().enumerate() {
        if c.variant.precision == Precision::F32 {
            flags.push_str(&format!("        case {k}: is_float = 1; break;\n"));
        }
    }
    put.push_str(&format!(
        "int main(void) {{\n    int k; double x[8];\n    char line[4096];\n    while (fgets(line, sizeof line, stdin)) {{\n        char *p = line; int i;\n        k = (int)strtol(p, &p, 10);\n        for (i = 0; i < 8; i++) x[i] = strtod(p, &p);\n        is_float = 0;\n        switch (k) {{\n{flags}        default: break;\n        }}\n        switch (k) {{\n{carms}        default: return 1;\n        }}\n    }}\n    return 0;\n}}\n"
    ));
    csrc.push_str(&put);
    std::fs::write(d.join("main.c"), csrc).unwrap();
    compile(
        strict_cc(d)
            .args(["-o", "c_bin", "main.c"])
            .args(&cfiles)
            .arg("-lm"),
    );
    // The C driver starts every line with " |": drop the empty first vector.
    let out: String = run(&d.join("c_bin"), &input)
        .lines()
        .map(|l| format!("{}\n", l.trim_start().trim_start_matches('|')))
        .collect();
    let worst = check("c", &cases, &out);
    eprintln!("c: max relative deviation from the network per variant: {worst:?}");
}

/// A header-only file is its own translation unit's every definition: it must compile with
/// every warning an error, included twice (from two functions' files it would be), with each
/// math library. (A `static inline` once leaked onto a table inside the built-in `exp`.)
#[test]
fn header_only_c_compiles_with_every_warning_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for (label, model) in builtin_models() {
        for v in VARIANTS {
            let mut o = v.options(Lang::C, "traj");
            o.header_only = true;
            let header = export(&model, &o).unwrap().main;
            let file = format!("{label}_{}.h", v.tag());
            std::fs::write(d.join(&file), header).unwrap();
            let unit = format!(
                "#include \"{file}\"\n#include \"{file}\"\nint main(void) {{ return 0; }}\n"
            );
            std::fs::write(d.join("unit.c"), unit).unwrap();
            compile(strict_cc(d).args(["-c", "unit.c", "-o", "unit.o"]));
        }
    }
}

/// A model of one hidden layer or two of `exp`, square, product and `sin` units with weights
/// of random sign and magnitudes from 0.1 to 50 (many of which overflow `f32` somewhere in the
/// box, few of which overflow `f64`), over g in [0, 3] and t in [0, 10].
fn overflow_prone_model(rng: &mut ChaCha8Rng) -> Model {
    use eqln_core::domain::Domain;
    use eqln_core::network::{Architecture, Network};
    use eqln_core::units::UnitCounts;
    let layers = rng.random_range(1..=2usize);
    let hidden: Vec<UnitCounts> = (0..layers)
        .map(|_| loop {
            let c = UnitCounts {
                exp: rng.random_range(0..=1),
                square: rng.random_range(0..=1),
                mul: rng.random_range(0..=1),
                sin: rng.random_range(0..=1),
                ..UnitCounts::default()
            };
            if c.outputs() > 0 {
                break c;
            }
        })
        .collect();
    let mut network = Network::zeros(Architecture {
        inputs: 2,
        hidden,
        outputs: 1,
    });
    for p in network.params_mut() {
        let magnitude = 10f64.powf(rng.random_range(-1.0..1.7));
        *p = if rng.random::<bool>() {
            magnitude
        } else {
            -magnitude
        };
    }
    let domain = Domain {
        feature_box: vec![[0.0, 3.0]],
        training_box: vec![[1.0, 2.0]],
        time: [0.0, 10.0],
    };
    Model::single(vec!["g".into()], "t", vec!["y".into()], domain, network)
}

/// Issue 28, defect 1: the finiteness proof ran in f64 whatever the precision, so an f32
/// export of `exp(10 t)` over t in [0, 10] was accepted and returned inf. Every f32 export that
/// is accepted must now give finite outputs on a grid over the box when compiled and run.
#[test]
fn accepted_f32_exports_are_finite_on_a_grid_over_the_box() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let mut rng = ChaCha8Rng::seed_from_u64(28);
    let (mut accepted, mut refused) = (Vec::new(), 0usize);
    for k in 0..80 {
        let model = overflow_prone_model(&mut rng);
        let math = if k % 2 == 0 {
            MathLib::Std
        } else {
            MathLib::Builtin
        };
        let opts = ExportOptions {
            name: format!("f{k}"),
            precision: Precision::F32,
            math,
            header_only: true,
            ..ExportOptions::new(Lang::C)
        };
        match export(&model, &opts) {
            Ok(files) => {
                // One translation unit each: header-only helpers are per-file.
                std::fs::write(d.join(format!("f{k}.h")), &files.main).unwrap();
                let unit = format!(
                    "#include <math.h>\n#include <stdio.h>\n#include \"f{k}.h\"\n\
                     int check_f{k}(void) {{\n  int i, j, bad = 0; float g[1], y[1];\n\
                     \x20 for (i = 0; i <= 60; i++) for (j = 0; j <= 200; j++) {{\n\
                     \x20   float t = 10.0f * (float)j / 200.0f; g[0] = 3.0f * (float)i / 60.0f;\n\
                     \x20   f{k}(g, t, y);\n\
                     \x20   if (!isfinite(y[0])) {{ printf(\"f{k} %g %g %g\\n\", g[0], t, y[0]); bad++; }}\n\
                     \x20 }}\n  return bad;\n}}\n"
                );
                std::fs::write(d.join(format!("f{k}.c")), unit).unwrap();
                accepted.push(k);
            }
            Err(e) => {
                let text = e.to_string();
                assert!(text.contains("f32") && text.contains("--clamp"), "{text}");
                refused += 1;
            }
        }
    }
    // Both outcomes occur, so the check below is not vacuous and the proof is not a refusal
    // of everything.
    assert!(
        accepted.len() >= 10 && refused >= 10,
        "{} accepted, {refused} refused",
        accepted.len()
    );
    let mut main = String::from("#include <stdio.h>\n");
    for k in &accepted {
        main.push_str(&format!("int check_f{k}(void);\n"));
    }
    main.push_str("int main(void) {\n  int bad = 0;\n");
    for k in &accepted {
        main.push_str(&format!("  bad += check_f{k}();\n"));
    }
    main.push_str("  printf(\"%d\\n\", bad);\n  return 0;\n}\n");
    std::fs::write(d.join("main.c"), &main).unwrap();
    let mut cc = Command::new("cc");
    cc.args(["-O1", "-std=c99", "main.c"])
        .args(accepted.iter().map(|k| format!("f{k}.c")))
        .args(["-o", "main", "-lm"])
        .current_dir(d);
    compile(&mut cc);
    let out = run(&d.join("main"), "");
    assert_eq!(
        out.lines().last(),
        Some("0"),
        "non-finite outputs of accepted f32 exports:\n{out}"
    );
}

#[test]
fn the_code_computes_the_factored_form_where_it_has_fewer_operations() {
    // Φ4's y = (γ₁ + 0.15)·(1 − cos(π·s/2)): the network's DAG multiplies three scaled sums;
    // with 0.15 recognised, y and z share `γ₁ + 0.15`.
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let model = Model::load(&root.join("generated/models/phi4.json")).unwrap();
    let network = eqln_core::expr::model_dag(&model);
    let code = eqln_codegen::export::code_dag(&model);
    assert!(
        code.len() < network.len(),
        "{} vs {}",
        code.len(),
        network.len()
    );
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    for _ in 0..2000 {
        // Inside and well outside the feature box and time range.
        let x = [rng.random_range(-1.0..2.0), rng.random_range(-1.0..3.0)];
        for (a, b) in network.root_values(&x).iter().zip(code.root_values(&x)) {
            assert!(
                (a - b).abs() <= 1e-13 * a.abs().max(1.0),
                "at {x:?}: {a} vs {b}"
            );
        }
    }
    // A model whose factored form is no cheaper and has no constant to recognise keeps its
    // network's DAG (an early training of the toy task).
    let old = Model::load(&root.join("tests/data/toy-model.json")).unwrap();
    let dag = eqln_core::expr::model_dag(&old);
    assert_eq!(
        format!("{:?}", eqln_codegen::export::code_dag(&old).nodes()),
        format!("{:?}", dag.nodes())
    );
}
