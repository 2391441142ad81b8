//! Band kernels with the bandwidth known at compile time (the catenary's kl = ku = 7).
//!
//! Same arithmetic as the generic loops in [`super::lu`] and [`super::banded`], in the same order,
//! but on fixed-size row segments: no bounds checks in the inner loops, which unroll and
//! vectorise. Rows away from the matrix edges take these paths; the first and last KL or KU rows
//! keep the generic code. What it buys is measured in `benches/moving_step.rs`.

/// `a . b` for fixed-size segments, with four partial sums: a single running sum would make each
/// row wait on N dependent additions (strict floating-point order forbids the compiler to split
/// it); four chains quarter that latency.
#[inline(always)]
fn dot<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    let mut s = [0.0; 4];
    for j in 0..N {
        s[j % 4] += a[j] * b[j];
    }
    (s[0] + s[1]) + (s[2] + s[3])
}

#[inline(always)]
fn seg<const N: usize>(s: &[f64], start: usize) -> &[f64; N] {
    s[start..start + N].try_into().expect("segment in range")
}

/// One elimination step for pivot k with all KL rows below and KU columns right of it inside the
/// matrix: `A[k+d][k] /= pivot; A[k+d][k+1..=k+KU] -= l A[k][k+1..=k+KU]`.
#[inline(always)]
pub(super) fn eliminate<const KL: usize, const KU: usize, const W: usize>(data: &mut [f64], k: usize, inv_pivot: f64) {
    let (head, tail) = data.split_at_mut((k + 1) * W);
    let pivot_row: [f64; KU] = *seg::<KU>(head, k * W + KL + 1);
    for d in 1..=KL {
        let row = &mut tail[(d - 1) * W..d * W];
        let col_k = KL - d;
        let l = row[col_k] * inv_pivot;
        row[col_k] = l;
        if l != 0.0 {
            let target: &mut [f64; KU] = (&mut row[col_k + 1..col_k + 1 + KU]).try_into().expect("segment in range");
            for j in 0..KU {
                target[j] -= l * pivot_row[j];
            }
        }
    }
}

/// Forward substitution with the unit lower triangle, column by column ("right-looking"): once
/// x[k] is final, `x[k+d] -= L[k+d][k] x[k]` for d = 1..=KL. The critical path is one multiply-add
/// per row, where a row-wise dot product would wait on loads of the value just stored.
/// Pivots `0..n-KL` use the kernel; the caller finishes the last KL rows' columns generically.
#[inline(always)]
pub(super) fn forward_columns<const KL: usize, const W: usize>(data: &[f64], x: &mut [f64]) {
    let n = x.len();
    for k in 0..n - KL {
        let xk = x[k];
        let below: &mut [f64; KL] = (&mut x[k + 1..k + 1 + KL]).try_into().expect("segment in range");
        for d in 1..=KL {
            // L[k+d][k] sits in row k+d at offset KL-d.
            below[d - 1] -= data[(k + d) * W + KL - d] * xk;
        }
    }
}

/// Back substitution with U, column by column: x[k] = x[k] / U[k][k], then
/// `x[k-d] -= U[k-d][k] x[k]` for d = 1..=KU. Columns `n-1` down to `KU` use the kernel.
#[inline(always)]
pub(super) fn backward_columns<const KL: usize, const KU: usize, const W: usize>(
    data: &[f64],
    inv_pivot: &[f64],
    x: &mut [f64],
) {
    let n = x.len();
    for k in (KU..n).rev() {
        let xk = x[k] * inv_pivot[k];
        x[k] = xk;
        let above: &mut [f64; KU] = (&mut x[k - KU..k]).try_into().expect("segment in range");
        for d in 1..=KU {
            // U[k-d][k] sits in row k-d at offset KL+d.
            above[KU - d] -= data[(k - d) * W + KL + d] * xk;
        }
    }
}

/// Row i of A x for KL <= i < n - KU: the whole band row against x[i-KL..=i+KU].
#[inline(always)]
pub(super) fn row_product<const KL: usize, const W: usize>(data: &[f64], x: &[f64], i: usize) -> f64 {
    dot(seg::<W>(data, i * W), seg::<W>(x, i - KL))
}
