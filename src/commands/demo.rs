//! `eqln demo`: the README's main job — search the toy task of the paper's §3.5 with the
//! default preset's demo-sized space and show the learned equation beside the ground truth,
//! and how it extrapolates.

use std::process::ExitCode;

use anyhow::{Context, Result};
use eqln_codegen::equations::{print_readable, shown, Format, Names};
use eqln_core::data::builtin::TOY_GROUND_TRUTH;
use eqln_core::data::{BuiltinTask, Split};
use eqln_core::evaluate::mse;
use eqln_core::evaluate::mse_per_demonstration;
use eqln_core::expr::model_dag;
use eqln_core::search::{search, shard_candidates, Observer, SearchConfig, Shard};

use super::apply_search_overrides;
use super::train::{print_means, print_picks};
use crate::args::DemoArgs;
use crate::export::{ExportArgs, LangArg};
use crate::progress::SearchBars;

pub fn run(args: DemoArgs) -> Result<ExitCode> {
    let kind = BuiltinTask::Toy;
    let task = kind.task();
    let config = apply_search_overrides(SearchConfig::demo(), &args.overrides)?;
    let candidates = shard_candidates(&config, 1, Shard::WHOLE);
    say!(
        "eqln demo: learning the toy function of the paper's §3.5 from {} of its {} gammas \
         ({candidates} candidates of {} epochs, selected on the two outermost)",
        task.count(Split::Training),
        task.demos.len(),
        config.schedule.epochs,
    );
    let bars = SearchBars::new(candidates, config.schedule.epochs, args.quiet, None);
    let observer = Observer {
        search: &|p| bars.search(p),
        training: &|p| bars.training(p),
        checkpoint: None,
        stop: None,
    };
    let start = std::time::Instant::now();
    let model = search(&task, &config, &[], &observer);
    bars.finish();
    let model = model?;
    let seconds = start.elapsed().as_secs_f64();
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let model_path = args.out.join("model.json");
    model.save(&model_path)?;
    say!("searched in {seconds:.1} s");
    print_picks(&model)?;
    print_means(&mse_per_demonstration(&model, &task))?;
    let far = kind.far();
    let (pred, truth): (Vec<f64>, Vec<f64>) = far
        .iter()
        .flat_map(|d| {
            d.time
                .iter()
                .zip(&d.values)
                .map(|(&t, &y)| (model.predict(&d.gamma, t)[0], y))
        })
        .unzip();
    say!(
        "          far MSE: {:.3e} ({} demonstrations with γ up to the range's width outside [0, 3])",
        mse(&pred, &truth),
        far.len()
    );
    say!("non-zero parameters: {}", model.nonzero_count());
    let names = Names {
        inputs: vec!["g".into(), "t".into()],
        outputs: vec!["f".into()],
    };
    let shown = shown(&model_dag(&model), &model.input_region(), Some(3), true);
    let learned = print_readable(&shown.form, &names, Format::Text);
    say!("\nlearned (3 significant digits): {}", learned.trim_end());
    say!("ground truth (§3.5, eq. 7):      {TOY_GROUND_TRUTH}");
    let mut written = vec![model_path.clone()];
    for (lang, file) in [(LangArg::Rust, "traj.rs"), (LangArg::C, "traj.c")] {
        let mut export = ExportArgs::new(model_path.clone(), lang, Some(args.out.join(file)));
        export.derivatives = true;
        written.extend(crate::export::run(&export)?);
    }
    say!("\nwritten to {}:", args.out.display());
    for path in &written {
        let name = path
            .file_name()
            .map(|f| f.to_string_lossy())
            .unwrap_or_default();
        say!("  {name}");
    }
    say!(
        "see it with: eqln show {} --digits 3 --bounds (the other candidates: --pareto)",
        model_path.display()
    );
    Ok(ExitCode::SUCCESS)
}
