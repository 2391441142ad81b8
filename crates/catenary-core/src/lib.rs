//! catenary-core: a finite-element model of a railway catenary (carrier and contact wire as
//! pretensioned Euler–Bernoulli beams, droppers, masts) for real-time and offline
//! pantograph–catenary simulation. Pure numerics: no Python, no file I/O.
//!
//! Pipeline, one module each:
//! scenario ([`scenario`], TOML schema) -> mesh ([`mesh`]) -> elements ([`element`]) ->
//! assembly ([`assemble`]) -> statics ([`statics`]) -> dynamics, with [`dropper`] laws,
//! [`pantograph`] contact and [`integrate`] Newmark / generalized-alpha, in one of two frames
//! behind the [`simulation`] trait: the resting frame ([`resting`], banded LU of [`linalg`]) or the
//! moving, pantograph-fixed frame, the real-time model ([`moving`]: an endless periodic line
//! travelling through a short domain with sponge layers, its supports a low-rank correction of a
//! constant two-wire factorisation) -> recording ([`record`]) -> run driver with timing ([`run`]). Every step is checked against
//! physical bounds ([`divergence`]); a run's memory is estimated before it is built ([`memory`]); subnormal numbers
//! are flushed to zero while a step runs ([`subnormal`]).

pub mod assemble;
pub mod divergence;
pub mod dropper;
pub mod element;
pub mod error;
pub mod integrate;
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
pub mod subnormal;
pub mod supports;

pub use error::{ModelError, ScenarioError, StepError};
pub use scenario::Scenario;
