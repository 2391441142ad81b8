//! Products with the beam matrices of the two-wire catenary, stored without their structural zeros.
//!
//! In the interleaved numbering (mesh.rs) a beam element couples only DOFs of one wire, so a row
//! of M, C or the beam stiffness has at most six non-zeros, the same wire's (w, phi) at nodes
//! k-1, k, k+1, out of the band's fifteen entries. Storing those six cuts the memory the three
//! products of every step stream through by 2.5x (the step is bound by memory traffic:
//! docs/benchmarks/step-time.md). Built only from matrices whose cross-wire entries are exactly
//! zero; otherwise [`WireBand::from_banded`] declines and the full band product is used.

use super::banded::BandedMatrix;
use super::Start;
use crate::mesh::DOFS_PER_NODE;

/// Row i's six same-wire entries, for columns `first(i) + [0, 1, 4, 5, 8, 9]`.
const OFFSETS: [usize; 6] = [0, 1, 4, 5, 8, 9];

/// A catenary beam matrix (n x n, kl = ku = 7) as six entries per row, node by node: a node's
/// 24 entries (entry j of its four rows r at `4 j + r`, so that the four rows' j-th entries form
/// one 4-wide vector for the AVX2 product, `wire_band_simd.rs`), each distinct set of 24
/// stored once. On a uniform mesh every interior node of M and K has the same entries, and of C
/// every node outside the sponge layers: what the products stream per step drops from 144 bytes
/// per DOF to the vectors alone (the large cases are bound by memory traffic).
#[derive(Clone, Debug, PartialEq)]
pub struct WireBand {
    n: usize,
    /// The distinct node blocks, 24 entries each, for the columns of [`OFFSETS`] from `first(i)`.
    patterns: Vec<f64>,
    /// Each node's block in `patterns`, (n / 4).
    node_pattern: Vec<u32>,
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
        let nodes = n / DOFS_PER_NODE;
        let mut patterns = Vec::new();
        let mut node_pattern = Vec::with_capacity(nodes);
        let mut seen = std::collections::HashMap::new();
        for node in 0..nodes {
            let mut block = [0.0; 24];
            for r in 0..DOFS_PER_NODE {
                let i = DOFS_PER_NODE * node + r;
                let f = first(i, n);
                let mut captured = 0.0_f64;
                for (slot, &o) in OFFSETS.iter().enumerate() {
                    let v = a.get(i, f + o);
                    block[4 * slot + r] = v;
                    captured += v.abs();
                }
                let total: f64 = (i.saturating_sub(7)..(i + 8).min(n)).map(|j| a.get(i, j).abs()).sum();
                if total != captured {
                    return None;
                }
            }
            // Bitwise equality: blocks are shared only when they are the same numbers.
            let key = block.map(f64::to_bits);
            let index = *seen.entry(key).or_insert_with(|| {
                patterns.extend_from_slice(&block);
                (patterns.len() / 24 - 1) as u32
            });
            node_pattern.push(index);
        }
        Some(WireBand { n, patterns, node_pattern })
    }

    /// Number of distinct node blocks stored.
    pub fn distinct_nodes(&self) -> usize {
        self.patterns.len() / 24
    }

    /// Node `node`'s 24 entries.
    #[inline(always)]
    fn node_values(&self, node: usize) -> &[f64; 24] {
        let p = 24 * self.node_pattern[node] as usize;
        self.patterns[p..p + 24].try_into().expect("a node block")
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
                    self.blocks(),
                    start,
                    scale,
                    x,
                    second.map(|(b, y)| (b.blocks(), y)),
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
            let v = self.node_values(node);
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
        let block = self.node_values(i / DOFS_PER_NODE);
        let v = |slot: usize| block[4 * slot + i % DOFS_PER_NODE];
        let s =
            (v(0) * x[b] + v(1) * x[b + 1]) + (v(2) * x[b + 4] + v(3) * x[b + 5]) + (v(4) * x[b + 8] + v(5) * x[b + 9]);
        f[i] -= scale * s;
    }

    /// The node blocks as the kernels take them.
    fn blocks(&self) -> super::wire_band_simd::Blocks<'_> {
        super::wire_band_simd::Blocks { patterns: &self.patterns, node_pattern: &self.node_pattern }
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
