//! A line of tension sections in the resting frame (docs/theory.md section 1, overlaps): each
//! section is a line of its own, with its own wires between its anchors, designed and solved
//! statically on its own; the sections' systems are stacked into one (block diagonal, so the band
//! and its O(n) solve are kept), and they meet only at the pantograph heads, which touch every
//! contact wire they reach (`crate::pantograph::contact`).
//!
//! Section k's DOFs follow section k-1's. Its nodes sit on one "unfolded" coordinate: its own x
//! from its first anchor, shifted past the sections before it (and a gap, so that no element
//! joins two sections: their matrices are assembled apart and never coupled). Heights: a
//! section's wires are measured from its anchors' height `anchor_height` above the running
//! contact wire, so its contact wire is at `anchor_height + w` in the common frame.

use crate::assemble::{DropperCoupling, Structure};
use crate::error::ModelError;
use crate::layout::LineLayout;
use crate::linalg::BandedMatrix;
use crate::mesh::{Mesh, SparseVector, Wire};
use crate::scenario::{Catenary, TensionSection};
use crate::statics::{static_line, StaticSolution};

/// Unfolded length between two sections' meshes (m): no element spans it.
const GAP: f64 = 1.0;

/// Where one section lies on the line and in the stacked system.
#[derive(Clone, Debug, PartialEq)]
pub struct SectionPlacement {
    /// Line positions of its first and last anchors (m).
    pub start: f64,
    pub end: f64,
    /// Its anchors' height above the running contact wire (m).
    pub anchor_height: f64,
    /// Unfolded coordinate of its first anchor (m).
    pub unfolded_start: f64,
}

/// The placements of every section, in line order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TensionSections {
    pub sections: Vec<SectionPlacement>,
}

impl TensionSections {
    /// The sections whose contact wire is at line position x, with x's unfolded coordinate:
    /// `(section, unfolded)`, in line order (two in an overlap).
    pub fn at(&self, x: f64) -> impl Iterator<Item = (usize, f64)> + '_ {
        self.sections
            .iter()
            .enumerate()
            .filter(move |(_, p)| x >= p.start && x <= p.end)
            .map(move |(k, p)| (k, p.unfolded_start + (x - p.start)))
    }
}

/// The stacked structure, its static solution and the sections' placements of a line of
/// `sections` with `catenary`'s wires, droppers and supports, meshed at `element_length` (m).
pub fn build(
    catenary: &Catenary,
    sections: &[TensionSection],
    element_length: f64,
    gravity: bool,
) -> Result<(Structure, StaticSolution, TensionSections), ModelError> {
    let mut parts = Vec::new();
    let mut placements = Vec::new();
    let mut unfolded = 0.0;
    for section in sections {
        let cat = section.as_catenary(catenary);
        let mesh = super::RestingModel::section_mesh(&cat, element_length);
        let (structure, _, statics) = static_line(&cat, mesh, gravity)?;
        let length = section.length(catenary.span_length);
        placements.push(SectionPlacement {
            start: section.start,
            end: section.start + length,
            anchor_height: section.anchor_height,
            unfolded_start: unfolded,
        });
        unfolded += length + GAP;
        parts.push((structure, statics));
    }
    let placements = TensionSections { sections: placements };
    let (structure, statics) = stack(parts, &placements);
    Ok((structure, statics, placements))
}

/// Copies `from` into `to` at rows and columns `offset..`.
fn place(to: &mut BandedMatrix, from: &BandedMatrix, offset: usize) {
    for i in 0..from.dim() {
        for j in i.saturating_sub(from.lower())..(i + from.upper() + 1).min(from.dim()) {
            let v = from.get(i, j);
            if v != 0.0 {
                to.set(offset + i, offset + j, v);
            }
        }
    }
}

/// One structure and static solution of the sections' (in order), DOFs and nodes one after the
/// other, positions in line coordinates (droppers, masts) or unfolded ones (the mesh).
fn stack(parts: Vec<(Structure, StaticSolution)>, placements: &TensionSections) -> (Structure, StaticSolution) {
    let n: usize = parts.iter().map(|(s, _)| s.dof_count()).sum();
    let (lower, upper) = parts.iter().fold((0, 0), |(l, u), (s, _)| (l.max(s.mass.lower()), u.max(s.mass.upper())));
    let mut out = Structure {
        mesh: Mesh { nodes: Vec::new() },
        mass: BandedMatrix::zeros(n, lower, upper),
        damping: BandedMatrix::zeros(n, lower, upper),
        stiffness: BandedMatrix::zeros(n, lower, upper),
        gravity_load: Vec::with_capacity(n),
        support_load: Vec::with_capacity(n),
        layout: LineLayout { supports: vec![], droppers: vec![], sites: vec![], length: 0.0 },
        stitch: Default::default(),
        constrained: vec![],
        mast_positions: vec![],
        mast_nodes: vec![],
        droppers: vec![],
    };
    let mut statics = StaticSolution {
        displacement: Vec::with_capacity(n),
        unstretched_length: vec![],
        dropper_stiffness: vec![],
        dropper_force: vec![],
        dropper_linear_force: vec![],
        dropper_slack: vec![],
        iterations: 0,
    };
    let mut masts = Vec::new();
    let (mut offset, mut first_node) = (0, 0);
    for ((s, st), p) in parts.into_iter().zip(&placements.sections) {
        place(&mut out.mass, &s.mass, offset);
        place(&mut out.damping, &s.damping, offset);
        place(&mut out.stiffness, &s.stiffness, offset);
        out.gravity_load.extend_from_slice(&s.gravity_load);
        out.support_load.extend_from_slice(&s.support_load);
        out.mesh.nodes.extend(s.mesh.nodes.iter().map(|x| p.unfolded_start + x));
        out.constrained.extend(s.constrained.iter().map(|d| d + offset));
        masts.extend(s.mast_positions.iter().zip(&s.mast_nodes).map(|(x, node)| (p.start + x, node + first_node)));
        out.droppers.extend(s.droppers.iter().map(|d| DropperCoupling {
            position: p.start + d.position,
            elongation: shifted(&d.elongation, offset),
            upper: d.upper + offset,
        }));
        out.layout.supports.extend(
            s.layout.supports.iter().map(|x| crate::layout::SupportSite { position: p.start + x.position, ..*x }),
        );
        out.layout.length = out.layout.length.max(p.end);
        statics.displacement.extend_from_slice(&st.displacement);
        statics.unstretched_length.extend_from_slice(&st.unstretched_length);
        statics.dropper_stiffness.extend_from_slice(&st.dropper_stiffness);
        statics.dropper_force.extend_from_slice(&st.dropper_force);
        statics.dropper_linear_force.extend_from_slice(&st.dropper_linear_force);
        statics.dropper_slack.extend_from_slice(&st.dropper_slack);
        statics.iterations = statics.iterations.max(st.iterations);
        offset += s.dof_count();
        first_node += s.mesh.node_count();
    }
    // The masts of every section by line position (an overlap's interleave).
    masts.sort_by(|a, b| a.0.total_cmp(&b.0));
    out.mast_positions = masts.iter().map(|m| m.0).collect();
    out.mast_nodes = masts.iter().map(|m| m.1).collect();
    (out, statics)
}

/// `g` with every DOF moved by `offset`.
fn shifted(g: &SparseVector, offset: usize) -> SparseVector {
    let mut out = *g;
    for d in &mut out.dofs[..out.len] {
        *d += offset;
    }
    out
}

/// The contact wire at unfolded coordinate `u` of the stacked `mesh` (a point of one section):
/// its displacement vector and element, searched from element `hint`.
pub(crate) fn contact_vector(mesh: &Mesh, u: f64, hint: usize) -> (SparseVector, usize) {
    let loc = mesh.locate_from(hint, u);
    (mesh.displacement_at(loc, Wire::Contact), loc.element)
}
