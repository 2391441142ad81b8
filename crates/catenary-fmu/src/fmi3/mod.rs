//! The FMI 3.0 functions, hand-written: fmi-export (the maintained Rust FMI 3.0 exporter) leaves
//! the FMU-state functions unimplemented (they panic) and fixes the variables at compile time,
//! where ours depend on the input mode chosen at export. Signatures of `fmi3FunctionTypes.h` 3.0.x.
//! Every function of the standard is exported; those of capabilities the description does not
//! claim (model exchange, scheduled execution, clocks, derivatives) return fmi3Error.
#![allow(non_snake_case, non_camel_case_types, clippy::missing_safety_doc, clippy::too_many_arguments)]

use std::ffi::{c_char, c_void, CString};

mod unsupported;

use crate::guard::{get_values, set_values, status, text, with_instance};
use crate::instance::{Instance, Severity};
use crate::state_exports;

pub type fmi3Instance = *mut c_void;
pub type fmi3InstanceEnvironment = *mut c_void;
pub type fmi3FMUState = *mut c_void;
pub type fmi3ValueReference = u32;
pub type fmi3Float64 = f64;
pub type fmi3Boolean = bool;
pub type fmi3String = *const c_char;
pub type fmi3Byte = u8;
pub type fmi3Binary = *const u8;
pub type fmi3Clock = bool;
/// fmi3OK = 0, fmi3Warning, fmi3Discard, fmi3Error, fmi3Fatal.
pub type fmi3Status = i32;
pub type fmi3DependencyKind = i32;
pub type fmi3IntervalQualifier = i32;

pub type fmi3LogMessageCallback =
    Option<unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String)>;
pub type fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        fmi3InstanceEnvironment,
        fmi3Float64,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Float64,
    ),
>;
pub type fmi3ClockUpdateCallback = Option<unsafe extern "C" fn(fmi3InstanceEnvironment)>;
pub type fmi3LockPreemptionCallback = Option<unsafe extern "C" fn()>;

fn logger(environment: fmi3InstanceEnvironment, log: fmi3LogMessageCallback) -> crate::instance::Logger {
    struct Callback(fmi3InstanceEnvironment, fmi3LogMessageCallback);
    // The importer's environment pointer is only handed back to its own logger.
    unsafe impl Send for Callback {}
    impl Callback {
        fn get(&self) -> (fmi3InstanceEnvironment, fmi3LogMessageCallback) {
            (self.0, self.1)
        }
    }
    let callback = Callback(environment, log);
    Box::new(move |severity, message| {
        let (environment, log) = callback.get();
        let Some(log) = log else { return };
        let (code, category) = severity.status_and_category();
        let text = CString::new(message.replace('\0', " ")).expect("no NUL left");
        unsafe { log(environment, code, category.as_ptr(), text.as_ptr()) };
    })
}

#[no_mangle]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: fmi3Instance,
    _loggingOn: fmi3Boolean,
    _nCategories: usize,
    _categories: *const fmi3String,
) -> fmi3Status {
    // Errors are always logged, and there is nothing else to log.
    status(with_instance(instance, "fmi3SetDebugLogging", |_| Ok(())))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    _instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    eventModeUsed: fmi3Boolean,
    _earlyReturnAllowed: fmi3Boolean,
    _requiredIntermediateVariables: *const fmi3ValueReference,
    _nRequiredIntermediateVariables: usize,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _intermediateUpdate: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    let log = logger(instanceEnvironment, logMessage);
    crate::guard::instantiate("fmi3InstantiateCoSimulation", &log, || {
        if eventModeUsed {
            return Err("this FMU has no events: instantiate it with eventModeUsed = false".to_string());
        }
        let resources = std::path::Path::new(text(resourcePath));
        Instance::from_resources(resources, text(instantiationToken), logger(instanceEnvironment, logMessage))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    _instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
) -> fmi3Instance {
    logger(instanceEnvironment, logMessage)(Severity::Error, "this FMU supports co-simulation only");
    std::ptr::null_mut()
}

#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    _instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _clockUpdate: fmi3ClockUpdateCallback,
    _lockPreemption: fmi3LockPreemptionCallback,
    _unlockPreemption: fmi3LockPreemptionCallback,
) -> fmi3Instance {
    logger(instanceEnvironment, logMessage)(Severity::Error, "this FMU supports co-simulation only");
    std::ptr::null_mut()
}

#[no_mangle]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    crate::guard::free(instance);
}

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    _toleranceDefined: fmi3Boolean,
    _tolerance: fmi3Float64,
    startTime: fmi3Float64,
    _stopTimeDefined: fmi3Boolean,
    _stopTime: fmi3Float64,
) -> fmi3Status {
    status(with_instance(instance, "fmi3EnterInitializationMode", |i| {
        i.set_start_time(startTime)?;
        i.enter_initialization()
    }))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
    status(with_instance(instance, "fmi3ExitInitializationMode", |i| i.exit_initialization()))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterStepMode(instance: fmi3Instance) -> fmi3Status {
    // Without event mode, exiting initialisation enters step mode: nothing left to do.
    status(with_instance(instance, "fmi3EnterStepMode", |i| match i.phase() {
        crate::instance::Phase::Stepping => Ok(()),
        p => Err(format!("cannot enter step mode in phase {p:?}")),
    }))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
    status(with_instance(instance, "fmi3Terminate", |i| i.terminate()))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
    status(with_instance(instance, "fmi3Reset", |i| {
        i.reset();
        Ok(())
    }))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    let (references, values) = ((valueReferences, nValueReferences), (values, nValues));
    status(get_values(instance, "fmi3GetFloat64", references, values, Instance::get_real))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    let (references, values) = ((valueReferences, nValueReferences), (values, nValues));
    status(set_values(instance, "fmi3SetFloat64", references, values, Instance::set_real))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetBoolean(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Boolean,
    nValues: usize,
) -> fmi3Status {
    let (references, values) = ((valueReferences, nValueReferences), (values, nValues));
    status(get_values(instance, "fmi3GetBoolean", references, values, Instance::get_boolean))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> fmi3Status {
    status(with_instance(instance, "fmi3DoStep", |i| {
        let result = i.do_step(currentCommunicationPoint, communicationStepSize);
        for flag in [eventHandlingNeeded, terminateSimulation, earlyReturn] {
            if let Some(f) = flag.as_mut() {
                *f = false;
            }
        }
        if let Some(t) = lastSuccessfulTime.as_mut() {
            *t = i.get_real(crate::variables::vr::TIME)?;
        }
        result
    }))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetFMUState(instance: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    status(state_exports::get(instance, state, "fmi3GetFMUState"))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetFMUState(instance: fmi3Instance, state: fmi3FMUState) -> fmi3Status {
    status(state_exports::set(instance, state, "fmi3SetFMUState"))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3FreeFMUState(instance: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    status(state_exports::free(instance, state, "fmi3FreeFMUState"))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: fmi3Instance,
    state: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    status(state_exports::size(instance, state, size, "fmi3SerializedFMUStateSize"))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    state: fmi3FMUState,
    serializedState: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    status(state_exports::serialize(instance, state, serializedState, size, "fmi3SerializeFMUState"))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    serializedState: *const fmi3Byte,
    size: usize,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    status(state_exports::deserialize(instance, serializedState, size, state, "fmi3DeserializeFMUState"))
}
