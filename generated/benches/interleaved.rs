//! Nanoseconds per call, measured so that a noisy machine cannot favour one side:
//! `cargo bench -p eqln-generated --bench interleaved`.
//!
//! Every variant of a task (the network's single-query forward and the generated functions)
//! runs in batches of 100 000 calls, round-robin, for 60 rounds; the figure is each variant's
//! fastest batch, with the median batch beside it. Interference from other tenants of a
//! virtual machine only ever adds time, and it comes in bursts that a whole criterion run of
//! one variant can fall into; taking the minimum of interleaved batches gives every variant the
//! same quiet moments. The calls are the ones `benches/traj.rs` times with criterion: inputs
//! and outputs through `black_box`, gamma at the middle of the training box, t = 0.37.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

use eqln_core::model::Model;

const CALLS: u32 = 100_000;
const ROUNDS: usize = 60;

fn model(task: &str) -> Model {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("models/{task}.json"));
    Model::load(&path).unwrap()
}

/// Nanoseconds per call of one batch.
fn batch<R>(f: &mut impl FnMut() -> R) -> f64 {
    let start = Instant::now();
    for _ in 0..CALLS {
        black_box(f());
    }
    start.elapsed().as_secs_f64() * 1e9 / f64::from(CALLS)
}

/// Round-robin batches of every variant; returns (name, fastest, median) per variant.
fn interleave(
    variants: &mut [(&'static str, &mut dyn FnMut() -> f64)],
) -> Vec<(&'static str, f64, f64)> {
    let mut times: Vec<Vec<f64>> = vec![Vec::with_capacity(ROUNDS); variants.len()];
    for _ in 0..ROUNDS {
        for (i, (_, run)) in variants.iter_mut().enumerate() {
            times[i].push(run());
        }
    }
    variants
        .iter()
        .zip(times)
        .map(|((name, _), mut t)| {
            t.sort_by(f64::total_cmp);
            (*name, t[0], t[t.len() / 2])
        })
        .collect()
}

macro_rules! task {
    ($task:ident, $n:literal) => {{
        use eqln_generated::$task as code;
        let m = model(stringify!($task));
        let g: [f64; $n] =
            core::array::from_fn(|i| 0.5 * (m.domain.training_box[i][0] + m.domain.training_box[i][1]));
        let g32: [f32; $n] = g.map(|v| v as f32);
        let t = 0.37;
        let mut scratch = m.scratch();
        let mut out = vec![0.0; m.outputs.len()];
        let s = code::f64_std::Traj::new(&g);
        let sb = code::f64_builtin::Traj::new(&g);
        let s32 = code::f32_builtin::Traj::new(&g32);
        // Each closure times one batch of its own call, so the call is inlined into the loop.
        let mut network = || {
            batch(&mut || {
                m.predict_with(black_box(&g), black_box(t), &mut scratch, &mut out);
                out[0]
            })
        };
        let mut f64_std = || batch(&mut || code::f64_std::traj(black_box(&g), black_box(t)));
        let mut f64_builtin = || batch(&mut || code::f64_builtin::traj(black_box(&g), black_box(t)));
        let mut f32_builtin =
            || batch(&mut || code::f32_builtin::traj(black_box(&g32), black_box(t as f32)));
        let mut eval_f64_std = || batch(&mut || black_box(&s).eval(black_box(t)));
        let mut eval_f64_builtin = || batch(&mut || black_box(&sb).eval(black_box(t)));
        let mut eval_f32_builtin = || batch(&mut || black_box(&s32).eval(black_box(t as f32)));
        let rows = interleave(&mut [
            ("network_forward", &mut network),
            ("rust_f64_std", &mut f64_std),
            ("rust_f64_builtin", &mut f64_builtin),
            ("rust_f32_builtin", &mut f32_builtin),
            ("traj_eval_f64_std", &mut eval_f64_std),
            ("traj_eval_f64_builtin", &mut eval_f64_builtin),
            ("traj_eval_f32_builtin", &mut eval_f32_builtin),
        ]);
        let network_ns = rows[0].1;
        for (name, fastest, median) in rows {
            println!(
                "{}/{name:<22} fastest {fastest:7.2} ns  median {median:7.2} ns  network / this {:5.1}×",
                stringify!($task),
                network_ns / fastest
            );
        }
    }};
}

fn main() {
    // `cargo bench` passes `--bench`; this harness takes no options.
    task!(phi1, 1);
    task!(phi3, 3);
}
