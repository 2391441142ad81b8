//! The exported FMI functions called as an importer calls them, from an FMU written to a temporary
//! directory: `fmi3DoStep` and `fmi2DoStep` allocate nothing (a counting global allocator, both
//! input modes, with the set/get calls of a tool's period), head-motion inputs move the head with
//! the given velocity over a communication step, and errors come back as status with a message.

use std::ffi::{c_char, c_void, CStr, CString};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use catenary_core::scenario::builtin;
use catenary_core::Scenario;
use catenary_fmu::fmi3::*;
use catenary_fmu::options::{OPTIONS_FILE, SCENARIO_FILE};
use catenary_fmu::variables::vr;
use catenary_fmu::{export, FmiVersion, InputMode};

#[path = "../../catenary-core/tests/support/counting_allocator.rs"]
mod counting_allocator;
use counting_allocator::allocations;

/// Messages logged by any instance (tests run in parallel: each looks for its own text).
static MESSAGES: Mutex<Vec<String>> = Mutex::new(Vec::new());

unsafe extern "C" fn log3(_env: *mut c_void, _status: i32, _category: *const c_char, message: *const c_char) {
    MESSAGES.lock().unwrap().push(CStr::from_ptr(message).to_string_lossy().into_owned());
}

/// An unzipped FMU (resources only: the functions are this crate's) and its token.
fn resources(name: &str, inputs: InputMode, overrides: &[(&str, &str)]) -> (PathBuf, CString) {
    let overrides: Vec<(String, String)> = overrides.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
    let s = Scenario::from_toml_with_overrides(builtin::text(name).unwrap(), &overrides).unwrap();
    let files = export(&s, inputs, FmiVersion::Fmi3).unwrap();
    let dir = std::env::temp_dir().join(format!("catenary-fmu-{name}-{inputs:?}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join(SCENARIO_FILE), files.scenario).unwrap();
    std::fs::write(dir.join(OPTIONS_FILE), &files.options).unwrap();
    let token = catenary_fmu::options::ExportOptions::from_toml(&files.options).unwrap().instantiation_token;
    (dir, CString::new(token).unwrap())
}

unsafe fn instantiate(dir: &Path, token: &CString) -> fmi3Instance {
    let path = CString::new(dir.to_str().unwrap()).unwrap();
    fmi3InstantiateCoSimulation(
        c"test".as_ptr(),
        token.as_ptr(),
        path.as_ptr(),
        false,
        false,
        false,
        false,
        std::ptr::null(),
        0,
        std::ptr::null_mut(),
        Some(log3),
        None,
    )
}

unsafe fn initialised(dir: &Path, token: &CString) -> fmi3Instance {
    let i = instantiate(dir, token);
    assert!(!i.is_null(), "instantiated: {:?}", MESSAGES.lock().unwrap());
    assert_eq!(fmi3EnterInitializationMode(i, false, 0.0, 0.0, false, 0.0), 0);
    assert_eq!(fmi3ExitInitializationMode(i), 0);
    i
}

unsafe fn step(i: fmi3Instance, t: f64, h: f64) -> i32 {
    let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
    fmi3DoStep(i, t, h, true, &mut event, &mut terminate, &mut early, &mut last)
}

const OUTPUTS: [u32; 6] =
    [vr::HEIGHT, vr::VELOCITY, vr::ACCELERATION, vr::CONTACT_FORCE, vr::POSITION, vr::SUPPORT_UPLIFT];

/// A tool's period: set the inputs, step, read every output.
unsafe fn period(i: fmi3Instance, inputs: &[u32], values: &[f64], t: f64, h: f64, out: &mut [f64; 6]) {
    assert_eq!(fmi3SetFloat64(i, inputs.as_ptr(), inputs.len(), values.as_ptr(), values.len()), 0);
    assert_eq!(step(i, t, h), 0, "{:?}", MESSAGES.lock().unwrap().last());
    assert_eq!(fmi3GetFloat64(i, OUTPUTS.as_ptr(), 6, out.as_mut_ptr(), 6), 0);
}

#[test]
fn do_step_allocates_nothing_in_either_input_mode() {
    let cases: [(&str, InputMode, &[u32]); 2] = [
        ("paper-nonlinear", InputMode::Force, &[vr::FORCE]),
        ("en50318-2002-moving", InputMode::HeadMotion, &[vr::HEAD_DISPLACEMENT, vr::HEAD_VELOCITY]),
    ];
    for (name, inputs, refs) in cases {
        let (dir, token) = resources(name, inputs, &[]);
        unsafe {
            let i = initialised(&dir, &token);
            let dt = catenary_core::Scenario::from_toml(builtin::text(name).unwrap()).unwrap().integrator.time_step;
            let mut out = [0.0; 6];
            // 300 N in force mode slackens droppers; the head rising 5 cm presses hard: every path.
            let values =
                |n: usize| if inputs == InputMode::Force { [300.0, 0.0] } else { [0.05 * n as f64 / 600.0, 0.05] };
            period(i, refs, &values(0)[..refs.len()], 0.0, dt, &mut out);
            let before = allocations();
            for n in 1..600 {
                period(i, refs, &values(n)[..refs.len()], n as f64 * dt, dt, &mut out);
            }
            let counted = allocations() - before;
            assert_eq!(counted, 0, "{name}: {counted} allocations in 599 periods");
            assert!(out[3] > 0.0, "{name}: in contact, {out:?}");
            fmi3FreeInstance(i);
        }
        let _ = std::fs::remove_dir_all(dir);
    }
}

#[test]
fn head_motion_moves_the_head_with_its_velocity_over_the_step() {
    // A communication step of 4 internal steps with velocity v gives the run with the head set to
    // y + v dt, y + 2 v dt, ... step by step.
    let (dir, token) = resources("en50318-2002-moving", InputMode::HeadMotion, &[]);
    let refs = [vr::HEAD_DISPLACEMENT, vr::HEAD_VELOCITY];
    let dt = 0.0005;
    unsafe {
        let (a, b) = (initialised(&dir, &token), initialised(&dir, &token));
        let (mut out_a, mut out_b) = ([0.0; 6], [0.0; 6]);
        let v = 0.02;
        for n in 0..4 {
            period(a, &refs, &[n as f64 * v * dt, v], n as f64 * dt, dt, &mut out_a);
        }
        period(b, &refs, &[0.0, v], 0.0, 4.0 * dt, &mut out_b);
        // Equal to round-off: y + v (i dt) against (y + v (i-1) dt) + v dt.
        for (x, y) in out_a.iter().zip(&out_b) {
            assert!((x - y).abs() <= 1e-12 * x.abs().max(1e-3), "{out_a:?} vs {out_b:?}");
        }
        fmi3FreeInstance(a);
        fmi3FreeInstance(b);
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn errors_are_status_and_messages_never_aborts() {
    let (dir, token) = resources("paper-linear", InputMode::Force, &[]);
    unsafe {
        // A wrong token is refused at instantiation.
        assert!(instantiate(&dir, &CString::new("{other}").unwrap()).is_null());
        assert!(MESSAGES.lock().unwrap().iter().any(|m| m.contains("instantiation token \"{other}\"")));
        let i = instantiate(&dir, &token);
        // Stepping before initialisation, an unknown reference, a parameter after initialisation.
        assert_eq!(step(i, 0.0, 0.0025), 3);
        let mut x = 0.0;
        assert_eq!(fmi3GetFloat64(i, [99].as_ptr(), 1, &mut x, 1), 3);
        assert!(MESSAGES.lock().unwrap().iter().any(|m| m.contains("no variable with value reference 99")));
        assert_eq!(fmi3EnterInitializationMode(i, false, 0.0, 0.0, false, 0.0), 0);
        assert_eq!(fmi3ExitInitializationMode(i), 0);
        assert_eq!(fmi3SetFloat64(i, [vr::SPEED].as_ptr(), 1, &20.0, 1), 3);
        // Null pointers are errors, not crashes.
        assert_eq!(fmi3GetFloat64(i, std::ptr::null(), 1, &mut x, 1), 3);
        assert_eq!(
            fmi3DoStep(
                std::ptr::null_mut(),
                0.0,
                0.0025,
                true,
                std::ptr::null_mut(),
                std::ptr::null_mut(),
                std::ptr::null_mut(),
                std::ptr::null_mut()
            ),
            3
        );
        // Still usable.
        assert_eq!(step(i, 0.0, 0.0025), 0);
        fmi3FreeInstance(i);
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn freed_pointers_nan_points_and_huge_steps_are_errors_not_crashes() {
    let (dir, token) = resources("paper-linear", InputMode::Force, &[]);
    unsafe {
        let i = initialised(&dir, &token);
        // A NaN or infinite communication point, and a step of a billion seconds (months of compute).
        assert_eq!(step(i, f64::NAN, 0.0025), 3);
        assert_eq!(step(i, f64::INFINITY, 0.0025), 3);
        assert_eq!(step(i, 0.0, 1e9), 3);
        assert!(MESSAGES.lock().unwrap().iter().any(|m| m.contains("allowed at most 1000000")));
        assert_eq!(step(i, 0.0, 0.0025), 0, "still usable");
        fmi3FreeInstance(i);
        // The freed instance, freed twice, and a pointer this library never made: Error, no crash.
        assert_eq!(step(i, 0.0025, 0.0025), 3);
        let mut x = 0.0;
        assert_eq!(fmi3GetFloat64(i, [vr::HEIGHT].as_ptr(), 1, &mut x, 1), 3);
        fmi3FreeInstance(i);
        let mut foreign = [0u64; 64];
        let stranger = foreign.as_mut_ptr() as fmi3Instance;
        assert_eq!(step(stranger, 0.0, 0.0025), 3);
        fmi3FreeInstance(stranger);
        assert!(foreign.iter().all(|&w| w == 0), "a foreign pointer was written through");
    }
    let _ = std::fs::remove_dir_all(dir);
}
