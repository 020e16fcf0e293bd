//! `eqln select DIR -o model.json`: the shards of a sharded search merged into the model the
//! whole search would have given, bit for bit.

use std::process::ExitCode;

use anyhow::{bail, Context, Result};
use eqln_core::input_file::read_capped;
use eqln_core::search::{merge, ShardResult};

use super::train::print_picks;
use crate::args::SelectArgs;

/// Largest shard file read (a shard holds a few networks per bracket).
const MAX_SHARD_BYTES: u64 = 256 * 1024 * 1024;

pub fn run(args: SelectArgs) -> Result<ExitCode> {
    let entries = std::fs::read_dir(&args.dir)
        .with_context(|| format!("reading the folder {}", args.dir.display()))?;
    let mut paths: Vec<std::path::PathBuf> = Vec::new();
    for entry in entries {
        let path = entry
            .with_context(|| format!("reading the folder {}", args.dir.display()))?
            .path();
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
        if name.is_some_and(|n| n.starts_with("shard-") && n.ends_with(".json")) {
            paths.push(path);
        }
    }
    paths.sort();
    if paths.is_empty() {
        bail!(
            "{}: no shard files (shard-K-of-N.json, written by eqln train --shard K/N --out {})",
            args.dir.display(),
            args.dir.display()
        );
    }
    let mut shards: Vec<ShardResult> = Vec::with_capacity(paths.len());
    for path in &paths {
        let text = read_capped(path, MAX_SHARD_BYTES)?;
        let mut de = serde_json::Deserializer::from_str(&text);
        let shard: ShardResult = serde_path_to_error::deserialize(&mut de).map_err(|e| {
            let place = e.path().to_string();
            anyhow::anyhow!("{}: at {place}: {}", path.display(), e.into_inner())
        })?;
        shards.push(shard);
    }
    let model =
        merge(&shards).with_context(|| format!("merging the shards in {}", args.dir.display()))?;
    // The merged model goes through the loader's checks before it is written.
    eqln_core::model::Model::from_json(&model.to_json(), &args.output)?;
    model
        .save(&args.output)
        .with_context(|| format!("writing the model to {}", args.output.display()))?;
    say!(
        "merged {} shards of `{}` from {}",
        shards.len(),
        shards[0].header.task,
        args.dir.display()
    );
    print_picks(&model)?;
    say!("non-zero parameters: {}", model.nonzero_count());
    say!("model written to {}", args.output.display());
    Ok(ExitCode::SUCCESS)
}
