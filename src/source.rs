//! Turning `--task` / `--csv` arguments into a validated task, and matching tasks to models.

use std::path::Path;

use anyhow::{bail, Context, Result};
use eqln_core::data::csv_file::{read_demonstrations, CsvColumns};
use eqln_core::data::{task_from_demonstrations, BuiltinTask, GivenBoxes, Task};
use eqln_core::domain::Interval;
use eqln_core::model::Model;

use crate::args::{ColumnArgs, DataArgs, TaskArg};

/// Parses `name=lo:hi,name=lo:hi` against a list of known names (see
/// [`eqln_core::syntax::parse_ranges`]).
pub fn parse_ranges(flag: &str, text: &str, names: &[String]) -> Result<Vec<Option<Interval>>> {
    Ok(eqln_core::syntax::parse_ranges(flag, text, names)?)
}

/// A built-in task and its demonstrations.
pub fn builtin(name: TaskArg) -> (BuiltinTask, Task) {
    let kind = name.kind();
    (kind, kind.task())
}

/// What `eqln train --csv` needs to build a task.
pub struct CsvTaskSpec<'a> {
    pub path: &'a Path,
    pub columns: CsvColumns,
    pub train_box: Option<&'a str>,
    pub feature_box: Option<&'a str>,
    pub workspace: Option<&'a str>,
}

/// A task from a CSV: boxes default to the span of the demonstrations.
pub fn csv_task(spec: &CsvTaskSpec<'_>) -> Result<Task> {
    let demos = read_demonstrations(spec.path, &spec.columns)?;
    let params = &spec.columns.params;
    let ranges = |flag: &str, text: Option<&str>, names: &[String]| match text {
        Some(t) => parse_ranges(flag, t, names),
        None => Ok(vec![None; names.len()]),
    };
    let given = GivenBoxes {
        training: ranges("--train-box", spec.train_box, params)?,
        feature: ranges("--feature-box", spec.feature_box, params)?,
        workspace: spec
            .workspace
            .map(|t| parse_ranges("--workspace", t, &spec.columns.outputs))
            .transpose()?,
    };
    let name = spec
        .path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "csv".into());
    task_from_demonstrations(&name, &spec.columns, demos, &given)
        .with_context(|| format!("{}", spec.path.display()))
}

/// The task to evaluate `model` on: a built-in task with the same names, or a CSV split by the
/// model's training box, read from the columns `columns` names (default: the model's names).
pub fn task_for_model(model: &Model, data: &DataArgs, columns: &ColumnArgs) -> Result<Task> {
    if let Some(name) = data.task {
        let (_, task) = builtin(name);
        if task.params != model.params || task.outputs != model.outputs {
            bail!(
                "the model has parameters [{}] and outputs [{}], task `{}` has [{}] and [{}]",
                model.params.join(", "),
                model.outputs.join(", "),
                task.name,
                task.params.join(", "),
                task.outputs.join(", ")
            );
        }
        return Ok(task);
    }
    let Some(path) = &data.csv else {
        bail!("give the demonstrations with --task NAME or --csv FILE");
    };
    let columns = CsvColumns {
        params: mapped("--params", &columns.params, &model.params)?,
        time: columns.time.clone().unwrap_or_else(|| model.time.clone()),
        outputs: mapped("--outputs", &columns.outputs, &model.outputs)?,
        demo: data.demo_column.clone(),
    };
    let demos = read_demonstrations(path, &columns)?;
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "csv".into());
    let task = Task::new(
        name,
        model.params.clone(),
        model.time.clone(),
        model.outputs.clone(),
        model.domain.clone(),
        model.workspace.clone(),
        demos,
    )
    .with_context(|| format!("{}", path.display()))?;
    Ok(task)
}

/// The CSV columns `flag` names for the model's `names` (in the same order), or `names`
/// themselves when the flag is absent.
fn mapped(flag: &str, columns: &[String], names: &[String]) -> Result<Vec<String>> {
    if columns.is_empty() {
        return Ok(names.to_vec());
    }
    if columns.len() != names.len() {
        bail!(
            "{flag} names {} columns, the model has {} ({})",
            columns.len(),
            names.len(),
            names.join(", ")
        );
    }
    Ok(columns.to_vec())
}

#[cfg(test)]
mod tests {
    use super::{mapped, parse_ranges};

    #[test]
    fn csv_columns_map_onto_the_model_in_order() {
        let model = vec!["g1".to_string(), "g2".to_string()];
        assert_eq!(mapped("--params", &[], &model).unwrap(), model);
        let cols = vec!["a".to_string(), "b".to_string()];
        assert_eq!(mapped("--params", &cols, &model).unwrap(), cols);
        let e = mapped("--params", &cols[..1], &model)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("--params names 1 columns, the model has 2 (g1, g2)"),
            "{e}"
        );
    }

    fn names() -> Vec<String> {
        vec!["g1".into(), "g2".into()]
    }

    #[test]
    fn ranges_parse_negative_bounds_and_leave_unnamed_empty() {
        let r = parse_ranges("--box", "g2=-0.54:-0.36", &names()).unwrap();
        assert_eq!(r, vec![None, Some([-0.54, -0.36])]);
        let r = parse_ranges("--box", " g1 = 0.1 : 0.2 , g2=0:1", &names()).unwrap();
        assert_eq!(r, vec![Some([0.1, 0.2]), Some([0.0, 1.0])]);
    }

    #[test]
    fn bad_ranges_say_what_is_wrong() {
        let cases = [
            ("g3=0:1", "`g3` is not one of g1, g2"),
            ("g1=0", "expected LO:HI"),
            ("g1", "expected NAME=LO:HI"),
            ("g1=a:1", "`a` is not a number"),
            ("g1=1:0", "1 is above 0"),
            ("g1=0:inf", "not finite"),
            ("g1=0:1,g1=0:2", "given twice"),
        ];
        for (text, expect) in cases {
            let err = parse_ranges("--box", text, &names())
                .unwrap_err()
                .to_string();
            assert!(
                err.contains(expect),
                "{text}: `{err}` does not say `{expect}`"
            );
            assert!(err.starts_with("--box"), "{text}: {err}");
        }
    }
}
