//! What a moving-frame simulation offers through [`Simulation`]: its outputs, description and
//! linear system.

use super::MovingSimulation;
use crate::mesh::{SparseVector, Wire};
use crate::simulation::{
    shared_simulation_methods, LinearSystem, ModelDescription, Observation, OutputWidths, Simulation,
};

/// The contact wire at a pantograph's contact point, as a rig sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactWireMotion {
    /// Height above the reference line (m).
    pub height: f64,
    /// Its first and second rates along the pantograph's path (m/s, m/s^2).
    pub velocity: f64,
    pub acceleration: f64,
}

impl MovingSimulation {
    /// The contact wire now where the prescribed force acts (the load point, or the external
    /// pantograph's contact point: what a rig reproduces). Allocates nothing.
    pub fn contact_wire_motion(&self) -> ContactWireMotion {
        self.contact_wire_motion_of(self.model.pantographs.driven)
    }

    /// The contact wire now at pantograph `j`'s contact point (0: the leading one), static sag
    /// plus dynamic displacement: the sag's rates along the path are `v w_s'` and `v^2 w_s''`,
    /// exact from the statics; the dynamic part's are the frame's time derivatives (zeta_j is
    /// fixed). Allocates nothing.
    pub fn contact_wire_motion_of(&self, j: usize) -> ContactWireMotion {
        let (g, st) = (&self.model.pantographs.points[j], &self.state.dynamics);
        let s = self.static_contact_wire_motion_of(j);
        ContactWireMotion {
            height: s.height + g.dot(&st.displacement),
            velocity: s.velocity + g.dot(&st.velocity),
            acceleration: s.acceleration + g.dot(&st.acceleration),
        }
    }

    /// The static sag's part of [`MovingSimulation::contact_wire_motion`] alone: what the line
    /// would show without the dynamics (m, m/s, m/s^2).
    pub fn static_contact_wire_motion(&self) -> ContactWireMotion {
        self.static_contact_wire_motion_of(self.model.pantographs.driven)
    }

    fn static_contact_wire_motion_of(&self, j: usize) -> ContactWireMotion {
        let m = &self.model;
        let x = m.pantograph_position(j, self.state.dynamics.time);
        let (sag, slope, curvature) = m.statics.profile(Wire::Contact, x);
        let (d, d_slope, d_curvature) = m.deviation(x);
        let v = m.load.speed;
        ContactWireMotion {
            height: sag + d,
            velocity: v * (slope + d_slope),
            acceleration: v * v * (curvature + d_curvature),
        }
    }
}

impl MovingSimulation {
    /// The force on the wire at the leading contact point (N): the leading pantograph's contact
    /// force, or the prescribed force where it acts there.
    pub fn leading_contact_force(&self) -> f64 {
        let (group, st) = (&self.model.pantographs, &self.state.dynamics);
        match st.pantographs.first() {
            // The leading pantograph is chained unless it is the driven one (chained is in order).
            Some(p) if !(group.force_driven() && group.driven == 0) => p.contact_force,
            _ => st.contact_force,
        }
    }
}

impl Simulation for MovingSimulation {
    shared_simulation_methods!(Moving);
    fn output_widths(&self) -> OutputWidths {
        let pantographs = self.model.pantographs.positions.len();
        OutputWidths { supports: 1, droppers: self.supports.dropper_capacity(), pantographs, sections: 1 }
    }
    fn observe_contact_point(&self, out: &mut Observation) {
        let m = &self.model;
        let st = &self.state.dynamics;
        // The leading pantograph's contact point (the load point without pantographs).
        let g = &m.pantographs.points[0];
        let x = m.load_position(st.time);
        out.time = st.time;
        out.pantograph_position = x;
        // zeta_p is fixed: the frame time derivatives are the rates along the load path.
        out.contact_point_displacement = g.dot(&st.displacement);
        out.contact_point_height = out.contact_point_displacement + m.static_contact_height(x);
        out.contact_point_velocity = g.dot(&st.velocity);
        out.contact_point_acceleration = g.dot(&st.acceleration);
        let motion = self.contact_wire_motion_of(0);
        out.contact_point_height_rate = motion.velocity;
        out.contact_point_height_acceleration = motion.acceleration;
        // Contact wire at the mast nearest the pantograph.
        let mast = m.nearest_mast(x) - m.load.speed * st.time;
        let mast = mast.clamp(m.mesh.start(), m.mesh.end());
        out.support_uplift[0] = m.mesh.displacement_at(m.mesh.locate(mast), Wire::Contact).dot(&st.displacement);
        out.nearest_support_uplift = out.support_uplift[0];
        let chains = st.pantographs.iter().map(|p| (p.contact_force, p.displacement[0]));
        let (force, head) = (&mut out.contact_force, &mut out.pantograph_head_displacement);
        m.pantographs.observe(st.contact_force, chains, force, head);
        // One section: its wire carries all of each pantograph's force.
        out.contact_force_by_section.copy_from_slice(&out.contact_force);
    }
    fn observe(&self, out: &mut Observation) {
        self.observe_contact_point(out);
        let (m, st, ring) = (&self.model, &self.state.dynamics, &self.state.ring);
        for i in 0..out.dropper_force.len() {
            match self.supports.droppers.get(i) {
                Some(d) => {
                    let slack = ring.slack[d.slot];
                    let e = d.law.elongation.dot(&st.displacement);
                    // The full (unfaded) tension of the dropper at that elongation.
                    let index = m.statics.dropper_index(d.id);
                    let f = d.law.stiffness / m.dropper_stiffness[index];
                    out.dropper_force[i] = if f > 0.0 { d.law.tension(e, slack) / f } else { f64::NAN };
                    out.dropper_slack[i] = if slack { 1.0 } else { 0.0 };
                    out.dropper_position[i] = d.position;
                }
                None => {
                    out.dropper_force[i] = f64::NAN;
                    out.dropper_slack[i] = f64::NAN;
                    out.dropper_position[i] = f64::NAN;
                }
            }
        }
    }
    fn linear_system(&self) -> LinearSystem {
        let m = &self.model;
        LinearSystem {
            mass: m.mass.clone(),
            damping: m.damping.clone(),
            stiffness: m.stiffness.clone(),
            constrained: m.constrained.clone(),
            scheme: m.stepping.scheme,
            time_step: m.stepping.time_step,
        }
    }
    fn couplings_at(&self, t: f64) -> (Vec<(SparseVector, f64)>, SparseVector) {
        let mut supports = self.supports.clone();
        let mut ring = self.state.ring.clone();
        supports.update(&self.model.mesh, t, &mut ring);
        let mut out: Vec<(SparseVector, f64)> = supports.springs.iter().map(|s| (s.g, s.stiffness)).collect();
        for d in &supports.droppers {
            if !ring.slack[d.slot] {
                out.push((d.law.elongation, d.law.stiffness));
            }
        }
        (out, *self.model.contact_point())
    }
    fn describe(&self) -> ModelDescription {
        let m = &self.model;
        // One span of the periodic line, or the whole line.
        let l = m.period.unwrap_or_else(|| m.mast_positions.last().copied().unwrap_or(m.span_length));
        let points = if m.period.is_some() { 120 } else { (l / m.mesh.element_length(0)).ceil() as usize };
        let positions: Vec<f64> = (0..=points).map(|k| l * k as f64 / points as f64).collect();
        ModelDescription {
            frame: "moving",
            dof: m.dof_count(),
            time_step: m.stepping.time_step,
            node_positions: m.mesh.nodes.clone(),
            mast_positions: if m.mast_positions.is_empty() { vec![0.0] } else { m.mast_positions.clone() },
            dropper_positions: m.dropper_positions.clone(),
            dropper_unstretched_length: m.statics.unstretched_length.clone(),
            static_dropper_force: m.statics.force.clone(),
            static_dropper_slack: m.statics.slack.iter().map(|&s| s as u8 as f64).collect(),
            static_carrier_displacement: positions.iter().map(|&x| m.statics.displacement(Wire::Carrier, x)).collect(),
            static_contact_displacement: positions.iter().map(|&x| m.statics.displacement(Wire::Contact, x)).collect(),
            static_positions: positions,
        }
    }
}
