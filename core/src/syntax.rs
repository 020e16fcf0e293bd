//! The text syntax a front end reads options in: ranges of named inputs or outputs
//! (`g1=0.1:0.2,g2=-0.5:-0.4`, the `--box`, `--train-box` and `--workspace` syntax) and
//! groups of outputs that share a network (`x,y,z;qw,qx`, the `--networks` syntax).
//!
//! It lives in the library, not the CLI, so that every front end (the CLI, a config file, a
//! user's own tool) reads these values the same way and reports the same typed errors.

use crate::domain::Interval;
use crate::error::{Error, Result};

/// Parses `name=lo:hi,name=lo:hi` (the `--box`, `--train-box`, `--workspace` syntax) against a
/// list of known names; names not given stay `None`. `flag` names the option in errors.
pub fn parse_ranges(flag: &str, text: &str, names: &[String]) -> Result<Vec<Option<Interval>>> {
    let mut out = vec![None; names.len()];
    for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let bad = |reason: String| Error::InvalidRange {
            flag: flag.to_string(),
            item: item.to_string(),
            reason,
        };
        let (name, range) = item
            .split_once('=')
            .ok_or_else(|| bad("expected NAME=LO:HI".into()))?;
        let i = position(name.trim(), names).map_err(bad)?;
        let (lo, hi) = range
            .split_once(':')
            .ok_or_else(|| bad("expected LO:HI after `=`".into()))?;
        let num = |s: &str| -> Result<f64> {
            s.trim()
                .parse()
                .map_err(|_| bad(format!("`{}` is not a number", s.trim())))
        };
        place(&mut out, i, name.trim(), num(lo)?, num(hi)?).map_err(bad)?;
    }
    Ok(out)
}

/// Ranges given as `(name, lo, hi)` (the Python package's `{name: (lo, hi)}`), with the checks
/// of [`parse_ranges`]; `flag` names the argument in errors.
pub fn named_ranges(
    flag: &str,
    given: &[(String, f64, f64)],
    names: &[String],
) -> Result<Vec<Option<Interval>>> {
    let mut out = vec![None; names.len()];
    for (name, lo, hi) in given {
        let bad = |reason: String| Error::InvalidRange {
            flag: flag.to_string(),
            item: format!("{name}={lo}:{hi}"),
            reason,
        };
        let i = position(name, names).map_err(bad)?;
        place(&mut out, i, name, *lo, *hi).map_err(bad)?;
    }
    Ok(out)
}

/// Where `name` is among `names`, or why it is not there.
fn position(name: &str, names: &[String]) -> std::result::Result<usize, String> {
    names
        .iter()
        .position(|n| n == name)
        .ok_or_else(|| format!("`{name}` is not one of {}", names.join(", ")))
}

/// Puts `[lo, hi]` at `i` after checking it: finite, in order, and given once.
fn place(
    out: &mut [Option<Interval>],
    i: usize,
    name: &str,
    lo: f64,
    hi: f64,
) -> std::result::Result<(), String> {
    for v in [lo, hi] {
        if !v.is_finite() {
            return Err(format!("`{v}` is not finite"));
        }
    }
    if lo > hi {
        return Err(format!("{lo} is above {hi}"));
    }
    if out[i].replace([lo, hi]).is_some() {
        return Err(format!("`{name}` is given twice"));
    }
    Ok(())
}

/// Parses `--networks x,y,z;qw,qx`: per network, the indices of its outputs among `outputs`
/// (whether every output is produced exactly once is checked when training starts).
pub fn parse_groups(text: &str, outputs: &[String]) -> Result<Vec<Vec<usize>>> {
    text.split(';')
        .map(|group| {
            group
                .split(',')
                .map(str::trim)
                .filter(|s| !s.is_empty())
                .map(|name| {
                    outputs
                        .iter()
                        .position(|o| o == name)
                        .ok_or_else(|| Error::InvalidConfig {
                            field: "networks",
                            reason: format!(
                                "`{name}` is not an output (outputs: {})",
                                outputs.join(", ")
                            ),
                        })
                })
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn named_ranges_check_what_parse_ranges_checks() {
        let names = vec!["g1".to_string(), "g2".to_string()];
        let given = vec![("g2".to_string(), -1.0, 1.0)];
        assert_eq!(
            named_ranges("box", &given, &names).unwrap(),
            vec![None, Some([-1.0, 1.0])]
        );
        for (given, expect) in [
            (("g3", 0.0, 1.0), "box `g3=0:1`: `g3` is not one of g1, g2"),
            (("g1", 2.0, 1.0), "box `g1=2:1`: 2 is above 1"),
            (
                ("g1", 0.0, f64::INFINITY),
                "box `g1=0:inf`: `inf` is not finite",
            ),
        ] {
            let list = vec![(given.0.to_string(), given.1, given.2)];
            let e = named_ranges("box", &list, &names).unwrap_err().to_string();
            assert_eq!(e, expect);
        }
    }

    fn names(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn ranges_name_their_inputs() {
        let r = parse_ranges("--box", "g2 = -0.5 : -0.4", &names(&["g1", "g2"])).unwrap();
        assert_eq!(r, vec![None, Some([-0.5, -0.4])]);
        for bad in ["g3=0:1", "g1=1:0", "g1=0:inf", "g1=0:1,g1=0:1", "g1"] {
            assert!(
                parse_ranges("--box", bad, &names(&["g1"])).is_err(),
                "{bad}"
            );
        }
    }

    #[test]
    fn groups_are_output_indices() {
        let outputs = names(&["x", "y", "z"]);
        assert_eq!(
            parse_groups("x, y; z", &outputs).unwrap(),
            vec![vec![0, 1], vec![2]]
        );
        let err = parse_groups("x;w", &outputs).unwrap_err().to_string();
        assert!(err.contains("`w` is not an output"), "{err}");
    }
}
