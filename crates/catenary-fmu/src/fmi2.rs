//! The FMI 2.0 co-simulation functions, hand-written (no maintained crate exports FMI 2.0 from
//! Rust): the signatures of `fmi2Functions.h` / `fmi2FunctionTypes.h` 2.0.x with its types
//! spelled out below. The model-exchange functions are absent: this FMU is co-simulation only.
#![allow(non_snake_case, non_camel_case_types, clippy::missing_safety_doc)]

use std::ffi::{c_char, c_int, c_uint, c_void, CString};

use crate::guard::{get_values, resource_path_from_uri, set_values, slice, status, text, with_instance};
use crate::instance::Instance;
use crate::state_exports;

pub type fmi2Component = *mut c_void;
pub type fmi2ComponentEnvironment = *mut c_void;
pub type fmi2FMUstate = *mut c_void;
pub type fmi2ValueReference = c_uint;
pub type fmi2Real = f64;
pub type fmi2Integer = c_int;
pub type fmi2Boolean = c_int;
pub type fmi2String = *const c_char;
pub type fmi2Byte = c_char;
/// fmi2OK = 0, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending.
pub type fmi2Status = c_int;
pub type fmi2Type = c_int;
pub type fmi2StatusKind = c_int;

const CO_SIMULATION: fmi2Type = 1;

pub type fmi2CallbackLogger =
    Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...)>;

#[repr(C)]
#[derive(Clone, Copy)]
pub struct fmi2CallbackFunctions {
    pub logger: fmi2CallbackLogger,
    pub allocateMemory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub freeMemory: Option<unsafe extern "C" fn(*mut c_void)>,
    pub stepFinished: Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>,
    pub componentEnvironment: fmi2ComponentEnvironment,
}

/// The importer's logger as the instance's: message passed through "%s", never as a format.
fn logger(functions: fmi2CallbackFunctions, name: CString) -> crate::instance::Logger {
    struct Callbacks(fmi2CallbackFunctions);
    // The importer's environment pointer is only handed back to its own logger.
    unsafe impl Send for Callbacks {}
    impl Callbacks {
        fn get(&self) -> fmi2CallbackFunctions {
            self.0
        }
    }
    let callbacks = Callbacks(functions);
    Box::new(move |severity, message| {
        let functions = callbacks.get();
        let Some(log) = functions.logger else { return };
        let (code, category) = severity.status_and_category();
        let text = CString::new(message.replace('\0', " ")).expect("no NUL left");
        unsafe {
            log(functions.componentEnvironment, name.as_ptr(), code, category.as_ptr(), c"%s".as_ptr(), text.as_ptr())
        };
    })
}

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    _loggingOn: fmi2Boolean,
) -> fmi2Component {
    let Some(functions) = functions.as_ref().copied() else { return std::ptr::null_mut() };
    let name = CString::new(text(instanceName)).unwrap_or_default();
    let log = logger(functions, name.clone());
    crate::guard::instantiate("fmi2Instantiate", &log, || {
        if fmuType != CO_SIMULATION {
            return Err("this FMU supports co-simulation only (fmuType = fmi2CoSimulation)".to_string());
        }
        let resources = resource_path_from_uri(text(fmuResourceLocation))?;
        Instance::from_resources(&resources, text(fmuGUID), logger(functions, name))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    crate::guard::free(c);
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    _loggingOn: fmi2Boolean,
    _nCategories: usize,
    _categories: *const fmi2String,
) -> fmi2Status {
    // Errors are always logged, and there is nothing else to log.
    status(with_instance(c, "fmi2SetDebugLogging", |_| Ok(())))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    _toleranceDefined: fmi2Boolean,
    _tolerance: fmi2Real,
    startTime: fmi2Real,
    _stopTimeDefined: fmi2Boolean,
    _stopTime: fmi2Real,
) -> fmi2Status {
    status(with_instance(c, "fmi2SetupExperiment", |i| i.set_start_time(startTime)))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    status(with_instance(c, "fmi2EnterInitializationMode", |i| i.enter_initialization()))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    status(with_instance(c, "fmi2ExitInitializationMode", |i| i.exit_initialization()))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    status(with_instance(c, "fmi2Terminate", |i| i.terminate()))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    status(with_instance(c, "fmi2Reset", |i| {
        i.reset();
        Ok(())
    }))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    status(get_values(c, "fmi2GetReal", (vr, nvr), (value, nvr), Instance::get_real))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    status(set_values(c, "fmi2SetReal", (vr, nvr), (value, nvr), Instance::set_real))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    status(get_values(c, "fmi2GetBoolean", (vr, nvr), (value, nvr), |i, r| Ok(i.get_boolean(r)? as fmi2Boolean)))
}

/// Setters and getters of types this FMU has no variables of.
macro_rules! no_variables_of_type {
    ($($name:ident($value:ty);)*) => {$(
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            _value: $value,
        ) -> fmi2Status {
            status(with_instance(c, stringify!($name), |_| {
                match slice(vr, nvr)?.first() {
                    None => Ok(()),
                    Some(r) => Err(format!("no variable of this type has value reference {r}")),
                }
            }))
        }
    )*};
}

no_variables_of_type! {
    fmi2GetInteger(*mut fmi2Integer);
    fmi2SetInteger(*const fmi2Integer);
    fmi2GetString(*mut fmi2String);
    fmi2SetString(*const fmi2String);
    fmi2SetBoolean(*const fmi2Boolean);
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    status(with_instance(c, "fmi2DoStep", |i| i.do_step(currentCommunicationPoint, communicationStepSize)))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    status(with_instance(c, "fmi2CancelStep", |_| Err("steps are never asynchronous here".to_string())))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    status(state_exports::get(c, state, "fmi2GetFMUstate"))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    status(state_exports::set(c, state, "fmi2SetFMUstate"))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    status(state_exports::free(c, state, "fmi2FreeFMUstate"))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    status(state_exports::size(c, state, size, "fmi2SerializedFMUstateSize"))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    state: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    status(state_exports::serialize(c, state, serializedState as *mut u8, size, "fmi2SerializeFMUstate"))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    status(state_exports::deserialize(c, serializedState as *const u8, size, state, "fmi2DeSerializeFMUstate"))
}

/// Functions of capabilities the description does not claim: an error if called.
macro_rules! unsupported {
    ($($name:ident($($arg:ident: $ty:ty),*);)*) => {$(
        #[no_mangle]
        pub unsafe extern "C" fn $name(c: fmi2Component, $($arg: $ty),*) -> fmi2Status {
            $(let _ = $arg;)*
            status(with_instance(c, stringify!($name), |_| {
                Err("not supported by this FMU (see its modelDescription.xml)".to_string())
            }))
        }
    )*};
}

unsupported! {
    fmi2GetDirectionalDerivative(
        vUnknown_ref: *const fmi2ValueReference, nUnknown: usize, vKnown_ref: *const fmi2ValueReference,
        nKnown: usize, dvKnown: *const fmi2Real, dvUnknown: *mut fmi2Real
    );
    fmi2SetRealInputDerivatives(
        vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *const fmi2Real
    );
    fmi2GetRealOutputDerivatives(
        vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *mut fmi2Real
    );
    fmi2GetStatus(s: fmi2StatusKind, value: *mut fmi2Status);
    fmi2GetRealStatus(s: fmi2StatusKind, value: *mut fmi2Real);
    fmi2GetIntegerStatus(s: fmi2StatusKind, value: *mut fmi2Integer);
    fmi2GetBooleanStatus(s: fmi2StatusKind, value: *mut fmi2Boolean);
    fmi2GetStringStatus(s: fmi2StatusKind, value: *mut fmi2String);
}
