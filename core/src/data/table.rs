//! Demonstrations from a table held in memory: named columns of numbers (and optionally one of
//! labels naming the demonstration), as the Python package hands over a DataFrame or a dict of
//! arrays. Every check of the CSV route applies, with the same reasons; places are 0-based rows.

use super::csv_file::{CsvColumns, MAX_ROWS};
use super::rows::{check_roles, finite, RowGrouping, RowProblem};
use super::task::Demonstration;
use crate::error::{Error, Result};

/// One column of a [`Table`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TableColumn<'a> {
    /// Numbers, one per row (borrowed, so that a caller's array need not be copied).
    Numbers(&'a [f64]),
    /// Labels, one per row: the demonstration each row belongs to.
    Labels(&'a [String]),
}

impl TableColumn<'_> {
    fn len(&self) -> usize {
        match self {
            TableColumn::Numbers(v) => v.len(),
            TableColumn::Labels(v) => v.len(),
        }
    }
}

/// Named columns of equal length.
#[derive(Clone, Debug, PartialEq)]
pub struct Table<'a> {
    /// What the table is called in errors (e.g. `demos`).
    pub origin: String,
    /// The columns, in the caller's order.
    pub columns: Vec<(String, TableColumn<'a>)>,
}

/// The columns a [`CsvColumns`] names, found in a table and checked.
struct Picked<'a> {
    params: Vec<&'a [f64]>,
    time: &'a [f64],
    outputs: Vec<&'a [f64]>,
    demo: Option<TableColumn<'a>>,
    rows: usize,
}

impl<'a> Table<'a> {
    /// The table's problem as an error.
    fn error(&self, p: RowProblem) -> Error {
        Error::InvalidTable {
            origin: self.origin.clone(),
            row: p.at,
            column: p.column,
            reason: p.reason,
        }
    }

    fn say(&self, row: Option<u64>, column: Option<&str>, reason: String) -> Error {
        self.error(RowProblem::new(row, column, reason))
    }

    /// The column `name`, which must appear once.
    fn find(&self, name: &str) -> Result<TableColumn<'a>> {
        let hits: Vec<TableColumn<'a>> = self
            .columns
            .iter()
            .filter(|(n, _)| n == name)
            .map(|(_, c)| *c)
            .collect();
        match hits.as_slice() {
            [c] => Ok(*c),
            [] => Err(self.say(
                None,
                Some(name),
                format!(
                    "no such column; the table has: {}",
                    self.columns
                        .iter()
                        .map(|(n, _)| crate::names::shown(n))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )),
            _ => Err(self.say(
                None,
                Some(name),
                format!("column appears {} times in the table", hits.len()),
            )),
        }
    }

    /// The column `name`, which must hold numbers.
    fn numbers(&self, name: &str) -> Result<&'a [f64]> {
        match self.find(name)? {
            TableColumn::Numbers(v) => Ok(v),
            TableColumn::Labels(_) => {
                Err(self.say(None, Some(name), "holds labels, not numbers".into()))
            }
        }
    }

    /// The named columns, with the names' and the lengths' checks.
    fn pick(&self, columns: &CsvColumns) -> Result<Picked<'a>> {
        check_roles(&columns.params, &columns.time, &columns.outputs, None)
            .map_err(|p| self.error(p))?;
        let many = |names: &[String]| -> Result<Vec<&'a [f64]>> {
            names.iter().map(|c| self.numbers(c)).collect()
        };
        let picked = Picked {
            params: many(&columns.params)?,
            time: self.numbers(&columns.time)?,
            outputs: many(&columns.outputs)?,
            demo: columns.demo.as_deref().map(|d| self.find(d)).transpose()?,
            rows: 0,
        };
        let rows = picked.time.len();
        if rows > MAX_ROWS {
            return Err(self.say(None, None, format!("more than {MAX_ROWS} data rows")));
        }
        for (name, column) in &self.columns {
            if column.len() != rows {
                return Err(self.say(
                    None,
                    Some(name),
                    format!(
                        "has {} rows, the time column `{}` has {rows}",
                        column.len(),
                        crate::names::shown(&columns.time)
                    ),
                ));
            }
        }
        Ok(Picked { rows, ..picked })
    }
}

/// Reads demonstrations from `table`, taking the columns `columns` names.
///
/// The checks are those of [`super::csv_file::read_demonstrations`]: every named column
/// present once, every number finite, rows of one demonstration sharing their task parameters
/// and rising strictly in time, at least two time steps per demonstration; and every column as
/// long as the first.
pub fn read_table(table: &Table<'_>, columns: &CsvColumns) -> Result<Vec<Demonstration>> {
    let err = |p: RowProblem| table.error(p);
    let picked = table.pick(columns)?;
    let cell = |row: usize, name: &str, column: &[f64]| {
        let v = column[row];
        finite(row as u64, name, v, || v.to_string()).map_err(err)
    };
    let demo_name = columns.demo.as_deref().unwrap_or_default();
    let mut grouping = RowGrouping::new(picked.demo.is_some(), &columns.time, "row");
    let (mut gamma, mut values) = (Vec::new(), Vec::new());
    for row in 0..picked.rows {
        gamma.clear();
        values.clear();
        for (name, column) in columns.params.iter().zip(&picked.params) {
            gamma.push(cell(row, name, column)?);
        }
        let t = cell(row, &columns.time, picked.time)?;
        for (name, column) in columns.outputs.iter().zip(&picked.outputs) {
            values.push(cell(row, name, column)?);
        }
        let owned;
        let label = match picked.demo {
            Some(TableColumn::Labels(labels)) if labels[row].is_empty() => {
                let reason = "missing value".to_string();
                return Err(table.say(Some(row as u64), Some(demo_name), reason));
            }
            Some(TableColumn::Labels(labels)) => Some(labels[row].as_str()),
            // Numbers name demonstrations as well as labels do.
            Some(TableColumn::Numbers(ids)) => {
                owned = cell(row, demo_name, ids)?.to_string();
                Some(owned.as_str())
            }
            None => None,
        };
        grouping
            .push(row as u64, label, &gamma, t, &values)
            .map_err(err)?;
    }
    grouping.finish().map_err(err)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::csv_file::read_demonstrations_from;

    fn columns(demo: Option<&str>) -> CsvColumns {
        CsvColumns {
            params: vec!["g".into()],
            time: "t".into(),
            outputs: vec!["y".into()],
            demo: demo.map(str::to_string),
        }
    }

    fn read(
        g: &[f64],
        t: &[f64],
        y: &[f64],
        demo: Option<&[String]>,
    ) -> Result<Vec<Demonstration>> {
        let mut table = Table {
            origin: "demos".into(),
            columns: vec![
                ("g".into(), TableColumn::Numbers(g)),
                ("t".into(), TableColumn::Numbers(t)),
                ("y".into(), TableColumn::Numbers(y)),
            ],
        };
        if let Some(labels) = demo {
            table
                .columns
                .push(("demo".into(), TableColumn::Labels(labels)));
        }
        read_table(&table, &columns(demo.map(|_| "demo")))
    }

    #[test]
    fn a_table_gives_the_demonstrations_its_csv_gives() {
        let (g, t, y) = (
            [1.0, 1.0, 2.0, 2.0, 1.0, 1.0],
            [0.0, 0.5, 0.0, 0.5, 0.7, 0.9],
            [3.0, 4.0, 5.0, 6.0, 7.0, 8.0],
        );
        let labels: Vec<String> = ["a", "a", "b", "b", "a", "a"].map(String::from).into();
        let from_table = read(&g, &t, &y, Some(&labels)).unwrap();
        let mut csv = "demo,g,t,y\n".to_string();
        for i in 0..6 {
            csv += &format!("{},{},{},{}\n", labels[i], g[i], t[i], y[i]);
        }
        let from_csv = read_demonstrations_from(
            csv.as_bytes(),
            std::path::Path::new("d.csv"),
            &columns(Some("demo")),
        )
        .unwrap();
        assert_eq!(from_table, from_csv);
        assert_eq!(from_table.len(), 2);
        assert_eq!(from_table[0].time, vec![0.0, 0.5, 0.7, 0.9]);
    }

    #[test]
    fn problems_name_the_row_and_column_with_the_csv_routes_reasons() {
        let ok = [0.0, 0.5, 1.0];
        let cases: [(&[f64], &[f64], &str); 5] = [
            (&[1.0, f64::NAN, 1.0], &ok, "demos: row 1, column `g`: `NaN` is not finite"),
            (&[1.0, 1.0, 1.0], &[0.0, 0.5, 0.5], "demos: row 2, column `t`: time 0.5 does not increase"),
            (&[1.0, 2.0, 1.0], &ok, "demos: row 2: the demonstration with these task parameters started at row 0 and is interrupted"),
            (&[1.0, 2.0, 2.0], &ok, "demos: row 0: demonstration starting here has fewer than two time steps"),
            (&[1.0, 1.0], &ok, "demos: column `g`: has 2 rows, the time column `t` has 3"),
        ];
        for (g, t, expect) in cases {
            let e = read(g, t, &ok, None).unwrap_err().to_string();
            assert!(
                e.starts_with(expect),
                "`{e}` does not start with `{expect}`"
            );
        }
        let e = read(&ok, &ok, &ok, Some(&["a".into(), "".into(), "a".into()]))
            .unwrap_err()
            .to_string();
        assert_eq!(e, "demos: row 1, column `demo`: missing value");
        let table = Table {
            origin: "demos".into(),
            columns: vec![("g".into(), TableColumn::Numbers(&ok))],
        };
        let e = read_table(&table, &columns(None)).unwrap_err().to_string();
        assert_eq!(e, "demos: column `t`: no such column; the table has: g");
    }
}
