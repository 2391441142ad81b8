//! The catenary in resting (catenary-fixed) coordinates under a moving point force or pantographs.
//!
//! Dynamic part `q = Q - Q_s` about the static sag Q_s (docs/theory.md section 1):
//! ```text
//! M q'' + C q' + (K + sum_taut kd g g^T) q = N_contact(x_p(t))^T F + dropper release loads
//! ```
//! stepped with Newmark through the shared active-set loop ([`crate::integrate::active_set`]).
//! The effective matrix is refactored only when the slack set differs from the one it was
//! factored for ([`model`]: all droppers taut, minus the slack ones).

mod effective;
pub mod model;
mod observe;
pub mod sections;

pub use model::RestingModel;

use crate::divergence::StepExtremes;
use crate::dropper::largest_tension;
use crate::error::{ModelError, StepError};
use crate::integrate::active_set::{commit_slack, solve_step, FrameSolver, StepBuffers, StepContext};
use crate::integrate::AlphaHistory;
use crate::linalg::{BandedLu, FactorError, LocalSolve};
use crate::pantograph::contact::{contact_load, largest_contact_force, Contacts};
use crate::scenario::Scenario;
use crate::state::{Dynamics, RestingState, State, StateError};
use effective::EffectiveLu;

/// Scratch memory of a step, sized once.
#[derive(Clone, Debug)]
struct Workspace {
    buffers: StepBuffers,
    lu: EffectiveLu,
    /// The slack set `lu` holds the factorisation of.
    factored_slack: Vec<bool>,
}

/// A running resting-frame simulation: the model, its one carried state, the state it started
/// from (for [`RestingSimulation::reset`]) and the step's scratch memory.
#[derive(Clone, Debug)]
pub struct RestingSimulation {
    model: RestingModel,
    state: RestingState,
    initial: RestingState,
    work: Workspace,
}

/// The resting frame's solve for a slack set: refactor when the set changed, then solve.
struct RestingSolver<'a> {
    model: &'a RestingModel,
    lu: &'a mut EffectiveLu,
    factored: &'a mut Vec<bool>,
}

impl FrameSolver for RestingSolver<'_> {
    fn factor_and_solve(&mut self, slack: &[bool], rhs: &mut [f64]) -> Result<bool, FactorError> {
        let refactor = slack != self.factored.as_slice();
        if refactor {
            self.model.factor_effective(slack, self.lu)?;
            self.factored.copy_from_slice(slack);
        }
        self.lu.solve_in_place(rhs);
        Ok(refactor)
    }

    fn local(&mut self) -> &mut dyn LocalSolve {
        self.lu.local()
    }
}

impl RestingSimulation {
    /// Starts from the static state at rest with the load applied at t = 0.
    pub fn new(model: RestingModel) -> Result<Self, ModelError> {
        let n = model.dof_count();
        let slack = model.statics.dropper_slack.clone();
        let mut lu =
            model.effective_lu().map_err(|source| ModelError::Factor { matrix: "effective matrix", source })?;
        model
            .factor_effective(&slack, &mut lu)
            .map_err(|source| ModelError::Factor { matrix: "effective matrix", source })?;
        let hint = model.mesh().locate(model.load_position(0.0)).element;
        let force = model.load.initial_force;
        let (load, hint) = model.load_vector(0.0, hint, force);
        // Pantographs at rest on the static wire (each under one contact wire: validated).
        let models = &model.pantograph;
        let wires = model.wires_per_pantograph();
        let mut hints = vec![0; wires * models.len()];
        let contacts = (!models.is_empty()).then(|| {
            let mut c = Contacts::with_wires(models, &vec![0.0; models.len()], wires, n);
            model.place_contacts(0.0, &mut c, &mut hints);
            c
        });
        // The wire each pantograph rests on: its first (its only) contact's.
        let pantographs: Vec<_> = match &contacts {
            Some(c) => models.iter().enumerate().map(|(j, p)| p.at_rest(c.static_height[wires * j])).collect(),
            None => vec![],
        };
        // M a0 = F0 - C v0 - K u0 with u0 = v0 = 0: only the load (or the contact forces, which are
        // internal forces of the coupled system: f_int,0 = -sum g F_u) and slack release loads.
        let mut a0 = vec![0.0; n];
        load.scatter_add(1.0, &mut a0);
        let zero = vec![0.0; n];
        for (d, &s) in model.droppers.iter().zip(&slack) {
            d.add_load(&zero, s, 1.0, &mut a0);
        }
        let mut contact = contacts.as_ref().map_or_else(|| vec![0.0; n], |c| contact_load(c, n));
        model.structure.zero_constrained(&mut a0);
        model.structure.zero_constrained(&mut contact);
        let history = AlphaHistory::at_rest_coupled(&a0, &contact);
        for (a, p) in a0.iter_mut().zip(&contact) {
            *a += p;
        }
        let wires = model.structure.dof_count();
        BandedLu::factor(&model.structure.mass)
            .map_err(|source| ModelError::Factor { matrix: "mass matrix", source })?
            .solve_in_place(&mut a0[..wires]);
        // The stitch wires' lumped masses (each node has its share of the wire: positive).
        for (a, m) in a0[wires..].iter_mut().zip(&model.structure.stitch.mass) {
            *a /= m;
        }
        let n_d = model.droppers.len();
        let mut dynamics = Dynamics::at_rest(a0, history, pantographs, force);
        dynamics.statistics.factorizations = 1;
        let state = RestingState {
            dynamics,
            dropper_slack: slack.clone(),
            last_switch: vec![0; n_d],
            load_element: hint,
            last_load: load,
            contact_elements: hints,
            wire_forces: contacts.as_ref().map_or_else(Vec::new, |c| c.force[..c.count()].to_vec()),
        };
        let work = Workspace { buffers: StepBuffers::new(n, n_d, contacts), lu, factored_slack: slack };
        Ok(Self { model, initial: state.clone(), state, work })
    }

    /// Builds the model and the simulation from a scenario.
    pub fn from_scenario(scenario: &Scenario) -> Result<Self, ModelError> {
        Self::new(RestingModel::build(scenario)?)
    }

    pub fn model(&self) -> &RestingModel {
        &self.model
    }

    /// The carried state now.
    pub fn state(&self) -> &RestingState {
        &self.state
    }

    /// Pantograph `j`'s contact point now: its load vector on the catenary's DOFs and the static
    /// contact-wire height there (m); on tension sections, its first wire's (see
    /// [`RestingSimulation::wire_contacts`] for both of an overlap).
    pub fn contact_point(&self, j: usize) -> (crate::mesh::SparseVector, f64) {
        let wires = self.model.wires_per_pantograph();
        if let Some(c) = self.work.buffers.contacts.as_ref().filter(|_| wires > 1) {
            return (c.points[wires * j], c.static_height[wires * j]);
        }
        let st = &self.state;
        let x = self.model.pantograph_position(j, st.dynamics.time);
        let (g, height, _) = self.model.contact_point(x, st.contact_elements[j]);
        (g, height)
    }

    /// Every contact of a head with a contact wire now: its load vector on the catenary's DOFs and
    /// its force of the last step (N), pantograph by pantograph (both wires of an overlap).
    pub fn wire_contacts(&self) -> impl Iterator<Item = (crate::mesh::SparseVector, f64)> + '_ {
        let contacts = self.work.buffers.contacts.as_ref();
        contacts.into_iter().flat_map(move |c| {
            (0..c.count()).filter(|&j| c.present[j]).map(move |j| (c.points[j], self.state.wire_forces[j]))
        })
    }

    /// True once the scenario's duration has been simulated.
    pub fn finished(&self) -> bool {
        self.state.dynamics.step >= self.model.stepping.step_count
    }

    /// Copies `state` (a snapshot of this model) into the simulation, and refactors the
    /// effective matrix for its slack set if the one held is another's: the simulation is then
    /// the one the snapshot was taken of, its counters included. Allocates nothing.
    pub fn restore(&mut self, state: &State) -> Result<(), StateError> {
        let s = state.as_resting()?;
        self.state.check_shape(s)?;
        self.state.copy_from(s);
        self.factor_for_state().map_err(StateError::Factor)
    }

    /// Back to the state the simulation started from. Allocates nothing.
    pub fn reset(&mut self) {
        self.state.copy_from(&self.initial);
        // The initial set's matrix was factored when the simulation was built: the same
        // arithmetic cannot fail now.
        self.factor_for_state().expect("the initial slack set factored at construction");
    }

    /// Makes the held factorisation that of the state's slack set.
    fn factor_for_state(&mut self) -> Result<(), FactorError> {
        let (w, slack) = (&mut self.work, &self.state.dropper_slack);
        if w.factored_slack != *slack {
            self.model.factor_effective(slack, &mut w.lu)?;
            w.factored_slack.copy_from_slice(slack);
        }
        Ok(())
    }

    /// Advances one time step. Allocates nothing.
    pub fn step(&mut self) -> Result<(), StepError> {
        let _flushed = crate::subnormal::SubnormalsFlushed::new(); // see the module: up to 6x
        let (m, st) = (&self.model, &mut self.state);
        let (w, lu, factored) = (&mut self.work.buffers, &mut self.work.lu, &mut self.work.factored_slack);
        let (s, dt) = (&m.stepping.scheme, m.stepping.time_step);
        let step = st.dynamics.step + 1;
        let t_new = step as f64 * dt;
        // (u, v, a) -> (u*, v*); known = (1-af) F' + af F - am M a - af f_int;
        // rhs_base = known - (1-af) (C v* + K u*).
        let weight = s.new_force_weight();
        st.dynamics.predict(s, dt, &mut w.u_pred, &mut w.v_pred, &m.pantograph);
        let (load, hint) = m.load_vector(t_new, st.load_element, st.dynamics.contact_force);
        st.load_element = hint;
        w.known.fill(0.0);
        load.scatter_add(weight, &mut w.known);
        st.last_load.scatter_add(s.alpha_f, &mut w.known);
        st.dynamics.history.subtract_old(s, &mut w.known);
        w.rhs_base.copy_from_slice(&w.known);
        let (c, k) = (&m.structure.damping, &m.structure.stiffness);
        let wires = m.structure.dof_count();
        let (u, v) = (&w.u_pred[..wires], &w.v_pred[..wires]);
        m.products.sub_internal_force(c, k, u, v, weight, &mut w.rhs_base[..wires]);
        m.structure.stitch.sub_stiffness_force(wires, &w.u_pred, weight, &mut w.rhs_base);
        w.trial_slack.clear();
        w.trial_slack.extend_from_slice(&st.dropper_slack);
        if let Some(c) = &mut w.contacts {
            m.place_contacts(t_new, c, &mut st.contact_elements);
        }
        let cx = StepContext {
            scheme: s,
            dt,
            step,
            time: t_new,
            constrained: &m.structure.constrained,
            max_iterations: m.stepping.max_active_set_iterations,
        };
        let mut solver = RestingSolver { model: m, lu, factored };
        let models = m.pantograph.as_slice();
        let pantographs = (!models.is_empty()).then_some((models, st.dynamics.pantographs.as_slice()));
        solve_step(&cx, w, &mut solver, || m.droppers.iter(), pantographs, &mut st.dynamics.statistics)?;
        let mass = &m.structure.mass;
        let largest = st.dynamics.correct(
            s,
            dt,
            step,
            (&w.u_pred, &w.v_pred),
            &mut w.rhs,
            w.contacts.as_ref().map(|c| (c, models)),
            |a, ma| {
                m.products.mass_product(mass, &a[..wires], &mut ma[..wires]);
                m.structure.stitch.mass_product(wires, a, ma);
            },
            &w.known,
        );
        st.last_load = load;
        if let Some(c) = &w.contacts {
            st.wire_forces.copy_from_slice(&c.force[..c.count()]);
        }
        let statistics = &mut st.dynamics.statistics;
        commit_slack(0..m.droppers.len(), &w.trial_slack, &mut st.dropper_slack, &mut st.last_switch, statistics, step);
        let extremes = StepExtremes {
            displacement_m: largest,
            dropper_force_n: largest_tension(
                m.droppers.iter().zip(st.dropper_slack.iter().copied()),
                &st.dynamics.displacement,
            ),
            contact_force_n: largest_contact_force(&st.dynamics.pantographs),
        };
        m.bounds.check(&extremes, step, t_new)
    }
}
