//! The search under a time budget (`eqln train --time-budget`): anytime, every network still
//! gets a candidate, the model says how much of the search ran, and a budget that never runs
//! out changes nothing.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;

use eqln_core::data::BuiltinTask;
use eqln_core::model::Model;
use eqln_core::search::{search, Observer, SearchConfig};

fn config() -> SearchConfig {
    SearchConfig::standard()
        .with_json_patch(
            r#"{"space": {"unit_sets": [{"units": ["id", "sin", "mul"], "shapes": [[1, 1], [2, 1]]},
                {"units": ["id", "mul"], "shapes": [[1, 1]]}],
                "l1": [0.00004], "starts": 2}, "epochs": 20, "polish_iterations": [5, 10],
                "term_attempts": 1}"#,
        )
        .unwrap()
}

fn run(stop: Option<&(dyn Fn() -> bool + Sync)>) -> Model {
    let observer = Observer {
        search: &|_| {},
        training: &|_| {},
        checkpoint: None,
        stop,
    };
    search(&BuiltinTask::Phi4.task(), &config(), &[], &observer).unwrap()
}

#[test]
fn a_budget_that_never_runs_out_changes_nothing() {
    let never = || false;
    let a = run(None);
    let b = run(Some(&never));
    assert_eq!(a.to_json(), b.to_json());
    assert!(a.training.get("time_budget").is_none());
}

#[test]
fn out_of_time_from_the_start_every_network_still_gets_one_bracket() {
    let always = || true;
    let model = run(Some(&always));
    let record = &model.training["time_budget"];
    // Φ4 has three outputs, one network each; three families each.
    assert_eq!(record["finished_brackets"], 3, "{record}");
    assert_eq!(record["brackets"], 9, "{record}");
    // A valid model: it goes through the loader's checks and predicts finite values.
    let again = Model::from_json(&model.to_json(), Path::new("budget.json")).unwrap();
    assert!(again.predict(&[0.3], 0.5).iter().all(|v| v.is_finite()));
}
