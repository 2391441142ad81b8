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

/// A catenary beam matrix (n x n, kl = ku = 7) as six entries per row, stored node by node with
/// the entry index outer: node k's entry j of its four rows r at `24 k + 4 j + r`, so that the
/// four rows' j-th entries form one 4-wide vector (the AVX2 product, [`super::wire_band_simd`]).
#[derive(Clone, Debug, PartialEq)]
pub struct WireBand {
    n: usize,
    /// Entries, (n x 6), for the columns of [`OFFSETS`] from `first(i)`.
    values: Vec<f64>,
}

/// What a product starts from: f itself, zero, or another vector.
#[derive(Clone, Copy, Debug)]
pub(super) enum Start<'a> {
    Accumulate,
    Zero,
    From(&'a [f64]),
}

/// Storage index of row i's entry `slot` (0..6).
#[inline(always)]
fn index(i: usize, slot: usize) -> usize {
    24 * (i / DOFS_PER_NODE) + 4 * slot + i % DOFS_PER_NODE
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
                values[index(i, slot)] = v;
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
        self.products(Start::Accumulate, scale, x, None, f);
    }

    /// f -= scale (A x + B y): two matrices of the same pattern in one pass over f (the
    /// internal force C v + K u).
    pub fn sub_pair_product(&self, other: &WireBand, scale: f64, x: &[f64], y: &[f64], f: &mut [f64]) {
        self.products(Start::Accumulate, scale, x, Some((other, y)), f);
    }

    /// out = base - scale (A x + B y): [`WireBand::sub_pair_product`] without first copying
    /// `base` into `out`.
    pub fn pair_product_from(&self, other: &WireBand, base: &[f64], scale: f64, x: &[f64], y: &[f64], out: &mut [f64]) {
        self.products(Start::From(base), scale, x, Some((other, y)), out);
    }

    /// The products, f = start - scale (A x [+ B y]).
    fn products(&self, start: Start, scale: f64, x: &[f64], second: Option<(&WireBand, &[f64])>, f: &mut [f64]) {
        assert!(x.len() == self.n && f.len() == self.n);
        if let Some((b, y)) = second {
            assert!(y.len() == b.n && b.n == self.n);
        }
        for i in (0..DOFS_PER_NODE).chain(self.n - DOFS_PER_NODE..self.n) {
            match start {
                Start::Accumulate => {}
                Start::Zero => f[i] = 0.0,
                Start::From(base) => f[i] = base[i],
            }
            self.sub_row(i, scale, x, f);
            if let Some((b, y)) = second {
                b.sub_row(i, scale, y, f);
            }
        }
        #[cfg(target_arch = "x86_64")]
        if super::simd::avx2_fma() {
            // SAFETY: the CPU supports the features the kernel is compiled for; lengths checked.
            unsafe {
                super::wire_band_simd::sub_interior(
                    &self.values,
                    start,
                    scale,
                    x,
                    second.map(|(b, y)| (&b.values[..], y)),
                    f,
                )
            };
            return;
        }
        let nodes = self.n / DOFS_PER_NODE;
        match start {
            Start::Accumulate => {}
            Start::Zero => f[DOFS_PER_NODE..DOFS_PER_NODE * (nodes - 1)].fill(0.0),
            Start::From(base) => f[DOFS_PER_NODE..DOFS_PER_NODE * (nodes - 1)]
                .copy_from_slice(&base[DOFS_PER_NODE..DOFS_PER_NODE * (nodes - 1)]),
        }
        self.sub_interior(scale, x, f);
        if let Some((b, y)) = second {
            b.sub_interior(scale, y, f);
        }
    }

    /// The interior nodes' rows, one node at a time: the node's two carrier rows share one
    /// gather of six x values and its two contact rows another, so each x value is loaded once
    /// per node rather than once per row.
    fn sub_interior(&self, scale: f64, x: &[f64], f: &mut [f64]) {
        let nodes = self.n / DOFS_PER_NODE;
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
                let s = (v[r] * xs[0] + v[4 + r] * xs[1])
                    + (v[8 + r] * xs[2] + v[12 + r] * xs[3])
                    + (v[16 + r] * xs[4] + v[20 + r] * xs[5]);
                out[r] -= scale * s;
            }
        }
    }

    /// f_i -= scale (A x)_i for one row, any row (the edge rows, whose window is clamped).
    #[inline]
    fn sub_row(&self, i: usize, scale: f64, x: &[f64], f: &mut [f64]) {
        let b = first(i, self.n);
        let v = |slot: usize| self.values[index(i, slot)];
        let s =
            (v(0) * x[b] + v(1) * x[b + 1]) + (v(2) * x[b + 4] + v(3) * x[b + 5]) + (v(4) * x[b + 8] + v(5) * x[b + 9]);
        f[i] -= scale * s;
    }

    /// y = A x.
    pub fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        self.products(Start::Zero, -1.0, x, None, y);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A two-wire band with distinct entries in every same-wire slot.
    fn beam_band(nodes: usize, seed: f64) -> BandedMatrix {
        let n = DOFS_PER_NODE * nodes;
        let mut a = BandedMatrix::zeros(n, 7, 7);
        for i in 0..n {
            for j in i.saturating_sub(7)..(i + 8).min(n) {
                if (i % 4) / 2 == (j % 4) / 2 && (i / 4).abs_diff(j / 4) <= 1 {
                    a.set(i, j, (seed * (1 + i * n + j) as f64).sin());
                }
            }
        }
        a
    }

    #[test]
    fn products_equal_the_band_products_on_every_path() {
        let (a, b) = (beam_band(9, 0.37), beam_band(9, 0.91));
        let (ca, cb) = (WireBand::from_banded(&a).unwrap(), WireBand::from_banded(&b).unwrap());
        let n = a.dim();
        let x: Vec<f64> = (0..n).map(|i| (0.3 * i as f64).cos()).collect();
        let y: Vec<f64> = (0..n).map(|i| (0.7 * i as f64).sin()).collect();
        let (mut ax, mut by) = (vec![0.0; n], vec![0.0; n]);
        a.mul_vec(&x, &mut ax);
        b.mul_vec(&y, &mut by);
        let expected: Vec<f64> = (0..n).map(|i| 1.0 - 0.5 * (ax[i] + by[i])).collect();
        // Dispatched (AVX2 where available) pair product, and the portable interior.
        let mut f = vec![1.0; n];
        ca.sub_pair_product(&cb, 0.5, &x, &y, &mut f);
        let mut portable = vec![1.0; n];
        for i in (0..4).chain(n - 4..n) {
            ca.sub_row(i, 0.5, &x, &mut portable);
            cb.sub_row(i, 0.5, &y, &mut portable);
        }
        ca.sub_interior(0.5, &x, &mut portable);
        cb.sub_interior(0.5, &y, &mut portable);
        for i in 0..n {
            // Sums of six products in another order: a few units of round-off.
            assert!((f[i] - expected[i]).abs() < 1e-14, "row {i}");
            assert!((portable[i] - expected[i]).abs() < 1e-14, "row {i}");
        }
    }
}
