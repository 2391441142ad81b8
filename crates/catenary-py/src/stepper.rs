//! Step-wise simulation for co-simulation, and its carried state as a value.

use catenary_core::run::build_within;
use catenary_core::scenario::Frame;
use catenary_core::simulation::{Observation, Simulation, State};
use numpy::{IntoPyArray, PyArray1, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyTuple};

use crate::convert::{array, describe};
use crate::errors::{model_error, state_error};
use crate::{parse, step_interruptibly};

/// Step-wise simulation for co-simulation: set the contact force, advance, read the contact point.
#[pyclass(name = "Stepper", module = "catenary_rt._core")]
pub(crate) struct PyStepper {
    sim: Box<dyn Simulation>,
    observation: Observation,
}

#[pymethods]
impl PyStepper {
    /// `memory_limit`: refuse a model estimated to need more bytes than this.
    #[new]
    #[pyo3(signature = (text, overrides=Vec::new(), memory_limit=None))]
    fn new(py: Python<'_>, text: &str, overrides: Vec<(String, String)>, memory_limit: Option<u64>) -> PyResult<Self> {
        let scenario = parse(py, text, overrides)?;
        let sim = py.detach(|| build_within(&scenario, memory_limit)).map_err(|e| model_error(py, &e))?;
        let observation = Observation::with_widths(sim.output_widths());
        Ok(PyStepper { sim, observation })
    }

    /// Advances `steps` steps natively (GIL released) with the current contact force. A signal
    /// (Ctrl-C) raises its exception within 0.1 s, the steps done kept.
    #[pyo3(signature = (steps=1))]
    fn advance(&mut self, py: Python<'_>, steps: u64) -> PyResult<u64> {
        let sim = &mut self.sim;
        step_interruptibly(py, steps, |n| (0..n).try_for_each(|_| sim.step()).map(|_| n))
    }

    #[getter]
    fn contact_force(&self) -> f64 {
        self.sim.contact_force()
    }
    #[setter]
    fn set_contact_force(&mut self, force: f64) -> PyResult<()> {
        if !force.is_finite() {
            return Err(PyValueError::new_err(format!("contact_force = {force}: must be a finite force in N")));
        }
        self.sim.set_contact_force(force);
        Ok(())
    }

    /// Commands a prescribed head (pantograph.head = "prescribed") for the end of the coming step.
    fn set_head_motion(&mut self, displacement: f64, velocity: f64) -> PyResult<()> {
        for (name, value, unit) in [("displacement", displacement, "m"), ("velocity", velocity, "m/s")] {
            if !value.is_finite() {
                return Err(PyValueError::new_err(format!("head {name} = {value}: must be finite ({unit})")));
            }
        }
        self.sim.set_head_motion(displacement, velocity);
        Ok(())
    }

    #[getter]
    fn time(&self) -> f64 {
        self.sim.time()
    }
    #[getter]
    fn step_index(&self) -> u64 {
        self.sim.step_index()
    }
    #[getter]
    fn time_step(&self) -> f64 {
        self.sim.time_step()
    }
    #[getter]
    fn dof(&self) -> usize {
        self.sim.dof_count()
    }
    #[getter]
    fn frame(&self) -> &'static str {
        match self.sim.frame() {
            Frame::Resting => "resting",
            Frame::Moving => "moving",
        }
    }

    /// Current outputs: scalars and (for vector signals) numpy arrays.
    fn observe<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.sim.observe(&mut self.observation);
        let o = &self.observation;
        let d = PyDict::new(py);
        d.set_item("time", o.time)?;
        d.set_item("pantograph_position", o.pantograph_position)?;
        d.set_item("contact_point_displacement", o.contact_point_displacement)?;
        d.set_item("contact_point_height", o.contact_point_height)?;
        d.set_item("contact_point_velocity", o.contact_point_velocity)?;
        d.set_item("contact_point_acceleration", o.contact_point_acceleration)?;
        d.set_item("contact_point_height_rate", o.contact_point_height_rate)?;
        d.set_item("contact_point_height_acceleration", o.contact_point_height_acceleration)?;
        d.set_item("support_uplift", array(py, &o.support_uplift))?;
        d.set_item("dropper_force", array(py, &o.dropper_force))?;
        d.set_item("dropper_slack", array(py, &o.dropper_slack))?;
        d.set_item("dropper_position", array(py, &o.dropper_position))?;
        d.set_item("contact_force", array(py, &o.contact_force))?;
        d.set_item("pantograph_head_displacement", array(py, &o.pantograph_head_displacement))?;
        d.set_item("contact_force_by_section", array(py, &o.contact_force_by_section))?;
        Ok(d)
    }

    /// (displacement m, velocity m/s, acceleration m/s^2) of the contact point.
    fn contact_point(&mut self) -> (f64, f64, f64, f64, f64) {
        self.sim.observe(&mut self.observation);
        let o = &self.observation;
        (
            o.contact_point_displacement,
            o.contact_point_velocity,
            o.contact_point_acceleration,
            o.contact_point_height,
            o.pantograph_position,
        )
    }

    /// The carried state now, as a value.
    fn snapshot(&self) -> PyState {
        PyState { state: self.sim.snapshot() }
    }

    /// Continues from `state`, a snapshot of a simulation of the same scenario. Allocates nothing.
    fn restore(&mut self, py: Python<'_>, state: &PyState) -> PyResult<()> {
        self.sim.restore(&state.state).map_err(|e| state_error(py, &e))
    }

    /// Back to the state at t = 0. Allocates nothing.
    fn reset(&mut self) {
        self.sim.reset()
    }

    /// Dropper switch counters: (switches, reversals on the next step).
    fn dropper_switches(&self) -> (u64, u64) {
        let a = self.sim.active_set();
        (a.switches, a.reversals)
    }

    fn model_info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        describe(py, self.sim.as_ref())
    }

    /// The dynamic system for baselines: banded matrices as (rows n x width, lower, upper),
    /// constrained DOFs, Newmark / generalized-alpha parameters and the time step.
    fn linear_system<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let l = self.sim.linear_system();
        let d = PyDict::new(py);
        for (name, m) in [("mass", &l.mass), ("damping", &l.damping), ("stiffness", &l.stiffness)] {
            let rows: Vec<f64> = (0..m.dim()).flat_map(|i| m.row(i).to_vec()).collect();
            let a = array(py, &rows).reshape([m.dim(), m.width()])?;
            d.set_item(name, (a, m.lower(), m.upper()))?;
        }
        d.set_item("constrained", l.constrained)?;
        d.set_item("gamma", l.scheme.gamma)?;
        d.set_item("beta", l.scheme.beta)?;
        d.set_item("alpha_m", l.scheme.alpha_m)?;
        d.set_item("alpha_f", l.scheme.alpha_f)?;
        d.set_item("time_step", l.time_step)?;
        Ok(d)
    }

    /// Couplings at time t: (dofs (m x 8, -1 padded), coefficients (m x 8), stiffness (m) N/m),
    /// and the contact force's load vector per newton as (dofs, coefficients).
    fn couplings_at<'py>(&self, py: Python<'py>, t: f64) -> PyResult<Bound<'py, PyDict>> {
        let (couplings, load) = self.sim.couplings_at(t);
        let m = couplings.len();
        let mut dofs = vec![-1i64; m * 8];
        let mut coefs = vec![0.0; m * 8];
        let mut stiffness = vec![0.0; m];
        for (r, (g, k)) in couplings.iter().enumerate() {
            for j in 0..g.len {
                dofs[r * 8 + j] = g.dofs[j] as i64;
                coefs[r * 8 + j] = g.coef[j];
            }
            stiffness[r] = *k;
        }
        let d = PyDict::new(py);
        d.set_item("dofs", dofs.into_pyarray(py).reshape([m, 8])?)?;
        d.set_item("coefs", coefs.into_pyarray(py).reshape([m, 8])?)?;
        d.set_item("stiffness", array(py, &stiffness))?;
        d.set_item("load_dofs", load.dofs().iter().map(|&x| x as i64).collect::<Vec<_>>())?;
        d.set_item("load_coefs", load.coefs().to_vec())?;
        Ok(d)
    }
}

/// A simulation's carried state: restorable into a simulation of the same scenario, encodable as
/// bytes (and so picklable).
#[pyclass(name = "State", module = "catenary_rt._core")]
pub(crate) struct PyState {
    state: State,
}

#[pymethods]
impl PyState {
    /// The state encoded by `to_bytes`.
    #[new]
    fn new(py: Python<'_>, data: &[u8]) -> PyResult<Self> {
        State::from_bytes(data).map(|state| PyState { state }).map_err(|e| state_error(py, &e))
    }

    /// The state as bytes (every value exact).
    fn to_bytes<'py>(&self, py: Python<'py>) -> Bound<'py, PyBytes> {
        PyBytes::new(py, &self.state.to_bytes())
    }

    /// Pickles as its bytes.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let bytes = slf.borrow().to_bytes(slf.py());
        Ok((slf.get_type().into_any(), PyTuple::new(slf.py(), [bytes])?))
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<PyState>().is_ok_and(|o| o.borrow().state == self.state)
    }

    fn __repr__(&self) -> String {
        let frame = match self.state.frame() {
            Frame::Resting => "resting",
            Frame::Moving => "moving",
        };
        format!("State(frame={frame:?}, step_index={}, time={})", self.state.step(), self.state.time())
    }

    #[getter]
    fn frame(&self) -> &'static str {
        match self.state.frame() {
            Frame::Resting => "resting",
            Frame::Moving => "moving",
        }
    }
    /// Steps taken.
    #[getter]
    fn step_index(&self) -> u64 {
        self.state.step()
    }
    /// Time t (s).
    #[getter]
    fn time(&self) -> f64 {
        self.state.time()
    }
    /// Dynamic displacement about the static sag (m; rad for rotations), a copy.
    #[getter]
    fn displacement<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.state.dynamics().displacement())
    }
    /// Dynamic velocity (m/s; rad/s), a copy.
    #[getter]
    fn velocity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.state.dynamics().velocity())
    }
    /// Dynamic acceleration (m/s^2; rad/s^2), a copy.
    #[getter]
    fn acceleration<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.state.dynamics().acceleration())
    }
}
