//! `docs/configs/generated-space.json`, the `--config` file of the search over the space a
//! rule generates, is that search's configuration: the rule's space and the allocator's
//! second round, as `SearchConfig::generated` builds them. `EQLN_BLESS=1` rewrites it.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::PathBuf;

use eqln_core::search::SearchConfig;

/// One line of JSON.
fn line<T: serde::Serialize>(value: &T) -> String {
    serde_json::to_string(value).unwrap()
}

/// The `--config` text of `config`'s space and second round, one unit set per line.
fn config_text(config: &SearchConfig) -> String {
    let sets: Vec<String> = config
        .space
        .unit_sets
        .iter()
        .map(|u| format!("      {}", line(u)))
        .collect();
    format!(
        "{{\n  \"second_round\": {},\n  \"space\": {{\n    \"l1\": {},\n    \"starts\": {},\n    \"unit_sets\": [\n{}\n    ]\n  }}\n}}\n",
        line(&config.second_round),
        line(&config.space.l1),
        config.space.starts,
        sets.join(",\n")
    )
}

#[test]
fn the_committed_config_file_is_the_generated_search() {
    let generated = SearchConfig::generated();
    let text = config_text(&generated);
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../docs/configs/generated-space.json");
    if std::env::var_os("EQLN_BLESS").is_some() {
        std::fs::write(&path, &text).unwrap();
    }
    let committed = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (EQLN_BLESS=1 writes it)", path.display()));
    assert_eq!(
        committed,
        text,
        "{} is stale (EQLN_BLESS=1 rewrites it)",
        path.display()
    );
    // Read back over the standard search, it gives the generated one.
    let patched = SearchConfig::standard()
        .with_json_patch(&committed)
        .unwrap();
    assert_eq!(patched, generated);
}
