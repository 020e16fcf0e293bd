//! Demonstrations: the task type, the paper's built-in tasks, CSV files, training samples, and
//! the reference frames TP-GMM is given.

pub mod builtin;
pub mod csv_file;
pub mod frames;
mod given;
mod rows;
mod samples;
pub mod table;
mod task;

pub use builtin::{BuiltinTask, NetworkPreset};
pub use frames::FramePoint;
pub use given::{task_from_demonstrations, GivenBoxes};
pub use samples::Samples;
pub use task::{rows_of, Demonstration, Split, Task};
