//! Calls one generated function `N` times, for instruction counts under valgrind:
//!
//! ```text
//! cargo build --release -p eqln-generated --example calls
//! valgrind --tool=callgrind target/release/examples/calls phi1 rust_f64_std 100001
//! ```
//!
//! `scripts/callgrind.sh` runs every variant twice (1 and 100 001 calls) and prints the
//! difference per call, which removes start-up (the loop's own bookkeeping, a string match and
//! a few instructions, stays in).

use std::hint::black_box;
use std::process::ExitCode;

use eqln_generated::{phi1, phi3};

macro_rules! run {
    ($task:ident, $variant:expr, $n:expr, $g:expr) => {{
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/models/",
            stringify!($task),
            ".json"
        );
        let model = eqln_core::model::Model::load(std::path::Path::new(path)).ok()?;
        // The middle of the training box, as in the criterion benchmark.
        let b = &model.domain.training_box;
        let g: [f64; $g] = core::array::from_fn(|i| 0.5 * (b[i][0] + b[i][1]));
        let g32: [f32; $g] = g.map(|v| v as f32);
        let mut sink = 0.0f64;
        let mut t = 0.37;
        let s = $task::f64_std::Traj::new(&g);
        let sb = $task::f64_builtin::Traj::new(&g);
        let s32 = $task::f32_builtin::Traj::new(&g32);
        let mut scratch = model.scratch();
        let mut out = vec![0.0; model.outputs.len()];
        for _ in 0..$n {
            let y = match $variant {
                // `black_box` on the whole result keeps every output computed.
                "rust_f64_std" => black_box($task::f64_std::traj(black_box(&g), black_box(t)))[0],
                "rust_f64_builtin" => {
                    black_box($task::f64_builtin::traj(black_box(&g), black_box(t)))[0]
                }
                "rust_f32_builtin" => f64::from(
                    black_box($task::f32_builtin::traj(
                        black_box(&g32),
                        black_box(t as f32),
                    ))[0],
                ),
                "network_forward" => {
                    model.predict_with(black_box(&g), black_box(t), &mut scratch, &mut out);
                    black_box(&out)[0]
                }
                "traj_eval_f64_std" => black_box(black_box(&s).eval(black_box(t)))[0],
                "traj_eval_f64_builtin" => black_box(black_box(&sb).eval(black_box(t)))[0],
                "traj_eval_f32_builtin" => {
                    f64::from(black_box(black_box(&s32).eval(black_box(t as f32)))[0])
                }
                _ => return None,
            };
            sink += y;
            t += 1e-9;
        }
        Some(sink)
    }};
}

fn call(task: &str, variant: &str, n: u64) -> Option<f64> {
    match task {
        "phi1" => run!(phi1, variant, n, 1),
        "phi3" => run!(phi3, variant, n, 3),
        _ => None,
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let n = args.get(3).and_then(|a| a.parse().ok());
    match (args.get(1), args.get(2), n) {
        (Some(task), Some(variant), Some(n)) => match call(task, variant, n) {
            Some(sink) => {
                println!("{sink}");
                ExitCode::SUCCESS
            }
            None => {
                eprintln!("calls: unknown task `{task}` or variant `{variant}`");
                ExitCode::FAILURE
            }
        },
        _ => {
            eprintln!("usage: calls phi1|phi3 network_forward|rust_f64_std|rust_f64_builtin|rust_f32_builtin|traj_eval_f64_std|traj_eval_f32_builtin N");
            ExitCode::FAILURE
        }
    }
}
