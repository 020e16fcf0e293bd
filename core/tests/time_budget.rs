//! The search under a time budget (`eqln train --time-budget`): anytime, every network still
//! gets a candidate (the closed forms come first), the model says how much of the search ran,
//! checkpoints start with the closed forms, before the brackets, and a budget that never runs out
//! changes nothing.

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
                "term_attempts": 1, "second_round": {"eta": 3, "starts": 1}}"#,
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

/// The families on every network's front.
fn front_families(model: &Model) -> Vec<Vec<String>> {
    let record = model.search_record().unwrap();
    record
        .networks
        .iter()
        .map(|n| n.front.iter().map(|e| e.family.clone()).collect())
        .collect()
}

/// A valid model: it goes through the loader's checks and predicts finite values.
fn assert_valid(model: &Model) {
    let again = Model::from_json(&model.to_json(), Path::new("budget.json")).unwrap();
    assert!(again.predict(&[0.3], 0.5).iter().all(|v| v.is_finite()));
}

#[test]
fn out_of_time_from_the_start_the_closed_forms_answer_and_no_bracket_runs() {
    let always = || true;
    let model = run(Some(&always));
    let record = &model.training["time_budget"];
    // Φ4 has three outputs, one network each; three families each. The closed forms come
    // before the brackets and give every network a candidate.
    assert_eq!(record["finished_brackets"], 0, "{record}");
    assert_eq!(record["brackets"], 9, "{record}");
    for families in front_families(&model) {
        assert!(!families.is_empty());
        assert!(
            families.iter().all(|f| f.contains("polynomial")),
            "{families:?}"
        );
    }
    assert_valid(&model);
}

#[test]
fn without_closed_forms_every_network_still_gets_one_bracket() {
    let always = || true;
    let mut config = config();
    config.polynomial_degree = 0;
    let observer = Observer {
        search: &|_| {},
        training: &|_| {},
        checkpoint: None,
        stop: Some(&always),
    };
    let model = search(&BuiltinTask::Phi4.task(), &config, &[], &observer).unwrap();
    let record = &model.training["time_budget"];
    assert_eq!(record["finished_brackets"], 3, "{record}");
    assert_eq!(record["brackets"], 9, "{record}");
    for families in front_families(&model) {
        assert!(
            families.iter().all(|f| !f.contains("polynomial")),
            "{families:?}"
        );
    }
    assert_valid(&model);
}

#[test]
fn checkpoints_come_with_each_closed_form_then_with_every_bracket() {
    let saved = std::sync::Mutex::new(Vec::new());
    let save = |m: &Model| saved.lock().unwrap().push(m.clone());
    let observer = Observer {
        search: &|_| {},
        training: &|_| {},
        checkpoint: Some(&save),
        stop: None,
    };
    let model = search(&BuiltinTask::Phi4.task(), &config(), &[], &observer).unwrap();
    let saved = saved.into_inner().unwrap();
    // One after each closed-form finalist once every network has one, fewest terms first ...
    let closed: Vec<u64> = saved
        .iter()
        .map_while(|m| m.training.get("finished_closed_forms"))
        .map(|v| v.as_u64().unwrap())
        .collect();
    assert!(closed.len() >= 2, "{closed:?}");
    assert!(closed.windows(2).all(|w| w[0] < w[1]), "{closed:?}");
    // ... then one when they are all in, before the brackets, then one per bracket ...
    let saved = &saved[closed.len()..];
    assert!(saved.len() >= 10, "{}", saved.len());
    let (first, second) = saved.split_at(10);
    for (i, m) in first.iter().enumerate() {
        assert_eq!(m.training["finished_brackets"], i, "{}", m.training);
        assert!(m.training.get("finished_closed_forms").is_none());
        assert!(m.training.get("finished_second_round").is_none());
    }
    // ... then one per bracket of the second round (one family of three per network, but
    // where a network already has a candidate at the round-off floor).
    assert!((1..=3).contains(&second.len()), "{}", second.len());
    for (i, m) in second.iter().enumerate() {
        assert_eq!(m.training["finished_brackets"], 9, "{}", m.training);
        assert_eq!(m.training["finished_second_round"], i + 1, "{}", m.training);
    }
    // Checkpoints do not change the search.
    assert_eq!(model.to_json(), run(None).to_json());
    // The one before the brackets predicts as the closed forms alone do: the budget-stopped
    // model's picks.
    let always = || true;
    let stopped = run(Some(&always));
    for (t, g) in [(0.1, 0.2), (0.7, -0.4)] {
        assert_eq!(saved[0].predict(&[g], t), stopped.predict(&[g], t));
    }
}
