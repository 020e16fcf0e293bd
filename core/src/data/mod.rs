//! Demonstrations: the task type, the paper's built-in tasks, CSV files, and training samples.

pub mod builtin;
pub mod csv_file;
mod samples;
mod task;

pub use builtin::{BuiltinTask, NetworkPreset};
pub use samples::Samples;
pub use task::{Demonstration, Split, Task};
