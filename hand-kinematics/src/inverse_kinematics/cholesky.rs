//! In-place Cholesky factorisation A = L Lᵀ of a small symmetric positive
//! definite matrix, and the two triangular solves, on preallocated buffers.
//!
//! The IK solver factors its damped normal matrix with these every iteration;
//! they touch only the leading `n × n` block and allocate nothing.

use nalgebra::{DMatrix, DVector};

/// Overwrites the lower triangle of `a` (n × n, symmetric, only the lower
/// triangle is read) with L such that A = L Lᵀ:
/// L_jj = √(A_jj − Σ_{k<j} L_jk²), L_ij = (A_ij − Σ_{k<j} L_ik L_jk) / L_jj.
/// Returns `false` (leaving `a` partly overwritten) when a pivot is not
/// strictly positive and finite, i.e. A is not numerically positive definite.
pub(crate) fn factor_in_place(a: &mut DMatrix<f64>) -> bool {
    let n = a.nrows();
    debug_assert_eq!(n, a.ncols());
    for j in 0..n {
        let mut pivot = a[(j, j)];
        for k in 0..j {
            pivot -= a[(j, k)] * a[(j, k)];
        }
        if !(pivot > 0.0 && pivot.is_finite()) {
            return false;
        }
        let l_jj = pivot.sqrt();
        a[(j, j)] = l_jj;
        for i in (j + 1)..n {
            let mut s = a[(i, j)];
            for k in 0..j {
                s -= a[(i, k)] * a[(j, k)];
            }
            a[(i, j)] = s / l_jj;
        }
    }
    true
}

/// Solves L Lᵀ x = b in place (`b` becomes x) with the factor written by
/// [`factor_in_place`]: forward substitution L y = b, then back substitution
/// Lᵀ x = y.
pub(crate) fn solve_in_place(l: &DMatrix<f64>, b: &mut DVector<f64>) {
    let n = l.nrows();
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[(i, k)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in (i + 1)..n {
            s -= l[(k, i)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn solves_a_random_spd_system_like_nalgebra() {
        let m = DMatrix::from_fn(5, 5, |i, j| ((i * 7 + j * 3) % 11) as f64 / 7.0 - 0.6);
        let a = &m * m.transpose() + DMatrix::identity(5, 5) * 0.1;
        let b = DVector::from_fn(5, |i, _| i as f64 - 1.5);
        let mut l = a.clone();
        assert!(factor_in_place(&mut l));
        let mut x = b.clone();
        solve_in_place(&l, &mut x);
        let reference = a.clone().cholesky().unwrap().solve(&b);
        assert_relative_eq!(x, reference, epsilon = 1e-12);
        assert_relative_eq!(&a * &x, b, epsilon = 1e-12);
    }

    #[test]
    fn rejects_an_indefinite_matrix() {
        let mut a = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
        assert!(!factor_in_place(&mut a));
        let mut z = DMatrix::zeros(3, 3);
        assert!(!factor_in_place(&mut z));
    }
}
