//! Plane geometry of the drawing: curves, transforms and sampling.
//!
//! Curves live in workpiece coordinates (metres). [`sample`] turns a curve into m
//! observation points at equal arc length and builds the cut's local frame, as
//! DESIGN.md "Drawing side" describes.

pub mod curve;
pub mod sample;
pub mod transform;

pub use curve::Curve;
pub use transform::Affine2;
