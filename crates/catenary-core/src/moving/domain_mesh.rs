//! The moving-frame domain's mesh: uniform, or with coarser elements in the sponge layers
//! (`moving_frame.sponge_element_length`: long layers at the cost of short ones, docs/moving-frame.md
//! "Domain ends").

use super::sponge::SpongeDamping;
use crate::assemble;
use crate::linalg::BandedMatrix;
use crate::mesh::Mesh;
use crate::scenario::{Scenario, WireSpec};

/// The mesh and each element's nominal length (m): equal within the interior and within
/// each sponge, so that equal elements give bitwise-equal rows, which the compact products
/// store once (linalg/wire_band.rs; node differences vary in the last bits).
pub(super) fn mesh_and_lengths(scenario: &Scenario) -> (Mesh, Vec<f64>) {
    let domain = scenario.moving_domain().expect("validated: moving frame has its table");
    let spec = scenario.moving_frame.expect("validated: moving frame has its table");
    let h = scenario.mesh.target_element_length;
    let sponge_h = spec.sponge_element_length.unwrap_or(h);
    if sponge_h <= h || spec.sponge_length <= 0.0 {
        let elements = ((domain.length() / h) - 1e-9).ceil() as usize;
        let mesh = Mesh::uniform(domain.start, domain.end, elements);
        let nominal = domain.length() / elements as f64;
        return (mesh, vec![nominal; elements]);
    }
    let mut nodes = vec![domain.start];
    let mut lengths = Vec::new();
    for (a, b, target) in [
        (domain.start, domain.inner_start, sponge_h),
        (domain.inner_start, domain.inner_end, h),
        (domain.inner_end, domain.end, sponge_h),
    ] {
        let count = (((b - a) / target) - 1e-9).ceil().max(1.0) as usize;
        let nominal = (b - a) / count as f64;
        for k in 1..=count {
            nodes.push(if k == count { b } else { a + nominal * k as f64 });
            lengths.push(nominal);
        }
    }
    (Mesh { nodes }, lengths)
}

/// The domain's beam matrices M, C, K with the sponge profile, on the elements' nominal lengths.
pub(super) fn beam_matrices(scenario: &Scenario, mesh: &Mesh, lengths: &[f64]) -> [BandedMatrix; 3] {
    let spec = scenario.moving_frame.expect("validated: moving frame has its table");
    let domain = scenario.moving_domain().expect("validated: moving frame has its table");
    let sponge = |w: &WireSpec, e: usize| SpongeDamping {
        wire: w.damping,
        trailing_max: spec.trailing_sponge_damping,
        trailing_exponent: spec.trailing_sponge_exponent,
        leading_max: spec.leading_sponge_damping,
        leading_exponent: spec.leading_sponge_exponent,
        length: spec.sponge_length,
        inner_left: domain.inner_start,
        inner_right: domain.inner_end,
        variant: spec.sponge_variant,
        element_start: mesh.nodes[e],
    };
    assemble::beam_matrices(mesh, &scenario.catenary, scenario.load.speed, |e| lengths[e], sponge)
}
