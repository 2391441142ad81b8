//! Time integration: Newmark's method in effective-stiffness (acceleration) form.
pub mod newmark;
pub mod products;
pub use newmark::{nan_max, AlphaHistory, LinearNewmark, Newmark};
pub use products::BeamProducts;
pub mod active_set;
