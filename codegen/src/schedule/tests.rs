//! Lowering, sharing and partial evaluation on hand-built DAGs (inputs `[gamma_0, t]`).

use eqln_core::expr::{Dag, Func, Id};

use super::{Op, Operand, Plan};
use crate::eval::run_function;
use crate::options::{MathLib, Precision};

/// A DAG over `[gamma_0, t]` with the roots `build` returns.
fn dag(build: impl FnOnce(&mut Dag, Id, Id) -> Vec<Id>) -> Dag {
    let mut dag = Dag::new(2);
    let (g, t) = (dag.input(0), dag.input(1));
    dag.roots = build(&mut dag, g, t);
    dag
}

/// `traj` and `init` then `eval` of `plan`'s function `order` at `(g, t)`.
fn both(plan: &Plan, order: usize, g: f64, t: f64) -> (Vec<f64>, Vec<f64>) {
    let run = |f, state: &[f64]| run_function(f, Precision::F64, MathLib::Std, &[g], t, state);
    let direct = run(&plan.direct[order], &[]);
    let state = run(&plan.init, &[]);
    (direct, run(&plan.staged[order], &state))
}

fn calls(ops: &[Op]) -> usize {
    ops.iter().filter(|op| matches!(op, Op::Call(..))).count()
}

#[test]
fn a_node_becomes_one_statement_in_node_order() {
    // sin(2·g + 3·t)
    let d = dag(|d, g, t| {
        let x = d.sum(&[(g, 2.0), (t, 3.0)], 0.0);
        vec![d.apply(Func::Sin, x)]
    });
    let plan = Plan::new(&d, false).unwrap();
    let f = &plan.direct[0];
    assert_eq!(
        f.stmts,
        vec![
            Op::Sum(0.0, vec![(2.0, Operand::Param(0)), (3.0, Operand::Time)]),
            Op::Call(Func::Sin, Operand::Local(0)),
        ]
    );
    assert_eq!(f.outputs, vec![Operand::Local(1)]);
    assert_eq!(plan.outputs(), 1);
    let (direct, _) = both(&plan, 0, 0.3, 0.7);
    assert_eq!(direct, vec![(2.0f64 * 0.3 + 3.0 * 0.7).sin()]);
}

#[test]
fn inputs_and_constants_are_operands_not_statements() {
    let d = dag(|d, g, t| vec![g, t, d.constant_node(2.5)]);
    let plan = Plan::new(&d, false).unwrap();
    let f = &plan.direct[0];
    assert!(f.stmts.is_empty());
    assert_eq!(
        f.outputs,
        vec![Operand::Param(0), Operand::Time, Operand::Const(2.5)]
    );
}

#[test]
fn a_shared_sub_expression_is_computed_once() {
    // exp(g·t) read by two outputs and twice by one of them.
    let d = dag(|d, g, t| {
        let x = d.product(&[(g, 1), (t, 1)]);
        let e = d.apply(Func::Exp, x);
        let twice = d.product(&[(e, 1), (t, 1)]);
        let y = d.sum(&[(twice, 1.0), (e, 2.0)], 1.0);
        vec![y, e]
    });
    let plan = Plan::new(&d, false).unwrap();
    assert_eq!(calls(&plan.direct[0].stmts), 1);
    let (direct, staged) = both(&plan, 0, 0.4, 1.5);
    let e = (0.4f64 * 1.5).exp();
    assert_eq!(direct, vec![e * 1.5 + 2.0 * e + 1.0, e]);
    assert_eq!(staged, direct);
}

#[test]
fn partial_evaluation_moves_what_does_not_depend_on_time_into_init() {
    // exp(g²) · t: the exponential belongs to init, eval only multiplies.
    let d = dag(|d, g, t| {
        let g2 = d.product(&[(g, 2)]);
        let e = d.apply(Func::Exp, g2);
        vec![d.product(&[(e, 1), (t, 1)])]
    });
    let plan = Plan::new(&d, false).unwrap();
    assert_eq!(plan.state_len(), 1);
    assert_eq!(calls(&plan.init.stmts), 1);
    assert_eq!(calls(&plan.staged[0].stmts), 0);
    assert_eq!(
        plan.staged[0].stmts,
        vec![Op::Product(vec![
            (Operand::Time, 1),
            (Operand::State(0), 1)
        ])]
    );
    let (direct, staged) = both(&plan, 0, 0.8, 0.25);
    assert_eq!(staged, direct);
}

#[test]
fn the_time_independent_part_of_a_mixed_sum_is_one_state_slot() {
    // 1 + 2·g + 3·t: init computes 1 + 2·g, eval adds 3·t to it.
    let d = dag(|d, g, t| vec![d.sum(&[(g, 2.0), (t, 3.0)], 1.0)]);
    let plan = Plan::new(&d, false).unwrap();
    assert_eq!(
        plan.init.stmts,
        vec![Op::Sum(1.0, vec![(2.0, Operand::Param(0))])]
    );
    assert_eq!(
        plan.staged[0].stmts,
        vec![Op::Sum(
            0.0,
            vec![(1.0, Operand::State(0)), (3.0, Operand::Time)]
        )]
    );
    let (direct, staged) = both(&plan, 0, -0.5, 2.0);
    assert_eq!(direct, staged);
}

#[test]
fn a_function_of_gamma_alone_reads_only_the_state() {
    let d = dag(|d, g, _| vec![d.apply(Func::Cos, g)]);
    let plan = Plan::new(&d, false).unwrap();
    let eval = &plan.staged[0];
    assert!(eval.stmts.is_empty());
    assert_eq!(eval.outputs, vec![Operand::State(0)]);
    assert!(!eval.reads(|o| matches!(o, Operand::Time)));
}

#[test]
fn derivatives_add_two_functions_that_equal_the_analytic_ones() {
    // g · sin(t): d/dt = g · cos(t), d²/dt² = −g · sin(t).
    let d = dag(|d, g, t| {
        let s = d.apply(Func::Sin, t);
        vec![d.product(&[(g, 1), (s, 1)])]
    });
    let plan = Plan::new(&d, true).unwrap();
    assert_eq!((plan.direct.len(), plan.staged.len()), (3, 3));
    let (g, t) = (0.7, 1.1f64);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-15 * (1.0 + b.abs());
    let (dt, dt_staged) = both(&plan, 1, g, t);
    assert!(
        close(dt[0], g * t.cos()) && close(dt_staged[0], dt[0]),
        "{dt:?}"
    );
    let (dt2, dt2_staged) = both(&plan, 2, g, t);
    assert!(
        close(dt2[0], -g * t.sin()) && close(dt2_staged[0], dt2[0]),
        "{dt2:?}"
    );
    assert!(Plan::new(&d, false).unwrap().direct.len() == 1);
}

#[test]
fn the_cost_counts_multiplications_additions_and_calls() {
    // 0.5 + 2·g − t  (1 multiplication, 2 additions), then its square (1) and its sine.
    let d = dag(|d, g, t| {
        let s = d.sum(&[(g, 2.0), (t, -1.0)], 0.5);
        let sq = d.product(&[(s, 2)]);
        vec![d.apply(Func::Sin, sq)]
    });
    let cost = Plan::new(&d, false).unwrap().direct[0].cost();
    assert_eq!((cost.arithmetic, cost.transcendental), (4, 1));
}
