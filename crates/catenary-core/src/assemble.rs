//! Global matrices of the catenary's linear structure in the resting frame: both wires' beam
//! elements ([`beam_matrices`], the element loop of both frames), the supports of every span
//! (the one pattern of [`crate::supports`]: mast springs, steady arms, clamp masses), and the
//! consistent gravity load.
//! Droppers are kept apart ([`DropperCoupling`]) because they switch (slack) and, in the moving
//! frame, travel.
//!
//! ```text
//! M = sum_e M_e + sum point masses m N^T N
//! C = sum_e C_e                      (wire damping beta)
//! K = sum_e K_e + sum_masts km N^T N + sum_steady_arms k N^T N
//! ```
//! The ends of the section are anchored: both wires pinned (w = 0) at the first and last mast,
//! imposed as identity rows ([`BandedMatrix::constrain`]).

use crate::element::beam::{beam_element, uniform_load, DampingProfile, UniformDamping};
use crate::layout::LineLayout;
use crate::linalg::{BandedMatrix, BorderedMatrix};
use crate::mesh::SparseVector;
use crate::mesh::{Mesh, Wire, HALF_BANDWIDTH};
use crate::scenario::{load::GRAVITY, Catenary, WireSpec};
use crate::stitch::StitchWires;
use crate::supports::SupportKind;

/// A dropper's coupling: elongation change `e = g . q` between carrier and contact wire.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DropperCoupling {
    /// Position along the section (m).
    pub position: f64,
    /// `(w_upper - w_contact)(position) = g . q`: the upper end on the messenger, or on a stitch
    /// wire's node (an unknown after the wires' DOFs, [`crate::stitch`]).
    pub elongation: SparseVector,
    /// The DOF of its upper end: the messenger's displacement at its node, or the stitch node's.
    pub upper: usize,
}

/// The assembled linear structure of a catenary section.
#[derive(Clone, Debug)]
pub struct Structure {
    pub mesh: Mesh,
    /// Mass matrix (kg, kg m, kg m^2 blocks), constrained rows identity.
    pub mass: BandedMatrix,
    /// Damping matrix (N s/m), constrained rows zero.
    pub damping: BandedMatrix,
    /// Stiffness without droppers (N/m), constrained rows identity.
    pub stiffness: BandedMatrix,
    /// Consistent gravity load of wires and clamp masses (N), (n_dofs); zero if gravity is off.
    pub gravity_load: Vec<f64>,
    /// The supports' springs toward their rest heights, `k h_rest` (N), (n_dofs): zero on a line
    /// at its reference heights.
    pub support_load: Vec<f64>,
    /// Every support of the section at its line position.
    pub layout: LineLayout,
    /// The stitch wires at its interior supports (none without `catenary.stitch_wire`).
    pub stitch: StitchWires,
    /// Pinned DOFs.
    pub constrained: Vec<usize>,
    /// Mast positions (m), (n_masts).
    pub mast_positions: Vec<f64>,
    /// Node at each mast, (n_masts).
    pub mast_nodes: Vec<usize>,
    /// Every dropper of the section, in order of position, (n_droppers).
    pub droppers: Vec<DropperCoupling>,
}

/// Adds a point mass m (kg) or spring k (N/m) on `wire` at x: `coef N^T N`.
fn add_point(matrix: &mut BandedMatrix, mesh: &Mesh, x: f64, wire: Wire, coef: f64) {
    let g = mesh.displacement_at(mesh.locate(x), wire);
    matrix.add_outer(g.dofs(), g.coefs(), g.dofs(), g.coefs(), coef);
}

/// The beam matrices M, C, K of both wires on `mesh`: the one element loop of both frames.
/// Element `e` has length `length(e)` (m), travels at `speed` (m/s; 0 in the resting frame) and
/// is damped by `damping(wire, e)` (a wire's own damping, or the moving frame's sponge profile).
pub fn beam_matrices<D: DampingProfile>(
    mesh: &Mesh,
    catenary: &Catenary,
    speed: f64,
    length: impl Fn(usize) -> f64,
    damping: impl Fn(&WireSpec, usize) -> D,
) -> [BandedMatrix; 3] {
    let n = mesh.dof_count();
    let mut m = [(); 3].map(|_| BandedMatrix::zeros(n, HALF_BANDWIDTH, HALF_BANDWIDTH));
    for (wire, spec) in [(Wire::Carrier, &catenary.carrier_wire), (Wire::Contact, &catenary.contact_wire)] {
        for e in 0..mesh.element_count() {
            let el = beam_element(&spec.beam_section(), length(e), speed, &damping(spec, e));
            let dofs = mesh.element_dofs(e, wire);
            for i in 0..4 {
                for j in 0..4 {
                    m[0].add(dofs[i], dofs[j], el.mass[i][j]);
                    m[1].add(dofs[i], dofs[j], el.damping[i][j]);
                    m[2].add(dofs[i], dofs[j], el.stiffness[i][j]);
                }
            }
        }
    }
    m
}

/// Every dropper's coupling, in order: from the messenger, or from a stitch wire's node.
fn dropper_couplings(layout: &LineLayout, stitch: &StitchWires, mesh: &Mesh) -> Vec<DropperCoupling> {
    layout
        .droppers
        .iter()
        .zip(&stitch.dropper_node)
        .map(|(d, node)| {
            let at = mesh.locate(d.position);
            match node {
                None => {
                    let upper = mesh.displacement_dof(mesh.node_at(d.position).unwrap_or(at.element), Wire::Carrier);
                    DropperCoupling { position: d.position, elongation: mesh.relative_displacement_at(at), upper }
                }
                Some(k) => {
                    let upper = mesh.dof_count() + k;
                    let elongation = mesh.displacement_at(at, Wire::Contact).node_less(upper);
                    DropperCoupling { position: d.position, elongation, upper }
                }
            }
        })
        .collect()
}

/// Adds one wire's consistent gravity load.
fn add_wire_weight(s: &mut Structure, spec: &WireSpec, wire: Wire, gravity: f64) {
    for e in 0..s.mesh.element_count() {
        let f = uniform_load(-spec.mass_per_length * gravity, s.mesh.element_length(e));
        let dofs = s.mesh.element_dofs(e, wire);
        for i in 0..4 {
            s.gravity_load[dofs[i]] += f[i];
        }
    }
}

impl Structure {
    /// Assembles the catenary on `mesh` (which must cover the whole section).
    pub fn assemble(catenary: &Catenary, mesh: Mesh, gravity: bool) -> Structure {
        let n = mesh.dof_count();
        let g = if gravity { GRAVITY } else { 0.0 };
        let layout = LineLayout::of(catenary);
        let mast_positions: Vec<f64> = layout.supports.iter().map(|m| m.position).collect();
        let mast_nodes = mast_positions
            .iter()
            .map(|&x| mesh.locate(x))
            .map(|l| if l.xi > 0.0 { l.element + 1 } else { l.element })
            .collect();
        let supports: Vec<(f64, SupportKind)> = layout.sites.iter().map(|e| (e.offset, e.kind)).collect();
        let stitch = StitchWires::build(catenary.stitch_wire.as_ref(), &layout, &mesh, g);
        let droppers = dropper_couplings(&layout, &stitch, &mesh);
        let [mass, damping, stiffness] =
            beam_matrices(&mesh, catenary, 0.0, |e| mesh.element_length(e), |w, _| UniformDamping(w.damping));
        let mut s = Structure {
            mass,
            damping,
            stiffness,
            gravity_load: vec![0.0; n],
            support_load: vec![0.0; n],
            layout,
            stitch,
            constrained: Vec::new(),
            mast_positions,
            mast_nodes,
            droppers,
            mesh,
        };
        add_wire_weight(&mut s, &catenary.carrier_wire, Wire::Carrier, g);
        add_wire_weight(&mut s, &catenary.contact_wire, Wire::Contact, g);
        for (x, mass) in s.stitch.clamp_masses.clone() {
            s.add_point_mass(x, Wire::Carrier, mass, g);
        }
        let mut mast = 0;
        for &(x, kind) in &supports {
            match kind {
                SupportKind::Mast { stiffness } => {
                    add_point(&mut s.stiffness, &s.mesh, x, Wire::Carrier, stiffness);
                    let rest = s.layout.supports[mast].carrier_height;
                    s.add_rest_load(x, Wire::Carrier, stiffness * rest);
                    mast += 1;
                }
                SupportKind::SteadyArm { stiffness } => {
                    add_point(&mut s.stiffness, &s.mesh, x, Wire::Contact, stiffness);
                    let rest = s.layout.supports[mast - 1].contact_wire_height;
                    s.add_rest_load(x, Wire::Contact, stiffness * rest);
                }
                SupportKind::Mass { mass, wire } => match (wire, s.stitch_node_at(x)) {
                    // A dropper's upper clamp where it hangs from a stitch wire.
                    (Wire::Carrier, Some(node)) => s.stitch.add_mass(node, mass, g),
                    _ => s.add_point_mass(x, wire, mass, g),
                },
                SupportKind::Weight { mass, wire } => {
                    let at = s.mesh.displacement_at(s.mesh.locate(x), wire);
                    at.scatter_add(-mass * g, &mut s.gravity_load);
                }
                SupportKind::Damper { damping, wire } => add_point(&mut s.damping, &s.mesh, x, wire, damping),
                // Kept apart: they switch (slack).
                SupportKind::Dropper { .. } => {}
                // The moving frame's; here the stitch wires are assembled whole (crate::stitch).
                SupportKind::StitchTie { .. } => {}
            }
        }
        // Anchored ends: both wires pinned at the first and last node.
        let last = s.mesh.node_count() - 1;
        for node in [0, last] {
            for wire in Wire::BOTH {
                s.constrained.push(s.mesh.displacement_dof(node, wire));
            }
        }
        for &dof in &s.constrained.clone() {
            s.mass.constrain(dof, 1.0);
            s.damping.constrain(dof, 0.0);
            s.stiffness.constrain(dof, 1.0);
            s.gravity_load[dof] = 0.0;
            s.support_load[dof] = 0.0;
        }
        s
    }

    /// The stitch-wire node a dropper at x hangs from, if one does.
    fn stitch_node_at(&self, x: f64) -> Option<usize> {
        let n = self.dof_count();
        self.droppers.iter().find(|d| d.upper >= n && (d.position - x).abs() < 1e-9).map(|d| d.upper - n)
    }

    /// A spring's pull toward its rest height, `k h_rest` (N) on `wire` at x (nothing at 0).
    fn add_rest_load(&mut self, x: f64, wire: Wire, force: f64) {
        if force != 0.0 {
            let g = self.mesh.displacement_at(self.mesh.locate(x), wire);
            g.scatter_add(force, &mut self.support_load);
        }
    }

    /// The static load without droppers: gravity and the supports' rest heights (N), on the
    /// wires' DOFs and then the stitch wires' nodes, (n_dofs + n_stitch_nodes).
    pub fn static_load(&self) -> Vec<f64> {
        let wires = self.gravity_load.iter().zip(&self.support_load).map(|(g, r)| g + r);
        wires.chain(self.stitch.load.iter().copied()).collect()
    }

    /// Unknowns of the static equilibrium: the wires' DOFs, then the stitch wires' nodes.
    pub fn static_size(&self) -> usize {
        self.dof_count() + self.stitch.node_count()
    }

    /// The static stiffness without droppers: the wires' band bordered by the stitch wires.
    pub fn static_stiffness(&self) -> BorderedMatrix {
        let mut k = BorderedMatrix::new(self.stiffness.clone(), self.stitch.node_count());
        self.stitch.add_effective(self.dof_count(), 0.0, 1.0, &mut k);
        k
    }

    /// Adds a point mass (kg) on `wire` at x, with its weight under `gravity` (m/s^2).
    pub fn add_point_mass(&mut self, x: f64, wire: Wire, mass: f64, gravity: f64) {
        add_point(&mut self.mass, &self.mesh, x, wire, mass);
        let g = self.mesh.displacement_at(self.mesh.locate(x), wire);
        g.scatter_add(-mass * gravity, &mut self.gravity_load);
    }

    pub fn dof_count(&self) -> usize {
        self.mesh.dof_count()
    }

    /// Zeroes the constrained entries of a load vector.
    pub fn zero_constrained(&self, f: &mut [f64]) {
        for &d in &self.constrained {
            f[d] = 0.0;
        }
    }
}
