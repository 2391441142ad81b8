//! Finite elements: Hermite cubic shape functions ([`hermite`]), the tensioned beam element in the
//! resting and moving frames ([`beam`]), and point couplings (droppers, masts, forces) evaluated
//! through the shape functions at arbitrary positions ([`point`]).
pub mod beam;
pub mod hermite;
pub mod point;
