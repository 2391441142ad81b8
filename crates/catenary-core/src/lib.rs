//! catenary-core: a finite-element model of a railway catenary (carrier and contact wire as
//! pretensioned Euler–Bernoulli beams, droppers, masts) for real-time and offline
//! pantograph–catenary simulation. Pure numerics: no Python, no file I/O.
//!
//! The pipeline, one module each:
//! 1. **scenario** ([`scenario`]): the TOML schema, validated with named errors;
//! 2. **structure**: [`mesh`], [`element`] matrices, the span's [`supports`] described once and
//!    placed along the line ([`layout`]),
//!    [`assemble`] (the beam element loop of both frames), [`statics`];
//! 3. **frame model**, compiled from the scenario (which it does not keep): the resting frame
//!    ([`resting`], a finite section, banded LU of [`linalg`]) or the moving, pantograph-fixed
//!    frame, the real-time model ([`moving`]: an endless periodic line travelling through a short
//!    domain with sponge layers, its supports a low-rank correction of a constant two-wire
//!    factorisation); the load's path and time stepping ([`stepping`]);
//! 4. **state**: one carried value per simulation ([`state`]), snapshot, restore and reset;
//! 5. **step**: Newmark / generalized-alpha ([`integrate`]) through one active-set loop for both
//!    frames ([`integrate::active_set`]), with the [`dropper`] law and [`pantograph`] contact;
//!    checked against physical bounds ([`divergence`]), subnormals flushed ([`subnormal`]);
//! 6. **observe** and **record** ([`simulation`]: the trait both frames implement; [`record`]);
//! 7. **run** ([`run`]: build the frame a scenario asks for, within a memory estimate
//!    ([`memory`]); the batch driver with per-step timing).

pub mod assemble;
pub mod design;
pub mod divergence;
pub mod dropper;
pub mod elasticity;
pub mod element;
pub mod error;
pub mod integrate;
pub mod irregularity;
pub mod layout;
pub mod linalg;
pub mod memory;
pub mod mesh;
pub mod moving;
pub mod pantograph;
pub mod record;
pub mod resting;
pub mod run;
pub mod scenario;
pub mod simulation;
pub mod state;
pub mod statics;
pub mod stepping;
pub mod stitch;
pub mod subnormal;
pub mod supports;

pub use error::{ModelError, ScenarioError, StepError};
pub use scenario::Scenario;
