//! The rule that generates the `default` search's candidate space from the unit library, in
//! place of the menu of unit sets each added for one task ([`crate::search::SearchConfig`];
//! docs/training.md, "The candidate space").
//!
//! Every unit set holds the two *carriers*, `id` (a linear form passes on) and `mul` (two
//! linear forms multiply), and one *group* of the library's other trainable kinds (or, in the
//! rule with pairs that was measured first, two); two more sets are the paper's six units
//! (§3.2) and every trainable kind at once. The one-group sets are tried at every shape of one
//! list, with pass-through identity units wherever a network has more than one hidden layer;
//! the two-group sets at its one-layer shapes; the paper's and the whole library's at its
//! shapes of at most [`MIXED_DEPTH`] layers, without pass-through. Every family gets the same
//! L1 weights and, in the standard rule, the same training cost: a family's starts fall as its
//! parameters grow ([`Starts::EqualCost`]). Which family fits is left to the allocator
//! ([`super::allocator`]) and the demonstrations.

use super::config::PAPER_UNITS;
use super::space::{Family, SearchSpace, UnitSet};
use crate::network::Architecture;
use crate::units::UnitKind;

/// Most hidden layers of the paper's set and of the whole library's (the pairs of groups have
/// one).
///
/// A layer of the whole library has 12 outputs and 14 linear forms: at three layers with
/// pass-through a network of two inputs has about 420 parameters, four times the largest
/// one-group family, and Levenberg–Marquardt's cost grows with their square (a first run of
/// the rule without this limit spent minutes of the toy task's search refining such
/// networks). Deeper mixtures are left to the one-group sets and the products refinement adds.
pub const MIXED_DEPTH: usize = 2;

/// The parameters of the rule; [`SpaceRule::standard`] is the one the `default` search uses.
#[derive(Clone, Debug, PartialEq)]
pub struct SpaceRule {
    /// Units of every set.
    pub carriers: Vec<UnitKind>,
    /// The groups: each set is the carriers and one group.
    pub groups: Vec<Vec<UnitKind>>,
    /// `[depth, width]` pairs every set is tried at.
    pub shapes: Vec<[usize; 2]>,
    /// L1 weights of every family.
    pub l1: Vec<f64>,
    /// Starts per family and L1 weight.
    pub starts: Starts,
    /// Whether the carriers are also tried with each pair of groups (at depth 1).
    pub pairs: bool,
}

/// How many starts each family of a rule gets per L1 weight.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Starts {
    /// The same number for every family.
    Each(usize),
    /// The same training cost for every family: `parameters / p` starts (rounded, at least
    /// one) for a family of `p` parameters in a network of [`REFERENCE_INPUTS`] inputs and one
    /// output. Adam's cost per epoch grows with the parameters, so each family gets about
    /// `parameters` parameter-starts: a small family many starts, the whole library one.
    EqualCost {
        /// Parameter-starts per family and L1 weight.
        parameters: usize,
    },
}

/// Inputs of the network [`Starts::EqualCost`] counts a family's parameters in: two task
/// parameters and time (the rule is fixed before the demonstrations are read).
pub const REFERENCE_INPUTS: usize = 3;

/// Parameter-starts per family and L1 weight of [`SpaceRule::standard`]: the menu's Adam cost
/// spread over the rule's families. The menu ([`crate::search::SearchConfig::menu`]) trains
/// 19 280 parameter-starts in a network of [`REFERENCE_INPUTS`] inputs; over the rule's 38
/// families and 4 weights that is 126.8 each. The first value tried; no other was run.
pub const EQUAL_COST_PARAMETERS: usize = 127;

impl SpaceRule {
    /// The rule of the `default` search (`SearchConfig::standard`): the carriers `id` and
    /// `mul`; one group per trainable kind of the library but `sin` and `cos`, which are one
    /// group (a sinusoid of any phase is their sum); depth 1 at widths 1 and 2, depths 2 and
    /// 3 at width 1; the L1 weights 0, 4e-6, 4e-5 and 4e-4 (docs/training.md); no pairs of
    /// groups; every family the same training cost ([`Starts::EqualCost`] at
    /// [`EQUAL_COST_PARAMETERS`]).
    pub fn standard() -> SpaceRule {
        use UnitKind::*;
        SpaceRule {
            carriers: vec![Id, Mul],
            groups: vec![
                vec![Sin, Cos],
                vec![Sigmoid],
                vec![Sech],
                vec![Tanh],
                vec![Exp],
                vec![Square],
                vec![Gauss],
                vec![Div],
            ],
            shapes: vec![[1, 1], [1, 2], [2, 1], [3, 1]],
            l1: vec![0.0, 4e-6, 4e-5, 4e-4],
            starts: Starts::EqualCost {
                parameters: EQUAL_COST_PARAMETERS,
            },
            pairs: false,
        }
    }

    /// The first rule measured (`SearchConfig::pairs`, not adopted): [`SpaceRule::standard`]'s
    /// groups, shapes and weights with the pairs of groups, one start per family and weight.
    pub fn pairs() -> SpaceRule {
        SpaceRule {
            starts: Starts::Each(1),
            pairs: true,
            ..SpaceRule::standard()
        }
    }

    /// The space the rule generates, in this order (the order a time budget takes them in):
    /// the paper's six units at the shapes of at most [`MIXED_DEPTH`] layers; the carriers
    /// with each group at every shape, with pass-through identity units where a network has
    /// more than one hidden layer; the carriers with each pair of groups at the shapes of one
    /// layer; the carriers with every group at most [`MIXED_DEPTH`] layers deep. No set of
    /// several groups has pass-through units.
    pub fn space(&self) -> SearchSpace {
        let names = |kinds: &mut dyn Iterator<Item = &UnitKind>| -> Vec<String> {
            kinds.map(|k| k.name().to_string()).collect()
        };
        let carriers = names(&mut self.carriers.iter());
        let (shallow, deep): (Vec<[usize; 2]>, Vec<[usize; 2]>) =
            self.shapes.iter().partition(|s| s[0] == 1);
        let mixed: Vec<[usize; 2]> = self
            .shapes
            .iter()
            .filter(|s| s[0] <= MIXED_DEPTH)
            .copied()
            .collect();
        let mut unit_sets = Vec::new();
        let starts = self.starts;
        let mut add = |units: Vec<String>, shapes: &[[usize; 2]], pass_through: bool| {
            let units: Vec<&str> = units.iter().map(String::as_str).collect();
            let set = |shapes: &[[usize; 2]]| {
                let set = UnitSet::new(&units, shapes);
                if pass_through {
                    set.with_pass_through()
                } else {
                    set
                }
            };
            match starts {
                Starts::Each(_) if !shapes.is_empty() => unit_sets.push(set(shapes)),
                Starts::Each(_) => {}
                Starts::EqualCost { parameters } => {
                    for &[depth, width] in shapes {
                        let family = Family {
                            units: units.iter().map(|u| u.to_string()).collect(),
                            depth,
                            width,
                            starts: 1,
                            pass_through,
                        };
                        let n = (parameters as f64 / reference_parameters(&family) as f64).round();
                        unit_sets.push(set(&[[depth, width]]).with_starts((n as usize).max(1)));
                    }
                }
            }
        };
        let paper: Vec<String> = PAPER_UNITS.iter().map(|s| s.to_string()).collect();
        add(paper, &mixed, false);
        for g in &self.groups {
            let units = [carriers.clone(), names(&mut g.iter())].concat();
            add(units.clone(), &shallow, false);
            add(units, &deep, true);
        }
        for (i, a) in self.groups.iter().enumerate().filter(|_| self.pairs) {
            for b in &self.groups[i + 1..] {
                let units = [carriers.clone(), names(&mut a.iter().chain(b))].concat();
                add(units, &shallow, false);
            }
        }
        let all = [carriers.clone(), names(&mut self.groups.iter().flatten())].concat();
        add(all, &mixed, false);
        SearchSpace {
            unit_sets,
            l1: self.l1.clone(),
            starts: match self.starts {
                Starts::Each(n) => n,
                Starts::EqualCost { .. } => 1,
            },
        }
    }
}

/// Parameters of a network of `family` with [`REFERENCE_INPUTS`] inputs and one output.
fn reference_parameters(family: &Family) -> usize {
    Architecture {
        inputs: REFERENCE_INPUTS,
        hidden: family.hidden(REFERENCE_INPUTS),
        outputs: 1,
    }
    .parameter_count()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rule_with_pairs_gives_every_group_at_every_shape() {
        let space = SpaceRule::pairs().space();
        assert!(space.check().is_ok());
        let families = space.families();
        // 8 groups at 4 shapes, their 28 pairs at 2, the paper's set and the whole library
        // at 3.
        assert_eq!(families.len(), 8 * 4 + 28 * 2 + 2 * 3);
        assert!(families.iter().all(|f| f.starts == 1));
        for f in &families {
            let groups = f.units.len() - 2 - usize::from(f.units.iter().any(|u| u == "cos"));
            assert_eq!(f.pass_through, f.depth > 1 && groups == 1, "{}", f.label());
            let most = match groups {
                1 => 3,
                2 => 1,
                _ => MIXED_DEPTH,
            };
            assert!(f.depth <= most, "{}", f.label());
        }
        for f in &families {
            assert!(f.units.iter().any(|u| u == "id") && f.units.iter().any(|u| u == "mul"));
        }
        let labels: Vec<String> = families.iter().map(|f| f.label()).collect();
        for want in [
            "1×{id, sin, cos, mul}×1",
            "2×{id, sin, cos, mul}×1",
            "1×{id, mul, gauss}×3, pass-through",
            "1×{id, sin, cos, sigmoid, mul, sech}×2",
            "2×{id, sin, cos, sigmoid, mul}×1",
            "1×{id, mul, exp, gauss}×1",
            "1×{id, sin, cos, sigmoid, mul, sech, tanh, exp, square, div, gauss}×1",
        ] {
            assert!(labels.iter().any(|l| l == want), "{want} not in {labels:?}");
        }
        // Every trainable kind of the library is in some set; the reciprocal (closed forms
        // only) is in none.
        for kind in UnitKind::ALL {
            let used = families
                .iter()
                .any(|f| f.units.iter().any(|u| u == kind.name()));
            assert_eq!(used, kind != UnitKind::Recip, "{}", kind.name());
        }
    }

    #[test]
    fn the_equal_cost_rule_gives_small_families_more_starts() {
        let parameters = EQUAL_COST_PARAMETERS;
        let space = SpaceRule::standard().space();
        assert!(space.check().is_ok());
        let families = space.families();
        // 8 groups at 4 shapes, the paper's set and the whole library at 3; no pairs.
        assert_eq!(families.len(), 8 * 4 + 2 * 3);
        for f in &families {
            let p = reference_parameters(f);
            let spent = (p * f.starts) as f64;
            // Within half a start of the budget, or one start for a family larger than it.
            assert!(
                (spent - parameters as f64).abs() <= p as f64 / 2.0 + 1e-9
                    || (f.starts == 1 && p > parameters),
                "{}: {} starts of {p} parameters",
                f.label(),
                f.starts
            );
        }
        let starts = |label: &str| {
            families
                .iter()
                .find(|f| f.label() == label)
                .map(|f| f.starts)
        };
        assert_eq!(starts("1×{id, sin, cos, sigmoid, mul, sech}×1"), Some(4));
        assert_eq!(starts("1×{id, mul, gauss}×1"), Some(6));
        assert_eq!(
            starts("1×{id, sin, cos, sigmoid, mul, sech, tanh, exp, square, div, gauss}×2"),
            Some(1)
        );
    }
}
