//! Row-major banded matrix storage.
//!
//! Row `i` stores the entries `j = i - lower ..= i + upper` contiguously, so a matrix-vector product
//! and the LU sweeps read memory in order. Entries outside `0..n` are stored as zeros and never read.

/// A square banded matrix with `lower` sub-diagonals and `upper` super-diagonals.
#[derive(Clone, Debug, PartialEq)]
pub struct BandedMatrix {
    /// Dimension n (rows = columns).
    n: usize,
    /// Number of sub-diagonals kl.
    lower: usize,
    /// Number of super-diagonals ku.
    upper: usize,
    /// Row-major band storage, n x (kl + ku + 1); entry (i, j) at `i * width + (j + kl - i)`.
    data: Vec<f64>,
}

impl BandedMatrix {
    /// An n x n zero matrix with the given band.
    pub fn zeros(n: usize, lower: usize, upper: usize) -> Self {
        Self { n, lower, upper, data: vec![0.0; n * (lower + upper + 1)] }
    }

    pub fn dim(&self) -> usize {
        self.n
    }
    pub fn lower(&self) -> usize {
        self.lower
    }
    pub fn upper(&self) -> usize {
        self.upper
    }
    /// Stored entries per row: kl + ku + 1.
    pub fn width(&self) -> usize {
        self.lower + self.upper + 1
    }

    /// True when (i, j) lies inside the band.
    #[inline]
    pub fn in_band(&self, i: usize, j: usize) -> bool {
        i < self.n && j < self.n && j + self.lower >= i && j <= i + self.upper
    }

    #[inline]
    fn index(&self, i: usize, j: usize) -> usize {
        debug_assert!(self.in_band(i, j), "({i}, {j}) outside band of {self:?}");
        i * self.width() + (j + self.lower - i)
    }

    /// Entry (i, j); zero outside the band.
    #[inline]
    pub fn get(&self, i: usize, j: usize) -> f64 {
        if self.in_band(i, j) {
            self.data[self.index(i, j)]
        } else {
            0.0
        }
    }

    /// Sets entry (i, j), which must lie inside the band.
    #[inline]
    pub fn set(&mut self, i: usize, j: usize, value: f64) {
        let k = self.index(i, j);
        self.data[k] = value;
    }

    /// Adds `value` to entry (i, j), which must lie inside the band.
    #[inline]
    pub fn add(&mut self, i: usize, j: usize, value: f64) {
        let k = self.index(i, j);
        self.data[k] += value;
    }

    /// Adds `coef * u v^T` restricted to the given DOFs: the stiffness of a point coupling.
    pub fn add_outer(&mut self, dofs_u: &[usize], u: &[f64], dofs_v: &[usize], v: &[f64], coef: f64) {
        super::for_each_outer(dofs_u, u, dofs_v, v, coef, |i, j, value| self.add(i, j, value));
    }

    /// Row i's stored entries, with the column of the first one (may be "negative": offset handled).
    #[inline]
    pub fn row(&self, i: usize) -> &[f64] {
        let w = self.width();
        &self.data[i * w..(i + 1) * w]
    }

    #[inline]
    pub fn row_mut(&mut self, i: usize) -> &mut [f64] {
        let w = self.width();
        &mut self.data[i * w..(i + 1) * w]
    }

    /// Replaces row `i` by the identity row (a Dirichlet constraint on DOF i) and zeroes column i,
    /// keeping the matrix symmetric where it was.
    pub fn constrain(&mut self, i: usize, diagonal: f64) {
        let lo = i.saturating_sub(self.lower);
        let hi = (i + self.upper).min(self.n - 1);
        for j in lo..=hi {
            self.set(i, j, 0.0);
        }
        let lo = i.saturating_sub(self.upper);
        let hi = (i + self.lower).min(self.n - 1);
        for r in lo..=hi {
            self.set(r, i, 0.0);
        }
        self.set(i, i, diagonal);
    }

    /// self = a * x + b * y + c * z for matrices of identical shape (the Newmark effective matrix).
    pub fn set_linear_combination(&mut self, terms: &[(f64, &BandedMatrix)]) {
        for (_, m) in terms {
            assert!(m.n == self.n && m.lower == self.lower && m.upper == self.upper, "band shapes differ");
        }
        for (k, out) in self.data.iter_mut().enumerate() {
            *out = terms.iter().map(|(c, m)| c * m.data[k]).sum();
        }
    }

    /// Copies the entries of `other` (same shape).
    pub fn copy_from(&mut self, other: &BandedMatrix) {
        assert!(other.n == self.n && other.lower == self.lower && other.upper == self.upper);
        self.data.copy_from_slice(&other.data);
    }

    /// y = A x (overwrites y).
    pub fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        self.mul_vec_scaled_add(1.0, x, 0.0, y);
    }

    /// y = alpha * A x + beta * y. Inner loop over one row's contiguous band.
    pub fn mul_vec_scaled_add(&self, alpha: f64, x: &[f64], beta: f64, y: &mut [f64]) {
        assert_eq!(x.len(), self.n);
        assert_eq!(y.len(), self.n);
        let update = |yi: &mut f64, s: f64| *yi = alpha * s + if beta == 0.0 { 0.0 } else { beta * *yi };
        if self.lower == 7 && self.upper == 7 && self.n > 16 {
            for i in 0..7 {
                update(&mut y[i], self.row_dot(i, x));
            }
            for i in 7..self.n - 7 {
                update(&mut y[i], super::fixed::row_product::<7, 15>(&self.data, x, i));
            }
            for i in self.n - 7..self.n {
                update(&mut y[i], self.row_dot(i, x));
            }
        } else {
            for i in 0..self.n {
                update(&mut y[i], self.row_dot(i, x));
            }
        }
    }

    /// Row i of A x, any band, clipped to the matrix.
    #[inline]
    fn row_dot(&self, i: usize, x: &[f64]) -> f64 {
        let w = self.width();
        let kl = self.lower;
        let j0 = i.saturating_sub(kl);
        let j1 = (i + self.upper + 1).min(self.n);
        let row = &self.data[i * w + (j0 + kl - i)..i * w + (j1 + kl - i)];
        row.iter().zip(&x[j0..j1]).map(|(a, b)| a * b).sum()
    }

    /// The whole band storage, rows back to back (for kernels that sweep several rows).
    #[inline]
    pub(crate) fn raw_mut(&mut self) -> &mut [f64] {
        &mut self.data
    }
    #[inline]
    pub(crate) fn raw(&self) -> &[f64] {
        &self.data
    }

    /// Dense copy, row-major n x n (tests and small problems only).
    pub fn to_dense(&self) -> Vec<f64> {
        let mut d = vec![0.0; self.n * self.n];
        for i in 0..self.n {
            let j0 = i.saturating_sub(self.lower);
            let j1 = (i + self.upper + 1).min(self.n);
            for j in j0..j1 {
                d[i * self.n + j] = self.get(i, j);
            }
        }
        d
    }

    /// Largest absolute entry of row i (pivot threshold scale).
    pub fn row_max_abs(&self, i: usize) -> f64 {
        self.row(i).iter().fold(0.0_f64, |m, v| m.max(v.abs()))
    }
}
