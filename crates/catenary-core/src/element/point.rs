//! Point couplings through the shape functions: a force, spring or mass at an arbitrary position.
//!
//! A quantity at position x on one wire is `N(x) . q_e` for the element containing x; a coupling
//! between the two wires at x (a dropper) uses `g = [N_carrier, -N_contact]` over the element's
//! eight DOFs. Such a coupling is stored as a small sparse vector.

/// Sparse coefficient vector with at most 8 entries: `value = sum coef[k] * q[dofs[k]]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SparseVector {
    /// Global DOF indices, (len).
    pub dofs: [usize; 8],
    /// Coefficients (dimensionless for displacement DOFs, m for rotations), (len).
    pub coef: [f64; 8],
    /// Number of entries used.
    pub len: usize,
}

impl SparseVector {
    pub const EMPTY: SparseVector = SparseVector { dofs: [0; 8], coef: [0.0; 8], len: 0 };

    /// Appends the four entries `scale * n` on `dofs`.
    pub fn push4(&mut self, dofs: [usize; 4], n: [f64; 4], scale: f64) {
        for k in 0..4 {
            self.dofs[self.len] = dofs[k];
            self.coef[self.len] = scale * n[k];
            self.len += 1;
        }
    }

    pub fn dofs(&self) -> &[usize] {
        &self.dofs[..self.len]
    }
    pub fn coefs(&self) -> &[f64] {
        &self.coef[..self.len]
    }

    /// First and last mesh node of the entries ((0, 0) when empty).
    #[inline]
    pub fn node_range(&self) -> (usize, usize) {
        let nodes = self.dofs().iter().map(|d| d / crate::mesh::DOFS_PER_NODE);
        (nodes.clone().min().unwrap_or(0), nodes.max().unwrap_or(0))
    }

    /// g . q
    #[inline]
    pub fn dot(&self, q: &[f64]) -> f64 {
        (0..self.len).map(|k| self.coef[k] * q[self.dofs[k]]).sum()
    }

    /// y += s * g
    #[inline]
    pub fn scatter_add(&self, s: f64, y: &mut [f64]) {
        for k in 0..self.len {
            y[self.dofs[k]] += s * self.coef[k];
        }
    }
}
