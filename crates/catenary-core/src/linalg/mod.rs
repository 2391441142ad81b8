//! Banded linear algebra: storage and matrix-vector products ([`banded`]) and an LU factorisation
//! without pivoting ([`lu`]) for the diagonally dominant effective matrices of Newmark's method.
pub mod banded;
pub mod beam_products;
mod fixed;
pub mod lu;
mod simd;
pub mod wire_band;

pub use banded::BandedMatrix;
pub use beam_products::BeamProducts;
pub use lu::{BandedLu, FactorError};
pub use wire_band::WireBand;
