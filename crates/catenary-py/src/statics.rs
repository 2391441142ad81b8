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
