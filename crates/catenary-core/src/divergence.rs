//! Physical divergence detection (docs/theory.md, "Divergence detection"): a step whose state
//! leaves what the catenary can physically do is reported as a blow-up with its step and time,
//! not only a displacement beyond `integrator.divergence_limit`.
//!
//! The bounds, derived from the scenario once at build:
//! - any dynamic displacement (wire, pantograph) beyond the encumbrance: the contact wire would
//!   have passed the carrier's support height, where the model's geometry no longer holds;
//! - any dropper tension or contact force beyond `integrator.divergence_force_factor` times the
//!   reference force `F_ref = max(largest static dropper tension, static contact force, the
//!   contact wire's weight between two droppers under standard gravity)`: the dynamic forces of
//!   a catenary are driven by the contact force and the weights the droppers carry; the built-in
//!   scenarios stay below 2.6 F_ref, the EN 50318 runs included. The weight term is the line's
//!   force scale when gravity is off and the force comes from outside (a rig, a co-simulation,
//!   a wave test), which would otherwise leave F_ref = 0 and every force a "blow-up";
//! - and, as before, a non-finite state or a displacement beyond `integrator.divergence_limit`.
//!
//! The check is a few comparisons per step; it formats a message only on failure.

use crate::error::StepError;
use crate::integrate::nan_max;
use crate::scenario::Scenario;

/// The bounds a step is checked against.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhysicalBounds {
    /// `integrator.divergence_limit` (m).
    pub divergence_limit_m: f64,
    /// `catenary.encumbrance` (m).
    pub encumbrance_m: f64,
    /// Largest |dropper tension| and |contact force| accepted (N).
    pub force_n: f64,
    /// The reference force F_ref (N).
    pub reference_force_n: f64,
}

/// The largest values of one step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepExtremes {
    /// Largest dynamic displacement magnitude (m; NaN if the state is not finite).
    pub displacement_m: f64,
    /// Largest |dropper tension| (N).
    pub dropper_force_n: f64,
    /// Largest |contact force| of the pantographs (N; 0 for a prescribed force).
    pub contact_force_n: f64,
}

impl PhysicalBounds {
    /// Bounds for `scenario`, whose static state has the dropper tensions `static_dropper_forces` (N).
    pub fn new(scenario: &Scenario, static_dropper_forces: &[f64]) -> Self {
        let largest_static_dropper_force = static_dropper_forces.iter().fold(0.0f64, |a, &f| a.max(f.abs()));
        let static_contact = match &scenario.pantograph {
            // The strongest pantograph's uplift.
            Some(p) => (0..p.pantograph_count())
                .map(|j| p.design(j).total_uplift(scenario.load.speed).abs())
                .fold(0.0, f64::max),
            None => scenario.load.force.unwrap_or(0.0).abs(),
        };
        let c = &scenario.catenary;
        let between_droppers = c.span_length / (c.droppers.positions.len() + 1) as f64;
        let line_scale = c.contact_wire.mass_per_length * crate::scenario::load::GRAVITY * between_droppers;
        let reference = largest_static_dropper_force.abs().max(static_contact).max(line_scale);
        PhysicalBounds {
            divergence_limit_m: scenario.integrator.divergence_limit,
            encumbrance_m: scenario.catenary.encumbrance,
            force_n: scenario.integrator.divergence_force_factor * reference,
            reference_force_n: reference,
        }
    }

    /// `Diverged` with the first bound the step's extremes exceed.
    #[inline]
    pub fn check(&self, e: &StepExtremes, step: u64, time: f64) -> Result<(), StepError> {
        let d = e.displacement_m;
        let forces = nan_max(e.dropper_force_n, e.contact_force_n);
        if d.is_nan() || d > self.divergence_limit_m.min(self.encumbrance_m) || forces.is_nan() || forces > self.force_n
        {
            return Err(StepError::Diverged { step, time, reason: self.reason(e) });
        }
        Ok(())
    }

    fn reason(&self, e: &StepExtremes) -> String {
        let d = e.displacement_m;
        if !d.is_finite() || !e.dropper_force_n.is_finite() || !e.contact_force_n.is_finite() {
            "the state is not finite".to_string()
        } else if d > self.divergence_limit_m {
            format!("displacement {d:.3e} m exceeds integrator.divergence_limit = {} m", self.divergence_limit_m)
        } else if d > self.encumbrance_m {
            format!(
                "displacement {d:.3e} m exceeds the encumbrance catenary.encumbrance = {} m: the wire would pass \
                 its support",
                self.encumbrance_m
            )
        } else {
            let (what, f) = if e.dropper_force_n >= e.contact_force_n {
                ("dropper tension", e.dropper_force_n)
            } else {
                ("contact force", e.contact_force_n)
            };
            format!(
                "{what} {f:.4e} N exceeds integrator.divergence_force_factor x the reference force ({:.1} N, the \
                 larger of the static dropper tension and contact force) = {:.4e} N",
                self.reference_force_n, self.force_n
            )
        }
    }
}
