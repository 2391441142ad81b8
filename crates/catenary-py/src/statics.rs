//! The catenary's static figures: the contact wire's elasticity along the span.

use catenary_core::elasticity::{static_elasticity as solve, ElasticityRequest};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::array;
use crate::{model_error, parse};

/// The static elasticity of scenario TOML `text` under `uplift_force` (N) along `spans` spans,
/// every `spacing` (m), the GIL released: {"positions" (m), "uplift" (m), "elasticity" (m/N),
/// "slack_droppers", "masts" (m), "uplift_force" (N), "section_spans", "first_span"}.
#[pyfunction]
pub(crate) fn static_elasticity<'py>(
    py: Python<'py>,
    text: &str,
    uplift_force: f64,
    spans: usize,
    spacing: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let scenario = parse(py, text, Vec::new())?;
    let request = ElasticityRequest { uplift_force, spans, spacing };
    let profile = py.detach(|| solve(&scenario, &request)).map_err(|e| model_error(py, &e))?;
    let d = PyDict::new(py);
    d.set_item("positions", array(py, &profile.positions))?;
    d.set_item("uplift", array(py, &profile.uplift))?;
    d.set_item("elasticity", array(py, &profile.elasticity))?;
    let slack: Vec<f64> = profile.slack_droppers.iter().map(|&n| n as f64).collect();
    d.set_item("slack_droppers", array(py, &slack))?;
    d.set_item("masts", array(py, &profile.masts))?;
    d.set_item("uplift_force", profile.uplift_force)?;
    d.set_item("section_spans", profile.section_spans)?;
    d.set_item("first_span", profile.first_span)?;
    Ok(d)
}

/// One array of values along the line.
type Column<'py> = Bound<'py, numpy::PyArray1<f64>>;

/// The contact wire's height deviation of scenario TOML `text` at line positions `positions` (m):
/// (deviation (m), slope (1), curvature (1/m)), zeros without an irregularity. A spectrum is
/// sampled over the positions' range.
#[pyfunction]
pub(crate) fn contact_wire_deviation<'py>(
    py: Python<'py>,
    text: &str,
    positions: Vec<f64>,
) -> PyResult<(Column<'py>, Column<'py>, Column<'py>)> {
    use catenary_core::irregularity::HeightDeviation;
    let scenario = parse(py, text, Vec::new())?;
    let range = positions.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    let table = scenario.catenary.irregularity.as_ref().and_then(|irr| HeightDeviation::compile(irr, range));
    let values: Vec<(f64, f64, f64)> =
        py.detach(|| positions.iter().map(|&x| table.as_ref().map_or((0.0, 0.0, 0.0), |t| t.at(x))).collect());
    let column = |k: usize| -> Vec<f64> { values.iter().map(|v| [v.0, v.1, v.2][k]).collect() };
    Ok((array(py, &column(0)), array(py, &column(1)), array(py, &column(2))))
}
