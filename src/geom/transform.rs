//! 2D affine transforms for `translate`, `rotate`, `mirror` and `scale` blocks.

use nalgebra::Matrix3;

/// A 2D affine map in homogeneous form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Affine2(pub Matrix3<f64>);
