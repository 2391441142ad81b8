//! The travelling supports as a low-rank correction of a constant factorisation (Woodbury).
//!
//! The moving frame's effective matrix is `S = S0 + sum_j s_j u_j v_j^T`: the two uncoupled
//! wires (constant, factored once: [`WireLu`]) plus one rank-one term per support in the domain:
//! a mast or steady arm `(ck k) g g^T`, a dropper `(ck k) e e^T` (e its elongation vector; s = 0
//! while slack), a clamp or arm mass `g (cm m g + cc c g' + ck k g'')^T`. With
//! `Z = S0^-1 U` and the capacitance matrix `K = I + (V^T Z) diag(s)`,
//! ```text
//! S^-1 r = z - Z diag(s) K^-1 V^T z,   z = S0^-1 r
//! ```
//! (the form without diag(s)^-1, so a slack dropper is just s = 0). Each column of Z is a point
//! load's local solution ([`WireLu::solve_local`]), so `V^T Z` is banded in position order and K
//! is factored as a band. What it buys, against refactoring the whole band every step: the step's
//! linear algebra is one constant two-wire solve, one local solve per support and a small banded
//! factorisation, and an active-set iteration of the one-sided droppers only refactors K.
//! Why this form and what it bought over refactoring the block LU every step: docs/benchmarks/step-time.md.

use crate::linalg::{BandedLu, BandedMatrix, FactorError, LocalSolve, WireLu};
use crate::mesh::DOFS_PER_NODE;

use super::travelling::{SupportTerm, Travelling};
use crate::supports::PatternEntry;

/// One support's rank-one term `s u v^T` and where its column of Z lives.
#[derive(Clone, Copy, Debug)]
struct Coupling {
    term: SupportTerm,
    /// Its entry on a stitch-wire node (a tie, a dropper hanging there): (slot, node). u and v
    /// share it (the terms are symmetric there).
    stitch: Option<(usize, usize)>,
    /// Nodes of the load u.
    first_node: usize,
    last_node: usize,
    /// Node window [start, end) of z = S0^-1 u, stored in the pool.
    start: usize,
    end: usize,
}

/// Why the low-rank form cannot take this step (the caller refactors instead): supports that
/// interact beyond the capacitance band, or more supports than its buffers hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BandExceeded;

/// The low-rank solver's workspace: every buffer sized at build.
#[derive(Clone, Debug)]
pub struct LowRank {
    base: WireLu,
    couplings: Vec<Coupling>,
    /// Columns of Z, `window` values each.
    pool: Vec<f64>,
    window: usize,
    /// V^T Z, (capacity x capacity) band.
    interaction: BandedMatrix,
    capacitance: BandedMatrix,
    capacitance_lu: BandedLu,
    /// s of the current set (slack droppers 0), and the small right-hand side, (capacity).
    scale: Vec<f64>,
    small: Vec<f64>,
    /// The stitch wires' slots, when the line has them: their part of S0.
    stitch: Option<StitchBlock>,
}

/// The stitch-wire slots' part of the constant matrix: per slot `cm M_s + ck K_s`, its LU and its
/// inverse (a coupling's Z column on its slot is a column of it).
#[derive(Clone, Debug)]
pub struct StitchBlock {
    pub wire_dofs: usize,
    /// Nodes per slot (the most of any stitch wire), and slots.
    pub nodes: usize,
    pub slots: usize,
    /// Per stitch-wire layout: its block's LU and inverse (column-major, n x n), and n.
    pub layouts: Vec<(BandedLu, Vec<f64>, usize)>,
    /// The layout of the stitch wire in each slot now (from the supports).
    pub slot_layout: Vec<usize>,
    /// The stitch wire's length (m): couplings this far apart interact through it.
    pub length: f64,
    /// The same in nodes of the domain's mesh, rounded up, plus one.
    pub reach_nodes: usize,
}

impl StitchBlock {
    /// (slot, node) of a DOF of the slots.
    #[inline]
    fn locate(&self, dof: usize) -> (usize, usize) {
        let r = dof - self.wire_dofs;
        (r / self.nodes, r % self.nodes)
    }
}

impl LowRank {
    /// The workspace for the constant matrix `base` (already factored), at most `capacity`
    /// supports in the domain, and the support `pattern` of a span repeated with `period` (m; or
    /// of the whole line, `None`) on a mesh of `element_length` (m), from which the capacitance
    /// band follows; `end_terms` more sit on each end node (far-field ends: 4).
    #[allow(clippy::too_many_arguments)] // the factors, the supports' pattern and the mesh: built once
    pub fn new(
        base: WireLu,
        capacity: usize,
        pattern: &[PatternEntry],
        hard_spots: &[(f64, f64)],
        period: Option<f64>,
        nodes: &[f64],
        stitch: Option<StitchBlock>,
        end_terms: usize,
    ) -> Self {
        let halo = base.halo();
        let window = DOFS_PER_NODE * (halo.behind + halo.ahead + 2);
        // Couplings interact when one's load lies in the other's local solution: count the
        // pattern's entries within that reach in metres (plus the two elements a load spans),
        // over as many spans as it covers.
        let coarsest = nodes.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
        let reach = base.reach_length(nodes) + 2.0 * coarsest;
        // A stitch wire's couplings interact through its nodes over its whole length.
        let reach = stitch.as_ref().map_or(reach, |s| reach.max(s.length + 2.0 * coarsest));
        let mut positions: Vec<f64> = match period {
            Some(l) => {
                let spans = (reach / l).ceil() as i64 + 2;
                (0..spans).flat_map(|j| pattern.iter().map(move |p| j as f64 * l + p.offset)).collect()
            }
            None => pattern.iter().map(|p| p.offset).collect(),
        };
        positions.sort_by(f64::total_cmp);
        let mut band = 0;
        for (a, &p) in positions.iter().enumerate() {
            let within = positions[a..].iter().take_while(|&&q| q - p <= reach).count();
            band = band.max(within);
        }
        // Hard spots are not periodic: as many more as can be within that reach of each other.
        let spots = super::hard_spots::HardSpots::most_within(hard_spots, reach);
        // A far-field end adds its four rows on the end node.
        let band = (band + spots + end_terms).min(capacity.saturating_sub(1)).max(1);
        let size = capacity.max(2);
        let interaction = BandedMatrix::zeros(size, band, band);
        LowRank {
            base,
            couplings: Vec::with_capacity(capacity),
            pool: vec![0.0; capacity * window],
            window,
            capacitance_lu: BandedLu::with_shape_of(&interaction),
            capacitance: interaction.clone(),
            interaction,
            scale: vec![0.0; size],
            small: vec![0.0; size],
            stitch,
        }
    }

    /// The constant part's factorisation.
    pub fn base(&self) -> &WireLu {
        &self.base
    }

    /// The supports' terms in position order (so that V^T Z is banded), each with its entry on a
    /// stitch-wire node taken off u and v.
    fn collect(&mut self, supports: &Travelling, coefficients: (f64, f64, f64)) {
        self.couplings.clear();
        if let Some(st) = &mut self.stitch {
            st.slot_layout.copy_from_slice(&supports.slot_layout);
        }
        let couplings = &mut self.couplings;
        let stitch = &self.stitch;
        supports.for_each_term(coefficients, |mut t| {
            // A stitch-wire node's entry comes off u and v (the Z column's slot part is a column
            // of the slot's inverse); the rest is the wires' local term.
            let mut on_stitch = None;
            if let Some(st) = stitch {
                for g in [&mut t.u, &mut t.v] {
                    if let Some(k) = (0..g.len).find(|&k| g.dofs[k] >= st.wire_dofs) {
                        on_stitch = Some((st.locate(g.dofs[k]), g.coef[k]));
                        g.dofs[k] = g.dofs[g.len - 1];
                        g.coef[k] = g.coef[g.len - 1];
                        g.len -= 1;
                    }
                }
            }
            let (first_node, last_node) = t.u.node_range();
            let stitch = on_stitch.map(|(at, _)| at);
            couplings.push(Coupling { term: t, stitch, first_node, last_node, start: 0, end: 0 });
        });
    }

    /// Takes the supports now in the domain (effective coefficients `cm, cc, ck` of M, C, K):
    /// their local solutions and mutual interactions. Allocates nothing.
    pub fn set_supports(&mut self, supports: &Travelling, coefficients: (f64, f64, f64)) -> Result<(), BandExceeded> {
        self.collect(supports, coefficients);
        let m = self.couplings.len();
        // More supports than the pool holds (not possible with the travelling capacities, but
        // then the columns would be missing): the refactorisation takes the step.
        if m > self.scale.len() || m * self.window > self.pool.len() {
            return Err(BandExceeded);
        }
        // Z_j = S0^-1 u_j, each solved in its slot of the pool, two at a time.
        let window = self.window;
        for (pair, slots) in self.couplings.chunks_mut(2).zip(self.pool.chunks_mut(2 * window)) {
            match pair {
                [a, b] => {
                    let (slot_a, slot_b) = slots.split_at_mut(window);
                    ((a.start, a.end), (b.start, b.end)) =
                        self.base.solve_local_pair_into(&a.term.u, slot_a, &b.term.u, slot_b);
                }
                [a] => (a.start, a.end) = self.base.solve_local_into(&a.term.u, slots),
                [] | [_, _, _, ..] => {} // chunks of two: not reached
            }
        }
        // (V^T Z)_jl = v_j . z_l, nonzero only when v_j's nodes lie in z_l's window (the band
        // is cleared first: last step's pairs may no longer meet).
        let band = self.interaction.lower();
        let size = self.scale.len();
        for j in 0..size {
            for l in j.saturating_sub(band)..=(j + band).min(size - 1) {
                self.interaction.set(j, l, 0.0);
            }
        }
        let stitch_reach = self.stitch.as_ref().map_or(0, |st| st.reach_nodes);
        for l in 0..m {
            let cl = self.couplings[l];
            // Couplings farther apart than the band must be out of reach of each other: neither's
            // load in the other's local solution (then so are all farther ones: the order is by
            // node).
            for far in [l.checked_sub(band + 1), Some(l + band + 1).filter(|&j| j < m)].into_iter().flatten() {
                let cf = &self.couplings[far];
                let same_stitch = cl.stitch.is_some() && cf.stitch.map(|s| s.0) == cl.stitch.map(|s| s.0);
                let meets = |a: &Coupling, b: &Coupling| a.last_node >= b.start && a.first_node < b.end;
                let near_stitch = stitch_reach > 0 && cf.first_node.abs_diff(cl.first_node) <= stitch_reach;
                if meets(cf, &cl) || meets(&cl, cf) || same_stitch || near_stitch {
                    return Err(BandExceeded);
                }
            }
            let z = &self.pool[l * self.window..];
            let (lo, hi) = (DOFS_PER_NODE * cl.start, DOFS_PER_NODE * cl.end);
            for j in l.saturating_sub(band)..(l + band + 1).min(m) {
                let cj = &self.couplings[j];
                // Through a stitch wire's slot: v_j's node entry (1) on z_l's slot column (1).
                let through = match (&self.stitch, cj.stitch, cl.stitch) {
                    (Some(st), Some((sj, kj)), Some((sl, kl))) if sj == sl => {
                        let (_, inverse, n) = &st.layouts[st.slot_layout[sl]];
                        inverse[kl * n + kj]
                    }
                    _ => 0.0,
                };
                if cj.last_node < cl.start || cj.first_node >= cl.end {
                    self.interaction.set(j, l, through);
                    continue;
                }
                let mut e = through;
                for k in 0..cj.term.v.len {
                    let d = cj.term.v.dofs[k];
                    if d >= lo && d < hi {
                        e += cj.term.v.coef[k] * z[d - lo];
                    }
                }
                self.interaction.set(j, l, e);
            }
        }
        Ok(())
    }

    /// Factors the capacitance matrix for the droppers' branches: `branch(d)` is the factor of
    /// travelling dropper d's stiffness in its state (1 taut, r compressed, 0 slack).
    pub fn factor(&mut self, branch: impl Fn(usize) -> f64) -> Result<(), FactorError> {
        let m = self.couplings.len();
        let size = self.scale.len();
        for (j, c) in self.couplings.iter().enumerate() {
            self.scale[j] = match c.term.dropper {
                Some(d) => branch(d) * c.term.coefficient,
                None => c.term.coefficient,
            };
        }
        self.scale[m..].fill(0.0);
        // K = I + (V^T Z) diag(s); rows beyond the set are identity rows.
        let band = self.interaction.lower();
        for j in 0..size {
            for l in j.saturating_sub(band)..=(j + band).min(size - 1) {
                let e = if j < m && l < m { self.interaction.get(j, l) * self.scale[l] } else { 0.0 };
                self.capacitance.set(j, l, if j == l { 1.0 + e } else { e });
            }
        }
        self.capacitance_lu.refactor(&self.capacitance)
    }

    /// Solves `S x = rhs` in place with the supports and slack set last factored.
    pub fn solve(&mut self, rhs: &mut [f64]) {
        match &self.stitch {
            None => self.base.solve_in_place(rhs),
            Some(st) => {
                let (wires, slots) = rhs.split_at_mut(st.wire_dofs);
                self.base.solve_in_place(wires);
                for (slot, &layout) in slots.chunks_mut(st.nodes).zip(&st.slot_layout) {
                    // A slot's padding beyond its stitch wire's nodes: identity rows (zero).
                    let (lu, _, n) = &st.layouts[layout];
                    lu.solve_in_place(&mut slot[..*n]);
                }
            }
        }
        self.correct(rhs);
    }

    /// x <- x - Z diag(s) K^-1 V^T x, for x = S0^-1 b; returns the node range the correction
    /// touched (empty when none).
    fn correct(&mut self, x: &mut [f64]) -> (usize, usize) {
        let m = self.couplings.len();
        for (j, c) in self.couplings.iter().enumerate() {
            // v . x, with its stitch-wire node's entry (1) where it has one.
            let node = match (&self.stitch, c.stitch) {
                (Some(st), Some((slot, k))) => x[st.wire_dofs + slot * st.nodes + k],
                _ => 0.0,
            };
            self.small[j] = c.term.v.dot(x) + node;
        }
        self.small[m..].fill(0.0);
        self.capacitance_lu.solve_in_place(&mut self.small);
        let (mut lo, mut hi) = (usize::MAX, 0);
        for (l, c) in self.couplings.iter().enumerate() {
            let a = self.scale[l] * self.small[l];
            if a == 0.0 {
                continue;
            }
            let (start, end) = (DOFS_PER_NODE * c.start, DOFS_PER_NODE * c.end);
            let z = &self.pool[l * self.window..l * self.window + (end - start)];
            for (xi, zi) in x[start..end].iter_mut().zip(z) {
                *xi -= a * zi;
            }
            lo = lo.min(c.start);
            hi = hi.max(c.end);
            if let (Some(st), Some((slot, k))) = (&self.stitch, c.stitch) {
                // The Z column's slot part: column k of the slot's inverse; reported as every
                // node to the end (the slots follow the wires).
                let base = st.wire_dofs + slot * st.nodes;
                let (_, inverse, n) = &st.layouts[st.slot_layout[slot]];
                for (xi, inv) in x[base..base + n].iter_mut().zip(&inverse[k * n..(k + 1) * n]) {
                    *xi -= a * inv;
                }
                hi = usize::MAX;
            }
        }
        if lo > hi {
            (0, 0)
        } else {
            (lo, hi)
        }
    }
}

impl LocalSolve for LowRank {
    /// `S^-1 b` for a point load b: its local solution with S0, corrected by the supports it
    /// reaches (and those they reach: the window grows to every support with a non-zero share).
    fn solve_sparse_local(
        &mut self,
        dofs: &[usize],
        coefs: &[f64],
        x: &mut [f64],
        previous: (usize, usize),
    ) -> (usize, usize) {
        let Some((first, last)) = crate::linalg::place_point_load(dofs, coefs, x, previous) else { return (0, 0) };
        let (start, end) = self.base.solve_local(x, first / DOFS_PER_NODE, last / DOFS_PER_NODE);
        let (lo, hi) = self.correct(x);
        if lo == hi {
            return (DOFS_PER_NODE * start, DOFS_PER_NODE * end);
        }
        if hi == usize::MAX {
            return (DOFS_PER_NODE * start.min(lo), x.len());
        }
        (DOFS_PER_NODE * start.min(lo), DOFS_PER_NODE * end.max(hi))
    }
}
