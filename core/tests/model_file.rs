//! The model file: lossless round trip, atomic writes, and one clear error per kind of bad file.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;

use eqln_core::data::BuiltinTask;
use eqln_core::model::Model;
use eqln_core::network::{Architecture, Network};
use eqln_core::train::{train, TrainConfig};
use eqln_core::units::UnitCounts;
use eqln_core::Error;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn small_model() -> Model {
    static MODEL: std::sync::OnceLock<Model> = std::sync::OnceLock::new();
    MODEL
        .get_or_init(|| {
            let mut config = TrainConfig::tuned_for_task(BuiltinTask::Phi1);
            config.schedule.epochs = 8;
            config.restarts = 2;
            train(&BuiltinTask::Phi1.task(), &config, &[], &|_| {})
                .unwrap()
                .model
        })
        .clone()
}

/// A finite f64 drawn from (almost) every exponent, including subnormals.
fn wild_f64(rng: &mut ChaCha8Rng) -> f64 {
    loop {
        let v = f64::from_bits(rng.random::<u64>());
        if v.is_finite() {
            return v;
        }
    }
}

#[test]
fn round_trip_is_bit_exact() {
    let mut model = small_model();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let arch = Architecture {
        inputs: 2,
        hidden: vec![
            UnitCounts {
                id: 1,
                mul: 2,
                sech: 1,
                tanh: 1,
                ..UnitCounts::default()
            },
            UnitCounts::uniform(1),
        ],
        outputs: 3,
    };
    let mut net = Network::zeros(arch);
    for p in net.params_mut() {
        *p = wild_f64(&mut rng);
    }
    net.params_mut()[0] = -0.0;
    net.params_mut()[1] = f64::MIN_POSITIVE / 3.0;
    model.networks[0].network = net;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("m.json");
    model.save(&path).unwrap();
    let back = Model::load(&path).unwrap();
    let a: Vec<u64> = model.networks[0]
        .network
        .params()
        .iter()
        .map(|p| p.to_bits())
        .collect();
    let b: Vec<u64> = back.networks[0]
        .network
        .params()
        .iter()
        .map(|p| p.to_bits())
        .collect();
    assert_eq!(a, b);
    assert_eq!(back, model);
    // Saving again gives the same bytes.
    assert_eq!(back.to_json(), model.to_json());
    // Nothing but the model is left in the folder (the temporary file was renamed).
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

#[test]
fn trained_model_predicts_the_same_after_reload() {
    let model = small_model();
    let back = Model::from_json(&model.to_json(), Path::new("mem.json")).unwrap();
    for &(g, t) in &[(0.1, 0.0), (0.3, 0.5), (0.4, 1.0)] {
        assert_eq!(model.predict(&[g], t), back.predict(&[g], t));
    }
}

fn edit(f: impl FnOnce(&mut serde_json::Value)) -> String {
    let mut v: serde_json::Value = serde_json::from_str(&small_model().to_json()).unwrap();
    f(&mut v);
    serde_json::to_string_pretty(&v).unwrap()
}

#[test]
fn malformed_models_each_get_their_own_error() {
    let good = small_model().to_json();
    let cut = good.len() / 2;
    let cases: Vec<(&str, String, &str, &str)> = vec![
        ("truncated", good[..cut].to_string(), "syntax", "EOF"),
        ("not json", "hello".into(), "syntax", "expected"),
        (
            "NaN literal",
            good.replacen("\"bias\": [", "\"bias\": [NaN, ", 1),
            "syntax",
            "",
        ),
        (
            "overflowing number",
            good.replacen("\"bias\": [", "\"bias\": [1e999, ", 1),
            "syntax",
            "out of range",
        ),
        (
            "wrong version",
            edit(|v| v["version"] = 2.into()),
            "version",
            "version 2 is not supported",
        ),
        (
            "wrong format",
            edit(|v| v["format"] = "onnx".into()),
            "format",
            "expected \"eqln-model\"",
        ),
        (
            "unknown unit",
            edit(|v| v["networks"][0]["hidden"][0]["units"]["relu"] = 1.into()),
            "syntax",
            "at networks[0].hidden[0].units.relu: unknown field `relu`, expected one of `id`",
        ),
        (
            "unit counts do not match rows",
            edit(|v| v["networks"][0]["hidden"][1]["units"]["mul"] = 2.into()),
            "networks[0].hidden[1].weights",
            "7 rows, expected 9",
        ),
        (
            "short weight row",
            edit(|v| {
                v["networks"][0]["hidden"][0]["weights"][3]
                    .as_array_mut()
                    .unwrap()
                    .pop();
            }),
            "networks[0].hidden[0].weights[3]",
            "1 columns, expected 2",
        ),
        (
            "bias length",
            edit(|v| {
                v["networks"][0]["output"]["bias"]
                    .as_array_mut()
                    .unwrap()
                    .push(0.0.into());
            }),
            "networks[0].output.bias",
            "4 entries, expected 3",
        ),
        (
            "output produced twice",
            edit(|v| v["networks"][0]["outputs"][1] = 0.into()),
            "networks[0].outputs[1]",
            "already produced",
        ),
        (
            "training box outside feature box",
            edit(|v| v["domain"]["training_box"][0][1] = 0.5.into()),
            "domain.training_box[0]",
            "not inside the feature box",
        ),
        (
            "feature box per parameter",
            edit(|v| v["domain"]["feature_box"] = serde_json::json!([])),
            "domain.feature_box",
            "0 intervals for 1 parameters",
        ),
        (
            "workspace dimension",
            edit(|v| v["workspace"]["min"] = serde_json::json!([0.0])),
            "workspace.min",
            "1 bounds for 3 outputs",
        ),
        (
            "string as weight",
            edit(|v| v["networks"][0]["output"]["weights"][0][0] = "x".into()),
            "syntax",
            "networks[0].output.weights[0][0]",
        ),
        (
            "empty layer",
            edit(|v| {
                v["networks"][0]["hidden"][0]["units"] = serde_json::json!({});
                v["networks"][0]["hidden"][0]["weights"] = serde_json::json!([]);
                v["networks"][0]["hidden"][0]["bias"] = serde_json::json!([]);
            }),
            "networks[0].hidden[0].units",
            "no units",
        ),
        (
            "output name closes a C comment",
            edit(|v| v["outputs"][0] = "x */ evil(); /*".into()),
            "outputs[0]",
            "has ` ` (U+0020) at character 2",
        ),
        (
            "time name with a line break",
            edit(|v| v["time"] = "s\n#define".into()),
            "time",
            "(U+000A) at character 2",
        ),
        (
            "parameter name with a bidirectional override",
            edit(|v| v["params"][0] = "g\u{202e}1".into()),
            "params[0]",
            "U+202E",
        ),
        (
            "output named like an input",
            edit(|v| v["outputs"][0] = v["time"].clone()),
            "outputs[0]",
            "also the name of an input",
        ),
        (
            "trailing garbage",
            format!("{good} {{}}"),
            "syntax",
            "trailing",
        ),
    ];
    for (name, text, place, reason) in cases {
        let err = match Model::from_json(&text, Path::new("bad.json")) {
            Ok(_) => panic!("{name}: accepted"),
            Err(e) => e,
        };
        let msg = err.to_string();
        assert!(
            msg.starts_with("bad.json:"),
            "{name}: error does not name the file: {msg}"
        );
        match &err {
            Error::ModelSyntax { line, column, .. } => {
                assert_eq!(place, "syntax", "{name}: unexpected syntax error {msg}");
                assert!(*line >= 1 && *column >= 1, "{name}: {msg}");
            }
            Error::InvalidModel { place: p, .. } => assert_eq!(p, place, "{name}: {msg}"),
            other => panic!("{name}: unexpected error {other:?}"),
        }
        assert!(
            msg.contains(reason),
            "{name}: `{msg}` does not say `{reason}`"
        );
    }
}

#[test]
fn missing_file_names_the_path() {
    let err = Model::load(Path::new("/nonexistent/model.json")).unwrap_err();
    assert!(err.to_string().contains("/nonexistent/model.json"), "{err}");
}

#[test]
fn failed_save_leaves_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("missing-dir").join("m.json");
    assert!(small_model().save(&target).is_err());
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

/// Absurd model files are refused with the place and the limit, before any large allocation.
#[test]
fn size_limits_refuse_absurd_model_files() {
    let toy = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/toy-model.json");
    let text = std::fs::read_to_string(&toy).unwrap();
    let mut json: serde_json::Value = serde_json::from_str(&text).unwrap();
    json["networks"][0]["hidden"][0]["units"]["id"] = serde_json::json!(5000);
    let err = Model::from_json(&json.to_string(), std::path::Path::new("wide.json"))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("wide.json")
            && err.contains("hidden[0].units")
            && err.contains("limit of 4096"),
        "{err}"
    );

    let mut json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let layer = json["networks"][0]["hidden"][0].clone();
    json["networks"][0]["hidden"] = serde_json::Value::Array(vec![layer; 65]);
    let err = Model::from_json(&json.to_string(), std::path::Path::new("deep.json"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("65 layers exceed the limit of 64"), "{err}");

    // A file over 64 MiB is refused from its size alone (a sparse file: nothing is written).
    let dir = tempfile::tempdir().unwrap();
    let big = dir.path().join("big.json");
    std::fs::File::create(&big)
        .unwrap()
        .set_len(eqln_core::model::MAX_FILE_BYTES + 1)
        .unwrap();
    let err = Model::load(&big).unwrap_err().to_string();
    assert!(
        err.contains("big.json") && err.contains("over the limit"),
        "{err}"
    );
}

/// A searched model of Φ4 (three networks, each with its front), from a small search.
fn searched_model() -> Model {
    use eqln_core::search::{search, Observer, SearchConfig, SearchSpace, UnitSet};
    let mut config = SearchConfig::standard();
    config.space = SearchSpace {
        unit_sets: vec![
            UnitSet::new(&["id", "cos", "mul"], &[[1, 1], [2, 1]]),
            UnitSet::new(&["id", "sin", "mul"], &[[1, 1], [2, 1]]),
        ],
        l1: vec![0.0, 4e-4],
        starts: 1,
    };
    config.schedule.epochs = 30;
    config.polish_iterations = vec![5, 10];
    config.term_attempts = 2;
    let observer = Observer {
        search: &|_| {},
        training: &|_| {},
        checkpoint: None,
        stop: None,
    };
    search(&BuiltinTask::Phi4.task(), &config, &[], &observer).unwrap()
}

#[test]
fn the_pareto_front_round_trips_through_the_model_file() {
    use eqln_core::model::Pick;
    let model = searched_model();
    let record = model.search_record().expect("a searched model has a front");
    assert_eq!(record.networks.len(), 3);
    assert_eq!(record.selection, "edge");
    let [lo, hi] = BuiltinTask::Phi4.task().domain.training_box[0];
    assert_eq!(record.edge, vec![vec![lo], vec![hi]]);
    let text = model.to_json();
    let back = Model::from_json(&text, Path::new("m.json")).unwrap();
    assert_eq!(back, model);
    assert_eq!(back.search_record(), Some(record.clone()));
    assert_eq!(back.to_json(), text);
    // Every front candidate can stand in for the picked one, and round-trips too.
    for (g, f) in record.networks.iter().enumerate() {
        for k in 0..f.front.len() {
            let name = model.outputs[f.outputs[0]].clone();
            let picked = model.with_pick(&Pick::Named(vec![(name, k)])).unwrap();
            assert_eq!(picked.search_record().unwrap().networks[g].picked, k);
            assert_eq!(
                picked.networks[g].network.nonzero_count(),
                f.front[k].complexity
            );
            let again = Model::from_json(&picked.to_json(), Path::new("p.json")).unwrap();
            assert_eq!(again, picked);
        }
    }
    let longest = record.networks.iter().map(|f| f.front.len()).max().unwrap();
    let err = model
        .with_pick(&Pick::All(longest))
        .unwrap_err()
        .to_string();
    assert!(err.contains("candidates"), "{err}");
    assert!(Pick::parse("x=1,z=0").is_ok() && Pick::parse("2").is_ok());
    assert!(Pick::parse("x=").is_err() && Pick::parse("").is_err());
}

#[test]
fn a_damaged_front_is_refused_with_its_place() {
    let model = searched_model();
    let mut v: serde_json::Value = serde_json::from_str(&model.to_json()).unwrap();
    v["training"]["search"]["networks"][1]["front"][0]["network"]["output"]["weights"][0]
        .as_array_mut()
        .unwrap()
        .pop();
    let err = Model::from_json(&v.to_string(), Path::new("bad.json"))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("training.search.networks[1].front[0].network.output.weights[0]"),
        "{err}"
    );
    let mut v: serde_json::Value = serde_json::from_str(&model.to_json()).unwrap();
    v["training"]["search"]["networks"][0]["picked"] = 99.into();
    let err = Model::from_json(&v.to_string(), Path::new("bad.json"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("training.search.networks[0].picked"), "{err}");
    let mut v: serde_json::Value = serde_json::from_str(&model.to_json()).unwrap();
    v["training"]["search"]["networks"][0]["front"][0]["score"] = "x".into();
    let err = Model::from_json(&v.to_string(), Path::new("bad.json"))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("training.search") && err.contains("score"),
        "{err}"
    );
}
