//! Newmark's method, docs/theory.md section 4, in acceleration form, generalised to the generalized-alpha
//! method of Chung & Hulbert (1993), which weights the equation of motion between t_n and t_n+1:
//! ```text
//! u* = u + dt v + dt^2 (1/2 - beta) a          (predictor)
//! v* = v + dt (1 - gamma) a
//! (1-am) M a' + am M a + (1-af) (C v' + K' u') + af f_int = (1-af) F' + af F
//! => [(1-am) M + (1-af) gamma dt C + (1-af) beta dt^2 K'] a'
//!        = (1-af) F' + af F - am M a - af f_int - (1-af) (C v* + K' u*)
//! u' = u* + beta dt^2 a'                       (corrector)
//! v' = v* + gamma dt a'
//! ```
//! `// (u, v, a, F') -> (u', v', a')`, with `f_int = C v + K u` the internal force of the previous
//! step (its own, possibly different, K: travelling supports, slack droppers). am = af = 0 is plain
//! Newmark: unconditionally stable for linear time-invariant systems when gamma >= 1/2 and
//! beta >= (2 gamma + 1)^2 / 16. Generalized-alpha with spectral radius rho_inf in [0, 1]
//! (`am = (2 rho - 1)/(rho + 1)`, `af = rho/(rho + 1)`, `gamma = 1/2 - am + af`,
//! `beta = (1 - am + af)^2 / 4`) is second-order accurate and damps the highest frequencies by
//! the factor rho_inf per step while leaving the resolved ones almost untouched; rho_inf = 1 is the
//! average-acceleration rule.

use crate::linalg::{BandedLu, BandedMatrix, FactorError};

/// Newmark / generalized-alpha parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Newmark {
    pub gamma: f64,
    pub beta: f64,
    /// Weight of the old acceleration in the inertia term (0 for Newmark).
    pub alpha_m: f64,
    /// Weight of the old state in the internal and external forces (0 for Newmark).
    pub alpha_f: f64,
}

impl Newmark {
    /// Plain Newmark with (gamma, beta).
    pub fn with_gamma_beta(gamma: f64, beta: f64) -> Self {
        Newmark { gamma, beta, alpha_m: 0.0, alpha_f: 0.0 }
    }

    /// gamma = 1/2, beta = 1/4: trapezoidal rule, energy conserving.
    pub fn average_acceleration() -> Self {
        Self::with_gamma_beta(0.5, 0.25)
    }

    /// Generalized-alpha with high-frequency spectral radius `rho_inf` in [0, 1].
    pub fn generalized_alpha(rho_inf: f64) -> Self {
        let alpha_m = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0);
        let alpha_f = rho_inf / (rho_inf + 1.0);
        let gamma = 0.5 - alpha_m + alpha_f;
        let beta = 0.25 * (1.0 - alpha_m + alpha_f).powi(2);
        // Written with Chung & Hulbert's signs: their alpha_m, alpha_f weight the *old* values.
        Newmark { gamma, beta, alpha_m, alpha_f }
    }

    /// True when the old state enters the step (generalized-alpha), so that the history of
    /// [`AlphaHistory`] must be kept.
    pub fn uses_history(&self) -> bool {
        self.alpha_m != 0.0 || self.alpha_f != 0.0
    }

    /// Coefficients (of M, C, K) of the effective matrix
    /// `(1-am) M + (1-af) gamma dt C + (1-af) beta dt^2 K`.
    pub fn effective_coefficients(&self, dt: f64) -> (f64, f64, f64) {
        let f = 1.0 - self.alpha_f;
        (1.0 - self.alpha_m, f * self.gamma * dt, f * self.beta * dt * dt)
    }

    /// u' = u* + beta dt^2 a': the new displacement's dependence on the new acceleration.
    pub fn displacement_coefficient(&self, dt: f64) -> f64 {
        self.beta * dt * dt
    }

    /// Weight (1 - af) of the new internal and external forces.
    pub fn new_force_weight(&self) -> f64 {
        1.0 - self.alpha_f
    }

    /// True when the scheme is unconditionally stable for linear time-invariant systems.
    pub fn unconditionally_stable(&self) -> bool {
        self.gamma >= 0.5 && self.beta >= (2.0 * self.gamma + 1.0).powi(2) / 16.0
    }

    /// Predictor: u* and v* from (u, v, a).
    #[inline]
    pub fn predict(&self, dt: f64, u: &[f64], v: &[f64], a: &[f64], u_pred: &mut [f64], v_pred: &mut [f64]) {
        let cu = dt * dt * (0.5 - self.beta);
        let cv = dt * (1.0 - self.gamma);
        for i in 0..u.len() {
            u_pred[i] = u[i] + dt * v[i] + cu * a[i];
            v_pred[i] = v[i] + cv * a[i];
        }
    }

    /// Corrector: (u, v) from the predictors and the new acceleration. Returns max |u| (m), NaN-
    /// propagating, for divergence detection in the same pass.
    #[inline]
    pub fn correct(&self, dt: f64, u_pred: &[f64], v_pred: &[f64], a_new: &[f64], u: &mut [f64], v: &mut [f64]) -> f64 {
        let cu = self.beta * dt * dt;
        let cv = self.gamma * dt;
        // Branch-free and in four lanes: the maximum as `if a > b { a } else { b }` (one max
        // instruction, vectorisable; `f64::max` adds NaN handling per element) and a separate NaN
        // sentinel (u * 0 is NaN exactly when u is NaN or infinite). The per-entry test of
        // `nan_max` cost a third of the paper case's step outside the solver.
        let n = u.len();
        let (u_pred, v_pred, a_new, v) = (&u_pred[..n], &v_pred[..n], &a_new[..n], &mut v[..n]);
        let mut largest = [0.0_f64; 4];
        let mut poison = [0.0_f64; 4];
        for i in 0..n {
            let ui = u_pred[i] + cu * a_new[i];
            u[i] = ui;
            v[i] = v_pred[i] + cv * a_new[i];
            let m = ui.abs();
            let lane = i % 4;
            largest[lane] = if m > largest[lane] { m } else { largest[lane] };
            poison[lane] += ui * 0.0;
        }
        let largest = largest.iter().fold(0.0_f64, |a, &b| if b > a { b } else { a });
        if poison.iter().any(|p| p.is_nan()) {
            f64::NAN
        } else {
            largest
        }
    }
}

/// The larger of two magnitudes, NaN-propagating: a NaN sticks, so that the divergence check
/// sees a non-finite state.
#[inline(always)]
pub fn nan_max(largest: f64, m: f64) -> f64 {
    if m.is_nan() || m > largest {
        m
    } else {
        largest
    }
}

/// What generalized-alpha carries from one step to the next: M a_n and f_int,n = C v_n + K_n u_n.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AlphaHistory {
    /// M a_n (N), (n).
    pub mass_acceleration: Vec<f64>,
    /// f_int,n (N), (n).
    pub internal_force: Vec<f64>,
}

impl AlphaHistory {
    /// Copies `other` (same length) into `self`, without allocating.
    pub(crate) fn copy_from(&mut self, other: &AlphaHistory) {
        self.mass_acceleration.copy_from_slice(&other.mass_acceleration);
        self.internal_force.copy_from_slice(&other.internal_force);
    }

    /// History at rest with `M a_0 = F_0`: f_int,0 = 0, M a_0 = F_0.
    pub fn at_rest(initial_load: &[f64]) -> Self {
        AlphaHistory { mass_acceleration: initial_load.to_vec(), internal_force: vec![0.0; initial_load.len()] }
    }

    /// History at rest with `M a_0 = F_0 + P_0`, where `P_0` are internal forces of a coupled
    /// system already acting at rest (the pantographs' contact forces): f_int,0 = -P_0.
    pub fn at_rest_coupled(external: &[f64], internal: &[f64]) -> Self {
        AlphaHistory {
            mass_acceleration: external.iter().zip(internal).map(|(f, p)| f + p).collect(),
            internal_force: internal.iter().map(|p| -p).collect(),
        }
    }

    /// known = -(am M a_n + af f_int,n), the history's part of the step's known forces (zero
    /// for plain Newmark), overwriting `known`: the external forces are added after.
    pub fn set_old(&self, scheme: &Newmark, known: &mut [f64]) {
        if !scheme.uses_history() {
            known.fill(0.0);
            return;
        }
        for i in 0..known.len() {
            known[i] = -(scheme.alpha_m * self.mass_acceleration[i] + scheme.alpha_f * self.internal_force[i]);
        }
    }

    /// known -= am M a_n + af f_int,n. `known` holds `(1-af) F' + af F` on entry.
    pub fn subtract_old(&self, scheme: &Newmark, known: &mut [f64]) {
        if !scheme.uses_history() {
            return;
        }
        for i in 0..known.len() {
            known[i] -= scheme.alpha_m * self.mass_acceleration[i] + scheme.alpha_f * self.internal_force[i];
        }
    }

    /// After the solve: M a' and f_int' = (known - (1-am) M a') / (1-af), from the weighted
    /// equation of motion, without forming K' u'.
    pub fn advance(&mut self, scheme: &Newmark, mass: &BandedMatrix, known: &[f64], acceleration: &[f64]) {
        self.advance_with(scheme, |a, ma| mass.mul_vec(a, ma), known, acceleration);
    }

    /// [`AlphaHistory::advance`] with the product `M a` supplied (a compact mass matrix).
    pub fn advance_with(
        &mut self,
        scheme: &Newmark,
        mass_product: impl FnOnce(&[f64], &mut [f64]),
        known: &[f64],
        acceleration: &[f64],
    ) {
        if !scheme.uses_history() {
            return;
        }
        mass_product(acceleration, &mut self.mass_acceleration);
        // One division, then products: a division per DOF was a sixth of the step outside the solver.
        let (cm, inv_f) = (1.0 - scheme.alpha_m, 1.0 / (1.0 - scheme.alpha_f));
        for i in 0..known.len() {
            self.internal_force[i] = (known[i] - cm * self.mass_acceleration[i]) * inv_f;
        }
    }
}

/// A linear time-invariant system `M u'' + C u' + K u = F(t)` integrated with Newmark: the
/// reference implementation for tests and for systems without switching couplings.
pub struct LinearNewmark {
    pub scheme: Newmark,
    /// Time step (s).
    pub dt: f64,
    pub mass: BandedMatrix,
    pub damping: BandedMatrix,
    pub stiffness: BandedMatrix,
    effective: BandedLu,
    /// Displacement, velocity, acceleration, (n).
    pub u: Vec<f64>,
    pub v: Vec<f64>,
    pub a: Vec<f64>,
    u_pred: Vec<f64>,
    v_pred: Vec<f64>,
    rhs: Vec<f64>,
    known: Vec<f64>,
    last_force: Vec<f64>,
    history: AlphaHistory,
}

impl LinearNewmark {
    /// Builds the integrator and the consistent initial acceleration `M a0 = F0 - C v0 - K u0`.
    #[allow(clippy::too_many_arguments)] // the system (M, C, K), its initial state and load: no natural grouping
    pub fn new(
        scheme: Newmark,
        dt: f64,
        mass: BandedMatrix,
        damping: BandedMatrix,
        stiffness: BandedMatrix,
        u0: Vec<f64>,
        v0: Vec<f64>,
        f0: &[f64],
    ) -> Result<Self, FactorError> {
        let n = mass.dim();
        let (cm, cc, ck) = scheme.effective_coefficients(dt);
        let mut k_eff = mass.clone();
        k_eff.set_linear_combination(&[(cm, &mass), (cc, &damping), (ck, &stiffness)]);
        let effective = BandedLu::factor(&k_eff)?;
        // M a0 = F0 - C v0 - K u0; the history holds M a0 and f_int,0 = C v0 + K u0 = F0 - M a0.
        let mut a = f0.to_vec();
        residual(&damping, &stiffness, &u0, &v0, &mut a);
        let mut history = AlphaHistory::at_rest(&a);
        for (fi, (f, ma)) in history.internal_force.iter_mut().zip(f0.iter().zip(&a)) {
            *fi = f - ma;
        }
        BandedLu::factor(&mass)?.solve_in_place(&mut a);
        Ok(Self {
            scheme,
            dt,
            mass,
            damping,
            stiffness,
            effective,
            u: u0,
            v: v0,
            a,
            u_pred: vec![0.0; n],
            v_pred: vec![0.0; n],
            rhs: vec![0.0; n],
            known: vec![0.0; n],
            last_force: f0.to_vec(),
            history,
        })
    }

    /// Advances one step with the load F at the new time. Allocates nothing.
    pub fn step(&mut self, force_new: &[f64]) {
        let s = self.scheme;
        s.predict(self.dt, &self.u, &self.v, &self.a, &mut self.u_pred, &mut self.v_pred);
        for i in 0..self.known.len() {
            self.known[i] = (1.0 - s.alpha_f) * force_new[i] + s.alpha_f * self.last_force[i];
        }
        self.history.subtract_old(&s, &mut self.known);
        self.rhs.copy_from_slice(&self.known);
        residual_scaled(
            &self.damping,
            &self.stiffness,
            &self.u_pred,
            &self.v_pred,
            s.new_force_weight(),
            &mut self.rhs,
        );
        self.effective.solve_in_place(&mut self.rhs);
        std::mem::swap(&mut self.a, &mut self.rhs);
        s.correct(self.dt, &self.u_pred, &self.v_pred, &self.a, &mut self.u, &mut self.v);
        self.history.advance(&s, &self.mass, &self.known, &self.a);
        self.last_force.copy_from_slice(force_new);
    }

    /// Kinetic plus strain energy, `v^T M v / 2 + u^T K u / 2` (J).
    pub fn energy(&self) -> f64 {
        0.5 * quadratic_form(&self.mass, &self.v) + 0.5 * quadratic_form(&self.stiffness, &self.u)
    }
}

/// f -= C v + K u.
pub fn residual(damping: &BandedMatrix, stiffness: &BandedMatrix, u: &[f64], v: &[f64], f: &mut [f64]) {
    residual_scaled(damping, stiffness, u, v, 1.0, f);
}

/// f -= scale (C v + K u).
pub fn residual_scaled(
    damping: &BandedMatrix,
    stiffness: &BandedMatrix,
    u: &[f64],
    v: &[f64],
    scale: f64,
    f: &mut [f64],
) {
    damping.mul_vec_scaled_add(-scale, v, 1.0, f);
    stiffness.mul_vec_scaled_add(-scale, u, 1.0, f);
}

/// x^T A x.
pub fn quadratic_form(a: &BandedMatrix, x: &[f64]) -> f64 {
    let mut ax = vec![0.0; x.len()];
    a.mul_vec(x, &mut ax);
    ax.iter().zip(x).map(|(p, q)| p * q).sum()
}
