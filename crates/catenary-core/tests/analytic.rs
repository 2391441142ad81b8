//! The beam element against closed-form solutions of the pinned–pinned tensioned beam.

mod common;
use catenary_core::element::hermite::GAUSS_6;
use catenary_core::linalg::BandedLu;
use common::*;
use std::f64::consts::PI;

/// omega_n = (n pi / L)^2 sqrt(EI / rhoA) sqrt(1 + T L^2 / (EI n^2 pi^2))
fn closed_form_omega(n: usize, l: f64) -> f64 {
    let s = CONTACT_WIRE;
    let n = n as f64;
    (n * PI / l).powi(2)
        * (s.bending_stiffness / s.mass_per_length).sqrt()
        * (1.0 + s.tension * l * l / (s.bending_stiffness * n * n * PI * PI)).sqrt()
}

#[test]
fn eigenfrequencies_match_closed_form_first_ten_modes() {
    // 60 m contact wire (one Table I span), 200 elements (the paper's mesh, h = 0.3 m).
    let beam = Beam::new(&CONTACT_WIRE, 60.0, 200);
    let free = beam.free_dofs();
    let (lambda, _) = generalized_eigen(&dense_submatrix(&beam.stiffness, &free), &dense_submatrix(&beam.mass, &free));
    let mut worst = 0.0_f64;
    for n in 1..=10 {
        let fe = lambda[n - 1].sqrt();
        let exact = closed_form_omega(n, 60.0);
        let rel = (fe - exact).abs() / exact;
        worst = worst.max(rel);
        // Cubic Hermite eigenvalue error ~ (n h / L)^4: ~1e-8 here; 0.1 % is the bar.
        assert!(rel < 1e-3, "mode {n}: FE {fe} rad/s vs closed form {exact} rad/s, rel {rel:e}");
    }
    eprintln!("eigenfrequencies, modes 1-10: largest relative error {worst:e}");
}

/// Upward point load P at x = c on a pinned–pinned beam with tension, k^2 = T / EI.
fn closed_form_deflection(p: f64, c: f64, l: f64, x: f64) -> f64 {
    let s = CONTACT_WIRE;
    let k = (s.tension / s.bending_stiffness).sqrt();
    let (a, b) = if x <= c { (x, l - c) } else { (l - x, c) };
    // w = P/T [ a b / L - sinh(k b) sinh(k a) / (k sinh(k L)) ], written with exponentials that
    // cannot overflow: sinh(kb) sinh(ka) / sinh(kL) = exp(k(a + b - L)) (1 - e^-2kb)(1 - e^-2ka) / (2 (1 - e^-2kL)).
    let ratio = (k * (a + b - l)).exp() * (1.0 - (-2.0 * k * b).exp()) * (1.0 - (-2.0 * k * a).exp())
        / (2.0 * (1.0 - (-2.0 * k * l).exp()));
    p / s.tension * (a * b / l - ratio / k)
}

fn static_l2_error(elements: usize) -> (f64, f64) {
    let (l, c, p) = (10.0, 3.0, 100.0);
    let beam = Beam::new(&CONTACT_WIRE, l, elements);
    let mut k = beam.stiffness.clone();
    let mut f = vec![0.0; k.dim()];
    let load_node = (c / beam.h()).round() as usize;
    assert!((load_node as f64 * beam.h() - c).abs() < 1e-12, "load on a node");
    f[2 * load_node] = p;
    for d in beam.pinned_dofs() {
        k.constrain(d, 1.0);
    }
    BandedLu::factor(&k).unwrap().solve_in_place(&mut f);
    let q = f;
    // L2 error over the beam, 6-point Gauss per element.
    let h = beam.h();
    let mut err2 = 0.0;
    let mut norm2 = 0.0;
    for e in 0..elements {
        for &(xi, w) in GAUSS_6.iter() {
            let x = e as f64 * h + 0.5 * h * (xi + 1.0);
            let exact = closed_form_deflection(p, c, l, x);
            let d = beam.displacement(&q, x) - exact;
            err2 += 0.5 * h * w * d * d;
            norm2 += 0.5 * h * w * exact * exact;
        }
    }
    (h, (err2 / norm2).sqrt())
}

#[test]
fn static_point_load_matches_closed_form_with_fourth_order_convergence() {
    // L = 10 m, k = sqrt(T/EI) = 10 /m: boundary layers 0.1 m wide at the load;
    // h k from 1.25 to 0.16: asymptotic (successive error ratios -> 16), and above the round-off
    // floor that sets in beyond about 800 elements (~1e-9).
    let meshes = [80, 160, 320, 640];
    let (hs, errors): (Vec<f64>, Vec<f64>) = meshes.iter().map(|&n| static_l2_error(n)).unzip();
    let slope = log_log_slope(&hs, &errors);
    // Cubic Hermite elements: L2 displacement error O(h^4).
    assert!((slope - 4.0).abs() < 0.2, "fitted order {slope}, errors {errors:?}");
    eprintln!("static point load: fitted L2 order {slope:.3}, errors {errors:?}");
    assert!(errors[0] < 2e-5, "relative L2 error {} on the coarsest mesh", errors[0]);
}

#[test]
fn element_matrices_match_textbook_closed_forms() {
    use catenary_core::element::beam::{beam_element, BeamSection, UniformDamping};
    // Consistent mass rhoA h / 420 [156, 22h, 54, -13h; ...]; bending EI / h^3 [12, 6h, -12, 6h; ...];
    // geometric T / (30 h) [36, 3h, -36, 3h; 3h, 4h^2, -3h, -h^2; ...] (Przemieniecki).
    let (h, rho_a, ei, t) = (0.3, 1.068, 150.0, 15e3);
    let el = beam_element(
        &BeamSection { mass_per_length: rho_a, bending_stiffness: ei, tension: t, stiffness_damping: 0.0 },
        h,
        0.0,
        &UniformDamping(0.0),
    );
    let m = [
        [156.0, 22.0 * h, 54.0, -13.0 * h],
        [22.0 * h, 4.0 * h * h, 13.0 * h, -3.0 * h * h],
        [54.0, 13.0 * h, 156.0, -22.0 * h],
        [-13.0 * h, -3.0 * h * h, -22.0 * h, 4.0 * h * h],
    ];
    let kb = [
        [12.0, 6.0 * h, -12.0, 6.0 * h],
        [6.0 * h, 4.0 * h * h, -6.0 * h, 2.0 * h * h],
        [-12.0, -6.0 * h, 12.0, -6.0 * h],
        [6.0 * h, 2.0 * h * h, -6.0 * h, 4.0 * h * h],
    ];
    let kg = [
        [36.0, 3.0 * h, -36.0, 3.0 * h],
        [3.0 * h, 4.0 * h * h, -3.0 * h, -h * h],
        [-36.0, -3.0 * h, 36.0, -3.0 * h],
        [3.0 * h, -h * h, -3.0 * h, 4.0 * h * h],
    ];
    for i in 0..4 {
        for j in 0..4 {
            let me = rho_a * h / 420.0 * m[i][j];
            let ke = ei / h.powi(3) * kb[i][j] + t / (30.0 * h) * kg[i][j];
            // Quadrature is exact for these polynomials: agreement to round-off (1e-12 relative).
            assert!((el.mass[i][j] - me).abs() <= 1e-12 * rho_a * h, "M[{i}][{j}]");
            assert!((el.stiffness[i][j] - ke).abs() <= 1e-12 * (ei / h.powi(3) * 12.0 + t / h), "K[{i}][{j}]");
        }
    }
}
