//! Static equilibrium under gravity with one-sided droppers (docs/theory.md section 1, the static
//! sag); the dropper lengths come from the line's design ([`crate::design`]).
//!
//! Heights are measured from the reference line of each wire: the contact wire's reference is
//! height 0, the carrier's is the encumbrance. A dropper's length is
//! `l = encumbrance + (w_carrier - w_contact)(x) = encumbrance + g . Q` and its tension
//! `kd (l - l0)` while taut (`l > l0`), zero when slack. Its potential `kd/2 (l - l0)^2` gives
//! ```text
//! (K + sum_taut kd g g^T) Q = F_gravity + F_preload - sum_taut kd (encumbrance - l0) g
//! ```
//! solved repeatedly until the taut set is consistent with the solution (active-set iteration).

use crate::assemble::Structure;
use crate::design::{line_design, LineDesign};
use crate::error::ModelError;
use crate::linalg::BorderedLu;
use crate::mesh::{Mesh, Wire};
use crate::scenario::{load::GRAVITY, Catenary};
use crate::supports::dropper_clamp_share;

/// The static state of the catenary.
#[derive(Clone, Debug, PartialEq)]
pub struct StaticSolution {
    /// Static displacement Q_s from the reference lines (m, rad), (n_dofs), then the stitch
    /// wires' nodes (m), (n_stitch_nodes).
    pub displacement: Vec<f64>,
    /// Unstretched dropper lengths l0 (m), (n_droppers).
    pub unstretched_length: Vec<f64>,
    /// Dropper axial stiffness kd (N/m), (n_droppers).
    pub dropper_stiffness: Vec<f64>,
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

/// The section's structure, design and static equilibrium. A dropper's own mass is carried half
/// at each clamp; it depends on the designed length, so a line with massive droppers is designed
/// twice, the second time with the weights of the first design's droppers (which moves the
/// lengths by the weight over kd, ~1e-5 m: the masses do not need a third pass). Hard spots come
/// after the design: they sag the wire the droppers were cut for.
pub fn static_line(
    catenary: &Catenary,
    mesh: Mesh,
    gravity: bool,
) -> Result<(Structure, LineDesign, StaticSolution), ModelError> {
    let mut structure = Structure::assemble(catenary, mesh, gravity);
    let mut design = line_design(&structure, catenary)?;
    if catenary.droppers.mass_per_length > 0.0 {
        let g = if gravity { GRAVITY } else { 0.0 };
        let n = structure.dof_count();
        let droppers: Vec<(f64, usize, f64)> = structure
            .droppers
            .iter()
            .zip(&design.unstretched_length)
            .map(|(d, &l0)| (d.position, d.upper, dropper_clamp_share(catenary, l0)))
            .collect();
        for (x, upper, mass) in droppers {
            structure.add_point_mass(x, Wire::Contact, mass, g);
            // The upper clamp: on the messenger, or on a stitch wire's node.
            match upper.checked_sub(n) {
                Some(node) => structure.stitch.add_mass(node, mass, g),
                None => structure.add_point_mass(x, Wire::Carrier, mass, g),
            }
        }
        design = line_design(&structure, catenary)?;
    }
    // Hard spots are not part of the design: the droppers were cut for the line without them.
    if let Some(irregularity) = &catenary.irregularity {
        let g = if gravity { GRAVITY } else { 0.0 };
        let end = structure.mesh.end();
        for spot in irregularity.hard_spots.iter().filter(|h| h.position > 0.0 && h.position < end) {
            structure.add_point_mass(spot.position, Wire::Contact, spot.mass, g);
        }
    }
    let statics = solve_statics(&structure, catenary, &design)?;
    Ok((structure, design, statics))
}

/// Static equilibrium of the section under gravity and the design's preloads.
pub fn solve_statics(s: &Structure, catenary: &Catenary, design: &LineDesign) -> Result<StaticSolution, ModelError> {
    solve_statics_under(s, catenary, design, None)
}

/// Static equilibrium under gravity, the design's preloads and an `extra` load (N, (n_dofs)).
pub fn solve_statics_under(
    s: &Structure,
    catenary: &Catenary,
    design: &LineDesign,
    extra: Option<&[f64]>,
) -> Result<StaticSolution, ModelError> {
    let (unstretched, kd) = (&design.unstretched_length, &design.dropper_stiffness);
    // Stiffness in compression over kd per dropper: None for linear droppers, which never switch.
    let ratio: Vec<Option<f64>> = kd.iter().map(|&k| catenary.droppers.compression_ratio(k)).collect();
    // The wires' DOFs, then the stitch wires' nodes (the preloads act on the contact wire).
    let mut load = s.static_load();
    load.iter_mut().zip(&design.preload).for_each(|(l, p)| *l += p);
    if let Some(extra) = extra {
        load.iter_mut().zip(extra).for_each(|(l, e)| *l += e);
    }
    let n_d = s.droppers.len();
    let mut slack = vec![false; n_d];
    for iteration in 1..=MAX_STATIC_ITERATIONS {
        let mut k = s.static_stiffness();
        let mut f = load.clone();
        for (i, d) in s.droppers.iter().enumerate() {
            // Taut kd, compressed r kd (0: slack), both about the unstretched length.
            let stiffness = if slack[i] { kd[i] * ratio[i].unwrap_or(1.0) } else { kd[i] };
            if stiffness > 0.0 {
                let g = &d.elongation;
                k.add_outer(g.dofs(), g.coefs(), stiffness);
                g.scatter_add(-stiffness * (catenary.encumbrance - unstretched[i]), &mut f);
            }
        }
        s.zero_constrained(&mut f);
        let lu = BorderedLu::factor(&k).map_err(|source| ModelError::Factor { matrix: "static stiffness", source })?;
        lu.solve_in_place(&mut f);
        let q = f;
        let linear: Vec<f64> = s
            .droppers
            .iter()
            .enumerate()
            .map(|(i, d)| kd[i] * (catenary.encumbrance + d.elongation.dot(&q) - unstretched[i]))
            .collect();
        let new_slack: Vec<bool> = linear.iter().zip(&ratio).map(|(&t, r)| r.is_some() && t <= 0.0).collect();
        if new_slack == slack {
            let force = linear
                .iter()
                .zip(&slack)
                .zip(&ratio)
                .map(|((&t, &sl), r)| if sl { r.unwrap_or(1.0) * t } else { t })
                .collect();
            return Ok(StaticSolution {
                displacement: q,
                unstretched_length: unstretched.to_vec(),
                dropper_stiffness: kd.to_vec(),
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
