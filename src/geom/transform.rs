//! 2D affine transforms for `translate`, `rotate`, `mirror` and `scale` blocks.
//!
//! A transform block applies its map to everything drawn inside it. Blocks nest: in
//!
//! ```text
//! translate (10, 0) { rotate 90deg { cut line from (0, 0) to (30, 0) } }
//! ```
//!
//! the line is first rotated, then translated. The evaluator keeps one current
//! transform; entering a block replaces `current` with `current.then(&block)`, so the
//! outer map is applied last (`outer ∘ inner`). Angles are in radians, counter-clockwise
//! from the drawing's x-axis; points are in metres.

use super::curve::P2;
use nalgebra::{Matrix2, Matrix3};

/// Relative tolerance of [`Affine2::is_similarity`].
const SIMILARITY_TOL: f64 = 1e-9;

/// A 2D affine map in homogeneous form: `p ↦ A p + b` stored as the 3×3 matrix
/// `[[A, b], [0, 1]]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Affine2(pub Matrix3<f64>);

impl Default for Affine2 {
    fn default() -> Self {
        Self::identity()
    }
}

impl Affine2 {
    /// The map that leaves every point where it is.
    pub fn identity() -> Self {
        Affine2(Matrix3::identity())
    }

    /// Build from the linear part `a` and the translation `b`: `p ↦ a p + b`.
    pub fn from_parts(a: Matrix2<f64>, b: P2) -> Self {
        Affine2(Matrix3::new(
            a[(0, 0)],
            a[(0, 1)],
            b.x,
            a[(1, 0)],
            a[(1, 1)],
            b.y,
            0.0,
            0.0,
            1.0,
        ))
    }

    /// Shift every point by `d`.
    pub fn translate(d: P2) -> Self {
        Self::from_parts(Matrix2::identity(), d)
    }

    /// Rotate by `angle` (rad, counter-clockwise) about the point `about`.
    pub fn rotate(angle: f64, about: P2) -> Self {
        let (s, c) = angle.sin_cos();
        Self::about(Matrix2::new(c, -s, s, c), about)
    }

    /// Reflect across the line through `about` whose direction makes `angle` (rad) with
    /// the x-axis. `mirror(0, o)` flips y about the horizontal line through `o`;
    /// `mirror(π/2, o)` flips x about the vertical line through `o`.
    pub fn mirror(angle: f64, about: P2) -> Self {
        let (s, c) = (2.0 * angle).sin_cos();
        Self::about(Matrix2::new(c, s, s, -c), about)
    }

    /// Scale by `kx` along x and `ky` along y with `about` fixed. A negative factor
    /// also reflects.
    pub fn scale(kx: f64, ky: f64, about: P2) -> Self {
        Self::about(Matrix2::new(kx, 0.0, 0.0, ky), about)
    }

    /// The linear map `a` with the fixed point `about`: `p ↦ a (p - about) + about`.
    fn about(a: Matrix2<f64>, about: P2) -> Self {
        Self::from_parts(a, about - a * about)
    }

    /// Composition `self ∘ inner`: the map that applies `inner` first, then `self`.
    /// For nested blocks, `outer.then(&inner)` is the transform of the inner block's
    /// contents.
    pub fn then(&self, inner: &Affine2) -> Affine2 {
        Affine2(self.0 * inner.0)
    }

    /// The linear part `A` (acts on vectors).
    pub fn linear(&self) -> Matrix2<f64> {
        self.0.fixed_view::<2, 2>(0, 0).into_owned()
    }

    /// The translation part `b` (where the origin goes).
    pub fn translation(&self) -> P2 {
        P2::new(self.0[(0, 2)], self.0[(1, 2)])
    }

    /// Map a point: `A p + b`.
    pub fn apply(&self, p: P2) -> P2 {
        self.linear() * p + self.translation()
    }

    /// Map a vector (a difference of points): `A v`, no translation.
    pub fn apply_vector(&self, v: P2) -> P2 {
        self.linear() * v
    }

    /// Determinant of the linear part: the factor by which areas scale, negative when
    /// the map reflects.
    pub fn determinant(&self) -> f64 {
        self.linear().determinant()
    }

    /// True when the map keeps shapes: a uniform scale combined with rotation,
    /// reflection and translation (`AᵀA = k²I`, `k > 0`). Circles stay circles only
    /// under these.
    pub fn is_similarity(&self) -> bool {
        let a = self.linear();
        let g = a.transpose() * a;
        let k2 = 0.5 * (g[(0, 0)] + g[(1, 1)]);
        k2 > 0.0
            && (g[(0, 0)] - g[(1, 1)]).abs() <= SIMILARITY_TOL * k2
            && g[(0, 1)].abs() <= SIMILARITY_TOL * k2
    }

    /// True when the map reverses orientation (negative determinant), turning
    /// counter-clockwise arcs into clockwise ones.
    pub fn flips_orientation(&self) -> bool {
        self.determinant() < 0.0
    }

    /// True when the map is invertible and finite, i.e. it does not collapse the plane
    /// onto a line or a point.
    pub fn is_invertible(&self) -> bool {
        let d = self.determinant();
        self.0.iter().all(|v| v.is_finite()) && d.is_finite() && d.abs() > 1e-300
    }

    /// The largest factor by which the map stretches any vector (largest singular
    /// value of the linear part).
    pub fn max_stretch(&self) -> f64 {
        let a = self.linear();
        // Singular values of a 2x2 matrix: sqrt of the eigenvalues of AᵀA.
        let g = a.transpose() * a;
        let tr = g[(0, 0)] + g[(1, 1)];
        let det = g.determinant().max(0.0);
        let disc = (0.25 * tr * tr - det).max(0.0).sqrt();
        (0.5 * tr + disc).max(0.0).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    fn close(a: P2, b: P2) -> bool {
        (a - b).norm() < 1e-12
    }

    #[test]
    fn translate_moves_points_not_vectors() {
        let t = Affine2::translate(P2::new(1.0, 2.0));
        assert!(close(t.apply(P2::new(3.0, 4.0)), P2::new(4.0, 6.0)));
        assert!(close(t.apply_vector(P2::new(3.0, 4.0)), P2::new(3.0, 4.0)));
        assert!(t.is_similarity());
        assert!(!t.flips_orientation());
    }

    #[test]
    fn rotate_about_a_point() {
        let r = Affine2::rotate(FRAC_PI_2, P2::new(1.0, 1.0));
        assert!(close(r.apply(P2::new(2.0, 1.0)), P2::new(1.0, 2.0)));
        assert!(close(r.apply(P2::new(1.0, 1.0)), P2::new(1.0, 1.0)));
        assert!(r.is_similarity());
        assert!(!r.flips_orientation());
    }

    #[test]
    fn mirror_across_lines() {
        // Horizontal line y = 1.
        let m = Affine2::mirror(0.0, P2::new(5.0, 1.0));
        assert!(close(m.apply(P2::new(2.0, 3.0)), P2::new(2.0, -1.0)));
        // Vertical line x = 0.
        let m = Affine2::mirror(FRAC_PI_2, P2::zeros());
        assert!(close(m.apply(P2::new(2.0, 3.0)), P2::new(-2.0, 3.0)));
        // Diagonal y = x swaps coordinates.
        let m = Affine2::mirror(PI / 4.0, P2::zeros());
        assert!(close(m.apply(P2::new(2.0, 3.0)), P2::new(3.0, 2.0)));
        assert!(m.is_similarity());
        assert!(m.flips_orientation());
        // Mirroring twice is the identity.
        let mm = m.then(&m);
        assert!((mm.0 - Matrix3::identity()).norm() < 1e-12);
    }

    #[test]
    fn composition_applies_inner_first() {
        let outer = Affine2::translate(P2::new(10.0, 0.0));
        let inner = Affine2::rotate(FRAC_PI_2, P2::zeros());
        let both = outer.then(&inner);
        // Rotate (1, 0) to (0, 1), then translate to (10, 1).
        assert!(close(both.apply(P2::new(1.0, 0.0)), P2::new(10.0, 1.0)));
        // The other order gives a different answer: translate to (11, 0), rotate to (0, 11).
        let other = inner.then(&outer);
        assert!(close(other.apply(P2::new(1.0, 0.0)), P2::new(0.0, 11.0)));
        // Associativity with a third map.
        let s = Affine2::scale(2.0, 3.0, P2::new(1.0, 1.0));
        let p = P2::new(0.3, -0.7);
        let a = outer.then(&inner).then(&s).apply(p);
        let b = outer.apply(inner.apply(s.apply(p)));
        assert!(close(a, b));
    }

    #[test]
    fn scale_and_similarity() {
        let s = Affine2::scale(2.0, 2.0, P2::new(1.0, 0.0));
        assert!(close(s.apply(P2::new(2.0, 1.0)), P2::new(3.0, 2.0)));
        assert!(s.is_similarity());
        assert!((s.max_stretch() - 2.0).abs() < 1e-12);
        let n = Affine2::scale(2.0, 1.0, P2::zeros());
        assert!(!n.is_similarity());
        assert!((n.max_stretch() - 2.0).abs() < 1e-12);
        // Non-uniform scale after a rotation is still not a similarity.
        let nr = n.then(&Affine2::rotate(0.3, P2::zeros()));
        assert!(!nr.is_similarity());
        assert!((nr.max_stretch() - 2.0).abs() < 1e-12);
        let f = Affine2::scale(-1.0, 1.0, P2::zeros());
        assert!(f.is_similarity() && f.flips_orientation());
        assert!(!Affine2::scale(0.0, 1.0, P2::zeros()).is_invertible());
        assert!(Affine2::identity().is_invertible());
    }
}
