//! In-place Cholesky factorisation A = L Lᵀ of a small symmetric positive
//! definite matrix, and the two triangular solves, on preallocated buffers.
//!
//! The IK solver factors its damped normal matrix with these every iteration;
//! they touch only the leading `n × n` block and allocate nothing.

/// Dot product of two equally long slices (contiguous, so it vectorises).
#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Factors the n × n symmetric matrix A held row by row in `a`
/// (`a[i * n + k]` = A_ik; only the lower triangle k ≤ i is read) into
/// A = L Lᵀ, overwriting that triangle with L:
/// L_jj = √(A_jj − Σ_{k<j} L_jk²), L_ij = (A_ij − Σ_{k<j} L_ik L_jk) / L_jj.
/// Rows are contiguous, so the sums run over contiguous slices.
/// Returns `false` (leaving `a` partly overwritten) when a pivot is not
/// strictly positive and finite, i.e. A is not numerically positive definite.
pub(crate) fn factor_in_place(a: &mut [f64], n: usize) -> bool {
    debug_assert_eq!(a.len(), n * n);
    for j in 0..n {
        let row_j = j * n;
        let pivot = a[row_j + j] - dot(&a[row_j..row_j + j], &a[row_j..row_j + j]);
        if !(pivot > 0.0 && pivot.is_finite()) {
            return false;
        }
        let l_jj = pivot.sqrt();
        a[row_j + j] = l_jj;
        for i in (j + 1)..n {
            let row_i = i * n;
            let s = a[row_i + j] - dot(&a[row_i..row_i + j], &a[row_j..row_j + j]);
            a[row_i + j] = s / l_jj;
        }
    }
    true
}

/// Solves L Lᵀ x = b in place (`b` becomes x) with the factor written by
/// [`factor_in_place`]: forward substitution L y = b, then back substitution
/// Lᵀ x = y.
pub(crate) fn solve_in_place(l: &[f64], n: usize, b: &mut [f64]) {
    for i in 0..n {
        let row = &l[i * n..i * n + i];
        b[i] = (b[i] - dot(row, &b[..i])) / l[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in (i + 1)..n {
            s -= l[k * n + i] * b[k];
        }
        b[i] = s / l[i * n + i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use nalgebra::{DMatrix, DVector};

    #[test]
    fn solves_a_random_spd_system_like_nalgebra() {
        let m = DMatrix::from_fn(5, 5, |i, j| ((i * 7 + j * 3) % 11) as f64 / 7.0 - 0.6);
        let a = &m * m.transpose() + DMatrix::identity(5, 5) * 0.1;
        let b = DVector::from_fn(5, |i, _| i as f64 - 1.5);
        // Row by row = the transpose of nalgebra's column-major storage,
        // which for a symmetric matrix is the same buffer.
        let mut l = a.as_slice().to_vec();
        assert!(factor_in_place(&mut l, 5));
        let mut x = b.clone();
        solve_in_place(&l, 5, x.as_mut_slice());
        let reference = a.clone().cholesky().unwrap().solve(&b);
        assert_relative_eq!(x, reference, epsilon = 1e-12);
        assert_relative_eq!(&a * &x, b, epsilon = 1e-12);
    }

    #[test]
    fn rejects_an_indefinite_matrix() {
        let mut a = [1.0, 2.0, 2.0, 1.0];
        assert!(!factor_in_place(&mut a, 2));
        let mut z = [0.0; 9];
        assert!(!factor_in_place(&mut z, 3));
    }
}
