//! The C API of the catenary model (docs/c-api.md): create a simulation from scenario TOML, set
//! the contact force (or the pantograph head's motion), step, read the contact point, snapshot / restore / reset its state, free.
//!
//! Every function returns a [`CatenaryStatus`]; on an error, [`catenary_last_error`] gives the
//! message (the scenario's named key, value and allowed range; the step and time of a blow-up).
//! A Rust panic never crosses the boundary: it is caught and returned as [`CatenaryStatus::Panic`].
//! Stepping, setting inputs, observing, restoring and resetting allocate nothing.

use std::cell::RefCell;
use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

use catenary_core::run::build;
use catenary_core::simulation::{Observation, Simulation, State};
use catenary_core::Scenario;

/// What a call did.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CatenaryStatus {
    /// Done.
    Ok = 0,
    /// A null pointer, a non-finite input or text that is not UTF-8.
    InvalidArgument = 1,
    /// The scenario text is not valid: the message names the key, the value and the allowed range.
    ScenarioError = 2,
    /// A valid scenario whose model cannot be built.
    ModelError = 3,
    /// A step failed (numerical blow-up, with its step and time); the simulation keeps its last
    /// state, and a reset or restore recovers it.
    StepError = 4,
    /// A state from another model, or bytes that are not a state.
    StateError = 5,
    /// The buffer given is too small: the length needed is returned.
    BufferTooSmall = 6,
    /// An internal error (a Rust panic, caught at the boundary).
    Panic = 7,
}

/// A simulation: its model, its state and its scratch memory. Opaque.
pub struct CatenarySimulation {
    sim: Box<dyn Simulation>,
    observation: Observation,
}

/// A snapshot of a simulation's state. Opaque.
pub struct CatenaryState(State);

/// The contact wire at the (leading) contact point now, upwards positive.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CatenaryOutputs {
    /// Simulated time t (s).
    pub time: f64,
    /// Contact point along the line (m).
    pub position: f64,
    /// Contact-wire height, static sag plus dynamic displacement (m).
    pub height: f64,
    /// Dynamic displacement over the static sag (m) and its first two rates along the path
    /// (m/s, m/s^2).
    pub displacement: f64,
    pub velocity: f64,
    pub acceleration: f64,
    /// Contact force on the wire, upwards (N): the prescribed one, or the pantograph's.
    pub contact_force: f64,
    /// Dynamic contact-wire uplift at the support nearest the contact point (m).
    pub support_uplift: f64,
}

thread_local! {
    static LAST_ERROR: RefCell<CString> = RefCell::new(CString::default());
}

fn set_error(message: &str) {
    let text = CString::new(message.replace('\0', " ")).expect("no interior NUL left");
    LAST_ERROR.with(|e| *e.borrow_mut() = text);
}

/// Runs `body`, turning its error and any panic into a status with the message kept.
fn guard(body: impl FnOnce() -> Result<(), (CatenaryStatus, String)>) -> CatenaryStatus {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(())) => CatenaryStatus::Ok,
        Ok(Err((status, message))) => {
            set_error(&message);
            status
        }
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown".to_string());
            set_error(&format!("internal error (please report): {what}"));
            CatenaryStatus::Panic
        }
    }
}

fn invalid(message: &str) -> (CatenaryStatus, String) {
    (CatenaryStatus::InvalidArgument, message.to_string())
}

/// `ptr` as a reference, or the invalid-argument error naming `what`.
///
/// # Safety
/// `ptr` is null or points to a live value of type `T`.
unsafe fn get<'a, T>(ptr: *const T, what: &str) -> Result<&'a T, (CatenaryStatus, String)> {
    ptr.as_ref().ok_or_else(|| invalid(&format!("{what} is NULL")))
}

/// # Safety
/// `ptr` is null or points to a live value of type `T` that nothing else accesses meanwhile.
unsafe fn get_mut<'a, T>(ptr: *mut T, what: &str) -> Result<&'a mut T, (CatenaryStatus, String)> {
    ptr.as_mut().ok_or_else(|| invalid(&format!("{what} is NULL")))
}

/// Creates a simulation from scenario TOML text (the schema of `catenary-rt schema`), built and at
/// rest at t = 0, into `*out`. Free it with [`catenary_free`].
///
/// # Safety
/// `toml` is a NUL-terminated string; `out` points to writable storage for a pointer.
#[no_mangle]
pub unsafe extern "C" fn catenary_create(toml: *const c_char, out: *mut *mut CatenarySimulation) -> CatenaryStatus {
    guard(|| {
        let out = get_mut(out, "out")?;
        *out = std::ptr::null_mut();
        if toml.is_null() {
            return Err(invalid("toml is NULL"));
        }
        let text = CStr::from_ptr(toml).to_str().map_err(|e| invalid(&format!("toml is not UTF-8: {e}")))?;
        let scenario = Scenario::from_toml(text).map_err(|e| (CatenaryStatus::ScenarioError, e.to_string()))?;
        let sim = build(&scenario).map_err(|e| match e {
            catenary_core::ModelError::Scenario(s) => (CatenaryStatus::ScenarioError, s.to_string()),
            other => (CatenaryStatus::ModelError, other.to_string()),
        })?;
        let observation = Observation::with_widths(sim.output_widths());
        *out = Box::into_raw(Box::new(CatenarySimulation { sim, observation }));
        Ok(())
    })
}

/// The TOML text of the built-in scenario `name` (`catenary-rt scenarios` lists them) into
/// `*text`: a static string, never freed.
///
/// # Safety
/// `name` is a NUL-terminated string; `text` points to writable storage for a pointer.
#[no_mangle]
pub unsafe extern "C" fn catenary_builtin_scenario(name: *const c_char, text: *mut *const c_char) -> CatenaryStatus {
    guard(|| {
        let text = get_mut(text, "text")?;
        *text = std::ptr::null();
        if name.is_null() {
            return Err(invalid("name is NULL"));
        }
        let name = CStr::from_ptr(name).to_str().map_err(|e| invalid(&format!("name is not UTF-8: {e}")))?;
        let toml =
            catenary_core::scenario::builtin::text(name).map_err(|e| (CatenaryStatus::ScenarioError, e.to_string()))?;
        *text = builtin_c_text(name, toml);
        Ok(())
    })
}

/// The built-in texts as C strings, made once per name and kept for the program's life.
fn builtin_c_text(name: &str, toml: &str) -> *const c_char {
    use std::collections::HashMap;
    use std::sync::{Mutex, OnceLock};
    static TEXTS: OnceLock<Mutex<HashMap<String, CString>>> = OnceLock::new();
    let mut texts = TEXTS.get_or_init(Default::default).lock().unwrap_or_else(|e| e.into_inner());
    let text = texts.entry(name.to_string()).or_insert_with(|| CString::new(toml).expect("scenario text has no NUL"));
    text.as_ptr()
}

/// Frees a simulation (NULL is ignored).
///
/// # Safety
/// `sim` is NULL or came from [`catenary_create`] and is not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn catenary_free(sim: *mut CatenarySimulation) {
    if !sim.is_null() {
        let _ = catch_unwind(AssertUnwindSafe(|| drop(Box::from_raw(sim))));
    }
}

/// Sets the upward force on the contact wire at the contact point for the coming steps (N).
/// Without effect in a scenario with a pantograph (its contact force follows from the contact).
///
/// # Safety
/// `sim` came from [`catenary_create`].
#[no_mangle]
pub unsafe extern "C" fn catenary_set_contact_force(sim: *mut CatenarySimulation, force: f64) -> CatenaryStatus {
    guard(|| {
        let s = get_mut(sim, "sim")?;
        if !force.is_finite() {
            return Err(invalid(&format!("contact force = {force}: must be a finite force in N")));
        }
        s.sim.set_contact_force(force);
        Ok(())
    })
}

/// Commands the pantograph head of a scenario with `pantograph.head = "prescribed"` (a pantograph
/// simulated by the caller): its displacement (m, upwards from its position at t = 0, where it
/// presses the static uplift force) and velocity (m/s) at the end of the coming step. The contact
/// force then follows from the penalty contact. Without effect on other scenarios.
///
/// # Safety
/// `sim` came from [`catenary_create`].
#[no_mangle]
pub unsafe extern "C" fn catenary_set_head_motion(
    sim: *mut CatenarySimulation,
    displacement: f64,
    velocity: f64,
) -> CatenaryStatus {
    guard(|| {
        let s = get_mut(sim, "sim")?;
        for (name, value, unit) in [("displacement", displacement, "m"), ("velocity", velocity, "m/s")] {
            if !value.is_finite() {
                return Err(invalid(&format!("head {name} = {value}: must be finite ({unit})")));
            }
        }
        s.sim.set_head_motion(displacement, velocity);
        Ok(())
    })
}

/// Advances `steps` time steps of [`catenary_time_step`] seconds each. Allocates nothing.
///
/// # Safety
/// `sim` came from [`catenary_create`].
#[no_mangle]
pub unsafe extern "C" fn catenary_step(sim: *mut CatenarySimulation, steps: u64) -> CatenaryStatus {
    guard(|| {
        let s = get_mut(sim, "sim")?;
        for _ in 0..steps {
            s.sim.step().map_err(|e| (CatenaryStatus::StepError, e.to_string()))?;
        }
        Ok(())
    })
}

/// Writes the contact point's outputs now into `*out`. Allocates nothing.
///
/// # Safety
/// `sim` came from [`catenary_create`]; `out` points to writable storage.
#[no_mangle]
pub unsafe extern "C" fn catenary_observe(sim: *mut CatenarySimulation, out: *mut CatenaryOutputs) -> CatenaryStatus {
    guard(|| {
        let s = get_mut(sim, "sim")?;
        let out = get_mut(out, "out")?;
        s.sim.observe_contact_point(&mut s.observation);
        let o = &s.observation;
        *out = CatenaryOutputs {
            time: o.time,
            position: o.pantograph_position,
            height: o.contact_point_height,
            displacement: o.contact_point_displacement,
            velocity: o.contact_point_velocity,
            acceleration: o.contact_point_acceleration,
            contact_force: s.sim.contact_force(),
            support_uplift: o.nearest_support_uplift,
        };
        Ok(())
    })
}

/// The model's time step (s); NaN for NULL.
///
/// # Safety
/// `sim` is NULL or came from [`catenary_create`].
#[no_mangle]
pub unsafe extern "C" fn catenary_time_step(sim: *const CatenarySimulation) -> f64 {
    sim.as_ref().map_or(f64::NAN, |s| s.sim.time_step())
}

/// Steps taken since the start (or the restored state's); 0 for NULL.
///
/// # Safety
/// `sim` is NULL or came from [`catenary_create`].
#[no_mangle]
pub unsafe extern "C" fn catenary_step_index(sim: *const CatenarySimulation) -> u64 {
    sim.as_ref().map_or(0, |s| s.sim.step_index())
}

/// Copies the simulation's state into a new `*out` (allocates). Free it with
/// [`catenary_state_free`].
///
/// # Safety
/// `sim` came from [`catenary_create`]; `out` points to writable storage for a pointer.
#[no_mangle]
pub unsafe extern "C" fn catenary_snapshot(
    sim: *const CatenarySimulation,
    out: *mut *mut CatenaryState,
) -> CatenaryStatus {
    guard(|| {
        let out = get_mut(out, "out")?;
        *out = std::ptr::null_mut();
        let s = get(sim, "sim")?;
        *out = Box::into_raw(Box::new(CatenaryState(s.sim.snapshot())));
        Ok(())
    })
}

/// Continues from `state`, a snapshot of a simulation of the same scenario: the steps that follow
/// are bit for bit those that followed the snapshot. Allocates nothing.
///
/// # Safety
/// `sim` came from [`catenary_create`], `state` from [`catenary_snapshot`] or
/// [`catenary_state_from_bytes`].
#[no_mangle]
pub unsafe extern "C" fn catenary_restore(sim: *mut CatenarySimulation, state: *const CatenaryState) -> CatenaryStatus {
    guard(|| {
        let s = get_mut(sim, "sim")?;
        let state = get(state, "state")?;
        s.sim.restore(&state.0).map_err(|e| (CatenaryStatus::StateError, e.to_string()))
    })
}

/// Back to the state at t = 0 (also after a failed step). Allocates nothing.
///
/// # Safety
/// `sim` came from [`catenary_create`].
#[no_mangle]
pub unsafe extern "C" fn catenary_reset(sim: *mut CatenarySimulation) -> CatenaryStatus {
    guard(|| {
        get_mut(sim, "sim")?.sim.reset();
        Ok(())
    })
}

/// Frees a state (NULL is ignored).
///
/// # Safety
/// `state` is NULL or came from this API and is not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn catenary_state_free(state: *mut CatenaryState) {
    if !state.is_null() {
        let _ = catch_unwind(AssertUnwindSafe(|| drop(Box::from_raw(state))));
    }
}

/// Encodes `state` into `buffer` (`capacity` bytes), the length into `*length`. With a buffer too
/// small (or NULL), returns [`CatenaryStatus::BufferTooSmall`] and the length needed.
///
/// # Safety
/// `state` came from this API; `buffer` is NULL or holds `capacity` writable bytes; `length`
/// points to writable storage.
#[no_mangle]
pub unsafe extern "C" fn catenary_state_to_bytes(
    state: *const CatenaryState,
    buffer: *mut u8,
    capacity: usize,
    length: *mut usize,
) -> CatenaryStatus {
    guard(|| {
        let state = get(state, "state")?;
        let length = get_mut(length, "length")?;
        let bytes = state.0.to_bytes();
        *length = bytes.len();
        if buffer.is_null() || capacity < bytes.len() {
            return Err((
                CatenaryStatus::BufferTooSmall,
                format!("the state needs {} bytes, the buffer has {capacity}", bytes.len()),
            ));
        }
        std::ptr::copy_nonoverlapping(bytes.as_ptr(), buffer, bytes.len());
        Ok(())
    })
}

/// Decodes a state encoded by [`catenary_state_to_bytes`] into a new `*out`.
///
/// # Safety
/// `bytes` holds `length` readable bytes; `out` points to writable storage for a pointer.
#[no_mangle]
pub unsafe extern "C" fn catenary_state_from_bytes(
    bytes: *const u8,
    length: usize,
    out: *mut *mut CatenaryState,
) -> CatenaryStatus {
    guard(|| {
        let out = get_mut(out, "out")?;
        *out = std::ptr::null_mut();
        if bytes.is_null() {
            return Err(invalid("bytes is NULL"));
        }
        let data = std::slice::from_raw_parts(bytes, length);
        let state = State::from_bytes(data).map_err(|e| (CatenaryStatus::StateError, e.to_string()))?;
        *out = Box::into_raw(Box::new(CatenaryState(state)));
        Ok(())
    })
}

/// The message of the last error on this thread ("" if none): valid until the next call that
/// fails on this thread.
#[no_mangle]
pub extern "C" fn catenary_last_error() -> *const c_char {
    LAST_ERROR.with(|e| e.borrow().as_ptr())
}
