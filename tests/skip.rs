//! Skipping a check whose tool is missing: loudly (straight to the terminal, past the test
//! harness's output capture), and never under `CI=true`, where `.ci/run` installs every tool.

use std::io::Write;

/// Reports that a check is skipped because `what` is missing; panics under `CI=true`.
pub fn skip(what: &str) {
    assert!(
        std::env::var("CI").as_deref() != Ok("true"),
        "CI must provide {what} (.ci/run installs it)"
    );
    let _ = writeln!(std::io::stderr(), "SKIPPED: {what} is missing");
}
