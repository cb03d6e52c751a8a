//! The cutting edge as the simulation sweeps it: a polyline in the tool's cross-section.
//!
//! The edge lies in the plane across the shaft through the tool centre point (tool z
//! along the shaft, so the plane is the tool's xy-plane), from one corner to the other
//! along the tool's x-axis (`across`), rising from the TCP, the middle and lowest point
//! of the edge, toward the concave side (`up`, along the tool's y-axis, on the side that
//! points away from the board). One model, three cross-sections
//! ([`crate::drawing::Edge`]):
//!
//! - gouge: the arc `up = R - sqrt(R² - across²)`, corners `width` apart;
//! - flat chisel: `up = 0`;
//! - V-tool: `up = |across| / tan(angle / 2)`.
//!
//! The arc is cut into chords whose sagitta is [`CHORD_CELLS`] of a cell (5 µm at the
//! default 0.1 mm cells), an even number of them so that the middle of the edge, where
//! a groove's depth is measured, is a vertex. The corners and the middle lie on the arc;
//! the vertices between lie 2/3 of a sagitta outside it, so that each chord crosses the
//! arc and strays from it as much outside as inside: a groove comes out neither
//! shallower nor deeper on average (its volume right), by at most 3.5 µm anywhere.

use crate::drawing::Edge;

/// The edge, ready to sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct EdgeShape {
    /// Vertices `[across, up]` (m), from the corner at negative `across` to the other.
    pub points: Vec<[f64; 2]>,
    /// The farthest any point of the edge lies from the TCP (m).
    pub reach: f64,
}

/// Most chords an arc is cut into.
const MAX_CHORDS: usize = 512;
/// The largest sagitta of a gouge's chords, in cells: the chords stray from the arc by
/// at most 0.7 of it.
pub const CHORD_CELLS: f64 = 0.05;

impl EdgeShape {
    /// The polyline of `edge` for a simulation at `resolution` (m, the cell size).
    pub fn new(edge: &Edge, resolution: f64) -> EdgeShape {
        let points: Vec<[f64; 2]> = match *edge {
            Edge::Gouge { width, radius } => {
                let half = (0.5 * width / radius).clamp(0.0, 1.0).asin();
                // Chord sagitta R (1 - cos(step / 2)) ~ R step² / 8 at most CHORD_CELLS.
                let step = (8.0 * CHORD_CELLS * resolution / radius).sqrt();
                // An even count: the middle of the edge, its lowest point, is a vertex.
                let n = ((half / step).ceil() as usize * 2).clamp(4, MAX_CHORDS);
                let sagitta = radius * (1.0 - (half / n as f64).cos());
                (0..=n)
                    .map(|i| {
                        let a = half * (2.0 * i as f64 - n as f64) / n as f64;
                        // The vertices between the corners and the middle lie 2/3 of a
                        // sagitta outside the arc: the chords then cross it, and stray
                        // from it as much outside as inside.
                        let r = if i == 0 || i == n || 2 * i == n {
                            radius
                        } else {
                            radius + 2.0 / 3.0 * sagitta
                        };
                        [r * a.sin(), radius - r * a.cos()]
                    })
                    .collect()
            }
            Edge::Chisel { width } => vec![[-0.5 * width, 0.0], [0.0, 0.0], [0.5 * width, 0.0]],
            Edge::Vtool { width, angle } => {
                let rise = 0.5 * width / (0.5 * angle).tan();
                vec![[-0.5 * width, rise], [0.0, 0.0], [0.5 * width, rise]]
            }
        };
        let reach = points.iter().map(|p| p[0].hypot(p[1])).fold(0.0, f64::max);
        EdgeShape { points, reach }
    }

    /// The two corners, `[across, up]`.
    pub fn corners(&self) -> [[f64; 2]; 2] {
        [self.points[0], self.points[self.points.len() - 1]]
    }

    /// The four corners of the rectangle `across × up` that holds the whole edge: a
    /// distance that is convex in the edge's coordinates (how far a point of the edge
    /// moves between two poses) is largest on the edge at one of them or less.
    pub fn bounds(&self) -> [[f64; 2]; 4] {
        let w = self.points.iter().map(|p| p[0].abs()).fold(0.0, f64::max);
        let h = self.points.iter().map(|p| p[1]).fold(0.0, f64::max);
        [[-w, 0.0], [w, 0.0], [-w, h], [w, h]]
    }
}

/// The radius of a gouge's sweep from its profile: the straight-line width `chord`
/// between the corners and the depth `sagitta` of the arc below that line at the middle
/// (both m): `R = (chord² / 4 + sagitta²) / (2 sagitta)`. This is how a maker measures
/// their own gouge (`docs/language/header.md`, "The cutting edge"); `None` for a sagitta
/// that is not positive (a flat edge).
pub fn sweep_radius(chord: f64, sagitta: f64) -> Option<f64> {
    (sagitta > 0.0 && chord.is_finite() && sagitta.is_finite())
        .then(|| (0.25 * chord * chord + sagitta * sagitta) / (2.0 * sagitta))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_half_circle_gouge_has_its_corners_a_radius_up() {
        let e = EdgeShape::new(&Edge::PFEIL_9_15, 1e-4);
        let [a, b] = e.corners();
        assert!((a[0] + 7.5e-3).abs() < 1e-12 && (b[0] - 7.5e-3).abs() < 1e-12);
        assert!((a[1] - 7.5e-3).abs() < 1e-12 && (b[1] - 7.5e-3).abs() < 1e-12);
        assert!((e.reach - 7.5e-3 * 2f64.sqrt()).abs() < 1e-12);
        // The corners and the middle on the arc, the rest 2/3 of a sagitta outside it;
        // no point of a chord farther than 0.7 of a sagitta from the arc (the chords
        // next to a vertex on it).
        let r = 7.5e-3;
        let n = e.points.len() - 1;
        assert_eq!(n % 2, 0);
        assert_eq!(e.points[n / 2], [0.0, 0.0]);
        let dist = |p: [f64; 2]| p[0].hypot(p[1] - r) - r;
        let sagitta = r * (1.0 - (std::f64::consts::FRAC_PI_2 / n as f64).cos());
        assert!(sagitta <= 1e-4 * CHORD_CELLS);
        for (i, p) in e.points.iter().enumerate() {
            let want = if i == 0 || i == n || 2 * i == n {
                0.0
            } else {
                2.0 / 3.0 * sagitta
            };
            assert!((dist(*p) - want).abs() < 1e-9 * sagitta, "{i}");
        }
        for w in e.points.windows(2) {
            for k in 0..=10 {
                let u = k as f64 / 10.0;
                let p = [
                    w[0][0] + u * (w[1][0] - w[0][0]),
                    w[0][1] + u * (w[1][1] - w[0][1]),
                ];
                assert!(dist(p).abs() <= 0.7 * sagitta);
            }
        }
        assert_eq!(e.points.len() - 1, 44, "chords");
    }

    #[test]
    fn chisels_and_v_tools_are_the_same_model() {
        let c = EdgeShape::new(&Edge::Chisel { width: 0.01 }, 1e-4);
        assert_eq!(c.corners(), [[-0.005, 0.0], [0.005, 0.0]]);
        let v = EdgeShape::new(
            &Edge::Vtool {
                width: 0.01,
                angle: 90f64.to_radians(),
            },
            1e-4,
        );
        let [a, _] = v.corners();
        assert!((a[1] - 0.005).abs() < 1e-12, "{a:?}");
        assert_eq!(v.bounds()[1], [0.005, 0.0]);
        assert!((v.bounds()[3][1] - 0.005).abs() < 1e-12);
    }

    #[test]
    fn the_radius_of_a_sweep_from_chord_and_sagitta() {
        // A half circle: the sagitta is half the chord.
        assert_eq!(sweep_radius(0.015, 0.0075), Some(0.0075));
        let r = sweep_radius(0.015, 0.003).unwrap();
        // The arc of that radius through the corners dips 3 mm.
        assert!((r - (r * r - 0.0075f64.powi(2)).sqrt() - 0.003).abs() < 1e-12);
        assert_eq!(sweep_radius(0.015, 0.0), None);
    }

    /// The figures `docs/language/header.md` quotes: the radius a groove's width and
    /// depth imply (the groove seen as the bottom of the edge's arc, edge upright), for
    /// the study's Table 1 manual cut and Rep 9, and the radius of the example's gouge.
    #[test]
    fn the_study_grooves_imply_a_radius_larger_than_a_half_circle() {
        let manual = sweep_radius(8.9e-3, 1.16e-3).unwrap();
        let rep9 = sweep_radius(8.2e-3, 0.84e-3).unwrap();
        assert_eq!(format!("{:.1}", manual * 1e3), "9.1");
        assert_eq!(format!("{:.1}", rep9 * 1e3), "10.4");
        // The measured Pfeil 7/20 of the example there.
        let r = sweep_radius(20e-3, 3.1e-3).unwrap();
        assert_eq!(format!("{:.1}", r * 1e3), "17.7");
    }
}
