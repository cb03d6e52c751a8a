//! Special functions the variational mixture needs: `digamma`, `gammaln`, `betaln`.
//!
//! `gammaln` is `libm::lgamma` (the musl/fdlibm port, accurate to about one ulp).
//! `digamma` is written here (no well-kept crate offers it without a large dependency):
//! the recurrence `psi(x) = psi(x + 1) - 1/x` moves the argument to `x >= 10`, where the
//! asymptotic series `ln x - 1/(2x) - sum B_2k / (2k x^2k)` (seven terms) is exact to
//! double precision. Negative arguments use the reflection formula. The mixture only
//! calls these with positive arguments (concentrations and half degrees of freedom).

/// `ln |Gamma(x)|`, like `scipy.special.gammaln` for real `x`.
pub fn gammaln(x: f64) -> f64 {
    libm::lgamma(x)
}

/// `ln B(a, b) = ln Gamma(a) + ln Gamma(b) - ln Gamma(a + b)` for `a, b > 0`, like
/// `scipy.special.betaln`.
pub fn betaln(a: f64, b: f64) -> f64 {
    gammaln(a) + gammaln(b) - gammaln(a + b)
}

/// The digamma function `psi(x) = d/dx ln Gamma(x)`, like `scipy.special.digamma`.
///
/// Returns NaN at the poles `x = 0, -1, -2, …` and for NaN input.
pub fn digamma(x: f64) -> f64 {
    if x.is_nan() || x == f64::NEG_INFINITY {
        return f64::NAN;
    }
    if x <= 0.0 {
        if x == x.floor() {
            return f64::NAN;
        }
        // Reflection: psi(1 - x) - psi(x) = pi cot(pi x).
        let pi = std::f64::consts::PI;
        return digamma(1.0 - x) - pi / (pi * x).tan();
    }
    let mut x = x;
    let mut shift = 0.0;
    while x < 10.0 {
        shift -= 1.0 / x;
        x += 1.0;
    }
    // Bernoulli numbers B_2k / (2k) for k = 1..7.
    const C: [f64; 7] = [
        1.0 / 12.0,
        -1.0 / 120.0,
        1.0 / 252.0,
        -1.0 / 240.0,
        1.0 / 132.0,
        -691.0 / 32760.0,
        1.0 / 12.0,
    ];
    let inv2 = 1.0 / (x * x);
    let mut series = 0.0;
    for c in C.iter().rev() {
        series = (series + c) * inv2;
    }
    shift + x.ln() - 0.5 / x - series
}

#[cfg(test)]
mod tests {
    use super::*;

    // Reference values from scipy.special (digamma, gammaln, betaln), 17 digits.
    #[test]
    fn digamma_matches_scipy() {
        let cases = [
            (1.0, -0.5772156649015329),
            (0.5, -1.9635100260214235),
            (1.4616321449683622, -9.241265521729427e-17),
            (2.5, 0.7031566406452432),
            (7.3, 1.917820335637986),
            (60.5, 4.094356135733629),
            (1e-3, -1000.5755719318103),
            (1234.5, 7.1180162318279985),
        ];
        for (x, want) in cases {
            let got = digamma(x);
            assert!(
                (got - want).abs() <= 2e-15 * want.abs().max(1.0),
                "digamma({x}) = {got}, want {want}"
            );
        }
        assert!(digamma(0.0).is_nan());
        assert!(digamma(-2.0).is_nan());
        // Reflection branch: psi(-0.5) = psi(1.5) + 2 = 0.03648997397857652
        assert!((digamma(-0.5) - 0.03648997397857652).abs() < 1e-14);
    }

    #[test]
    fn gammaln_and_betaln_match_scipy() {
        assert!((gammaln(0.5) - 0.5723649429247).abs() < 1e-15);
        assert!((gammaln(100.0) - 359.1342053695754).abs() < 1e-12);
        assert!((betaln(2.0, 3.0) - (1.0f64 / 12.0).ln()).abs() < 1e-15);
        assert!((betaln(125.0, 0.25) - 0.08169458886752876).abs() < 1e-12);
    }
}
