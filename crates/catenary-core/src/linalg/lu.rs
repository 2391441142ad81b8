//! LU factorisation of a banded matrix without pivoting, in place, and the triangular solves.
//!
//! Newmark's effective matrix `M + gamma dt C + beta dt^2 K` is dominated by the mass matrix and
//! (in the resting frame) symmetric positive definite, so Gaussian elimination without row exchanges
//! is stable and keeps the band: L has kl sub-diagonals, U has ku super-diagonals. Cost: factor
//! O(n kl ku), solve O(n (kl + ku)). A pivot that is tiny compared with its row is reported as an
//! error rather than dividing by it.

use super::banded::BandedMatrix;

/// Why a factorisation failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FactorError {
    /// Pivot `index` is zero, not finite, or below `1e-13` of its row's largest entry.
    #[error("matrix is singular or not factorable without pivoting: pivot {index} is {value:e}")]
    SingularPivot { index: usize, value: f64 },
    /// The 4 x 4 pivot block of `node` (its DOFs 4 node ..= 4 node + 3) is singular: its
    /// determinant is zero, not finite, or below `1e-13` of the product of its diagonal.
    #[error("matrix is singular or not factorable without pivoting: the pivot block of node {node} has determinant {determinant:e}")]
    SingularBlock { node: usize, determinant: f64 },
}

/// Relative pivot threshold: smaller pivots mean the matrix is (numerically) singular.
const PIVOT_TOLERANCE: f64 = 1e-13;

/// Entries of a local solve below this fraction of the peak are dropped ([`BandedLu::solve_sparse_local`]):
/// a tenth of the double-precision unit round-off.
pub const LOCAL_TOLERANCE: f64 = 1e-17;

/// A banded LU factorisation. Holds the factors in the band storage of the factored matrix
/// (unit lower triangle implicit) and the reciprocal pivots.
#[derive(Clone, Debug)]
pub struct BandedLu {
    factors: BandedMatrix,
    /// 1 / U[i][i], (n).
    inv_pivot: Vec<f64>,
}

impl BandedLu {
    /// Allocates a factorisation workspace for matrices shaped like `shape`.
    pub fn with_shape_of(shape: &BandedMatrix) -> Self {
        Self {
            factors: BandedMatrix::zeros(shape.dim(), shape.lower(), shape.upper()),
            inv_pivot: vec![0.0; shape.dim()],
        }
    }

    /// Factors a copy of `a` (allocating). Use [`BandedLu::refactor`] in loops.
    pub fn factor(a: &BandedMatrix) -> Result<Self, FactorError> {
        let mut lu = Self::with_shape_of(a);
        lu.refactor(a)?;
        Ok(lu)
    }

    pub fn dim(&self) -> usize {
        self.factors.dim()
    }

    /// Factors `a` into this workspace without allocating.
    pub fn refactor(&mut self, a: &BandedMatrix) -> Result<(), FactorError> {
        self.factors.copy_from(a);
        self.factor_in_place()
    }

    /// Factors `base` plus whatever `modify` adds to it, with a single copy of the band: the
    /// effective matrix of a step is a constant part plus a few travelling couplings.
    pub fn refactor_modified(
        &mut self,
        base: &BandedMatrix,
        modify: impl FnOnce(&mut BandedMatrix),
    ) -> Result<(), FactorError> {
        self.factors.copy_from(base);
        modify(&mut self.factors);
        self.factor_in_place()
    }

    fn factor_in_place(&mut self) -> Result<(), FactorError> {
        if self.factors.lower() == 7 && self.factors.upper() == 7 {
            #[cfg(target_arch = "x86_64")]
            if super::simd::avx2_fma() {
                // SAFETY: the CPU supports the features the function is compiled for.
                return unsafe { self.factor_catenary_avx2() };
            }
            self.factor_fixed::<7, 7, 15>()
        } else {
            self.factor_generic(0, self.factors.dim())
        }
    }

    /// The catenary-band kernel compiled for AVX2 + FMA (4-wide vectors): taken at run time where
    /// the CPU has them.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn factor_catenary_avx2(&mut self) -> Result<(), FactorError> {
        self.factor_fixed::<7, 7, 15>()
    }

    /// Checks pivot k and returns its reciprocal.
    #[inline(always)]
    fn pivot(&mut self, k: usize) -> Result<f64, FactorError> {
        let scale = self.factors.row_max_abs(k);
        let pivot = self.factors.get(k, k);
        if !pivot.is_finite() || pivot.abs() <= PIVOT_TOLERANCE * scale || pivot == 0.0 {
            return Err(FactorError::SingularPivot { index: k, value: pivot });
        }
        let inv = 1.0 / pivot;
        self.inv_pivot[k] = inv;
        Ok(inv)
    }

    /// Interior pivots with the compile-time band kernel, the last ones generic. The pivot test
    /// uses one scale for the whole matrix, its largest diagonal entry, instead of a scan of every
    /// row (15 comparisons per pivot): the Newmark matrices are dominated by their diagonals.
    #[inline(always)]
    fn factor_fixed<const KL: usize, const KU: usize, const W: usize>(&mut self) -> Result<(), FactorError> {
        let interior_end = self.factor_fixed_pivots::<KL, KU, W>()?;
        self.factor_generic(interior_end, self.factors.dim())
    }

    /// The interior pivots with the compile-time kernel; returns the first pivot left to the
    /// generic code.
    #[inline(always)]
    fn factor_fixed_pivots<const KL: usize, const KU: usize, const W: usize>(&mut self) -> Result<usize, FactorError> {
        let n = self.factors.dim();
        let interior_end = n.saturating_sub(KL.max(KU));
        let scale = (0..n).fold(0.0_f64, |m, k| m.max(self.factors.raw()[k * W + KL].abs()));
        for k in 0..interior_end {
            let data = self.factors.raw_mut();
            let pivot = data[k * W + KL];
            if !pivot.is_finite() || pivot.abs() <= PIVOT_TOLERANCE * scale || pivot == 0.0 {
                return Err(FactorError::SingularPivot { index: k, value: pivot });
            }
            let inv = 1.0 / pivot;
            self.inv_pivot[k] = inv;
            super::fixed::eliminate::<KL, KU, W>(self.factors.raw_mut(), k, inv);
        }
        Ok(interior_end)
    }

    /// Gaussian elimination of pivots `from..to`, any band.
    fn factor_generic(&mut self, from: usize, to: usize) -> Result<(), FactorError> {
        let n = self.factors.dim();
        let kl = self.factors.lower();
        let ku = self.factors.upper();
        let w = self.factors.width();
        for k in from..to {
            let inv = self.pivot(k)?;
            let i_end = (k + kl).min(n - 1);
            let j_end = (k + ku).min(n - 1);
            let data = self.factors.raw_mut();
            for i in k + 1..=i_end {
                // Row i, column k: index i*w + (k + kl - i).
                let lik_idx = i * w + (k + kl - i);
                let lik = data[lik_idx] * inv;
                data[lik_idx] = lik;
                if lik != 0.0 {
                    // A[i][j] -= lik * A[k][j] for j = k+1 ..= j_end: both rows contiguous.
                    let ri = i * w + (k + 1 + kl - i);
                    let rk = k * w + (k + 1 + kl - k);
                    let len = j_end - k;
                    for t in 0..len {
                        data[ri + t] -= lik * data[rk + t];
                    }
                }
            }
        }
        Ok(())
    }

    /// Solves A x = b in place (x holds b on entry).
    pub fn solve_in_place(&self, x: &mut [f64]) {
        let n = self.factors.dim();
        assert_eq!(x.len(), n);
        if self.factors.lower() == 7 && self.factors.upper() == 7 && n > 16 {
            #[cfg(target_arch = "x86_64")]
            if super::simd::avx2_fma() {
                // SAFETY: the CPU supports the features the function is compiled for.
                unsafe { self.solve_catenary_avx2(x) };
                return;
            }
            self.solve_fixed::<7, 7, 15>(x);
        } else {
            self.solve_generic(x);
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn solve_catenary_avx2(&self, x: &mut [f64]) {
        self.solve_fixed::<7, 7, 15>(x);
    }

    #[inline(always)]
    fn solve_fixed<const KL: usize, const KU: usize, const W: usize>(&self, x: &mut [f64]) {
        let n = self.factors.dim();
        let data = self.factors.raw();
        // Columns 0..n-KL push their contributions down; the last KL rows still need the
        // contributions of their own last columns, i.e. the entries of L inside the trailing block.
        super::fixed::forward_columns::<KL, W>(data, x);
        for i in n - KL + 1..n {
            let row = self.factors.row(i);
            let mut s = x[i];
            for j in n - KL..i {
                s -= row[j + KL - i] * x[j];
            }
            x[i] = s;
        }
        super::fixed::backward_columns::<KL, KU, W>(data, &self.inv_pivot, x);
        self.backward_head::<KL, KU, W>(x);
    }

    /// Columns KU-1 down to 0 of the column-oriented back substitution: finalise and push to the
    /// rows above, which the kernel's window (k >= KU) does not reach.
    #[inline(always)]
    fn backward_head<const KL: usize, const KU: usize, const W: usize>(&self, x: &mut [f64]) {
        let data = self.factors.raw();
        for k in (0..KU).rev() {
            let xk = x[k] * self.inv_pivot[k];
            x[k] = xk;
            for d in 1..=k {
                x[k - d] -= data[(k - d) * W + KL + d] * xk;
            }
        }
    }

    /// Solves `A x = b` for a sparse `b` (entries `coefs` at rows `dofs`, any order) whose solution
    /// is local, touching only the rows where x is not negligible. `x` must be zero outside
    /// `previous` (the window this function returned last time for the same `x`, or `(0, 0)` for a
    /// zero vector); on return x is zero outside the returned window `[lo, hi)`.
    ///
    /// Newmark's effective matrix `M + gamma dt C + beta dt^2 K` has a Green's function that decays
    /// over about `c dt sqrt(beta)` (c the wave speed): 3.5 cm for the EN 50318 contact wire at
    /// dt = 0.5 ms. So the forward sweep stops once a whole band of L^-1 b has fallen below
    /// `LOCAL_TOLERANCE` of its peak, and the backward sweep once a band of x has; the values
    /// dropped are below one round-off unit of the solution. What it buys: a point-force influence
    /// in O(window) instead of two O(n) sweeps (the contact solve of `pantograph/contact.rs`).
    pub fn solve_sparse_local(
        &self,
        dofs: &[usize],
        coefs: &[f64],
        x: &mut [f64],
        previous: (usize, usize),
    ) -> (usize, usize) {
        let n = self.factors.dim();
        let (kl, ku) = (self.factors.lower(), self.factors.upper());
        let Some((first, last)) = super::place_point_load(dofs, coefs, x, previous) else { return (0, 0) };
        // Forward: y = L^-1 b is zero above `first`.
        let mut peak = x[first..=last].iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        if peak == 0.0 {
            return (0, 0);
        }
        let mut end = n;
        let mut quiet = 0;
        for i in first + 1..n {
            self.forward_window(x, i, first);
            let v = x[i].abs();
            peak = peak.max(v);
            quiet = if v <= LOCAL_TOLERANCE * peak { quiet + 1 } else { 0 };
            if i > last && quiet > kl {
                x[i - kl..=i].fill(0.0);
                end = i - kl;
                break;
            }
        }
        // Backward: x = U^-1 y, from the end of the window up to where x has died out above `first`.
        let mut peak = 0.0_f64;
        let mut start = 0;
        let mut quiet = 0;
        for i in (0..end).rev() {
            self.backward_window(x, i, end);
            let v = x[i].abs();
            peak = peak.max(v);
            quiet = if v <= LOCAL_TOLERANCE * peak { quiet + 1 } else { 0 };
            if i < first && quiet > ku {
                x[i..=i + ku].fill(0.0);
                start = i + ku + 1;
                break;
            }
        }
        (start, end)
    }

    /// Forward substitution of row i, reading only columns >= `from` (zero above).
    #[inline]
    fn forward_window(&self, x: &mut [f64], i: usize, from: usize) {
        let kl = self.factors.lower();
        let row = self.factors.row(i);
        let mut s = x[i];
        for j in i.saturating_sub(kl).max(from)..i {
            s -= row[j + kl - i] * x[j];
        }
        x[i] = s;
    }

    /// Back substitution of row i, reading only columns < `to` (zero beyond).
    #[inline]
    fn backward_window(&self, x: &mut [f64], i: usize, to: usize) {
        let kl = self.factors.lower();
        let j1 = (i + self.factors.upper()).min(to - 1);
        let row = self.factors.row(i);
        let mut s = x[i];
        for j in i + 1..=j1 {
            s -= row[j + kl - i] * x[j];
        }
        x[i] = s * self.inv_pivot[i];
    }

    fn solve_generic(&self, x: &mut [f64]) {
        let n = self.factors.dim();
        for i in 0..n {
            self.forward_generic(x, i);
        }
        for i in (0..n).rev() {
            self.backward_generic(x, i);
        }
    }

    /// Forward substitution of row i with the unit lower triangle.
    #[inline]
    fn forward_generic(&self, x: &mut [f64], i: usize) {
        self.forward_window(x, i, 0);
    }

    /// Back substitution of row i with U.
    #[inline]
    fn backward_generic(&self, x: &mut [f64], i: usize) {
        self.backward_window(x, i, self.factors.dim());
    }
}
