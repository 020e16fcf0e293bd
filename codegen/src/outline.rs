//! The outline both backends walk: the functions a model compiles to by derivative order, how
//! each is named and the sentence that documents a derivative, and every name derived from the
//! model's function name (what the name check reserves).

/// One derivative order of the generated functions: the function itself, its first or its
/// second time derivative.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Order {
    /// Appended to a function's name: `traj`, `traj_dt`, `traj_dt2`.
    pub suffix: &'static str,
    /// The direct function as messages name it without the user's name: `traj`, `traj_dt`, ….
    pub generic: &'static str,
    /// The partially evaluated function: `eval`, `eval_dt`, `eval_dt2`.
    pub eval: &'static str,
    /// How a derivative's doc sentence starts (empty for order 0).
    derivative: &'static str,
}

/// The orders, by index: what `plan.direct[k]` and `plan.staged[k]` compute.
pub const ORDERS: [Order; 3] = [
    Order {
        suffix: "",
        generic: "traj",
        eval: "eval",
        derivative: "",
    },
    Order {
        suffix: "_dt",
        generic: "traj_dt",
        eval: "eval_dt",
        derivative: "First time derivative of",
    },
    Order {
        suffix: "_dt2",
        generic: "traj_dt2",
        eval: "eval_dt2",
        derivative: "Second time derivative of",
    },
];

impl Order {
    /// The direct function's name for the model function `name`.
    pub fn direct(&self, name: &str) -> String {
        format!("{name}{}", self.suffix)
    }

    /// The doc sentence of this derivative of `of` (as the language writes a reference to
    /// it), or `None` for order 0, whose doc is the model's own.
    pub fn derivative_doc(&self, of: &str) -> Option<String> {
        (!self.derivative.is_empty()).then(|| {
            format!(
                "{} {of} (exact, by symbolic differentiation).",
                self.derivative
            )
        })
    }
}

/// Every suffix the backends append to the model's function name: the direct functions and
/// the C state type, `init` and `eval`s, the constant tables and the domain check (the Rust
/// struct's name is derived by capitalising instead).
pub const DERIVED_SUFFIXES: [&str; 13] = [
    "",
    "_dt",
    "_dt2",
    "_state",
    "_init",
    "_eval",
    "_eval_dt",
    "_eval_dt2",
    "_training_box",
    "_feature_box",
    "_time",
    "_workspace",
    "_in_training_domain",
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_order_s_names_are_reserved() {
        for o in ORDERS {
            assert!(DERIVED_SUFFIXES.contains(&o.suffix));
            assert_eq!(o.direct("traj"), o.generic);
            assert_eq!(o.eval, format!("eval{}", o.suffix));
            let eval = format!("_{}", o.eval);
            assert!(DERIVED_SUFFIXES.contains(&eval.as_str()), "{eval}");
        }
        assert_eq!(ORDERS[0].derivative_doc("traj"), None);
        assert_eq!(
            ORDERS[2].derivative_doc("traj").as_deref(),
            Some("Second time derivative of traj (exact, by symbolic differentiation).")
        );
    }
}
