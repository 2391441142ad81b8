//! Products with the beam matrices of the two-wire catenary, stored without their structural zeros.
//!
//! In the interleaved numbering (mesh.rs) a beam element couples only DOFs of one wire, so a row
//! of M, C or the beam stiffness has at most six non-zeros, the same wire's (w, phi) at nodes
//! k-1, k, k+1, out of the band's fifteen entries. Storing those six cuts the memory the three
//! products of every step stream through by 2.5x (the step is bound by memory traffic:
//! docs/benchmarks/step-time.md). Built only from matrices whose cross-wire entries are exactly
//! zero; otherwise [`WireBand::from_banded`] declines and the full band product is used.

use super::banded::BandedMatrix;
use crate::mesh::DOFS_PER_NODE;

/// Row i's six same-wire entries, for columns `first(i) + [0, 1, 4, 5, 8, 9]`.
const OFFSETS: [usize; 6] = [0, 1, 4, 5, 8, 9];

/// A catenary beam matrix (n x n, kl = ku = 7) as six entries per row.
#[derive(Clone, Debug, PartialEq)]
pub struct WireBand {
    n: usize,
    /// Entries, (n x 6), for the columns of [`OFFSETS`] from `first(i)`.
    values: Vec<f64>,
}

/// First same-wire column of row i: node k-1's displacement DOF of i's wire (clamped at 0 and at
/// the last node so that the window stays inside the matrix; entries outside the mesh are zero).
#[inline(always)]
fn first(i: usize, n: usize) -> usize {
    let node = i / DOFS_PER_NODE;
    let wire = (i % DOFS_PER_NODE) & !1;
    let nodes = n / DOFS_PER_NODE;
    let left = node.saturating_sub(1).min(nodes.saturating_sub(3));
    DOFS_PER_NODE * left + wire
}

impl WireBand {
    /// The compact form of `a`, or None when `a` is not a two-wire beam matrix (another band,
    /// fewer than three nodes, or a non-zero entry outside the same-wire pattern).
    pub fn from_banded(a: &BandedMatrix) -> Option<WireBand> {
        let n = a.dim();
        if a.lower() != 7 || a.upper() != 7 || n % DOFS_PER_NODE != 0 || n < 3 * DOFS_PER_NODE {
            return None;
        }
        let mut values = vec![0.0; 6 * n];
        for i in 0..n {
            let f = first(i, n);
            let mut captured = 0.0_f64;
            for (slot, &o) in OFFSETS.iter().enumerate() {
                let v = a.get(i, f + o);
                values[6 * i + slot] = v;
                captured += v.abs();
            }
            let total: f64 = (i.saturating_sub(7)..(i + 8).min(n)).map(|j| a.get(i, j).abs()).sum();
            if total != captured {
                return None;
            }
        }
        Some(WireBand { n, values })
    }

    /// f -= scale * A x.
    pub fn sub_product(&self, scale: f64, x: &[f64], f: &mut [f64]) {
        assert!(x.len() == self.n && f.len() == self.n);
        let nodes = self.n / DOFS_PER_NODE;
        for i in (0..DOFS_PER_NODE).chain(self.n - DOFS_PER_NODE..self.n) {
            self.sub_row(i, scale, x, f);
        }
        // Interior nodes, one at a time: the node's two carrier rows share one gather of six x
        // values and its two contact rows another, so each x value is loaded once per node rather
        // than once per row, and the 24 entries stream contiguously (16 -> 6 us for C v + K u at
        // 1444 DOF: the products were load-bound on the per-row gathers).
        for node in 1..nodes - 1 {
            let b = DOFS_PER_NODE * (node - 1);
            let window: &[f64; 12] = x[b..b + 12].try_into().expect("three nodes");
            let gather =
                |w: usize| [window[w], window[w + 1], window[w + 4], window[w + 5], window[w + 8], window[w + 9]];
            let (carrier, contact) = (gather(0), gather(2));
            let v: &[f64; 24] = self.values[24 * node..24 * node + 24].try_into().expect("four rows");
            let out: &mut [f64; 4] = (&mut f[4 * node..4 * node + 4]).try_into().expect("four rows");
            for r in 0..4 {
                let xs = if r < 2 { &carrier } else { &contact };
                let row = &v[6 * r..6 * r + 6];
                let s = (row[0] * xs[0] + row[1] * xs[1])
                    + (row[2] * xs[2] + row[3] * xs[3])
                    + (row[4] * xs[4] + row[5] * xs[5]);
                out[r] -= scale * s;
            }
        }
    }

    /// f_i -= scale (A x)_i for one row, any row (the edge rows, whose window is clamped).
    #[inline]
    fn sub_row(&self, i: usize, scale: f64, x: &[f64], f: &mut [f64]) {
        let b = first(i, self.n);
        let v: &[f64; 6] = self.values[6 * i..6 * i + 6].try_into().expect("six entries");
        let s =
            (v[0] * x[b] + v[1] * x[b + 1]) + (v[2] * x[b + 4] + v[3] * x[b + 5]) + (v[4] * x[b + 8] + v[5] * x[b + 9]);
        f[i] -= scale * s;
    }

    /// y = A x.
    pub fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        y.fill(0.0);
        self.sub_product(-1.0, x, y);
    }
}
