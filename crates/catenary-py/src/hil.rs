//! The HiL server and virtual rig, run with the GIL released; SIGINT/SIGTERM stop them cleanly.

use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use catenary_hil::auth::Authenticator;
use catenary_hil::realtime::RealtimeOptions;
use catenary_hil::rig::{Rig, RigConfig};
use catenary_hil::server::{ForeignDrop, Server, ServerConfig};
use catenary_hil::HilError;
use pyo3::exceptions::{PyMemoryError, PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::set_arrays;
use crate::{model_error, parse, scenario_error};

fn hil_error(py: Python<'_>, e: &HilError) -> PyErr {
    match e {
        HilError::Scenario(s) => scenario_error(py, s),
        HilError::Model(m) => model_error(py, m),
        HilError::Config(m) => PyValueError::new_err(m.clone()),
        HilError::Io(m) => PyOSError::new_err(m.clone()),
        HilError::Memory(m) => PyMemoryError::new_err(m.clone()),
    }
}

/// `HOST:PORT` (a name resolves to its first address).
fn address(key: &str, text: &str) -> PyResult<std::net::SocketAddr> {
    use std::net::ToSocketAddrs;
    let bad = || PyValueError::new_err(format!("{key} = {text:?}: expected HOST:PORT, e.g. 127.0.0.1:50000"));
    if let Ok(a) = text.parse() {
        return Ok(a);
    }
    text.to_socket_addrs().map_err(|_| bad())?.next().ok_or_else(bad)
}

/// Runs `f` with SIGINT and SIGTERM setting a stop flag instead of killing the process.
fn with_stop_signals<T>(py: Python<'_>, f: impl FnOnce(&AtomicBool) -> T + Send) -> PyResult<T>
where
    T: Send,
{
    let stop = Arc::new(AtomicBool::new(false));
    let mut ids = Vec::new();
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        ids.push(
            signal_hook::flag::register(signal, Arc::clone(&stop)).map_err(|e| PyOSError::new_err(e.to_string()))?,
        );
    }
    let result = py.detach(|| f(&stop));
    for id in ids {
        signal_hook::low_level::unregister(id);
    }
    Ok(result)
}

fn realtime(fifo_priority: Option<i32>, lock_memory: bool, cpu: Option<usize>) -> RealtimeOptions {
    RealtimeOptions { fifo_priority, lock_memory, cpu }
}

/// The frame authentication of a key file, and the file's permission warning if any.
fn authenticator(py: Python<'_>, key_file: Option<std::path::PathBuf>) -> PyResult<(Authenticator, Option<String>)> {
    match key_file {
        Some(path) => Authenticator::from_key_file(&path).map_err(|e| hil_error(py, &e)),
        None => Ok((Authenticator::none(), None)),
    }
}

/// Runs the HiL server; returns its statistics as JSON. `ready` (optional) is called with the bound
/// address before the loop starts.
#[pyfunction]
#[pyo3(signature = (text, overrides, bind, rate_hz, duration_s=None, watchdog_periods=50, safe_ramp_s=0.5,
    compensate_delay_s=0.0, fifo_priority=None, lock_memory=false, cpu=None, log_path=None, ready=None, peer=None,
    max_contact_force_n=None, key_file=None, busy_poll=false, memory_limit_bytes=None, foreign="kernel"))]
#[allow(clippy::too_many_arguments)] // the command line's options, one each
pub fn serve(
    py: Python<'_>,
    text: &str,
    overrides: Vec<(String, String)>,
    bind: &str,
    rate_hz: f64,
    duration_s: Option<f64>,
    watchdog_periods: u64,
    safe_ramp_s: f64,
    compensate_delay_s: f64,
    fifo_priority: Option<i32>,
    lock_memory: bool,
    cpu: Option<usize>,
    log_path: Option<std::path::PathBuf>,
    ready: Option<Bound<'_, PyAny>>,
    peer: Option<&str>,
    max_contact_force_n: Option<f64>,
    key_file: Option<std::path::PathBuf>,
    busy_poll: bool,
    memory_limit_bytes: Option<u64>,
    foreign: &str,
) -> PyResult<String> {
    let scenario = parse(py, text, overrides)?;
    let mut config = ServerConfig::new(address("bind", bind)?, rate_hz);
    config.duration_s = duration_s;
    config.watchdog_periods = watchdog_periods;
    config.safe_ramp_s = safe_ramp_s;
    config.compensate_delay_s = compensate_delay_s;
    config.realtime = realtime(fifo_priority, lock_memory, cpu);
    config.log_path = log_path;
    config.peer = peer.map(|p| address("peer", p)).transpose()?;
    config.max_contact_force_n = max_contact_force_n;
    let (auth, key_warning) = authenticator(py, key_file)?;
    config.auth = auth;
    config.busy_poll = busy_poll;
    config.foreign_drop = match foreign {
        "kernel" => ForeignDrop::Kernel,
        "read" => ForeignDrop::Read,
        other => return Err(PyValueError::new_err(format!("foreign = {other:?}: allowed \"kernel\" or \"read\""))),
    };
    config.memory_limit_bytes = memory_limit_bytes;
    let mut server = py.detach(|| Server::new(config, &scenario)).map_err(|e| hil_error(py, &e))?;
    if let Some(callback) = ready {
        callback.call1((server.local_addr().to_string(),))?;
    }
    let mut stats = with_stop_signals(py, |stop| server.run(stop))?;
    stats.warnings.extend(key_warning);
    serde_json::to_string(&stats).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// Runs the virtual rig against a server; returns (statistics JSON, record arrays).
#[pyfunction]
#[pyo3(signature = (text, overrides, connect, rate_hz, duration_s, actuator_delay_s=0.0, actuator_lag_s=0.0,
    compensate=false, sensor_noise_n=0.0, seed=1, fifo_priority=None, lock_memory=false, cpu=None, key_file=None,
    connect_timeout_s=10.0, answer_timeout_s=1.0, memory_limit_bytes=None, bind=None))]
#[allow(clippy::too_many_arguments)] // the command line's options, one each
pub fn rig<'py>(
    py: Python<'py>,
    text: &str,
    overrides: Vec<(String, String)>,
    connect: &str,
    rate_hz: f64,
    duration_s: f64,
    actuator_delay_s: f64,
    actuator_lag_s: f64,
    compensate: bool,
    sensor_noise_n: f64,
    seed: u64,
    fifo_priority: Option<i32>,
    lock_memory: bool,
    cpu: Option<usize>,
    key_file: Option<std::path::PathBuf>,
    connect_timeout_s: f64,
    answer_timeout_s: f64,
    memory_limit_bytes: Option<u64>,
    bind: Option<&str>,
) -> PyResult<(String, Bound<'py, PyDict>)> {
    let scenario = parse(py, text, overrides)?;
    let pantograph = scenario.pantograph.clone().ok_or_else(|| {
        PyValueError::new_err("the rig's scenario needs a [pantograph] table (the pantograph on the rig)")
    })?;
    let (auth, key_warning) = authenticator(py, key_file)?;
    let config = RigConfig {
        connect: address("connect", connect)?,
        local: bind.map(|b| address("bind", b)).transpose()?,
        rate_hz,
        duration_s,
        pantograph,
        speed: scenario.load.speed,
        scheme: scenario.integrator.newmark(),
        actuator_delay_s,
        actuator_lag_s,
        compensate,
        sensor_noise_n,
        seed,
        realtime: realtime(fifo_priority, lock_memory, cpu),
        auth,
        connect_timeout_s,
        answer_timeout_s,
        memory_limit_bytes,
    };
    let mut rig = Rig::new(config).map_err(|e| hil_error(py, &e))?;
    let (mut stats, record) = with_stop_signals(py, |stop| rig.run(stop))?;
    stats.warnings.extend(key_warning);
    let json = serde_json::to_string(&stats).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let d = PyDict::new(py);
    set_arrays(
        py,
        &d,
        &[
            ("time", &record.time),
            ("contact_force", &record.contact_force),
            ("measured_force", &record.measured_force),
            ("actuator_position", &record.actuator_position),
            ("commanded_height", &record.commanded_height),
            ("head_displacement", &record.head_displacement),
        ],
    )?;
    Ok((json, d))
}
