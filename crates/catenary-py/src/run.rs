//! The batch run: a scenario advanced in chunks with the GIL released, its records as arrays.

use catenary_core::run::Run;
use numpy::{IntoPyArray, PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{array, describe};
use crate::errors::model_error;
use crate::{parse, step_interruptibly};

/// A batch run of a scenario, advanced in chunks.
#[pyclass(name = "Run", module = "catenary_rt._core")]
pub(crate) struct PyRun {
    run: Run,
    warnings: Vec<String>,
}

#[pymethods]
impl PyRun {
    /// `memory_limit`: refuse a run estimated to need more bytes than this.
    #[new]
    #[pyo3(signature = (text, overrides=Vec::new(), memory_limit=None))]
    fn new(py: Python<'_>, text: &str, overrides: Vec<(String, String)>, memory_limit: Option<u64>) -> PyResult<Self> {
        let scenario = parse(py, text, overrides)?;
        let run = py.detach(|| Run::with_memory_limit(&scenario, memory_limit)).map_err(|e| model_error(py, &e))?;
        Ok(PyRun { run, warnings: scenario.warnings() })
    }

    /// Advances up to `max_steps` steps with the GIL released; returns the steps taken. A signal
    /// (Ctrl-C) raises its exception within 0.1 s, the steps done kept.
    fn advance(&mut self, py: Python<'_>, max_steps: u64) -> PyResult<u64> {
        let run = &mut self.run;
        step_interruptibly(py, max_steps.min(run.remaining()), |n| run.advance(n))
    }

    #[getter]
    fn remaining(&self) -> u64 {
        self.run.remaining()
    }

    #[getter]
    fn failure(&self) -> Option<String> {
        self.run.failure.as_ref().map(|e| e.to_string())
    }

    /// Run statistics as a dict.
    fn statistics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.run.statistics();
        let d = PyDict::new(py);
        d.set_item("dof", s.dof)?;
        d.set_item("steps", s.steps)?;
        d.set_item("planned_steps", s.planned_steps)?;
        d.set_item("simulated_time_s", s.simulated_time_s)?;
        d.set_item("wall_time_s", s.wall_time_s)?;
        d.set_item("step_time_us_median", s.step_time_us_median)?;
        d.set_item("step_time_us_p99", s.step_time_us_p99)?;
        d.set_item("step_time_us_p999", s.step_time_us_p999)?;
        d.set_item("step_time_us_max", s.step_time_us_max)?;
        d.set_item("active_set_extra_iterations", s.active_set.extra_iterations)?;
        d.set_item("active_set_unsettled_steps", s.active_set.unsettled_steps)?;
        d.set_item("factorizations", s.active_set.factorizations)?;
        d.set_item("dropper_switches", s.active_set.switches)?;
        d.set_item("dropper_switch_reversals", s.active_set.reversals)?;
        Ok(d)
    }

    /// Per-step compute times (us) of the timed steps so far.
    fn step_times_us<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let t: Vec<f64> = self.run.step_times_us().iter().map(|&x| x as f64).collect();
        t.into_pyarray(py)
    }

    /// Recorded samples: {"time": (n,), signal: (n,) per sample, or (n, columns) per support,
    /// dropper or pantograph}.
    fn recorded<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let rec = &self.run.recorder;
        let d = PyDict::new(py);
        d.set_item("time", array(py, &rec.time))?;
        for ch in &rec.channels {
            let a = array(py, &ch.values);
            if !ch.signal.has_columns() {
                d.set_item(ch.signal.name(), a)?;
            } else {
                d.set_item(ch.signal.name(), a.reshape([rec.len(), ch.width])?)?;
            }
        }
        Ok(d)
    }

    /// Model description: mesh, supports, droppers and the static state.
    fn model_info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        describe(py, self.run.simulation.as_ref())
    }

    /// Non-fatal remarks on the scenario.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }
}
