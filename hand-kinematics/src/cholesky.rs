//! The Cholesky factorisation A = L Lᵀ of a symmetric positive definite
//! matrix in place, and its solves, on caller-owned buffers (no allocation):
//! the one factorisation of the dexhand crates (IK steps, the mass matrix,
//! the implicit step matrix, the joint-stop blocks, the task-space inverse).

/// The pivot at which [`cholesky_in_place`] stopped: A is not (numerically)
/// positive definite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NonPositivePivot {
    /// Index j of the pivot (the row and column of A).
    pub index: usize,
    /// The pivot d_j = A_jj − Σ_{k<j} L_jk², which is not finite or not
    /// above the minimum pivot.
    pub value: f64,
}

/// Factors the n × n symmetric matrix A stored column by column in the
/// first n² entries of `a` (`a[i + j n]` = A_ij; only the lower triangle
/// i ≥ j is read) into A = L Lᵀ, writing L over that triangle and zeroing
/// the strict upper one (so `a` holds L itself). Left-looking, one column at
/// a time, each updated by contiguous axpys of the columns before it (but
/// those with L_jk = 0: the factor of a tree's mass matrix is block diagonal
/// by branch, and a hand's costs the work of its fingers' blocks):
///
/// d_j = A_jj − Σ_{k<j} L_jk², L_jj = √d_j,
/// L_ij = (A_ij − Σ_{k<j} L_ik L_jk) / L_jj (i > j).
///
/// Every pivot d_j must be finite and greater than `min_pivot` (0 for
/// positive definiteness; a positive value, such as a tolerance times the
/// largest diagonal entry, refuses nearly singular matrices); the first that
/// is not is returned, with `a` partly overwritten. Panics when `a` has
/// fewer than n² entries.
///
/// ```
/// use hand_kinematics::{cholesky_in_place, cholesky_solve_in_place};
/// // A = [[4, 2], [2, 3]] = L Lᵀ with L = [[2, 0], [1, √2]].
/// let mut a = [4.0, 2.0, 2.0, 3.0];
/// cholesky_in_place(&mut a, 2, 0.0).unwrap();
/// assert_eq!(a[..3], [2.0, 1.0, 0.0]);
/// assert!((a[3] - 2f64.sqrt()).abs() < 1e-15);
/// let mut x = [8.0, 8.0]; // A (1, 2)
/// cholesky_solve_in_place(&a, 2, &mut x);
/// assert!((x[0] - 1.0).abs() < 1e-15 && (x[1] - 2.0).abs() < 1e-15);
/// let err = cholesky_in_place(&mut [1.0, 2.0, 2.0, 1.0], 2, 0.0).unwrap_err();
/// assert_eq!((err.index, err.value), (1, -3.0));
/// ```
pub fn cholesky_in_place(a: &mut [f64], n: usize, min_pivot: f64) -> Result<(), NonPositivePivot> {
    let a = &mut a[..n * n];
    for j in 0..n {
        let (done, rest) = a.split_at_mut(j * n);
        let column = &mut rest[..n];
        column[..j].fill(0.0);
        for k in 0..j {
            let previous = &done[k * n..(k + 1) * n];
            let l_jk = previous[j];
            if l_jk == 0.0 {
                // Columns of unrelated branches of a tree (another finger).
                continue;
            }
            for (entry, l_ik) in column[j..].iter_mut().zip(&previous[j..]) {
                *entry -= l_ik * l_jk;
            }
        }
        let pivot = column[j];
        if !(pivot.is_finite() && pivot > min_pivot && pivot > 0.0) {
            return Err(NonPositivePivot {
                index: j,
                value: pivot,
            });
        }
        let l_jj = pivot.sqrt();
        column[j] = l_jj;
        let inverse = 1.0 / l_jj;
        for entry in &mut column[j + 1..] {
            *entry *= inverse;
        }
    }
    Ok(())
}

/// Solves A x = b in place (`b` becomes x, length n) with the factor L of
/// [`cholesky_in_place`] in `l`: L y = b column by column (skipping y_j = 0), then Lᵀ x = y
/// by dot products with the columns of L.
pub fn cholesky_solve_in_place(l: &[f64], n: usize, b: &mut [f64]) {
    let b = &mut b[..n];
    for j in 0..n {
        let column = &l[j * n..(j + 1) * n];
        let y = b[j] / column[j];
        b[j] = y;
        if y == 0.0 {
            continue;
        }
        for (entry, l_ij) in b[j + 1..].iter_mut().zip(&column[j + 1..]) {
            *entry -= l_ij * y;
        }
    }
    for i in (0..n).rev() {
        let column = &l[i * n..(i + 1) * n];
        let s: f64 = column[i + 1..]
            .iter()
            .zip(&b[i + 1..])
            .map(|(l_ki, x_k)| l_ki * x_k)
            .sum();
        b[i] = (b[i] - s) / column[i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    /// A symmetric positive definite n × n matrix with entries of order 1.
    fn spd(n: usize) -> DMatrix<f64> {
        let b = DMatrix::from_fn(n, n, |i, j| ((i * 7 + j * 3) % 11) as f64 / 5.0 - 1.0);
        &b * b.transpose() + DMatrix::identity(n, n)
    }

    #[test]
    fn factor_and_solve_agree_with_nalgebra() {
        for n in [1, 2, 4, 16, 22] {
            let a = spd(n);
            let mut l = a.clone();
            cholesky_in_place(l.as_mut_slice(), n, 0.0).unwrap();
            let reference = a.clone().cholesky().unwrap();
            let expected = reference.l();
            assert!((&l - &expected).amax() < 1e-12 * expected.amax(), "n = {n}");
            let b = DVector::from_fn(n, |i, _| i as f64 - 1.5);
            let mut x = b.clone();
            cholesky_solve_in_place(l.as_slice(), n, x.as_mut_slice());
            assert!((&a * &x - &b).amax() < 1e-12, "n = {n}");
        }
    }

    #[test]
    fn the_first_bad_pivot_is_reported() {
        let mut a = spd(5);
        a[(3, 3)] = -100.0;
        let err = cholesky_in_place(a.as_mut_slice(), 5, 0.0).unwrap_err();
        assert_eq!(err.index, 3);
        assert!(err.value < 0.0);
        // A pivot at or below the minimum pivot is refused too.
        let mut a = DMatrix::<f64>::identity(3, 3);
        a[(2, 2)] = 1e-10;
        let err = cholesky_in_place(a.as_mut_slice(), 3, 1e-9).unwrap_err();
        assert_eq!((err.index, err.value), (2, 1e-10));
        let mut a = [f64::NAN];
        assert_eq!(cholesky_in_place(&mut a, 1, 0.0).unwrap_err().index, 0);
    }

    #[test]
    fn only_the_leading_block_is_touched() {
        let n = 3;
        let a = spd(n);
        let mut buffer = vec![7.0; n * n + 4];
        buffer[..n * n].copy_from_slice(a.as_slice());
        cholesky_in_place(&mut buffer, n, 0.0).unwrap();
        assert_eq!(buffer[n * n..], [7.0; 4]);
    }
}
