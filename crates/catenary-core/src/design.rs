//! The line's design: unstretched dropper lengths that put the contact wire at its design height,
//! and the steady-arm preloads that hold it there at the supports (docs/theory.md section 1, the
//! pre-sag design).

use crate::assemble::Structure;
use crate::error::ModelError;
use crate::layout::DropperDesign;
use crate::linalg::{BandedLu, BandedMatrix, BorderedLu};
use crate::mesh::Wire;
use crate::scenario::{Catenary, DropperKind, SteadyArmPreload};

/// What the statics need besides the structure: every dropper's unstretched length and
/// stiffness, and the static loads the steady-arm preloads put on the contact wire.
#[derive(Clone, Debug, PartialEq)]
pub struct LineDesign {
    /// Unstretched dropper lengths l0 (m), (n_droppers of the section).
    pub unstretched_length: Vec<f64>,
    /// Dropper axial stiffness kd (N/m), (n_droppers of the section).
    pub dropper_stiffness: Vec<f64>,
    /// Steady-arm preload at each interior mast (N, upwards on the contact wire), (n_masts).
    pub steady_arm_preload: Vec<f64>,
    /// The preloads as a load vector (N), (n_dofs).
    pub preload: Vec<f64>,
}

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

/// Interior masts whose steady arm is preloaded to hold the design height (the section's end
/// masts are anchored).
fn preloaded_masts(s: &Structure, catenary: &Catenary) -> Vec<usize> {
    match catenary.steady_arm {
        Some(arm) if arm.preload == SteadyArmPreload::DesignHeight && arm.stiffness > 0.0 => {
            (1..s.mast_nodes.len().saturating_sub(1)).collect()
        }
        _ => Vec::new(),
    }
}

/// Unstretched dropper lengths that put the contact wire at its design heights at the droppers,
/// and the steady-arm preloads that hold it at its design height at the supports.
///
/// 1. Contact wire alone, held at the target heights at the droppers (and at 0 at the preloaded
///    steady arms): the reactions R_i are the dropper tensions (and the preloads).
/// 2. Carrier under its own weight and the R_i, on the masts: its heights.
/// 3. `l0_i = encumbrance + w_carrier(x_i) - y_target(x_i) - R_i / kd_i`; with kd = EA / l0,
///    `l0 = (encumbrance + w_carrier - y_target) / (1 + R / EA)`.
///
/// Every dropper of the section gets its own length, the end spans included (their droppers differ
/// from the interior ones because the anchored wire ends are held at height 0).
fn design(s: &Structure, catenary: &Catenary) -> Result<LineDesign, ModelError> {
    let mut prescribed: Vec<(usize, f64)> = s
        .droppers
        .iter()
        .zip(&s.layout.droppers)
        .map(|(d, site)| {
            let node = s.mesh.node_at(d.position).expect("resting mesh has a node at every dropper");
            let DropperDesign::TargetHeight(height) = site.design else { unreachable!("a designed line") };
            (s.mesh.displacement_dof(node, Wire::Contact), height)
        })
        .collect();
    let masts = preloaded_masts(s, catenary);
    prescribed.extend(
        masts.iter().map(|&m| {
            (s.mesh.displacement_dof(s.mast_nodes[m], Wire::Contact), s.layout.supports[m].contact_wire_height)
        }),
    );
    let (_, reactions) = solve_prescribed(&s.stiffness, &s.static_load()[..s.dof_count()], &prescribed)?;
    // K Q = F + R: R = K Q - F is the force the support puts on the contact wire, upwards, which
    // is the tension of the dropper that replaces the support.
    let tensions = &reactions[..s.droppers.len()];
    if catenary.droppers.kind != DropperKind::TwoSided {
        if let Some((i, t)) = tensions.iter().enumerate().find(|(_, &t)| t <= 0.0) {
            return Err(ModelError::Statics(format!(
                "catenary.droppers: dropper {i} at {:.3} m would have to push ({t:.3} N) to hold the design pre-sag",
                s.droppers[i].position
            )));
        }
    }
    // The messenger and the stitch wires under their weights and the dropper tensions at each
    // dropper's upper end.
    let mut load = s.static_load();
    for (d, &t) in s.droppers.iter().zip(tensions) {
        load[d.upper] -= t;
    }
    s.zero_constrained(&mut load);
    let lu = BorderedLu::factor(&s.static_stiffness())
        .map_err(|source| ModelError::Factor { matrix: "static stiffness", source })?;
    lu.solve_in_place(&mut load);
    let droppers = &catenary.droppers;
    let mut unstretched_length = Vec::with_capacity(s.droppers.len());
    let mut dropper_stiffness = Vec::with_capacity(s.droppers.len());
    for (i, d) in s.droppers.iter().enumerate() {
        let length = catenary.encumbrance + load[d.upper] - prescribed[i].1;
        let l0 = match (droppers.stiffness, droppers.axial_rigidity) {
            (Some(kd), _) => length - tensions[i] / kd,
            (None, Some(ea)) => length / (1.0 + tensions[i] / ea),
            (None, None) => unreachable!("validated: stiffness or axial_rigidity"),
        };
        unstretched_length.push(l0);
        dropper_stiffness.push(droppers.stiffness_at_length(l0));
    }
    let mut steady_arm_preload = vec![0.0; s.mast_nodes.len()];
    let mut preload = vec![0.0; s.dof_count()];
    for (k, &m) in masts.iter().enumerate() {
        let force = reactions[s.droppers.len() + k];
        steady_arm_preload[m] = force;
        preload[s.mesh.displacement_dof(s.mast_nodes[m], Wire::Contact)] += force;
    }
    Ok(LineDesign { unstretched_length, dropper_stiffness, steady_arm_preload, preload })
}

/// The section's design: lengths given, or designed from target heights.
pub fn line_design(s: &Structure, catenary: &Catenary) -> Result<LineDesign, ModelError> {
    if s.layout.designed() {
        return design(s, catenary);
    }
    let unstretched_length: Vec<f64> = s
        .layout
        .droppers
        .iter()
        .map(|d| match d.design {
            DropperDesign::Length(l0) => l0,
            DropperDesign::TargetHeight(_) => unreachable!("validated: one design for the whole line"),
        })
        .collect();
    let dropper_stiffness = unstretched_length.iter().map(|&l0| catenary.droppers.stiffness_at_length(l0)).collect();
    Ok(LineDesign {
        unstretched_length,
        dropper_stiffness,
        steady_arm_preload: vec![0.0; s.mast_nodes.len()],
        preload: vec![0.0; s.dof_count()],
    })
}
