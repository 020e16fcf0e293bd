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
        let i = names.iter().position(|n| n == name.trim()).ok_or_else(|| {
            bad(format!(
                "`{}` is not one of {}",
                name.trim(),
                names.join(", ")
            ))
        })?;
        let (lo, hi) = range
            .split_once(':')
            .ok_or_else(|| bad("expected LO:HI after `=`".into()))?;
        let num = |s: &str| -> Result<f64> {
            let v: f64 = s
                .trim()
                .parse()
                .map_err(|_| bad(format!("`{}` is not a number", s.trim())))?;
            if !v.is_finite() {
                return Err(bad(format!("`{}` is not finite", s.trim())));
            }
            Ok(v)
        };
        let (lo, hi) = (num(lo)?, num(hi)?);
        if lo > hi {
            return Err(bad(format!("{lo} is above {hi}")));
        }
        if out[i].replace([lo, hi]).is_some() {
            return Err(bad(format!("`{}` is given twice", name.trim())));
        }
    }
    Ok(out)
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
