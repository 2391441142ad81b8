//! Time integration: Newmark's method in effective-stiffness (acceleration) form.
pub mod newmark;
pub use newmark::{AlphaHistory, LinearNewmark, Newmark};
