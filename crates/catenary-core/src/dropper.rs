//! Dropper law for the dynamic part (docs/theory.md section 1).
//!
//! With `F_lin = kd (l_s - l0)` the static linear-spring force and `T_s` the static tension, the
//! dynamic elongation `e = g . q` gives the tension `F_lin + kd e` while taut and
//! `r (F_lin + kd e)` while compressed, r being the compression stiffness over kd (0 for a
//! one-sided dropper, which goes slack; a bilinear one keeps `r kd`). Both branches meet at the
//! unstretched length, where `F_lin + kd e = 0`, so the law is continuous and has a potential.
//! Relative to the static state the dropper adds to the dynamic system
//! ```text
//! taut:        stiffness kd g g^T     and load -(F_lin - T_s) g
//! compressed:  stiffness r kd g g^T   and load -(r F_lin - T_s) g
//! ```
//! (the load on the DOFs of a tension T is `-T g`: down on the carrier, up on the contact wire).
//! A switching dropper is taut exactly when `F_lin + kd e > 0`. "Slack" below means compressed.

use crate::mesh::SparseVector;

/// One dropper of the dynamic model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dropper {
    /// Dynamic elongation `e = g . q` (m).
    pub elongation: SparseVector,
    /// Axial stiffness in tension kd (N/m).
    pub stiffness: f64,
    /// Static linear-spring force F_lin (N).
    pub linear_static_force: f64,
    /// Static tension T_s (N).
    pub static_force: f64,
    /// Stiffness in compression over kd (1): `None` for a linear (two-sided) dropper, which never
    /// switches; 0 for a one-sided one.
    pub compression_ratio: Option<f64>,
}

impl Dropper {
    /// The factor of the linear law in the given state: 1 taut, r compressed.
    #[inline]
    pub fn branch_factor(&self, slack: bool) -> f64 {
        if slack {
            self.compression_ratio.unwrap_or(1.0)
        } else {
            1.0
        }
    }

    /// Stiffness (N/m) in the given state: kd taut, r kd compressed.
    #[inline]
    pub fn stiffness_in(&self, slack: bool) -> f64 {
        self.branch_factor(slack) * self.stiffness
    }

    /// Total tension (N) at dynamic elongation `e` in the given state.
    #[inline]
    pub fn tension(&self, e: f64, slack: bool) -> f64 {
        self.branch_factor(slack) * (self.linear_static_force + self.stiffness * e)
    }

    /// Whether the dropper is compressed (slack) at dynamic elongation `e` (never for two-sided
    /// droppers).
    #[inline]
    pub fn is_slack_at(&self, e: f64) -> bool {
        self.compression_ratio.is_some() && self.linear_static_force + self.stiffness * e <= 0.0
    }

    /// Adds `scale` times the dropper's dynamic load at displacement `u` to `rhs`: the tension at
    /// `u` in the given state, less the static tension.
    #[inline]
    pub fn add_load(&self, u: &[f64], slack: bool, scale: f64, rhs: &mut [f64]) {
        let e = self.elongation.dot(u);
        // Taut: grouped as (F_lin - T_s) + kd e, which is zero-free for a statically taut dropper.
        let t = if slack {
            self.tension(e, true) - self.static_force
        } else {
            self.linear_static_force - self.static_force + self.stiffness * e
        };
        self.elongation.scatter_add(-scale * t, rhs);
    }
}

/// The active-set update of one step: for each one-sided dropper, its state at the new
/// displacement `u* + du_da a'` (Newmark's corrector), flipped where the trial state disagrees.
/// Returns whether any state changed (the step must then be solved again).
#[inline]
pub fn update_slack<'a>(
    droppers: impl Iterator<Item = &'a Dropper>,
    slack: &mut [bool],
    u_pred: &[f64],
    acceleration: &[f64],
    du_da: f64,
) -> bool {
    let mut changed = false;
    for (d, s) in droppers.zip(slack.iter_mut()) {
        if d.compression_ratio.is_some() {
            let now = d.is_slack_at(d.elongation.dot(u_pred) + du_da * d.elongation.dot(acceleration));
            if now != *s {
                *s = now;
                changed = true;
            }
        }
    }
    changed
}

/// Largest |tension| (N) of `(dropper, slack)` pairs at displacement `u` (NaN if one is NaN): the
/// force half of the physical divergence check ([`crate::divergence`]).
#[inline]
pub fn largest_tension<'a>(droppers: impl Iterator<Item = (&'a Dropper, bool)>, u: &[f64]) -> f64 {
    droppers.fold(0.0, |largest, (d, slack)| {
        crate::integrate::nan_max(largest, d.tension(d.elongation.dot(u), slack).abs())
    })
}
