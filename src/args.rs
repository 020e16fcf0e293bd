//! What the user typed: clap's view of the command line. Turning these into a validated plan is
//! the job of `source` and the commands.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};
use eqln_codegen::equations::Format;
use eqln_core::data::BuiltinTask;
use eqln_core::train::Preset;

/// Learn robot skills as equations (TP-EQLN) from a few demonstrations.
#[derive(Parser, Debug)]
#[command(name = "eqln", version, about, propagate_version = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Train a model on a built-in task or a CSV of demonstrations.
    Train(Box<TrainArgs>),
    /// Measure a model's MSE per demonstration on a task or CSV.
    Eval(EvalArgs),
    /// Train the toy task with the default preset and show how well it extrapolates.
    Demo(DemoArgs),
    /// Write a built-in task's demonstrations to CSV.
    Dataset(DatasetArgs),
    /// Compare TP-EQLN with its rivals on the built-in tasks: EQLN without γ, the activation
    /// ablation, TP-GMM, CNMP, an MLP, a Gaussian process and GMR.
    Reproduce(ReproduceArgs),
    /// Print a model's equations (text, LaTeX or SymPy), with rounding cost and bounds.
    Show(ShowArgs),
    /// Merge the shards of a sharded search (`eqln train --shard K/N --out DIR`) into a model.
    Select(SelectArgs),
    /// Export a model as one dependency-free Rust or C function (same as `eqln-export`).
    Export(crate::export::ExportArgs),
}

#[derive(Args, Debug)]
pub struct ShowArgs {
    /// The model file.
    pub model: PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value = "text")]
    pub format: FormatArg,
    /// Round every constant to this many significant digits (1 to 17) and report what it
    /// costs, or `auto`: the fewest digits per constant that keep every output within
    /// --tolerance of the network, with the bound proven over the box.
    #[arg(long, value_parser = parse_digits, value_name = "N|auto")]
    pub digits: Option<Digits>,
    /// For `--digits auto`: the largest deviation from the network allowed, as a fraction of
    /// each output's range over the box.
    #[arg(long, default_value_t = 1e-3, value_name = "FRACTION")]
    pub tolerance: f64,
    /// Print every number as computed, without recognising constants (π/2, 0.15).
    #[arg(long)]
    pub no_snap: bool,
    /// Print the fully expanded form (the paper's eq. 8: a polynomial in the inputs and
    /// function atoms) instead of the factored one.
    #[arg(long)]
    pub expanded: bool,
    /// Print a guaranteed enclosure of every output over the box.
    #[arg(long)]
    pub bounds: bool,
    /// Box for --bounds and the rounding check, e.g. `g1=0.1:0.2,s=0:1` (default: the model's
    /// feature box and time range; inputs not named keep their default).
    #[arg(long = "box")]
    pub region: Option<String>,
    /// Print the Pareto front of every network (complexity against validation error) with
    /// each candidate's equation, instead of the picked equations.
    #[arg(long)]
    pub pareto: bool,
    /// Use other front candidates: `K` (the K-th simplest of every network) or `OUTPUT=K,...`.
    #[arg(long, value_name = "K|OUTPUT=K,...")]
    pub pick: Option<String>,
}

/// `--digits`: a fixed number of significant digits, or the fewest that are proven enough.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Digits {
    /// This many significant digits for every constant.
    Fixed(usize),
    /// The fewest per constant within the tolerance.
    Auto,
}

fn parse_digits(s: &str) -> Result<Digits, String> {
    if s == "auto" {
        return Ok(Digits::Auto);
    }
    match s.parse::<usize>() {
        Ok(d) if (1..=17).contains(&d) => Ok(Digits::Fixed(d)),
        _ => Err(format!(
            "{s:?} is neither a number of digits from 1 to 17 nor `auto`"
        )),
    }
}

#[derive(Args, Debug)]
pub struct SelectArgs {
    /// Folder holding the shard files (`shard-K-of-N.json`) of one search.
    pub dir: PathBuf,
    /// Where to write the model.
    #[arg(short = 'o', long)]
    pub output: PathBuf,
}

/// Where demonstrations come from.
#[derive(Args, Debug, Clone)]
pub struct DataArgs {
    /// Built-in task.
    #[arg(long, value_enum, conflicts_with = "csv")]
    pub task: Option<TaskArg>,
    /// CSV file of demonstrations, one row per time sample.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Column naming the demonstration of each row (default: a new demonstration starts
    /// whenever the task parameters change).
    #[arg(long, requires = "csv")]
    pub demo_column: Option<String>,
}

#[derive(Args, Debug)]
pub struct TrainArgs {
    #[command(flatten)]
    pub data: DataArgs,
    #[command(flatten)]
    pub columns: ColumnArgs,
    /// CSV: the training box, e.g. `g1=0.155:0.33,g2=-0.5:-0.4` (default: every demonstration).
    #[arg(long, requires = "csv")]
    pub train_box: Option<String>,
    /// CSV: the feature box (default: the box spanned by all demonstrations).
    #[arg(long, requires = "csv")]
    pub feature_box: Option<String>,
    /// CSV: workspace bounds per output for the penalty term, e.g. `x=-0.9:0.9,y=-0.9:0.9`.
    #[arg(long, requires = "csv")]
    pub workspace: Option<String>,
    /// CSV: hidden layers (paper preset: default 1; default preset: restricts the search to
    /// this depth).
    #[arg(long, requires = "csv")]
    pub layers: Option<usize>,
    /// CSV: units of each type per hidden layer, `k` in `k x {I, sin, cos, sigma, x, sech}`
    /// (paper preset: default 2; default preset: restricts the search to this width).
    #[arg(long, requires = "csv")]
    pub units: Option<usize>,
    /// Split the outputs over several networks, e.g. `x,y,z;qw,qx,qy,qz` (default preset: one
    /// network per output; paper preset: one network).
    #[arg(long)]
    pub networks: Option<String>,
    /// Training preset.
    #[arg(long, value_enum, default_value = "default")]
    pub preset: PresetArg,
    #[command(flatten)]
    pub overrides: ConfigOverrides,
    /// Where to write the model.
    #[arg(short = 'o', long, required_unless_present = "shard")]
    pub output: Option<PathBuf>,
    /// Run only the K-th of N shares of the default search (0-based) and write its results to
    /// `--out DIR`; `eqln select DIR` merges the shares into the model.
    #[arg(long, value_name = "K/N", requires = "out", conflicts_with = "output")]
    pub shard: Option<String>,
    /// With --shard: the folder for the shard's result file.
    #[arg(long, value_name = "DIR", requires = "shard")]
    pub out: Option<PathBuf>,
    /// Keep the best model so far in this file while training (written atomically each time
    /// it improves: a finished start of the paper preset; the closed forms, then a finished
    /// bracket of the default search), so that an interrupted run leaves a usable model.
    #[arg(long, value_name = "FILE", conflicts_with = "shard")]
    pub checkpoint: Option<PathBuf>,
    /// Default preset: stop the search after SECONDS of wall time and write the best model the
    /// closed forms (fitted first) and the finished brackets give (anytime; the result then
    /// depends on the machine's speed).
    #[arg(long, value_name = "SECONDS", conflicts_with = "shard", value_parser = positive_seconds)]
    pub time_budget: Option<f64>,
    /// Do not show a progress bar.
    #[arg(short, long)]
    pub quiet: bool,
}

/// Values that override the preset.
#[derive(Args, Debug, Clone, Default)]
pub struct ConfigOverrides {
    /// Total epochs E.
    #[arg(long)]
    pub epochs: Option<usize>,
    /// Mini-batch size.
    #[arg(long)]
    pub batch_size: Option<usize>,
    /// Seed of all training randomness.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Independent starts (default preset: per unit set, shape and L1 weight of the search).
    #[arg(long)]
    pub restarts: Option<usize>,
    /// Adam learning rate.
    #[arg(long)]
    pub lr: Option<f64>,
    /// L1 weight lambda_{W,b} in phase 2 (default preset: the only one the search tries).
    #[arg(long)]
    pub l1: Option<f64>,
    /// JSON file whose keys override the preset's configuration (same keys as the `config`
    /// object in a model's `training` record; see docs/training.md). Applied before the flags.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
}

#[derive(Args, Debug)]
pub struct EvalArgs {
    /// The model file.
    pub model: PathBuf,
    /// Use other front candidates: `K` (the K-th simplest of every network) or `OUTPUT=K,...`.
    #[arg(long, value_name = "K|OUTPUT=K,...")]
    pub pick: Option<String>,
    #[command(flatten)]
    pub data: DataArgs,
    /// CSV columns, if they are named differently from the model's inputs and outputs
    /// (default: the model's names).
    #[command(flatten)]
    pub columns: ColumnArgs,
    /// Print machine-readable JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub struct DemoArgs {
    /// Folder for the demo's outputs.
    #[arg(long, default_value = "eqln-demo")]
    pub out: PathBuf,
    #[command(flatten)]
    pub overrides: ConfigOverrides,
    /// Do not show a progress bar.
    #[arg(short, long)]
    pub quiet: bool,
}

#[derive(Args, Debug)]
pub struct ReproduceArgs {
    /// Built-in task, or `all`.
    #[arg(long, value_enum, default_value = "all")]
    pub task: ReproduceTaskArg,
    /// A short schedule (300 epochs, 2 starts): a smoke test, not the paper's numbers.
    #[arg(long)]
    pub quick: bool,
    /// Folder for the report and the models.
    #[arg(long, default_value = "eqln-reproduce")]
    pub out: PathBuf,
    /// Seed of every method (default: each preset's).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Add seeded Gaussian noise to the training outputs: `auto` (2 mm for Φ1–Φ4, 0.01 for
    /// the toy task) or a standard deviation; scores stay against the clean ground truth.
    #[arg(long, value_name = "auto|SIGMA")]
    pub noise: Option<String>,
    /// Do not show progress bars.
    #[arg(short, long)]
    pub quiet: bool,
}

/// A split of a built-in task's demonstrations.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum SplitArg {
    /// The demonstrations inside the training box.
    Training,
    /// The demonstrations outside it.
    Extrapolation,
}

#[derive(Args, Debug)]
pub struct DatasetArgs {
    /// Built-in task.
    #[arg(long, value_enum)]
    pub task: TaskArg,
    /// Write only this split (default: every demonstration).
    #[arg(long, value_enum)]
    pub split: Option<SplitArg>,
    /// Where to write the CSV.
    #[arg(short = 'o', long)]
    pub output: PathBuf,
}

/// The CSV columns that hold the task parameters, the time and the outputs.
#[derive(Args, Debug, Clone, Default)]
pub struct ColumnArgs {
    /// CSV: task-parameter columns, comma-separated, in network input order.
    #[arg(long, value_delimiter = ',', requires = "csv")]
    pub params: Vec<String>,
    /// CSV: the time column.
    #[arg(long, requires = "csv")]
    pub time: Option<String>,
    /// CSV: output columns, comma-separated.
    #[arg(long, value_delimiter = ',', requires = "csv")]
    pub outputs: Vec<String>,
}

/// A built-in task (§3.5 and §4 of the paper).
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum TaskArg {
    /// The toy function of §3.5.
    Toy,
    /// Φ1: obstacle height (§4.1).
    Phi1,
    /// Φ2: obstacle height and path length (§4.2).
    Phi2,
    /// Φ3: obstacle height, path length and position (§4.3).
    Phi3,
    /// Φ4: the lid's radius (§4.4).
    Phi4,
}

impl TaskArg {
    /// The task it names.
    pub fn kind(self) -> BuiltinTask {
        match self {
            TaskArg::Toy => BuiltinTask::Toy,
            TaskArg::Phi1 => BuiltinTask::Phi1,
            TaskArg::Phi2 => BuiltinTask::Phi2,
            TaskArg::Phi3 => BuiltinTask::Phi3,
            TaskArg::Phi4 => BuiltinTask::Phi4,
        }
    }
}

/// The tasks `eqln reproduce` runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ReproduceTaskArg {
    /// Every built-in task.
    All,
    /// The toy function of §3.5.
    Toy,
    /// Φ1 (§4.1).
    Phi1,
    /// Φ2 (§4.2).
    Phi2,
    /// Φ3 (§4.3).
    Phi3,
    /// Φ4 (§4.4).
    Phi4,
}

impl ReproduceTaskArg {
    /// The tasks it names.
    pub fn kinds(self) -> Vec<BuiltinTask> {
        match self {
            ReproduceTaskArg::All => BuiltinTask::ALL.to_vec(),
            ReproduceTaskArg::Toy => vec![BuiltinTask::Toy],
            ReproduceTaskArg::Phi1 => vec![BuiltinTask::Phi1],
            ReproduceTaskArg::Phi2 => vec![BuiltinTask::Phi2],
            ReproduceTaskArg::Phi3 => vec![BuiltinTask::Phi3],
            ReproduceTaskArg::Phi4 => vec![BuiltinTask::Phi4],
        }
    }
}

/// A training preset.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum PresetArg {
    /// eqln's structure search (docs/training.md).
    Default,
    /// The paper's numbers (Table 2, §3.3–3.4).
    Paper,
}

impl PresetArg {
    /// The preset it names.
    pub fn preset(self) -> Preset {
        match self {
            PresetArg::Default => Preset::Default,
            PresetArg::Paper => Preset::Paper,
        }
    }
}

/// How `eqln show` prints equations.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum FormatArg {
    /// Plain text with Unicode subscripts.
    Text,
    /// LaTeX.
    Latex,
    /// A SymPy script.
    Sympy,
}

impl FormatArg {
    /// The printer's format.
    pub fn format(self) -> Format {
        match self {
            FormatArg::Text => Format::Text,
            FormatArg::Latex => Format::Latex,
            FormatArg::Sympy => Format::Sympy,
        }
    }
}

/// A time budget: a positive, finite number of seconds (at most a year).
fn positive_seconds(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if v > 0.0 && v <= 3.2e7 => Ok(v),
        _ => Err("expected a positive number of seconds (at most 3.2e7)".into()),
    }
}
