//! Linear algebra for the effective matrices of Newmark's method (diagonally dominant, factored
//! without pivoting), in three families:
//! - band matrices and their LU ([`banded`], [`lu`], with `fixed`'s fixed-width kernels): the
//!   resting frame; bordered by a few extra unknowns ([`bordered`]: stitch wires in the statics);
//! - block-tridiagonal matrices of 4 x 4 node blocks and their LU ([`block`], [`block_lu`], AVX2 in
//!   `block_simd`): the moving frame's solver that refactors every step;
//! - the two uncoupled wires ([`wire_band`]'s compact products, [`wire_lu`]'s constant
//!   factorisation and local solves, AVX2 in `wire_band_simd` and `wire_simd`): the moving frame's
//!   default solver, which adds the travelling supports as a low-rank correction
//!   ([`crate::moving::low_rank`]).
pub mod banded;
pub mod block;
pub mod block_lu;
mod block_simd;
pub mod bordered;
mod fixed;
pub mod lu;
mod simd;
pub mod wire_band;
mod wire_band_simd;
pub mod wire_lu;
mod wire_simd;

pub use banded::BandedMatrix;
pub use block::BlockTridiagonal;
pub use block_lu::BlockLu;
pub use bordered::{BorderedLu, BorderedMatrix};
pub use lu::{BandedLu, FactorError};
pub use wire_band::WireBand;
pub use wire_lu::WireLu;

/// A factorisation that solves for a point load locally (the contact influences); `&mut` for
/// the solvers that need scratch space.
pub trait LocalSolve {
    /// Solves `A x = b` for the sparse `b` with entries `coefs` at rows `dofs`; `x` is zero
    /// outside `previous` on entry and outside the returned window on return.
    fn solve_sparse_local(
        &mut self,
        dofs: &[usize],
        coefs: &[f64],
        x: &mut [f64],
        previous: (usize, usize),
    ) -> (usize, usize);
}

/// The entries `(i, j, coef u_i v_j)` of a point coupling's matrix `coef u v^T`, u and v given on
/// the DOFs `dofs_u` and `dofs_v` (what every matrix's `add_outer` adds).
#[inline]
pub(crate) fn for_each_outer(
    dofs_u: &[usize],
    u: &[f64],
    dofs_v: &[usize],
    v: &[f64],
    coef: f64,
    mut add: impl FnMut(usize, usize, f64),
) {
    for (&i, &ui) in dofs_u.iter().zip(u) {
        for (&j, &vj) in dofs_v.iter().zip(v) {
            add(i, j, coef * ui * vj);
        }
    }
}

/// The common start of a [`LocalSolve`]: clears the previous window of `x`, adds the point load
/// `coefs` at rows `dofs`, and returns its first and last row (`None` for an empty load).
pub(crate) fn place_point_load(
    dofs: &[usize],
    coefs: &[f64],
    x: &mut [f64],
    previous: (usize, usize),
) -> Option<(usize, usize)> {
    x[previous.0..previous.1].fill(0.0);
    let (&first, &last) = (dofs.iter().min()?, dofs.iter().max()?);
    for (&d, &c) in dofs.iter().zip(coefs) {
        x[d] += c;
    }
    Some((first, last))
}

/// The factorisations whose own `solve_sparse_local` is the trait's.
macro_rules! local_solve_by_method {
    ($($t:ty),*) => {$(
        impl LocalSolve for $t {
            fn solve_sparse_local(&mut self, dofs: &[usize], coefs: &[f64], x: &mut [f64], previous: (usize, usize)) -> (usize, usize) {
                <$t>::solve_sparse_local(self, dofs, coefs, x, previous)
            }
        }
    )*};
}
local_solve_by_method!(BandedLu, BlockLu);

/// What a product starts from: f itself, zero, or another vector.
#[derive(Clone, Copy, Debug)]
enum Start<'a> {
    Accumulate,
    Zero,
    From(&'a [f64]),
}
