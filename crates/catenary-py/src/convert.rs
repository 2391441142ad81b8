//! Core values as numpy arrays and dicts.

use catenary_core::simulation::Simulation;
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

pub(crate) fn array<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    v.to_vec().into_pyarray(py)
}

/// Sets each `(name, values)` of `arrays` in `d` as a numpy array.
pub(crate) fn set_arrays(py: Python<'_>, d: &Bound<'_, PyDict>, arrays: &[(&str, &Vec<f64>)]) -> PyResult<()> {
    for (name, values) in arrays {
        d.set_item(*name, array(py, values))?;
    }
    Ok(())
}

pub(crate) fn describe<'py>(py: Python<'py>, sim: &dyn Simulation) -> PyResult<Bound<'py, PyDict>> {
    let m = sim.describe();
    let d = PyDict::new(py);
    d.set_item("dof", m.dof)?;
    d.set_item("frame", m.frame)?;
    d.set_item("time_step", m.time_step)?;
    set_arrays(
        py,
        &d,
        &[
            ("node_positions", &m.node_positions),
            ("mast_positions", &m.mast_positions),
            ("dropper_positions", &m.dropper_positions),
            ("dropper_unstretched_length", &m.dropper_unstretched_length),
            ("static_dropper_force", &m.static_dropper_force),
            ("static_dropper_slack", &m.static_dropper_slack),
            ("static_positions", &m.static_positions),
            ("static_carrier_displacement", &m.static_carrier_displacement),
            ("static_contact_displacement", &m.static_contact_displacement),
        ],
    )?;
    Ok(d)
}
