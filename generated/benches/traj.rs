//! Nanoseconds per call of the generated code for Φ1 and Φ3, against the network it was
//! generated from: `cargo bench -p eqln-generated --bench traj`.
//!
//! Criterion measures the Rust variants (f64/std, f64/built-in, f32/built-in), `Traj::eval`,
//! the network's allocation-free single-query forward and the expression-DAG interpreter. The
//! generated C (`generated/c/*.c`, f64/std) is compiled with `cc -O2` into a small timing
//! harness and reported after criterion's results (best of 5 runs of 10⁷ calls).

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::hint::black_box;
use std::path::Path;
use std::process::Command;

use criterion::Criterion;
use eqln_core::expr::model_dag;
use eqln_core::model::Model;

fn model(task: &str) -> Model {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("models/{task}.json"));
    Model::load(&path).unwrap()
}

/// The middle of the training box: a typical query.
fn gamma<const N: usize>(m: &Model) -> [f64; N] {
    core::array::from_fn(|i| 0.5 * (m.domain.training_box[i][0] + m.domain.training_box[i][1]))
}

macro_rules! bench_task {
    ($c:expr, $task:ident, $n:literal) => {{
        use eqln_generated::$task as code;
        let m = model(stringify!($task));
        let g: [f64; $n] = gamma(&m);
        let g32: [f32; $n] = g.map(|v| v as f32);
        let t = 0.37;
        let mut group = $c.benchmark_group(stringify!($task));
        let mut scratch = m.scratch();
        let mut out = vec![0.0; m.outputs.len()];
        group.bench_function("network_forward", |b| {
            b.iter(|| {
                m.predict_with(black_box(&g), black_box(t), &mut scratch, &mut out);
                black_box(out[0])
            })
        });
        let dag = model_dag(&m);
        let mut inputs = g.to_vec();
        inputs.push(t);
        group.bench_function("dag_interpreter", |b| {
            b.iter(|| dag.root_values(black_box(&inputs)))
        });
        group.bench_function("rust_f64_std", |b| {
            b.iter(|| code::f64_std::traj(black_box(&g), black_box(t)))
        });
        group.bench_function("rust_f64_builtin", |b| {
            b.iter(|| code::f64_builtin::traj(black_box(&g), black_box(t)))
        });
        group.bench_function("rust_f32_builtin", |b| {
            b.iter(|| code::f32_builtin::traj(black_box(&g32), black_box(t as f32)))
        });
        let s = code::f64_std::Traj::new(&g);
        group.bench_function("traj_eval_f64_std", |b| {
            b.iter(|| black_box(&s).eval(black_box(t)))
        });
        let sb = code::f64_builtin::Traj::new(&g);
        group.bench_function("traj_eval_f64_builtin", |b| {
            b.iter(|| black_box(&sb).eval(black_box(t)))
        });
        let s32 = code::f32_builtin::Traj::new(&g32);
        group.bench_function("traj_eval_f32_builtin", |b| {
            b.iter(|| black_box(&s32).eval(black_box(t as f32)))
        });
        group.bench_function("traj_dt2_f64_std", |b| {
            b.iter(|| code::f64_std::traj_dt2(black_box(&g), black_box(t)))
        });
        group.finish();
    }};
}

/// Times `traj` and `traj_eval` of the generated C with a `cc -O2` harness.
fn bench_c(task: &str, n: usize) {
    let c_dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("c");
    let dir = tempfile::tempdir().unwrap();
    let m = model(task);
    let g: Vec<String> = (0..n)
        .map(|i| {
            format!(
                "{:?}",
                0.5 * (m.domain.training_box[i][0] + m.domain.training_box[i][1])
            )
        })
        .collect();
    let d = m.outputs.len();
    let harness = format!(
        r#"#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <time.h>
#include "{task}.h"
static double now(void) {{ struct timespec ts; clock_gettime(CLOCK_MONOTONIC, &ts); return ts.tv_sec * 1e9 + ts.tv_nsec; }}
int main(void) {{
    volatile double sink = 0.0;
    double g[{n}] = {{{g}}}, y[{d}], best_traj = 1e300, best_eval = 1e300;
    const long calls = 10000000;
    traj_state s;
    int rep; long i;
    traj_init(&s, g);
    for (rep = 0; rep < 5; rep++) {{
        double t = 0.37, t0 = now(), dt;
        for (i = 0; i < calls; i++) {{ traj(g, t, y); sink += y[0]; t += 1e-12; }}
        dt = (now() - t0) / calls; if (dt < best_traj) best_traj = dt;
        t = 0.37; t0 = now();
        for (i = 0; i < calls; i++) {{ traj_eval(&s, t, y); sink += y[0]; t += 1e-12; }}
        dt = (now() - t0) / calls; if (dt < best_eval) best_eval = dt;
    }}
    printf("%.2f %.2f\n", best_traj, best_eval);
    return sink == 12345.0;
}}
"#,
        g = g.join(", ")
    );
    std::fs::write(dir.path().join("bench.c"), harness).unwrap();
    let bin = dir.path().join("bench");
    let ok = Command::new("cc")
        .args(["-O2", "-std=c99", "-I"])
        .arg(&c_dir)
        .arg(dir.path().join("bench.c"))
        .arg(c_dir.join(format!("{task}.c")))
        .arg("-o")
        .arg(&bin)
        .arg("-lm")
        .status()
        .unwrap()
        .success();
    assert!(ok, "cc failed on the C benchmark harness");
    let out = Command::new(&bin).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    let v: Vec<&str> = text.split_whitespace().collect();
    println!(
        "{task}/c_f64_std (cc -O2): traj {} ns/call, traj_eval {} ns/call",
        v[0], v[1]
    );
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    bench_task!(c, phi1, 1);
    bench_task!(c, phi3, 3);
    c.final_summary();
    bench_c("phi1", 1);
    bench_c("phi3", 3);
}
