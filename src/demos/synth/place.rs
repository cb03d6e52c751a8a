//! Placing a demonstration on the board and checking the arm could have held it.
//!
//! A placement is the cut's entry point on the board and its heading. The drawn cut must
//! lie on the board (0.35 to 0.6 m in front of the robot base, within `y_range` sideways),
//! and every recorded pose must be one the FR3 holds with the gouge fixture, tracked from
//! pose to pose without a joint jump, with a margin to the joint limits and no joint
//! faster than the arm's velocity limit; otherwise
//! the placement is drawn again. That is what kinesthetic teaching guarantees for real
//! recordings: the arm itself held every pose.

use super::motion::LocalPose;
use super::path::CutPath;
use crate::robot::{self, GougeFixture, IkOptions, Joints, QD_MAX, Q_MAX, Q_MIN};
use nalgebra::{Isometry3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};
use rand::Rng;
use serde::Serialize;
use std::f64::consts::TAU;

/// The board the cuts are made on, in the robot base frame (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Board {
    /// Height of the top surface (m); the study measured -18.2 mm.
    pub surface_z: f64,
    /// Extent in front of the base (m).
    pub x_range: (f64, f64),
    /// Extent sideways (m).
    pub y_range: (f64, f64),
    /// Margin kept to every joint limit (rad).
    pub joint_margin: f64,
}

impl Default for Board {
    fn default() -> Self {
        Board {
            surface_z: -0.0182,
            x_range: (0.35, 0.6),
            y_range: (-0.25, 0.25),
            joint_margin: 0.05,
        }
    }
}

/// Where a cut lies on the board: its entry point and heading (base frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    /// Entry point x (m).
    pub x: f64,
    /// Entry point y (m).
    pub y: f64,
    /// Heading of the cut's start tangent (rad from the base x-axis).
    pub heading: f64,
}

impl Placement {
    /// Draws a placement uniformly on the board with a uniform heading.
    pub fn draw<R: Rng>(board: &Board, rng: &mut R) -> Placement {
        Placement {
            x: rng.random_range(board.x_range.0..=board.x_range.1),
            y: rng.random_range(board.y_range.0..=board.y_range.1),
            heading: rng.random_range(0.0..TAU),
        }
    }

    /// A point of the cut's frame in the base frame's board plane.
    pub fn to_board(&self, xy: [f64; 2]) -> [f64; 2] {
        let (c, s) = (self.heading.cos(), self.heading.sin());
        [
            self.x + c * xy[0] - s * xy[1],
            self.y + s * xy[0] + c * xy[1],
        ]
    }

    /// Whether the whole drawn cut lies on the board.
    pub fn on_board(&self, path: &CutPath, board: &Board) -> bool {
        (0..=32).all(|k| {
            let (xy, _) = path.at(path.length() * k as f64 / 32.0);
            let [x, y] = self.to_board(xy);
            (board.x_range.0..=board.x_range.1).contains(&x)
                && (board.y_range.0..=board.y_range.1).contains(&y)
        })
    }

    /// The tool centre point pose (`O_T_EE`) in the base frame of a pose in the cut's
    /// frame. Tool frame: z along the shaft toward the edge, x across the blade
    /// (horizontal, to the left of the heading before roll), y = z × x.
    pub fn tool_pose(&self, lp: &LocalPose, board: &Board) -> Isometry3<f64> {
        let [x, y] = self.to_board([lp.p[0], lp.p[1]]);
        let h = self.heading + lp.heading;
        let d = Vector3::new(h.cos(), h.sin(), 0.0);
        let up = Vector3::z();
        let z = d * lp.angle.cos() - up * lp.angle.sin();
        let xa = up.cross(&d);
        let ya = z.cross(&xa);
        let base =
            UnitQuaternion::from_rotation_matrix(&Rotation3::from_basis_unchecked(&[xa, ya, z]));
        let roll = UnitQuaternion::from_axis_angle(&Unit::new_unchecked(d), -lp.roll);
        Isometry3::from_parts(
            Translation3::new(x, y, board.surface_z + lp.p[2]),
            roll * base,
        )
    }
}

/// Whether the arm can hold every pose of a trajectory sampled at `rate` (Hz): tracked
/// by the IK without jumps, with `board.joint_margin` to every position limit and every
/// joint slower than the FR3's velocity limit. Returns the joints on success.
pub fn holdable(
    poses: &[Isometry3<f64>],
    fixture: &GougeFixture,
    board: &Board,
    rate: f64,
) -> Option<Vec<Joints>> {
    let f_t_ee = fixture.f_t_ee();
    let qs = robot::track(poses, &f_t_ee, &IkOptions::default()).ok()?;
    let m = board.joint_margin;
    let inside = qs
        .iter()
        .all(|q| (0..robot::DOF).all(|i| q[i] >= Q_MIN[i] + m && q[i] <= Q_MAX[i] - m));
    let slow = qs
        .windows(2)
        .all(|w| (0..robot::DOF).all(|i| (w[1][i] - w[0][i]).abs() * rate <= QD_MAX[i]));
    (inside && slow).then_some(qs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tool_frame_follows_design() {
        let pl = Placement {
            x: 0.5,
            y: 0.0,
            heading: 0.0,
        };
        let lp = LocalPose {
            p: [0.0, 0.0, -0.001],
            heading: 0.0,
            angle: 20f64.to_radians(),
            roll: 0.0,
        };
        let t = pl.tool_pose(&lp, &Board::default());
        let z = t.rotation * Vector3::z();
        let x = t.rotation * Vector3::x();
        // Shaft forward and down at 20 degrees, blade across (to the left), edge 1 mm deep.
        assert!(
            (z - Vector3::new(20f64.to_radians().cos(), 0.0, -20f64.to_radians().sin())).norm()
                < 1e-12
        );
        assert!((x - Vector3::y()).norm() < 1e-12);
        assert!((t.translation.z - (-0.0192)).abs() < 1e-12);
    }

    #[test]
    fn positive_roll_tips_the_blade_left() {
        let pl = Placement {
            x: 0.5,
            y: 0.0,
            heading: 0.0,
        };
        let lp = LocalPose {
            p: [0.0; 3],
            heading: 0.0,
            angle: 0.3,
            roll: 0.1,
        };
        let y = pl.tool_pose(&lp, &Board::default()).rotation * Vector3::y();
        assert!(y.y > 0.05);
    }
}
