//! Static state of the line the moving frame travels along: dropper forces for the dynamic dropper
//! law and the static sag for heights, looked up by line position.
//!
//! - The endless periodic catenary takes the central span of a five-span resting-frame section.
//!   Two spans of catenary on either side make the central span periodic to round-off (the masts
//!   decouple the spans; measured: dropper forces of spans 2 and 3 of seven differ < 1e-9).
//! - A `[catenary.line]` is solved once as a whole, on its own resting-frame mesh, anchors,
//!   hard spots and all (docs/theory.md section 2, lines of differing spans); a repeated one
//!   (`repeat = true`) is periodic like the repeated span, its central copy of five.

use crate::error::ModelError;
use crate::mesh::{Mesh, Wire};
use crate::scenario::Catenary;
use crate::statics::{static_line, StaticSolution};

/// Spans (copies of a repeated line) of the auxiliary section of the periodic line, and the one used.
const SECTION_SPANS: usize = 5;
const CENTRAL_SPAN: usize = 2;

/// The static solution of one period of the catenary, or of the whole line.
#[derive(Clone, Debug)]
pub struct LineStatics {
    /// The span length of a periodic line (m); `None` for a whole line.
    pub period: Option<f64>,
    /// Where line position 0 (or the period's start) sits on the solution's mesh (m).
    origin: f64,
    /// Section mesh and static solution.
    mesh: Mesh,
    solution: StaticSolution,
    /// Per dropper of a span (periodic) or of the line: F_lin (N), T_s (N), slack, unstretched
    /// length (m), stiffness (N/m), (n_droppers).
    pub linear_force: Vec<f64>,
    pub force: Vec<f64>,
    pub slack: Vec<bool>,
    pub unstretched_length: Vec<f64>,
    pub stiffness: Vec<f64>,
}

impl LineStatics {
    /// The section the statics of `catenary` are solved on (a resting-frame static problem, the
    /// largest transient of building a moving model: `memory.rs`): its `line` as a whole, or
    /// `SECTION_SPANS` periods of a repeated line or of identical spans.
    pub fn section(catenary: &Catenary) -> Catenary {
        let mut section = catenary.clone();
        match section.line.as_mut() {
            Some(line) if line.repeat => {
                let pattern = std::mem::take(&mut line.spans);
                line.repeat = false;
                line.spans = (0..SECTION_SPANS).flat_map(|_| pattern.iter().cloned()).collect();
            }
            Some(_) => {}
            None => section.spans = Some(SECTION_SPANS),
        }
        section
    }

    /// The statics of `catenary`: its `line` as a whole, or one period of its identical spans.
    pub fn solve(catenary: &Catenary, target_element_length: f64, gravity: bool) -> Result<Self, ModelError> {
        match &catenary.line {
            Some(line) if line.repeat => return Self::repeated_line(catenary, target_element_length, gravity),
            Some(_) => return Self::whole_line(catenary, target_element_length, gravity),
            None => {}
        }
        let section = Self::section(catenary);
        let l = section.span_length;
        let mesh = crate::resting::RestingModel::section_mesh(&section, target_element_length);
        let (structure, _, solution) = static_line(&section, mesh, gravity)?;
        let n = section.droppers.positions.len();
        Ok(Self::of(
            Some(l),
            CENTRAL_SPAN as f64 * l,
            structure.mesh,
            solution,
            CENTRAL_SPAN * n..(CENTRAL_SPAN + 1) * n,
        ))
    }

    /// The statics on `mesh` with the per-dropper data of the droppers `droppers` of `solution`.
    fn of(
        period: Option<f64>,
        origin: f64,
        mesh: Mesh,
        solution: StaticSolution,
        droppers: std::ops::Range<usize>,
    ) -> Self {
        LineStatics {
            period,
            origin,
            linear_force: solution.dropper_linear_force[droppers.clone()].to_vec(),
            force: solution.dropper_force[droppers.clone()].to_vec(),
            slack: solution.dropper_slack[droppers.clone()].to_vec(),
            unstretched_length: solution.unstretched_length[droppers.clone()].to_vec(),
            stiffness: solution.dropper_stiffness[droppers].to_vec(),
            mesh,
            solution,
        }
    }

    /// A repeated line: its central copy of five, periodic to round-off like the repeated span.
    fn repeated_line(catenary: &Catenary, target_element_length: f64, gravity: bool) -> Result<Self, ModelError> {
        let section = Self::section(catenary);
        let pattern = &catenary.line.as_ref().expect("a line").spans;
        let period = catenary.length();
        let mesh = crate::resting::RestingModel::section_mesh(&section, target_element_length);
        let (structure, _, solution) = static_line(&section, mesh, gravity)?;
        let n = solution.dropper_force.len() / SECTION_SPANS;
        let origin = structure.mast_positions[CENTRAL_SPAN * pattern.len()];
        Ok(Self::of(Some(period), origin, structure.mesh, solution, CENTRAL_SPAN * n..(CENTRAL_SPAN + 1) * n))
    }

    fn whole_line(catenary: &Catenary, target_element_length: f64, gravity: bool) -> Result<Self, ModelError> {
        let mesh = crate::resting::RestingModel::section_mesh(catenary, target_element_length);
        let (structure, _, solution) = static_line(catenary, mesh, gravity)?;
        let n = solution.dropper_force.len();
        Ok(Self::of(None, 0.0, structure.mesh, solution, 0..n))
    }

    /// Static displacement of `wire` at line position x (m).
    pub fn displacement(&self, wire: Wire, x: f64) -> f64 {
        self.profile(wire, x).0
    }

    /// The static sag of `wire` at line position x and its first two x-derivatives (m, 1, 1/m),
    /// from the Hermite interpolation of the static solution: exact for the discrete model (inside
    /// an element; at a node, the element to its right). A whole line is held at its anchors'
    /// height beyond its ends.
    pub fn profile(&self, wire: Wire, x: f64) -> (f64, f64, f64) {
        let local = match self.period {
            Some(l) => self.origin + x.rem_euclid(l),
            None if x < self.mesh.start() || x > self.mesh.end() => return (0.0, 0.0, 0.0),
            None => x,
        };
        let at = self.mesh.locate(local);
        let q = &self.solution.displacement;
        (
            self.mesh.displacement_at(at, wire).dot(q),
            self.mesh.slope_at(at, wire).dot(q),
            self.mesh.curvature_at(at, wire).dot(q),
        )
    }

    /// Index into the per-dropper data of dropper `id` (its number along the line).
    #[inline]
    pub fn dropper_index(&self, id: i64) -> usize {
        id.rem_euclid(self.force.len().max(1) as i64) as usize
    }
}
