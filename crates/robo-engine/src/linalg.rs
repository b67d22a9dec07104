//! Linear algebra a course needs beyond nalgebra's own: rank, real eigenvalues, a checked solve.

use nalgebra::{DMatrix, DVector};

/// Relative tolerance for rank decisions: σᵢ > tol · σ_max · max(m, n).
pub fn rank(m: &DMatrix<f64>) -> usize {
    if m.is_empty() {
        return 0;
    }
    // scaled by the largest entry first: the SVD of entries near 1e308 overflows, of 1e-300 underflows
    let scale = m.amax();
    if scale == 0.0 || !scale.is_finite() {
        return 0;
    }
    let sv = (m / scale).svd(false, false).singular_values;
    let max = sv.iter().cloned().fold(0.0, f64::max);
    let tol = max * f64::EPSILON * m.nrows().max(m.ncols()) as f64;
    sv.iter().filter(|s| **s > tol).count()
}

/// Why eigenvalues could not be given.
#[derive(Clone, Debug, PartialEq)]
pub enum EigError {
    /// Not square.
    NotSquare,
    /// Some eigenvalues are complex; the largest imaginary part.
    Complex {
        /// max |Im λ|
        imaginary: f64,
    },
}

/// The eigenvalues of a square matrix, ascending; symmetric matrices use the symmetric solver.
pub fn eigenvalues(m: &DMatrix<f64>) -> Result<DVector<f64>, EigError> {
    if m.nrows() != m.ncols() {
        return Err(EigError::NotSquare);
    }
    let symmetric = (m - m.transpose()).abs().max() <= 1e-12 * m.abs().max().max(1.0);
    let mut values: Vec<f64> = if symmetric {
        m.clone().symmetric_eigen().eigenvalues.iter().cloned().collect()
    } else {
        let complex = m.clone().complex_eigenvalues();
        let imaginary = complex.iter().map(|c| c.im.abs()).fold(0.0, f64::max);
        if imaginary > 1e-10 * m.abs().max().max(1.0) {
            return Err(EigError::Complex { imaginary });
        }
        complex.iter().map(|c| c.re).collect()
    };
    values.sort_by(f64::total_cmp);
    Ok(DVector::from_vec(values))
}

/// Eigenvalues (ascending) and unit eigenvectors (columns) of a symmetric matrix.
pub fn symmetric_eigen(m: &DMatrix<f64>) -> (DVector<f64>, DMatrix<f64>) {
    let eig = m.clone().symmetric_eigen();
    let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
    order.sort_by(|a, b| eig.eigenvalues[*a].total_cmp(&eig.eigenvalues[*b]));
    let values = DVector::from_iterator(order.len(), order.iter().map(|i| eig.eigenvalues[*i]));
    let vectors =
        DMatrix::from_columns(&order.iter().map(|i| eig.eigenvectors.column(*i).into_owned()).collect::<Vec<_>>());
    (values, vectors)
}

/// Solves A x = b by LU with partial pivoting; `None` if A is singular.
pub fn solve(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    if rank(a) < a.nrows() {
        return None;
    }
    a.clone().lu().solve(b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rank_and_eigen() {
        let m = DMatrix::from_row_slice(3, 3, &[1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 1.0, 0.0, 1.0]);
        assert_eq!(rank(&m), 2);
        let s = DMatrix::from_row_slice(2, 2, &[2.0, 1.0, 1.0, 2.0]);
        let e = eigenvalues(&s).unwrap();
        assert!((e[0] - 1.0).abs() < 1e-12 && (e[1] - 3.0).abs() < 1e-12);
        let rot = DMatrix::from_row_slice(2, 2, &[0.0, -1.0, 1.0, 0.0]);
        assert!(matches!(eigenvalues(&rot), Err(EigError::Complex { .. })));
    }
}
