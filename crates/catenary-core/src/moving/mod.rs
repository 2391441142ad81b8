//! The catenary in moving, pantograph-fixed coordinates (docs/theory.md section 2): the real-time model.
//!
//! With `zeta = x - v t`, each wire obeys (prime = d/dzeta)
//! ```text
//! rhoA w_tt + beta w_t - 2 v rhoA w_t' + EI w'''' - (T - rhoA v^2) w'' - beta v w' = f
//! ```
//! on a short domain around the pantograph (fixed at zeta_p): the interior plus a sponge layer on
//! either side ([`sponge`]), clamped at the outer ends. Masts, steady arms and droppers travel
//! through it at -v ([`travelling`]); the dynamic part about the line's static sag
//! ([`line_statics`]: the periodic line's, or a `[catenary.line]`'s solved whole) is integrated with Newmark through the shared active-set loop
//! ([`crate::integrate::active_set`]; `step.rs`). The effective matrix is the constant beam part,
//! factored once, plus the couplings of the supports now in the domain as a low-rank correction
//! ([`low_rank`]: one local solve per support, a small banded capacitance matrix refactored at
//! each active-set iteration of the one-sided droppers); the block LU of the whole matrix,
//! refactored per step, is the fallback and cross-check ([`MovingSolver`]).

pub mod condensed_line;
mod coupling;
mod domain_mesh;
pub mod far_field;
pub mod hard_spots;
pub mod line_statics;
pub mod low_rank;
pub mod model;
mod observe;
pub mod pantographs;
pub mod sponge;
mod step;
pub mod stitch;
pub mod travelling;

pub use model::MovingModel;
pub use observe::ContactWireMotion;

use crate::error::ModelError;
use crate::integrate::active_set::StepBuffers;
use crate::integrate::AlphaHistory;
use crate::linalg::{BandedLu, BlockLu};
use crate::pantograph::contact::{contact_load, Contacts};
use crate::scenario::Scenario;
use crate::state::{Dynamics, MovingState, State, StateError};
use low_rank::LowRank;
use travelling::Travelling;

/// Scratch memory of a step, sized once.
#[derive(Clone, Debug)]
struct Workspace {
    buffers: StepBuffers,
    lu: BlockLu,
    /// The low-rank form of the same solve, when the constant part factors per wire.
    low_rank: Option<LowRank>,
}

/// A running moving-frame simulation: the model, its one carried state, the state it started
/// from (for [`MovingSimulation::reset`]), the supports now in the domain and the step's scratch.
#[derive(Clone, Debug)]
pub struct MovingSimulation {
    model: MovingModel,
    state: MovingState,
    initial: MovingState,
    /// The supports in the domain at the state's time (rewritten from it by every step).
    supports: Travelling,
    /// How the step solves with the travelling supports.
    solver: MovingSolver,
    work: Workspace,
}

/// The moving step's linear algebra. Both give the same solution to round-off (tests/moving_solvers.rs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MovingSolver {
    /// The supports as a low-rank correction of the constant factorisation ([`low_rank`]); steps
    /// whose supports do not fit its band fall back to [`MovingSolver::Refactor`].
    LowRank,
    /// Block LU of the whole effective matrix, refactored every step ([`BlockLu`]).
    Refactor,
}

impl MovingSimulation {
    pub fn new(model: MovingModel) -> Result<Self, ModelError> {
        let n = model.dof_count();
        let mut supports = model.travelling();
        let mut ring = supports.empty_ring();
        supports.update(&model.mesh, 0.0, &mut ring);
        // M a0 = F0: at rest in the static state, only the contact force (and the release loads of
        // statically slack droppers, which carry no static force) act.
        // With a pantograph the contact force is internal to the coupled system: f_int,0 = -g F_u.
        let force = model.load.initial_force;
        let group = &model.pantographs;
        let heights: Vec<f64> =
            group.chained.iter().map(|&j| model.static_contact_height(group.positions[j])).collect();
        let models = &model.pantograph_model;
        let pantographs: Vec<_> = models.iter().zip(&heights).map(|(p, &h)| p.at_rest(h)).collect();
        let contacts = (!models.is_empty()).then(|| {
            let mut c = Contacts::new(models, &heights, n);
            for (point, &j) in c.points.iter_mut().zip(&group.chained) {
                *point = group.points[j];
            }
            c
        });
        let mut a0 = vec![0.0; n];
        model.contact_point().scatter_add(force, &mut a0);
        let mut contact = contacts.as_ref().map_or_else(|| vec![0.0; n], |c| contact_load(c, n));
        model.zero_constrained(&mut a0);
        model.zero_constrained(&mut contact);
        let history = AlphaHistory::at_rest_coupled(&a0, &contact);
        for (a, p) in a0.iter_mut().zip(&contact) {
            *a += p;
        }
        // With the travelling point masses at their initial positions.
        let mut mass = model.mass.clone();
        for pm in &supports.masses {
            mass.add_outer(pm.g.dofs(), pm.g.coefs(), pm.g.dofs(), pm.g.coefs(), pm.mass);
        }
        // The stitch-wire slots carry no load at rest: their acceleration is zero.
        let wires = model.mesh.dof_count();
        BandedLu::factor(&mass)
            .map_err(|source| ModelError::Factor { matrix: "mass matrix", source })?
            .solve_in_place(&mut a0[..wires]);
        let work = Workspace {
            buffers: StepBuffers::new(n, supports.dropper_capacity(), contacts),
            lu: BlockLu::with_shape_of(&model.effective_base),
            low_rank: model.wire_factors.clone().map(|f| {
                let ends = if supports.far_field.is_some() { 4 } else { 0 };
                let capacity =
                    supports.springs.capacity() + supports.masses.capacity() + supports.dropper_capacity() + 2 * ends;
                LowRank::new(
                    f,
                    capacity,
                    &supports.pattern,
                    &supports.hard_spots,
                    model.period,
                    &model.mesh.nodes,
                    model.stitch_block(),
                    ends,
                )
            }),
        };
        let state = MovingState {
            dynamics: Dynamics::at_rest(a0, history, pantographs, force),
            ring,
            last_force: force,
            low_rank_fallbacks: 0,
        };
        Ok(MovingSimulation { model, initial: state.clone(), state, supports, solver: MovingSolver::LowRank, work })
    }

    pub fn from_scenario(scenario: &Scenario) -> Result<Self, ModelError> {
        Self::new(MovingModel::build(scenario)?)
    }

    pub fn model(&self) -> &MovingModel {
        &self.model
    }

    /// The carried state now.
    pub fn state(&self) -> &MovingState {
        &self.state
    }

    /// The supports in the domain now.
    pub fn supports(&self) -> &Travelling {
        &self.supports
    }

    /// Chooses the step's linear algebra (default [`MovingSolver::LowRank`]).
    pub fn set_solver(&mut self, solver: MovingSolver) {
        self.solver = solver;
    }

    /// Nodes a support's local solution reaches ([`low_rank`]), when that solver is available.
    pub fn low_rank_halo(&self) -> Option<crate::linalg::wire_lu::Halo> {
        self.work.low_rank.as_ref().map(|lr| lr.base().halo())
    }

    pub fn finished(&self) -> bool {
        self.state.dynamics.step >= self.model.stepping.step_count
    }

    /// Copies `state` (a snapshot of this model) into the simulation, and the supports to its
    /// time. Allocates nothing.
    pub fn restore(&mut self, state: &State) -> Result<(), StateError> {
        let s = state.as_moving()?;
        self.state.check_shape(s)?;
        self.state.copy_from(s);
        self.supports.update(&self.model.mesh, self.state.dynamics.time, &mut self.state.ring);
        Ok(())
    }

    /// Back to the state the simulation started from. Allocates nothing.
    pub fn reset(&mut self) {
        self.state.copy_from(&self.initial);
        self.supports.update(&self.model.mesh, self.state.dynamics.time, &mut self.state.ring);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A low-rank workspace whose capacitance band is too narrow for the supports (built from an
    /// empty pattern: band 1) must detect it and hand those steps to the refactorisation, with
    /// the same results.
    #[test]
    fn steps_beyond_the_capacitance_band_fall_back_to_refactoring() {
        let o = [
            ("moving_frame.interior_length".to_string(), "60.0".to_string()),
            ("integrator.duration".to_string(), "0.5".to_string()),
        ];
        let s =
            Scenario::from_toml_with_overrides(crate::scenario::builtin::text("paper-linear").unwrap(), &o).unwrap();
        let mut narrow = MovingSimulation::from_scenario(&s).unwrap();
        let capacity =
            narrow.supports.springs.capacity() + narrow.supports.masses.capacity() + narrow.supports.dropper_capacity();
        let factors = narrow.model.wire_factors.clone().unwrap();
        let nodes = narrow.model.mesh.nodes.clone();
        narrow.work.low_rank =
            Some(LowRank::new(factors, capacity, &[], &[], Some(s.catenary.span_length), &nodes, None, 0));
        let mut refactor = MovingSimulation::from_scenario(&s).unwrap();
        refactor.set_solver(MovingSolver::Refactor);
        while !narrow.finished() {
            narrow.step().unwrap();
            refactor.step().unwrap();
        }
        // Neighbouring supports interact at every step of the paper case, so band 1 never fits,
        // and every step is the refactorisation's: the same numbers to the last bit.
        assert_eq!(narrow.state.low_rank_fallbacks, narrow.state.dynamics.step, "the narrow band must be detected");
        assert_eq!(narrow.state.dynamics.displacement, refactor.state.dynamics.displacement);
    }
}
