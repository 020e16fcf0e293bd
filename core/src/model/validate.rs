//! Checks that a parsed model file is consistent: names (the rule of [`crate::names`]), boxes, unit counts against matrix
//! shapes, output coverage, finite numbers, and size limits. Each failure is `(place, reason)`.

use super::wire::{ModelFile, NetworkFile};
use crate::domain::Interval;
use crate::names::{check_name, quoted};

/// Widest hidden layer accepted (pre-activations), so absurd files fail fast.
pub const MAX_LAYER_WIDTH: usize = 4096;
/// Most hidden layers accepted.
pub const MAX_LAYERS: usize = 64;

type Failure = (String, String);

pub(super) fn model_file(f: &ModelFile) -> Result<(), Failure> {
    model_names(f)?;
    model_domain(f)?;
    model_networks(f)
}

fn fail<T>(place: &str, reason: String) -> Result<T, Failure> {
    Err((place.to_string(), reason))
}

/// Every name valid, and none both an input and an output.
fn model_names(f: &ModelFile) -> Result<(), Failure> {
    names("params", &f.params, true)?;
    names("outputs", &f.outputs, false)?;
    if let Err(problem) = check_name(&f.time) {
        return fail("time", problem.to_string());
    }
    if f.params.contains(&f.time) {
        return fail(
            "time",
            format!("{} is also a parameter name", quoted(&f.time)),
        );
    }
    for (i, o) in f.outputs.iter().enumerate() {
        if f.params.contains(o) || *o == f.time {
            return fail(
                &format!("outputs[{i}]"),
                format!("{} is also the name of an input", quoted(o)),
            );
        }
    }
    Ok(())
}

/// The boxes one interval per parameter, the training box inside the feature box, and the
/// workspace one ordered pair of finite bounds per output.
fn model_domain(f: &ModelFile) -> Result<(), Failure> {
    let n = f.params.len();
    let d = f.outputs.len();
    for (key, b) in [
        ("domain.feature_box", &f.domain.feature_box),
        ("domain.training_box", &f.domain.training_box),
    ] {
        if b.len() != n {
            return fail(key, format!("{} intervals for {n} parameters", b.len()));
        }
        for (i, iv) in b.iter().enumerate() {
            interval(&format!("{key}[{i}]"), iv, false)?;
        }
    }
    interval("domain.time", &f.domain.time, true)?;
    for (i, (fb, tb)) in f
        .domain
        .feature_box
        .iter()
        .zip(&f.domain.training_box)
        .enumerate()
    {
        if tb[0] < fb[0] || tb[1] > fb[1] {
            return fail(
                &format!("domain.training_box[{i}]"),
                format!(
                    "[{}, {}] is not inside the feature box [{}, {}]",
                    tb[0], tb[1], fb[0], fb[1]
                ),
            );
        }
    }
    if let Some(ws) = &f.workspace {
        for (key, v) in [("workspace.min", &ws.min), ("workspace.max", &ws.max)] {
            if v.len() != d {
                return fail(key, format!("{} bounds for {d} outputs", v.len()));
            }
            finite(key, v)?;
        }
        for (i, (lo, hi)) in ws.min.iter().zip(&ws.max).enumerate() {
            if lo > hi {
                return fail(&format!("workspace.min[{i}]"), format!("{lo} > max {hi}"));
            }
        }
    }
    Ok(())
}

/// At least one network; together they produce every output exactly once, each with layer
/// shapes that fit its unit counts.
fn model_networks(f: &ModelFile) -> Result<(), Failure> {
    let n = f.params.len();
    let d = f.outputs.len();
    if f.networks.is_empty() {
        return fail("networks", "no networks".into());
    }
    let mut produced = vec![None; d];
    for (k, net) in f.networks.iter().enumerate() {
        let at = format!("networks[{k}]");
        if net.outputs.is_empty() {
            return fail(
                &format!("{at}.outputs"),
                "a network must produce an output".into(),
            );
        }
        for (j, &o) in net.outputs.iter().enumerate() {
            let place = format!("{at}.outputs[{j}]");
            if o >= d {
                return fail(&place, format!("output {o} does not exist ({d} outputs)"));
            }
            if let Some(prev) = produced[o] {
                return fail(
                    &place,
                    format!(
                        "output {o} ({}) is already produced by networks[{prev}]",
                        quoted(&f.outputs[o])
                    ),
                );
            }
            produced[o] = Some(k);
        }
        network_shapes(&at, net, n + 1)?;
    }
    if let Some(o) = produced.iter().position(Option::is_none) {
        return fail(
            "networks",
            format!("no network produces output {o} ({})", quoted(&f.outputs[o])),
        );
    }
    Ok(())
}

/// The layer shapes of one network record against its unit counts; `at` is its place.
pub(super) fn network_shapes(at: &str, net: &NetworkFile, inputs: usize) -> Result<(), Failure> {
    let fail = |place: &str, reason: String| Err((place.to_string(), reason));
    if net.hidden.len() > MAX_LAYERS {
        return fail(
            &format!("{at}.hidden"),
            format!(
                "{} layers exceed the limit of {MAX_LAYERS}",
                net.hidden.len()
            ),
        );
    }
    let mut cols = inputs;
    for (l, layer) in net.hidden.iter().enumerate() {
        let place = format!("{at}.hidden[{l}]");
        let rows = layer.units.pre_activations();
        if layer.units.outputs() == 0 {
            return fail(&format!("{place}.units"), "the layer has no units".into());
        }
        if rows > MAX_LAYER_WIDTH {
            return fail(
                &format!("{place}.units"),
                format!("{rows} pre-activations exceed the limit of {MAX_LAYER_WIDTH}"),
            );
        }
        matrix(
            &place,
            &layer.weights,
            &layer.bias,
            rows,
            cols,
            "pre-activation rows (unit counts: product and division units take two)",
        )?;
        cols = layer.units.outputs();
    }
    matrix(
        &format!("{at}.output"),
        &net.output.weights,
        &net.output.bias,
        net.outputs.len(),
        cols,
        "rows (one per network output)",
    )?;
    Ok(())
}

fn names(key: &str, list: &[String], may_be_empty: bool) -> Result<(), Failure> {
    if list.is_empty() && !may_be_empty {
        return Err((key.into(), "empty list".into()));
    }
    for (i, name) in list.iter().enumerate() {
        if let Err(problem) = check_name(name) {
            return Err((format!("{key}[{i}]"), problem.to_string()));
        }
        if list[..i].contains(name) {
            return Err((
                format!("{key}[{i}]"),
                format!("{} appears twice", quoted(name)),
            ));
        }
    }
    Ok(())
}

fn interval(place: &str, iv: &Interval, strict: bool) -> Result<(), Failure> {
    finite(place, iv)?;
    if iv[0] > iv[1] || (strict && iv[0] == iv[1]) {
        return Err((
            place.into(),
            format!(
                "[{}, {}] is not an interval (lo must be below hi)",
                iv[0], iv[1]
            ),
        ));
    }
    Ok(())
}

fn finite(place: &str, v: &[f64]) -> Result<(), Failure> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err((format!("{place}[{i}]"), format!("{} is not finite", v[i]))),
        None => Ok(()),
    }
}

fn matrix(
    place: &str,
    weights: &[Vec<f64>],
    bias: &[f64],
    rows: usize,
    cols: usize,
    what: &str,
) -> Result<(), Failure> {
    if weights.len() != rows {
        return Err((
            format!("{place}.weights"),
            format!("{} rows, expected {rows} {what}", weights.len()),
        ));
    }
    for (r, row) in weights.iter().enumerate() {
        let at = format!("{place}.weights[{r}]");
        if row.len() != cols {
            return Err((
                at,
                format!(
                    "{} columns, expected {cols} (one per layer input)",
                    row.len()
                ),
            ));
        }
        finite(&at, row)?;
    }
    if bias.len() != rows {
        return Err((
            format!("{place}.bias"),
            format!("{} entries, expected {rows}", bias.len()),
        ));
    }
    finite(&format!("{place}.bias"), bias)
}
