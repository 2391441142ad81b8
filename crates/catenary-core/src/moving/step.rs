//! The moving-frame step: the supports move to the new time, the right-hand side gains their
//! forces, and the shared active-set loop solves with the low-rank or the refactored block LU.

use super::far_field::End;
use super::low_rank::LowRank;
use super::travelling::Travelling;
use super::{MovingModel, MovingSimulation, MovingSolver};
use crate::divergence::StepExtremes;
use crate::dropper::largest_tension;
use crate::error::StepError;
use crate::integrate::active_set::{commit_slack, solve_step, FrameSolver, StepBuffers, StepContext};
use crate::linalg::{BlockLu, BlockTridiagonal, FactorError, LocalSolve};
use crate::pantograph::contact::largest_contact_force;
use crate::state::MovingState;

/// The moving frame's solve for a slack set. The supports moved, and each further iteration has
/// a changed set: it factors every time.
struct MovingFrameSolver<'a> {
    /// The low-rank form, when this step's supports fit it.
    low_rank: Option<&'a mut LowRank>,
    lu: &'a mut BlockLu,
    base: &'a BlockTridiagonal,
    supports: &'a Travelling,
    /// cm, cc, ck of the effective matrix.
    coefficients: (f64, f64, f64),
}

impl FrameSolver for MovingFrameSolver<'_> {
    fn factor_and_solve(&mut self, slack: &[bool], rhs: &mut [f64]) -> Result<bool, FactorError> {
        if let Some(lr) = &mut self.low_rank {
            let droppers = &self.supports.droppers;
            lr.factor(|d| droppers[d].law.branch_factor(slack[d]))?;
            lr.solve(rhs);
            return Ok(true);
        }
        let (supports, coefficients) = (self.supports, self.coefficients);
        self.lu.refactor_modified_and_solve(
            self.base,
            |k| {
                supports.for_each_term(coefficients, |t| {
                    // A dropper's term scaled to its branch: 1 taut, r compressed (0 slack).
                    let branch = t.dropper.map_or(1.0, |d| supports.droppers[d].law.branch_factor(slack[d]));
                    if branch != 0.0 {
                        k.add_outer(t.u.dofs(), t.u.coefs(), t.v.dofs(), t.v.coefs(), branch * t.coefficient);
                    }
                })
            },
            rhs,
        )?;
        Ok(true)
    }

    fn local(&mut self) -> &mut dyn LocalSolve {
        match &mut self.low_rank {
            Some(lr) => &mut **lr,
            None => self.lu,
        }
    }
}

/// known = (1-af) F' + af F - am M a - af f_int, and rhs_base = known - (1-af) (C v* + K(t') u*)
/// for the beams and the supports now in the domain (springs, and the travelling masses'
/// convective damping and stiffness), from the predictors in `w`.
fn right_hand_side(m: &MovingModel, supports: &Travelling, st: &MovingState, w: &mut StepBuffers) {
    let s = &m.stepping.scheme;
    let weight = s.new_force_weight();
    st.dynamics.history.set_old(s, &mut w.known);
    m.contact_point().scatter_add(weight * st.dynamics.contact_force + s.alpha_f * st.last_force, &mut w.known);
    let wires = m.mesh.dof_count();
    let (known, u, v) = (&w.known[..wires], &w.u_pred[..wires], &w.v_pred[..wires]);
    m.products.internal_force_from(&m.damping, &m.stiffness, known, u, v, weight, &mut w.rhs_base[..wires]);
    if let Some(stitch) = &m.stitch {
        w.rhs_base[wires..].copy_from_slice(&w.known[wires..]);
        stitch.sub_string_force(&supports.slot_layout, &w.u_pred, weight, &mut w.rhs_base);
    }
    for sp in &supports.springs {
        sp.g.scatter_add(-weight * sp.stiffness * sp.g.dot(&w.u_pred), &mut w.rhs_base);
    }
    if let Some(f) = &supports.far_field {
        for (u, v) in f.rows(End::Trailing).iter().chain(f.rows(End::Leading)) {
            u.scatter_add(-weight * v.dot(&w.u_pred), &mut w.rhs_base);
        }
    }
    for pm in &supports.masses {
        let t = pm.terms(m.load.speed);
        let mut f = t.damping_slope * pm.slope.dot(&w.v_pred) + t.stiffness_curvature * pm.curvature.dot(&w.u_pred);
        if pm.damping != 0.0 {
            // A damper's products; a mass alone (every clamp) has none.
            f += t.damping * pm.g.dot(&w.v_pred) + t.stiffness_slope * pm.slope.dot(&w.u_pred);
        }
        pm.g.scatter_add(-weight * f, &mut w.rhs_base);
    }
}

/// A stitch wire entering takes a slot at rest (the line ahead of the domain is): its DOFs cleared.
fn clear_entered_stitch_slots(m: &MovingModel, supports: &Travelling, st: &mut MovingState) {
    if let Some(stitch) = &m.stitch {
        for &slot in &supports.entered {
            let first = stitch.wire_dofs + slot * stitch.nodes;
            st.dynamics.clear(first..first + stitch.nodes);
        }
    }
}

/// The refactorisation does not carry stitch wires: a step the low-rank form cannot take is an error.
fn stitch_wires_need_low_rank(m: &MovingModel, ready: bool, step: u64, time: f64) -> Result<(), StepError> {
    if m.stitch.is_some() && !ready {
        return Err(StepError::Diverged {
            step,
            time,
            reason: "the supports exceed the low-rank solver's band, and the refactorisation does not carry stitch \
                     wires"
                .into(),
        });
    }
    Ok(())
}

impl MovingSimulation {
    /// Advances one time step. Allocates nothing.
    pub fn step(&mut self) -> Result<(), StepError> {
        let _flushed = crate::subnormal::SubnormalsFlushed::new(); // see the module: up to 6x
        let (m, st) = (&self.model, &mut self.state);
        let (w, lu, low_rank) = (&mut self.work.buffers, &mut self.work.lu, &mut self.work.low_rank);
        let (s, dt) = (&m.stepping.scheme, m.stepping.time_step);
        let step = st.dynamics.step + 1;
        let t_new = step as f64 * dt;
        let supports = &mut self.supports;
        supports.update(&m.mesh, t_new, &mut st.ring);
        clear_entered_stitch_slots(m, supports, st);
        let coefficients = s.effective_coefficients(dt);
        let low_rank_ready = self.solver == MovingSolver::LowRank
            && low_rank.as_mut().is_some_and(|lr| lr.set_supports(supports, coefficients).is_ok());
        if self.solver == MovingSolver::LowRank && !low_rank_ready {
            st.low_rank_fallbacks += 1;
        }
        stitch_wires_need_low_rank(m, low_rank_ready, step, t_new)?;
        let supports = &self.supports;
        st.dynamics.predict(s, dt, &mut w.u_pred, &mut w.v_pred, &m.pantograph_model);
        right_hand_side(m, supports, st, w);
        w.trial_slack.clear();
        w.trial_slack.extend(supports.droppers.iter().map(|d| st.ring.slack[d.slot]));
        if let Some(c) = &mut w.contacts {
            for (height, &j) in c.static_height.iter_mut().zip(&m.pantographs.chained) {
                *height = m.static_contact_height(m.pantograph_position(j, t_new));
            }
        }
        let cx = StepContext {
            scheme: s,
            dt,
            step,
            time: t_new,
            constrained: &m.constrained,
            max_iterations: m.stepping.max_active_set_iterations,
        };
        let mut solver = MovingFrameSolver {
            low_rank: low_rank.as_mut().filter(|_| low_rank_ready),
            lu,
            base: &m.effective_base,
            supports,
            coefficients,
        };
        let models = m.pantograph_model.as_slice();
        let pantographs = (!models.is_empty()).then_some((models, st.dynamics.pantographs.as_slice()));
        let laws = || supports.droppers.iter().map(|d| &d.law);
        solve_step(&cx, w, &mut solver, laws, pantographs, &mut st.dynamics.statistics)?;
        // M(t') a' with the travelling point masses at their new positions.
        let mass_product = |a: &[f64], ma: &mut [f64]| {
            let wires = m.mesh.dof_count();
            m.products.mass_product(&m.mass, &a[..wires], &mut ma[..wires]);
            if let Some(stitch) = &m.stitch {
                stitch.mass_product(&supports.slot_layout, a, ma);
            }
            for pm in &supports.masses {
                pm.g.scatter_add(pm.mass * pm.g.dot(a), ma);
            }
        };
        let largest = st.dynamics.correct(
            s,
            dt,
            step,
            (&w.u_pred, &w.v_pred),
            &mut w.rhs,
            w.contacts.as_ref().map(|c| (c, m.pantograph_model.as_slice())),
            mass_product,
            &w.known,
        );
        st.last_force = st.dynamics.contact_force;
        let slots = supports.droppers.iter().map(|d| d.slot);
        let ring = &mut st.ring;
        let statistics = &mut st.dynamics.statistics;
        commit_slack(slots, &w.trial_slack, &mut ring.slack, &mut ring.last_switch, statistics, step);
        let droppers = supports.droppers.iter().map(|d| (&d.law, ring.slack[d.slot]));
        let extremes = StepExtremes {
            displacement_m: largest,
            dropper_force_n: largest_tension(droppers, &st.dynamics.displacement),
            contact_force_n: largest_contact_force(&st.dynamics.pantographs),
        };
        m.bounds.check(&extremes, step, t_new)
    }
}
