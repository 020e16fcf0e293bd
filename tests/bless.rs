//! Golden files: how a test compares its output with one, and when it rewrites it instead.
//!
//! `EQLN_BLESS=1` (exactly `1`) rewrites every golden file a test compares with; any other
//! value, or none, compares. A mismatch shows a unified diff of the file against the output.

use std::path::Path;

/// Whether golden files are rewritten in this run (`EQLN_BLESS=1`).
pub fn blessing() -> bool {
    std::env::var_os("EQLN_BLESS").is_some_and(|v| v == "1")
}

/// Compares `actual` with the golden file at `path`, or rewrites the file when blessing.
/// Returns the unified diff (expected → actual) when they differ.
pub fn compare(path: &Path, actual: &str) -> Option<String> {
    if blessing() {
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).unwrap();
        }
        std::fs::write(path, actual).unwrap();
        return None;
    }
    let expected = std::fs::read_to_string(path).unwrap_or_default();
    (expected != actual).then(|| {
        similar::TextDiff::from_lines(expected.as_str(), actual)
            .unified_diff()
            .context_radius(2)
            .header(&format!("{} (golden)", path.display()), "output")
            .to_string()
    })
}
