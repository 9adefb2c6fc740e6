//! The fixed-size dense solve of the accelerations (no heap).

use nalgebra::{SMatrix, SVector};

/// Solves `a x = b` by Gaussian elimination with partial pivoting (fixed size, no heap).
/// `None` when a pivot is zero or not finite, or when the pivot ratio shows `a` is
/// numerically singular.
pub(super) fn solve_dense<const N: usize>(
    mut a: SMatrix<f64, N, N>,
    mut b: SVector<f64, N>,
) -> Option<SVector<f64, N>> {
    let scale = a.amax();
    if !(scale.is_finite() && scale > 0.0) {
        return None;
    }
    for k in 0..N {
        let mut p = k;
        for i in k + 1..N {
            if a[(i, k)].abs() > a[(p, k)].abs() {
                p = i;
            }
        }
        let pivot = a[(p, k)];
        if pivot.is_nan() || pivot.abs() <= 1e-14 * scale {
            return None;
        }
        if p != k {
            a.swap_rows(p, k);
            b.swap_rows(p, k);
        }
        for i in k + 1..N {
            let f = a[(i, k)] / pivot;
            if f != 0.0 {
                for j in k..N {
                    a[(i, j)] -= f * a[(k, j)];
                }
                b[i] -= f * b[k];
            }
        }
    }
    for k in (0..N).rev() {
        let mut s = b[k];
        for j in k + 1..N {
            s -= a[(k, j)] * b[j];
        }
        b[k] = s / a[(k, k)];
    }
    Some(b)
}
