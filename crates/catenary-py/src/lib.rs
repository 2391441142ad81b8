//! Thin PyO3 adapter over catenary-core: numpy arrays out, the GIL released while stepping, Rust
//! errors mapped to Python exceptions. No logic of its own.

mod convert;
mod errors;
mod hil;
mod run;
mod statics;
mod stepper;

use catenary_core::scenario::{builtin, Signal};
use catenary_core::{Scenario, StepError};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

pub(crate) use errors::{model_error, scenario_error, step_error};
use run::PyRun;
use stepper::{PyState, PyStepper};

/// Longest stretch (s) a native stepping call runs before it looks for a pending signal
/// (Ctrl-C, SIGTERM): the call then returns the interrupt with the steps done kept.
const SIGNAL_CHECK_SECONDS: f64 = 0.1;

/// Runs `step` up to `steps` times with the GIL released, returning to Python every
/// [`SIGNAL_CHECK_SECONDS`] to honour signals. Returns the steps taken.
pub(crate) fn step_interruptibly(
    py: Python<'_>,
    steps: u64,
    mut step: impl FnMut(u64) -> Result<u64, StepError> + Send,
) -> PyResult<u64> {
    let mut done = 0;
    while done < steps {
        let todo = steps - done;
        let taken = py
            .detach(|| {
                let started = std::time::Instant::now();
                let mut taken = 0;
                while taken < todo && started.elapsed().as_secs_f64() < SIGNAL_CHECK_SECONDS {
                    let n = step((todo - taken).min(64))?;
                    if n == 0 {
                        break;
                    }
                    taken += n;
                }
                Ok(taken)
            })
            .map_err(|e| step_error(py, &e))?;
        done += taken;
        if taken == 0 {
            break;
        }
        py.check_signals()?;
    }
    Ok(done)
}

pub(crate) fn parse(py: Python<'_>, text: &str, overrides: Vec<(String, String)>) -> PyResult<Scenario> {
    Scenario::from_toml_with_overrides(text, &overrides).map_err(|e| scenario_error(py, &e))
}

/// Names of the built-in scenarios.
#[pyfunction]
fn builtin_names() -> Vec<&'static str> {
    builtin::names()
}

/// TOML text of a built-in scenario.
#[pyfunction]
fn builtin_text(py: Python<'_>, name: &str) -> PyResult<&'static str> {
    builtin::text(name).map_err(|e| scenario_error(py, &e))
}

/// Validates TOML text with overrides; returns the normalised scenario as (TOML, JSON).
#[pyfunction]
#[pyo3(signature = (text, overrides=Vec::new()))]
fn normalize_scenario(py: Python<'_>, text: &str, overrides: Vec<(String, String)>) -> PyResult<(String, String)> {
    let s = parse(py, text, overrides)?;
    let json = serde_json::to_string(&s).map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok((s.to_toml(), json))
}

/// The text files of an FMU for scenario TOML `text`: (modelDescription.xml,
/// resources/scenario.toml, resources/export.toml). `inputs` is "force" or "head_motion",
/// `fmi_version` 3 or 2.
#[pyfunction]
fn fmu_files(py: Python<'_>, text: &str, inputs: &str, fmi_version: u32) -> PyResult<(String, String, String)> {
    let s = parse(py, text, Vec::new())?;
    let inputs = match inputs {
        "force" => catenary_fmu::InputMode::Force,
        "head_motion" => catenary_fmu::InputMode::HeadMotion,
        other => return Err(PyValueError::new_err(format!("inputs = {other:?}: \"force\" or \"head_motion\""))),
    };
    let version = catenary_fmu::FmiVersion::from_number(fmi_version).map_err(PyValueError::new_err)?;
    let files = catenary_fmu::export(&s, inputs, version).map_err(PyValueError::new_err)?;
    Ok((files.model_description, files.scenario, files.options))
}

/// The FMU's variable table: (value reference, name, causality, unit, description, input mode or
/// "" for both), in table order.
#[pyfunction]
fn fmu_variables() -> Vec<(u32, &'static str, String, &'static str, &'static str, &'static str)> {
    use catenary_fmu::variables::{Carried, VARIABLES};
    VARIABLES
        .iter()
        .map(|v| {
            let mode = match v.carried {
                Carried::Always => "",
                Carried::With(catenary_fmu::InputMode::Force) => "force",
                Carried::With(catenary_fmu::InputMode::HeadMotion) => "head_motion",
            };
            (v.value_reference, v.name, format!("{:?}", v.causality).to_lowercase(), v.unit, v.description, mode)
        })
        .collect()
}

/// Validates a scenario given as JSON (the same schema); returns normalised TOML.
#[pyfunction]
fn scenario_from_json(py: Python<'_>, json: &str) -> PyResult<String> {
    Scenario::from_json(json).map(|s| s.to_toml()).map_err(|e| scenario_error(py, &e))
}

/// A JSON value as TOML value text, for overrides given as Python values.
#[pyfunction]
fn toml_value_from_json(py: Python<'_>, json: &str) -> PyResult<String> {
    catenary_core::scenario::toml_value_from_json(json).map_err(|e| scenario_error(py, &e))
}

/// The scenario format: (JSON Schema, reference rows), both as JSON text.
#[pyfunction]
fn scenario_schema() -> (String, String) {
    use catenary_core::scenario::schema;
    let rows = serde_json::to_string(&schema::reference()).expect("reference rows are JSON");
    (schema::json_schema().to_string(), rows)
}

/// Mass and stiffness matrices (4 x 4, DOFs [w1, phi1, w2, phi2]) of one resting-frame Hermite
/// beam element: rhoA (kg/m), EI (N m^2), T (N), length h (m).
#[pyfunction]
fn beam_element_matrices(
    mass_per_length: f64,
    bending_stiffness: f64,
    tension: f64,
    length: f64,
) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    use catenary_core::element::beam::{beam_element, BeamSection, UniformDamping};
    let section = BeamSection { mass_per_length, bending_stiffness, tension, stiffness_damping: 0.0 };
    let e = beam_element(&section, length, 0.0, &UniformDamping(0.0));
    (e.mass.iter().map(|r| r.to_vec()).collect(), e.stiffness.iter().map(|r| r.to_vec()).collect())
}

/// (name, unit, description) of every signal.
#[pyfunction]
fn signal_info() -> Vec<(&'static str, &'static str, &'static str)> {
    Signal::ALL.iter().map(|s| (s.name(), s.unit(), s.description())).collect()
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(builtin_names, m)?)?;
    m.add_function(wrap_pyfunction!(builtin_text, m)?)?;
    m.add_function(wrap_pyfunction!(normalize_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(scenario_from_json, m)?)?;
    m.add_function(wrap_pyfunction!(fmu_files, m)?)?;
    m.add_function(wrap_pyfunction!(fmu_variables, m)?)?;
    m.add_function(wrap_pyfunction!(signal_info, m)?)?;
    m.add_function(wrap_pyfunction!(scenario_schema, m)?)?;
    m.add_function(wrap_pyfunction!(toml_value_from_json, m)?)?;
    m.add_function(wrap_pyfunction!(beam_element_matrices, m)?)?;
    m.add_function(wrap_pyfunction!(statics::static_elasticity, m)?)?;
    m.add_function(wrap_pyfunction!(statics::contact_wire_deviation, m)?)?;
    m.add_function(wrap_pyfunction!(hil::serve, m)?)?;
    m.add_function(wrap_pyfunction!(hil::rig, m)?)?;
    m.add_class::<PyRun>()?;
    m.add_class::<PyStepper>()?;
    m.add_class::<PyState>()?;
    for (name, class) in errors::exported(m.py()) {
        m.add(name, class)?;
    }
    Ok(())
}
