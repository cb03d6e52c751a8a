//! The geometry of the four families of cuts, in the cut's own frame on the board: the
//! cut starts at the origin heading along +x, the board plane is z = 0.
//!
//! Straight cuts are segments; arcs turn left (counter-clockwise, centre at (0, r)) or
//! right (clockwise, centre at (0, -r)). Every path is parameterised by arc length so the
//! carver's speed profile can be laid onto it directly.

use rand::Rng;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// The four families of demonstrated cuts (the study's section 4.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Family {
    /// Short straight cuts, about 30 mm.
    StraightShort,
    /// Long straight cuts, about 60 mm.
    StraightLong,
    /// Counter-clockwise arcs of about 90 degrees, radii 15 to 60 mm.
    ArcCcw,
    /// Clockwise arcs of about 90 degrees, radii 15 to 60 mm.
    ArcCw,
}

impl Family {
    /// All families in the order they are generated and written.
    pub const ALL: [Family; 4] = [
        Family::StraightShort,
        Family::StraightLong,
        Family::ArcCcw,
        Family::ArcCw,
    ];

    /// The skill name, also the sub-folder and file prefix (`arc_cw`).
    pub fn name(self) -> &'static str {
        match self {
            Family::StraightShort => "straight_short",
            Family::StraightLong => "straight_long",
            Family::ArcCcw => "arc_ccw",
            Family::ArcCw => "arc_cw",
        }
    }

    /// The study's number of demonstrations of this family (25 + 25 + 39 + 35 = 124; the
    /// study states 129 in total, but its own counts add up to 124).
    pub fn study_count(self) -> usize {
        match self {
            Family::StraightShort => 25,
            Family::StraightLong => 25,
            Family::ArcCcw => 39,
            Family::ArcCw => 35,
        }
    }
}

/// Ranges the drawn cut of each family is sampled from (mm, degrees).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PathRanges {
    /// Length of short straight cuts (mm).
    pub short_len: (f64, f64),
    /// Length of long straight cuts (mm).
    pub long_len: (f64, f64),
    /// Radius of arcs (mm).
    pub radius: (f64, f64),
    /// Sweep of arcs (deg).
    pub sweep: (f64, f64),
}

impl Default for PathRanges {
    fn default() -> Self {
        PathRanges {
            short_len: (26.0, 34.0),
            long_len: (54.0, 66.0),
            radius: (15.0, 60.0),
            sweep: (80.0, 100.0),
        }
    }
}

/// One drawn cut in its own frame (lengths in metres, angles in radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CutPath {
    /// A straight segment along +x.
    Straight {
        /// Length (m).
        length: f64,
    },
    /// An arc starting at the origin tangent to +x.
    Arc {
        /// Radius (m).
        radius: f64,
        /// Swept angle (rad, positive).
        sweep: f64,
        /// Counter-clockwise (turning left) if true.
        ccw: bool,
    },
}

impl CutPath {
    /// Draws the cut of a family.
    pub fn draw<R: Rng>(family: Family, ranges: &PathRanges, rng: &mut R) -> CutPath {
        let mm = |r: (f64, f64), rng: &mut R| rng.random_range(r.0..=r.1) * 1e-3;
        match family {
            Family::StraightShort => CutPath::Straight {
                length: mm(ranges.short_len, rng),
            },
            Family::StraightLong => CutPath::Straight {
                length: mm(ranges.long_len, rng),
            },
            Family::ArcCcw | Family::ArcCw => {
                let radius = mm(ranges.radius, rng);
                let sweep = rng.random_range(ranges.sweep.0..=ranges.sweep.1) * PI / 180.0;
                CutPath::Arc {
                    radius,
                    sweep,
                    ccw: family == Family::ArcCcw,
                }
            }
        }
    }

    /// Length along the path (m).
    pub fn length(&self) -> f64 {
        match *self {
            CutPath::Straight { length } => length,
            CutPath::Arc { radius, sweep, .. } => radius * sweep,
        }
    }

    /// Signed curvature (1/m, positive turning left).
    pub fn curvature(&self) -> f64 {
        match *self {
            CutPath::Straight { .. } => 0.0,
            CutPath::Arc { radius, ccw, .. } => {
                if ccw {
                    1.0 / radius
                } else {
                    -1.0 / radius
                }
            }
        }
    }

    /// Point and tangent angle at arc length `s` (m), clamped to the path.
    pub fn at(&self, s: f64) -> ([f64; 2], f64) {
        let s = s.clamp(0.0, self.length());
        match *self {
            CutPath::Straight { .. } => ([s, 0.0], 0.0),
            CutPath::Arc { radius, ccw, .. } => {
                let a = s / radius;
                let side = if ccw { 1.0 } else { -1.0 };
                (
                    [radius * a.sin(), side * radius * (1.0 - a.cos())],
                    side * a,
                )
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arcs_end_where_geometry_says() {
        let p = CutPath::Arc {
            radius: 0.03,
            sweep: PI / 2.0,
            ccw: true,
        };
        let (end, th) = p.at(p.length());
        assert!((end[0] - 0.03).abs() < 1e-12 && (end[1] - 0.03).abs() < 1e-12);
        assert!((th - PI / 2.0).abs() < 1e-12);
        let q = CutPath::Arc {
            radius: 0.03,
            sweep: PI / 2.0,
            ccw: false,
        };
        let (end, th) = q.at(q.length());
        assert!((end[1] + 0.03).abs() < 1e-12 && (th + PI / 2.0).abs() < 1e-12);
        assert!(q.curvature() < 0.0 && p.curvature() > 0.0);
    }

    #[test]
    fn counts_add_up_to_124() {
        let n: usize = Family::ALL.iter().map(|f| f.study_count()).sum();
        assert_eq!(n, 124);
    }
}
