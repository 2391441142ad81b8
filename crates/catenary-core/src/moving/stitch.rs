//! Stitch wires in the moving frame (docs/theory.md section 2, stitch wires). Each travels with its
//! support but stays material: its nodes are Lagrangian DOFs after the wires', in one of a few
//! slots reused as stitch wires enter and leave the domain (a slot is cleared when a new stitch
//! wire takes it, at the leading end, where the line is still at rest). Its string and its lumped
//! masses are constant: per slot `cm M_s + ck K_s` is factored once. Its couplings travel: the two
//! ties to the messenger at its clamps (springs `T / l (z - w_m(zeta))^2 / 2`) and the droppers
//! hanging from it, both rank-one terms of the low-rank step ([`super::low_rank`]).

use crate::layout::LineLayout;
use crate::linalg::{BandedLu, BandedMatrix};
use crate::mesh::{Mesh, Wire};
use crate::scenario::Catenary;
use crate::stitch::StitchWires;
use crate::supports::{PatternEntry, SupportKind};

/// The stitch wire of a periodic line's support, and the slots its copies travel in.
#[derive(Clone, Debug)]
pub struct MovingStitch {
    /// The wires' DOFs (the slots' nodes follow them).
    pub wire_dofs: usize,
    /// Slots, and nodes per slot.
    pub slots: usize,
    pub nodes: usize,
    /// Lumped mass of each node (kg): the wire's, the hanging droppers' upper clamps and shares.
    pub mass: Vec<f64>,
    /// String elements between nodes: (node, node, T / l (N/m)).
    pub elements: Vec<(usize, usize, f64)>,
    /// The two ties: (offset in the span (m), stitch wire relative to the span's, node, T / l).
    pub ties: Vec<(f64, i64, usize, f64)>,
    /// Per dropper of the span: the stitch wire (relative to the span's) and node it hangs from.
    pub hang: Vec<Option<(i64, usize)>>,
}

impl MovingStitch {
    /// The stitch wire of `catenary`'s periodic span from its five-span `section` (the one at its
    /// central support), `slots` copies; `None` without one.
    pub fn build(catenary: &Catenary, section: &Catenary, mesh: &Mesh, wire_dofs: usize, slots: usize) -> Option<Self> {
        let w = catenary.stitch_wire.as_ref()?;
        let layout = LineLayout::of(section);
        let all = StitchWires::build(Some(w), &layout, mesh, 0.0);
        let (l, half) = (catenary.span_length, 0.5 * w.length);
        let centre = layout.supports[2].position;
        let mine: Vec<usize> = (0..all.node_count()).filter(|&k| (all.nodes[k] - centre).abs() < half).collect();
        let first = mine[0];
        let local = |k: usize| k - first;
        let mass: Vec<f64> = mine.iter().map(|&k| all.mass[k]).collect();
        let elements =
            all.elements.iter().filter(|e| mine.contains(&e.0)).map(|&(i, j, t)| (local(i), local(j), t)).collect();
        let ties = all
            .ties
            .iter()
            .filter(|t| mine.contains(&t.0))
            .map(|(node, _, t)| {
                // The tie at -half lies in the previous span (its stitch wire is the next one's).
                let x = all.nodes[*node] - centre;
                if x < 0.0 {
                    (l - half, 1, local(*node), *t)
                } else {
                    (half, 0, local(*node), *t)
                }
            })
            .collect();
        let per_span = catenary.droppers.positions.len();
        let mut hang = vec![None; per_span];
        for (i, &p) in catenary.droppers.positions.iter().enumerate() {
            let (rel, r) = if p < half {
                (0, p)
            } else if p > l - half {
                (1, p - l)
            } else {
                continue;
            };
            hang[i] = mine.iter().position(|&k| (all.nodes[k] - centre - r).abs() < 1e-6).map(|k| (rel, k));
        }
        // The upper clamps of the droppers hanging from it (and their shares of the droppers'
        // mass) ride on its nodes, not on the messenger: moved there by `adapt_pattern`.
        Some(MovingStitch { wire_dofs, slots, nodes: mine.len(), mass, elements, ties, hang })
    }

    /// DOFs the slots add.
    pub fn dof_count(&self) -> usize {
        self.slots * self.nodes
    }

    /// The DOF of `node` of stitch wire `id` (its support's number along the line).
    #[inline]
    pub fn dof(&self, id: i64, node: usize) -> usize {
        self.wire_dofs + self.slot(id) * self.nodes + node
    }

    #[inline]
    pub fn slot(&self, id: i64) -> usize {
        id.rem_euclid(self.slots as i64) as usize
    }

    /// The pattern with the ties added (in position order) and the upper clamp masses of the
    /// droppers hanging from the stitch wire moved onto its nodes.
    pub fn adapt_pattern(&mut self, pattern: Vec<PatternEntry>) -> Vec<PatternEntry> {
        let mut out: Vec<PatternEntry> = Vec::with_capacity(pattern.len() + self.ties.len());
        let dropper_at: Vec<(f64, usize)> = pattern
            .iter()
            .filter_map(|e| match e.kind {
                SupportKind::Dropper { index } => self.hang[index].map(|(_, node)| (e.offset, node)),
                _ => None,
            })
            .collect();
        for e in pattern {
            match (e.kind, dropper_at.iter().find(|d| d.0 == e.offset)) {
                (SupportKind::Mass { mass, wire: Wire::Carrier }, Some(&(_, node))) => self.mass[node] += mass,
                _ => out.push(e),
            }
        }
        for (t, &(offset, ..)) in self.ties.iter().enumerate() {
            out.push(PatternEntry { offset, kind: SupportKind::StitchTie { tie: t } });
        }
        out.sort_by(|a, b| a.offset.total_cmp(&b.offset));
        out
    }

    /// One slot's constant effective block `cm M_s + ck K_s` (tridiagonal), factored.
    pub fn block(&self, cm: f64, ck: f64) -> Result<BandedLu, crate::linalg::FactorError> {
        BandedLu::factor(&self.block_matrix(cm, ck))
    }

    fn block_matrix(&self, cm: f64, ck: f64) -> BandedMatrix {
        let mut a = BandedMatrix::zeros(self.nodes, 1, 1);
        for (k, m) in self.mass.iter().enumerate() {
            a.add(k, k, cm * m);
        }
        for &(i, j, t) in &self.elements {
            a.add(i, i, ck * t);
            a.add(j, j, ck * t);
            a.add(i, j, -ck * t);
            a.add(j, i, -ck * t);
        }
        a
    }

    /// The block's inverse, column by column (nodes x nodes, column-major).
    pub fn block_inverse(&self, cm: f64, ck: f64) -> Result<Vec<f64>, crate::linalg::FactorError> {
        let lu = self.block(cm, ck)?;
        let n = self.nodes;
        let mut inv = vec![0.0; n * n];
        for k in 0..n {
            let column = &mut inv[k * n..(k + 1) * n];
            column[k] = 1.0;
            lu.solve_in_place(column);
        }
        Ok(inv)
    }

    /// f -= scale K_s u over every slot (the string; the ties are travelling springs).
    pub fn sub_string_force(&self, u: &[f64], scale: f64, f: &mut [f64]) {
        for s in 0..self.slots {
            let base = self.wire_dofs + s * self.nodes;
            for &(i, j, t) in &self.elements {
                let e = scale * t * (u[base + i] - u[base + j]);
                f[base + i] -= e;
                f[base + j] += e;
            }
        }
    }

    /// out[slots] = M_s a[slots].
    pub fn mass_product(&self, a: &[f64], out: &mut [f64]) {
        for s in 0..self.slots {
            let base = self.wire_dofs + s * self.nodes;
            for (k, m) in self.mass.iter().enumerate() {
                out[base + k] = m * a[base + k];
            }
        }
    }
}
