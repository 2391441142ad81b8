//! The catenary model as a co-simulation FMU, FMI 3.0 and 2.0, for Linux x86-64 (docs/fmu.md).
//!
//! One variable table ([`variables`]) drives both the exported functions ([`fmi3`], [`fmi2`],
//! feature "exports") and the generated `modelDescription.xml` ([`description`]). An instance
//! ([`instance::Instance`]) reads its scenario and input mode from the FMU's resources, builds the
//! core's simulation when initialisation ends, and steps it with a fixed internal step, the
//! scenario's time step; `doStep` allocates nothing and takes no lock, and its FMU state is the
//! core's state snapshot.

pub mod description;
pub mod export;
mod fmu_state;
mod guard;
pub mod instance;
pub mod options;
mod phase;
#[cfg(feature = "exports")]
mod state_exports;
pub mod variables;

#[cfg(feature = "exports")]
pub mod fmi2;
#[cfg(feature = "exports")]
pub mod fmi3;

pub use description::FmiVersion;
pub use export::{export, ExportFiles};
pub use options::InputMode;
