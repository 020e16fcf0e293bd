//! The proof that generated code computes only finite numbers: interval arithmetic over the
//! plan's statements exactly as they are lowered (the operations printed code performs, in its
//! order, partial sums and products included), with the target precision's range and
//! rounding, over a grid of sub-boxes of the feature box × time range.
//!
//! Working on the plan rather than on the expression DAG matters for `f32`: a value that is
//! finite in `f64` can overflow `f32` (`e^100` does), and so can an intermediate value of a sum
//! or product whose final value is small. Every literal, input, partial result and function
//! value is enclosed and checked against the precision's largest finite number. The built-in
//! math's own internal steps (argument reduction, table look-up, scaling) need no separate
//! proof: for every finite argument each returns a finite value or the correct limit, which the
//! function's range below already encloses (`exp` above `ln(MAX)` is what overflows).

use eqln_core::domain::Interval;
// Every operand is checked finite before it is used, so these never see 0 · ∞.
use eqln_core::expr::interval::{for_each_cell, func_range, mul, pieces_for, scale};
use eqln_core::expr::Func;

use crate::lower::{lower, Join, Lowered, Term};
use crate::options::Precision;
use crate::outline::ORDERS;
use crate::schedule::{Function, Op, Operand, Plan};

/// Most interval operations one proof performs: the grid of sub-boxes gets coarser for larger
/// plans, so that the proof's time is linear in the plan's size (a coarser grid gives looser
/// bounds, which can only make the proof refuse more, never accept more).
pub const OPERATION_BUDGET: usize = 20_000_000;

/// Most sub-boxes of the grid.
const MAX_CELLS: usize = 4096;

/// A value the generated code may compute that the proof cannot show finite.
#[derive(Clone, Debug, PartialEq)]
pub struct Overflow {
    /// The function it is in (`traj`, `traj_dt`, `init`, `eval`, …), without the user's name.
    pub function: &'static str,
    /// What it is: `exp(…)`, `a sum`, `a product`, `a constant`, `an input`.
    pub what: String,
    /// Its guaranteed enclosure (possibly infinite) over one sub-box.
    pub bound: Interval,
}

/// The arithmetic of one precision: its largest finite number and how far one operation's
/// rounding (or a math function's error) may move a value.
#[derive(Clone, Copy)]
struct Arithmetic {
    largest: f64,
    relative: f64,
    absolute: f64,
}

impl Arithmetic {
    fn of(precision: Precision) -> Arithmetic {
        match precision {
            // Four units in the last place per operation: rounding is half a unit, the math
            // library's functions one.
            Precision::F64 => Arithmetic {
                largest: f64::MAX,
                relative: 4.0 * f64::EPSILON,
                absolute: 1e-300,
            },
            Precision::F32 => Arithmetic {
                largest: f64::from(f32::MAX),
                relative: 4.0 * f64::from(f32::EPSILON),
                // Below the smallest f32 subnormal (1.4e-45): absolute rounding error of
                // gradual underflow.
                absolute: 1e-44,
            },
        }
    }

    /// `iv` widened by one rounding of this precision.
    fn round(self, [lo, hi]: Interval) -> Interval {
        [
            lo - lo.abs() * self.relative - self.absolute,
            hi + hi.abs() * self.relative + self.absolute,
        ]
    }

    /// `iv` if it is enclosed in this precision's finite range.
    fn finite(
        self,
        iv: Interval,
        what: &dyn Fn() -> String,
    ) -> Result<Interval, (String, Interval)> {
        let inside = |v: f64| v.is_finite() && v.abs() <= self.largest;
        if inside(iv[0]) && inside(iv[1]) {
            Ok(iv)
        } else {
            Err((what(), iv))
        }
    }
}

fn describe_call(f: Func) -> String {
    format!("{}(…)", f.name())
}

/// Encloses every value `f` computes, given enclosures of its inputs; the outputs' enclosures.
fn run(
    f: &Function,
    gamma: &[Interval],
    t: Interval,
    state: &[Interval],
    arith: Arithmetic,
) -> Result<Vec<Interval>, (String, Interval)> {
    let mut locals: Vec<Interval> = Vec::with_capacity(f.stmts.len());
    let read = |locals: &[Interval], o: &Operand| -> Result<Interval, (String, Interval)> {
        match o {
            Operand::Const(c) => {
                arith.finite(arith.round([*c, *c]), &|| format!("the constant {c:e}"))
            }
            Operand::Param(i) => Ok(gamma[*i]),
            Operand::Time => Ok(t),
            Operand::State(k) => Ok(state[*k]),
            Operand::Local(k) => Ok(locals[*k]),
        }
    };
    for op in &f.stmts {
        let what = || match op {
            Op::Sum(..) => "a sum".to_string(),
            Op::Product(_) => "a product".to_string(),
            Op::Call(func, _) => describe_call(*func),
        };
        let v = match lower(op) {
            Lowered::Chain { first, rest } => {
                let term = |locals: &[Interval], t: Term| -> Result<Interval, (String, Interval)> {
                    let a = read(locals, &t.operand)?;
                    let v = match t.coefficient {
                        Some(c) => {
                            arith.finite(arith.round([c, c]), &|| format!("the constant {c:e}"))?;
                            arith.finite(arith.round(scale(a, c)), &what)?
                        }
                        None => a,
                    };
                    Ok(if t.negated { [-v[1], -v[0]] } else { v })
                };
                let mut acc = term(&locals, first)?;
                for (join, t) in rest {
                    let b = term(&locals, t)?;
                    let next = match join {
                        Join::Add => [acc[0] + b[0], acc[1] + b[1]],
                        Join::Sub => [acc[0] - b[1], acc[1] - b[0]],
                        Join::Mul => mul(acc, b),
                    };
                    let next = if next[0].is_nan() || next[1].is_nan() {
                        [f64::NEG_INFINITY, f64::INFINITY]
                    } else {
                        next
                    };
                    acc = arith.finite(arith.round(next), &what)?;
                }
                acc
            }
            Lowered::Call(func, o) => {
                let x = read(&locals, &o)?;
                let r = arith.round(func_range(func, x));
                arith.finite(r, &|| describe_call(func))?
            }
        };
        locals.push(v);
    }
    f.outputs.iter().map(|o| read(&locals, o)).collect()
}

/// Interval operations of one pass over every function of `plan`.
fn plan_operations(plan: &Plan) -> usize {
    let ops = |f: &Function| {
        f.stmts
            .iter()
            .map(|op| match op {
                Op::Sum(_, terms) => 2 * terms.len() + 1,
                Op::Product(factors) => factors.iter().map(|(_, p)| *p as usize).sum::<usize>() + 1,
                Op::Call(..) => 1,
            })
            .sum::<usize>()
    };
    plan.direct
        .iter()
        .chain(&plan.staged)
        .map(ops)
        .sum::<usize>()
        + ops(&plan.init)
}

/// Every function of `plan` over one sub-box `cell` (task parameters, then time).
fn check_cell(plan: &Plan, cell: &[Interval], arith: Arithmetic) -> Result<(), Overflow> {
    let at = |function: &'static str| {
        move |(what, bound): (String, Interval)| Overflow {
            function,
            what,
            bound,
        }
    };
    // Inputs are rounded to the precision too.
    let inputs = cell
        .iter()
        .map(|&iv| arith.finite(arith.round(iv), &|| "an input".to_string()))
        .collect::<Result<Vec<Interval>, _>>()
        .map_err(at("traj"))?;
    let (gamma, t) = inputs.split_at(plan.params);
    let t = t.first().copied().unwrap_or([0.0, 0.0]);
    for (f, order) in plan.direct.iter().zip(ORDERS) {
        run(f, gamma, t, &[], arith).map_err(at(order.generic))?;
    }
    let state = run(&plan.init, gamma, t, &[], arith).map_err(at("init"))?;
    for (f, order) in plan.staged.iter().zip(ORDERS) {
        run(f, gamma, t, &state, arith).map_err(at(order.eval))?;
    }
    Ok(())
}

/// Proves that every value of every function of `plan` (the direct functions, `init` and the
/// staged `eval`s) is finite in `precision` for every input in `region` (the task parameters'
/// box, then the time range), or names the first value it cannot.
pub fn prove_finite(
    plan: &Plan,
    region: &[Interval],
    precision: Precision,
) -> Result<(), Overflow> {
    let arith = Arithmetic::of(precision);
    let per_pass = plan_operations(plan).max(1);
    let cells = (OPERATION_BUDGET / per_pass).clamp(1, MAX_CELLS);
    let pieces = pieces_for(region.len(), cells).max(1);
    let mut found: Option<Overflow> = None;
    for_each_cell(region, pieces, |cell| {
        if found.is_none() {
            found = check_cell(plan, cell, arith).err();
        }
    });
    found.map_or(Ok(()), Err)
}

#[cfg(test)]
mod tests {
    use super::*;
    use eqln_core::expr::{Dag, Id};

    /// The plan of a DAG over `[gamma_0, …, t]` with the roots `build` returns.
    fn plan_of(inputs: usize, build: impl FnOnce(&mut Dag, &[Id]) -> Vec<Id>) -> Plan {
        let mut dag = Dag::new(inputs);
        let ids: Vec<Id> = (0..inputs).map(|i| dag.input(i)).collect();
        dag.roots = build(&mut dag, &ids);
        Plan::new(&dag, false).unwrap()
    }

    #[test]
    fn exp_that_fits_f64_but_not_f32_is_refused_only_in_f32() {
        // e^(10 t) over t in [0, 10]: e^100 = 2.7e43 > f32::MAX = 3.4e38.
        let plan = plan_of(2, |d, x| {
            let z = d.sum(&[(x[1], 10.0)], 0.0);
            vec![d.apply(Func::Exp, z)]
        });
        let region = [[0.0, 1.0], [0.0, 10.0]];
        assert!(prove_finite(&plan, &region, Precision::F64).is_ok());
        let e = prove_finite(&plan, &region, Precision::F32).unwrap_err();
        assert_eq!(e.what, "exp(…)");
        assert!(e.bound[1] > f64::from(f32::MAX), "{e:?}");
        // Up to t = 8 (e^80 = 5.5e34) it fits.
        assert!(prove_finite(&plan, &[[0.0, 1.0], [0.0, 8.0]], Precision::F32).is_ok());
    }

    #[test]
    fn a_huge_weight_overflows_f32_before_the_sine_sees_it() {
        // 3.4e38 · t for t up to 10 overflows f32; sin(inf) would be NaN.
        let plan = plan_of(2, |d, x| {
            let z = d.sum(&[(x[1], 3.4e38)], 0.0);
            vec![d.apply(Func::Sin, z)]
        });
        let region = [[0.0, 1.0], [0.0, 10.0]];
        assert!(prove_finite(&plan, &region, Precision::F64).is_ok());
        let e = prove_finite(&plan, &region, Precision::F32).unwrap_err();
        assert_eq!(e.what, "a sum", "{e:?}");
    }

    #[test]
    fn a_constant_beyond_f32_is_refused() {
        let plan = plan_of(2, |d, x| vec![d.sum(&[(x[1], 1.0)], 1e39)]);
        let region = [[0.0, 1.0], [0.0, 1.0]];
        assert!(prove_finite(&plan, &region, Precision::F64).is_ok());
        let e = prove_finite(&plan, &region, Precision::F32).unwrap_err();
        assert!(e.what.contains("constant"), "{e:?}");
    }

    #[test]
    fn a_partial_sum_that_overflows_is_refused_although_the_total_is_small() {
        // 3e38 + 3e38 − 3e38 is 3e38, but its first partial sum is 6e38 > f32::MAX.
        let plan = plan_of(3, |d, x| {
            vec![d.sum(&[(x[0], 3e38), (x[1], 3e38), (x[2], -3e38)], 0.0)]
        });
        let region = [[1.0, 1.0], [1.0, 1.0], [1.0, 1.0]];
        assert!(prove_finite(&plan, &region, Precision::F64).is_ok());
        assert!(prove_finite(&plan, &region, Precision::F32).is_err());
    }

    #[test]
    fn bounded_units_pass_in_both_precisions() {
        let plan = plan_of(2, |d, x| {
            let a = d.sum(&[(x[1], 1e6)], 0.0);
            let b = d.sum(&[(x[0], 1e30)], 0.0);
            let c = d.sum(&[(x[1], -1e30)], 0.0);
            let (sa, sb, sc) = (
                d.apply(Func::Sin, a),
                d.apply(Func::Sigmoid, b),
                d.apply(Func::Sech, c),
            );
            vec![d.sum(&[(sa, 1.0), (sb, 1.0), (sc, 1.0)], 0.0)]
        });
        let region = [[-1.0, 1.0], [0.0, 10.0]];
        for p in [Precision::F64, Precision::F32] {
            assert!(prove_finite(&plan, &region, p).is_ok());
        }
    }
}
