//! Demonstrations from CSV: round trip of the built-in tasks, and clear errors for bad files.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;

use eqln_core::data::csv_file::{read_demonstrations, write_task, CsvColumns};
use eqln_core::data::BuiltinTask;
use eqln_core::Error;

fn columns(params: &[&str], time: &str, outputs: &[&str], demo: Option<&str>) -> CsvColumns {
    CsvColumns {
        params: params.iter().map(|s| s.to_string()).collect(),
        time: time.into(),
        outputs: outputs.iter().map(|s| s.to_string()).collect(),
        demo: demo.map(str::to_string),
    }
}

#[test]
fn built_in_tasks_round_trip_through_csv_exactly() {
    let dir = tempfile::tempdir().unwrap();
    for kind in [BuiltinTask::Toy, BuiltinTask::Phi2] {
        let task = kind.task();
        let path = dir.path().join(format!("{}.csv", kind.name()));
        write_task(&path, &task).unwrap();
        let params: Vec<&str> = task.params.iter().map(String::as_str).collect();
        let outputs: Vec<&str> = task.outputs.iter().map(String::as_str).collect();
        for demo_col in [Some("demo"), None] {
            let demos =
                read_demonstrations(&path, &columns(&params, &task.time, &outputs, demo_col))
                    .unwrap();
            assert_eq!(
                demos,
                task.demos,
                "{} with demo column {demo_col:?}",
                kind.name()
            );
        }
    }
}

fn read(text: &str, cols: &CsvColumns) -> Result<usize, Error> {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("d.csv");
    std::fs::write(&path, text).unwrap();
    read_demonstrations(&path, cols).map(|d| d.len())
}

#[test]
fn any_output_dimension_and_grouping_by_parameters() {
    let cols = columns(&["g"], "t", &["x", "y", "z", "qw", "qx", "qy", "qz"], None);
    let mut text = String::from("g,t,x,y,z,qw,qx,qy,qz\n");
    for g in [0.1, 0.2] {
        for t in [0.0, 0.5, 1.0] {
            text.push_str(&format!("{g},{t},1,2,3,1,0,0,0\n"));
        }
    }
    assert_eq!(read(&text, &cols).unwrap(), 2);
}

#[test]
fn bad_csv_files_name_line_and_column() {
    let cols = columns(&["g"], "t", &["x"], None);
    let cases = [
        ("g,t\n0,0\n", "line 1, column `x`", "no such column"),
        ("g,t,x,x\n0,0,1,1\n", "line 1, column `x`", "2 times"),
        ("g,t,x\n0,0,1\n0,0.5\n", "line 3", "2 cells"),
        (
            "g,t,x\n0,0,1\n0,0.5,abc\n",
            "line 3, column `x`",
            "`abc` is not a number",
        ),
        (
            "g,t,x\n0,0,1\n0,0.5,\n",
            "line 3, column `x`",
            "missing value",
        ),
        (
            "g,t,x\n0,0,1\n0,0.5,inf\n",
            "line 3, column `x`",
            "not finite",
        ),
        (
            "g,t,x\n0,0,1\n0,0.5,NaN\n",
            "line 3, column `x`",
            "not finite",
        ),
        (
            "g,t,x\n0,0,1\n0,0,2\n",
            "line 3, column `t`",
            "does not increase",
        ),
        ("g,t,x\n0,0,1\n", "line 2", "fewer than two time steps"),
        (
            "g,t,x\n0,0,1\n0,1,1\n1,0,1\n1,1,1\n0,2,1\n",
            "line 6",
            "interrupted",
        ),
        ("g,t,x\n", "header", "no data rows"),
    ];
    for (text, place, reason) in cases {
        let err = read(text, &cols).unwrap_err().to_string();
        assert!(
            err.contains(place),
            "{text:?}: `{err}` does not name {place}"
        );
        assert!(
            err.contains(reason),
            "{text:?}: `{err}` does not say {reason}"
        );
    }
    let with_demo = columns(&["g"], "t", &["x"], Some("run"));
    let err = read("run,g,t,x\na,0,0,1\na,1,1,1\n", &with_demo)
        .unwrap_err()
        .to_string();
    assert!(err.contains("line 3") && err.contains("differ"), "{err}");
    let err = read_demonstrations(Path::new("/no/such.csv"), &cols)
        .unwrap_err()
        .to_string();
    assert!(err.contains("/no/such.csv"), "{err}");
}

/// More rows than `MAX_ROWS` are refused with the line, instead of filling memory.
#[test]
fn row_limit_refuses_absurd_csv_files() {
    use std::fmt::Write;
    let mut text = String::with_capacity(14 * (eqln_core::data::csv_file::MAX_ROWS + 2));
    text.push_str("g,t,x\n");
    for i in 0..=eqln_core::data::csv_file::MAX_ROWS {
        let _ = writeln!(text, "0,{i},0");
    }
    let cols = columns(&["g"], "t", &["x"], None);
    let err = read(&text, &cols).unwrap_err().to_string();
    assert!(err.contains("more than 5000000 data rows"), "{err}");
    assert!(err.contains("line 5000002"), "{err}");
}
