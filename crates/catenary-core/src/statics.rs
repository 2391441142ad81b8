//! Static equilibrium under gravity with one-sided droppers, and dropper lengths from a target
//! contact-wire pre-sag (docs/theory.md section 1, the static sag and the pre-sag design).
//!
//! Heights are measured from the reference line of each wire: the contact wire's reference is
//! height 0, the carrier's is the encumbrance. A dropper's length is
//! `l = encumbrance + (w_carrier - w_contact)(x) = encumbrance + g . Q` and its tension
//! `kd (l - l0)` while taut (`l > l0`), zero when slack. Its potential `kd/2 (l - l0)^2` gives
//! ```text
//! (K + sum_taut kd g g^T) Q = F_gravity - sum_taut kd (encumbrance - l0) g
//! ```
//! solved repeatedly until the taut set is consistent with the solution (active-set iteration).

use crate::assemble::Structure;
use crate::error::ModelError;
use crate::linalg::{BandedLu, BandedMatrix};
use crate::mesh::Wire;
use crate::scenario::{Catenary, DropperKind};

/// The static state of the catenary.
#[derive(Clone, Debug, PartialEq)]
pub struct StaticSolution {
    /// Static displacement Q_s from the reference lines (m, rad), (n_dofs).
    pub displacement: Vec<f64>,
    /// Unstretched dropper lengths l0 (m), (n_droppers).
    pub unstretched_length: Vec<f64>,
    /// Dropper tension (N; negative is compression, possible only for two-sided droppers), (n_droppers).
    pub dropper_force: Vec<f64>,
    /// `kd (l - l0)`, the force the dropper would carry as a linear spring (N), (n_droppers).
    pub dropper_linear_force: Vec<f64>,
    /// Slack droppers, (n_droppers).
    pub dropper_slack: Vec<bool>,
    /// Active-set iterations used.
    pub iterations: usize,
}

const MAX_STATIC_ITERATIONS: usize = 200;

fn factor(matrix: &BandedMatrix) -> Result<BandedLu, ModelError> {
    BandedLu::factor(matrix).map_err(|source| ModelError::Factor { matrix: "static stiffness", source })
}

/// Solves K Q = F with `prescribed` displacement DOFs (dof, value), eliminating them symmetrically.
/// Returns Q and the reactions `(K Q - F)` at the prescribed DOFs.
fn solve_prescribed(
    k: &BandedMatrix,
    f: &[f64],
    prescribed: &[(usize, f64)],
) -> Result<(Vec<f64>, Vec<f64>), ModelError> {
    let mut kc = k.clone();
    let mut rhs = f.to_vec();
    let mut imposed = vec![0.0; f.len()];
    for &(d, v) in prescribed {
        imposed[d] = v;
    }
    // rhs -= K * imposed, then identity rows with the imposed values.
    let mut k_imposed = vec![0.0; f.len()];
    k.mul_vec(&imposed, &mut k_imposed);
    for (r, ki) in rhs.iter_mut().zip(&k_imposed) {
        *r -= ki;
    }
    for &(d, v) in prescribed {
        kc.constrain(d, 1.0);
        rhs[d] = v;
    }
    let lu = factor(&kc)?;
    lu.solve_in_place(&mut rhs);
    let mut kq = vec![0.0; f.len()];
    k.mul_vec(&rhs, &mut kq);
    let reactions = prescribed.iter().map(|&(d, _)| kq[d] - f[d]).collect();
    Ok((rhs, reactions))
}

/// Target contact-wire height at x (m): a parabola through 0 at the masts, `-pre_sag` mid-span.
pub fn pre_sag_height(catenary: &Catenary, pre_sag: f64, x: f64) -> f64 {
    let l = catenary.span_length;
    let s = x.rem_euclid(l);
    -pre_sag * 4.0 * s * (l - s) / (l * l)
}

/// Unstretched dropper lengths that put the contact wire at the pre-sag heights at the droppers.
///
/// 1. Contact wire alone, held at the target heights at the droppers: the reactions R_i are the
///    dropper tensions. 2. Carrier under its own weight and the R_i, on the masts: its heights.
/// 3. `l0_i = encumbrance + w_carrier(x_i) - y_target(x_i) - R_i / kd`.
///
/// Every dropper of the section gets its own length, the end spans included (their droppers differ
/// from the interior ones because the anchored wire ends are held at height 0).
pub fn design_dropper_lengths(s: &Structure, catenary: &Catenary, pre_sag: f64) -> Result<Vec<f64>, ModelError> {
    let prescribed: Vec<(usize, f64)> = s
        .droppers
        .iter()
        .map(|d| {
            let node = s.mesh.node_at(d.position).expect("resting mesh has a node at every dropper");
            (s.mesh.displacement_dof(node, Wire::Contact), pre_sag_height(catenary, pre_sag, d.position))
        })
        .collect();
    let (_, tensions) = solve_prescribed(&s.stiffness, &s.gravity_load, &prescribed)?;
    // K Q = F + R: R = K Q - F is the force the support puts on the contact wire, upwards, which
    // is the tension of the dropper that replaces the support.
    if catenary.droppers.kind == DropperKind::OneSided {
        if let Some((i, t)) = tensions.iter().enumerate().find(|(_, &t)| t <= 0.0) {
            return Err(ModelError::Statics(format!(
                "catenary.droppers.pre_sag: dropper {i} at {:.3} m would have to push ({t:.3} N) to hold that pre-sag",
                s.droppers[i].position
            )));
        }
    }
    let mut load = s.gravity_load.clone();
    for (d, &t) in s.droppers.iter().zip(&tensions) {
        let node = s.mesh.node_at(d.position).expect("node at dropper");
        load[s.mesh.displacement_dof(node, Wire::Carrier)] -= t;
    }
    s.zero_constrained(&mut load);
    let lu = factor(&s.stiffness)?;
    lu.solve_in_place(&mut load);
    let kd = catenary.droppers.stiffness;
    Ok(s.droppers
        .iter()
        .enumerate()
        .map(|(i, d)| {
            let node = s.mesh.node_at(d.position).expect("node at dropper");
            catenary.encumbrance + load[s.mesh.displacement_dof(node, Wire::Carrier)]
                - prescribed[i].1
                - tensions[i] / kd
        })
        .collect())
}

/// Unstretched lengths of every dropper of the section: given per span, or designed from pre-sag.
pub fn dropper_lengths(s: &Structure, catenary: &Catenary) -> Result<Vec<f64>, ModelError> {
    match (&catenary.droppers.unstretched_lengths, catenary.droppers.pre_sag) {
        (Some(per_span), _) => Ok((0..catenary.section_spans()).flat_map(|_| per_span.iter().copied()).collect()),
        (None, Some(pre_sag)) => design_dropper_lengths(s, catenary, pre_sag),
        (None, None) => unreachable!("validated: lengths or pre-sag"),
    }
}

/// Static equilibrium of the section with the given unstretched dropper lengths.
pub fn solve_statics(s: &Structure, catenary: &Catenary, unstretched: &[f64]) -> Result<StaticSolution, ModelError> {
    solve_statics_under(s, catenary, unstretched, &s.gravity_load)
}

/// Static equilibrium under `load` (N; gravity plus any applied force, (n_dofs)), with the given
/// unstretched dropper lengths.
pub fn solve_statics_under(
    s: &Structure,
    catenary: &Catenary,
    unstretched: &[f64],
    load: &[f64],
) -> Result<StaticSolution, ModelError> {
    let kd = catenary.droppers.stiffness;
    let one_sided = catenary.droppers.kind == DropperKind::OneSided;
    let n_d = s.droppers.len();
    let mut slack = vec![false; n_d];
    for iteration in 1..=MAX_STATIC_ITERATIONS {
        let mut k = s.stiffness.clone();
        let mut f = load.to_vec();
        for (i, d) in s.droppers.iter().enumerate() {
            if !slack[i] {
                let g = &d.elongation;
                k.add_outer(g.dofs(), g.coefs(), g.dofs(), g.coefs(), kd);
                g.scatter_add(-kd * (catenary.encumbrance - unstretched[i]), &mut f);
            }
        }
        s.zero_constrained(&mut f);
        let lu = factor(&k)?;
        lu.solve_in_place(&mut f);
        let q = f;
        let linear: Vec<f64> = s
            .droppers
            .iter()
            .zip(unstretched)
            .map(|(d, &l0)| kd * (catenary.encumbrance + d.elongation.dot(&q) - l0))
            .collect();
        let new_slack: Vec<bool> = linear.iter().map(|&t| one_sided && t <= 0.0).collect();
        if new_slack == slack {
            let force = linear.iter().zip(&slack).map(|(&t, &sl)| if sl { 0.0 } else { t }).collect();
            return Ok(StaticSolution {
                displacement: q,
                unstretched_length: unstretched.to_vec(),
                dropper_force: force,
                dropper_linear_force: linear,
                dropper_slack: slack,
                iterations: iteration,
            });
        }
        slack = new_slack;
    }
    Err(ModelError::Statics(format!("the slack-dropper set did not settle in {MAX_STATIC_ITERATIONS} iterations")))
}
