//! The committed `--config` files of the searches the `default` one is measured against are
//! those searches' configurations: `docs/configs/generated-space.json` the first rule's (with
//! pairs of groups, `SearchConfig::pairs`), `docs/configs/menu-space.json` the menu's (the
//! `default` before the rule, `SearchConfig::menu`): their spaces and second rounds, read over
//! the `default` search. `EQLN_BLESS=1` rewrites them.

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

/// Checks (or, with `EQLN_BLESS=1`, writes) `docs/configs/{file}` as `config`'s text, and
/// that it patches the `default` search into `config`.
fn check_config_file(file: &str, config: &SearchConfig) {
    let text = config_text(config);
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("../docs/configs/{file}"));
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
    let patched = SearchConfig::standard()
        .with_json_patch(&committed)
        .unwrap();
    assert_eq!(&patched, config, "{file}");
}

#[test]
fn the_committed_config_file_of_the_rule_with_pairs_is_that_search() {
    check_config_file("generated-space.json", &SearchConfig::pairs());
}

#[test]
fn the_committed_config_file_of_the_menu_is_that_search() {
    check_config_file("menu-space.json", &SearchConfig::menu());
}
