//! `fit_table`: demonstrations in, a trained model out, by the CLI's own route
//! (`eqln train --csv`): the table read with the CSV reader's checks, the boxes defaulted as
//! there, the preset's configuration with the same overrides, then the search or the trainer.
//! And `builtin_task`: a built-in task's rows and what `eqln train --csv` is told about them.

use std::sync::atomic::{AtomicUsize, Ordering};

use numpy::PyReadonlyArray1;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use eqln_core::data::csv_file::CsvColumns;
use eqln_core::data::table::{read_table, Table, TableColumn};
use eqln_core::data::{task_from_demonstrations, BuiltinTask, GivenBoxes, NetworkPreset, Task};
use eqln_core::overrides::Overrides;
use eqln_core::search::{network_groups, search, shard_candidates, Observer, SearchConfig, Shard};
use eqln_core::syntax::{named_ranges, parse_groups};
use eqln_core::train::{train_with_checkpoint, Preset, TrainConfig};

use crate::errors::{config, core_error};
use crate::model::NativeModel;
use crate::running::{run_interruptibly, Tracker};

/// A column as Python hands it over: numbers, borrowed from a float64 array, or labels.
enum Column<'py> {
    Numbers(PyReadonlyArray1<'py, f64>),
    Labels(Vec<String>),
}

/// `(name, lo, hi)` triples for each named range.
type Ranges = Option<Vec<(String, f64, f64)>>;

/// Trains a model on the demonstrations in `columns` (a list of `(name, column)`, each column
/// a 1-D float64 array or a list of labels). See `eqln.fit` for the arguments.
#[pyfunction]
#[pyo3(signature = (
    columns, *, params, time, outputs, demo=None, name="demos".to_string(), origin="demos".to_string(),
    train_box=None, feature_box=None, workspace=None, preset="default".to_string(), layers=None,
    units=None, networks=None, config_json=None, epochs=None, batch_size=None, seed=None,
    restarts=None, lr=None, l1=None, time_budget=None, progress=None,
))]
#[allow(clippy::too_many_arguments)]
pub fn fit_table(
    py: Python<'_>,
    columns: Vec<(String, Bound<'_, PyAny>)>,
    params: Vec<String>,
    time: String,
    outputs: Vec<String>,
    demo: Option<String>,
    name: String,
    origin: String,
    train_box: Ranges,
    feature_box: Ranges,
    workspace: Ranges,
    preset: String,
    layers: Option<usize>,
    units: Option<usize>,
    networks: Option<String>,
    config_json: Option<String>,
    epochs: Option<usize>,
    batch_size: Option<usize>,
    seed: Option<u64>,
    restarts: Option<usize>,
    lr: Option<f64>,
    l1: Option<f64>,
    time_budget: Option<f64>,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<NativeModel> {
    let columns_of = CsvColumns {
        params,
        time,
        outputs,
        demo,
    };
    let task = task_of(
        &columns,
        &columns_of,
        &name,
        origin,
        train_box,
        feature_box,
        workspace,
    )?;
    let groups = match &networks {
        None => Vec::new(),
        Some(text) => parse_groups(text, &task.outputs).map_err(core_error)?,
    };
    let overrides = Overrides {
        patch: config_json,
        epochs,
        batch_size,
        seed,
        restarts,
        learning_rate: lr,
        l1,
    };
    let tracker = Tracker::default();
    let progress = progress.as_ref();
    let model = match preset.as_str() {
        "default" => {
            if time_budget.is_some_and(|s| !(s.is_finite() && s > 0.0)) {
                return Err(config(format!(
                    "time_budget={time_budget:?}: must be a positive number of seconds"
                )));
            }
            let mut config = overrides
                .search(SearchConfig::standard())
                .map_err(core_error)?;
            if layers.is_some() || units.is_some() {
                let shape = [layers.unwrap_or(1), units.unwrap_or(1)];
                config.space = config.space.with_shapes(&[shape]);
            }
            run_interruptibly(py, &tracker, progress, || {
                search_with(&task, &config, &groups, &tracker, time_budget)
            })?
        }
        "paper" => {
            if time_budget.is_some() {
                return Err(config(
                    "time_budget limits the default preset's search; the paper preset runs its epochs"
                        .into(),
                ));
            }
            let net = NetworkPreset::for_demonstrations(layers, units);
            let config = overrides
                .train(TrainConfig::paper(&net))
                .map_err(core_error)?;
            run_interruptibly(py, &tracker, progress, || {
                train_with(&task, &config, &groups, &tracker)
            })?
        }
        other => {
            return Err(config(format!(
                "unknown preset `{other}`; known: default, paper"
            )))
        }
    };
    Ok(NativeModel::new(model.map_err(core_error)?))
}

/// The task of the table: its demonstrations read with the CSV route's checks, its boxes given
/// or defaulted as `eqln train --csv` defaults them.
fn task_of(
    columns: &[(String, Bound<'_, PyAny>)],
    of: &CsvColumns,
    name: &str,
    origin: String,
    train_box: Ranges,
    feature_box: Ranges,
    workspace: Ranges,
) -> PyResult<Task> {
    let held: Vec<(String, Column<'_>)> = columns
        .iter()
        .map(|(name, value)| Ok((name.clone(), column(name, value)?)))
        .collect::<PyResult<_>>()?;
    let mut table = Table {
        origin,
        columns: Vec::with_capacity(held.len()),
    };
    for (name, column) in &held {
        let column = match column {
            // Zero-copy where the array is contiguous; the wrapper makes it so.
            Column::Numbers(array) => TableColumn::Numbers(
                array
                    .as_slice()
                    .map_err(|e| PyTypeError::new_err(format!("column `{name}`: {e}")))?,
            ),
            Column::Labels(labels) => TableColumn::Labels(labels),
        };
        table.columns.push((name.clone(), column));
    }
    let demos = read_table(&table, of).map_err(core_error)?;
    let ranges = |flag: &str, given: &Ranges, names: &[String]| match given {
        Some(list) => named_ranges(flag, list, names).map_err(core_error),
        None => Ok(vec![None; names.len()]),
    };
    let given = GivenBoxes {
        training: ranges("train_box", &train_box, &of.params)?,
        feature: ranges("feature_box", &feature_box, &of.params)?,
        workspace: match &workspace {
            Some(_) => Some(ranges("workspace", &workspace, &of.outputs)?),
            None => None,
        },
    };
    task_from_demonstrations(name, of, demos, &given).map_err(core_error)
}

fn column<'py>(name: &str, value: &Bound<'py, PyAny>) -> PyResult<Column<'py>> {
    if let Ok(array) = value.extract::<PyReadonlyArray1<'py, f64>>() {
        return Ok(Column::Numbers(array));
    }
    if let Ok(labels) = value.extract::<Vec<String>>() {
        return Ok(Column::Labels(labels));
    }
    Err(PyTypeError::new_err(format!(
        "column `{name}`: expected a 1-D float64 array or a list of str, got {}",
        value.get_type().name()?
    )))
}

/// The default preset's search, reporting decided candidates.
fn search_with(
    task: &Task,
    config: &SearchConfig,
    groups: &[Vec<usize>],
    tracker: &Tracker,
    time_budget: Option<f64>,
) -> eqln_core::Result<eqln_core::model::Model> {
    let total = shard_candidates(config, network_groups(task, groups).len(), Shard::WHOLE);
    tracker.report(0, total, None);
    let deadline =
        time_budget.map(|s| std::time::Instant::now() + std::time::Duration::from_secs_f64(s));
    let stop = || tracker.cancelled() || deadline.is_some_and(|d| std::time::Instant::now() >= d);
    let observer = Observer {
        search: &|p| tracker.report(p.done, p.total, Some(p.best)),
        training: &|_| tracker.check(),
        checkpoint: None,
        stop: Some(&stop),
    };
    search(task, config, groups, &observer)
}

/// The paper preset's trainer, reporting epochs over every start of every network.
fn train_with(
    task: &Task,
    config: &TrainConfig,
    groups: &[Vec<usize>],
    tracker: &Tracker,
) -> eqln_core::Result<eqln_core::model::Model> {
    let starts = groups.len().max(1) * config.restarts;
    let total = starts * config.schedule.epochs;
    let epochs: Vec<AtomicUsize> = (0..starts).map(|_| AtomicUsize::new(0)).collect();
    tracker.report(0, total, None);
    let progress = |p: &eqln_core::train::Progress| {
        if let Some(slot) = epochs.get(p.network * config.restarts + p.restart) {
            slot.store(p.epoch + 1, Ordering::Relaxed);
        }
        let done = epochs.iter().map(|e| e.load(Ordering::Relaxed)).sum();
        tracker.report(done, total, None);
    };
    let mut report = train_with_checkpoint(task, config, groups, &progress, &|_| {})?;
    if let Some(training) = report.model.training.as_object_mut() {
        training.insert("preset".into(), Preset::Paper.name().into());
    }
    Ok(report.model)
}

/// A built-in task as a table: `(columns, spec)`, where `columns` maps each column name (the
/// demonstration index `demo`, the parameters, time and outputs) to a list of values, and
/// `spec` holds `eqln.fit`'s arguments for it (names, boxes, workspace, task name), so that
/// `fit(table, **spec)` trains on what `eqln train --task NAME` trains on.
#[pyfunction]
pub fn builtin_task<'py>(
    py: Python<'py>,
    name: &str,
) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyDict>)> {
    let kind = BuiltinTask::from_name(name).map_err(core_error)?;
    let task = kind.task();
    let columns = PyDict::new(py);
    let d = task.outputs.len();
    let mut demo = Vec::new();
    let mut gamma: Vec<Vec<f64>> = vec![Vec::new(); task.params.len()];
    let mut time = Vec::new();
    let mut values: Vec<Vec<f64>> = vec![Vec::new(); d];
    for (k, dm) in task.demos.iter().enumerate() {
        for i in 0..dm.len() {
            demo.push(k as i64);
            for (col, g) in gamma.iter_mut().zip(&dm.gamma) {
                col.push(*g);
            }
            time.push(dm.time[i]);
            for (col, v) in values.iter_mut().zip(dm.value(i, d)) {
                col.push(*v);
            }
        }
    }
    columns.set_item("demo", demo)?;
    for (name, col) in task.params.iter().zip(gamma) {
        columns.set_item(name, col)?;
    }
    columns.set_item(&task.time, time)?;
    for (name, col) in task.outputs.iter().zip(values) {
        columns.set_item(name, col)?;
    }
    let spec = PyDict::new(py);
    spec.set_item("params", &task.params)?;
    spec.set_item("time", &task.time)?;
    spec.set_item("outputs", &task.outputs)?;
    spec.set_item("demo", "demo")?;
    spec.set_item("name", &task.name)?;
    let boxes = |b: &[[f64; 2]], names: &[String]| -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        for (n, [lo, hi]) in names.iter().zip(b) {
            dict.set_item(n, (*lo, *hi))?;
        }
        Ok(dict)
    };
    spec.set_item("train_box", boxes(&task.domain.training_box, &task.params)?)?;
    spec.set_item(
        "feature_box",
        boxes(&task.domain.feature_box, &task.params)?,
    )?;
    if let Some(ws) = &task.workspace {
        let pairs: Vec<[f64; 2]> = ws.min.iter().zip(&ws.max).map(|(a, b)| [*a, *b]).collect();
        spec.set_item("workspace", boxes(&pairs, &task.outputs)?)?;
    }
    Ok((columns, spec))
}
