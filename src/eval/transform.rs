//! Transform blocks: `translate`, `rotate`, `mirror` and `scale`.
//!
//! Each block multiplies its map onto the running [`Affine2`] (outer blocks apply last),
//! and every cut inside is drawn through the product. Lines and polylines map point by
//! point. An arc stays an arc under any similarity (rotation, translation, mirror,
//! uniform scale); a mirror flips its direction. Under an uneven scale it would become
//! an ellipse, which a cut cannot follow, so that is an error (`E0310`).

use crate::geom::{Affine2, Curve};
use crate::span::Span;
use nalgebra::{Matrix3, Vector3};

/// The stack of active transform blocks, as running products.
#[derive(Debug, Clone, Default)]
pub struct TransformStack {
    frames: Vec<(Affine2, Option<Span>)>,
}

/// A translation.
pub fn translation(dx: f64, dy: f64) -> Affine2 {
    Affine2(Matrix3::new(1.0, 0.0, dx, 0.0, 1.0, dy, 0.0, 0.0, 1.0))
}

/// A counter-clockwise rotation by `a` about `about`.
pub fn rotation(a: f64, about: [f64; 2]) -> Affine2 {
    let (s, c) = a.sin_cos();
    let r = Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
    around(r, about)
}

/// A reflection across the line through `about` at angle `a`.
pub fn reflection(a: f64, about: [f64; 2]) -> Affine2 {
    let (s, c) = (2.0 * a).sin_cos();
    let m = Matrix3::new(c, s, 0.0, s, -c, 0.0, 0.0, 0.0, 1.0);
    around(m, about)
}

/// A scale by `(kx, ky)` with `about` fixed.
pub fn scaling(kx: f64, ky: f64, about: [f64; 2]) -> Affine2 {
    around(Matrix3::new(kx, 0.0, 0.0, 0.0, ky, 0.0, 0.0, 0.0, 1.0), about)
}

fn around(m: Matrix3<f64>, p: [f64; 2]) -> Affine2 {
    let to = translation(p[0], p[1]).0;
    let back = translation(-p[0], -p[1]).0;
    Affine2(to * m * back)
}

/// Applies `t` to a point.
pub fn apply(t: &Affine2, p: [f64; 2]) -> [f64; 2] {
    let v = t.0 * Vector3::new(p[0], p[1], 1.0);
    [v.x, v.y]
}

/// If `t` is a similarity, its scale factor and whether it mirrors.
pub fn similarity(t: &Affine2) -> Option<(f64, bool)> {
    let m = &t.0;
    let (a, b, c, d) = (m[(0, 0)], m[(0, 1)], m[(1, 0)], m[(1, 1)]);
    let det = a * d - b * c;
    let s2 = det.abs();
    let tol = 1e-9 * s2.max(1e-300);
    let ortho = (a * a + c * c - s2).abs() <= tol
        && (b * b + d * d - s2).abs() <= tol
        && (a * b + c * d).abs() <= tol;
    ortho.then(|| (s2.sqrt(), det < 0.0))
}

/// Maps a curve through `t`; `None` for an arc under a map that is not a similarity.
pub fn apply_curve(t: &Affine2, curve: &Curve) -> Option<Curve> {
    Some(match curve {
        Curve::Line { from, to } => Curve::Line {
            from: apply(t, *from),
            to: apply(t, *to),
        },
        Curve::Polyline { points } => Curve::Polyline {
            points: points.iter().map(|p| apply(t, *p)).collect(),
        },
        Curve::Arc {
            center,
            radius,
            start,
            sweep,
        } => {
            let (k, flip) = similarity(t)?;
            let c = apply(t, *center);
            let p0 = [center[0] + radius * start.cos(), center[1] + radius * start.sin()];
            let q = apply(t, p0);
            Curve::Arc {
                center: c,
                radius: radius * k,
                start: (q[1] - c[1]).atan2(q[0] - c[0]),
                sweep: if flip { -sweep } else { *sweep },
            }
        }
    })
}

impl TransformStack {
    /// The product of all active blocks (identity when none).
    pub fn current(&self) -> Affine2 {
        self.frames
            .last()
            .map(|f| f.0)
            .unwrap_or(Affine2(Matrix3::identity()))
    }

    /// The first active block that scales unevenly, if any.
    pub fn uneven(&self) -> Option<Span> {
        self.frames.iter().find_map(|f| f.1)
    }

    /// Enters a block with map `t`; `uneven` is its span if it scales unevenly.
    pub fn push(&mut self, t: Affine2, uneven: Option<Span>) {
        let m = self.current().0 * t.0;
        let uneven = self.uneven().or(uneven);
        self.frames.push((Affine2(m), uneven));
    }

    /// Leaves the innermost block.
    pub fn pop(&mut self) {
        self.frames.pop();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    fn close(a: [f64; 2], b: [f64; 2]) -> bool {
        (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12
    }

    #[test]
    fn maps_points() {
        assert!(close(apply(&rotation(FRAC_PI_2, [1.0, 0.0]), [2.0, 0.0]), [1.0, 1.0]));
        assert!(close(apply(&reflection(0.0, [0.0, 1.0]), [3.0, 0.0]), [3.0, 2.0]));
        assert!(close(apply(&reflection(FRAC_PI_2, [0.0, 0.0]), [3.0, 1.0]), [-3.0, 1.0]));
        assert!(close(apply(&scaling(2.0, 3.0, [1.0, 1.0]), [2.0, 2.0]), [3.0, 4.0]));
    }

    #[test]
    fn nested_blocks_apply_inner_first() {
        let mut s = TransformStack::default();
        s.push(translation(10.0, 0.0), None);
        s.push(rotation(FRAC_PI_2, [0.0, 0.0]), None);
        assert!(close(apply(&s.current(), [1.0, 0.0]), [10.0, 1.0]));
        s.pop();
        assert!(close(apply(&s.current(), [1.0, 0.0]), [11.0, 0.0]));
    }

    #[test]
    fn mirrored_arc_turns_the_other_way() {
        let arc = Curve::Arc {
            center: [1.0, 0.0],
            radius: 1.0,
            start: 0.0,
            sweep: FRAC_PI_2,
        };
        let Some(Curve::Arc { center, radius, start, sweep }) =
            apply_curve(&reflection(0.0, [0.0, 0.0]), &arc)
        else {
            panic!("still an arc");
        };
        assert!(close(center, [1.0, 0.0]));
        assert!((radius - 1.0).abs() < 1e-12 && start.abs() < 1e-12);
        assert!((sweep + FRAC_PI_2).abs() < 1e-12);
        assert!(apply_curve(&scaling(1.0, 2.0, [0.0, 0.0]), &arc).is_none());
        let Some(Curve::Arc { radius, .. }) = apply_curve(&scaling(-2.0, -2.0, [0.0, 0.0]), &arc)
        else {
            panic!("uniform scale keeps arcs");
        };
        assert!((radius - 2.0).abs() < 1e-12);
    }
}
