//! Demonstrations from and to CSV: one row per time sample, named columns for the task
//! parameters, the time and the outputs, and optionally a column that names the demonstration.

use std::path::Path;

use super::rows::{check_roles, finite, RowGrouping, RowProblem};
use super::task::{Demonstration, Task};
use crate::atomic_file::write_atomically;
use crate::error::{Error, Result};

/// Most data rows a CSV may have; more is refused rather than exhausting memory.
pub const MAX_ROWS: usize = 5_000_000;

/// Which columns of a CSV hold what.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CsvColumns {
    /// Task-parameter columns, in network input order.
    pub params: Vec<String>,
    /// Time column.
    pub time: String,
    /// Output columns.
    pub outputs: Vec<String>,
    /// Column whose value names the demonstration a row belongs to. Without it, a new
    /// demonstration starts whenever the task parameters change from one row to the next.
    pub demo: Option<String>,
}

/// Largest CSV file read (a million rows of a dozen columns is about 200 MB).
pub const MAX_CSV_BYTES: u64 = 1024 * 1024 * 1024;

/// Reads demonstrations from a CSV file.
///
/// Every named column must exist exactly once; every cell must be a finite number; rows of one
/// demonstration must share their task parameters and have strictly increasing time; every
/// demonstration needs at least two time steps.
pub fn read_demonstrations(path: &Path, columns: &CsvColumns) -> Result<Vec<Demonstration>> {
    let file = crate::input_file::open_capped(path, MAX_CSV_BYTES)?;
    read_demonstrations_from(file, path, columns)
}

/// [`read_demonstrations`] from any reader; `path` names the origin in errors.
pub fn read_demonstrations_from<R: std::io::Read>(
    input: R,
    path: &Path,
    columns: &CsvColumns,
) -> Result<Vec<Demonstration>> {
    let err = |line: Option<u64>, column: Option<&str>, reason: String| Error::InvalidCsv {
        path: path.to_path_buf(),
        line,
        column: column.map(str::to_string),
        reason,
    };
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(input);
    let header = reader
        .headers()
        .map_err(|e| err(Some(1), None, csv_reason(&e)))?
        .clone();
    let problem = |p: RowProblem| err(p.at, p.column.as_deref(), p.reason);
    check_roles(&columns.params, &columns.time, &columns.outputs, Some(1)).map_err(problem)?;
    let at = ColumnIndices::find(&header, columns, &err)?;
    let mut rows_in = RowGrouping::new(at.demo.is_some(), &columns.time, "line");
    let mut rows = 0usize;
    for record in reader.records() {
        let record = record.map_err(|e| {
            let line = e.position().map(|p| p.line());
            err(line, None, csv_reason(&e))
        })?;
        let line = record.position().map_or(0, |p| p.line());
        rows += 1;
        if rows > MAX_ROWS {
            return Err(err(
                Some(line),
                None,
                format!("more than {MAX_ROWS} data rows"),
            ));
        }
        let row = Row {
            record: &record,
            header: &header,
            line,
        };
        let cells = |idx: &[usize]| -> Result<Vec<f64>> {
            idx.iter().map(|&i| row.cell(i, &err)).collect()
        };
        let gamma = cells(&at.params)?;
        let t = row.cell(at.time, &err)?;
        let values = cells(&at.outputs)?;
        let name = at.demo.map(|i| row.name(i, &err)).transpose()?;
        rows_in
            .push(line, name, &gamma, t, &values)
            .map_err(problem)?;
    }
    rows_in.finish().map_err(problem)
}

/// How [`read_demonstrations_from`] builds an error: line, column, reason.
type ErrorAt<'a> = &'a dyn Fn(Option<u64>, Option<&str>, String) -> Error;

/// Where each role's columns are in the header.
struct ColumnIndices {
    params: Vec<usize>,
    time: usize,
    outputs: Vec<usize>,
    demo: Option<usize>,
}

impl ColumnIndices {
    /// The header positions of `columns`, each of which must appear exactly once.
    fn find(
        header: &csv::StringRecord,
        columns: &CsvColumns,
        err: ErrorAt<'_>,
    ) -> Result<ColumnIndices> {
        let find = |name: &str| column_index(header, name, err);
        Ok(ColumnIndices {
            params: columns
                .params
                .iter()
                .map(|c| find(c))
                .collect::<Result<Vec<_>>>()?,
            time: find(&columns.time)?,
            outputs: columns
                .outputs
                .iter()
                .map(|c| find(c))
                .collect::<Result<Vec<_>>>()?,
            demo: columns.demo.as_deref().map(find).transpose()?,
        })
    }
}

/// The position of `name` in the header, which must hold it exactly once.
fn column_index(header: &csv::StringRecord, name: &str, err: ErrorAt<'_>) -> Result<usize> {
    let hits: Vec<usize> = header
        .iter()
        .enumerate()
        .filter(|(_, h)| *h == name)
        .map(|(i, _)| i)
        .collect();
    match hits.as_slice() {
        [i] => Ok(*i),
        [] => Err(err(
            Some(1),
            Some(name),
            format!(
                "no such column; the header has: {}",
                header
                    .iter()
                    .map(crate::names::shown)
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        )),
        _ => Err(err(
            Some(1),
            Some(name),
            format!("column appears {} times in the header", hits.len()),
        )),
    }
}

/// One data row, with what its errors name.
struct Row<'a> {
    record: &'a csv::StringRecord,
    header: &'a csv::StringRecord,
    line: u64,
}

impl<'a> Row<'a> {
    /// The finite number in column `idx`.
    fn cell(&self, idx: usize, err: ErrorAt<'_>) -> Result<f64> {
        let name = &self.header[idx];
        let text = self.record.get(idx).unwrap_or("");
        if text.is_empty() {
            return Err(err(Some(self.line), Some(name), "missing value".into()));
        }
        let v: f64 = text.parse().map_err(|_| {
            err(
                Some(self.line),
                Some(name),
                format!("`{}` is not a number", crate::names::shown(text)),
            )
        })?;
        finite(self.line, name, v, || crate::names::shown(text))
            .map_err(|p| err(p.at, p.column.as_deref(), p.reason))
    }

    /// The non-empty demonstration name in column `idx`.
    fn name(&self, idx: usize, err: ErrorAt<'_>) -> Result<&'a str> {
        let name = self.record.get(idx).unwrap_or("");
        if name.is_empty() {
            return Err(err(
                Some(self.line),
                Some(&self.header[idx]),
                "missing value".into(),
            ));
        }
        Ok(name)
    }
}

fn csv_reason(e: &csv::Error) -> String {
    match e.kind() {
        csv::ErrorKind::UnequalLengths {
            expected_len, len, ..
        } => format!("row has {len} cells, the header has {expected_len}"),
        csv::ErrorKind::Utf8 { .. } => "not valid UTF-8".to_string(),
        _ => e.to_string(),
    }
}

/// Writes a task's demonstrations as CSV (columns `demo`, parameters, time, outputs), atomically.
///
/// Numbers are written in Rust's shortest round-trip form, so reading the file back is lossless.
pub fn write_task(path: &Path, task: &Task) -> Result<()> {
    write_atomically(path, |w| {
        let mut out = csv::Writer::from_writer(w);
        let mut header = vec!["demo".to_string()];
        header.extend(task.params.iter().cloned());
        header.push(task.time.clone());
        header.extend(task.outputs.iter().cloned());
        out.write_record(&header).map_err(std::io::Error::other)?;
        let d = task.outputs.len();
        for (k, demo) in task.demos.iter().enumerate() {
            for i in 0..demo.len() {
                let mut row = vec![k.to_string()];
                row.extend(demo.gamma.iter().map(f64::to_string));
                row.push(demo.time[i].to_string());
                row.extend(demo.value(i, d).iter().map(f64::to_string));
                out.write_record(&row).map_err(std::io::Error::other)?;
            }
        }
        out.flush()?;
        Ok(())
    })
}
