//! The simplifier and every printer on arbitrary valid models (random networks from the
//! fuzzer's bytes): no panic, and the simplified DAG evaluates as the network.
#![no_main]

use eqln_codegen::equations::{print, Format, Names};
use eqln_codegen::eval::run_function;
use eqln_codegen::options::{MathLib, Precision};
use eqln_codegen::schedule::Plan;
use eqln_core::expr::model_dag;
use eqln_core::expr::poly::expand;
use eqln_core::expr::random::random_model;
use libfuzzer_sys::fuzz_target;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fuzz_target!(|data: &[u8]| {
    let mut seed = [0u8; 32];
    for (i, b) in data.iter().enumerate() {
        seed[i % 32] ^= b.rotate_left((i / 32) as u32);
    }
    let mut rng = ChaCha8Rng::from_seed(seed);
    let model = random_model(&mut rng);
    let dag = model_dag(&model);
    let n = model.params.len();
    let plan = Plan::new(&dag, true).expect("networks have no negative powers");
    for _ in 0..4 {
        let x: Vec<f64> = (0..=n).map(|_| rng.random_range(-2.0..2.0)).collect();
        let want = model.predict(&x[..n], x[n]);
        let got = dag.root_values(&x);
        let code = run_function(
            &plan.direct[0],
            Precision::F64,
            MathLib::Std,
            &x[..n],
            x[n],
            &[],
        );
        let state = run_function(&plan.init, Precision::F64, MathLib::Std, &x[..n], x[n], &[]);
        let staged = run_function(
            &plan.staged[0],
            Precision::F64,
            MathLib::Std,
            &x[..n],
            x[n],
            &state,
        );
        for o in 0..want.len() {
            let scale = want[o].abs().max(1.0);
            assert!(
                (want[o] - got[o]).abs() <= 1e-9 * scale,
                "DAG {} vs network {}",
                got[o],
                want[o]
            );
            assert!(
                (want[o] - code[o]).abs() <= 1e-9 * scale,
                "code {} vs network {}",
                code[o],
                want[o]
            );
            assert!(
                (code[o] - staged[o]).abs() <= 1e-9 * scale,
                "eval {} vs traj {}",
                staged[o],
                code[o]
            );
        }
    }
    let mut inputs = model.params.clone();
    inputs.push(model.time.clone());
    let names = Names {
        inputs,
        outputs: model.outputs.clone(),
    };
    if let Ok(e) = expand(&dag) {
        for format in [Format::Text, Format::Latex, Format::Sympy] {
            let _ = print(&e.rounded(4), &names, format);
        }
    }
    let region = model.input_region();
    for digits in [None, Some(3)] {
        let shown = eqln_codegen::equations::shown(&dag, &region, digits, true);
        for format in [Format::Text, Format::Latex, Format::Sympy] {
            let _ = eqln_codegen::equations::print_readable(&shown.form, &names, format);
        }
        let _ = eqln_codegen::equations::proven_deviation(&shown.form, &region);
    }
});
