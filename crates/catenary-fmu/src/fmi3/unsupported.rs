//! The FMI 3.0 functions of what this FMU does not have: getters and setters of types it has no
//! variables of (an error naming the reference, nothing for an empty list), and the functions of
//! capabilities its description does not claim (model exchange, events, clocks, derivatives),
//! which return fmi3Error. The standard asks for every function to be exported.
#![allow(non_snake_case, clippy::missing_safety_doc)]

use super::*;
use crate::guard::{slice, with_instance};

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
