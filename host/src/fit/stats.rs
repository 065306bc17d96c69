//! Standard errors and correlations of fitted parameters from the Jacobian at
//! the optimum: `cov(θ) = s² (JᵀJ)⁻¹`, `s² = Σr² / (m − n)`, for `m` residuals
//! and `n` parameters (the Gauss–Newton approximation, exact for residuals that
//! are linear near the optimum and independent with equal variance).
//!
//! `JᵀJ` is scaled to unit diagonal before it is inverted, through its
//! eigenvalues: directions whose eigenvalue is below [`SINGULAR`] times the
//! largest are not determined by the data, and the parameters that make them up
//! get no standard error.

use nalgebra::{DMatrix, SymmetricEigen};

/// Relative eigenvalue of the scaled `JᵀJ` below which a direction counts as
/// undetermined.
pub const SINGULAR: f64 = 1e-12;

/// The most iterations of the eigen-solver (it needs a few tens for the
/// matrices of a fit).
const MAX_SWEEPS: usize = 10_000;

/// Share of an undetermined direction (squared component of its unit
/// eigenvector) from which a parameter counts as part of it.
const SHARE: f64 = 0.05;

/// The statistics of a fit in log-ratios `θ`.
#[derive(Debug, Clone, PartialEq)]
pub struct Statistics {
    /// Standard error of each `θ_j` (`None`: undetermined).
    pub std_theta: Vec<Option<f64>>,
    /// Correlation of each pair (`None` where either is undetermined).
    pub correlation: Vec<Vec<Option<f64>>>,
    /// Groups of parameters (indices) whose combination the data do not
    /// determine.
    pub undetermined: Vec<Vec<usize>>,
    /// The residual variance `s²`.
    pub variance: f64,
    /// Degrees of freedom `m − n`.
    pub dof: usize,
}

/// Statistics from the Jacobian `jac` (m × n, in `θ`) and the residuals `r`.
pub fn statistics(jac: &DMatrix<f64>, r: &[f64]) -> Statistics {
    let (m, n) = jac.shape();
    let dof = m.saturating_sub(n);
    let ss: f64 = r.iter().map(|x| x * x).sum();
    let variance = if dof > 0 { ss / dof as f64 } else { f64::NAN };
    let a = jac.transpose() * jac;
    let d: Vec<f64> = (0..n).map(|j| a[(j, j)].max(0.0).sqrt()).collect();
    let scaled = DMatrix::from_fn(n, n, |i, j| {
        let s = d[i] * d[j];
        if s > 0.0 {
            a[(i, j)] / s
        } else {
            0.0
        }
    });
    // A Jacobian that is not finite determines nothing (and would keep the
    // eigen-solver from converging): every parameter is then undetermined.
    let eig = a
        .iter()
        .all(|x| x.is_finite())
        .then(|| SymmetricEigen::try_new(scaled, f64::EPSILON, MAX_SWEEPS))
        .flatten();
    let Some(eig) = eig else {
        return Statistics {
            std_theta: vec![None; n],
            correlation: vec![vec![None; n]; n],
            undetermined: vec![(0..n).collect()],
            variance,
            dof,
        };
    };
    let top = eig.eigenvalues.iter().fold(0.0f64, |a, &b| a.max(b));
    let mut inverse = DMatrix::zeros(n, n);
    let mut free = vec![false; n];
    let mut undetermined = Vec::new();
    for (k, &lambda) in eig.eigenvalues.iter().enumerate() {
        let v = eig.eigenvectors.column(k);
        if lambda > SINGULAR * top && top > 0.0 {
            inverse += v * v.transpose() / lambda;
        } else {
            let group: Vec<usize> = (0..n).filter(|&j| v[j] * v[j] >= SHARE).collect();
            for &j in &group {
                free[j] = true;
            }
            undetermined.push(group);
        }
    }
    for (j, dj) in d.iter().enumerate() {
        if *dj <= 0.0 && !free[j] {
            free[j] = true;
            undetermined.push(vec![j]);
        }
    }
    let std_theta: Vec<Option<f64>> = (0..n)
        .map(|j| {
            let c = inverse[(j, j)];
            (!free[j] && c > 0.0 && variance.is_finite()).then(|| (variance * c).sqrt() / d[j])
        })
        .collect();
    let correlation = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| {
                    let ok = !free[i] && !free[j] && inverse[(i, i)] > 0.0 && inverse[(j, j)] > 0.0;
                    ok.then(|| {
                        (inverse[(i, j)] / (inverse[(i, i)] * inverse[(j, j)]).sqrt())
                            .clamp(-1.0, 1.0)
                    })
                })
                .collect()
        })
        .collect();
    Statistics {
        std_theta,
        correlation,
        undetermined,
        variance,
        dof,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A straight line `y = a + b x` fitted to points with known scatter: the
    /// textbook standard errors and correlation.
    #[test]
    fn a_straight_line_has_the_textbook_standard_errors() {
        let xs = [0.0, 1.0, 2.0, 3.0, 4.0];
        let r = [0.1, -0.2, 0.05, 0.15, -0.1];
        let jac = DMatrix::from_fn(5, 2, |i, j| if j == 0 { 1.0 } else { xs[i] });
        let s = statistics(&jac, &r);
        let n = 5.0;
        let sx: f64 = xs.iter().sum();
        let sxx: f64 = xs.iter().map(|x| x * x).sum();
        let s2: f64 = r.iter().map(|x| x * x).sum::<f64>() / 3.0;
        let det = n * sxx - sx * sx;
        let se_a = (s2 * sxx / det).sqrt();
        let se_b = (s2 * n / det).sqrt();
        let corr = -sx / (n * sxx).sqrt();
        assert!((s.std_theta[0].unwrap() - se_a).abs() < 1e-12);
        assert!((s.std_theta[1].unwrap() - se_b).abs() < 1e-12);
        assert!((s.correlation[0][1].unwrap() - corr).abs() < 1e-12);
        assert_eq!(s.correlation[0][0], Some(1.0));
        assert!(s.undetermined.is_empty());
        assert_eq!(s.dof, 3);
    }

    #[test]
    fn parameters_that_only_act_together_are_undetermined() {
        // Columns 0 and 1 equal: only their sum is determined; column 2 free.
        let jac = DMatrix::from_fn(4, 3, |i, j| match j {
            0 | 1 => 1.0 + i as f64,
            _ => (i as f64).powi(2) - 1.0,
        });
        let s = statistics(&jac, &[0.1, -0.1, 0.1, -0.1]);
        assert_eq!(s.undetermined, vec![vec![0, 1]]);
        assert!(s.std_theta[0].is_none() && s.std_theta[1].is_none());
        assert!(s.std_theta[2].is_some());
        // A parameter with no effect at all.
        let jac = DMatrix::from_fn(4, 2, |i, j| if j == 0 { i as f64 } else { 0.0 });
        let s = statistics(&jac, &[0.1, -0.1, 0.1, -0.1]);
        assert!(s.std_theta[1].is_none());
        assert!(s.std_theta[0].is_some());
        // A Jacobian that is not finite.
        let jac = DMatrix::from_fn(4, 2, |i, j| if i + j == 3 { f64::NAN } else { 1.0 });
        let s = statistics(&jac, &[0.1, -0.1, 0.1, -0.1]);
        assert!(s.std_theta.iter().all(Option::is_none));
        assert_eq!(s.undetermined, vec![vec![0, 1]]);
    }
}
