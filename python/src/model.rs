//! `NativeModel`: a trained model held by Python. Prediction over arrays (GIL released,
//! in parallel), the model file, the equations as `eqln show` prints them, guaranteed bounds,
//! the Pareto front and other picks, and the code `eqln export` writes.

use std::path::PathBuf;

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

use eqln_codegen::equations::{model_equations, Format};
use eqln_codegen::export::{export, ExportOptions, Exported, Lang};
use eqln_codegen::files::{header_name_for, write_exported};
use eqln_codegen::options::{MathLib, Precision};
use eqln_core::domain::Interval;
use eqln_core::expr::interval::{pieces_for, BOUND_CELLS};
use eqln_core::expr::{model_dag, Dag};
use eqln_core::model::{Model, Pick};
use eqln_core::syntax::named_ranges;

use crate::errors::{codegen_error, config, core_error, write_error};

/// Points per block of `predict`: each node's values over a block stay in the cache.
const BLOCK: usize = 256;

/// A trained TP-EQLN model (wrapped by `eqln.Model`).
#[pyclass(module = "eqln._eqln", frozen)]
pub struct NativeModel {
    model: Model,
    /// The network as an expression DAG (zero weights gone), which `predict` evaluates: the
    /// network's values to round-off at a fraction of its dense forward pass's cost.
    dag: Dag,
}

impl NativeModel {
    pub fn new(model: Model) -> NativeModel {
        let dag = model_dag(&model);
        NativeModel { model, dag }
    }

    /// The region `given` names (`(name, lo, hi)` over parameters and time), the rest the
    /// feature box and time range.
    fn region(&self, given: Option<Vec<(String, f64, f64)>>) -> PyResult<Vec<Interval>> {
        let mut region = self.model.input_region();
        if let Some(list) = given {
            let mut names = self.model.params.clone();
            names.push(self.model.time.clone());
            let named = named_ranges("region", &list, &names).map_err(core_error)?;
            for (slot, iv) in region.iter_mut().zip(named) {
                if let Some(iv) = iv {
                    *slot = iv;
                }
            }
        }
        Ok(region)
    }
}

/// Loads a model file (every check of `eqln show`'s loader applies).
#[pyfunction]
pub fn load(path: PathBuf) -> PyResult<NativeModel> {
    Ok(NativeModel::new(Model::load(&path).map_err(core_error)?))
}

/// A model from the text of a model file; `origin` names it in errors.
#[pyfunction]
#[pyo3(signature = (text, origin="<string>".to_string()))]
pub fn from_json(text: &str, origin: String) -> PyResult<NativeModel> {
    let model = Model::from_json(text, std::path::Path::new(&origin)).map_err(core_error)?;
    Ok(NativeModel::new(model))
}

#[pymethods]
impl NativeModel {
    /// Task-parameter names, in input order.
    #[getter]
    fn params(&self) -> Vec<String> {
        self.model.params.clone()
    }

    /// The time input's name.
    #[getter]
    fn time(&self) -> String {
        self.model.time.clone()
    }

    /// Output names.
    #[getter]
    fn outputs(&self) -> Vec<String> {
        self.model.outputs.clone()
    }

    /// `(feature_box, training_box, time_range)`: lists of `(lo, hi)`.
    #[allow(clippy::type_complexity)]
    fn domain(&self) -> (Vec<(f64, f64)>, Vec<(f64, f64)>, (f64, f64)) {
        let pairs = |b: &[Interval]| b.iter().map(|[a, b]| (*a, *b)).collect();
        let d = &self.model.domain;
        (
            pairs(&d.feature_box),
            pairs(&d.training_box),
            (d.time[0], d.time[1]),
        )
    }

    /// Workspace bounds per output, if the model has them.
    fn workspace(&self) -> Option<Vec<(f64, f64)>> {
        self.model
            .workspace
            .as_ref()
            .map(|w| w.min.iter().zip(&w.max).map(|(a, b)| (*a, *b)).collect())
    }

    /// Parameters that are not exactly zero.
    fn nonzero_count(&self) -> usize {
        self.model.nonzero_count()
    }

    /// The model file's text (what `save` writes).
    fn to_json(&self) -> String {
        self.model.to_json()
    }

    /// Writes the model file atomically.
    fn save(&self, path: PathBuf) -> PyResult<()> {
        self.model.save(&path).map_err(core_error)
    }

    /// Every output at each row: `gamma` is `(n, params)` and `t` is `(n,)`, both float64;
    /// returns `(n, outputs)`. Evaluated over blocks of points in parallel, the GIL released.
    fn predict<'py>(
        &self,
        py: Python<'py>,
        gamma: PyReadonlyArray2<'py, f64>,
        t: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let k = self.model.params.len();
        let d = self.model.outputs.len();
        let shape = gamma.shape();
        let n = t.len();
        if shape[1] != k || shape[0] != n {
            return Err(PyValueError::new_err(format!(
                "gamma has shape ({}, {}) and t ({n},); the model wants ({n}, {k}) for its \
                 parameters [{}] and ({n},) for `{}`",
                shape[0],
                shape[1],
                self.model.params.join(", "),
                self.model.time
            )));
        }
        let gamma = gamma.as_slice()?;
        let t = t.as_slice()?;
        let dag = &self.dag;
        let out = py.detach(|| {
            let mut out = vec![0.0; n * d];
            out.par_chunks_mut(BLOCK * d.max(1))
                .enumerate()
                .for_each_init(Vec::new, |scratch, (c, block)| {
                    let first = c * BLOCK;
                    let input = |p: usize, i: usize| {
                        if i < k {
                            gamma[(first + p) * k + i]
                        } else {
                            t[first + p]
                        }
                    };
                    dag.block_values(block.len() / d.max(1), input, scratch, block);
                });
            out
        });
        let array = Array2::from_shape_vec((n, d), out)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(array.into_pyarray(py))
    }

    /// The equations as `eqln show` prints them (without its notes), in `format` (`text`,
    /// `latex` or `sympy`), constants to `digits` significant digits (`None`: all), recognised
    /// constants named when `snap`; `region` bounds the rounding check.
    #[pyo3(signature = (format="text", digits=None, snap=true, region=None))]
    fn equations(
        &self,
        format: &str,
        digits: Option<usize>,
        snap: bool,
        region: Option<Vec<(String, f64, f64)>>,
    ) -> PyResult<String> {
        let format = match format {
            "text" => Format::Text,
            "latex" => Format::Latex,
            "sympy" => Format::Sympy,
            other => {
                return Err(config(format!(
                    "format `{other}`: expected text, latex or sympy"
                )))
            }
        };
        if digits.is_some_and(|d| !(1..=17).contains(&d)) {
            return Err(config(format!(
                "digits={digits:?}: a number of significant digits from 1 to 17, or None"
            )));
        }
        let region = self.region(region)?;
        Ok(model_equations(&self.model, &region, digits, snap, format))
    }

    /// A guaranteed enclosure `(lo, hi)` of every output over `region` (default: the feature
    /// box and time range), as `eqln show --bounds` computes it.
    #[pyo3(signature = (region=None))]
    fn bounds(
        &self,
        py: Python<'_>,
        region: Option<Vec<(String, f64, f64)>>,
    ) -> PyResult<Vec<(f64, f64)>> {
        let region = self.region(region)?;
        let pieces = pieces_for(region.len(), BOUND_CELLS);
        let bounds = py.detach(|| self.dag.bounds_subdivided(&region, pieces));
        Ok(bounds.into_iter().map(|[a, b]| (a, b)).collect())
    }

    /// The Pareto front of every network (a model from the `default` search), as dicts: the
    /// network's outputs, position `k`, whether it is picked, its scores and family, and its
    /// equations (text, 3 significant digits, as `eqln show --pareto` prints them).
    fn front<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let Some(record) = self.model.search_record() else {
            return Err(config(
                "the model has no Pareto front (it was not trained by the default search)".into(),
            ));
        };
        let region = self.model.input_region();
        let mut rows = Vec::new();
        for (network, f) in record.networks.iter().enumerate() {
            let outputs: Vec<&str> = f
                .outputs
                .iter()
                .map(|&o| self.model.outputs[o].as_str())
                .collect();
            for (k, e) in f.front.iter().enumerate() {
                let row = PyDict::new(py);
                row.set_item("network", network)?;
                row.set_item("outputs", &outputs)?;
                row.set_item("k", k)?;
                row.set_item("picked", k == f.picked)?;
                row.set_item("complexity", e.complexity)?;
                row.set_item("score", e.score)?;
                row.set_item("edge_mse", e.edge_mse)?;
                row.set_item("level_mse", e.level_mse)?;
                row.set_item("steps_mse", e.steps_mse)?;
                row.set_item("training_mse", e.training_mse)?;
                row.set_item("family", &e.family)?;
                row.set_item("l1", e.l1)?;
                let single = self.model.candidate(f, e);
                let text = model_equations(&single, &region, Some(3), true, Format::Text);
                row.set_item("equation", text.trim_end())?;
                rows.push(row);
            }
        }
        Ok(rows)
    }

    /// The model with other front candidates: `K` (the K-th simplest of every network) or
    /// `OUTPUT=K,...`, as `--pick` takes them.
    fn pick(&self, spec: &str) -> PyResult<NativeModel> {
        let pick = Pick::parse(spec).map_err(|e| config(format!("pick `{spec}`: {e}")))?;
        Ok(NativeModel::new(
            self.model.with_pick(&pick).map_err(core_error)?,
        ))
    }

    /// The code `eqln export` writes: `(main, header)` (the header only for C with a separate
    /// source). With `path`, also written there (and the header beside it as `.h`), atomically;
    /// `model_name` is the model file named in the code's comment.
    #[pyo3(signature = (lang, *, name="traj".to_string(), precision="f64", math="std",
        derivatives=false, clamp=false, header_only=false, model_name="model.json".to_string(),
        path=None))]
    #[allow(clippy::too_many_arguments)]
    fn export(
        &self,
        lang: &str,
        name: String,
        precision: &str,
        math: &str,
        derivatives: bool,
        clamp: bool,
        header_only: bool,
        model_name: String,
        path: Option<PathBuf>,
    ) -> PyResult<(String, Option<String>)> {
        let lang = match lang {
            "rust" => Lang::Rust,
            "c" => Lang::C,
            other => return Err(config(format!("lang `{other}`: expected rust or c"))),
        };
        if header_only && lang != Lang::C {
            return Err(config("header_only applies to lang=\"c\" only".into()));
        }
        let precision = match precision {
            "f64" => Precision::F64,
            "f32" => Precision::F32,
            other => return Err(config(format!("precision `{other}`: expected f64 or f32"))),
        };
        let math = match math {
            "std" => MathLib::Std,
            "builtin" => MathLib::Builtin,
            other => return Err(config(format!("math `{other}`: expected std or builtin"))),
        };
        let header_name = match &path {
            Some(p) if !header_only => header_name_for(p),
            _ => None,
        }
        .unwrap_or_else(|| format!("{name}.h"));
        let options = ExportOptions {
            lang,
            name,
            precision,
            math,
            derivatives,
            clamp,
            header_only,
            model_name,
            header_name,
        };
        let exported = export(&self.model, &options).map_err(codegen_error)?;
        if let Some(p) = &path {
            write_exported(&exported, p).map_err(write_error)?;
        }
        let Exported { main, header } = exported;
        Ok((main, header))
    }
}
