//! What `traj!` expands to, at run time: equal to the network loaded from the same file (the
//! export tests' tolerances), and the same items `eqln-export --lang rust` prints.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;

use eqln_codegen::export::{export, rust_tokens, ExportOptions, Lang};
use eqln_codegen::options::{MathLib, Precision};
use eqln_core::model::Model;

mod phi1 {
    eqln_macros::traj!("../generated/models/phi1.json", derivatives);
}

mod phi3_f32 {
    eqln_macros::traj!(
        "../generated/models/phi3.json",
        name = phi3,
        precision = f32,
        math = builtin,
    );
}

mod phi2_clamped {
    eqln_macros::traj!(
        "../generated/models/phi2.json",
        math = builtin,
        clamp,
        derivatives
    );
}

fn model(task: &str) -> Model {
    Model::load(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../generated/models/{task}.json")),
    )
    .unwrap()
}

/// A grid over the feature box and time range, widened by a quarter on each side.
fn points(m: &Model) -> Vec<Vec<f64>> {
    let mut region: Vec<[f64; 2]> = m.domain.feature_box.clone();
    region.push(m.domain.time);
    let region: Vec<[f64; 2]> = region
        .iter()
        .map(|&[lo, hi]| [lo - 0.25 * (hi - lo), hi + 0.25 * (hi - lo)])
        .collect();
    eqln_core::domain::grid_points(&region, 10)
}

fn assert_close(want: &[f64], got: &[f64], tol: f64, at: &[f64]) {
    for (a, b) in want.iter().zip(got) {
        assert!(
            (a - b).abs() <= tol * a.abs().max(1.0),
            "at {at:?}: network {a}, macro {b}"
        );
    }
}

#[test]
fn macro_expanded_f64_code_equals_the_network() {
    let m = model("phi1");
    for x in points(&m) {
        let y = phi1::traj(&[x[0]], x[1]);
        assert_close(&m.predict(&x[..1], x[1]), &y, 1e-12, &x);
        assert_eq!(phi1::Traj::new(&[x[0]]).eval(x[1]), y);
    }
    // Derivatives are there and agree with a central difference.
    let (g, t, h) = ([0.24], 0.4, 1e-6);
    let d = (phi1::traj(&g, t + h)[2] - phi1::traj(&g, t - h)[2]) / (2.0 * h);
    assert!((d - phi1::traj_dt(&g, t)[2]).abs() < 1e-6);
}

#[test]
fn macro_expanded_f32_builtin_code_equals_the_network() {
    let m = model("phi3");
    for x in points(&m) {
        let g = [x[0] as f32, x[1] as f32, x[2] as f32];
        let y = phi3_f32::phi3(&g, x[3] as f32);
        let got: Vec<f64> = y.iter().map(|&v| f64::from(v)).collect();
        assert_close(&m.predict(&x[..3], x[3]), &got, 1e-5, &x);
    }
    assert_eq!(phi3_f32::Phi3::PARAMS, ["g1", "g2", "g3"]);
}

#[test]
fn macro_clamp_saturates_to_the_workspace() {
    let m = model("phi2");
    let ws = m.workspace.clone().unwrap();
    for x in points(&m) {
        let y = phi2_clamped::traj(&[x[0], x[1]], x[2]);
        let raw = m.predict(&x[..2], x[2]);
        for (i, (&v, &r)) in y.iter().zip(&raw).enumerate() {
            let want = r.clamp(ws.min[i], ws.max[i]);
            assert!(
                (v - want).abs() <= 1e-12 * want.abs().max(1.0),
                "{v} vs {want}"
            );
        }
    }
    assert!(phi2_clamped::traj_dt(&[f64::NAN, f64::NAN], 0.5)
        .iter()
        .all(|v| *v == 0.0));
    let y = phi2_clamped::traj(&[f64::NAN, f64::NAN], 0.5);
    for (i, v) in y.iter().enumerate() {
        assert_eq!(
            *v,
            0.5 * (ws.min[i] + ws.max[i]),
            "NaN saturates to the middle"
        );
    }
}

/// One code path: the macro's tokens are the items of the exported file.
#[test]
fn macro_tokens_are_the_exported_rust() {
    let m = model("phi1");
    let mut o = ExportOptions::new(Lang::Rust);
    o.precision = Precision::F32;
    o.math = MathLib::Builtin;
    o.derivatives = true;
    let from_tokens: syn::File = syn::parse2(rust_tokens(&m, &o).unwrap()).unwrap();
    let from_text: syn::File = syn::parse_file(&export(&m, &o).unwrap().main).unwrap();
    // Printed back, so that `///` and `#[doc = r"…"]` compare equal.
    let (a, b) = (
        prettyplease::unparse(&from_tokens),
        prettyplease::unparse(&from_text),
    );
    let at = a
        .bytes()
        .zip(b.bytes())
        .position(|(x, y)| x != y)
        .unwrap_or(a.len().min(b.len()));
    assert!(
        a == b,
        "macro tokens and exported text differ at byte {at}: …{}… vs …{}…",
        &a[at.saturating_sub(80)..(at + 80).min(a.len())],
        &b[at.saturating_sub(80)..(at + 80).min(b.len())]
    );
}
