//! The error type of `eqln-core`: every variant names the file or field, the place and the reason.

use std::path::PathBuf;

/// Result alias for `eqln-core`.
pub type Result<T> = std::result::Result<T, Error>;

/// Everything that can go wrong in `eqln-core`.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read, created, written or renamed into place.
    #[error("{}: {action}: {cause}", path.display())]
    Io {
        /// The file concerned.
        path: PathBuf,
        /// What was being done (`reading`, `writing`, ...).
        action: &'static str,
        /// The operating system's reason. Part of the message, and deliberately not the
        /// error's `source()`, so that a printed chain names it once.
        cause: std::io::Error,
    },
    /// A model file is not well-formed JSON, or a value has the wrong JSON type.
    #[error("{}:{line}:{column}: {reason}", path.display())]
    ModelSyntax {
        /// The model file.
        path: PathBuf,
        /// 1-based line of the problem.
        line: usize,
        /// 1-based column of the problem.
        column: usize,
        /// What is wrong, including the JSON path where known.
        reason: String,
    },
    /// A model file is well-formed JSON but not a valid eqln model.
    #[error("{}: at {place}: {reason}", path.display())]
    InvalidModel {
        /// The model file.
        path: PathBuf,
        /// JSON path of the offending value, e.g. `networks[0].hidden[1].weights[3]`.
        place: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A CSV file of demonstrations is malformed or inconsistent.
    #[error("{}:{}: {reason}", path.display(), place_of(*line, column.as_deref()))]
    InvalidCsv {
        /// The CSV file.
        path: PathBuf,
        /// 1-based line of the problem, when it is on one line.
        line: Option<u64>,
        /// Column name of the problem, when it is in one column.
        column: Option<String>,
        /// What is wrong.
        reason: String,
    },
    /// A table of demonstrations handed over in memory (the Python package's DataFrame or
    /// arrays) is malformed or inconsistent.
    #[error("{origin}: {}: {reason}", row_place(*row, column.as_deref()))]
    InvalidTable {
        /// What the table is (`demos`, a DataFrame's name).
        origin: String,
        /// 0-based row of the problem, when it is in one row.
        row: Option<u64>,
        /// Column name of the problem, when it is in one column.
        column: Option<String>,
        /// What is wrong.
        reason: String,
    },
    /// A training configuration value is out of range or inconsistent with the data.
    #[error("invalid training configuration: {field}: {reason}")]
    InvalidConfig {
        /// The configuration field.
        field: &'static str,
        /// Why it is refused.
        reason: String,
    },
    /// Demonstrations cannot be used as given (no training set, inconsistent dimensions, ...).
    #[error("invalid task `{}`: {reason}", crate::names::shown(task))]
    InvalidTask {
        /// Task name.
        task: String,
        /// Why it is refused.
        reason: String,
    },
    /// A model and a data set do not fit together (different parameters or outputs).
    #[error("model and data do not match: {reason}")]
    Mismatch {
        /// What differs.
        reason: String,
    },
    /// Every training restart produced a non-finite loss.
    #[error("training diverged at epoch {epoch} (restart {restart}): loss became {loss}")]
    Diverged {
        /// 0-based epoch in which the loss stopped being finite.
        epoch: usize,
        /// Restart index whose divergence is reported.
        restart: usize,
        /// The non-finite loss value.
        loss: f64,
    },
    /// Shards of a search do not fit together (another search, missing or repeated shards).
    #[error("search shards do not fit together: {reason}")]
    InvalidShards {
        /// What is wrong.
        reason: String,
    },
    /// A `name=lo:hi,...` list is malformed.
    #[error("{flag} `{}`: {reason}", crate::names::shown(item))]
    InvalidRange {
        /// The option (`--box`, `--workspace`, ...).
        flag: String,
        /// The offending entry.
        item: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A name given on the command line or in a file is not known.
    #[error("unknown {what} `{}`; known: {known}", crate::names::shown(name))]
    Unknown {
        /// What kind of thing (task, preset, ...).
        what: &'static str,
        /// The name given.
        name: String,
        /// The names that exist.
        known: String,
    },
}

fn row_place(row: Option<u64>, column: Option<&str>) -> String {
    match (row, column) {
        (Some(r), Some(c)) => format!("row {r}, column `{}`", crate::names::shown(c)),
        (Some(r), None) => format!("row {r}"),
        (None, Some(c)) => format!("column `{}`", crate::names::shown(c)),
        (None, None) => "columns".to_string(),
    }
}

fn place_of(line: Option<u64>, column: Option<&str>) -> String {
    match (line, column) {
        (Some(l), Some(c)) => format!("line {l}, column `{}`", crate::names::shown(c)),
        (Some(l), None) => format!("line {l}"),
        (None, Some(c)) => format!("column `{}`", crate::names::shown(c)),
        (None, None) => "header".to_string(),
    }
}
