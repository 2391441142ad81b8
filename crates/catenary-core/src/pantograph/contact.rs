//! Unilateral penalty contact between pantograph heads and the contact wire, solved inside the
//! catenary's step by a Schur complement on the few contact forces (a bordered system), so the
//! catenary keeps its banded O(n) solve.
//!
//! Contact j (a head on one contact wire: a head touches one wire, or two at an overlap between
//! tension sections) pushes the wire up at its contact point (load vector `g_j`, static wire
//! height `s_j`) and its head down with `F_j = k_c max(0, d_j)`, the penetration being
//! `d_j = y_head(j) + offset_head(j) - (s_j + g_j . u)`; a head carries the sum of its contacts. With Newmark, `u' = u* + beta dt^2 a'`, and the
//! catenary's and chains' accelerations are
//! ```text
//! a_c = x0 + (1-af) sum_k F_k r_k        r_k = A_c^-1 g_k   (influence of contact k)
//! a_j = p0_j - (1-af) F_j h_j            h_j = A_p^-1 e_head
//! ```
//! where x0 and p0 are the accelerations without contact. Substituting into d_j gives
//! `d_j' = b_j - sum_k H_jk F_k`, with `b_j = d_j* + beta dt^2 (p0_j,head - g_j . x0)` and
//! `H_jk = c_k (g_j . r_k + [head(j) = head(k)] h_head(j))`, `c_k = (1-af) beta dt^2`. The forces solve the
//! small linear complementarity problem `F >= 0, F/k_c + H F - b` zero where F > 0 and >= 0 where
//! F = 0; its matrix is symmetric positive definite (a compliance matrix), and the active-set
//! iteration below finds the solution in one pass when contacts do not interact (one pantograph)
//! and in a few when they do.

use super::{PantographModel, PantographState};
use crate::integrate::{nan_max, Newmark};
use crate::linalg::LocalSolve;
use crate::mesh::SparseVector;
use crate::scenario::pantograph::MAX_PANTOGRAPHS;

/// Most contacts: two wires under each pantograph (an overlap).
pub const MAX_CONTACTS: usize = 2 * MAX_PANTOGRAPHS;
const N: usize = MAX_CONTACTS;

/// The coupling of the pantographs to the catenary for the step being solved: contact points,
/// influences and forces. Scratch memory sized once; the pantographs' own states are carried in
/// the simulation's state ([`crate::state::Dynamics`]), their design in its model.
#[derive(Clone, Debug)]
pub struct Contacts {
    /// Contact point of each contact at the new time: load vector on the catenary DOFs.
    pub points: Vec<SparseVector>,
    /// Static contact-wire height at each contact point at the new time (m).
    pub static_height: Vec<f64>,
    /// The pantograph (index into the states) whose head each contact is.
    pub head: Vec<usize>,
    /// Whether each contact's wire is there at the new time (a contact on a tension section the
    /// head is not under carries no force).
    pub present: Vec<bool>,
    /// r_j = A_c^-1 g_j for the current effective matrix, (n_pantographs x n_dofs), zero outside
    /// `influence_window[j]` (rows lo..hi).
    pub influence: Vec<Vec<f64>>,
    pub influence_window: Vec<(usize, usize)>,
    /// Contact forces of the step being solved (N).
    pub force: [f64; N],
}

/// The pantograph states' slots of `contacts`' heads (N).
fn head_forces(contacts: &Contacts, pantographs: usize) -> [f64; MAX_PANTOGRAPHS] {
    let mut total = [0.0; MAX_PANTOGRAPHS];
    for ((&j, &f), &here) in contacts.head.iter().zip(&contacts.force).zip(&contacts.present) {
        if here && j < pantographs {
            total[j] += f;
        }
    }
    total
}

/// Largest |contact force| of `pantographs` now (N; NaN if one is NaN).
#[inline]
pub fn largest_contact_force(pantographs: &[PantographState]) -> f64 {
    pantographs.iter().fold(0.0, |a, p| crate::integrate::nan_max(a, p.contact_force.abs()))
}

/// Predicts every chain (one design per pantograph) for the coming step.
pub fn predict(models: &[PantographModel], pantographs: &mut [PantographState], scheme: &Newmark, dt: f64) {
    for (p, model) in pantographs.iter_mut().zip(models) {
        p.predict(model, scheme, dt);
    }
}

/// The contact forces on the catenary's DOFs, `sum_j g_j F_j` over the present contacts (N)
/// (allocates; start-up).
pub fn contact_load(contacts: &Contacts, dofs: usize) -> Vec<f64> {
    let mut f = vec![0.0; dofs];
    for ((g, &force), &here) in contacts.points.iter().zip(&contacts.force).zip(&contacts.present) {
        if here {
            g.scatter_add(force, &mut f);
        }
    }
    f
}

impl Contacts {
    /// The coupling of pantographs `models` to a catenary with `dofs` unknowns, each at rest
    /// with its uplift as contact force on a wire of static height `wire_heights` (m): one
    /// contact per pantograph.
    pub fn new(models: &[PantographModel], wire_heights: &[f64], dofs: usize) -> Self {
        Self::with_wires(models, wire_heights, 1, dofs)
    }

    /// As [`Contacts::new`] with `wires` contacts per pantograph (contact `wires j + w` is
    /// pantograph j's on its w-th wire), the first present at rest with the uplift, the others
    /// absent until the step places them.
    pub fn with_wires(models: &[PantographModel], wire_heights: &[f64], wires: usize, dofs: usize) -> Self {
        let pantographs = wire_heights.len();
        let count = pantographs * wires;
        assert!(count <= N && models.len() == pantographs, "validated: at most {N} contacts, one design each");
        let mut force = [0.0; N];
        for (j, model) in models.iter().enumerate() {
            force[wires * j] = model.uplift;
        }
        Contacts {
            points: vec![SparseVector::EMPTY; count],
            static_height: (0..count).map(|c| wire_heights[c / wires]).collect(),
            head: (0..count).map(|c| c / wires).collect(),
            present: (0..count).map(|c| c % wires == 0).collect(),
            influence: vec![vec![0.0; dofs]; count],
            influence_window: vec![(0, 0); count],
            force,
        }
    }

    pub fn count(&self) -> usize {
        self.points.len()
    }

    /// Recomputes the influences r_j = A_c^-1 g_j for the catenary's factored effective matrix
    /// `lu`, whose `constrained` rows are identity rows with zero right-hand side. Each is a local
    /// solve ([`LocalSolve`]): O(window), not O(n).
    pub fn update_influence<L: LocalSolve + ?Sized>(&mut self, lu: &mut L, constrained: &[usize]) {
        for j in 0..self.points.len() {
            if !self.present[j] {
                continue;
            }
            let g = &self.points[j];
            let mut dofs = [0usize; 8];
            let mut coefs = [0.0; 8];
            let mut m = 0;
            for (&d, &c) in g.dofs().iter().zip(g.coefs()) {
                if !constrained.contains(&d) {
                    dofs[m] = d;
                    coefs[m] = c;
                    m += 1;
                }
            }
            let window = self.influence_window[j];
            self.influence_window[j] = lu.solve_sparse_local(&dofs[..m], &coefs[..m], &mut self.influence[j], window);
        }
    }

    /// Solves for the contact forces given the catenary's predicted displacement `u_pred` and its
    /// acceleration without contact `acceleration` (x0, in place: on return it holds a_c).
    /// Returns whether the contact set needed more than one pass.
    pub fn solve(
        &mut self,
        models: &[PantographModel],
        pantographs: &[PantographState],
        scheme: &Newmark,
        dt: f64,
        u_pred: &[f64],
        acceleration: &mut [f64],
    ) -> bool {
        let du_da = scheme.displacement_coefficient(dt);
        let ck = scheme.new_force_weight() * du_da;
        // The present contacts, compacted: index[i] is the i-th present one.
        let mut index = [0usize; N];
        let mut n = 0;
        for (j, _) in self.present.iter().enumerate().filter(|(_, &here)| here) {
            index[n] = j;
            n += 1;
        }
        let mut b = [0.0; N];
        let mut h = [[0.0; N]; N];
        for (i, &j) in index[..n].iter().enumerate() {
            let p = self.head[j];
            let (y_head, a_head) = pantographs[p].predicted_head();
            let g = &self.points[j];
            let penetration = y_head + pantographs[p].contact_offset - (self.static_height[j] + g.dot(u_pred));
            b[i] = penetration + du_da * (a_head - g.dot(acceleration));
            for (l, &k) in index[..n].iter().enumerate() {
                h[i][l] = ck * g.dot(&self.influence[k]);
                if self.head[k] == p {
                    // Both press the same head: its compliance couples them.
                    h[i][l] += ck * models[p].head_compliance();
                }
            }
            h[i][i] += 1.0 / models[p].contact_stiffness;
        }
        let mut compact = [0.0; N];
        let extra_passes = solve_complementarity(n, &h, &b, &mut compact) > 1;
        self.force = [0.0; N];
        for (i, &j) in index[..n].iter().enumerate() {
            self.force[j] = compact[i];
        }
        let w = scheme.new_force_weight();
        for k in 0..self.count() {
            let f = self.force[k];
            let (lo, hi) = self.influence_window[k];
            if f != 0.0 {
                for (a, r) in acceleration[lo..hi].iter_mut().zip(&self.influence[k][lo..hi]) {
                    *a += w * f * r;
                }
            }
        }
        extra_passes
    }

    /// Correctors of every chain with the step's forces; returns max |y| (m).
    pub fn correct(
        &self,
        models: &[PantographModel],
        pantographs: &mut [PantographState],
        scheme: &Newmark,
        dt: f64,
    ) -> f64 {
        let mut largest = 0.0_f64;
        let forces = head_forces(self, pantographs.len());
        for ((p, &f), model) in pantographs.iter_mut().zip(&forces).zip(models) {
            largest = nan_max(largest, p.correct(model, scheme, dt, f));
        }
        largest
    }
}

/// Solves `F >= 0`, `w = H F - b >= 0`, `F_j w_j = 0` for a symmetric positive definite `H`
/// (n <= 16) by the active-set (principal pivoting) iteration, starting from the contacts with
/// `b > 0`. Returns the passes taken. Allocates nothing.
pub fn solve_complementarity(n: usize, h: &[[f64; N]; N], b: &[f64; N], force: &mut [f64; N]) -> usize {
    let mut active = [false; N];
    for j in 0..n {
        active[j] = b[j] > 0.0;
    }
    // Each pass moves at least one index; a PD matrix guarantees termination, the cap guards
    // round-off cycling.
    let max_passes = 2 * n + 2;
    let mut passes = 0;
    loop {
        passes += 1;
        solve_active(n, h, b, &active, force);
        let mut changed = false;
        for j in 0..n {
            if active[j] && force[j] < 0.0 {
                active[j] = false;
                changed = true;
            } else if !active[j] {
                let gap: f64 = (0..n).map(|k| h[j][k] * force[k]).sum::<f64>() - b[j];
                if gap < 0.0 {
                    active[j] = true;
                    changed = true;
                }
            }
        }
        if !changed || passes >= max_passes {
            break;
        }
    }
    for f in force.iter_mut().take(n) {
        *f = f.max(0.0);
    }
    passes
}

/// F_S = H_SS^-1 b_S on the active set, 0 elsewhere (Gaussian elimination; H is PD).
fn solve_active(n: usize, h: &[[f64; N]; N], b: &[f64; N], active: &[bool; N], force: &mut [f64; N]) {
    let mut index = [0usize; N];
    let mut m = 0;
    for j in 0..n {
        force[j] = 0.0;
        if active[j] {
            index[m] = j;
            m += 1;
        }
    }
    let mut a = [[0.0; N]; N];
    let mut x = [0.0; N];
    for r in 0..m {
        for c in 0..m {
            a[r][c] = h[index[r]][index[c]];
        }
        x[r] = b[index[r]];
    }
    for p in 0..m {
        for r in p + 1..m {
            let l = a[r][p] / a[p][p];
            for c in p..m {
                a[r][c] -= l * a[p][c];
            }
            x[r] -= l * x[p];
        }
    }
    for p in (0..m).rev() {
        let s: f64 = (p + 1..m).map(|c| a[p][c] * x[c]).sum();
        x[p] = (x[p] - s) / a[p][p];
    }
    for r in 0..m {
        force[index[r]] = x[r];
    }
}
