//! Rust errors as the exception classes of `catenary_rt.errors`.

use catenary_core::simulation::StateError;
use catenary_core::{ModelError, ScenarioError, StepError};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyType;

/// The exception classes of `catenary_rt.errors` (defined in Python, so that they exist without
/// this module), looked up once.
pub(crate) fn error_type<'py>(
    py: Python<'py>,
    cell: &'static PyOnceLock<Py<PyType>>,
    name: &str,
) -> Bound<'py, PyType> {
    match cell.import(py, "catenary_rt.errors", name) {
        Ok(t) => t.clone(),
        Err(_) => py.get_type::<PyRuntimeError>(),
    }
}

static SCENARIO_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static MODEL_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static MEMORY_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static STEP_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static STATE_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();

pub(crate) fn scenario_error(py: Python<'_>, e: &ScenarioError) -> PyErr {
    let err = PyErr::from_type(error_type(py, &SCENARIO_ERROR, "ScenarioError"), e.to_string());
    let _ = err.value(py).setattr("key", e.key());
    err
}

pub(crate) fn model_error(py: Python<'_>, e: &ModelError) -> PyErr {
    match e {
        ModelError::Scenario(s) => scenario_error(py, s),
        ModelError::Memory { .. } => {
            PyErr::from_type(error_type(py, &MEMORY_ERROR, "InsufficientMemoryError"), e.to_string())
        }
        ModelError::Request { .. } => pyo3::exceptions::PyValueError::new_err(e.to_string()),
        other => PyErr::from_type(error_type(py, &MODEL_ERROR, "ModelError"), other.to_string()),
    }
}

pub(crate) fn step_error(py: Python<'_>, e: &StepError) -> PyErr {
    let err = PyErr::from_type(error_type(py, &STEP_ERROR, "StepError"), e.to_string());
    let (step, time) = match e {
        StepError::Diverged { step, time, .. }
        | StepError::Factor { step, time, .. }
        | StepError::Finished { step, time } => (*step, *time),
    };
    let _ = err.value(py).setattr("step", step);
    let _ = err.value(py).setattr("time", time);
    err
}

/// A state that does not fit the simulation, or bytes that are not a state.
pub(crate) fn state_error(py: Python<'_>, e: &StateError) -> PyErr {
    PyErr::from_type(error_type(py, &STATE_ERROR, "StateError"), e.to_string())
}

/// The exception classes the module re-exports, by name.
pub(crate) fn exported(py: Python<'_>) -> [(&'static str, Bound<'_, PyType>); 5] {
    [
        ("ScenarioError", error_type(py, &SCENARIO_ERROR, "ScenarioError")),
        ("ModelError", error_type(py, &MODEL_ERROR, "ModelError")),
        ("InsufficientMemoryError", error_type(py, &MEMORY_ERROR, "InsufficientMemoryError")),
        ("StepError", error_type(py, &STEP_ERROR, "StepError")),
        ("StateError", error_type(py, &STATE_ERROR, "StateError")),
    ]
}
