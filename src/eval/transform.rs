//! The stack of active transform blocks (`translate`, `rotate`, `mirror`, `scale`).
//!
//! Each block composes its map onto the running [`Affine2`] (`outer.then(&inner)`, so
//! outer blocks apply last), and every cut inside is mapped through the product with
//! [`crate::geom::Curve::transformed`]; see `docs/language/geometry.md` for what
//! happens to arcs under each kind of map.

use crate::geom::Affine2;

/// The running products of the active transform blocks.
#[derive(Debug, Clone, Default)]
pub struct TransformStack {
    frames: Vec<Affine2>,
}

impl TransformStack {
    /// The product of all active blocks (identity when none).
    pub fn current(&self) -> Affine2 {
        self.frames
            .last()
            .copied()
            .unwrap_or_else(Affine2::identity)
    }

    /// Enters a block with map `t`.
    pub fn push(&mut self, t: Affine2) {
        let m = self.current().then(&t);
        self.frames.push(m);
    }

    /// Leaves the innermost block.
    pub fn pop(&mut self) {
        self.frames.pop();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::P2;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn nested_blocks_apply_inner_first() {
        let mut s = TransformStack::default();
        s.push(Affine2::translate(P2::new(10.0, 0.0)));
        s.push(Affine2::rotate(FRAC_PI_2, P2::zeros()));
        let p = s.current().apply(P2::new(1.0, 0.0));
        assert!((p - P2::new(10.0, 1.0)).norm() < 1e-12);
        s.pop();
        let p = s.current().apply(P2::new(1.0, 0.0));
        assert!((p - P2::new(11.0, 0.0)).norm() < 1e-12);
        s.pop();
        assert_eq!(s.current(), Affine2::identity());
    }
}
