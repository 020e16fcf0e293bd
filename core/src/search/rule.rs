//! The rule that generates a candidate space from the unit library, in place of a menu of
//! unit sets each added for one task ([`crate::search::SearchConfig::generated`];
//! docs/training.md, "The candidate space").
//!
//! Every unit set holds the two *carriers*, `id` (a linear form passes on) and `mul` (two
//! linear forms multiply), and one or two *groups* of the library's other trainable kinds; two
//! more sets are the paper's six units (§3.2) and every trainable kind at once. The one-group
//! sets are tried at every shape of one list, with pass-through identity units wherever a
//! network has more than one hidden layer; the two-group sets at its one-layer shapes; the
//! paper's and the whole library's at its shapes of at most [`MIXED_DEPTH`] layers, without
//! pass-through. Every family gets the same starts and L1 weights. Which family fits is left
//! to the allocator ([`super::allocator`]) and the demonstrations.

use super::config::PAPER_UNITS;
use super::space::{SearchSpace, UnitSet};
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

/// The parameters of the rule; [`SpaceRule::standard`] is the one `SearchConfig::generated` uses.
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
    pub starts: usize,
}

impl SpaceRule {
    /// The rule of `SearchConfig::generated`: the carriers `id` and `mul`; one group per
    /// trainable kind of the library but `sin` and `cos`, which are one group (a sinusoid of
    /// any phase is their sum); depth 1 at widths 1 and 2, depths 2 and 3 at width 1; the L1 weights 0,
    /// 4e-6, 4e-5 and 4e-4 (docs/training.md); one start per family and weight, since the
    /// allocator's second round gives the leading families more.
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
            starts: 1,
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
        let mut add = |units: Vec<String>, shapes: &[[usize; 2]], pass_through: bool| {
            if !shapes.is_empty() {
                let units: Vec<&str> = units.iter().map(String::as_str).collect();
                let set = UnitSet::new(&units, shapes);
                unit_sets.push(if pass_through {
                    set.with_pass_through()
                } else {
                    set
                });
            }
        };
        let paper: Vec<String> = PAPER_UNITS.iter().map(|s| s.to_string()).collect();
        add(paper, &mixed, false);
        for g in &self.groups {
            let units = [carriers.clone(), names(&mut g.iter())].concat();
            add(units.clone(), &shallow, false);
            add(units, &deep, true);
        }
        for (i, a) in self.groups.iter().enumerate() {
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
            starts: self.starts,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_standard_rule_gives_every_group_at_every_shape() {
        let space = SpaceRule::standard().space();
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
}
