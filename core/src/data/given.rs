//! A task from a user's own demonstrations and what they say about them: the boxes they give,
//! each defaulting to what the demonstrations span. Shared by `eqln train --csv` and the Python
//! package, so that both routes build the same task from the same rows.

use super::csv_file::CsvColumns;
use super::task::{Demonstration, Task};
use crate::domain::{bounding_box, Domain, Interval, Workspace};
use crate::error::{Error, Result};

/// The boxes a user gives with their demonstrations, one entry per task parameter (per output
/// for the workspace); `None` takes the default.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GivenBoxes {
    /// The training box (default: the span of every demonstration).
    pub training: Vec<Option<Interval>>,
    /// The feature box (default: the span of the demonstrations and the training box).
    pub feature: Vec<Option<Interval>>,
    /// Workspace bounds per output for the penalty term (none: no penalty). When given, every
    /// output needs its bounds.
    pub workspace: Option<Vec<Option<Interval>>>,
}

/// The task `name` from `demos`, read from `columns`, with the boxes `given`.
///
/// The time range is the demonstrations' span. The training box must lie inside the feature
/// box.
pub fn task_from_demonstrations(
    name: &str,
    columns: &CsvColumns,
    demos: Vec<Demonstration>,
    given: &GivenBoxes,
) -> Result<Task> {
    let bad = |reason: String| Error::InvalidTask {
        task: name.to_string(),
        reason,
    };
    let params = &columns.params;
    let span = bounding_box(demos.iter().map(|d| d.gamma.as_slice())).unwrap_or_default();
    let pick = |given: &[Option<Interval>], default: &[Interval]| -> Vec<Interval> {
        default
            .iter()
            .enumerate()
            .map(|(i, d)| given.get(i).copied().flatten().unwrap_or(*d))
            .collect()
    };
    let training_box = pick(&given.training, &span);
    let union: Vec<Interval> = span
        .iter()
        .zip(&training_box)
        .map(|(s, t)| [s[0].min(t[0]), s[1].max(t[1])])
        .collect();
    let feature_box = pick(&given.feature, &union);
    for (i, (f, t)) in feature_box.iter().zip(&training_box).enumerate() {
        if t[0] < f[0] || t[1] > f[1] {
            return Err(bad(format!(
                "the training box of `{}` [{}, {}] is not inside its feature box [{}, {}]",
                crate::names::shown(&params[i]),
                t[0],
                t[1],
                f[0],
                f[1]
            )));
        }
    }
    let time = bounding_box(
        demos
            .iter()
            .flat_map(|d| d.time.iter().map(std::slice::from_ref)),
    )
    .and_then(|b| b.first().copied())
    .unwrap_or([0.0, 1.0]);
    let workspace = match &given.workspace {
        None => None,
        Some(ranges) => {
            let mut ws = Workspace {
                min: Vec::new(),
                max: Vec::new(),
            };
            for (i, output) in columns.outputs.iter().enumerate() {
                let [lo, hi] = ranges.get(i).copied().flatten().ok_or_else(|| {
                    bad(format!(
                        "workspace: no bounds for output `{}`",
                        crate::names::shown(output)
                    ))
                })?;
                ws.min.push(lo);
                ws.max.push(hi);
            }
            Some(ws)
        }
    };
    Task::new(
        name,
        params.clone(),
        columns.time.clone(),
        columns.outputs.clone(),
        Domain {
            feature_box,
            training_box,
            time,
        },
        workspace,
        demos,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn demos() -> Vec<Demonstration> {
        [0.1, 0.3]
            .iter()
            .map(|&g| Demonstration {
                gamma: vec![g],
                time: vec![0.0, 1.0],
                values: vec![0.0, 1.0],
            })
            .collect()
    }

    fn columns() -> CsvColumns {
        CsvColumns {
            params: vec!["g".into()],
            time: "t".into(),
            outputs: vec!["y".into()],
            demo: None,
        }
    }

    #[test]
    fn boxes_default_to_what_the_demonstrations_span() {
        let task =
            task_from_demonstrations("t", &columns(), demos(), &GivenBoxes::default()).unwrap();
        assert_eq!(task.domain.training_box, vec![[0.1, 0.3]]);
        assert_eq!(task.domain.feature_box, vec![[0.1, 0.3]]);
        assert_eq!(task.domain.time, [0.0, 1.0]);
        assert!(task.workspace.is_none());
        let given = GivenBoxes {
            training: vec![Some([0.1, 0.2])],
            feature: vec![None],
            workspace: Some(vec![Some([-1.0, 2.0])]),
        };
        let task = task_from_demonstrations("t", &columns(), demos(), &given).unwrap();
        assert_eq!(task.domain.feature_box, vec![[0.1, 0.3]]);
        assert_eq!(task.workspace.unwrap().max, vec![2.0]);
    }

    #[test]
    fn a_training_box_outside_the_feature_box_and_a_short_workspace_are_refused() {
        let given = GivenBoxes {
            training: vec![Some([0.0, 0.5])],
            feature: vec![Some([0.1, 0.3])],
            workspace: None,
        };
        let e = task_from_demonstrations("t", &columns(), demos(), &given)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("training box of `g` [0, 0.5] is not inside"),
            "{e}"
        );
        let given = GivenBoxes {
            workspace: Some(vec![None]),
            ..GivenBoxes::default()
        };
        let e = task_from_demonstrations("t", &columns(), demos(), &given)
            .unwrap_err()
            .to_string();
        assert!(e.contains("workspace: no bounds for output `y`"), "{e}");
    }
}
