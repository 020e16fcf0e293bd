//! `eqln-export MODEL --lang rust|c [-o FILE] [options]` (also `eqln export`): the model as
//! dependency-free code. Shared by both binaries.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use eqln_codegen::export::{export, ExportOptions, Exported, Lang};
use eqln_codegen::files::{header_name_for, write_exported};
use eqln_codegen::options::{MathLib, Precision};
use eqln_core::model::{Model, Pick};

/// Target language.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum LangArg {
    /// One Rust file for `include!`.
    Rust,
    /// C99 header and source.
    C,
}

/// Arithmetic precision.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum PrecisionArg {
    /// Double precision.
    F64,
    /// Single precision (for FPUs without double support, e.g. Cortex-M4).
    F32,
}

/// Math library.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum MathArg {
    /// The platform's (Rust std, C `<math.h>`).
    Std,
    /// Self-contained sin/cos/exp emitted into the file (no_std, no libm).
    Builtin,
}

/// Arguments of `eqln-export` and `eqln export`.
#[derive(Args, Debug, Clone)]
pub struct ExportArgs {
    /// The model file.
    pub model: PathBuf,
    /// Target language.
    #[arg(long, value_enum)]
    pub lang: LangArg,
    /// Output file (`-` or absent: stdout). For C, the header is written beside it as `.h`.
    #[arg(short = 'o', long)]
    pub output: Option<PathBuf>,
    /// Name of the generated function (the struct is its UpperCamelCase).
    #[arg(long, default_value = "traj")]
    pub name: String,
    /// Arithmetic precision.
    #[arg(long, value_enum, default_value = "f64")]
    pub precision: PrecisionArg,
    /// Where sin, cos and exp come from.
    #[arg(long, value_enum, default_value = "std")]
    pub math: MathArg,
    /// Also emit `<name>_dt` and `<name>_dt2`: exact first and second time derivatives.
    #[arg(long)]
    pub derivatives: bool,
    /// Saturate outputs to the model's workspace bounds (with a finite fallback for NaN).
    #[arg(long)]
    pub clamp: bool,
    /// C only: one header of `static inline` definitions instead of a header and a source.
    #[arg(long)]
    pub header_only: bool,
    /// Use other Pareto-front candidates: `K` (the K-th simplest of every network) or
    /// `OUTPUT=K,...`.
    #[arg(long, value_name = "K|OUTPUT=K,...")]
    pub pick: Option<String>,
}

impl ExportArgs {
    /// Arguments for exporting `model` to `output` with default options.
    // Used by `eqln demo`; the `eqln-export` binary compiles this module too.
    #[allow(dead_code)]
    pub fn new(model: PathBuf, lang: LangArg, output: Option<PathBuf>) -> ExportArgs {
        ExportArgs {
            model,
            lang,
            output,
            name: "traj".into(),
            precision: PrecisionArg::F64,
            math: MathArg::Std,
            derivatives: false,
            clamp: false,
            header_only: false,
            pick: None,
        }
    }

    fn options(&self) -> ExportOptions {
        let lang = match self.lang {
            LangArg::Rust => Lang::Rust,
            LangArg::C => Lang::C,
        };
        let output = self.output.as_ref().filter(|p| p.as_os_str() != "-");
        let header_name = match output {
            Some(p) if !self.header_only => header_name_for(p),
            _ => None,
        }
        .unwrap_or_else(|| format!("{}.h", self.name));
        ExportOptions {
            lang,
            name: self.name.clone(),
            precision: match self.precision {
                PrecisionArg::F64 => Precision::F64,
                PrecisionArg::F32 => Precision::F32,
            },
            math: match self.math {
                MathArg::Std => MathLib::Std,
                MathArg::Builtin => MathLib::Builtin,
            },
            derivatives: self.derivatives,
            clamp: self.clamp,
            header_only: self.header_only,
            model_name: self
                .model
                .file_name()
                .map_or_else(|| "model".into(), |f| f.to_string_lossy().into_owned()),
            header_name,
        }
    }
}

/// Loads a model and applies `--pick` to it.
pub fn load_model(path: &Path, pick: Option<&str>) -> Result<Model> {
    let model = Model::load(path)?;
    let Some(text) = pick else {
        return Ok(model);
    };
    let pick = Pick::parse(text).map_err(|e| anyhow::anyhow!("--pick {e}"))?;
    model
        .with_pick(&pick)
        .with_context(|| format!("{}: --pick {text}", path.display()))
}

/// Runs the export; returns the files written.
pub fn run(args: &ExportArgs) -> Result<Vec<PathBuf>> {
    if args.header_only && args.lang != LangArg::C {
        anyhow::bail!("--header-only applies to --lang c only");
    }
    let model = load_model(&args.model, args.pick.as_deref())?;
    let Exported { main, header } = export(&model, &args.options())
        .with_context(|| format!("exporting {}", args.model.display()))?;
    match args.output.as_ref().filter(|p| p.as_os_str() != "-") {
        Some(path) => {
            let exported = Exported { main, header };
            write_exported(&exported, path).with_context(|| match &exported.header {
                Some(_) => "writing the C source and header".to_string(),
                None => format!("writing {}", path.display()),
            })
        }
        None => {
            let mut out = std::io::stdout().lock();
            if let Some(h) = header {
                out.write_all(h.as_bytes())?;
                out.write_all(b"\n")?;
            }
            out.write_all(main.as_bytes())?;
            Ok(Vec::new())
        }
    }
}
