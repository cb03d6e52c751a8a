//! Plane geometry of the drawing: curves, transforms and sampling.
//!
//! Curves live in workpiece coordinates (metres, angles in radians counter-clockwise
//! seen from above the board). The evaluator builds them through the checked
//! constructors of [`Curve`], maps them through the [`Affine2`] of the enclosing
//! transform blocks, and [`sample`] turns each into m observation points at equal arc
//! length with the cut's local frame, as DESIGN.md "Drawing side" describes.
//! `docs/language/geometry.md` is the user-facing account of the same rules.

pub mod curve;
pub mod error;
mod measure;
pub mod sample;
pub mod transform;

#[cfg(test)]
mod tests_curve;
#[cfg(test)]
mod tests_sample;

pub use curve::{Aabb, Curve, P2};
pub use error::GeomError;
pub use measure::turning;
pub use sample::{sample, LocalFrame, Observations, DEFAULT_SAMPLES};
pub use transform::Affine2;
