//! Normalised Gaussian basis functions on phase `z` in `[0, 1]`.
//!
//! `phi_l(z) = g_l(z) / sum_j g_j(z)` with `g_l(z) = exp(-(z - c_l)^2 / (2 h))`.
//!
//! Centre convention: `L` centres evenly spaced over the closed interval, `c_l = l / (L - 1)`
//! for `l = 0 … L-1`, so the first and last basis functions peak exactly at the start and
//! the end of the movement (the rest poses, which every demonstration has) and no basis
//! function is wasted outside `[0, 1]`. With `L = 1` the single centre is `0.5`.
//!
//! Defaults ([`Basis::default`]): `L = 20` per DoF (120 weights for `D = 6`, the study's
//! dimension) and `h = (1 / (L - 1))^2`, i.e. each Gaussian's standard deviation equals
//! the centre spacing: neighbouring functions overlap enough for a smooth sum, yet the
//! cutting segment (about half of the phase) still gets about ten functions, enough to
//! follow a drawn arc to well under a millimetre. `h` is a variance in phase² units, as
//! in the formula above.

use nalgebra::{DMatrix, DVector};

/// `L` normalised Gaussian basis functions with evenly spaced centres and a common width.
#[derive(Debug, Clone, PartialEq)]
pub struct Basis {
    centres: Vec<f64>,
    width: f64,
}

impl Default for Basis {
    fn default() -> Self {
        Basis::new(20, Basis::default_width(20))
    }
}

impl Basis {
    /// `count` functions (`L >= 1`) of width `width` (`h > 0`, a variance in phase²).
    ///
    /// # Panics
    /// If `count == 0` or `width` is not positive and finite (callers validate library
    /// files before building a basis).
    pub fn new(count: usize, width: f64) -> Self {
        assert!(count >= 1, "a basis needs at least one function");
        assert!(
            width.is_finite() && width > 0.0,
            "basis width must be positive"
        );
        let centres = if count == 1 {
            vec![0.5]
        } else {
            (0..count).map(|l| l as f64 / (count - 1) as f64).collect()
        };
        Basis { centres, width }
    }

    /// The default width for `count` functions: the square of the centre spacing.
    pub fn default_width(count: usize) -> f64 {
        if count <= 1 {
            0.25
        } else {
            (1.0 / (count - 1) as f64).powi(2)
        }
    }

    /// Number of functions `L`.
    pub fn len(&self) -> usize {
        self.centres.len()
    }

    /// Always false: a basis has at least one function.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The common width `h`.
    pub fn width(&self) -> f64 {
        self.width
    }

    /// The centres `c_l`.
    pub fn centres(&self) -> &[f64] {
        &self.centres
    }

    /// Writes `phi_l(z)` for all `l` into `out` (length `L`). Phases outside `[0, 1]` are
    /// evaluated as they are (the functions extend smoothly).
    pub fn eval_into(&self, z: f64, out: &mut [f64]) {
        debug_assert_eq!(out.len(), self.len());
        // Subtract the largest exponent so that far from every centre the normalisation
        // still divides finite, non-zero numbers.
        let inv = 1.0 / (2.0 * self.width);
        let mut max_e = f64::NEG_INFINITY;
        for (o, c) in out.iter_mut().zip(&self.centres) {
            let e = -(z - c) * (z - c) * inv;
            *o = e;
            max_e = max_e.max(e);
        }
        let mut sum = 0.0;
        for o in out.iter_mut() {
            *o = (*o - max_e).exp();
            sum += *o;
        }
        for o in out.iter_mut() {
            *o /= sum;
        }
    }

    /// The row `phi(z)` as a vector of length `L`.
    pub fn eval(&self, z: f64) -> DVector<f64> {
        let mut v = DVector::zeros(self.len());
        self.eval_into(z, v.as_mut_slice());
        v
    }

    /// The `T x L` matrix whose row `t` is `phi(z_t)`.
    pub fn matrix(&self, phases: &[f64]) -> DMatrix<f64> {
        let l = self.len();
        let mut m = DMatrix::zeros(phases.len(), l);
        let mut row = vec![0.0; l];
        for (t, &z) in phases.iter().enumerate() {
            self.eval_into(z, &mut row);
            for (j, v) in row.iter().enumerate() {
                m[(t, j)] = *v;
            }
        }
        m
    }
}

/// `n` evenly spaced phases from 0 to 1 inclusive (`n >= 2`; `n = 1` gives `[0]`).
pub fn even_phases(n: usize) -> Vec<f64> {
    match n {
        0 => vec![],
        1 => vec![0.0],
        _ => (0..n).map(|i| i as f64 / (n - 1) as f64).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn partition_of_unity_and_centres() {
        let b = Basis::default();
        assert_eq!(b.len(), 20);
        assert_eq!(b.centres()[0], 0.0);
        assert_eq!(b.centres()[19], 1.0);
        for z in [-0.3, 0.0, 0.123, 0.5, 1.0, 1.7, 40.0] {
            let s: f64 = b.eval(z).iter().sum();
            assert!((s - 1.0).abs() < 1e-12, "z={z}: {s}");
        }
        // at a centre, that function is the largest
        let v = b.eval(b.centres()[7]);
        assert_eq!(v.argmax().0, 7);
    }

    #[test]
    fn matrix_rows_match_eval() {
        let b = Basis::new(5, 0.02);
        let zs = even_phases(7);
        let m = b.matrix(&zs);
        for (t, &z) in zs.iter().enumerate() {
            assert!((m.row(t).transpose() - b.eval(z)).amax() < 1e-15);
        }
    }
}
