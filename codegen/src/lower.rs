//! One statement of a [`Function`](crate::schedule::Function) as the operations the generated
//! code performs, in their order: the only place that decides how a sum or a product is spelt
//! out. The Rust and C printers render a [`Lowered`] statement in their syntax and the
//! in-process evaluator ([`crate::eval`]) computes it, so all three perform the same operations
//! in the same order by construction.

use eqln_core::expr::Func;

use crate::schedule::{Op, Operand};

/// A statement as generated code computes it.
#[derive(Clone, Debug, PartialEq)]
pub enum Lowered {
    /// `first op₁ term₁ op₂ term₂ …`, evaluated left to right.
    Chain {
        /// The first term.
        first: Term,
        /// Every further term with the operation that joins it to the running value.
        rest: Vec<(Join, Term)>,
    },
    /// `f(a)`.
    Call(Func, Operand),
}

/// How a term joins the running value of a [`Lowered::Chain`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Join {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
}

/// `[-][coefficient *] operand`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Term {
    /// Negated (only the first term of a sum is; later ones subtract).
    pub negated: bool,
    /// A positive literal multiplying the operand (none for a coefficient of ±1).
    pub coefficient: Option<f64>,
    /// What is read.
    pub operand: Operand,
}

impl Term {
    fn plain(operand: Operand) -> Term {
        Term {
            negated: false,
            coefficient: None,
            operand,
        }
    }
}

/// `op` as the operations printed code performs.
///
/// A sum starts with its constant (left out when zero, unless the sum has no terms), then
/// adds or subtracts each term `|c|·a` (`a` alone when `|c| = 1`); a sum without a constant
/// starts with its first term, negated if its coefficient is negative. A product multiplies
/// its factors left to right, each repeated by its power; an empty product is `1`.
pub fn lower(op: &Op) -> Lowered {
    let mut terms: Vec<(Join, Term)> = Vec::new();
    match op {
        Op::Sum(constant, sum) => {
            if *constant != 0.0 || sum.is_empty() {
                terms.push((Join::Add, Term::plain(Operand::Const(*constant))));
            }
            for &(c, operand) in sum {
                let magnitude = c.abs();
                let term = Term {
                    negated: false,
                    coefficient: (magnitude != 1.0).then_some(magnitude),
                    operand,
                };
                if terms.is_empty() {
                    let negated = c < 0.0;
                    terms.push((Join::Add, Term { negated, ..term }));
                } else {
                    terms.push((if c < 0.0 { Join::Sub } else { Join::Add }, term));
                }
            }
        }
        Op::Product(factors) => {
            for &(operand, power) in factors {
                for _ in 0..power {
                    terms.push((Join::Mul, Term::plain(operand)));
                }
            }
            if terms.is_empty() {
                terms.push((Join::Mul, Term::plain(Operand::Const(1.0))));
            }
        }
        Op::Call(f, operand) => return Lowered::Call(*f, *operand),
    }
    let mut terms = terms.into_iter();
    let first = terms
        .next()
        .map_or(Term::plain(Operand::Const(0.0)), |t| t.1);
    Lowered::Chain {
        first,
        rest: terms.collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn term(negated: bool, coefficient: Option<f64>, operand: Operand) -> Term {
        Term {
            negated,
            coefficient,
            operand,
        }
    }

    #[test]
    fn a_sum_starts_with_its_constant_and_subtracts_negative_terms() {
        let op = Op::Sum(
            0.5,
            vec![
                (2.0, Operand::Time),
                (-1.0, Operand::Param(0)),
                (-3.0, Operand::Local(1)),
            ],
        );
        assert_eq!(
            lower(&op),
            Lowered::Chain {
                first: term(false, None, Operand::Const(0.5)),
                rest: vec![
                    (Join::Add, term(false, Some(2.0), Operand::Time)),
                    (Join::Sub, term(false, None, Operand::Param(0))),
                    (Join::Sub, term(false, Some(3.0), Operand::Local(1))),
                ],
            }
        );
    }

    #[test]
    fn a_sum_without_constant_starts_with_its_first_term_negated_if_need_be() {
        let op = Op::Sum(0.0, vec![(-2.5, Operand::Time), (1.0, Operand::State(0))]);
        assert_eq!(
            lower(&op),
            Lowered::Chain {
                first: term(true, Some(2.5), Operand::Time),
                rest: vec![(Join::Add, term(false, None, Operand::State(0)))],
            }
        );
    }

    #[test]
    fn an_empty_sum_is_its_constant() {
        for c in [0.0, -1.5] {
            assert_eq!(
                lower(&Op::Sum(c, vec![])),
                Lowered::Chain {
                    first: term(false, None, Operand::Const(c)),
                    rest: vec![],
                }
            );
        }
    }

    #[test]
    fn a_product_repeats_each_factor_by_its_power() {
        let op = Op::Product(vec![(Operand::Local(0), 2), (Operand::Time, 1)]);
        assert_eq!(
            lower(&op),
            Lowered::Chain {
                first: term(false, None, Operand::Local(0)),
                rest: vec![
                    (Join::Mul, term(false, None, Operand::Local(0))),
                    (Join::Mul, term(false, None, Operand::Time)),
                ],
            }
        );
        assert_eq!(
            lower(&Op::Product(vec![])),
            Lowered::Chain {
                first: term(false, None, Operand::Const(1.0)),
                rest: vec![],
            }
        );
    }

    #[test]
    fn a_call_stays_a_call() {
        assert_eq!(
            lower(&Op::Call(Func::Exp, Operand::Local(3))),
            Lowered::Call(Func::Exp, Operand::Local(3))
        );
    }
}
