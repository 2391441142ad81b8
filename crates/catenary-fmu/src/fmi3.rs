//! The FMI 3.0 functions, hand-written: fmi-export (the maintained Rust FMI 3.0 exporter) leaves
//! the FMU-state functions unimplemented (they panic) and fixes the variables at compile time,
//! where ours depend on the input mode chosen at export. Signatures of `fmi3FunctionTypes.h` 3.0.x.
//! Every function of the standard is exported; those of capabilities the description does not
//! claim (model exchange, scheduled execution, clocks, derivatives) return fmi3Error.
#![allow(non_snake_case, non_camel_case_types, clippy::missing_safety_doc, clippy::too_many_arguments)]

use std::ffi::{c_char, c_void, CStr, CString};

use crate::guard::{panic_text, slice, slice_mut, with_instance, Outcome};
use crate::instance::{FmuState, Instance, Severity};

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

const OK: fmi3Status = 0;
const ERROR: fmi3Status = 3;
const FATAL: fmi3Status = 4;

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

fn status(outcome: Outcome) -> fmi3Status {
    match outcome {
        Outcome::Ok => OK,
        Outcome::Error => ERROR,
        Outcome::Fatal => FATAL,
    }
}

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
        let (code, category) = match severity {
            Severity::Warning => (1, c"logStatusWarning"),
            Severity::Error => (ERROR, c"logStatusError"),
        };
        let text = CString::new(message.replace('\0', " ")).expect("no NUL left");
        unsafe { log(environment, code, category.as_ptr(), text.as_ptr()) };
    })
}

unsafe fn text<'a>(s: fmi3String) -> &'a str {
    if s.is_null() {
        ""
    } else {
        CStr::from_ptr(s).to_str().unwrap_or("")
    }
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
    let made = std::panic::catch_unwind(|| {
        if eventModeUsed {
            return Err("this FMU has no events: instantiate it with eventModeUsed = false".to_string());
        }
        let resources = std::path::Path::new(text(resourcePath));
        Instance::from_resources(resources, text(instantiationToken), logger(instanceEnvironment, logMessage))
    });
    match made {
        Ok(Ok(instance)) => Box::into_raw(Box::new(instance)) as fmi3Instance,
        Ok(Err(message)) => {
            log(Severity::Error, &format!("fmi3InstantiateCoSimulation: {message}"));
            std::ptr::null_mut()
        }
        Err(payload) => {
            log(Severity::Error, &format!("fmi3InstantiateCoSimulation: internal error: {}", panic_text(payload.as_ref())));
            std::ptr::null_mut()
        }
    }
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
    if !instance.is_null() {
        let _ = std::panic::catch_unwind(|| drop(Box::from_raw(instance as *mut Instance)));
    }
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
    status(with_instance(instance, "fmi3EnterStepMode", |i| {
        match i.phase() {
            crate::instance::Phase::Stepping => Ok(()),
            p => Err(format!("cannot enter step mode in phase {p:?}")),
        }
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
    status(with_instance(instance, "fmi3GetFloat64", |i| {
        if nValues != nValueReferences {
            return Err(format!("{nValues} values for {nValueReferences} scalar variables"));
        }
        for (r, v) in slice(valueReferences, nValueReferences)?.iter().zip(slice_mut(values, nValues)?) {
            *v = i.get_real(*r)?;
        }
        Ok(())
    }))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    status(with_instance(instance, "fmi3SetFloat64", |i| {
        if nValues != nValueReferences {
            return Err(format!("{nValues} values for {nValueReferences} scalar variables"));
        }
        for (r, v) in slice(valueReferences, nValueReferences)?.iter().zip(slice(values, nValues)?) {
            i.set_real(*r, *v)?;
        }
        Ok(())
    }))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetBoolean(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Boolean,
    nValues: usize,
) -> fmi3Status {
    status(with_instance(instance, "fmi3GetBoolean", |i| {
        if nValues != nValueReferences {
            return Err(format!("{nValues} values for {nValueReferences} scalar variables"));
        }
        for (r, v) in slice(valueReferences, nValueReferences)?.iter().zip(slice_mut(values, nValues)?) {
            *v = i.get_boolean(*r)?;
        }
        Ok(())
    }))
}

/// Getters and setters of types this FMU has no variables of: an error naming the reference.
macro_rules! no_variables_of_type {
    ($($name:ident($($arg:ident: $ty:ty),*);)*) => {$(
        #[no_mangle]
        pub unsafe extern "C" fn $name(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: usize,
            $($arg: $ty),*
        ) -> fmi3Status {
            $(let _ = $arg;)*
            status(with_instance(instance, stringify!($name), |_| {
                match slice(valueReferences, nValueReferences)?.first() {
                    None => Ok(()),
                    Some(r) => Err(format!("no variable of this type has value reference {r}")),
                }
            }))
        }
    )*};
}

no_variables_of_type! {
    fmi3GetFloat32(values: *mut f32, nValues: usize);
    fmi3GetInt8(values: *mut i8, nValues: usize);
    fmi3GetUInt8(values: *mut u8, nValues: usize);
    fmi3GetInt16(values: *mut i16, nValues: usize);
    fmi3GetUInt16(values: *mut u16, nValues: usize);
    fmi3GetInt32(values: *mut i32, nValues: usize);
    fmi3GetUInt32(values: *mut u32, nValues: usize);
    fmi3GetInt64(values: *mut i64, nValues: usize);
    fmi3GetUInt64(values: *mut u64, nValues: usize);
    fmi3GetString(values: *mut fmi3String, nValues: usize);
    fmi3GetBinary(valueSizes: *mut usize, values: *mut fmi3Binary, nValues: usize);
    fmi3GetClock(values: *mut fmi3Clock);
    fmi3SetFloat32(values: *const f32, nValues: usize);
    fmi3SetInt8(values: *const i8, nValues: usize);
    fmi3SetUInt8(values: *const u8, nValues: usize);
    fmi3SetInt16(values: *const i16, nValues: usize);
    fmi3SetUInt16(values: *const u16, nValues: usize);
    fmi3SetInt32(values: *const i32, nValues: usize);
    fmi3SetUInt32(values: *const u32, nValues: usize);
    fmi3SetInt64(values: *const i64, nValues: usize);
    fmi3SetUInt64(values: *const u64, nValues: usize);
    fmi3SetBoolean(values: *const fmi3Boolean, nValues: usize);
    fmi3SetString(values: *const fmi3String, nValues: usize);
    fmi3SetBinary(valueSizes: *const usize, values: *const fmi3Binary, nValues: usize);
    fmi3SetClock(values: *const fmi3Clock);
    fmi3GetIntervalDecimal(intervals: *mut f64, qualifiers: *mut fmi3IntervalQualifier);
    fmi3GetIntervalFraction(counters: *mut u64, resolutions: *mut u64, qualifiers: *mut fmi3IntervalQualifier);
    fmi3GetShiftDecimal(shifts: *mut f64);
    fmi3GetShiftFraction(counters: *mut u64, resolutions: *mut u64);
    fmi3SetIntervalDecimal(intervals: *const f64);
    fmi3SetIntervalFraction(counters: *const u64, resolutions: *const u64);
    fmi3SetShiftDecimal(shifts: *const f64);
    fmi3SetShiftFraction(counters: *const u64, resolutions: *const u64);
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
    status(with_instance(instance, "fmi3GetFMUState", |i| {
        let out = state.as_mut().ok_or("FMUState is NULL")?;
        let snapshot = i.snapshot()?;
        match (*out as *mut FmuState).as_mut() {
            Some(existing) => *existing = snapshot,
            None => *out = Box::into_raw(Box::new(snapshot)) as fmi3FMUState,
        }
        Ok(())
    }))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetFMUState(instance: fmi3Instance, state: fmi3FMUState) -> fmi3Status {
    status(with_instance(instance, "fmi3SetFMUState", |i| {
        i.restore((state as *const FmuState).as_ref().ok_or("FMUState is NULL")?)
    }))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3FreeFMUState(instance: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    status(with_instance(instance, "fmi3FreeFMUState", |_| {
        if let Some(s) = state.as_mut() {
            if !s.is_null() {
                drop(Box::from_raw(*s as *mut FmuState));
            }
            *s = std::ptr::null_mut();
        }
        Ok(())
    }))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: fmi3Instance,
    state: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    status(with_instance(instance, "fmi3SerializedFMUStateSize", |_| {
        let s = (state as *const FmuState).as_ref().ok_or("FMUState is NULL")?;
        *size.as_mut().ok_or("size is NULL")? = s.to_bytes().len();
        Ok(())
    }))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    state: fmi3FMUState,
    serializedState: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    status(with_instance(instance, "fmi3SerializeFMUState", |_| {
        let bytes = (state as *const FmuState).as_ref().ok_or("FMUState is NULL")?.to_bytes();
        if bytes.len() != size {
            return Err(format!("the state takes {} bytes, the buffer has {size}", bytes.len()));
        }
        slice_mut(serializedState, size)?.copy_from_slice(&bytes);
        Ok(())
    }))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    serializedState: *const fmi3Byte,
    size: usize,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    status(with_instance(instance, "fmi3DeserializeFMUState", |_| {
        let decoded = FmuState::from_bytes(slice(serializedState, size)?)?;
        let out = state.as_mut().ok_or("FMUState is NULL")?;
        match (*out as *mut FmuState).as_mut() {
            Some(existing) => *existing = decoded,
            None => *out = Box::into_raw(Box::new(decoded)) as fmi3FMUState,
        }
        Ok(())
    }))
}

/// Functions of capabilities the description does not claim: an error if called.
macro_rules! unsupported {
    ($($name:ident($($arg:ident: $ty:ty),*);)*) => {$(
        #[no_mangle]
        pub unsafe extern "C" fn $name(instance: fmi3Instance, $($arg: $ty),*) -> fmi3Status {
            $(let _ = $arg;)*
            status(with_instance(instance, stringify!($name), |_| {
                Err("not supported by this FMU (see its modelDescription.xml)".to_string())
            }))
        }
    )*};
}

unsupported! {
    fmi3EnterEventMode();
    fmi3GetNumberOfVariableDependencies(valueReference: fmi3ValueReference, nDependencies: *mut usize);
    fmi3GetVariableDependencies(
        dependent: fmi3ValueReference, elementIndicesOfDependent: *mut usize,
        independents: *mut fmi3ValueReference, elementIndicesOfIndependents: *mut usize,
        dependencyKinds: *mut fmi3DependencyKind, nDependencies: usize
    );
    fmi3GetDirectionalDerivative(
        unknowns: *const fmi3ValueReference, nUnknowns: usize, knowns: *const fmi3ValueReference,
        nKnowns: usize, seed: *const f64, nSeed: usize, sensitivity: *mut f64, nSensitivity: usize
    );
    fmi3GetAdjointDerivative(
        unknowns: *const fmi3ValueReference, nUnknowns: usize, knowns: *const fmi3ValueReference,
        nKnowns: usize, seed: *const f64, nSeed: usize, sensitivity: *mut f64, nSensitivity: usize
    );
    fmi3EnterConfigurationMode();
    fmi3ExitConfigurationMode();
    fmi3EvaluateDiscreteStates();
    fmi3UpdateDiscreteStates(
        discreteStatesNeedUpdate: *mut bool, terminateSimulation: *mut bool,
        nominalsOfContinuousStatesChanged: *mut bool, valuesOfContinuousStatesChanged: *mut bool,
        nextEventTimeDefined: *mut bool, nextEventTime: *mut f64
    );
    fmi3EnterContinuousTimeMode();
    fmi3CompletedIntegratorStep(
        noSetFMUStatePriorToCurrentPoint: bool, enterEventMode: *mut bool, terminateSimulation: *mut bool
    );
    fmi3SetTime(time: f64);
    fmi3SetContinuousStates(continuousStates: *const f64, nContinuousStates: usize);
    fmi3GetContinuousStateDerivatives(derivatives: *mut f64, nContinuousStates: usize);
    fmi3GetEventIndicators(eventIndicators: *mut f64, nEventIndicators: usize);
    fmi3GetContinuousStates(continuousStates: *mut f64, nContinuousStates: usize);
    fmi3GetNominalsOfContinuousStates(nominals: *mut f64, nContinuousStates: usize);
    fmi3GetNumberOfEventIndicators(nEventIndicators: *mut usize);
    fmi3GetNumberOfContinuousStates(nContinuousStates: *mut usize);
    fmi3GetOutputDerivatives(
        valueReferences: *const fmi3ValueReference, nValueReferences: usize, orders: *const i32,
        values: *mut f64, nValues: usize
    );
    fmi3ActivateModelPartition(clockReference: fmi3ValueReference, activationTime: f64);
}
