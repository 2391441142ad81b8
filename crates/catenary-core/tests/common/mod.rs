//! Shared helpers: a single pinned–pinned tensioned beam assembled from the library's elements,
//! and dense generalized eigenvalues through nalgebra (an oracle independent of our solvers).
#![allow(dead_code)]

pub mod lines;
pub mod scenarios;

use catenary_core::element::beam::{beam_element, BeamSection, UniformDamping};
use catenary_core::element::hermite::shape;
use catenary_core::linalg::BandedMatrix;
use nalgebra::{DMatrix, DVector};

/// Contact wire of the seed paper's Table I.
pub const CONTACT_WIRE: BeamSection =
    BeamSection { mass_per_length: 1.068, bending_stiffness: 150.0, tension: 15e3, stiffness_damping: 0.0 };

/// Single-wire beam of `elements` equal elements on [0, length]: DOFs [w_k, phi_k] per node,
/// unconstrained (2 (elements + 1) DOFs).
pub struct Beam {
    pub length: f64,
    pub elements: usize,
    pub mass: BandedMatrix,
    pub stiffness: BandedMatrix,
}

impl Beam {
    pub fn new(section: &BeamSection, length: f64, elements: usize) -> Beam {
        let n = 2 * (elements + 1);
        let h = length / elements as f64;
        let mut mass = BandedMatrix::zeros(n, 3, 3);
        let mut stiffness = BandedMatrix::zeros(n, 3, 3);
        for e in 0..elements {
            let el = beam_element(section, h, 0.0, &UniformDamping(0.0));
            let d = [2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3];
            for i in 0..4 {
                for j in 0..4 {
                    mass.add(d[i], d[j], el.mass[i][j]);
                    stiffness.add(d[i], d[j], el.stiffness[i][j]);
                }
            }
        }
        Beam { length, elements, mass, stiffness }
    }

    pub fn h(&self) -> f64 {
        self.length / self.elements as f64
    }

    /// Pinned ends: w = 0 at the first and last node.
    pub fn pinned_dofs(&self) -> [usize; 2] {
        [0, 2 * self.elements]
    }

    /// Free DOFs of the pinned–pinned beam.
    pub fn free_dofs(&self) -> Vec<usize> {
        let p = self.pinned_dofs();
        (0..2 * (self.elements + 1)).filter(|d| !p.contains(d)).collect()
    }

    /// FE displacement w(x) from the full DOF vector.
    pub fn displacement(&self, q: &[f64], x: f64) -> f64 {
        let h = self.h();
        let e = ((x / h).floor() as usize).min(self.elements - 1);
        let xi = 2.0 * (x - e as f64 * h) / h - 1.0;
        let s = shape(xi, h);
        (0..4).map(|k| s.n[k] * q[2 * e + k]).sum()
    }
}

/// Dense copy of the rows/columns `dofs` of a banded matrix.
pub fn dense_submatrix(a: &BandedMatrix, dofs: &[usize]) -> DMatrix<f64> {
    DMatrix::from_fn(dofs.len(), dofs.len(), |i, j| a.get(dofs[i], dofs[j]))
}

/// Eigenvalues lambda of K x = lambda M x (M SPD), ascending, via Cholesky and a symmetric
/// eigensolver; with the M-orthonormal eigenvectors as columns.
pub fn generalized_eigen(k: &DMatrix<f64>, m: &DMatrix<f64>) -> (Vec<f64>, DMatrix<f64>) {
    let l = m.clone().cholesky().expect("mass matrix SPD").l();
    let l_inv = l.clone().try_inverse().expect("invertible");
    let a = &l_inv * k * l_inv.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let eig = a.symmetric_eigen();
    let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let values = order.iter().map(|&i| eig.eigenvalues[i]).collect();
    let vectors = DMatrix::from_columns(
        &order.iter().map(|&i| l_inv.transpose() * eig.eigenvectors.column(i)).collect::<Vec<DVector<f64>>>(),
    );
    (values, vectors)
}

/// Least-squares slope of log(y) over log(x).
pub fn log_log_slope(x: &[f64], y: &[f64]) -> f64 {
    let lx: Vec<f64> = x.iter().map(|v| v.ln()).collect();
    let ly: Vec<f64> = y.iter().map(|v| v.ln()).collect();
    let n = lx.len() as f64;
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let sxy: f64 = lx.iter().zip(&ly).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = lx.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}
