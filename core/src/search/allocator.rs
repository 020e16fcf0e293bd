//! How the search spends its training budget across families: successive halving over the
//! families of each network, on the score a finalist ranks by.
//!
//! The first round is the brackets: every family with the space's starts. The second round
//! gives the best `1/eta` of each network's families (by their best first-round finalist)
//! `starts` more starts per L1 weight, as brackets of their own whose candidates are the ones
//! a bracket with more starts would have had. A network with a candidate at the round-off
//! floor already (a bracket's or a closed form's) has its law, or a fit no more starts can
//! improve on, and skips the round. The round depends on every first-round bracket of its
//! network, so a sharded search runs it where the shards are merged.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::bracket::{run_bracket, BracketPlace, Tally};
use super::data::SearchData;
use super::shard::{BracketResult, ShardResult};
use super::space::Family;
use super::SearchConfig;
use crate::domain::Domain;
use crate::model::FrontEntry;

/// The allocator's second round (`"second_round"` in `--config`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SecondRound {
    /// Each network's best `1/eta` of the families (rounded up) train again.
    pub eta: usize,
    /// Starts per L1 weight each of them gets.
    pub starts: usize,
}

impl SecondRound {
    /// Families of a space of `families` that each network's second round trains.
    pub fn kept(&self, families: usize) -> usize {
        families.div_ceil(self.eta.max(1))
    }

    /// Candidates the second round trains per network at most.
    pub fn candidates(&self, config: &SearchConfig) -> usize {
        self.kept(config.space.families().len()) * config.space.l1.len() * self.starts
    }
}

/// Per network, the families its second round trains, best first: none where some candidate
/// (of `by_bracket`'s brackets, or of `closed`, the closed forms where they are known) already
/// scores at the round-off floor, else the best `1/eta` with a finite score, ties to the
/// earlier family.
pub(super) fn chosen_families(
    first: &ShardResult,
    by_bracket: &[Option<&BracketResult>],
    closed: Option<&[Vec<FrontEntry>]>,
    round: &SecondRound,
) -> Vec<Vec<usize>> {
    let families = first.config.space.families().len();
    (0..first.groups.len())
        .map(|g| {
            let floor = first.floors[g];
            let best_of = |f: usize| {
                by_bracket[g * families + f]
                    .iter()
                    .flat_map(|b| b.finalists.iter())
                    .map(|e| e.score)
                    .fold(f64::INFINITY, f64::min)
            };
            let scores: Vec<f64> = (0..families).map(best_of).collect();
            let closed_best = closed
                .and_then(|c| c.get(g))
                .into_iter()
                .flatten()
                .map(|e| e.score)
                .fold(f64::INFINITY, f64::min);
            if scores.iter().chain([&closed_best]).any(|&s| s <= floor) {
                return Vec::new();
            }
            let mut order: Vec<usize> = (0..families).filter(|&f| scores[f].is_finite()).collect();
            order.sort_by(|&a, &b| scores[a].total_cmp(&scores[b]).then(a.cmp(&b)));
            order.truncate(round.kept(families));
            order
        })
        .collect()
}

/// What the second round needs besides the configuration.
pub(super) struct RoundInputs<'a> {
    /// The search record (groups, floors).
    pub first: &'a ShardResult,
    /// Every network's search data.
    pub data: &'a [SearchData],
    /// The task's domain, for the trainer.
    pub domain: &'a Domain,
    /// Per network, its chosen families ([`chosen_families`]).
    pub chosen: &'a [Vec<usize>],
}

/// Runs the second round's brackets, family rank by family rank across the networks (each
/// network's best family first, as the first round goes family by family), skipping those
/// that would start once `tally` is out of time; `done` sees each finished one. Results are in
/// bracket order (the first-round bracket of the same family and network), with `false`
/// where some bracket was skipped.
pub(super) fn run_second_round(
    inputs: &RoundInputs<'_>,
    round: &SecondRound,
    tally: &Tally<'_>,
    done: &(dyn Fn(&BracketResult) + Sync),
) -> (Vec<BracketResult>, bool) {
    let config = &inputs.first.config;
    let families = config.space.families();
    let most = inputs.chosen.iter().map(Vec::len).max().unwrap_or(0);
    let order: Vec<(usize, usize)> = (0..most)
        .flat_map(|rank| {
            inputs
                .chosen
                .iter()
                .enumerate()
                .filter_map(move |(g, fs)| fs.get(rank).map(|&f| (g, f)))
        })
        .collect();
    let results: Vec<Option<BracketResult>> = order
        .par_iter()
        .map(|&(g, f)| {
            if tally.out_of_time() {
                return None;
            }
            let family = Family {
                starts: round.starts,
                ..families[f].clone()
            };
            let place = BracketPlace {
                group: g,
                family_index: f,
                family: &family,
                domain: inputs.domain,
                floor: inputs.first.floors[g],
                outputs: &inputs.first.groups[g],
                first_start: families[f].starts,
            };
            let result = BracketResult {
                bracket: g * families.len() + f,
                finalists: run_bracket(&inputs.data[g], &place, config, tally),
            };
            done(&result);
            Some(result)
        })
        .collect();
    let complete = results.iter().all(Option::is_some);
    let mut results: Vec<BracketResult> = results.into_iter().flatten().collect();
    results.sort_by_key(|r| r.bracket);
    (results, complete)
}

/// Adds the finalists of the second-round brackets `results` to their networks' `finalists`,
/// in bracket order.
pub(super) fn add_second_round(
    first: &ShardResult,
    finalists: &mut [Vec<FrontEntry>],
    results: &[BracketResult],
) {
    let families = first.config.space.families().len().max(1);
    let mut sorted: Vec<&BracketResult> = results.iter().collect();
    sorted.sort_by_key(|r| r.bracket);
    for r in sorted {
        if let Some(mine) = finalists.get_mut(r.bracket / families) {
            mine.extend(r.finalists.iter().cloned());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kept_rounds_up() {
        let round = SecondRound { eta: 3, starts: 2 };
        assert_eq!(round.kept(40), 14);
        assert_eq!(round.kept(3), 1);
        assert_eq!(round.kept(1), 1);
    }
}
