//! Stitch wires in the static equilibrium (docs/theory.md section 1, stitch wires): at every
//! interior support a string of tension T and weight q per length between two clamps on the
//! messenger, `length / 2` either side, carrying the droppers within its reach.
//!
//! Its nodes are extra unknowns after the wires' DOFs ([`crate::linalg::bordered`]), measured
//! like the messenger from the messenger's reference. Linear string elements between nodes (at its
//! droppers, the support and every metre) are exact at the nodes for a string under point loads
//! and its weight; its mass is lumped at the nodes. An element ending at a clamp ties its node to
//! the messenger there: `T / l (z - w_m(x_clamp))^2 / 2`. The clamp ends' share of the wire, and
//! the clamp masses, are point masses on the messenger at the clamps.

use crate::layout::LineLayout;
use crate::mesh::{Mesh, SparseVector, Wire};
use crate::scenario::StitchWire;

/// Longest stitch-wire element (m): the static nodes are exact for any length; in the dynamics a
/// lumped string of 0.5 m elements keeps its modes to 20 Hz within 1.5 % (the lumped chain's
/// `2 sin(k h / 2) / h` against k, 1 - sin(x) / x = x^2 / 6 at x = k h / 2 = 0.30 rad: 20 Hz at
/// 106 m/s, the wave speed of 3.5 kN on 0.31 kg/m).
const ELEMENT_LENGTH: f64 = 0.5;

/// The stitch wires of a section, compiled.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StitchWires {
    /// Line positions of every stitch wire's nodes, wire after wire (m), (n_nodes).
    pub nodes: Vec<f64>,
    /// String stiffness between neighbouring nodes of a wire: (node, node, T / l (N/m)).
    pub elements: Vec<(usize, usize, f64)>,
    /// A node tied to the messenger at a clamp: (node, the messenger's displacement there, T / l).
    pub ties: Vec<(usize, SparseVector, f64)>,
    /// Lumped mass of each node (kg): its share of the wire and of the droppers hanging there,
    /// (n_nodes).
    pub mass: Vec<f64>,
    /// Weight on each node (N, downwards negative), (n_nodes).
    pub load: Vec<f64>,
    /// Point masses on the messenger at the clamps, with their weight: the clamps and the wire's
    /// end shares (position (m), mass (kg)).
    pub clamp_masses: Vec<(f64, f64)>,
    /// The node each dropper of the section hangs from, if a stitch wire's, (n_droppers).
    pub dropper_node: Vec<Option<usize>>,
}

impl StitchWires {
    /// The stitch wires at the interior supports of `layout` on `mesh` (`gravity` in m/s^2).
    pub fn build(wire: Option<&StitchWire>, layout: &LineLayout, mesh: &Mesh, gravity: f64) -> StitchWires {
        let mut out = StitchWires { dropper_node: vec![None; layout.droppers.len()], ..StitchWires::default() };
        let Some(w) = wire else { return out };
        let half = 0.5 * w.length;
        let mu = w.mass_per_length;
        let interior = layout.supports.len().saturating_sub(1);
        for support in layout.supports.iter().take(interior).skip(1) {
            let (a, b) = (support.position - half, support.position + half);
            let hanging: Vec<usize> = (0..layout.droppers.len())
                .filter(|&i| (layout.droppers[i].position - support.position).abs() < half)
                .collect();
            // Key points: the clamps, the support, the droppers; then elements no longer than 1 m.
            let mut keys = vec![a, support.position, b];
            keys.extend(hanging.iter().map(|&i| layout.droppers[i].position));
            keys.sort_by(f64::total_cmp);
            let points = Mesh::with_required_nodes(a, b, &keys, ELEMENT_LENGTH).nodes;
            let first = out.nodes.len();
            out.nodes.extend_from_slice(&points[1..points.len() - 1]);
            out.mass.extend(std::iter::repeat_n(0.0, points.len() - 2));
            for (e, pair) in points.windows(2).enumerate() {
                let l = pair[1] - pair[0];
                let k = w.tension / l;
                // Node e - 1 and e of this wire are its elements' ends; 0 and the last are clamps.
                let (left, right) =
                    (e.checked_sub(1).map(|i| first + i), (e + 1 < points.len() - 1).then_some(first + e));
                for (end, x) in [(left, pair[0]), (right, pair[1])] {
                    match end {
                        Some(node) => out.mass[node] += 0.5 * mu * l,
                        None => out.clamp_masses.push((x, 0.5 * mu * l)),
                    }
                }
                match (left, right) {
                    (Some(i), Some(j)) => out.elements.push((i, j, k)),
                    (None, Some(j)) => out.ties.push((j, mesh.displacement_at(mesh.locate(a), Wire::Carrier), k)),
                    (Some(i), None) => out.ties.push((i, mesh.displacement_at(mesh.locate(b), Wire::Carrier), k)),
                    (None, None) => unreachable!("a stitch wire has its support as a node"),
                }
            }
            for x in [a, b] {
                out.clamp_masses.push((x, w.clamp_mass));
            }
            for i in hanging {
                let at = out.nodes[first..].iter().position(|&x| (x - layout.droppers[i].position).abs() < 1e-6);
                out.dropper_node[i] = at.map(|k| first + k);
            }
        }
        out.load = out.mass.iter().map(|m| -m * gravity).collect();
        out
    }

    /// Adds a point mass (kg) at `node`, with its weight under `gravity` (m/s^2).
    pub fn add_mass(&mut self, node: usize, mass: f64, gravity: f64) {
        self.mass[node] += mass;
        self.load[node] -= mass * gravity;
    }

    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }
}

/// Stitch wires are in the statics, the elasticity and both frames; on a repeated line the moving
/// frame does not carry them yet: a named error rather than a line without them.
pub fn stitch_on_repeated_line_not_yet(scenario: &crate::Scenario) -> Result<(), crate::ModelError> {
    let repeated = scenario.catenary.line.as_ref().is_some_and(|l| l.repeat);
    match (scenario.catenary.stitch_wire, scenario.frame) {
        (Some(_), crate::scenario::Frame::Moving) if repeated => Err(crate::ModelError::NotYet {
            key: "catenary.stitch_wire",
            reason: "stitch wires travel in the moving frame on identical spans and on a line run once, not yet on \
                     a repeated line (catenary.line.repeat = true); use repeat = false or the resting frame",
        }),
        _ => Ok(()),
    }
}

impl StitchWires {
    /// The string and its ties as springs `t (e . q)` with e their elongation vectors, for each:
    /// an element `z_i - z_j`, a tie `z - g . q` (n: the wires' DOFs before the nodes).
    fn for_each_spring(&self, n: usize, mut visit: impl FnMut(&SparseVector, f64)) {
        for &(i, j, t) in &self.elements {
            let mut e = SparseVector::EMPTY;
            e.push4([n + i, n + j, n + i, n + j], [1.0, -1.0, 0.0, 0.0], 1.0);
            e.len = 2;
            visit(&e, t);
        }
        for (node, g, t) in &self.ties {
            visit(&g.node_less(n + node), *t);
        }
    }

    /// f -= scale K_s u: the stitch wires' stiffness (string and ties) on the full vector.
    pub fn sub_stiffness_force(&self, n: usize, u: &[f64], scale: f64, f: &mut [f64]) {
        self.for_each_spring(n, |e, t| e.scatter_add(-scale * t * e.dot(u), f));
    }

    /// out[n..] = M_s a[n..]: the nodes' lumped masses (the wires' part is the band's).
    pub fn mass_product(&self, n: usize, a: &[f64], out: &mut [f64]) {
        for (k, m) in self.mass.iter().enumerate() {
            out[n + k] = m * a[n + k];
        }
    }

    /// Adds `cm M_s + ck K_s` to a bordered effective matrix.
    pub fn add_effective(&self, n: usize, cm: f64, ck: f64, matrix: &mut crate::linalg::BorderedMatrix) {
        for (k, m) in self.mass.iter().enumerate() {
            matrix.add_symmetric(n + k, n + k, cm * m);
        }
        self.for_each_spring(n, |e, t| matrix.add_outer(e.dofs(), e.coefs(), ck * t));
    }
}
