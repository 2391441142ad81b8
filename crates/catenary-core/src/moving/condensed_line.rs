//! The condensed line beyond each far-field end (docs/theory.md section 2, "Domain ends"): the
//! exterior's static operator assembled on its own mesh with the travelling supports placed on it,
//! its Schur complement on the end node, tabulated over the shift with both one-sided limits at
//! each support's crossing ([`super::far_field`] holds and interpolates the tables).

use super::far_field::{End, EndMap, FarField, CONDENSED_SPANS};
use super::sponge::SpongeDamping;
use super::travelling::Travelling;
use crate::assemble::beam_matrices;
use crate::error::ModelError;
use crate::linalg::{BandedLu, BandedMatrix};
use crate::mesh::{Mesh, Wire};
use crate::scenario::{Catenary, SpongeVariant};

/// Table entries per element length of shift: linear interpolation between them (the couplings
/// vary as the cubic shape functions, so the error falls as the square of the spacing).
const ENTRIES_PER_ELEMENT: f64 = 2.0;
/// Distance (m) within which a node is at a line's anchor.
const ANCHOR_TOLERANCE: f64 = 1e-6;
/// Offset (m) of the one-sided limits at a support's crossing of the end.
const CROSSING_OFFSET: f64 = 1e-7;

/// Both ends' maps when the scenario's ends are far-field ones.
pub(crate) fn for_scenario(
    model: &super::MovingModel,
    scenario: &crate::scenario::Scenario,
) -> Result<Option<FarField>, ModelError> {
    let spec = scenario.moving_frame.expect("validated: moving frame has its table");
    if spec.end_condition != crate::scenario::EndCondition::FarField {
        return Ok(None);
    }
    if model.stitch.is_some() {
        return Err(ModelError::NotYet {
            key: "moving_frame.end_condition",
            reason: "far-field ends condense the two wires and their supports, not yet a stitch wire's slots; use \
                     clamped or pinned ends with a stitch wire",
        });
    }
    for_model(model, scenario).map(Some)
}

/// Both ends' maps for a model.
fn for_model(model: &super::MovingModel, scenario: &crate::scenario::Scenario) -> Result<FarField, ModelError> {
    let span = scenario.catenary.span_length;
    let length = CONDENSED_SPANS * span + 2.0 * model.mesh.max_element_length();
    let extent = model.period.is_none().then(|| {
        let first = model.mast_positions.iter().copied().fold(f64::INFINITY, f64::min);
        let last = model.mast_positions.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (first, last)
    });
    let reach = scenario.load.speed * scenario.integrator.duration + 2.0 * scenario.load.speed * model.time_step();
    let exterior = Exterior {
        catenary: &scenario.catenary,
        speed: scenario.load.speed,
        domain: &model.mesh,
        supports: model.travelling_over(length, 0.0, Vec::new()),
        extent,
        shifts: match model.period {
            Some(l) => (0.0, l),
            None => (0.0, reach),
        },
    };
    Ok(FarField::new(exterior.map(End::Trailing)?, exterior.map(End::Leading)?))
}

/// What the condensation needs of the model: the catenary, speed, the domain's mesh, and the
/// travelling supports (to be placed on the exterior's mesh).
struct Exterior<'a> {
    catenary: &'a Catenary,
    speed: f64,
    domain: &'a Mesh,
    /// The domain's supports, rebuilt for the exterior (fade and constraints are not used).
    supports: Travelling,
    /// Line positions (m) between which the line exists (a `[catenary.line]`'s first and last
    /// support); none for a periodic line. The exterior is held at zero beyond them.
    extent: Option<(f64, f64)>,
    /// The range of shifts the run covers (m); a periodic line's table covers one span.
    shifts: (f64, f64),
}

impl Exterior<'_> {
    /// The condensed stiffness of the line beyond `end`, tabulated.
    fn map(&self, end: End) -> Result<EndMap, ModelError> {
        // The exterior continues the end element's length.
        let h = match end {
            End::Trailing => self.domain.element_length(0),
            End::Leading => self.domain.element_length(self.domain.element_count() - 1),
        };
        let span = self.catenary.span_length;
        let elements = (CONDENSED_SPANS * span / h).ceil() as usize;
        let (start, stop) = match end {
            End::Trailing => (self.domain.start() - elements as f64 * h, self.domain.start()),
            End::Leading => (self.domain.end(), self.domain.end() + elements as f64 * h),
        };
        let mesh = Mesh::uniform(start, stop, elements);
        let interface = match end {
            End::Trailing => mesh.node_count() - 1,
            End::Leading => 0,
        };
        let far = mesh.node_count() - 1 - interface;
        let local = node_dofs(&mesh, interface);
        let domain_node = match end {
            End::Trailing => 0,
            End::Leading => self.domain.node_count() - 1,
        };
        let dofs = node_dofs(self.domain, domain_node);
        // The wires' own damping enters the steady operator through -beta v w'; no sponge here.
        let damping = |w: &crate::scenario::WireSpec, e: usize| SpongeDamping {
            wire: w.damping,
            trailing_max: 0.0,
            trailing_exponent: 1.0,
            leading_max: 0.0,
            leading_exponent: 1.0,
            length: 0.0,
            inner_left: start,
            inner_right: stop,
            variant: SpongeVariant::Frame,
            element_start: mesh.nodes[e],
        };
        let [_, _, beams] = beam_matrices(&mesh, self.catenary, self.speed, |_| h, damping);
        let mut supports = self.supports.clone();
        let mut ring = supports.empty_ring();
        let mut condense = |shift: f64| -> Result<[f64; 16], ModelError> {
            let mut k = beams.clone();
            supports.update(&mesh, if self.speed > 0.0 { shift / self.speed } else { 0.0 }, &mut ring);
            supports.for_each_term((0.0, 0.0, 1.0), |t| {
                let branch = t.dropper.map_or(1.0, |d| {
                    let dr = &supports.droppers[d];
                    dr.law.branch_factor(ring.slack[dr.slot])
                });
                k.add_outer(t.u.dofs(), t.u.coefs(), t.v.dofs(), t.v.coefs(), branch * t.coefficient);
            });
            schur_complement(&k, &self.held(&mesh, far, shift), &local)
        };
        let points = self.table_points(end, h);
        let mut shifts = Vec::with_capacity(points.len());
        let mut stiffness = Vec::with_capacity(points.len());
        for (s, side) in points {
            // A crossing's one-sided limits, or a grid point, evaluated off any crossing.
            let at = if side == 0 { s } else { s + side as f64 * CROSSING_OFFSET };
            shifts.push(s);
            stiffness.push(condense(at)?);
        }
        Ok(EndMap::new(dofs, shifts, stiffness, self.supports.period, end))
    }

    /// The table's shifts: a grid of `ENTRIES_PER_ELEMENT` per element length `h` (off any
    /// crossing), and each crossing twice, with the side of its one-sided limit (-1, 1; 0 on the
    /// grid).
    fn table_points(&self, end: End, h: f64) -> Vec<(f64, i8)> {
        let (lo, hi) = self.shifts;
        let count = (((hi - lo) / h) * ENTRIES_PER_ELEMENT).ceil().max(1.0) as usize;
        let crossings = self.crossings(end);
        let off_crossings = |s: &f64| crossings.iter().all(|c| (c - s).abs() > 10.0 * CROSSING_OFFSET);
        let grid = (0..=count).map(|i| lo + (hi - lo) * i as f64 / count as f64);
        let mut points: Vec<(f64, i8)> = grid.filter(off_crossings).map(|s| (s, 0)).collect();
        for &c in &crossings {
            points.push((c, -1));
            points.push((c, 1));
        }
        points.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        points
    }

    /// The exterior's DOFs held at zero at shift s: its far node, and on a line the wires at
    /// and beyond its anchored ends (w = 0 at an anchor, as in the resting frame; beyond it there
    /// is no wire).
    fn held(&self, mesh: &Mesh, far: usize, shift: f64) -> Vec<usize> {
        let mut held: Vec<usize> = node_dofs(mesh, far).to_vec();
        if let Some((first, last)) = self.extent {
            for (node, &x) in mesh.nodes.iter().enumerate() {
                let line_x = x + shift;
                let [c, _, m, _] = node_dofs(mesh, node);
                if line_x < first - ANCHOR_TOLERANCE || line_x > last + ANCHOR_TOLERANCE {
                    held.extend(node_dofs(mesh, node));
                } else if line_x < first + ANCHOR_TOLERANCE || line_x > last - ANCHOR_TOLERANCE {
                    held.extend([c, m]);
                }
            }
        }
        held
    }

    /// Shifts in the table's range at which a support of the pattern sits on the end.
    fn crossings(&self, end: End) -> Vec<f64> {
        let zeta = match end {
            End::Trailing => self.domain.start(),
            End::Leading => self.domain.end(),
        };
        let (lo, hi) = self.shifts;
        let offsets = self.supports.pattern.iter().map(|p| p.offset);
        match self.supports.period {
            // x - s = zeta with x = j L + offset, s in [lo, hi).
            Some(l) => offsets
                .flat_map(|o| {
                    let s = (o - zeta).rem_euclid(l);
                    [s - l, s, s + l]
                })
                .filter(|&s| s >= lo && s <= hi)
                .collect(),
            None => offsets.map(|o| o - zeta).filter(|&s| s >= lo && s <= hi).collect(),
        }
    }
}

/// A node's four DOFs: carrier w, w', contact w, w'.
fn node_dofs(mesh: &Mesh, node: usize) -> [usize; 4] {
    let (c, m) = (mesh.displacement_dof(node, Wire::Carrier), mesh.displacement_dof(node, Wire::Contact));
    [c, c + 1, m, m + 1]
}

/// `S = K_II - K_IE K_EE^-1 K_EI` on the DOFs `local`, with the DOFs `held` at zero.
fn schur_complement(k: &BandedMatrix, held: &[usize], local: &[usize; 4]) -> Result<[f64; 16], ModelError> {
    let n = k.dim();
    let mut free = vec![true; n];
    let mut exterior = k.clone();
    for &d in held.iter().chain(local) {
        exterior.constrain(d, 1.0);
        free[d] = false;
    }
    let lu = BandedLu::factor(&exterior)
        .map_err(|source| ModelError::Factor { matrix: "condensed line beyond the domain end", source })?;
    let mut s = [0.0; 16];
    let mut x = vec![0.0; n];
    for (j, &dj) in local.iter().enumerate() {
        // x = K_EE^-1 (-K_EI e_j): column j off the local and held rows.
        for (r, xr) in x.iter_mut().enumerate() {
            *xr = if free[r] { -k.get(r, dj) } else { 0.0 };
        }
        lu.solve_in_place(&mut x);
        for (i, &di) in local.iter().enumerate() {
            let band = di.saturating_sub(k.lower())..(di + k.upper() + 1).min(n);
            let coupled: f64 = band.map(|r| k.get(di, r) * x[r]).sum();
            s[4 * i + j] = k.get(di, dj) + coupled;
        }
    }
    Ok(s)
}
