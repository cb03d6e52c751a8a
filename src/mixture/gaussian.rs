//! Gaussian building blocks shared by the E and M steps, written as scikit-learn's
//! `_gaussian_mixture.py` writes them (`_estimate_gaussian_parameters`,
//! `_compute_precision_cholesky`, `_compute_log_det_cholesky`,
//! `_estimate_log_gaussian_prob`) so the same formulas give the same numbers.

use nalgebra::{DMatrix, DVector};

use super::MixtureError;

/// Soft counts, means and regularised covariances of the data under responsibilities.
pub(crate) struct Suff {
    /// `nk = sum_n resp[n, k] + 10 eps`.
    pub nk: Vec<f64>,
    /// `xk`: the responsibility-weighted mean of each component.
    pub xk: Vec<DVector<f64>>,
    /// `sk`: the responsibility-weighted covariance of each component plus `reg_covar I`.
    pub sk: Vec<DMatrix<f64>>,
}

/// sklearn's `_estimate_gaussian_parameters(X, resp, reg_covar, "full")`.
pub(crate) fn estimate_gaussian_parameters(
    x: &DMatrix<f64>,
    resp: &DMatrix<f64>,
    reg_covar: f64,
) -> Suff {
    let (n, d) = x.shape();
    let k = resp.ncols();
    let nk: Vec<f64> = resp
        .column_iter()
        .map(|c| c.sum() + 10.0 * f64::EPSILON)
        .collect();
    // resp^T X, one row per component. (An explicit transpose lets nalgebra use its
    // blocked matrixmultiply kernel; `tr_mul` is a loop of dot products, 3x slower here.)
    let rx = resp.transpose() * x;
    let xk: Vec<DVector<f64>> = (0..k).map(|j| rx.row(j).transpose() / nk[j]).collect();
    // Samples with a responsibility of exactly zero add exactly zero to a component's
    // scatter matrix, so only the others are gathered: with (near) hard assignments this
    // cuts the dominant cost from K N D^2 to about N D^2 without changing a bit.
    let mut sk = Vec::with_capacity(k);
    for j in 0..k {
        let rows: Vec<usize> = (0..n).filter(|&r| resp[(r, j)] != 0.0).collect();
        let m = rows.len();
        let mut diff = DMatrix::<f64>::zeros(m, d);
        let mut weighted = DMatrix::<f64>::zeros(m, d);
        for c in 0..d {
            let mean = xk[j][c];
            for (i, &r) in rows.iter().enumerate() {
                let v = x[(r, c)] - mean;
                diff[(i, c)] = v;
                weighted[(i, c)] = resp[(r, j)] * v;
            }
        }
        let mut cov = weighted.transpose() * &diff / nk[j];
        for i in 0..d {
            cov[(i, i)] += reg_covar;
        }
        sk.push(cov);
    }
    Suff { nk, xk, sk }
}

/// sklearn's `_compute_precision_cholesky` for one full covariance: the upper-triangular
/// `L^-T` where `covariance = L L^T`. Fails when the covariance is not positive-definite.
pub(crate) fn precision_cholesky(
    cov: &DMatrix<f64>,
    component: usize,
) -> Result<DMatrix<f64>, MixtureError> {
    let ill = || MixtureError::IllDefinedCovariance { component };
    let chol = cov.clone().cholesky().ok_or_else(ill)?;
    let p = lower_triangular_inverse(&chol.l()).transpose();
    if p.iter().any(|v| !v.is_finite()) {
        return Err(ill());
    }
    Ok(p)
}

/// The inverse of a lower-triangular matrix with a non-zero diagonal. Blocked and
/// recursive, so that most of the work is matrix products:
/// `[A 0; B C]^-1 = [A^-1 0; -C^-1 B A^-1  C^-1]`; small blocks use forward substitution
/// against the identity, skipping its known zeros.
fn lower_triangular_inverse(l: &DMatrix<f64>) -> DMatrix<f64> {
    const BASE: usize = 32;
    let d = l.nrows();
    if d <= BASE {
        return lower_triangular_inverse_small(l);
    }
    let h = d / 2;
    let a_inv = lower_triangular_inverse(&l.view((0, 0), (h, h)).into_owned());
    let c_inv = lower_triangular_inverse(&l.view((h, h), (d - h, d - h)).into_owned());
    let b = l.view((h, 0), (d - h, h));
    let lower_left = -(&c_inv * (b * &a_inv));
    let mut inv = DMatrix::<f64>::zeros(d, d);
    inv.view_mut((0, 0), (h, h)).copy_from(&a_inv);
    inv.view_mut((h, h), (d - h, d - h)).copy_from(&c_inv);
    inv.view_mut((h, 0), (d - h, h)).copy_from(&lower_left);
    inv
}

fn lower_triangular_inverse_small(l: &DMatrix<f64>) -> DMatrix<f64> {
    let d = l.nrows();
    let mut inv = DMatrix::<f64>::zeros(d, d);
    let ls = l.as_slice();
    for j in 0..d {
        let col = &mut inv.as_mut_slice()[j * d..(j + 1) * d];
        col[j] = 1.0;
        for k in j..d {
            let xk = col[k] / ls[k * d + k];
            col[k] = xk;
            if xk != 0.0 {
                let lcol = &ls[k * d + k + 1..(k + 1) * d];
                for (c, l) in col[k + 1..].iter_mut().zip(lcol) {
                    *c -= l * xk;
                }
            }
        }
    }
    inv
}

/// sklearn's `_compute_log_det_cholesky` for one full matrix: the sum of the logs of the
/// diagonal of a Cholesky factor.
pub(crate) fn log_det_cholesky(chol: &DMatrix<f64>) -> f64 {
    chol.diagonal().iter().map(|v| v.ln()).sum()
}

/// sklearn's `_estimate_log_gaussian_prob` (full): an `n x k` matrix of
/// `log N(x_n | mean_k, (P_k P_k^T)^-1)` for precision Cholesky factors `P_k`.
pub(crate) fn log_gaussian_prob(
    x: &DMatrix<f64>,
    means: &[DVector<f64>],
    precisions_cholesky: &[DMatrix<f64>],
) -> DMatrix<f64> {
    let (n, d) = x.shape();
    let k = means.len();
    let mut out = DMatrix::<f64>::zeros(n, k);
    let c = d as f64 * (2.0 * std::f64::consts::PI).ln();
    for j in 0..k {
        let p = &precisions_cholesky[j];
        let log_det = log_det_cholesky(p);
        // y = X P - mu^T P, exactly sklearn's order of operations.
        let xp = mul_upper_triangular(x, p);
        let mp = means[j].tr_mul(p);
        for r in 0..n {
            let mut s = 0.0;
            for col in 0..d {
                let y = xp[(r, col)] - mp[col];
                s += y * y;
            }
            out[(r, j)] = -0.5 * (c + s) + log_det;
        }
    }
    out
}

/// `x * p` for an upper-triangular `p`, in column blocks that skip the zero rows of `p`:
/// about half the work of a full product, and the same numbers (the skipped terms are
/// exact zeros at the end of each dot product).
fn mul_upper_triangular(x: &DMatrix<f64>, p: &DMatrix<f64>) -> DMatrix<f64> {
    const BLOCK: usize = 32;
    let (n, d) = x.shape();
    let mut out = DMatrix::<f64>::zeros(n, d);
    let mut c0 = 0;
    while c0 < d {
        let c1 = (c0 + BLOCK).min(d);
        let xs = x.columns(0, c1);
        let ps = p.view((0, c0), (c1, c1 - c0));
        out.columns_mut(c0, c1 - c0).gemm(1.0, &xs, &ps, 0.0);
        c0 = c1;
    }
    out
}

/// Row-wise log-sum-exp, as sklearn's `_logsumexp(a, axis=1)` computes it (the largest
/// term factored out, the rest through `log1p`).
pub(crate) fn logsumexp_rows(a: &DMatrix<f64>) -> DVector<f64> {
    DVector::from_iterator(
        a.nrows(),
        a.row_iter().map(|row| {
            let max = row.max();
            if !max.is_finite() {
                return max;
            }
            let mut count = 0.0;
            let mut s = 0.0;
            for &v in row.iter() {
                if v == max {
                    count += 1.0;
                } else {
                    s += (v - max).exp();
                }
            }
            if s != 0.0 {
                s /= count;
            }
            s.ln_1p() + f64::ln(count) + max
        }),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triangular_inverse_is_an_inverse() {
        for d in [1, 5, 32, 33, 70, 121] {
            let l = DMatrix::from_fn(d, d, |r, c| {
                if r == c {
                    2.0 + (r % 3) as f64
                } else if r > c {
                    ((r * 7 + c * 3) % 11) as f64 / 11.0 - 0.5
                } else {
                    0.0
                }
            });
            let inv = lower_triangular_inverse(&l);
            let err = (&l * &inv - DMatrix::<f64>::identity(d, d)).amax();
            assert!(err < 1e-12, "d = {d}: {err}");
            assert!((0..d).all(|c| (0..c).all(|r| inv[(r, c)] == 0.0)));
        }
    }
}
