//! Static state of the endless periodic catenary, taken from the central span of a five-span
//! resting-frame section: dropper forces for the dynamic dropper law and the static sag for
//! heights. Two spans of catenary on either side make the central span periodic to round-off
//! (the masts decouple the spans; measured: dropper forces of spans 2 and 3 of seven differ < 1e-9).

use crate::error::ModelError;
use crate::mesh::{Mesh, Wire};
use crate::scenario::Catenary;
use crate::statics::{static_line, StaticSolution};

/// Spans of the auxiliary section, and the one used.
const SECTION_SPANS: usize = 5;
const CENTRAL_SPAN: usize = 2;

/// The static solution of one period of the catenary.
#[derive(Clone, Debug)]
pub struct PeriodicStatics {
    pub span_length: f64,
    /// Auxiliary section mesh and static solution.
    mesh: Mesh,
    solution: StaticSolution,
    /// Per dropper of a span: F_lin (N), T_s (N), slack, unstretched length (m), stiffness (N/m),
    /// (n_droppers_per_span).
    pub linear_force: Vec<f64>,
    pub force: Vec<f64>,
    pub slack: Vec<bool>,
    pub unstretched_length: Vec<f64>,
    pub stiffness: Vec<f64>,
}

impl PeriodicStatics {
    pub fn solve(catenary: &Catenary, target_element_length: f64, gravity: bool) -> Result<Self, ModelError> {
        let mut section = catenary.clone();
        section.spans = Some(SECTION_SPANS);
        let l = section.span_length;
        let mesh = crate::resting::RestingModel::section_mesh(&section, target_element_length);
        let (structure, _, solution) = static_line(&section, mesh, gravity)?;
        let n = section.droppers.positions.len();
        let span = CENTRAL_SPAN * n..(CENTRAL_SPAN + 1) * n;
        Ok(PeriodicStatics {
            span_length: l,
            linear_force: solution.dropper_linear_force[span.clone()].to_vec(),
            force: solution.dropper_force[span.clone()].to_vec(),
            slack: solution.dropper_slack[span.clone()].to_vec(),
            unstretched_length: solution.unstretched_length[span.clone()].to_vec(),
            stiffness: solution.dropper_stiffness[span].to_vec(),
            mesh: structure.mesh,
            solution,
        })
    }

    /// Static displacement of `wire` at line position x (m), periodic in the span.
    pub fn displacement(&self, wire: Wire, x: f64) -> f64 {
        self.profile(wire, x).0
    }

    /// The static sag of `wire` at line position x and its first two x-derivatives (m, 1, 1/m),
    /// from the Hermite interpolation of the static solution: exact for the discrete model (inside
    /// an element; at a node, the element to its right).
    pub fn profile(&self, wire: Wire, x: f64) -> (f64, f64, f64) {
        let local = CENTRAL_SPAN as f64 * self.span_length + x.rem_euclid(self.span_length);
        let at = self.mesh.locate(local);
        let q = &self.solution.displacement;
        (
            self.mesh.displacement_at(at, wire).dot(q),
            self.mesh.slope_at(at, wire).dot(q),
            self.mesh.curvature_at(at, wire).dot(q),
        )
    }
}
