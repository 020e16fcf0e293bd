//! The runtime a plan needs: which private helpers (`sigmoid`, `sech`, `tanh`) and which
//! built-in math (`sin`, `cos`, `exp`, `sqrt`) the generated functions call, and the sections
//! of the built-in math source that provide them. Shared by both backends.

use eqln_core::expr::Func;

use crate::options::MathLib;
use crate::schedule::Plan;

/// The private helpers and built-in math that the plan's functions call, and what those
/// helpers call in turn (`sigmoid` and `sech` call `exp`; the built-in `tanh` does too).
pub fn needed(plan: &Plan, math: MathLib) -> Needs {
    let mut n = Needs::default();
    for f in plan.direct.iter().chain(&plan.staged).chain([&plan.init]) {
        for c in f.calls() {
            match c {
                Func::Sin => n.sin = true,
                Func::Cos => n.cos = true,
                Func::Sigmoid => n.sigmoid = true,
                Func::Sech => n.sech = true,
                Func::Tanh => n.tanh = true,
                Func::Exp => n.exp = true,
                Func::InvSqrt => n.sqrt = true,
                Func::Recip => {}
            }
        }
    }
    n.exp |= n.sigmoid || n.sech || (n.tanh && math == MathLib::Builtin);
    n
}

/// Which helpers generated code calls.
#[derive(Clone, Copy, Debug, Default)]
pub struct Needs {
    /// Built-in `sin`.
    pub sin: bool,
    /// Built-in `cos`.
    pub cos: bool,
    /// `exp` (built-in, or called by a helper).
    pub exp: bool,
    /// The `sigmoid` helper.
    pub sigmoid: bool,
    /// The `sech` helper.
    pub sech: bool,
    /// The `tanh` helper (built-in math only; std has `tanh`).
    pub tanh: bool,
    /// Built-in `sqrt`.
    pub sqrt: bool,
}

/// Sections of a built-in math source (`// eqln:section NAME` markers) that `needs` calls.
pub fn builtin_sections(text: &str, marker: &str, needs: &Needs) -> String {
    let mut sections: Vec<String> = Vec::new();
    let mut keep = false;
    for line in text.lines() {
        if let Some(name) = line.strip_prefix(marker) {
            let name = name.trim().trim_end_matches("*/").trim();
            keep = match name {
                "bits" => needs.exp || needs.sin || needs.cos || needs.sqrt,
                "exp" => needs.exp,
                "sqrt" => needs.sqrt,
                "trig" => needs.sin || needs.cos,
                "sin" => needs.sin,
                "cos" => needs.cos,
                _ => false,
            };
            if keep {
                sections.push(String::new());
            }
            continue;
        }
        if let (true, Some(s)) = (keep, sections.last_mut()) {
            s.push_str(line);
            s.push('\n');
        }
    }
    // One blank line between sections, none at the ends.
    let trimmed: Vec<&str> = sections.iter().map(|s| s.trim_matches('\n')).collect();
    if trimmed.is_empty() {
        String::new()
    } else {
        trimmed.join("\n\n") + "\n"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use eqln_core::expr::Dag;

    /// The plan of one output `f(gamma_0 * t)` (no derivatives).
    fn plan_of(f: Func) -> Plan {
        let mut dag = Dag::new(2);
        let (g, t) = (dag.input(0), dag.input(1));
        let x = dag.product(&[(g, 1), (t, 1)]);
        let y = dag.apply(f, x);
        dag.roots = vec![y];
        Plan::new(&dag, false).unwrap()
    }

    #[test]
    fn each_call_asks_for_its_own_helper_and_what_that_helper_calls() {
        let n = needed(&plan_of(Func::Sin), MathLib::Builtin);
        assert!(n.sin && !n.cos && !n.exp && !n.sigmoid);
        let n = needed(&plan_of(Func::Sigmoid), MathLib::Std);
        assert!(n.sigmoid && n.exp && !n.sin);
        let n = needed(&plan_of(Func::Sech), MathLib::Std);
        assert!(n.sech && n.exp);
        let n = needed(&plan_of(Func::InvSqrt), MathLib::Builtin);
        assert!(n.sqrt && !n.exp);
    }

    #[test]
    fn tanh_needs_exp_only_from_the_builtin_library() {
        let std = needed(&plan_of(Func::Tanh), MathLib::Std);
        assert!(std.tanh && !std.exp);
        let builtin = needed(&plan_of(Func::Tanh), MathLib::Builtin);
        assert!(builtin.tanh && builtin.exp);
    }

    const SOURCE: &str = "header\n// eqln:section bits\nB\n// eqln:section exp\nE1\nE2\n\n\
        // eqln:section trig\nT\n// eqln:section sin\nS\n// eqln:section cos\nC\n\
        // eqln:section sqrt\nQ\n";

    #[test]
    fn sections_are_kept_for_what_is_called_and_separated_by_one_blank_line() {
        let marker = "// eqln:section";
        for (needs, kept) in [
            (
                Needs {
                    sin: true,
                    ..Needs::default()
                },
                "B\n\nT\n\nS\n",
            ),
            (
                Needs {
                    exp: true,
                    ..Needs::default()
                },
                "B\n\nE1\nE2\n",
            ),
            (
                Needs {
                    sqrt: true,
                    cos: true,
                    ..Needs::default()
                },
                "B\n\nT\n\nC\n\nQ\n",
            ),
            (Needs::default(), ""),
        ] {
            assert_eq!(builtin_sections(SOURCE, marker, &needs), kept, "{needs:?}");
        }
    }

    #[test]
    fn c_style_markers_lose_their_comment_end() {
        let text = "/* eqln:section sqrt */\nQ\n/* eqln:section exp */\nE\n";
        let needs = Needs {
            sqrt: true,
            ..Needs::default()
        };
        assert_eq!(builtin_sections(text, "/* eqln:section", &needs), "Q\n");
    }
}
