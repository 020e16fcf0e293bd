//! `eqln-codegen`: printers from eqln models.
//!
//! * [`equations`]: the equations for people — plain text, LaTeX and SymPy — printed from the
//!   expanded canonical form that `eqln-core` computes;
//! * [`schedule`]: the simplified DAG lowered to straight-line code (with time derivatives and
//!   partial evaluation on gamma), the one form every code backend prints;
//! * [`lower`]: a statement as the operations printed code performs, shared by every printer
//!   and the evaluator;
//! * [`options`]: what a backend prints, validated once; [`literal`]: float literals;
//!   [`runtime`]: the helpers and built-in math a plan calls;
//! * [`backend`]: the interface of a code backend; [`rust`] and [`c`]: its two
//!   implementations; [`eval`]: the same code run in-process;
//! * [`range`]: the proof that generated code stays finite in its precision; [`reserved`]:
//!   the rule for the generated function's name;
//! * [`export`]: a model to finished, documented source files;
//! * [`escape`]: model-supplied text made inert for each context of the generated source.

#![deny(missing_docs)]

pub mod backend;
pub mod c;
pub mod equations;
mod error;
pub mod escape;
pub mod eval;
pub mod export;
pub mod files;
pub mod literal;
pub mod lower;
pub mod macro_input;
pub mod options;
pub mod outline;
pub mod range;
pub mod reserved;
pub mod runtime;
pub mod rust;
pub mod schedule;

pub use error::CodegenError;
