//! Grouping rows of samples into demonstrations, with the checks every source of rows shares
//! (a CSV file, or the columns of a table handed over in memory): one demonstration's rows share
//! their task parameters and rise strictly in time, and each has at least two of them.

use std::collections::HashMap;

use super::task::Demonstration;

/// What is wrong with one row (or the rows as a whole), before the source names its origin.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct RowProblem {
    /// Where the row is (a CSV's 1-based line, a table's 0-based row), when it is one row.
    pub at: Option<u64>,
    /// Column of the problem, when it is in one column.
    pub column: Option<String>,
    /// What is wrong.
    pub reason: String,
}

impl RowProblem {
    pub(crate) fn new(at: Option<u64>, column: Option<&str>, reason: String) -> RowProblem {
        RowProblem {
            at,
            column: column.map(str::to_string),
            reason,
        }
    }
}

/// Collects rows into demonstrations, one row at a time.
pub(crate) struct RowGrouping<'a> {
    /// Whether rows name their demonstration (a demo column); otherwise a new demonstration
    /// starts whenever the task parameters change.
    named: bool,
    /// Name of the time column, for errors.
    time: &'a str,
    /// What a row's place is called in errors (`line` for a CSV, `row` for a table).
    unit: &'static str,
    demos: Vec<Demonstration>,
    first: Vec<u64>,
    by_name: HashMap<String, usize>,
    current: Option<usize>,
}

impl<'a> RowGrouping<'a> {
    /// An empty grouping; `unit` names a row's place in errors.
    pub(crate) fn new(named: bool, time: &'a str, unit: &'static str) -> RowGrouping<'a> {
        RowGrouping {
            named,
            time,
            unit,
            demos: Vec::new(),
            first: Vec::new(),
            by_name: HashMap::new(),
            current: None,
        }
    }

    /// Adds the row at `at`: its demonstration's name (when rows are named), task parameters,
    /// time and outputs.
    pub(crate) fn push(
        &mut self,
        at: u64,
        name: Option<&str>,
        gamma: &[f64],
        t: f64,
        values: &[f64],
    ) -> Result<(), RowProblem> {
        let unit = self.unit;
        let target = match name.filter(|_| self.named) {
            Some(name) => *self
                .by_name
                .entry(name.to_string())
                .or_insert(self.demos.len()),
            None => match self.current {
                Some(c) if self.demos[c].gamma == gamma => c,
                _ => self.demos.len(),
            },
        };
        if target == self.demos.len() {
            if !self.named {
                if let Some(j) = self.demos.iter().position(|d| d.gamma == gamma) {
                    return Err(RowProblem::new(
                        Some(at),
                        None,
                        format!(
                            "the demonstration with these task parameters started at {unit} {} \
                             and is interrupted; keep each demonstration's rows together or name \
                             demonstrations with a demo column",
                            self.first[j]
                        ),
                    ));
                }
            }
            self.demos.push(Demonstration {
                gamma: gamma.to_vec(),
                time: Vec::new(),
                values: Vec::new(),
            });
            self.first.push(at);
        }
        let demo = &mut self.demos[target];
        if demo.gamma != gamma {
            return Err(RowProblem::new(
                Some(at),
                None,
                format!(
                    "task parameters differ from those of the same demonstration at {unit} {}",
                    self.first[target]
                ),
            ));
        }
        if let Some(&last) = demo.time.last() {
            if t <= last {
                return Err(RowProblem::new(
                    Some(at),
                    Some(self.time),
                    format!("time {t} does not increase (previous sample: {last})"),
                ));
            }
        }
        demo.time.push(t);
        demo.values.extend_from_slice(values);
        self.current = Some(target);
        Ok(())
    }

    /// The demonstrations, once every row is in.
    pub(crate) fn finish(self) -> Result<Vec<Demonstration>, RowProblem> {
        if self.demos.is_empty() {
            return Err(RowProblem::new(None, None, "no data rows".into()));
        }
        for (demo, &at) in self.demos.iter().zip(&self.first) {
            if demo.time.len() < 2 {
                return Err(RowProblem::new(
                    Some(at),
                    None,
                    "demonstration starting here has fewer than two time steps".into(),
                ));
            }
        }
        Ok(self.demos)
    }
}

/// The columns' names checked for what a model may be given: each a valid name, and none in two
/// roles. `first_row` is the place of a name problem (a CSV's header line, none for a table).
pub(crate) fn check_roles(
    params: &[String],
    time: &str,
    outputs: &[String],
    first_row: Option<u64>,
) -> Result<(), RowProblem> {
    let mut named: Vec<&str> = params.iter().map(String::as_str).collect();
    named.push(time);
    named.extend(outputs.iter().map(String::as_str));
    // Column names become model names, which end up in generated code and equations.
    for name in &named {
        if let Err(problem) = crate::names::check_name(name) {
            return Err(RowProblem::new(
                first_row,
                None,
                format!("column name {problem}"),
            ));
        }
    }
    for (i, a) in named.iter().enumerate() {
        if named[..i].contains(a) {
            return Err(RowProblem::new(
                None,
                Some(a),
                "named for more than one role".into(),
            ));
        }
    }
    Ok(())
}

/// A cell's value checked to be finite; `shown` is how the cell reads in the source.
pub(crate) fn finite(
    at: u64,
    column: &str,
    value: f64,
    shown: impl FnOnce() -> String,
) -> Result<f64, RowProblem> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(RowProblem::new(
            Some(at),
            Some(column),
            format!("`{}` is not finite", shown()),
        ))
    }
}
