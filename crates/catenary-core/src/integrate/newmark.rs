//! Newmark's method, model.md section 5, in acceleration form:
//! ```text
//! u* = u + dt v + dt^2 (1/2 - beta) a          (predictor)
//! v* = v + dt (1 - gamma) a
//! (M + gamma dt C + beta dt^2 K) a' = F' - C v* - K u*
//! u' = u* + beta dt^2 a'                       (corrector)
//! v' = v* + gamma dt a'
//! ```
//! `// (u, v, a, F') -> (u', v', a')`. Unconditionally stable for linear time-invariant systems when
//! gamma >= 1/2 and beta >= (2 gamma + 1)^2 / 16.

use crate::linalg::{BandedLu, BandedMatrix, FactorError};

/// Newmark parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Newmark {
    pub gamma: f64,
    pub beta: f64,
}

impl Newmark {
    /// gamma = 1/2, beta = 1/4: trapezoidal rule, energy conserving.
    pub fn average_acceleration() -> Self {
        Newmark { gamma: 0.5, beta: 0.25 }
    }

    /// Coefficients (of M, C, K) of the effective matrix `M + gamma dt C + beta dt^2 K`.
    pub fn effective_coefficients(&self, dt: f64) -> (f64, f64, f64) {
        (1.0, self.gamma * dt, self.beta * dt * dt)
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
        let mut largest = 0.0_f64;
        for i in 0..u.len() {
            u[i] = u_pred[i] + cu * a_new[i];
            v[i] = v_pred[i] + cv * a_new[i];
            let m = u[i].abs();
            // A NaN sticks, so that the caller sees a non-finite state.
            if m.is_nan() || m > largest {
                largest = m;
            }
        }
        largest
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
        let mut a = f0.to_vec();
        residual(&damping, &stiffness, &u0, &v0, &mut a);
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
        })
    }

    /// Advances one step with the load F at the new time. Allocates nothing.
    pub fn step(&mut self, force_new: &[f64]) {
        self.scheme.predict(self.dt, &self.u, &self.v, &self.a, &mut self.u_pred, &mut self.v_pred);
        self.rhs.copy_from_slice(force_new);
        residual(&self.damping, &self.stiffness, &self.u_pred, &self.v_pred, &mut self.rhs);
        self.effective.solve_in_place(&mut self.rhs);
        std::mem::swap(&mut self.a, &mut self.rhs);
        self.scheme.correct(self.dt, &self.u_pred, &self.v_pred, &self.a, &mut self.u, &mut self.v);
    }

    /// Kinetic plus strain energy, `v^T M v / 2 + u^T K u / 2` (J).
    pub fn energy(&self) -> f64 {
        0.5 * quadratic_form(&self.mass, &self.v) + 0.5 * quadratic_form(&self.stiffness, &self.u)
    }
}

/// f -= C v + K u.
pub fn residual(damping: &BandedMatrix, stiffness: &BandedMatrix, u: &[f64], v: &[f64], f: &mut [f64]) {
    damping.mul_vec_scaled_add(-1.0, v, 1.0, f);
    stiffness.mul_vec_scaled_add(-1.0, u, 1.0, f);
}

/// x^T A x.
pub fn quadratic_form(a: &BandedMatrix, x: &[f64]) -> f64 {
    let mut ax = vec![0.0; x.len()];
    a.mul_vec(x, &mut ax);
    ax.iter().zip(x).map(|(p, q)| p * q).sum()
}
