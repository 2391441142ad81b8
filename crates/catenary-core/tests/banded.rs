//! Banded LU against nalgebra's dense LU on random banded matrices.

use catenary_core::linalg::{BandedLu, BandedMatrix};
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;

/// Random banded matrix, made diagonally dominant (the class Newmark produces: M-dominated).
fn banded_strategy() -> impl Strategy<Value = (BandedMatrix, Vec<f64>)> {
    band_strategy(1usize..120, 0usize..8, 0usize..8)
}

/// The catenary's band (kl = ku = 7), which takes the compile-time kernels above n = 16.
fn catenary_band_strategy() -> impl Strategy<Value = (BandedMatrix, Vec<f64>)> {
    band_strategy(1usize..300, 7usize..8, 7usize..8)
}

fn band_strategy(
    n: std::ops::Range<usize>,
    kl: std::ops::Range<usize>,
    ku: std::ops::Range<usize>,
) -> impl Strategy<Value = (BandedMatrix, Vec<f64>)> {
    (n, kl, ku).prop_flat_map(|(n, kl, ku)| {
        let w = kl + ku + 1;
        (proptest::collection::vec(-1.0f64..1.0, n * w), proptest::collection::vec(-1.0f64..1.0, n)).prop_map(
            move |(vals, b)| {
                let mut a = BandedMatrix::zeros(n, kl, ku);
                for i in 0..n {
                    for j in i.saturating_sub(kl)..=(i + ku).min(n - 1) {
                        a.set(i, j, vals[i * w + (j + kl - i)]);
                    }
                    a.add(i, i, (kl + ku + 1) as f64);
                }
                (a, b)
            },
        )
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, rng_seed: proptest::test_runner::RngSeed::Fixed(2016), ..ProptestConfig::default() })]

    #[test]
    fn banded_lu_matches_dense_lu((a, b) in banded_strategy()) {
        check_against_dense(a, b)?;
    }

    #[test]
    fn catenary_band_lu_matches_dense_lu((a, b) in catenary_band_strategy()) {
        check_against_dense(a, b)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 100, rng_seed: proptest::test_runner::RngSeed::Fixed(77), ..ProptestConfig::default() })]

    /// The windowed sparse solve against the full solve, on diagonally dominant bands (whose
    /// inverse decays) with a random point right-hand side, solved twice into the same vector (the
    /// second time reusing the first window): equal to round-off, and zero outside the window.
    #[test]
    fn local_sparse_solve_matches_full_solve(
        (a, _) in band_strategy(20usize..400, 0usize..8, 0usize..8),
        at in 0.0f64..1.0, coefs in proptest::collection::vec(-1.0f64..1.0, 4),
    ) {
        let n = a.dim();
        let lu = BandedLu::factor(&a).unwrap();
        let mut x = vec![0.0; n];
        let mut window = (0, 0);
        for shift in [0usize, 3] {
            let first = ((at * n as f64) as usize + shift).min(n - 4);
            let dofs = [first, first + 1, first + 2, first + 3];
            let mut reference = vec![0.0; n];
            for (&d, &c) in dofs.iter().zip(&coefs) { reference[d] += c; }
            lu.solve_in_place(&mut reference);
            window = lu.solve_sparse_local(&dofs, &coefs, &mut x, window);
            let peak = reference.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            for i in 0..n {
                prop_assert!((x[i] - reference[i]).abs() <= 64.0 * f64::EPSILON * peak, "x[{}] = {} vs {}", i, x[i], reference[i]);
                if i < window.0 || i >= window.1 { prop_assert_eq!(x[i], 0.0); }
            }
        }
    }
}

fn check_against_dense(a: BandedMatrix, b: Vec<f64>) -> Result<(), TestCaseError> {
    {
        let n = a.dim();
        let mut x = b.clone();
        BandedLu::factor(&a).unwrap().solve_in_place(&mut x);
        let dense = DMatrix::from_row_slice(n, n, &a.to_dense());
        let reference = dense.clone().lu().solve(&DVector::from_vec(b.clone())).unwrap();
        // Both are backward stable; on diagonally dominant matrices (condition <= ~3) the forward
        // error is bounded by a small multiple of n eps: allow 8 n eps (faer's test tolerance).
        let tol = 8.0 * n as f64 * f64::EPSILON * reference.amax().max(1.0);
        for i in 0..n {
            prop_assert!((x[i] - reference[i]).abs() <= tol, "x[{}] = {} vs {}", i, x[i], reference[i]);
        }
        // And the product agrees with the dense product.
        let mut y = vec![0.0; n];
        a.mul_vec(&x, &mut y);
        let y_dense = &dense * DVector::from_vec(x.clone());
        for i in 0..n {
            prop_assert!((y[i] - y_dense[i]).abs() <= 1e-12 * (1.0 + y_dense[i].abs()));
        }
    }
    Ok(())
}

#[test]
fn singular_matrix_reports_the_pivot() {
    let mut a = BandedMatrix::zeros(3, 1, 1);
    a.set(0, 0, 1.0);
    a.set(1, 1, 0.0);
    a.set(2, 2, 1.0);
    let err = BandedLu::factor(&a).unwrap_err();
    assert!(err.to_string().contains("pivot 1"), "{err}");
}
