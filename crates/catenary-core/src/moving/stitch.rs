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

/// One stitch wire's nodes: their lumped masses and the string between them.
#[derive(Clone, Debug, PartialEq)]
pub struct StitchLayout {
    /// Lumped mass of each node (kg): the wire's, the hanging droppers' upper clamps and shares.
    pub mass: Vec<f64>,
    /// String elements between nodes: (node, node, T / l (N/m)).
    pub elements: Vec<(usize, usize, f64)>,
}

/// The stitch wires of the line, and the slots they travel in.
#[derive(Clone, Debug)]
pub struct MovingStitch {
    /// The wires' DOFs (the slots' nodes follow them).
    pub wire_dofs: usize,
    /// Slots, and nodes per slot (the most of any stitch wire).
    pub slots: usize,
    pub nodes: usize,
    /// The periodic line's one stitch wire, or each interior support's of a line (support k's
    /// is layout k - 1).
    pub layouts: Vec<StitchLayout>,
    /// Whether stitch wires are counted per span of a periodic line (relative numbers below) or
    /// along a line (absolute: the support's number).
    pub periodic: bool,
    /// The ties: (position: in the span, or along the line (m); stitch wire; node; T / l).
    pub ties: Vec<(f64, i64, usize, f64)>,
    /// Per dropper of the span (of the line): the stitch wire and node it hangs from.
    pub hang: Vec<Option<(i64, usize)>>,
}

impl MovingStitch {
    /// The stitch wires of `catenary`: a periodic line's from its five-span `section` (the one at
    /// its central support), a line's from the line itself; `slots` slots; `None` without them.
    pub fn build(catenary: &Catenary, section: &Catenary, mesh: &Mesh, wire_dofs: usize, slots: usize) -> Option<Self> {
        let w = catenary.stitch_wire.as_ref()?;
        let layout = LineLayout::of(section);
        let all = StitchWires::build(Some(w), &layout, mesh, 0.0);
        let half = 0.5 * w.length;
        let periodic = catenary.line.is_none();
        // The supports whose stitch wires are kept: the central one, or every interior one.
        let kept: Vec<usize> = if periodic { vec![2] } else { (1..layout.supports.len() - 1).collect() };
        let mut out = MovingStitch {
            wire_dofs,
            slots,
            nodes: 0,
            layouts: Vec::new(),
            periodic,
            ties: Vec::new(),
            hang: vec![None; if periodic { catenary.droppers.positions.len() } else { layout.droppers.len() }],
        };
        for &support in &kept {
            let centre = layout.supports[support].position;
            let mine: Vec<usize> = (0..all.node_count()).filter(|&k| (all.nodes[k] - centre).abs() < half).collect();
            let first = mine[0];
            let local = |k: usize| k - first;
            let elements =
                all.elements.iter().filter(|e| mine.contains(&e.0)).map(|&(i, j, t)| (local(i), local(j), t)).collect();
            out.layouts.push(StitchLayout { mass: mine.iter().map(|&k| all.mass[k]).collect(), elements });
            out.nodes = out.nodes.max(mine.len());
            for (node, _, t) in all.ties.iter().filter(|t| mine.contains(&t.0)) {
                let before = all.nodes[*node] < centre;
                let tie = match (periodic, before) {
                    // The tie at -half lies in the previous span: its stitch wire is the next one's.
                    (true, true) => (catenary.span_length - half, 1, local(*node), *t),
                    (true, false) => (half, 0, local(*node), *t),
                    (false, true) => (centre - half, support as i64, local(*node), *t),
                    (false, false) => (centre + half, support as i64, local(*node), *t),
                };
                out.ties.push(tie);
            }
            let at = |x: f64| mine.iter().position(|&k| (all.nodes[k] - x).abs() < 1e-6);
            if periodic {
                let l = catenary.span_length;
                for (i, &p) in catenary.droppers.positions.iter().enumerate() {
                    if p < half {
                        out.hang[i] = at(centre + p).map(|k| (0, k));
                    } else if p > l - half {
                        out.hang[i] = at(centre + p - l).map(|k| (1, k));
                    }
                }
            } else {
                for (i, node) in all.dropper_node.iter().enumerate() {
                    if let Some(k) = node.filter(|k| mine.contains(k)) {
                        out.hang[i] = Some((support as i64, local(k)));
                    }
                }
            }
        }
        // The upper clamps of the droppers hanging from them (and their shares of the droppers'
        // mass) ride on their nodes, not on the messenger: moved there by `adapt_pattern`.
        Some(out)
    }

    /// The stitch wire of span `span`'s relative number `rel` (periodic), or `rel` itself.
    #[inline]
    pub fn stitch_id(&self, span: i64, rel: i64) -> i64 {
        if self.periodic {
            span + rel
        } else {
            rel
        }
    }

    /// Which layout stitch wire `id` has (ids without one, as an empty slot's -1: the first).
    #[inline]
    pub fn layout_of(&self, id: i64) -> usize {
        if self.periodic {
            0
        } else {
            ((id - 1).max(0) as usize).min(self.layouts.len() - 1)
        }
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
        let dropper_at: Vec<(f64, usize, usize)> = pattern
            .iter()
            .filter_map(|e| match e.kind {
                SupportKind::Dropper { index } => self.hang[index]
                    .map(|(id, node)| (e.offset, if self.periodic { 0 } else { self.layout_of(id) }, node)),
                _ => None,
            })
            .collect();
        for e in pattern {
            match (e.kind, dropper_at.iter().find(|d| d.0 == e.offset)) {
                (SupportKind::Mass { mass, wire: Wire::Carrier }, Some(&(_, layout, node))) => {
                    self.layouts[layout].mass[node] += mass
                }
                _ => out.push(e),
            }
        }
        for (t, &(offset, ..)) in self.ties.iter().enumerate() {
            out.push(PatternEntry { offset, kind: SupportKind::StitchTie { tie: t } });
        }
        out.sort_by(|a, b| a.offset.total_cmp(&b.offset));
        out
    }

    /// Each layout's constant effective block `cm M_s + ck K_s` (tridiagonal), factored, and its
    /// inverse column by column (nodes x nodes, column-major).
    pub fn blocks(&self, cm: f64, ck: f64) -> Result<Vec<(BandedLu, Vec<f64>)>, crate::linalg::FactorError> {
        self.layouts
            .iter()
            .map(|layout| {
                let n = layout.mass.len();
                let mut a = BandedMatrix::zeros(n, 1, 1);
                for (k, m) in layout.mass.iter().enumerate() {
                    a.add(k, k, cm * m);
                }
                for &(i, j, t) in &layout.elements {
                    a.add(i, i, ck * t);
                    a.add(j, j, ck * t);
                    a.add(i, j, -ck * t);
                    a.add(j, i, -ck * t);
                }
                let lu = BandedLu::factor(&a)?;
                let mut inv = vec![0.0; n * n];
                for k in 0..n {
                    let column = &mut inv[k * n..(k + 1) * n];
                    column[k] = 1.0;
                    lu.solve_in_place(column);
                }
                Ok((lu, inv))
            })
            .collect()
    }

    /// f -= scale K_s u over every slot (the string; the ties are travelling springs), each slot
    /// with the layout of the stitch wire in it.
    pub fn sub_string_force(&self, slot_layout: &[usize], u: &[f64], scale: f64, f: &mut [f64]) {
        for (s, &layout) in slot_layout.iter().enumerate() {
            let base = self.wire_dofs + s * self.nodes;
            for &(i, j, t) in &self.layouts[layout].elements {
                let e = scale * t * (u[base + i] - u[base + j]);
                f[base + i] -= e;
                f[base + j] += e;
            }
        }
    }

    /// out[slots] = M_s a[slots] (the padding of a slot beyond its layout's nodes: zero).
    pub fn mass_product(&self, slot_layout: &[usize], a: &[f64], out: &mut [f64]) {
        for (s, &layout) in slot_layout.iter().enumerate() {
            let base = self.wire_dofs + s * self.nodes;
            let mass = &self.layouts[layout].mass;
            for k in 0..self.nodes {
                out[base + k] = mass.get(k).map_or(0.0, |m| m * a[base + k]);
            }
        }
    }
}

impl MovingStitch {
    /// `z - w(zeta)`: node `node` of stitch wire `id` less `wire` at `loc` (a tie's or a hanging
    /// dropper's elongation vector).
    pub fn node_less_wire(
        &self,
        mesh: &Mesh,
        loc: crate::mesh::Location,
        wire: Wire,
        id: i64,
        node: usize,
    ) -> crate::mesh::SparseVector {
        mesh.displacement_at(loc, wire).node_less(self.dof(id, node))
    }
}
