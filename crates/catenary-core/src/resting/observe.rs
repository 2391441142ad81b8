//! What a resting-frame simulation offers through [`Simulation`]: its outputs, description and
//! linear system.

use super::RestingSimulation;
use crate::mesh::{SparseVector, Wire};
use crate::simulation::{
    shared_simulation_methods, LinearSystem, ModelDescription, Observation, OutputWidths, Simulation,
};

impl RestingSimulation {
    /// The force on the wire at the leading contact point (N): the leading pantograph's contact
    /// force, or the prescribed force without pantographs.
    pub fn leading_contact_force(&self) -> f64 {
        self.state.dynamics.leading_contact_force()
    }
}

impl RestingSimulation {
    /// Each pantograph's contact force on each section's wire now (N), pantograph-major: the
    /// contacts' forces of the last step by the section they were on; `total` (each pantograph's
    /// force) on one section.
    fn observe_wire_shares(&self, out: &mut [f64], total: &[f64]) {
        let m = &self.model;
        if m.sections.sections.is_empty() {
            out.copy_from_slice(total);
            return;
        }
        let sections = m.sections.sections.len();
        out.fill(0.0);
        for j in 0..m.pantograph.len() {
            let x = m.pantograph_position(j, self.state.dynamics.time);
            for (w, (k, _)) in m.sections.at(x).take(2).enumerate() {
                out[j * sections + k] = self.state.wire_forces[2 * j + w];
            }
        }
    }
}

impl Simulation for RestingSimulation {
    shared_simulation_methods!(Resting);
    fn output_widths(&self) -> OutputWidths {
        OutputWidths {
            supports: self.model.structure.mast_nodes.len(),
            droppers: self.model.droppers.len(),
            pantographs: self.state.dynamics.pantographs.len().max(1),
            sections: self.model.sections.sections.len().max(1),
        }
    }
    fn observe_contact_point(&self, out: &mut Observation) {
        let m = &self.model;
        let (st, dynamics) = (&self.state, &self.state.dynamics);
        let mesh = m.mesh();
        let x = m.load_position(dynamics.time);
        // On tension sections, the wire the head meets: the lowest there, in the common frame.
        let (at, anchor_height) = m.observed_wire(x, &dynamics.displacement);
        let loc = if at == x { mesh.locate_from(st.load_element, x) } else { mesh.locate(at) };
        let g = mesh.displacement_at(loc, Wire::Contact);
        let slope = mesh.slope_at(loc, Wire::Contact);
        let curvature = mesh.curvature_at(loc, Wire::Contact);
        let v = m.load.speed;
        out.time = dynamics.time;
        out.pantograph_position = x;
        out.contact_point_displacement = g.dot(&dynamics.displacement);
        let (deviation, deviation_slope, deviation_curvature) = m.deviation(x);
        out.contact_point_height =
            anchor_height + out.contact_point_displacement + g.dot(&m.statics.displacement) + deviation;
        // Along the path x_p(t) = x0 + v t: d/dt w = w_t + v w', d2/dt2 w = w_tt + 2 v w_t' + v^2 w''.
        out.contact_point_velocity = g.dot(&dynamics.velocity) + v * slope.dot(&dynamics.displacement);
        out.contact_point_acceleration = g.dot(&dynamics.acceleration)
            + 2.0 * v * slope.dot(&dynamics.velocity)
            + v * v * curvature.dot(&dynamics.displacement);
        // The static shape's rates along the path (sag and irregularity): v w_s' and v^2 w_s''.
        out.contact_point_height_rate =
            out.contact_point_velocity + v * (slope.dot(&m.statics.displacement) + deviation_slope);
        out.contact_point_height_acceleration =
            out.contact_point_acceleration + v * v * (curvature.dot(&m.statics.displacement) + deviation_curvature);
        for (u, &node) in out.support_uplift.iter_mut().zip(&m.structure.mast_nodes) {
            *u = dynamics.displacement[mesh.displacement_dof(node, Wire::Contact)];
        }
        out.nearest_support_uplift = out.support_uplift[nearest(&m.structure.mast_positions, x)];
        dynamics.observe_pantographs(&mut out.contact_force, &mut out.pantograph_head_displacement);
        self.observe_wire_shares(&mut out.contact_force_by_section, &out.contact_force);
    }
    fn observe(&self, out: &mut Observation) {
        self.observe_contact_point(out);
        let m = &self.model;
        let (st, dynamics) = (&self.state, &self.state.dynamics);
        for (i, (d, &slack)) in m.droppers.iter().zip(&st.dropper_slack).enumerate() {
            out.dropper_force[i] = d.tension(d.elongation.dot(&dynamics.displacement), slack);
            out.dropper_slack[i] = if slack { 1.0 } else { 0.0 };
            out.dropper_position[i] = m.structure.droppers[i].position;
        }
    }
    fn linear_system(&self) -> LinearSystem {
        let m = &self.model;
        LinearSystem {
            mass: m.structure.mass.clone(),
            damping: m.structure.damping.clone(),
            stiffness: m.structure.stiffness.clone(),
            constrained: m.structure.constrained.clone(),
            scheme: m.stepping.scheme,
            time_step: m.stepping.time_step,
        }
    }
    fn couplings_at(&self, t: f64) -> (Vec<(SparseVector, f64)>, SparseVector) {
        let m = &self.model;
        let taut = m.droppers.iter().zip(&self.state.dropper_slack).filter(|(_, &s)| !s);
        let couplings = taut.map(|(d, _)| (d.elongation, d.stiffness)).collect();
        (couplings, m.load_vector(t, self.state.load_element, 1.0).0)
    }
    fn describe(&self) -> ModelDescription {
        let m = &self.model;
        let st = &m.statics;
        let mesh = m.mesh();
        let per_wire = |wire: Wire| -> Vec<f64> {
            (0..mesh.node_count()).map(|k| st.displacement[mesh.displacement_dof(k, wire)]).collect()
        };
        ModelDescription {
            frame: "resting",
            dof: m.dof_count(),
            time_step: m.stepping.time_step,
            node_positions: mesh.nodes.clone(),
            mast_positions: m.structure.mast_positions.clone(),
            dropper_positions: m.structure.droppers.iter().map(|d| d.position).collect(),
            dropper_unstretched_length: st.unstretched_length.clone(),
            static_dropper_force: st.dropper_force.clone(),
            static_dropper_slack: st.dropper_slack.iter().map(|&s| s as u8 as f64).collect(),
            static_positions: mesh.nodes.clone(),
            static_carrier_displacement: per_wire(Wire::Carrier),
            static_contact_displacement: per_wire(Wire::Contact),
        }
    }
}

/// Index of the position nearest `x` among the ascending, non-empty `positions`.
fn nearest(positions: &[f64], x: f64) -> usize {
    let i = positions.partition_point(|&p| p < x);
    match (i.checked_sub(1), positions.get(i)) {
        (Some(j), Some(&p)) if x - positions[j] <= p - x => j,
        (Some(j), None) => j,
        _ => i,
    }
}

#[cfg(test)]
mod tests {
    use super::nearest;

    #[test]
    fn nearest_mast() {
        let masts = [0.0, 65.0, 130.0];
        for (x, expected) in [(-5.0, 0), (30.0, 0), (34.0, 1), (65.0, 1), (129.0, 2), (500.0, 2)] {
            assert_eq!(nearest(&masts, x), expected, "x = {x}");
        }
    }
}
