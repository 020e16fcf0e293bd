//! The model-file loader on arbitrary text: an error or a valid model, never a panic; a model
//! that loads also simplifies, evaluates and generates code without panicking.
#![no_main]

use std::path::Path;

use eqln_codegen::options::{CodeOptions, Domains};
use eqln_codegen::schedule::Plan;
use eqln_core::expr::model_dag;
use eqln_core::model::Model;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(model) = Model::from_json(text, Path::new("fuzz.json")) else {
        return;
    };
    let gamma: Vec<f64> = model
        .domain
        .training_box
        .iter()
        .map(|[lo, _]| *lo)
        .collect();
    let _ = model.predict(&gamma, model.domain.time[0]);
    let dag = model_dag(&model);
    if let Ok(plan) = Plan::new(&dag, true) {
        let opts = CodeOptions {
            name: "traj".into(),
            precision: eqln_codegen::options::Precision::F64,
            math: eqln_codegen::options::MathLib::Builtin,
            clamp: false,
            doc: Vec::new(),
            domains: Domains {
                params: model.params.clone(),
                outputs: model.outputs.clone(),
                training_box: model.domain.training_box.clone(),
                feature_box: model.domain.feature_box.clone(),
                time: model.domain.time,
                workspace: None,
            },
        }
        .validate()
        .expect("the function name is fixed and valid");
        let _ = eqln_codegen::rust::source(&plan, &opts);
        let _ = eqln_codegen::c::generate(&plan, &opts, false, "traj.h");
    }
});
