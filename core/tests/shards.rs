//! Shard files are untrusted input (issue 28, defects 4 and 8): a merge of crafted shards —
//! any shard index or count, bracket index, floor or header — returns an error naming the
//! problem, never panics, never allocates by a count it read, and never accepts a shard that
//! differs from the search it claims to belong to. And the merge of honest shards, written
//! out and read back, is the whole search's model bit for bit.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use eqln_core::data::BuiltinTask;
use eqln_core::model::Model;
use eqln_core::search::allocator::SecondRound;
use eqln_core::search::{merge, run_shard, search, Observer, SearchConfig, Shard, ShardResult};
use proptest::prelude::*;

/// A tiny search of Φ4 (two families per network, a few epochs), with or without the merge's
/// sibling seeds (refinement stays on).
fn config(sibling_seeds: bool) -> SearchConfig {
    let mut config = SearchConfig::standard()
        .with_json_patch(
            r#"{"space": {"unit_sets": [{"units": ["id", "sin", "mul"], "shapes": [[1, 1], [2, 1]]}],
                "l1": [0.00004], "starts": 1}, "epochs": 20, "polish_iterations": [5],
                "term_attempts": 1}"#,
        )
        .unwrap();
    config.sibling_seeds = sibling_seeds;
    config
}

const QUIET: Observer<'static> = Observer {
    search: &|_| {},
    training: &|_| {},
    checkpoint: None,
    stop: None,
};

/// The shards of `config`'s search of Φ4, cut `count` ways.
fn shards(config: &SearchConfig, count: usize) -> Vec<ShardResult> {
    let task = BuiltinTask::Phi4.task();
    (0..count)
        .map(|k| run_shard(&task, config, &[], Shard { index: k, count }, &QUIET).unwrap())
        .collect()
}

/// Two shards of the tiny search without sibling seeds.
fn two_shards() -> Vec<ShardResult> {
    shards(&config(false), 2)
}

/// Per network, the lowest validation score on its front, scores below the round-off floor
/// counted as the floor (as the front counts them).
fn best_scores(model: &Model) -> Vec<f64> {
    let record = model.search_record().unwrap();
    record
        .networks
        .iter()
        .map(|n| {
            n.front
                .iter()
                .map(|e| e.score.max(n.floor))
                .fold(f64::INFINITY, f64::min)
        })
        .collect()
}

/// Per network, how many finalists competed for its front.
fn finalists(model: &Model) -> Vec<usize> {
    let record = model.search_record().unwrap();
    record.networks.iter().map(|n| n.finalists).collect()
}

#[test]
fn shards_written_out_and_read_back_merge_to_the_whole_search_bit_for_bit() {
    let config = config(true);
    let whole = search(&BuiltinTask::Phi4.task(), &config, &[], &QUIET).unwrap();
    let read: Vec<ShardResult> = shards(&config, 3)
        .iter()
        .map(|s| serde_json::from_str(&serde_json::to_string(s).unwrap()).unwrap())
        .collect();
    assert_eq!(merge(&read).unwrap().to_json(), whole.to_json());
}

#[test]
fn the_sibling_seeds_only_add_finalists_and_never_lose_the_best_score() {
    // Refinement off in both, so that the finalists differ by the seeds alone.
    let alone = |seeds: bool| {
        let mut c = config(seeds);
        c.refine_candidates = 0;
        c.multiply_candidates = 0;
        merge(&shards(&c, 2)).unwrap()
    };
    let (without, with) = (alone(false), alone(true));
    let (more, fewer) = (finalists(&with), finalists(&without));
    assert_eq!(more.len(), 3, "Φ4's three networks");
    assert!(
        more.iter().zip(&fewer).all(|(w, o)| w >= o),
        "{more:?} against {fewer:?}"
    );
    assert!(
        more.iter().sum::<usize>() > fewer.iter().sum(),
        "no seed was added: {more:?}"
    );
    for (w, o) in best_scores(&with).iter().zip(best_scores(&without)) {
        assert!(
            *w <= o,
            "the best score got worse with the seeds: {w:e} against {o:e}"
        );
    }
}

#[test]
fn the_second_round_adds_finalists_and_merges_to_the_whole_search_bit_for_bit() {
    // No closed forms, refinement or seeds, so that no network reaches the round-off floor
    // before the round and the finalists differ by the round alone.
    let mut with = config(false);
    with.polynomial_degree = 0;
    with.refine_candidates = 0;
    with.multiply_candidates = 0;
    with.second_round = Some(SecondRound { eta: 2, starts: 1 });
    let whole = search(&BuiltinTask::Phi4.task(), &with, &[], &QUIET).unwrap();
    let merged = merge(&shards(&with, 2)).unwrap();
    assert_eq!(merged.to_json(), whole.to_json());
    let mut without = with.clone();
    without.second_round = None;
    let first_only = merge(&shards(&without, 2)).unwrap();
    let (more, fewer) = (finalists(&whole), finalists(&first_only));
    assert!(
        more.iter().sum::<usize>() > fewer.iter().sum(),
        "the second round added nothing: {more:?} against {fewer:?}"
    );
    for (w, o) in best_scores(&whole).iter().zip(best_scores(&first_only)) {
        assert!(
            *w <= o,
            "the second round lost the best score: {w:e} against {o:e}"
        );
    }
}

/// One way to tamper with a shard.
#[derive(Clone, Debug)]
enum Tamper {
    Index(usize),
    Count(usize),
    Bracket(usize, usize),
    Floor(usize, f64),
    Task(String),
    Demo(f64),
    Drop(usize),
}

fn tamper() -> impl Strategy<Value = (usize, Tamper)> {
    let huge = prop_oneof![
        0..8usize,
        Just(usize::MAX),
        Just(1usize << 60),
        Just(1usize << 63),
        any::<usize>()
    ];
    let which = prop_oneof![
        huge.clone().prop_map(Tamper::Index),
        huge.clone().prop_map(Tamper::Count),
        (0..4usize, huge).prop_map(|(i, b)| Tamper::Bracket(i, b)),
        (0..4usize, any::<f64>()).prop_map(|(i, f)| Tamper::Floor(i, f)),
        "[a-z\u{1b}\u{202e}]{1,8}".prop_map(Tamper::Task),
        (-1.0..1.0f64).prop_map(Tamper::Demo),
        (0..4usize).prop_map(Tamper::Drop),
    ];
    (0..2usize, which)
}

/// Applies `t` to `s`; whether it changed anything.
fn apply(s: &mut ShardResult, t: &Tamper) -> bool {
    let before = s.clone();
    match t {
        Tamper::Index(k) => s.shard[0] = *k,
        Tamper::Count(n) => s.shard[1] = *n,
        Tamper::Bracket(i, b) => {
            if let Some(x) = s.brackets.get_mut(*i) {
                x.bracket = *b;
            }
        }
        Tamper::Floor(i, f) => {
            if let Some(x) = s.floors.get_mut(*i) {
                *x = *f;
            }
        }
        Tamper::Task(name) => s.header.task = name.clone(),
        Tamper::Demo(dv) => {
            if let Some(v) = s.demos.first_mut().and_then(|d| d.values.get_mut(0)) {
                *v += dv;
            }
        }
        Tamper::Drop(i) => {
            if *i < s.brackets.len() {
                s.brackets.remove(*i);
            }
        }
    }
    *s != before
}

#[test]
fn untouched_shards_merge_and_the_order_of_files_does_not_matter() {
    let shards = two_shards();
    let a = merge(&shards).unwrap();
    let reversed: Vec<ShardResult> = shards.iter().rev().cloned().collect();
    assert_eq!(merge(&reversed).unwrap(), a);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Any tampering with one shard makes the merge refuse (or, for a change the merge does
    /// not read, changes nothing); it never panics.
    #[test]
    fn a_tampered_shard_is_refused_without_panicking((k, t) in tamper()) {
        // Built once per thread: a merge runs the refinement, too slow to repeat per case.
        thread_local! {
            static SHARDS: (Vec<ShardResult>, Model) = {
                let shards = two_shards();
                let model = merge(&shards).unwrap();
                (shards, model)
            };
        }
        let (mut shards, model) = SHARDS.with(|(s, m)| (s.clone(), m.clone()));
        if !apply(&mut shards[k], &t) {
            return Ok(());
        }
        match std::panic::catch_unwind(|| merge(&shards)) {
            Err(_) => prop_assert!(false, "merge panicked on {t:?}"),
            Ok(Ok(m)) => prop_assert!(false, "a tampered shard ({t:?}) merged: {}", m == model),
            Ok(Err(e)) => {
                let text = e.to_string();
                prop_assert!(text.starts_with("search shards do not fit together"), "{text}");
                prop_assert!(!text.contains('\u{1b}'), "{text}");
            }
        }
    }
}
