//! A constant factorisation of the two uncoupled wires' effective matrix, and its solves.
//!
//! Without its supports (masts, droppers, steady arms, clamp masses) the moving frame's effective
//! matrix couples each wire to itself only: two 2 x 2-block tridiagonal matrices (w, phi per
//! node), interleaved in the catenary numbering. Their block LU, computed once,
//! ```text
//! D_0 = A_0,  D_{i+1} = A_{i+1} - C_i F_i,  F_i = D_i^-1 B_i,  L_{i+1} = C_i D_i^-1
//! y_i = b_i - L_i y_{i-1},  w_i = D_i^-1 y_i,  x_i = w_i - F_i x_{i+1}
//! ```
//! solves with one 2 x 2 product per wire, node and sweep: the two wires' recurrences are
//! independent and run side by side (twice the instruction-level parallelism of one chain). The
//! travelling supports are added as a low-rank correction ([`crate::moving::low_rank`]).
//!
//! Point loads have local solutions: beyond the load, `y` shrinks by `L` and `x` by `F` at each
//! node. [`WireLu::halo`] is the number of nodes, behind and ahead of the load, after which
//! those products have shrunk every vector below `LOCAL_TOLERANCE`, and [`WireLu::solve_local`]
//! sweeps only that far. The norms are those of the diagonally scaled matrix `S^-1 A S^-1`,
//! `S = diag(|A_jj|^1/2)`: w and phi rows differ in scale by about the element length squared,
//! and an unscaled norm would see growth where there is none.

use super::block::{BlockTridiagonal, BLOCK, DIAGONAL, LOWER, UPPER};
use super::lu::{FactorError, LOCAL_TOLERANCE};
use crate::mesh::SparseVector;

/// A 2 x 2 block, row-major `[a00, a01, a10, a11]`.
type Pair = [f64; 4];
/// A wire's (w, phi) at a node.
type Dofs = [f64; 2];

/// Relative determinant threshold of a 2 x 2 pivot block, as for the 4 x 4 blocks.
const DETERMINANT_TOLERANCE: f64 = 1e-13;

#[inline(always)]
fn apply(a: &Pair, x: &Dofs) -> Dofs {
    [a[0] * x[0] + a[1] * x[1], a[2] * x[0] + a[3] * x[1]]
}

#[inline(always)]
fn mul(a: &Pair, b: &Pair) -> Pair {
    [a[0] * b[0] + a[1] * b[2], a[0] * b[1] + a[1] * b[3], a[2] * b[0] + a[3] * b[2], a[2] * b[1] + a[3] * b[3]]
}

/// Infinity norm (largest row sum).
fn norm(a: &Pair) -> f64 {
    (a[0].abs() + a[1].abs()).max(a[2].abs() + a[3].abs())
}

/// One node's factors of one wire.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct NodeFactors {
    /// L_i = C_{i-1} D_{i-1}^-1 (zero at node 0).
    lower: Pair,
    /// D_i^-1.
    inverse: Pair,
    /// F_i = D_i^-1 B_i (zero at the last node).
    upper: Pair,
}

/// The factorisation: per node, both wires' `NodeFactors`.
#[derive(Clone, Debug)]
pub struct WireLu {
    nodes: Vec<[NodeFactors; 2]>,
    /// The same factors as register images for the AVX2 sweeps ([`super::wire_simd`]), each
    /// distinct node once, and each node's.
    #[cfg(target_arch = "x86_64")]
    packed: Vec<super::wire_simd::PackedNode>,
    #[cfg(target_arch = "x86_64")]
    node_packed: Vec<u32>,
    /// Reach of a local solution (nodes): behind the load (backward sweep), ahead (forward); the
    /// largest over the nodes, and each node's (a coarser stretch of mesh decays in fewer nodes).
    halo: Halo,
    behind_at: Vec<u32>,
    ahead_at: Vec<u32>,
}

/// Reach of a point load's solution beyond the nodes it loads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Halo {
    /// Nodes before the first loaded node (lower indices), the backward sweep's decay.
    pub behind: usize,
    /// Nodes after the last loaded node, the forward sweep's decay.
    pub ahead: usize,
}

impl WireLu {
    /// Factors `a`, or `Ok(None)` when it couples the wires (an entry between DOF pairs (0, 1)
    /// and (2, 3) of any node block).
    pub fn factor(a: &BlockTridiagonal) -> Result<Option<Self>, FactorError> {
        let n = a.nodes();
        for i in 0..n {
            for k in 0..3 {
                let b = &a.node(i)[k];
                for r in 0..BLOCK {
                    for c in 0..BLOCK {
                        if r / 2 != c / 2 && b[r][c] != 0.0 {
                            return Ok(None);
                        }
                    }
                }
            }
        }
        let pair = |i: usize, slot: usize, wire: usize| -> Pair {
            let b = &a.node(i)[slot];
            let o = 2 * wire;
            if slot == LOWER {
                // Stored transposed.
                [b[o][o], b[o + 1][o], b[o][o + 1], b[o + 1][o + 1]]
            } else {
                [b[o][o], b[o][o + 1], b[o + 1][o], b[o + 1][o + 1]]
            }
        };
        let mut nodes = vec![[NodeFactors::default(); 2]; n];
        for wire in 0..2 {
            let mut d = pair(0, DIAGONAL, wire);
            for i in 0..n {
                let det = d[0] * d[3] - d[1] * d[2];
                let scale = (d[0] * d[3]).abs();
                if !det.is_finite() || det == 0.0 || det.abs() <= DETERMINANT_TOLERANCE * scale {
                    return Err(FactorError::SingularBlock { node: i, determinant: det });
                }
                let inverse = [d[3] / det, -d[1] / det, -d[2] / det, d[0] / det];
                let f = &mut nodes[i][wire];
                f.inverse = inverse;
                if i + 1 < n {
                    f.upper = mul(&inverse, &pair(i, UPPER, wire));
                    let c = pair(i, LOWER, wire);
                    nodes[i + 1][wire].lower = mul(&c, &inverse);
                    let cf = mul(&c, &nodes[i][wire].upper);
                    let a_next = pair(i + 1, DIAGONAL, wire);
                    d = [a_next[0] - cf[0], a_next[1] - cf[1], a_next[2] - cf[2], a_next[3] - cf[3]];
                }
            }
        }
        let scale: Vec<[Dofs; 2]> = (0..n)
            .map(|i| {
                let d = &a.node(i)[DIAGONAL];
                let s = |j: usize| if d[j][j] != 0.0 { d[j][j].abs().sqrt() } else { 1.0 };
                [[s(0), s(1)], [s(2), s(3)]]
            })
            .collect();
        let (behind_at, ahead_at) = Self::decay_length(&nodes, &scale);
        let largest = |v: &[u32]| v.iter().copied().max().unwrap_or(0) as usize;
        let halo = Halo { behind: largest(&behind_at), ahead: largest(&ahead_at) };
        #[cfg(target_arch = "x86_64")]
        let (packed, node_packed) = {
            let mut packed = Vec::new();
            let mut seen = std::collections::HashMap::new();
            let node_packed = nodes
                .iter()
                .map(|[a, b]| {
                    let p = super::wire_simd::PackedNode {
                        lower: super::wire_simd::pack([a.lower, b.lower]),
                        inverse: super::wire_simd::pack([a.inverse, b.inverse]),
                        upper: super::wire_simd::pack([a.upper, b.upper]),
                    };
                    // Bitwise equality: nodes share factors only when they are the same numbers.
                    let key: Vec<u64> =
                        [p.lower, p.inverse, p.upper].iter().flatten().flatten().map(|v| v.to_bits()).collect();
                    *seen.entry(key).or_insert_with(|| {
                        packed.push(p);
                        (packed.len() - 1) as u32
                    })
                })
                .collect();
            (packed, node_packed)
        };
        Ok(Some(WireLu {
            nodes,
            #[cfg(target_arch = "x86_64")]
            packed,
            #[cfg(target_arch = "x86_64")]
            node_packed,
            halo,
            behind_at,
            ahead_at,
        }))
    }

    /// Nodes beyond a load after which both sweeps have shrunk any vector below
    /// `LOCAL_TOLERANCE`: the norm of the product `L_{k+h} ... L_{k+1}` (forward) or
    /// `F_{k-h} ... F_{k-1}` (backward) of the scaled factors, for every starting node k, the
    /// larger over the wires (the norm of the product, not the product of norms, which for the
    /// paper case overstates the reach fourfold): (behind, ahead) per node. A sweep that does not
    /// decay runs to the domain's end.
    fn decay_length(nodes: &[[NodeFactors; 2]], scale: &[[Dofs; 2]]) -> (Vec<u32>, Vec<u32>) {
        // S_i^-1 L_i S_{i-1} and S_i F_i S_{i+1}^-1.
        let scaled_lower = |i: usize, wire: usize| {
            let (l, r, c) = (&nodes[i][wire].lower, &scale[i][wire], &scale[i - 1][wire]);
            [l[0] * c[0] / r[0], l[1] * c[1] / r[0], l[2] * c[0] / r[1], l[3] * c[1] / r[1]]
        };
        let scaled_upper = |i: usize, wire: usize| {
            let (f, r, c) = (&nodes[i][wire].upper, &scale[i][wire], &scale[i + 1][wire]);
            [f[0] * r[0] / c[0], f[1] * r[0] / c[1], f[2] * r[1] / c[0], f[3] * r[1] / c[1]]
        };
        let n = nodes.len();
        let identity = [1.0, 0.0, 0.0, 1.0];
        let (mut behind, mut ahead) = (vec![0_u32; n], vec![0_u32; n]);
        for wire in 0..2 {
            for start in 0..n {
                let mut product = identity;
                let mut h = 0;
                while start + h + 1 < n && norm(&product) > LOCAL_TOLERANCE {
                    product = mul(&scaled_lower(start + h + 1, wire), &product);
                    h += 1;
                }
                ahead[start] = ahead[start].max(h as u32);
                let mut product = identity;
                let mut h = 0;
                while start > h && norm(&product) > LOCAL_TOLERANCE {
                    product = mul(&scaled_upper(start - h - 1, wire), &product);
                    h += 1;
                }
                behind[start] = behind[start].max(h as u32);
            }
        }
        (behind, ahead)
    }

    /// Number of distinct node factors (bitwise): the fixed point of the recurrence is reached a
    /// few dozen nodes into a uniform stretch.
    pub fn distinct_nodes(&self) -> usize {
        let mut seen = std::collections::HashSet::new();
        for [a, b] in &self.nodes {
            let key: Vec<u64> = [a.lower, a.inverse, a.upper, b.lower, b.inverse, b.upper]
                .iter()
                .flatten()
                .map(|v| v.to_bits())
                .collect();
            seen.insert(key);
        }
        seen.len()
    }

    #[cfg(target_arch = "x86_64")]
    fn packed_from(&self, offset: usize) -> super::wire_simd::Factors<'_> {
        super::wire_simd::Factors { patterns: &self.packed, node_pattern: &self.node_packed }.starting_at(offset)
    }

    /// Number of node blocks.
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Nodes a local solution reaches beyond its load ([`WireLu::solve_local`]).
    pub fn halo(&self) -> Halo {
        self.halo
    }

    /// Solves `A x = b` in place (x holds b on entry).
    pub fn solve_in_place(&self, x: &mut [f64]) {
        assert_eq!(x.len(), BLOCK * self.nodes.len());
        self.sweep(0, x, 0, self.nodes.len(), 0);
    }

    /// Solves `A x = b` for a `b` that is zero outside nodes `first..=last`, sweeping only the
    /// nodes its solution reaches: x must hold b on entry and be zero elsewhere; on return x
    /// holds the solution inside the returned node range and zero outside (the values dropped
    /// are below `LOCAL_TOLERANCE` of those at the load). O(halo), not O(n).
    pub fn solve_local(&self, x: &mut [f64], first: usize, last: usize) -> (usize, usize) {
        let (start, end) = self.reach(first, last);
        self.sweep(start, &mut x[BLOCK * start..BLOCK * end], first - start, end - start, 0);
        (start, end)
    }

    /// The node range [start, end) of a local solution for a load on nodes `first..=last`.
    pub fn reach(&self, first: usize, last: usize) -> (usize, usize) {
        let (behind, ahead) = (self.behind_at[first] as usize, self.ahead_at[last] as usize);
        (first.saturating_sub(behind), (last + ahead + 1).min(self.nodes.len()))
    }

    /// The farthest a local solution reaches in position (m), behind and ahead, on a mesh of
    /// node positions `x`: the largest over the loaded nodes.
    pub fn reach_length(&self, x: &[f64]) -> f64 {
        let n = self.nodes.len();
        (0..n)
            .map(|k| {
                let (start, end) = self.reach(k, k);
                (x[k] - x[start]).max(x[end - 1] - x[k])
            })
            .fold(0.0, f64::max)
    }

    /// [`WireLu::solve_local`] for the load `b` into a compact buffer: on return `out` holds the
    /// solution on the returned node range [start, end), node `start + k` at `out[4 k..4 k + 4]`
    /// (out needs `4 (end - start)` values; nothing else is touched).
    pub fn solve_local_into(&self, b: &SparseVector, out: &mut [f64]) -> (usize, usize) {
        let (start, end, first) = self.place(b, out);
        self.sweep(start, &mut out[..BLOCK * (end - start)], first - start, end - start, 0);
        (start, end)
    }

    /// Two [`WireLu::solve_local_into`] at once: where both loads have the same shape (every
    /// support away from the domain ends), their sweeps run interleaved.
    pub fn solve_local_pair_into(
        &self,
        a: &SparseVector,
        out_a: &mut [f64],
        b: &SparseVector,
        out_b: &mut [f64],
    ) -> ((usize, usize), (usize, usize)) {
        let (sa, ea, fa) = self.place(a, out_a);
        let (sb, eb, fb) = self.place(b, out_b);
        #[cfg(target_arch = "x86_64")]
        if fa - sa == fb - sb && ea - sa == eb - sb && super::simd::avx2_fma() {
            // SAFETY: the CPU supports the features the kernel is compiled for; ranges checked
            // inside.
            unsafe {
                super::wire_simd::sweep_pair(self.packed_from(sa), out_a, self.packed_from(sb), out_b, fa - sa, ea - sa)
            };
            return ((sa, ea), (sb, eb));
        }
        self.sweep(sa, &mut out_a[..BLOCK * (ea - sa)], fa - sa, ea - sa, 0);
        self.sweep(sb, &mut out_b[..BLOCK * (eb - sb)], fb - sb, eb - sb, 0);
        ((sa, ea), (sb, eb))
    }

    /// Zeroes `out` over the reach of load `b` and puts b there: (start, end, first loaded node).
    fn place(&self, b: &SparseVector, out: &mut [f64]) -> (usize, usize, usize) {
        let (first, last) = b.node_range();
        let (start, end) = self.reach(first, last);
        out[..BLOCK * (end - start)].fill(0.0);
        for (&d, &c) in b.dofs().iter().zip(b.coefs()) {
            out[d - BLOCK * start] += c;
        }
        (start, end, first)
    }

    /// Over the nodes from `offset` on, with `x` holding those nodes: forward over `from..to`
    /// (zero before `from`), backward from `to - 1` down to `down_to` (zero from `to` on).
    #[inline]
    fn sweep(&self, offset: usize, x: &mut [f64], from: usize, to: usize, down_to: usize) {
        #[cfg(target_arch = "x86_64")]
        if from < to && super::simd::avx2_fma() {
            // SAFETY: the CPU supports the features the kernel is compiled for; ranges checked
            // inside.
            return unsafe { super::wire_simd::sweep(self.packed_from(offset), x, from, to, down_to) };
        }
        sweep(&self.nodes[offset..], x, from, to, down_to);
    }
}

#[inline(always)]
fn sub_apply(y: &Dofs, a: &Pair, x: &Dofs) -> Dofs {
    [y[0] - (a[0] * x[0] + a[1] * x[1]), y[1] - (a[2] * x[0] + a[3] * x[1])]
}

/// The two sweeps of the module comment over a node range, both wires side by side (portable:
/// the reference for [`super::wire_simd`] and the path for CPUs without AVX2).
#[inline(always)]
fn sweep(f: &[[NodeFactors; 2]], x: &mut [f64], from: usize, to: usize, down_to: usize) {
    if from >= to {
        return;
    }
    let f = &f[..to];
    let x = &mut x[..BLOCK * to];
    let load = |x: &[f64], i: usize| -> [Dofs; 2] {
        let b: &[f64; 4] = x[BLOCK * i..BLOCK * i + BLOCK].try_into().expect("node in range");
        [[b[0], b[1]], [b[2], b[3]]]
    };
    let put = |x: &mut [f64], i: usize, v: &[Dofs; 2]| {
        x[BLOCK * i..BLOCK * i + BLOCK].copy_from_slice(&[v[0][0], v[0][1], v[1][0], v[1][1]]);
    };
    let mut y = load(x, from);
    put(x, from, &[apply(&f[from][0].inverse, &y[0]), apply(&f[from][1].inverse, &y[1])]);
    for i in from + 1..to {
        let r = load(x, i);
        let node = &f[i];
        y = [sub_apply(&r[0], &node[0].lower, &y[0]), sub_apply(&r[1], &node[1].lower, &y[1])];
        put(x, i, &[apply(&node[0].inverse, &y[0]), apply(&node[1].inverse, &y[1])]);
    }
    let mut next = load(x, to - 1);
    for i in (down_to..to - 1).rev() {
        let w = load(x, i);
        let node = &f[i];
        next = [sub_apply(&w[0], &node[0].upper, &next[0]), sub_apply(&w[1], &node[1].upper, &next[1])];
        put(x, i, &next);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::{BandedLu, BandedMatrix};

    /// Two uncoupled wires: a mass-dominated operator with a skew (convective) part per wire.
    fn wires(nodes: usize) -> BandedMatrix {
        let n = 4 * nodes;
        let mut a = BandedMatrix::zeros(n, 7, 7);
        for node in 0..nodes {
            for wire in 0..2 {
                let i = 4 * node + 2 * wire;
                a.set(i, i, 10.0 + wire as f64);
                a.set(i + 1, i + 1, 0.01 * (3.0 + wire as f64));
                a.set(i, i + 1, 0.05);
                a.set(i + 1, i, 0.04);
                if node + 1 < nodes {
                    a.set(i, i + 4, -1.5 - 0.2 * wire as f64);
                    a.set(i + 4, i, -1.1);
                    a.set(i + 1, i + 5, 0.002);
                    a.set(i + 5, i + 1, 0.003);
                    a.set(i, i + 5, 0.07);
                    a.set(i + 5, i, -0.06);
                }
            }
        }
        a
    }

    #[test]
    fn full_solve_matches_band_elimination() {
        let band = wires(50);
        let lu = WireLu::factor(&BlockTridiagonal::from_banded(&band).unwrap()).unwrap().expect("uncoupled");
        let b: Vec<f64> = (0..band.dim()).map(|i| (0.3 * i as f64).sin()).collect();
        let mut expected = b.clone();
        BandedLu::factor(&band).unwrap().solve_in_place(&mut expected);
        let mut x = b.clone();
        lu.solve_in_place(&mut x);
        // The portable sweeps too (the dispatched ones are AVX2 where the CPU has it).
        let mut portable = b.clone();
        sweep(&lu.nodes, &mut portable, 0, lu.nodes.len(), 0);
        let peak = expected.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        for ((a, p), e) in x.iter().zip(&portable).zip(&expected) {
            // Elimination without pivoting in another order: round-off of a condition ~10 matrix.
            assert!((a - e).abs() <= 1e-14 * peak);
            assert!((p - e).abs() <= 1e-14 * peak);
        }
    }

    #[test]
    fn local_solve_matches_the_full_solve_within_its_tolerance() {
        let band = wires(200);
        let lu = WireLu::factor(&BlockTridiagonal::from_banded(&band).unwrap()).unwrap().unwrap();
        let h = lu.halo();
        assert!(h.behind > 3 && h.behind < 60 && h.ahead > 3 && h.ahead < 60, "halo {h:?}");
        let mut b = vec![0.0; band.dim()];
        b[4 * 100] = 1.0;
        b[4 * 101 + 3] = -0.4;
        let mut full = b.clone();
        lu.solve_in_place(&mut full);
        let mut x = b.clone();
        let (start, end) = lu.solve_local(&mut x, 100, 101);
        let peak = full.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        for i in 0..band.dim() {
            assert!((x[i] - full[i]).abs() <= 1e-16 * peak, "row {i}: {} vs {}", x[i], full[i]);
            if i < 4 * start || i >= 4 * end {
                assert_eq!(x[i], 0.0);
            }
        }
    }

    #[test]
    fn paired_local_solves_equal_single_ones() {
        let band = wires(120);
        let lu = WireLu::factor(&BlockTridiagonal::from_banded(&band).unwrap()).unwrap().unwrap();
        let load = |node: usize, c: f64| {
            let mut g = SparseVector::EMPTY;
            g.push4([4 * node, 4 * node + 1, 4 * node + 6, 4 * node + 7], [1.0, 0.2 * c, -0.7, c], 1.0);
            g
        };
        // Interior (same shape: interleaved) and at the domain's end (different shapes).
        for (na, nb) in [(40, 70), (60, 118), (0, 50)] {
            let (a, b) = (load(na, 0.3), load(nb, -0.9));
            let (mut pa, mut pb) = (vec![9.0; 4 * 120], vec![9.0; 4 * 120]);
            let (ra, rb) = lu.solve_local_pair_into(&a, &mut pa, &b, &mut pb);
            for (g, out, r) in [(&a, &pa, ra), (&b, &pb, rb)] {
                let mut single = vec![0.0; 4 * 120];
                assert_eq!(lu.solve_local_into(g, &mut single), r);
                assert_eq!(&out[..4 * (r.1 - r.0)], &single[..4 * (r.1 - r.0)], "loads at {na}, {nb}");
            }
        }
    }

    #[test]
    fn declines_coupled_wires() {
        let mut band = wires(5);
        band.set(4, 6, 0.1);
        assert!(WireLu::factor(&BlockTridiagonal::from_banded(&band).unwrap()).unwrap().is_none());
    }
}
