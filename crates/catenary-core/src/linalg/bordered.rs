//! A symmetric band matrix bordered by a few extra unknowns (the nodes of stitch wires), and its
//! solve by the Schur complement on them:
//! ```text
//! [A  B] [x]   [f]      S = D - B^T A^-1 B,   z = S^-1 (g - B^T A^-1 f),
//! [B' D] [z] = [g]      x = A^-1 f - (A^-1 B) z
//! ```
//! A keeps its narrow band (the wires); B has a few non-zero columns (the extra unknowns tied to
//! the wires), each solved once per factorisation; S is small and dense. Symmetric positive
//! definite like A, so neither factorisation needs pivoting ([`super::lu`]).

use super::{BandedLu, BandedMatrix, FactorError};

/// `[A B; B^T D]`: the band A (n x n), the dense block D (m x m), the border B as entries.
#[derive(Clone, Debug)]
pub struct BorderedMatrix {
    pub band: BandedMatrix,
    /// D, row-major (m x m).
    tail: Vec<f64>,
    /// B's entries (row of A, column of D, value).
    border: Vec<(usize, usize, f64)>,
    extra: usize,
}

impl BorderedMatrix {
    /// `band` bordered by `extra` unknowns numbered after its rows.
    pub fn new(band: BandedMatrix, extra: usize) -> Self {
        BorderedMatrix { band, tail: vec![0.0; extra * extra], border: Vec::new(), extra }
    }

    /// Copies `other` (of the same shape) into this one; allocates nothing while B's entries fit
    /// the room reserved ([`BorderedMatrix::reserve`]).
    pub fn copy_from(&mut self, other: &BorderedMatrix) {
        self.band.copy_from(&other.band);
        self.tail.copy_from_slice(&other.tail);
        self.border.clear();
        self.border.extend_from_slice(&other.border);
    }

    /// Room for `more` entries of B beyond the present ones.
    pub fn reserve(&mut self, more: usize) {
        self.border.reserve(more);
    }

    /// Total unknowns: the band's and the extra ones.
    pub fn dim(&self) -> usize {
        self.band.dim() + self.extra
    }

    /// Adds `value` at (i, j) and, off the diagonal, at (j, i): indices at or beyond the band's
    /// size are the extra unknowns.
    pub fn add_symmetric(&mut self, i: usize, j: usize, value: f64) {
        let n = self.band.dim();
        match (i < n, j < n) {
            (true, true) => {
                self.band.add(i, j, value);
                if i != j {
                    self.band.add(j, i, value);
                }
            }
            (true, false) => self.border.push((i, j - n, value)),
            (false, true) => self.border.push((j, i - n, value)),
            (false, false) => {
                let m = self.extra;
                self.tail[(i - n) * m + (j - n)] += value;
                if i != j {
                    self.tail[(j - n) * m + (i - n)] += value;
                }
            }
        }
    }

    /// Adds `coef u u^T` for a sparse u (entries `coefs` at `dofs`), entry by entry as
    /// [`BandedMatrix::add_outer`] does (B once: its transpose is implied).
    pub fn add_outer(&mut self, dofs: &[usize], coefs: &[f64], coef: f64) {
        let n = self.band.dim();
        let m = self.extra;
        super::for_each_outer(dofs, coefs, dofs, coefs, coef, |i, j, value| match (i < n, j < n) {
            (true, true) => self.band.add(i, j, value),
            (true, false) => self.border.push((i, j - n, value)),
            (false, true) => {}
            (false, false) => self.tail[(i - n) * m + (j - n)] += value,
        });
    }
}

/// The factorisation: A's LU, the columns A^-1 B, and S's LU; refactored in place.
#[derive(Clone, Debug)]
pub struct BorderedLu {
    band: BandedLu,
    /// (column of D, A^-1 B_col (n)), for every column of B with entries.
    columns: Vec<(usize, Vec<f64>)>,
    /// The slot in `columns` of each column of D, if B has entries there, (m).
    slot: Vec<Option<usize>>,
    /// B's columns as (row, value) lists, in the order of `columns`.
    border: Vec<Vec<(usize, f64)>>,
    /// S, dense (a full band), and its LU.
    schur_matrix: BandedMatrix,
    schur: Option<BandedLu>,
    extra: usize,
}

impl BorderedLu {
    /// Factors `m`; later matrices with B's entries in the same columns refactor in place.
    pub fn factor(m: &BorderedMatrix) -> Result<Self, FactorError> {
        let n = m.band.dim();
        let mut slot = vec![None; m.extra];
        let mut columns = Vec::new();
        let mut border: Vec<Vec<(usize, f64)>> = Vec::new();
        for &(_, col, _) in &m.border {
            if slot[col].is_none() {
                slot[col] = Some(columns.len());
                columns.push((col, vec![0.0; n]));
                border.push(Vec::new());
            }
        }
        for (list, (col, _)) in border.iter_mut().zip(&columns) {
            // Room for twice its entries: a refactor may add a term per entry (a slack dropper).
            list.reserve(2 * m.border.iter().filter(|e| e.1 == *col).count());
        }
        let k = m.extra.max(1);
        let mut lu = BorderedLu {
            band: BandedLu::factor(&m.band)?,
            columns,
            slot,
            border,
            schur_matrix: BandedMatrix::zeros(k, k - 1, k - 1),
            schur: None,
            extra: m.extra,
        };
        if m.extra > 0 {
            lu.schur = Some(BandedLu::with_shape_of(&lu.schur_matrix));
        }
        lu.refactor(m)?;
        Ok(lu)
    }

    /// Refactors for `m`, whose B has entries only in the columns the first one had. Allocates
    /// nothing while each column's entries stay within twice the first matrix's.
    pub fn refactor(&mut self, m: &BorderedMatrix) -> Result<(), FactorError> {
        self.band.refactor(&m.band)?;
        let Some(schur) = &mut self.schur else { return Ok(()) };
        for list in &mut self.border {
            list.clear();
        }
        for &(row, col, value) in &m.border {
            let k = self.slot[col].expect("the border's columns are the first factorisation's");
            self.border[k].push((row, value));
        }
        for ((_, x), entries) in self.columns.iter_mut().zip(&self.border) {
            x.fill(0.0);
            for &(row, value) in entries {
                x[row] += value;
            }
            self.band.solve_in_place(x);
        }
        // S = D - B^T A^-1 B, dense.
        let k = m.extra;
        for i in 0..k {
            for j in 0..k {
                self.schur_matrix.set(i, j, m.tail[i * k + j]);
            }
        }
        for (a, (ci, _)) in self.columns.iter().enumerate() {
            for (cj, solved) in &self.columns {
                let product: f64 = self.border[a].iter().map(|&(row, value)| value * solved[row]).sum();
                self.schur_matrix.add(*ci, *cj, -product);
            }
        }
        schur.refactor(&self.schur_matrix)
    }

    /// Solves in place for `x` of the full size (the band's unknowns, then the extra ones).
    pub fn solve_in_place(&self, x: &mut [f64]) {
        let n = x.len() - self.extra;
        let (head, tail) = x.split_at_mut(n);
        self.band.solve_in_place(head);
        let Some(schur) = &self.schur else { return };
        for (entries, (col, _)) in self.border.iter().zip(&self.columns) {
            tail[*col] -= entries.iter().map(|&(row, value)| value * head[row]).sum::<f64>();
        }
        schur.solve_in_place(tail);
        for (col, solved) in &self.columns {
            let z = tail[*col];
            for (h, s) in head.iter_mut().zip(solved) {
                *h -= s * z;
            }
        }
    }
}

impl super::LocalSolve for BorderedLu {
    /// A point load's solution: the whole system's (the border reaches along the line).
    fn solve_sparse_local(
        &mut self,
        dofs: &[usize],
        coefs: &[f64],
        x: &mut [f64],
        previous: (usize, usize),
    ) -> (usize, usize) {
        if super::place_point_load(dofs, coefs, x, previous).is_none() {
            return (0, 0);
        }
        self.solve_in_place(x);
        (0, x.len())
    }
}
