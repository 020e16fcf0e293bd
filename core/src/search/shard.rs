//! The shard wire format and its checks: what one share of a search writes
//! ([`ShardResult`]), how a share is named ([`Shard`]), and what the merge refuses (shards of
//! different searches, a shard whose contents do not match its header).

use serde::{Deserialize, Serialize};

use super::SearchConfig;
use crate::data::{Demonstration, Split, Task};
use crate::domain::{Domain, Workspace};
use crate::error::{Error, Result};
use crate::model::{FrontEntry, LevelFace};

/// Value of `"format"` in a shard file.
pub const SHARD_FORMAT: &str = "eqln-search-shard";
/// The shard-file version this build reads and writes.
pub const SHARD_VERSION: u64 = 2;

/// Most shards a search is cut into (`--shard K/N` and the merge both refuse more).
pub const MAX_SHARDS: usize = 100_000;

/// Which share of the brackets a process runs: bracket `b` belongs to shard `b mod count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// 0-based index of this share.
    pub index: usize,
    /// Number of shares.
    pub count: usize,
}

impl Shard {
    /// The whole search in one process.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Parses `K/N` with `0 ≤ K < N`.
    pub fn parse(text: &str) -> std::result::Result<Shard, String> {
        let (k, n) = text
            .split_once('/')
            .ok_or_else(|| format!("`{}`: expected K/N", crate::names::shown(text)))?;
        let parse = |s: &str| s.trim().parse::<usize>().ok();
        match (parse(k), parse(n)) {
            (Some(index), Some(count)) if count >= 1 && index < count && count <= MAX_SHARDS => {
                Ok(Shard { index, count })
            }
            _ => Err(format!(
                "`{}`: expected K/N with 0 <= K < N <= {MAX_SHARDS}",
                crate::names::shown(text)
            )),
        }
    }

    pub(super) fn takes(self, bracket: usize) -> bool {
        bracket % self.count == self.index
    }
}

/// The task as the model records it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelHeader {
    /// Task name.
    pub task: String,
    /// Parameter names.
    pub params: Vec<String>,
    /// Time name.
    pub time: String,
    /// Output names.
    pub outputs: Vec<String>,
    /// Feature box.
    pub feature_box: Vec<[f64; 2]>,
    /// Training box.
    pub training_box: Vec<[f64; 2]>,
    /// Time range.
    pub time_range: [f64; 2],
    /// Workspace `[min, max]`, if any.
    pub workspace: Option<[Vec<f64>; 2]>,
}

/// One bracket's finalists.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BracketResult {
    /// Bracket index.
    pub bracket: usize,
    /// Its finalists, pruned and refitted.
    pub finalists: Vec<crate::model::FrontEntry>,
}

/// What one shard of a search produced: the unit [`merge`] combines.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShardResult {
    /// Always [`SHARD_FORMAT`].
    pub format: String,
    /// Always [`SHARD_VERSION`].
    pub version: u64,
    /// `[index, count]`.
    pub shard: [usize; 2],
    /// Hash of the configuration, the network groups and the training demonstrations: shards
    /// of different searches are refused.
    pub fingerprint: String,
    /// The task.
    pub header: ModelHeader,
    /// The configuration.
    pub config: SearchConfig,
    /// Model outputs per network.
    pub groups: Vec<Vec<usize>>,
    /// `"edge"` or `"time-steps"`.
    pub selection: String,
    /// Task parameters of the edge demonstrations.
    pub edge: Vec<Vec<f64>>,
    /// The faces of the level check.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub levels: Vec<LevelFace>,
    /// Round-off floor of the validation score, per network.
    pub floors: Vec<f64>,
    /// Finalists of this shard's brackets, in bracket order.
    pub brackets: Vec<BracketResult>,
    /// The training demonstrations, which the merge needs for the sibling seeds; checked
    /// against the fingerprint. (Absent in version-1 shards, which the merge refuses by their
    /// version.)
    #[serde(default)]
    pub demos: Vec<Demonstration>,
    /// Whether every bracket of the shard ran: false when a time budget ran out first. Such a
    /// shard is not written to a file (`--time-budget` and `--shard` do not go together), so
    /// the field is not either.
    #[serde(skip, default = "complete_by_default")]
    pub complete: bool,
    /// The closed-form finalists of every network, where this process computed them before
    /// the brackets (the whole search in one process: its checkpoints and a budget-stopped
    /// model hold them). Never written to a shard file: the merge computes them from the
    /// demonstrations when they are absent, and gets the same ones.
    #[serde(skip)]
    pub closed_form: Option<Vec<Vec<FrontEntry>>>,
    /// The allocator's second-round brackets ([`super::allocator`]), where this process ran
    /// them (the whole search in one process). Never written to a shard file: the merge runs
    /// them when they are absent, and gets the same ones.
    #[serde(skip)]
    pub second_round: Option<Vec<BracketResult>>,
}

pub(super) fn complete_by_default() -> bool {
    true
}

pub(super) fn fnv(hash: &mut u64, bytes: &[u8]) {
    for b in bytes {
        *hash ^= u64::from(*b);
        *hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    }
}

pub(super) fn fingerprint(task: &Task, config: &SearchConfig, groups: &[Vec<usize>]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    fnv(
        &mut h,
        serde_json::to_string(config).unwrap_or_default().as_bytes(),
    );
    fnv(&mut h, format!("{groups:?}").as_bytes());
    for (_, demo) in task.demos_in(Split::Training) {
        for v in demo.gamma.iter().chain(&demo.time).chain(&demo.values) {
            fnv(&mut h, &v.to_bits().to_le_bytes());
        }
    }
    format!("{h:016x}")
}

pub(super) fn header(task: &Task) -> ModelHeader {
    ModelHeader {
        task: task.name.clone(),
        params: task.params.clone(),
        time: task.time.clone(),
        outputs: task.outputs.clone(),
        feature_box: task.domain.feature_box.clone(),
        training_box: task.domain.training_box.clone(),
        time_range: task.domain.time,
        workspace: task
            .workspace
            .as_ref()
            .map(|w| [w.min.clone(), w.max.clone()]),
    }
}

/// The shards are of one format and version, of one search by their fingerprint and count,
/// and are every shard of it, each once.
pub(super) fn check_shard_set(shards: &[ShardResult]) -> Result<()> {
    let bad = |reason: String| Error::InvalidShards { reason };
    let Some(first) = shards.first() else {
        return Err(bad("no shards".into()));
    };
    let count = first.shard[1];
    // Checked before anything is sized by it: the count comes from the file.
    if count == 0 || count > MAX_SHARDS {
        return Err(bad(format!(
            "shard {}/{count}: a search has 1 to {MAX_SHARDS} shards",
            first.shard[0]
        )));
    }
    let mut seen = vec![false; count];
    for s in shards {
        if s.format != SHARD_FORMAT || s.version != SHARD_VERSION {
            return Err(bad(format!(
                "shard {}/{} is not a version-{SHARD_VERSION} eqln search shard",
                s.shard[0], s.shard[1]
            )));
        }
        if s.fingerprint != first.fingerprint || s.shard[1] != count {
            return Err(bad(format!(
                "shard {}/{} belongs to another search (fingerprint {}, expected {} of {count} shards)",
                s.shard[0], s.shard[1], s.fingerprint, first.fingerprint
            )));
        }
        let k = s.shard[0];
        if k >= count || std::mem::replace(&mut seen[k], true) {
            return Err(bad(format!(
                "shard {k}/{count} is given twice or out of range"
            )));
        }
    }
    if let Some(k) = seen.iter().position(|s| !s) {
        return Err(bad(format!("shard {k}/{count} is missing")));
    }
    Ok(())
}

/// Checks what the merge reads of shard files, which may come from anywhere: network groups
/// over the header's outputs, a floor per network, and finalists whose networks have the
/// shape of their network and finite scores.
pub(super) fn check_shard_contents(shards: &[ShardResult]) -> Result<()> {
    for s in shards {
        let at = |place: String, reason: String| Error::InvalidShards {
            reason: format!("shard {}/{}: at {place}: {reason}", s.shard[0], s.shard[1]),
        };
        let h = &s.header;
        s.config
            .clone()
            .check()
            .map_err(|e| at("config".into(), e.to_string()))?;
        crate::train::check_groups(&s.groups, h.outputs.len())
            .map_err(|e| at("groups".into(), e.to_string()))?;
        if s.floors.len() != s.groups.len() || !s.floors.iter().all(|f| f.is_finite()) {
            return Err(at(
                "floors".into(),
                format!("expected {} finite numbers", s.groups.len()),
            ));
        }
        let families = s.config.space.families().len().max(1);
        let inputs = h.params.len() + 1;
        for (i, b) in s.brackets.iter().enumerate() {
            let Some(outputs) = s.groups.get(b.bracket / families) else {
                return Err(at(
                    format!("brackets[{i}].bracket"),
                    format!("{} is not a bracket of this search", b.bracket),
                ));
            };
            if b.bracket % s.shard[1] != s.shard[0] {
                return Err(at(
                    format!("brackets[{i}].bracket"),
                    format!(
                        "bracket {} belongs to shard {}/{}, not to this one",
                        b.bracket,
                        b.bracket % s.shard[1],
                        s.shard[1]
                    ),
                ));
            }
            for (k, e) in b.finalists.iter().enumerate() {
                e.check(&format!("brackets[{i}].finalists[{k}]"), outputs, inputs)
                    .map_err(|(place, reason)| at(place, reason))?;
            }
        }
    }
    Ok(())
}

/// Checks that every shard records the same search as the first: the same task header,
/// configuration, networks, selection, edge and level faces, floors and training
/// demonstrations (the fingerprint covers only some of these, and a merge reads them from the
/// first shard alone).
pub(super) fn check_same_search(shards: &[ShardResult]) -> Result<()> {
    let Some(first) = shards.first() else {
        return Ok(());
    };
    for s in &shards[1..] {
        let fields = [
            ("header", s.header != first.header),
            ("config", s.config != first.config),
            ("groups", s.groups != first.groups),
            ("selection", s.selection != first.selection),
            ("edge", s.edge != first.edge),
            ("levels", s.levels != first.levels),
            ("floors", s.floors != first.floors),
            ("demos", s.demos != first.demos),
        ];
        let differs = fields.iter().find(|(_, d)| *d).map(|(f, _)| *f);
        if let Some(field) = differs {
            return Err(Error::InvalidShards {
                reason: format!(
                    "shard {}/{}: at {field}: differs from shard {}/{} of the same search",
                    s.shard[0], s.shard[1], first.shard[0], first.shard[1]
                ),
            });
        }
    }
    Ok(())
}

/// The task a shard was run on, rebuilt from its header and training demonstrations and
/// checked against its fingerprint.
pub(super) fn shard_task(meta: &ShardResult) -> Result<Task> {
    let h = &meta.header;
    let bad = |reason: String| Error::InvalidShards { reason };
    let task = Task::new(
        h.task.clone(),
        h.params.clone(),
        h.time.clone(),
        h.outputs.clone(),
        Domain {
            feature_box: h.feature_box.clone(),
            training_box: h.training_box.clone(),
            time: h.time_range,
        },
        h.workspace.as_ref().map(|[min, max]| Workspace {
            min: min.clone(),
            max: max.clone(),
        }),
        meta.demos.clone(),
    )
    .map_err(|e| bad(format!("the training demonstrations of the shards: {e}")))?;
    if task.count(Split::Training) != task.demos.len()
        || fingerprint(&task, &meta.config, &meta.groups) != meta.fingerprint
    {
        return Err(bad(
            "the training demonstrations of the shards do not match their fingerprint".into(),
        ));
    }
    Ok(task)
}
