//! Lumped-mass pantograph: a chain of stages from the head down to the roof (EN 50318's two-mass
//! model is the two-stage case), integrated with the catenary's Newmark / generalized-alpha scheme.
//!
//! Coordinates `y` are the stages' upward displacements from the static configuration, in which
//! every spring of the chain carries the constant uplift `F_u` (static + aerodynamic at the
//! scenario's speed) and the head pushes the wire with `F_u`. Because `F_u` is constant, where it is
//! applied along the chain does not matter: relative to the static configuration,
//! ```text
//! M_p y'' + C_p y' + K_p y = e_head (F_u - F_c)
//! ```
//! with `M_p` diagonal and `C_p`, `K_p` the chain's tridiagonal matrices, and `F_c` the contact force
//! ([`contact`]). The contact force is treated as an internal force of the coupled system (it
//! enters generalized-alpha's f_int), so the coupled step is the same scheme as one big system.
//!
//! A prescribed head ([`HeadDrive::Prescribed`], co-simulation with a pantograph simulated
//! elsewhere) replaces the chain by the head displacement and velocity commanded for the end of
//! each step: its free acceleration and its compliance are zero, so the contact solve sees a head
//! that does not yield, at the commanded position, and the contact force is the same penalty force.

pub mod contact;

use crate::integrate::{AlphaHistory, Newmark};
use crate::linalg::{BandedLu, BandedMatrix, FactorError};
use crate::scenario::{HeadDrive, PantographSpec};

/// Everything fixed about one pantograph's design.
#[derive(Clone, Debug)]
pub struct PantographModel {
    /// Diagonal mass (kg), tridiagonal damping (N s/m) and stiffness (N/m) of the chain, head first.
    pub(crate) mass: BandedMatrix,
    pub(crate) damping: BandedMatrix,
    pub(crate) stiffness: BandedMatrix,
    /// Constant upward force the chain pushes the head with, F_u (N).
    pub(crate) uplift: f64,
    /// Penalty stiffness of the contact, k_c (N/m).
    pub(crate) contact_stiffness: f64,
    /// What moves the head: the chain, or the command of [`PantographState::command_head`].
    pub(crate) head: HeadDrive,
    effective: BandedLu,
    /// A_p^-1 e_head: the chain's acceleration per newton of contact force (1/kg), (n_stages).
    head_response: Vec<f64>,
}

/// The evolving state of one pantograph. Serialised without its step scratch (predictors and
/// the free acceleration, rewritten by every [`PantographState::predict`]).
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct PantographState {
    /// Stage displacements from the static configuration, velocities, accelerations (m, m/s,
    /// m/s^2), head first, (n_stages).
    pub(crate) displacement: Vec<f64>,
    pub(crate) velocity: Vec<f64>,
    pub(crate) acceleration: Vec<f64>,
    /// Contact force on the head, pushing the wire up (N), from the last step.
    pub(crate) contact_force: f64,
    /// Head position, in the wire-height coordinate, at which the contact spring is unloaded, minus
    /// the head displacement: penetration = y_head + contact_offset - wire height (m).
    pub(crate) contact_offset: f64,
    /// Commanded head displacement (m) and velocity (m/s) at the end of the coming step, for a
    /// prescribed head ([`HeadDrive::Prescribed`]); unused with the chain.
    pub(crate) head_command: [f64; 2],
    #[serde(skip)]
    u_pred: Vec<f64>,
    #[serde(skip)]
    v_pred: Vec<f64>,
    #[serde(skip)]
    known: Vec<f64>,
    /// A_p^-1 (known - (1-af)(C v* + K y*)): the chain's acceleration without contact (m/s^2).
    #[serde(skip)]
    free_acceleration: Vec<f64>,
    history: AlphaHistory,
}

impl PantographModel {
    /// The chain of `spec` integrated with `scheme` at step `dt` (s), at travel speed `speed` (m/s).
    pub fn build(spec: &PantographSpec, scheme: &Newmark, dt: f64, speed: f64) -> Result<Self, FactorError> {
        let n = spec.stages.len();
        let mut mass = BandedMatrix::zeros(n, 1, 1);
        let mut damping = mass.clone();
        let mut stiffness = mass.clone();
        for (i, stage) in spec.stages.iter().enumerate() {
            mass.add(i, i, stage.mass);
            // Stage i's spring and damper connect it to stage i + 1, the last one to the roof.
            for (matrix, coef) in [(&mut damping, stage.damping), (&mut stiffness, stage.stiffness)] {
                matrix.add(i, i, coef);
                if i + 1 < n {
                    matrix.add(i + 1, i + 1, coef);
                    matrix.add(i, i + 1, -coef);
                    matrix.add(i + 1, i, -coef);
                }
            }
        }
        let (cm, cc, ck) = scheme.effective_coefficients(dt);
        let mut a = mass.clone();
        a.set_linear_combination(&[(cm, &mass), (cc, &damping), (ck, &stiffness)]);
        let effective = BandedLu::factor(&a)?;
        let mut head_response = vec![0.0; n];
        head_response[0] = 1.0;
        effective.solve_in_place(&mut head_response);
        Ok(PantographModel {
            mass,
            damping,
            stiffness,
            uplift: spec.total_uplift(speed),
            contact_stiffness: spec.contact_stiffness,
            head: spec.head,
            effective,
            head_response,
        })
    }

    /// The designs of the scenario's pantographs `which` (0: the leading one) with its
    /// integrator, in that order; none without a `[pantograph]`.
    pub fn for_scenario(
        scenario: &crate::Scenario,
        which: impl Iterator<Item = usize>,
    ) -> Result<Vec<Self>, crate::ModelError> {
        let Some(spec) = &scenario.pantograph else { return Ok(vec![]) };
        let (scheme, dt) = (scenario.integrator.newmark(), scenario.integrator.time_step);
        which
            .map(|j| {
                Self::build(&spec.design(j), &scheme, dt, scenario.load.speed)
                    .map_err(|source| crate::ModelError::Factor { matrix: "pantograph effective matrix", source })
            })
            .collect()
    }

    pub fn stage_count(&self) -> usize {
        self.mass.dim()
    }

    /// Diagonal mass (kg), tridiagonal damping (N s/m) and stiffness (N/m) of the chain, head first.
    pub fn mass(&self) -> &BandedMatrix {
        &self.mass
    }
    pub fn damping(&self) -> &BandedMatrix {
        &self.damping
    }
    pub fn stiffness(&self) -> &BandedMatrix {
        &self.stiffness
    }
    /// Constant upward force the chain pushes the head with, F_u (N).
    pub fn uplift(&self) -> f64 {
        self.uplift
    }
    /// Penalty stiffness of the contact, k_c (N/m).
    pub fn contact_stiffness(&self) -> f64 {
        self.contact_stiffness
    }

    /// What moves the head.
    pub fn head(&self) -> HeadDrive {
        self.head
    }

    /// Head acceleration per newton of contact force in the step's solve, (A_p^-1)_head,head
    /// (1/kg); zero for a prescribed head, which does not yield.
    pub fn head_compliance(&self) -> f64 {
        match self.head {
            HeadDrive::Chain => self.head_response[0],
            HeadDrive::Prescribed => 0.0,
        }
    }

    /// A pantograph at rest in its static configuration, pressing with `F_u` on a wire whose static
    /// height at the head is `wire_height` (m).
    pub fn at_rest(&self, wire_height: f64) -> PantographState {
        let n = self.stage_count();
        // f_int,0 = K y0 + e_head F_c0 = e_head F_u and M a0 = 0 (equilibrium).
        let mut internal = vec![0.0; n];
        internal[0] = self.uplift;
        PantographState {
            displacement: vec![0.0; n],
            velocity: vec![0.0; n],
            acceleration: vec![0.0; n],
            contact_force: self.uplift,
            contact_offset: wire_height + self.uplift / self.contact_stiffness,
            head_command: [0.0; 2],
            u_pred: vec![0.0; n],
            v_pred: vec![0.0; n],
            known: vec![0.0; n],
            free_acceleration: vec![0.0; n],
            history: AlphaHistory { mass_acceleration: vec![0.0; n], internal_force: internal },
        }
    }
}

/// Equal carried states (the step scratch is not compared).
impl PartialEq for PantographState {
    fn eq(&self, other: &Self) -> bool {
        self.displacement == other.displacement
            && self.velocity == other.velocity
            && self.acceleration == other.acceleration
            && self.contact_force == other.contact_force
            && self.contact_offset == other.contact_offset
            && self.head_command == other.head_command
            && self.history == other.history
    }
}

impl PantographState {
    /// Stages of the chain.
    pub fn stage_count(&self) -> usize {
        self.displacement.len()
    }

    /// Stage displacements from the static configuration (m), velocities (m/s), accelerations
    /// (m/s^2), head first.
    pub fn displacement(&self) -> &[f64] {
        &self.displacement
    }
    pub fn velocity(&self) -> &[f64] {
        &self.velocity
    }
    pub fn acceleration(&self) -> &[f64] {
        &self.acceleration
    }
    /// The head's displacement (m) and velocity (m/s).
    pub fn head_displacement(&self) -> f64 {
        self.displacement[0]
    }
    pub fn head_velocity(&self) -> f64 {
        self.velocity[0]
    }
    /// Contact force on the head, pushing the wire up (N), from the last step.
    pub fn contact_force(&self) -> f64 {
        self.contact_force
    }

    /// This state with the head moving at `velocity` (m/s, upwards): a drop or strike test.
    pub fn with_head_velocity(mut self, velocity: f64) -> Self {
        self.velocity[0] = velocity;
        self
    }

    /// Lengths of the chain's generalized-alpha history (M a, f_int).
    pub(crate) fn history_lens(&self) -> (usize, usize) {
        (self.history.mass_acceleration.len(), self.history.internal_force.len())
    }

    /// Copies the carried state of `other` (same chain) into `self`, without allocating.
    pub(crate) fn copy_from(&mut self, other: &PantographState) {
        self.displacement.copy_from_slice(&other.displacement);
        self.velocity.copy_from_slice(&other.velocity);
        self.acceleration.copy_from_slice(&other.acceleration);
        self.contact_force = other.contact_force;
        self.contact_offset = other.contact_offset;
        self.head_command = other.head_command;
        self.history.copy_from(&other.history);
    }

    /// Commands a prescribed head ([`HeadDrive::Prescribed`]) to `displacement` (m, upwards from
    /// the static configuration) and `velocity` (m/s) at the end of the coming step. No effect on
    /// a head moved by its chain.
    pub fn command_head(&mut self, displacement: f64, velocity: f64) {
        self.head_command = [displacement, velocity];
    }

    /// Predictor and the chain's free acceleration (without the coming contact force); for a
    /// prescribed head, the commanded end-of-step head with zero free acceleration.
    pub fn predict(&mut self, model: &PantographModel, scheme: &Newmark, dt: f64) {
        if model.head == HeadDrive::Prescribed {
            self.u_pred[0] = self.head_command[0];
            self.v_pred[0] = self.head_command[1];
            self.free_acceleration[0] = 0.0;
            return;
        }
        scheme.predict(dt, &self.displacement, &self.velocity, &self.acceleration, &mut self.u_pred, &mut self.v_pred);
        // The uplift is constant: (1-af) F_u + af F_u = F_u.
        self.known.fill(0.0);
        self.known[0] = model.uplift;
        self.history.subtract_old(scheme, &mut self.known);
        self.free_acceleration.copy_from_slice(&self.known);
        let w = scheme.new_force_weight();
        model.damping.mul_vec_scaled_add(-w, &self.v_pred, 1.0, &mut self.free_acceleration);
        model.stiffness.mul_vec_scaled_add(-w, &self.u_pred, 1.0, &mut self.free_acceleration);
        model.effective.solve_in_place(&mut self.free_acceleration);
    }

    /// Predicted head displacement y*_head and free head acceleration (m, m/s^2).
    pub fn predicted_head(&self) -> (f64, f64) {
        (self.u_pred[0], self.free_acceleration[0])
    }

    /// Corrector with the step's contact force `force` (N); returns max |y| (m) for divergence checks.
    pub fn correct(&mut self, model: &PantographModel, scheme: &Newmark, dt: f64, force: f64) -> f64 {
        if model.head == HeadDrive::Prescribed {
            // The head is where it was commanded; its acceleration is not modelled here.
            self.displacement[0] = self.u_pred[0];
            self.velocity[0] = self.v_pred[0];
            self.acceleration[0] = 0.0;
            self.contact_force = force;
            return self.displacement[0].abs();
        }
        let w = scheme.new_force_weight();
        for i in 0..self.acceleration.len() {
            self.acceleration[i] = self.free_acceleration[i] - w * force * model.head_response[i];
        }
        let largest = scheme.correct(
            dt,
            &self.u_pred,
            &self.v_pred,
            &self.acceleration,
            &mut self.displacement,
            &mut self.velocity,
        );
        self.history.advance(scheme, &model.mass, &self.known, &self.acceleration);
        self.contact_force = force;
        largest
    }

    /// One step against a rigid wire at height `wire_height` (m) at the new time: the contact force
    /// is `k_c max(0, penetration)` at the end of the step (the Schur complement of [`contact`] with
    /// an immovable wire). Returns max |y| (m). For pantograph studies and virtual test rigs.
    pub fn step_on_rigid_wire(&mut self, model: &PantographModel, scheme: &Newmark, dt: f64, wire_height: f64) -> f64 {
        self.predict(model, scheme, dt);
        let du_da = scheme.displacement_coefficient(dt);
        let (y_head, a_head) = self.predicted_head();
        let b = y_head + self.contact_offset - wire_height + du_da * a_head;
        let compliance = 1.0 / model.contact_stiffness + scheme.new_force_weight() * du_da * model.head_compliance();
        self.correct(model, scheme, dt, (b / compliance).max(0.0))
    }

    /// Penetration of the head into a wire at `wire_height` (m): positive in contact (m).
    pub fn penetration(&self, wire_height: f64) -> f64 {
        self.displacement[0] + self.contact_offset - wire_height
    }

    /// Kinetic energy of the chain, 1/2 v^T M v (J).
    pub fn kinetic_energy(&self, model: &PantographModel) -> f64 {
        (0..self.velocity.len()).map(|i| 0.5 * model.mass.get(i, i) * self.velocity[i] * self.velocity[i]).sum()
    }

    /// Strain energy of the chain's springs relative to the static configuration, 1/2 y^T K y (J)
    /// (allocates; for tests and analysis).
    pub fn strain_energy(&self, model: &PantographModel) -> f64 {
        let n = self.displacement.len();
        let mut ky = vec![0.0; n];
        model.stiffness.mul_vec(&self.displacement, &mut ky);
        0.5 * ky.iter().zip(&self.displacement).map(|(a, b)| a * b).sum::<f64>()
    }

    /// Power dissipated in the chain's dampers, v^T C v (W) (allocates; for tests and analysis).
    pub fn damping_power(&self, model: &PantographModel) -> f64 {
        let n = self.velocity.len();
        let mut cv = vec![0.0; n];
        model.damping.mul_vec(&self.velocity, &mut cv);
        cv.iter().zip(&self.velocity).map(|(a, b)| a * b).sum()
    }
}
