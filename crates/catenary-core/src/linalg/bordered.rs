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

/// The factorisation: A's LU, the columns A^-1 B, and S's LU.
#[derive(Clone, Debug)]
pub struct BorderedLu {
    band: BandedLu,
    /// (column of D, A^-1 B_col (n)), for every column of B with entries.
    columns: Vec<(usize, Vec<f64>)>,
    /// B's columns as (row, value) lists, in the order of `columns`.
    border: Vec<Vec<(usize, f64)>>,
    schur: Option<BandedLu>,
    extra: usize,
}

impl BorderedLu {
    pub fn factor(m: &BorderedMatrix) -> Result<Self, FactorError> {
        let band = BandedLu::factor(&m.band)?;
        let n = m.band.dim();
        let mut by_column: Vec<Vec<(usize, f64)>> = vec![Vec::new(); m.extra];
        for &(row, col, value) in &m.border {
            by_column[col].push((row, value));
        }
        let mut columns = Vec::new();
        let mut border = Vec::new();
        for (col, entries) in by_column.into_iter().enumerate().filter(|(_, e)| !e.is_empty()) {
            let mut x = vec![0.0; n];
            for &(row, value) in &entries {
                x[row] += value;
            }
            band.solve_in_place(&mut x);
            columns.push((col, x));
            border.push(entries);
        }
        let schur = if m.extra == 0 {
            None
        } else {
            // S = D - B^T A^-1 B, dense (stored as a full band).
            let k = m.extra;
            let mut s = BandedMatrix::zeros(k, k - 1, k - 1);
            for i in 0..k {
                for j in 0..k {
                    s.set(i, j, m.tail[i * k + j]);
                }
            }
            for (a, (ci, _)) in columns.iter().enumerate() {
                for (cj, solved) in &columns {
                    let product: f64 = border[a].iter().map(|&(row, value)| value * solved[row]).sum();
                    s.add(*ci, *cj, -product);
                }
            }
            Some(BandedLu::factor(&s)?)
        };
        Ok(BorderedLu { band, columns, border, schur, extra: m.extra })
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
