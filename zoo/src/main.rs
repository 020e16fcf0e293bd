//! `eqln-zoo`: the law zoo, laws the search was not designed on, with a dev half and a test
//! half (docs/results.md, "The law zoo").
//!
//! `eqln-zoo run --half dev --out zoo-out` runs every law of a half (noise-free and noisy) and
//! writes one result file per law variant (`--design sparse`: the fewest demonstrations that
//! span the training box, which leave no edge); `eqln-zoo report zoo-out` renders the report and
//! the plot from whatever result files are there, so runs can be split over processes or
//! machines (`--laws`, `--shard K/N`, GNU parallel) and reported together.

mod data;
mod laws;
mod operon;
mod report;
mod run;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{bail, Context, Result};
use clap::{Args, Parser, Subcommand, ValueEnum};
use eqln_core::search::SearchConfig;

use data::Design;
use laws::Half;
use run::{run_law, LawResult, RunOptions};

#[derive(Parser)]
#[command(
    name = "eqln-zoo",
    about = "The law zoo: eqln and its rivals on laws it has never seen"
)]
struct Cli {
    #[command(subcommand)]
    command: Cmd,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum HalfArg {
    Dev,
    Test,
    All,
}

#[derive(Subcommand)]
enum Cmd {
    /// List the laws with their half, source and formula.
    List,
    /// Run laws and write one result file per law variant to --out.
    Run(RunArgs),
    /// Run Operon on the law variants whose result files are in DIR, each seed for that
    /// file's eqln wall time, and write its result into the file (eqln's part unchanged).
    Operon(OperonArgs),
    /// Render report.md and far.png from the result files in DIR.
    Report {
        /// The folder of result files.
        dir: PathBuf,
    },
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Variant {
    Clean,
    Noisy,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum DesignArg {
    Grid,
    Sparse,
}

/// The laws `quick` runs: one Feynman, one benchmark, one robot skill, all on dev.
const QUICK_LAWS: [&str; 3] = ["feynman-I.39.1", "keijzer-13", "robot-approach"];

fn operon_script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("operon.py")
}

fn srbench_script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("srbench.py")
}

/// Whether `python3` can import `module`.
fn python_has(module: &str) -> bool {
    std::process::Command::new("python3")
        .args(["-c", &format!("import {module}")])
        .output()
        .is_ok_and(|o| o.status.success())
}

/// What `eqln-zoo run` was asked for.
#[derive(Args)]
struct RunArgs {
    /// Which half (decisions are made on dev; test is run to report).
    #[arg(long, value_enum, default_value = "dev")]
    half: HalfArg,
    /// Only these laws (comma-separated names).
    #[arg(long)]
    laws: Option<String>,
    /// Every N-th law starting at K (`K/N`), for parallel runs.
    #[arg(long)]
    shard: Option<String>,
    /// Noise-free only, or noisy only (default: both).
    #[arg(long)]
    variant: Option<Variant>,
    /// Where the training demonstrations are: the grid (7, 3 × 3 or 2 × 2 × 2), or the sparse
    /// design's fewest that span the box (3, 2 × 2 or 2 × 2 × 2), which leaves no edge.
    #[arg(long, value_enum, default_value = "grid")]
    design: DesignArg,
    /// Seconds of eqln's search per law variant (anytime; default: none).
    #[arg(long)]
    time_budget: Option<f64>,
    /// Three laws, a small search and no Operon: a smoke test for CI.
    #[arg(long)]
    quick: bool,
    /// Skip Operon even when pyoperon is installed.
    #[arg(long)]
    no_operon: bool,
    /// Operon seeds per law.
    #[arg(long, default_value_t = 3)]
    operon_seeds: usize,
    /// Operon seeds run at once, one thread each.
    #[arg(long, default_value_t = 2)]
    operon_jobs: usize,
    /// A JSON object merged over the search's configuration (as `eqln train --config`),
    /// for experiments on the dev half.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Where result files go.
    #[arg(long, default_value = "zoo-out")]
    out: PathBuf,
}

/// What `eqln-zoo operon` was asked for.
#[derive(Args)]
struct OperonArgs {
    /// The folder of result files (`eqln-zoo run --out`).
    dir: PathBuf,
    /// Only these laws (comma-separated names).
    #[arg(long)]
    laws: Option<String>,
    /// Seeds per law.
    #[arg(long, default_value_t = 3)]
    seeds: usize,
    /// Seeds run at once, one thread each.
    #[arg(long, default_value_t = 2)]
    jobs: usize,
    /// Time Operon only: a run of at most this many seconds per seed gives the time to the
    /// law (checkpoints after 1, 2, 4, …, 32 generations, then at 1, 2, 4, … s), and the
    /// file's Operon scores stay those of its full run.
    #[arg(long)]
    timing_only: Option<f64>,
}

/// The laws a run takes: the half's, the `--quick` subset, the `--laws` named (each checked
/// to exist) and the `--shard`'s share, in the zoo's order.
fn chosen_laws(
    half: HalfArg,
    named: Option<&str>,
    quick: bool,
    shard: Option<&str>,
) -> Result<Vec<laws::Law>> {
    let mut chosen: Vec<laws::Law> = laws::all()
        .into_iter()
        .filter(|l| match half {
            HalfArg::Dev => l.half == Half::Dev,
            HalfArg::Test => l.half == Half::Test,
            HalfArg::All => true,
        })
        .collect();
    if quick {
        chosen.retain(|l| QUICK_LAWS.contains(&l.name));
    }
    if let Some(list) = named {
        let names: Vec<&str> = list.split(',').map(str::trim).collect();
        for n in &names {
            if !laws::all().iter().any(|l| l.name == *n) {
                bail!(
                    "no law named `{}` (eqln-zoo list)",
                    eqln_core::names::shown(n)
                );
            }
        }
        chosen.retain(|l| names.contains(&l.name));
    }
    if let Some(text) = shard {
        let s =
            eqln_core::search::Shard::parse(text).map_err(|e| anyhow::anyhow!("--shard {e}"))?;
        chosen = chosen
            .into_iter()
            .enumerate()
            .filter(|(i, _)| i % s.count == s.index)
            .map(|(_, l)| l)
            .collect();
    }
    Ok(chosen)
}

/// Writes a law variant's result and model file into `out` and prints its line.
fn save_and_print(
    out: &Path,
    law: &laws::Law,
    result: &LawResult,
    model: &eqln_core::model::Model,
) -> Result<()> {
    let variant = if result.noisy { "noisy" } else { "clean" };
    let stem = match result.design {
        Design::Grid => format!("{}-{variant}", law.name),
        Design::Sparse => format!("{}-{variant}-sparse", law.name),
    };
    let file = out.join(format!("{stem}.json"));
    let model_text = model.to_json();
    eqln_core::atomic_file::write_atomically(&out.join(format!("{stem}.model.json")), |w| {
        w.write_all(model_text.as_bytes())
    })?;
    let text = serde_json::to_string_pretty(&result)? + "\n";
    eqln_core::atomic_file::write_atomically(&file, |w| w.write_all(text.as_bytes()))?;
    println!(
        "{:<28} {:<13} {} far {:.1e} (GP {}, MLP {}, Operon {}) {:.0} s",
        law.name,
        if result.design.is_grid() {
            variant.to_string()
        } else {
            format!("{variant}, sparse")
        },
        if result.eqln.recovered {
            "recovered"
        } else {
            "         "
        },
        result.eqln.far_relative,
        result
            .gp
            .as_ref()
            .map_or("–".into(), |m| format!("{:.1e}", m.far_relative)),
        result
            .mlp
            .as_ref()
            .map_or("–".into(), |m| format!("{:.1e}", m.far_relative)),
        result
            .operon
            .as_ref()
            .map_or("–".into(), |o| format!("{:.1e}", o.picked.far_relative)),
        result.eqln.seconds
    );
    Ok(())
}

fn run(args: RunArgs) -> Result<()> {
    let RunArgs {
        half,
        laws,
        shard,
        variant,
        design,
        time_budget,
        quick,
        no_operon,
        operon_seeds,
        operon_jobs,
        config,
        out,
    } = args;
    let out = out.as_path();
    if let Some(l) = laws::all().iter().find(|l| l.half != laws::half_of(l.name)) {
        bail!(
            "{}: its written half is not the one its name hashes to",
            l.name
        );
    }
    let chosen = chosen_laws(half, laws.as_deref(), quick, shard.as_deref())?;
    let mut search = if quick {
        SearchConfig::demo()
    } else {
        SearchConfig::standard()
    };
    if quick {
        search.schedule.epochs = 300;
        search.polish_iterations = vec![20, 60];
        search.term_attempts = 4;
    }
    if let Some(path) = &config {
        let text = eqln_core::input_file::read_capped(path, 1 << 20)
            .with_context(|| format!("reading {}", path.display()))?;
        search = search
            .with_json_patch(&text)
            .and_then(SearchConfig::check)
            .with_context(|| format!("{}", path.display()))?;
    }
    let operon = if no_operon || quick {
        None
    } else if python_has("pyoperon.sklearn") {
        Some(operon_script())
    } else {
        eprintln!("SKIPPED: Operon (pip install pyoperon) is not installed; the report says so");
        None
    };
    let opts = RunOptions {
        search,
        time_budget,
        baselines: true,
        operon: operon.as_deref(),
        operon_runs: operon::OperonRuns {
            seeds: operon_seeds,
            jobs: operon_jobs,
        },
        mlp_epochs: if quick { 300 } else { 3000 },
    };
    let srbench = if python_has("sympy") {
        Some(srbench_script())
    } else {
        eprintln!("SKIPPED: the SRBench check (pip install sympy) is not run; the report says so");
        None
    };
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let variants: Vec<bool> = match variant {
        Some(Variant::Clean) => vec![false],
        Some(Variant::Noisy) => vec![true],
        None => vec![false, true],
    };
    let design = match design {
        DesignArg::Grid => Design::Grid,
        DesignArg::Sparse => Design::Sparse,
    };
    for law in &chosen {
        for &noisy in &variants {
            let (mut result, model) =
                run_law(law, noisy, design, &opts).with_context(|| format!("law {}", law.name))?;
            if let Some(script) = &srbench {
                // A failing check (SymPy giving up on an expression) costs that law its
                // verdict, not the run: the report counts only the laws it checked.
                result.symbolic = run::srbench_check(&result, law, script).unwrap_or_else(|e| {
                    eprintln!(
                        "WARNING: the SRBench check is not recorded for {}: {e:#}",
                        law.name
                    );
                    None
                });
            }
            save_and_print(out, law, &result, &model)?;
        }
    }
    Ok(())
}

use std::io::Write as _;

/// The result files in `dir` (not the model files), sorted by name.
fn result_files(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("reading {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
            name.ends_with(".json") && !name.ends_with(".model.json")
        })
        .collect();
    paths.sort();
    Ok(paths)
}

fn read_result(path: &Path) -> Result<LawResult> {
    let text = eqln_core::input_file::read_capped(path, 16 * 1024 * 1024)?;
    serde_json::from_str(&text).with_context(|| format!("reading {}", path.display()))
}

fn operon(args: OperonArgs) -> Result<()> {
    let OperonArgs {
        dir,
        laws: named,
        seeds,
        jobs,
        timing_only,
    } = args;
    if !python_has("pyoperon.sklearn") {
        bail!("Operon is not installed (pip install pyoperon)");
    }
    // The same check of the names as `run`'s: a name that is no law is an error.
    let names: Option<Vec<&str>> = match named.as_deref() {
        Some(list) => Some(
            chosen_laws(HalfArg::All, Some(list), false, None)?
                .iter()
                .map(|l| l.name)
                .collect(),
        ),
        None => None,
    };
    let script = operon_script();
    let runs = operon::OperonRuns { seeds, jobs };
    for path in result_files(&dir)? {
        let mut result = read_result(&path)?;
        if names
            .as_ref()
            .is_some_and(|n| !n.contains(&result.law.as_str()))
        {
            continue;
        }
        let law = laws::all()
            .into_iter()
            .find(|l| l.name == result.law)
            .with_context(|| format!("{}: no law named `{}`", path.display(), result.law))?;
        let data = data::law_data(&law, result.noisy, result.design)?;
        let budget = timing_only.map_or(result.eqln.seconds, |cap| cap.min(result.eqln.seconds));
        let mut o = operon::run_operon(&data, &script, runs, budget)
            .with_context(|| format!("Operon on {}", law.name))?;
        if timing_only.is_some() {
            let full = result.operon.clone().with_context(|| {
                format!("{}: no Operon result to add a timing to", path.display())
            })?;
            o = operon::OperonResult {
                seconds_to_law: o.seconds_to_law,
                seeds_seconds_to_law: o.seeds_seconds_to_law,
                timed_within: Some(budget),
                ..full
            };
        }
        println!(
            "{:<28} {:<6} Operon far {:.1e}{} ({}/{} seeds; law at {}) eqln far {:.1e} in {:.0} s",
            law.name,
            if result.noisy { "noisy" } else { "clean" },
            o.picked.far_relative,
            if o.picked.recovered { " recovered" } else { "" },
            o.seeds_recovered,
            o.seeds,
            o.seconds_to_law.map_or("–".into(), report::duration),
            result.eqln.far_relative,
            result.eqln.seconds,
        );
        result.operon = Some(o);
        let text = serde_json::to_string_pretty(&result)? + "\n";
        eqln_core::atomic_file::write_atomically(&path, |w| w.write_all(text.as_bytes()))?;
    }
    Ok(())
}

fn report(dir: &Path) -> Result<()> {
    let results: Vec<LawResult> = result_files(dir)?
        .iter()
        .map(|p| read_result(p))
        .collect::<Result<_>>()?;
    if results.is_empty() {
        bail!(
            "{}: no result files (eqln-zoo run --out {})",
            dir.display(),
            dir.display()
        );
    }
    let text = report::render(&results, "The law zoo");
    let md = dir.join("report.md");
    eqln_core::atomic_file::write_atomically(&md, |w| w.write_all(text.as_bytes()))?;
    report::plot(&results, &dir.join("far.png"))?;
    println!(
        "{} results; wrote {} and far.png",
        results.len(),
        md.display()
    );
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Cmd::List => {
            for l in laws::all() {
                println!(
                    "{:<5} {:<28} {:<8} {} param(s), {} output(s), {}expressible: {}",
                    l.half.name(),
                    l.name,
                    format!("{:?}", l.source).to_lowercase(),
                    l.params,
                    l.outputs,
                    if l.expressible { "" } else { "not " },
                    l.formula
                );
            }
            Ok(())
        }
        Cmd::Run(args) => run(args),
        Cmd::Operon(args) => operon(args),
        Cmd::Report { dir } => report(&dir),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            let _ = writeln!(std::io::stderr(), "eqln-zoo: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
