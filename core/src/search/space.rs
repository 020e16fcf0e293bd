//! The candidate space of the search: unit sets, depths, widths and L1 weights, and how it is
//! cut into brackets.
//!
//! A *family* is a unit set at a depth and width (every hidden layer has `width` units of each
//! kind in the set). A *bracket* is one family for one network of the model; inside it the
//! L1 weights × starts compete by successive halving. Brackets never look at each other, so
//! a share of them can run anywhere and the merged result is the same as one run (the shard
//! of bracket `b` is `b mod N`).

use serde::{Deserialize, Serialize};

use crate::units::{UnitCounts, UnitKind};

/// The space the search covers; see docs/training.md for why each default is what it is.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SearchSpace {
    /// Unit sets, each with the shapes it is tried at.
    pub unit_sets: Vec<UnitSet>,
    /// L1 weights of phase 2.
    pub l1: Vec<f64>,
    /// Independent starts per family and L1 weight.
    pub starts: usize,
}

/// A set of unit kinds and the network shapes it is tried at.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UnitSet {
    /// Unit names (`id`, `sin`, `cos`, `sigmoid`, `mul`, `sech`, `exp`, `square`, `div`,
    /// `gauss`, `tanh`).
    pub units: Vec<String>,
    /// `[depth, width]` pairs: hidden layers, and units of each kind per layer.
    pub shapes: Vec<[usize; 2]>,
    /// Starts per shape and L1 weight, if not the space's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub starts: Option<usize>,
    /// Give every hidden layer at least one identity unit per network input, so that each
    /// input can reach every layer unchanged (see [`Family::pass_through`]).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub pass_through: bool,
}

impl UnitSet {
    /// The set `units` at every shape of `shapes`, with the space's starts.
    pub fn new(units: &[&str], shapes: &[[usize; 2]]) -> UnitSet {
        UnitSet {
            units: units.iter().map(|s| s.to_string()).collect(),
            shapes: shapes.to_vec(),
            starts: None,
            pass_through: false,
        }
    }

    /// The set with pass-through identity units ([`Family::pass_through`]).
    pub fn with_pass_through(mut self) -> UnitSet {
        self.pass_through = true;
        self
    }

    /// The set with its own number of starts.
    pub fn with_starts(mut self, starts: usize) -> UnitSet {
        self.starts = Some(starts);
        self
    }
}

/// One unit set at one depth and width.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Family {
    /// The unit kinds of every layer, by name, in canonical order.
    pub units: Vec<String>,
    /// Hidden layers.
    pub depth: usize,
    /// Units of each kind per layer.
    pub width: usize,
    /// Starts per L1 weight.
    pub starts: usize,
    /// Every hidden layer has `max(width, inputs)` identity units instead of `width`.
    ///
    /// An identity unit is the only way an input reaches a later layer unchanged, and one of
    /// them carries one linear form. With `width` 1 a deep network cannot multiply a
    /// second-layer result by an input while a third input also passes (γ₁·bell(s·γ₂ + γ₃)
    /// needs γ₁ and γ₃ beside the product s·γ₂). One identity unit per input removes that
    /// bottleneck for any law; it adds nothing at depth 1, where the output layer is linear.
    #[serde(default)]
    pub pass_through: bool,
}

impl Family {
    /// The hidden layers of a network of this family with `inputs` inputs.
    pub fn hidden(&self, inputs: usize) -> Vec<UnitCounts> {
        let mut c = UnitCounts::default();
        for name in &self.units {
            if let Some(kind) = UnitKind::from_name(name) {
                *c.get_mut(kind) = self.width;
            }
        }
        if self.pass_through && c.id > 0 {
            c.id = c.id.max(inputs);
        }
        vec![c; self.depth]
    }

    /// `width×{id, sin, …}×depth`, as in reports, with `, pass-through` if it has them.
    pub fn label(&self) -> String {
        format!(
            "{}×{{{}}}×{}{}",
            self.width,
            self.units.join(", "),
            self.depth,
            if self.pass_through {
                ", pass-through"
            } else {
                ""
            }
        )
    }
}

/// Why a search space cannot be used.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BadSpace(pub String);

/// Most unit sets of a search space (the standard space has 6).
pub const MAX_UNIT_SETS: usize = 64;
/// Most L1 weights of a search space (the standard space has 4).
pub const MAX_L1_WEIGHTS: usize = 16;
/// Most unit names in one unit set (the library has 10 kinds; repeats are pointless).
pub const MAX_UNITS_PER_SET: usize = 16;
/// Most shapes of one unit set (depth and width 1 to 8 give 64).
pub const MAX_SHAPES_PER_SET: usize = 64;

impl SearchSpace {
    /// Every family, unit set by unit set, shape by shape.
    pub fn families(&self) -> Vec<Family> {
        let mut out = Vec::new();
        for set in &self.unit_sets {
            // Canonical order, so that equal sets written differently are one family.
            let units: Vec<String> = UnitKind::ALL
                .iter()
                .filter(|k| set.units.iter().any(|n| n == k.name()))
                .map(|k| k.name().to_string())
                .collect();
            for &[depth, width] in &set.shapes {
                out.push(Family {
                    units: units.clone(),
                    depth,
                    width,
                    starts: set.starts.unwrap_or(self.starts),
                    pass_through: set.pass_through,
                });
            }
        }
        out
    }

    /// Every unit set with `starts` starts (`--restarts`).
    pub fn with_starts(mut self, starts: usize) -> SearchSpace {
        self.starts = starts;
        for set in &mut self.unit_sets {
            set.starts = None;
        }
        self
    }

    /// The same unit sets, each tried at `shapes` only (`--layers`, `--units`).
    pub fn with_shapes(mut self, shapes: &[[usize; 2]]) -> SearchSpace {
        for set in &mut self.unit_sets {
            set.shapes = shapes.to_vec();
        }
        self
    }

    /// Candidates of the bracket of `family`.
    pub fn per_bracket(&self, family: &Family) -> usize {
        self.l1.len() * family.starts
    }

    /// Fewest candidates of any bracket.
    pub fn smallest_bracket(&self) -> usize {
        self.families()
            .iter()
            .map(|f| self.per_bracket(f))
            .min()
            .unwrap_or(0)
    }

    /// Checks the space: known unit names, no empty set, sensible shapes, finite L1 weights.
    pub fn check(&self) -> Result<(), BadSpace> {
        let bad = |s: String| Err(BadSpace(s));
        if self.unit_sets.is_empty() || self.l1.is_empty() {
            return bad("unit_sets and l1 each need at least one entry".into());
        }
        if self.unit_sets.len() > MAX_UNIT_SETS || self.l1.len() > MAX_L1_WEIGHTS {
            return bad(format!(
                "{} unit sets and {} L1 weights: at most {MAX_UNIT_SETS} and {MAX_L1_WEIGHTS}",
                self.unit_sets.len(),
                self.l1.len()
            ));
        }
        for (i, set) in self.unit_sets.iter().enumerate() {
            if set.units.is_empty() || set.shapes.is_empty() {
                return bad(format!("unit_sets[{i}] needs units and shapes"));
            }
            if set.units.len() > MAX_UNITS_PER_SET || set.shapes.len() > MAX_SHAPES_PER_SET {
                return bad(format!(
                    "unit_sets[{i}]: at most {MAX_UNITS_PER_SET} units and {MAX_SHAPES_PER_SET} shapes"
                ));
            }
            for name in &set.units {
                if UnitKind::from_name(name).is_none() {
                    return bad(format!(
                        "unit_sets[{i}]: unknown unit `{}`",
                        crate::names::shown(name)
                    ));
                }
            }
            for (j, &[depth, width]) in set.shapes.iter().enumerate() {
                if !(1..=8).contains(&depth) || !(1..=8).contains(&width) {
                    return bad(format!(
                        "unit_sets[{i}].shapes[{j}] = [{depth}, {width}]: depth and width must be 1 to 8"
                    ));
                }
            }
        }
        if let Some(v) = self.l1.iter().find(|v| !(v.is_finite() && **v >= 0.0)) {
            return bad(format!("l1 weight {v} is not a non-negative number"));
        }
        let starts = self
            .unit_sets
            .iter()
            .filter_map(|u| u.starts)
            .chain([self.starts]);
        for n in starts {
            if n == 0 || n > 256 {
                return bad(format!("starts = {n} must be 1 to 256"));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn families_in_canonical_order() {
        let space = SearchSpace {
            unit_sets: vec![
                UnitSet::new(&["mul", "id", "sin"], &[[1, 1], [2, 2]]),
                UnitSet::new(&["gauss", "id"], &[[3, 1]]),
            ],
            l1: vec![0.0, 4e-5],
            starts: 3,
        };
        assert!(space.check().is_ok());
        assert_eq!(space.smallest_bracket(), 6);
        let f = space.families();
        assert_eq!(f.len(), 3);
        assert_eq!(f[0].units, vec!["id", "sin", "mul"]);
        assert_eq!(f[1].hidden(2).len(), 2);
        assert_eq!(f[1].hidden(2)[0].mul, 2);
        assert_eq!(f[1].hidden(2)[0].cos, 0);
        assert_eq!(f[2].hidden(2)[2].gauss, 1);
        assert_eq!(space.per_bracket(&f[0]), 6);
        let more = SearchSpace {
            unit_sets: vec![space.unit_sets[0].clone().with_starts(5)],
            ..space.clone()
        };
        assert_eq!(more.families()[0].starts, 5);
        assert_eq!(more.smallest_bracket(), 10);
        assert_eq!(more.clone().with_starts(2).families()[0].starts, 2);
        assert_eq!(f[0].label(), "1×{id, sin, mul}×1");
        assert_eq!(f[0].starts, 3);
        let one = space.with_shapes(&[[2, 1]]);
        assert_eq!(one.families().len(), 2);
    }

    #[test]
    fn pass_through_gives_one_identity_unit_per_input() {
        let set = UnitSet::new(&["id", "mul", "gauss"], &[[3, 1], [2, 5]]).with_pass_through();
        let space = SearchSpace {
            unit_sets: vec![set.clone()],
            l1: vec![0.0],
            starts: 1,
        };
        let f = space.families();
        assert!(f.iter().all(|f| f.pass_through));
        let layers = f[0].hidden(4);
        assert_eq!(layers.len(), 3);
        assert!(layers
            .iter()
            .all(|c| c.id == 4 && c.mul == 1 && c.gauss == 1));
        // Never fewer identity units than the width asks for.
        assert_eq!(f[1].hidden(4)[0].id, 5);
        assert_eq!(f[0].label(), "1×{id, mul, gauss}×3, pass-through");
        // A set without identity units gets none.
        let no_id = SearchSpace {
            unit_sets: vec![UnitSet::new(&["mul"], &[[2, 1]]).with_pass_through()],
            ..space.clone()
        };
        assert_eq!(no_id.families()[0].hidden(4)[0].id, 0);
        // Written only when set, and read back.
        let text = serde_json::to_string(&set).unwrap();
        assert!(text.contains("\"pass_through\":true"));
        assert_eq!(serde_json::from_str::<UnitSet>(&text).unwrap(), set);
        let plain = serde_json::to_string(&UnitSet::new(&["id"], &[[1, 1]])).unwrap();
        assert!(!plain.contains("pass_through"));
    }

    #[test]
    fn bad_spaces_are_refused() {
        let good = SearchSpace {
            unit_sets: vec![UnitSet::new(&["id"], &[[1, 1]])],
            l1: vec![0.0],
            starts: 1,
        };
        let mut s = good.clone();
        s.unit_sets[0].units[0] = "relu".into();
        assert!(s.check().unwrap_err().0.contains("relu"));
        let mut s = good.clone();
        s.unit_sets[0].shapes[0] = [0, 1];
        assert!(s.check().is_err());
        let mut s = good.clone();
        s.unit_sets[0].shapes.clear();
        assert!(s.check().is_err());
        let mut s = good.clone();
        s.l1[0] = f64::NAN;
        assert!(s.check().is_err());
        let mut s = good;
        s.starts = 0;
        assert!(s.check().is_err());
    }
}
