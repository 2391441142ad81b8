//! The couplings of the supports now in the moving-frame domain ([`super::travelling`]): springs,
//! point masses and dampers with their moving-mass terms, droppers, and the fade that lets them
//! enter and leave the domain smoothly.

use crate::dropper::Dropper;
use crate::mesh::{SparseVector, DOFS_PER_NODE};

/// A spring coupling currently in the domain (mast or steady arm).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpringCoupling {
    /// Displacement vector at the support: w(zeta) = g . q.
    pub g: SparseVector,
    /// Faded stiffness (N/m).
    pub stiffness: f64,
}

/// A point mass or damper, fixed to the wire at a material point, currently in the domain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassCoupling {
    /// Displacement, slope and curvature vectors at the point.
    pub g: SparseVector,
    pub slope: SparseVector,
    pub curvature: SparseVector,
    /// Faded mass (kg).
    pub mass: f64,
    /// Faded damping to the ground (N s/m).
    pub damping: f64,
}

/// A material point's terms at speed v: `M += mass g g^T`, `C += g (damping g + damping_slope
/// g')^T`, `K += g (stiffness_slope g' + stiffness_curvature g'')^T`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MaterialTerms {
    pub mass: f64,
    pub damping: f64,
    pub damping_slope: f64,
    pub stiffness_slope: f64,
    pub stiffness_curvature: f64,
}

impl MassCoupling {
    /// The terms of the point's inertia m D^2/Dt^2 and damping c D/Dt at speed v.
    #[inline]
    pub fn terms(&self, speed: f64) -> MaterialTerms {
        MaterialTerms {
            mass: self.mass,
            damping: self.damping,
            damping_slope: -2.0 * speed * self.mass,
            stiffness_slope: -speed * self.damping,
            stiffness_curvature: speed * speed * self.mass,
        }
    }
}

/// One support's rank-one term `coefficient * u v^T` of the effective matrix
/// ([`Travelling::for_each_term`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SupportTerm {
    pub u: SparseVector,
    pub v: SparseVector,
    pub coefficient: f64,
    /// Index among the travelling droppers, for a dropper (its term vanishes while slack).
    pub dropper: Option<usize>,
}

/// A dropper currently in the domain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActiveDropper {
    /// Dropper law with faded stiffness and static forces.
    pub law: Dropper,
    /// Global dropper number along the line.
    pub id: i64,
    /// Ring slot of its state.
    pub slot: usize,
    /// Position along the line x (m).
    pub position: f64,
}

/// Smooth 0 -> 1 over `length` from either domain end (quintic smoothstep: C2 continuous, so the
/// stiffness and its first two derivatives in time enter without jumps).
pub fn fade(zeta: f64, start: f64, end: f64, length: f64) -> f64 {
    let d = (zeta - start).min(end - zeta);
    if d <= 0.0 {
        return 0.0;
    }
    if length <= 0.0 || d >= length {
        return 1.0;
    }
    let u = d / length;
    u * u * u * (10.0 - 15.0 * u + 6.0 * u * u)
}

/// Removes the constrained DOFs (the clamped domain ends) from every support's vectors.
/// Those DOFs are zero: a support's term on them would turn their identity rows into
/// coupled ones, and the clamped end would creep (a support faded in within one element of
/// the end drove the paper case's end displacement to 10 m after 1236 s). Exact: the
/// removed entries multiply values that are zero.
pub(super) fn exclude_constrained(
    constrained: &[usize],
    springs: &mut [SpringCoupling],
    masses: &mut [MassCoupling],
    droppers: &mut [ActiveDropper],
) {
    // Constrained DOFs sit at the end nodes: only supports reaching below the first
    // unconstrained DOF or above the last need the search.
    let (Some(&low), Some(&high)) = (constrained.iter().min(), constrained.iter().max()) else { return };
    let (below, above) = (low + DOFS_PER_NODE, high.saturating_sub(DOFS_PER_NODE));
    let clear = |g: &mut SparseVector| {
        let touches = g.dofs().iter().any(|&d| d < below || d > above);
        if touches {
            for k in 0..g.len {
                if constrained.contains(&g.dofs[k]) {
                    g.coef[k] = 0.0;
                }
            }
        }
    };
    for s in springs.iter_mut() {
        clear(&mut s.g);
    }
    for m in masses.iter_mut() {
        clear(&mut m.g);
        clear(&mut m.slope);
        clear(&mut m.curvature);
    }
    for d in droppers.iter_mut() {
        clear(&mut d.law.elongation);
    }
}
