//! The committed law zoo runs (`docs/zoo/{dev,test}-{clean,noisy}-full`) are the `default`
//! search's: every model file there records `SearchConfig::standard()` as its configuration
//! (results.md reports them as the default's).

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::PathBuf;

use eqln_core::search::SearchConfig;

#[test]
fn the_committed_zoo_runs_are_the_default_search() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../docs/zoo");
    let standard = SearchConfig::standard();
    let mut checked = 0;
    for run in [
        "dev-clean-full",
        "dev-noisy-full",
        "test-clean-full",
        "test-noisy-full",
    ] {
        for entry in std::fs::read_dir(root.join(run)).unwrap() {
            let path = entry.unwrap().path();
            if !path.to_string_lossy().ends_with(".model.json") {
                continue;
            }
            let file: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
            let config: SearchConfig =
                serde_json::from_value(file["training"]["config"].clone()).unwrap();
            assert_eq!(config, standard, "{}", path.display());
            checked += 1;
        }
    }
    assert_eq!(checked, 21 + 21 + 25 + 25);
}
