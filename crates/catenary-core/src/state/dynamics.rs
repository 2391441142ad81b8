//! The part of the carried state both frames share: the catenary's Newmark triple and
//! generalized-alpha history, the pantographs' states, the prescribed force and the counters.

use super::StateError;
use crate::integrate::active_set::ActiveSetStatistics;
use crate::integrate::{nan_max, AlphaHistory, Newmark};
use crate::pantograph::contact::{self, Contacts};
use crate::pantograph::{PantographModel, PantographState};

/// The catenary's and pantographs' dynamic state after `step` steps.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Dynamics {
    /// Steps taken.
    pub(crate) step: u64,
    /// Time t (s).
    pub(crate) time: f64,
    /// Dynamic displacement, velocity, acceleration about the static sag (m, m/s, m/s^2 for
    /// displacement DOFs; rad, rad/s, rad/s^2 for rotations), (n_dofs).
    pub(crate) displacement: Vec<f64>,
    pub(crate) velocity: Vec<f64>,
    pub(crate) acceleration: Vec<f64>,
    /// What generalized-alpha carries: M a_n and f_int,n (N), (n_dofs).
    pub(crate) history: AlphaHistory,
    /// One per pantograph, leading first (empty with a prescribed force).
    pub(crate) pantographs: Vec<PantographState>,
    /// Prescribed upward force at the contact point for the coming steps (N); unused with a
    /// pantograph.
    pub(crate) contact_force: f64,
    /// Counters of the active-set iterations so far.
    pub(crate) statistics: ActiveSetStatistics,
}

impl Dynamics {
    /// At rest: zero displacement and velocity, acceleration `a0`, the given history and
    /// pantographs.
    pub(crate) fn at_rest(
        acceleration: Vec<f64>,
        history: AlphaHistory,
        pantographs: Vec<PantographState>,
        contact_force: f64,
    ) -> Self {
        let n = acceleration.len();
        Dynamics {
            step: 0,
            time: 0.0,
            displacement: vec![0.0; n],
            velocity: vec![0.0; n],
            acceleration,
            history,
            pantographs,
            contact_force,
            statistics: ActiveSetStatistics::default(),
        }
    }

    /// Steps taken.
    /// Zeroes the DOFs `range` (a stitch-wire slot a new stitch wire takes) in the state and the
    /// history.
    pub(crate) fn clear(&mut self, range: std::ops::Range<usize>) {
        for v in [
            &mut self.displacement,
            &mut self.velocity,
            &mut self.acceleration,
            &mut self.history.mass_acceleration,
            &mut self.history.internal_force,
        ] {
            v[range.clone()].fill(0.0);
        }
    }

    pub fn step(&self) -> u64 {
        self.step
    }
    /// Time t (s).
    pub fn time(&self) -> f64 {
        self.time
    }
    /// Dynamic displacement about the static sag (m; rad for rotations), (n_dofs).
    pub fn displacement(&self) -> &[f64] {
        &self.displacement
    }
    /// Dynamic velocity (m/s; rad/s), (n_dofs).
    pub fn velocity(&self) -> &[f64] {
        &self.velocity
    }
    /// Dynamic acceleration (m/s^2; rad/s^2), (n_dofs).
    pub fn acceleration(&self) -> &[f64] {
        &self.acceleration
    }
    /// The pantographs' states, leading first (empty with a prescribed force).
    pub fn pantographs(&self) -> &[PantographState] {
        &self.pantographs
    }
    /// Prescribed upward force for the coming steps (N).
    pub fn prescribed_force(&self) -> f64 {
        self.contact_force
    }
    /// Counters of the active-set iterations so far.
    pub fn statistics(&self) -> ActiveSetStatistics {
        self.statistics
    }

    /// Newmark's predictor of the catenary into `u_pred`, `v_pred` (m, m/s), and of every
    /// pantograph (with their free accelerations).
    pub(crate) fn predict(
        &mut self,
        scheme: &Newmark,
        dt: f64,
        u_pred: &mut [f64],
        v_pred: &mut [f64],
        pantographs: &[PantographModel],
    ) {
        scheme.predict(dt, &self.displacement, &self.velocity, &self.acceleration, u_pred, v_pred);
        contact::predict(pantographs, &mut self.pantographs, scheme, dt);
    }

    /// The corrector of a solved step `step`: the new acceleration is swapped in from `solved`
    /// (which takes the old one's buffer), then displacement, velocity, the pantographs with the
    /// step's contact forces, and the generalized-alpha history (with the step's known forces and
    /// mass product). Returns the largest |displacement| (m) for the divergence check.
    #[allow(clippy::too_many_arguments)] // the predictors, the solve and the coupling of one step
    pub(crate) fn correct(
        &mut self,
        scheme: &Newmark,
        dt: f64,
        step: u64,
        (u_pred, v_pred): (&[f64], &[f64]),
        solved: &mut Vec<f64>,
        coupling: Option<(&Contacts, &[PantographModel])>,
        mass_product: impl FnOnce(&[f64], &mut [f64]),
        known: &[f64],
    ) -> f64 {
        std::mem::swap(&mut self.acceleration, solved);
        let mut largest =
            scheme.correct(dt, u_pred, v_pred, &self.acceleration, &mut self.displacement, &mut self.velocity);
        if let Some((contacts, models)) = coupling {
            largest = nan_max(largest, contacts.correct(models, &mut self.pantographs, scheme, dt));
        }
        self.history.advance_with(scheme, mass_product, known, &self.acceleration);
        self.step = step;
        self.time = step as f64 * dt;
        largest
    }

    /// The force on the wire at the leading contact point: the leading pantograph's contact
    /// force, or the prescribed force without pantographs (N).
    pub fn leading_contact_force(&self) -> f64 {
        self.pantographs.first().map_or(self.contact_force, |p| p.contact_force)
    }

    /// Writes the contact force (N) and head displacement (m) per pantograph: from the
    /// pantographs, or the prescribed force (and NaN) without them.
    pub(crate) fn observe_pantographs(&self, contact_force: &mut [f64], head_displacement: &mut [f64]) {
        if self.pantographs.is_empty() {
            contact_force.fill(self.contact_force);
            head_displacement.fill(f64::NAN);
        }
        for (j, p) in self.pantographs.iter().enumerate() {
            contact_force[j] = p.contact_force;
            head_displacement[j] = p.displacement[0];
        }
    }

    /// Whether `other` is a state of the same model shape.
    pub(crate) fn check_shape(&self, other: &Dynamics) -> Result<(), StateError> {
        StateError::check("degrees of freedom", self.displacement.len(), other.displacement.len())?;
        for (what, a, b) in [
            ("velocity values", self.velocity.len(), other.velocity.len()),
            ("acceleration values", self.acceleration.len(), other.acceleration.len()),
            ("history values", self.history.mass_acceleration.len(), other.history.mass_acceleration.len()),
            ("history values", self.history.internal_force.len(), other.history.internal_force.len()),
            ("pantographs", self.pantographs.len(), other.pantographs.len()),
        ] {
            StateError::check(what, a, b)?;
        }
        for (p, q) in self.pantographs.iter().zip(&other.pantographs) {
            StateError::check("pantograph stages", p.stage_count(), q.stage_count())?;
            let ((pm, pf), (qm, qf)) = (p.history_lens(), q.history_lens());
            StateError::check("pantograph history values", pm, qm)?;
            StateError::check("pantograph history values", pf, qf)?;
            StateError::check("pantograph velocity values", p.velocity.len(), q.velocity.len())?;
            StateError::check("pantograph acceleration values", p.acceleration.len(), q.acceleration.len())?;
        }
        Ok(())
    }

    /// Copies `other` (checked by [`Dynamics::check_shape`]) into `self`, without allocating.
    pub(crate) fn copy_from(&mut self, other: &Dynamics) {
        self.step = other.step;
        self.time = other.time;
        self.displacement.copy_from_slice(&other.displacement);
        self.velocity.copy_from_slice(&other.velocity);
        self.acceleration.copy_from_slice(&other.acceleration);
        self.history.copy_from(&other.history);
        for (p, q) in self.pantographs.iter_mut().zip(&other.pantographs) {
            p.copy_from(q);
        }
        self.contact_force = other.contact_force;
        self.statistics = other.statistics;
    }
}
