//! The step loop of both frames for one-sided droppers and unilateral contact (docs/theory.md
//! section 1): the step is solved with a trial set of slack droppers, the set is updated from the
//! solution, and the solve is repeated until the set agrees with the new state, so every step
//! ends consistent (no chattering between steps). The frames differ only in how they factor and
//! solve the effective matrix for a set ([`FrameSolver`]); the loop, its fallback and its counters
//! are written once here.

use super::Newmark;
use crate::dropper::{update_slack, Dropper};
use crate::error::StepError;
use crate::linalg::{FactorError, LocalSolve};
use crate::pantograph::contact::Contacts;
use crate::pantograph::{PantographModel, PantographState};

/// Counters of the dropper active-set iteration.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ActiveSetStatistics {
    /// Solves beyond the first, summed over steps.
    pub extra_iterations: u64,
    /// Steps whose set did not settle within the iteration limit.
    pub unsettled_steps: u64,
    /// Factorisations of the effective matrix (including the first).
    pub factorizations: u64,
    /// Dropper state changes between consecutive steps.
    pub switches: u64,
    /// Switches undone on the very next step (chattering).
    pub reversals: u64,
    /// Contact solves whose set of touching pantographs needed more than one pass.
    pub contact_extra_passes: u64,
}

impl ActiveSetStatistics {
    /// Counts a dropper state change at `step`, and a reversal when the same dropper last changed
    /// on the step before; `last_switch` is that dropper's record.
    #[inline]
    pub fn record_switch(&mut self, last_switch: &mut u64, step: u64) {
        self.switches += 1;
        if *last_switch + 1 == step {
            self.reversals += 1;
        }
        *last_switch = step;
    }
}

/// A frame's linear algebra for the step's effective matrix `A = cm M + cc C + ck K(t')` with a
/// trial set of slack droppers.
pub trait FrameSolver {
    /// Makes `A` for the slack set `slack` current, factoring it where it must, and solves
    /// `A x = rhs` in place; returns whether it factored.
    fn factor_and_solve(&mut self, slack: &[bool], rhs: &mut [f64]) -> Result<bool, FactorError>;
    /// The factorisation of the last solve, for the contact influences.
    fn local(&mut self) -> &mut dyn LocalSolve;
}

/// The scratch memory of a step, sized once: predictors, right-hand sides, known forces, the
/// trial and solved dropper sets, and the pantographs' coupling.
#[derive(Clone, Debug)]
pub struct StepBuffers {
    /// Predicted displacement u* and velocity v* (m, m/s), (n_dofs).
    pub u_pred: Vec<f64>,
    pub v_pred: Vec<f64>,
    /// The right-hand side without the droppers' loads, and the one solved (N; the new
    /// acceleration after the solve), (n_dofs).
    pub rhs_base: Vec<f64>,
    pub rhs: Vec<f64>,
    /// (1-af) F' + af F - am M a - af f_int: the step's known forces (N), (n_dofs).
    pub known: Vec<f64>,
    /// Trial slack flag per dropper the step sees, and the set of the last solve (capacity: the
    /// most droppers a step sees).
    pub trial_slack: Vec<bool>,
    pub solved_slack: Vec<bool>,
    /// The pantographs' coupling for the step being solved, when the scenario has them.
    pub contacts: Option<Contacts>,
}

impl StepBuffers {
    /// Buffers for `dofs` unknowns and up to `droppers` droppers in a step.
    pub fn new(dofs: usize, droppers: usize, contacts: Option<Contacts>) -> Self {
        StepBuffers {
            u_pred: vec![0.0; dofs],
            v_pred: vec![0.0; dofs],
            rhs_base: vec![0.0; dofs],
            rhs: vec![0.0; dofs],
            known: vec![0.0; dofs],
            trial_slack: Vec::with_capacity(droppers),
            solved_slack: Vec::with_capacity(droppers),
            contacts,
        }
    }
}

/// What a step knows besides its buffers.
pub struct StepContext<'a> {
    pub scheme: &'a Newmark,
    /// Time step dt (s).
    pub dt: f64,
    /// The step being taken and its end time t' (s).
    pub step: u64,
    pub time: f64,
    /// DOFs held at zero (identity rows of A).
    pub constrained: &'a [usize],
    /// Solves allowed per step before the last one is accepted unsettled.
    pub max_iterations: u32,
}

/// Solves the step for the new acceleration, into `b.rhs`, with a dropper set consistent with
/// it. `b.trial_slack` holds the set carried from the last step on entry (one flag per dropper
/// that `droppers` enumerates) and the set of the accepted solve on return; `b.u_pred` and
/// `b.rhs_base` are the step's predictor and right-hand side without the droppers. With
/// `pantographs` (their design and states) the contact forces are solved in every iteration
/// ([`crate::pantograph::contact`]). A set that has not settled after `max_iterations` solves is
/// accepted as the last solve had it. Allocates nothing.
pub fn solve_step<'d, I>(
    cx: &StepContext,
    b: &mut StepBuffers,
    solver: &mut impl FrameSolver,
    droppers: impl Fn() -> I,
    pantographs: Option<(&[PantographModel], &[PantographState])>,
    statistics: &mut ActiveSetStatistics,
) -> Result<(), StepError>
where
    I: Iterator<Item = &'d Dropper>,
{
    let StepBuffers { u_pred, rhs_base, rhs, trial_slack: trial, solved_slack: solved, contacts, .. } = b;
    let weight = cx.scheme.new_force_weight();
    // Consistency: e' = g . (u* + beta dt^2 a').
    let du_da = cx.scheme.displacement_coefficient(cx.dt);
    let mut settled = false;
    for iteration in 0..cx.max_iterations {
        rhs.copy_from_slice(rhs_base);
        for (d, &slack) in droppers().zip(trial.iter()) {
            d.add_load(u_pred, slack, weight, rhs);
        }
        for &d in cx.constrained {
            rhs[d] = 0.0;
        }
        let factored = solver.factor_and_solve(trial, rhs).map_err(|source| StepError::Factor {
            step: cx.step,
            time: cx.time,
            source,
        })?;
        if factored {
            statistics.factorizations += 1;
        }
        if let (Some(c), Some((models, states))) = (contacts.as_mut(), pantographs) {
            // The contact points moved, or the matrix changed: new influences, then the forces.
            c.update_influence(solver.local(), cx.constrained);
            if c.solve(models, states, cx.scheme, cx.dt, u_pred, rhs) {
                statistics.contact_extra_passes += 1;
            }
        }
        solved.clear();
        solved.extend_from_slice(trial);
        let changed = update_slack(droppers(), trial, u_pred, rhs, du_da);
        if iteration > 0 {
            statistics.extra_iterations += 1;
        }
        if !changed {
            settled = true;
            break;
        }
    }
    if !settled {
        // Accept the last solve with the set it was solved for.
        statistics.unsettled_steps += 1;
        trial.clear();
        trial.extend_from_slice(solved);
    }
    Ok(())
}

/// Commits the accepted set `trial` (one flag per entry of `slots`) to the carried flags
/// `slack[slot]`, counting each change and reversal. Allocates nothing.
pub fn commit_slack(
    slots: impl Iterator<Item = usize>,
    trial: &[bool],
    slack: &mut [bool],
    last_switch: &mut [u64],
    statistics: &mut ActiveSetStatistics,
    step: u64,
) {
    for (slot, &new) in slots.zip(trial) {
        if slack[slot] != new {
            statistics.record_switch(&mut last_switch[slot], step);
            slack[slot] = new;
        }
    }
}
