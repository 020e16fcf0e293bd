//! The crates' errors as the Python exceptions of `eqln.errors`: each a subclass of
//! `eqln.Error` and of the built-in exception Python code expects (`ValueError` for bad data
//! or configuration, `OSError` for files), with the crates' message, which names the place.

use pyo3::PyErr;

pyo3::import_exception!(eqln.errors, DataError);
pyo3::import_exception!(eqln.errors, ConfigError);
pyo3::import_exception!(eqln.errors, ModelFileError);
pyo3::import_exception!(eqln.errors, FileError);
pyo3::import_exception!(eqln.errors, TrainingError);
pyo3::import_exception!(eqln.errors, ExportError);

/// The Python exception for an `eqln-core` error.
pub fn core_error(e: eqln_core::Error) -> PyErr {
    use eqln_core::Error as E;
    let text = e.to_string();
    match e {
        E::Io { .. } => FileError::new_err(text),
        E::ModelSyntax { .. } | E::InvalidModel { .. } | E::InvalidShards { .. } => {
            ModelFileError::new_err(text)
        }
        E::InvalidCsv { .. }
        | E::InvalidTable { .. }
        | E::InvalidTask { .. }
        | E::InvalidRange { .. }
        | E::Mismatch { .. } => DataError::new_err(text),
        E::InvalidConfig { .. } | E::Unknown { .. } => ConfigError::new_err(text),
        E::Diverged { .. } => TrainingError::new_err(text),
    }
}

/// The Python exception for a code-generation error.
pub fn codegen_error(e: eqln_codegen::CodegenError) -> PyErr {
    ExportError::new_err(e.to_string())
}

/// The Python exception for an export that could not be written.
pub fn write_error(e: eqln_codegen::files::WriteError) -> PyErr {
    match e {
        eqln_codegen::files::WriteError::Io(e) => core_error(e),
        other => ExportError::new_err(other.to_string()),
    }
}

/// A configuration problem found while converting arguments.
pub fn config(text: String) -> PyErr {
    ConfigError::new_err(text)
}
