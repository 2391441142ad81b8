//! Hermite cubic shape functions on a two-node beam element and Gauss–Legendre quadrature.
//!
//! Element DOF ordering: `[w1, phi1, w2, phi2]`, displacement (m) and rotation `phi = dw/dx` (rad)
//! at the left and right node. On an element of length `h = 2a` with local coordinate
//! `xi = (x - x_mid) / a` in [-1, 1]:
//!
//! ```text
//! N1 = (1 - xi)^2 (2 + xi) / 4        N2 = a (1 - xi)^2 (1 + xi) / 4
//! N3 = (1 + xi)^2 (2 - xi) / 4        N4 = a (1 + xi)^2 (xi - 1) / 4
//! ```
//! The rotational functions carry the factor `a`; derivatives in x carry `1/a` per order.

/// Values of the four shape functions and their first and second x-derivatives at one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShapeValues {
    /// N (dimensionless for w, m for phi), (4).
    pub n: [f64; 4],
    /// dN/dx (1/m, dimensionless), (4).
    pub dn: [f64; 4],
    /// d2N/dx2 (1/m^2, 1/m), (4).
    pub d2n: [f64; 4],
    /// d3N/dx3 (1/m^3, 1/m^2), constant on the element, (4).
    pub d3n: [f64; 4],
}

/// Shape functions of an element of length `h` (m) at local coordinate `xi` in [-1, 1].
pub fn shape(xi: f64, h: f64) -> ShapeValues {
    let a = 0.5 * h;
    let (m, p) = (1.0 - xi, 1.0 + xi);
    let n = [0.25 * m * m * (2.0 + xi), 0.25 * a * m * m * p, 0.25 * p * p * (2.0 - xi), 0.25 * a * p * p * (xi - 1.0)];
    // d/dxi, then divide by a.
    let dxi = [
        0.75 * (xi * xi - 1.0),
        0.25 * a * (3.0 * xi * xi - 2.0 * xi - 1.0),
        0.75 * (1.0 - xi * xi),
        0.25 * a * (3.0 * xi * xi + 2.0 * xi - 1.0),
    ];
    let d2xi = [1.5 * xi, 0.25 * a * (6.0 * xi - 2.0), -1.5 * xi, 0.25 * a * (6.0 * xi + 2.0)];
    let d3xi = [1.5, 1.5 * a, -1.5, 1.5 * a];
    let dn = dxi.map(|d| d / a);
    let d2n = d2xi.map(|d| d / (a * a));
    let d3n = d3xi.map(|d| d / (a * a * a));
    ShapeValues { n, dn, d2n, d3n }
}

/// Gauss–Legendre points and weights on [-1, 1]. Six points integrate polynomials up to degree 11
/// exactly: the cubic-times-cubic mass products (degree 6) with a quintic damping profile inside.
pub const GAUSS_6: [(f64, f64); 6] = [
    (-0.932_469_514_203_152, 0.171_324_492_379_170_3),
    (-0.661_209_386_466_264_5, 0.360_761_573_048_138_6),
    (-0.238_619_186_083_196_9, 0.467_913_934_572_691_04),
    (0.238_619_186_083_196_9, 0.467_913_934_572_691_04),
    (0.661_209_386_466_264_5, 0.360_761_573_048_138_6),
    (0.932_469_514_203_152, 0.171_324_492_379_170_3),
];
