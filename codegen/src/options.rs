//! What a code backend is asked to print, checked once: [`CodeOptions`] becomes
//! [`ValidOptions`] only if the function name is a valid identifier in Rust and C and `clamp`
//! has workspace bounds to clamp to. Backends take [`ValidOptions`] and check nothing again.

use std::ops::Deref;

use crate::error::CodegenError;

/// Floating-point precision of generated code.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Precision {
    /// `f64` / `double`.
    F64,
    /// `f32` / `float`.
    F32,
}

/// Where generated code takes sin, cos, exp and sqrt from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MathLib {
    /// The platform's: Rust `std` methods, C `<math.h>`.
    Std,
    /// Self-contained functions emitted into the generated file (no dependency at all).
    Builtin,
}

/// Axis-aligned bounds and names written into the generated code.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Domains {
    /// Task parameter names.
    pub params: Vec<String>,
    /// Output names.
    pub outputs: Vec<String>,
    /// `[lo, hi]` per task parameter where the training demonstrations lie.
    pub training_box: Vec<[f64; 2]>,
    /// `[lo, hi]` per task parameter: the whole feature space.
    pub feature_box: Vec<[f64; 2]>,
    /// `[lo, hi]` of time.
    pub time: [f64; 2],
    /// `[lo, hi]` per output, if the model has workspace bounds.
    pub workspace: Option<Vec<[f64; 2]>>,
}

/// Options shared by the code backends.
#[derive(Clone, Debug, PartialEq)]
pub struct CodeOptions {
    /// Function name (`traj`); the struct is its UpperCamelCase (`Traj`), derivatives append
    /// `_dt` and `_dt2`.
    pub name: String,
    /// Precision of all arithmetic.
    pub precision: Precision,
    /// Where sin, cos and exp come from.
    pub math: MathLib,
    /// Saturate outputs to the workspace bounds (NaN → the middle of the bounds), and replace
    /// non-finite derivatives by 0.
    pub clamp: bool,
    /// Comment lines placed above the main function.
    pub doc: Vec<String>,
    /// Names and bounds.
    pub domains: Domains,
}

impl CodeOptions {
    /// The options, checked: the name is a lower-case identifier valid in Rust and C, and
    /// `clamp` has workspace bounds.
    pub fn validate(self) -> Result<ValidOptions, CodegenError> {
        crate::reserved::check_function_name(&self.name)?;
        if self.clamp && self.domains.workspace.is_none() {
            return Err(CodegenError::NoWorkspace);
        }
        Ok(ValidOptions(self))
    }
}

/// [`CodeOptions`] that passed [`CodeOptions::validate`]; the only form a backend accepts.
#[derive(Clone, Debug, PartialEq)]
pub struct ValidOptions(CodeOptions);

impl ValidOptions {
    /// The same options with other comment lines (which no check looks at).
    pub fn with_doc(mut self, doc: Vec<String>) -> ValidOptions {
        self.0.doc = doc;
        self
    }
}

impl Deref for ValidOptions {
    type Target = CodeOptions;

    fn deref(&self) -> &CodeOptions {
        &self.0
    }
}

pub use crate::reserved::struct_name;

#[cfg(test)]
mod tests {
    use super::*;

    fn options(name: &str, clamp: bool, workspace: Option<Vec<[f64; 2]>>) -> CodeOptions {
        CodeOptions {
            name: name.into(),
            precision: Precision::F64,
            math: MathLib::Std,
            clamp,
            doc: Vec::new(),
            domains: Domains {
                workspace,
                ..Domains::default()
            },
        }
    }

    #[test]
    fn valid_names_pass_and_keep_the_options() {
        for name in ["traj", "phi1_traj", "a2b"] {
            let valid = options(name, false, None).validate().unwrap();
            assert_eq!(valid.name, name);
            assert_eq!(*valid, options(name, false, None));
        }
    }

    #[test]
    fn names_that_are_not_lower_case_identifiers_are_refused() {
        for name in [
            "", "Traj", "2x", "a-b", "a b", "é", "fn", "self", "_", "__", "x;y", "_x", "_1",
        ] {
            let e = options(name, false, None).validate().unwrap_err();
            assert!(
                matches!(e, CodegenError::BadName(ref n, _) if *n == eqln_core::names::shown(name)),
                "{name:?}: {e}"
            );
        }
    }

    #[test]
    fn clamp_needs_workspace_bounds() {
        let e = options("traj", true, None).validate().unwrap_err();
        assert!(matches!(e, CodegenError::NoWorkspace), "{e}");
        assert!(options("traj", true, Some(vec![[0.0, 1.0]]))
            .validate()
            .is_ok());
        assert!(options("traj", false, None).validate().is_ok());
    }
}
