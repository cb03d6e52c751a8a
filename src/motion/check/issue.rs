//! The issues the trajectory checks report: kinds with stable names, where they are, and
//! the message a maker reads.

use serde::Serialize;

/// What is wrong with a stretch of samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum IssueKind {
    /// Sample times do not start at 0 and step by the declared period.
    Timing,
    /// A position or quaternion component is NaN or infinite.
    NonFinite,
    /// A quaternion's norm differs from 1.
    NonUnitQuaternion,
    /// Consecutive quaternions lie in opposite hemispheres (`q` then nearly `-q`).
    QuaternionSignFlip,
    /// The position moves more than the jump threshold between consecutive samples.
    PositionJump,
    /// The orientation turns more than the jump threshold between consecutive samples.
    OrientationJump,
    /// Cartesian TCP speed beyond the arm's limit.
    Speed,
    /// Cartesian TCP acceleration beyond the arm's limit.
    Acceleration,
    /// Angular speed beyond the arm's limit.
    AngularSpeed,
    /// Angular acceleration beyond the arm's limit.
    AngularAcceleration,
    /// The program does not start or end at rest.
    NotAtRest,
    /// A travel or home move comes closer to the board than the clearance (or enters it).
    TravelThroughBoard,
    /// A cut's path goes deeper below the surface than the depth limit.
    TooDeep,
    /// A cut's path leans the blade to one side (its x-axis out of the board plane) more
    /// than the side-tilt limit.
    SideTilt,
    /// A joint beyond its position limit (`part`: the joint).
    JointPosition,
    /// A joint turning faster than its velocity limit (`part`: the joint).
    JointSpeed,
    /// A joint accelerating harder than its acceleration limit (`part`: the joint).
    JointAcceleration,
    /// A joint's jerk beyond its limit (`part`: the joint).
    JointJerk,
    /// The arm or its tool closer to the cell's base column, table or board than the
    /// cell clearance (`part`: the obstacle, [`crate::motion::joints::cell::Obstacle`]
    /// as a number).
    Collision,
}

impl IssueKind {
    /// Every kind, in catalogue order.
    pub const ALL: [IssueKind; 19] = [
        IssueKind::Timing,
        IssueKind::NonFinite,
        IssueKind::NonUnitQuaternion,
        IssueKind::QuaternionSignFlip,
        IssueKind::PositionJump,
        IssueKind::OrientationJump,
        IssueKind::Speed,
        IssueKind::Acceleration,
        IssueKind::AngularSpeed,
        IssueKind::AngularAcceleration,
        IssueKind::NotAtRest,
        IssueKind::TravelThroughBoard,
        IssueKind::TooDeep,
        IssueKind::SideTilt,
        IssueKind::JointPosition,
        IssueKind::JointSpeed,
        IssueKind::JointAcceleration,
        IssueKind::JointJerk,
        IssueKind::Collision,
    ];

    /// The stable snake_case name (never changes meaning once released).
    pub fn name(self) -> &'static str {
        match self {
            IssueKind::Timing => "timing",
            IssueKind::NonFinite => "non_finite",
            IssueKind::NonUnitQuaternion => "non_unit_quaternion",
            IssueKind::QuaternionSignFlip => "quaternion_sign_flip",
            IssueKind::PositionJump => "position_jump",
            IssueKind::OrientationJump => "orientation_jump",
            IssueKind::Speed => "speed",
            IssueKind::Acceleration => "acceleration",
            IssueKind::AngularSpeed => "angular_speed",
            IssueKind::AngularAcceleration => "angular_acceleration",
            IssueKind::NotAtRest => "not_at_rest",
            IssueKind::TravelThroughBoard => "travel_through_board",
            IssueKind::TooDeep => "too_deep",
            IssueKind::SideTilt => "side_tilt",
            IssueKind::JointPosition => "joint_position",
            IssueKind::JointSpeed => "joint_speed",
            IssueKind::JointAcceleration => "joint_acceleration",
            IssueKind::JointJerk => "joint_jerk",
            IssueKind::Collision => "collision",
        }
    }

    /// True when a smaller value is worse (heights above the surface); otherwise larger is.
    pub(crate) fn lower_is_worse(self) -> bool {
        matches!(self, IssueKind::TravelThroughBoard | IssueKind::Collision)
    }

    /// True for the kinds checked on the arm's joints.
    pub fn is_joint(self) -> bool {
        matches!(
            self,
            IssueKind::JointPosition
                | IssueKind::JointSpeed
                | IssueKind::JointAcceleration
                | IssueKind::JointJerk
        )
    }
}

/// The part of the program an issue belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case", tag = "part")]
pub enum Location {
    /// A cut's own path (approach, cut or retract).
    Cut {
        /// Index of the cut.
        cut: usize,
    },
    /// The travel from cut `from` to cut `to`.
    Travel {
        /// The cut before (`None` if the trajectory has none).
        from: Option<usize>,
        /// The cut after.
        to: Option<usize>,
    },
    /// The move from the home pose to the first cut.
    HomeApproach {
        /// The first cut.
        to: Option<usize>,
    },
    /// The move from the last cut back to the home pose.
    HomeReturn {
        /// The last cut.
        from: Option<usize>,
    },
}

impl Location {
    /// The cut whose source span a diagnostic should point at: the cut itself, the cut a
    /// travel leads to (or leaves, when it leads nowhere), the first cut for the approach
    /// from home and the last for the return.
    pub fn responsible_cut(&self) -> Option<usize> {
        match *self {
            Location::Cut { cut } => Some(cut),
            Location::Travel { from, to } => to.or(from),
            Location::HomeApproach { to } => to,
            Location::HomeReturn { from } => from,
        }
    }

    /// A lowercase phrase naming the place ("cut 3", "the travel from cut 2 to cut 3").
    pub fn describe(&self) -> String {
        let name = |c: Option<usize>| c.map_or("?".to_string(), |c| format!("cut {c}"));
        match *self {
            Location::Cut { cut } => format!("cut {cut}"),
            Location::Travel { from, to } => {
                format!("the travel from {} to {}", name(from), name(to))
            }
            Location::HomeApproach { to } => format!("the move from home to {}", name(to)),
            Location::HomeReturn { from } => format!("the return home from {}", name(from)),
        }
    }
}

/// One issue: a kind, where, and the worst value over a run of consecutive samples.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Issue {
    /// What is wrong.
    pub kind: IssueKind,
    /// Where in the program.
    pub location: Location,
    /// Index of the first offending sample.
    pub first_sample: usize,
    /// Number of consecutive offending samples merged into this issue.
    pub count: usize,
    /// Time of the worst sample (s).
    pub t: f64,
    /// The worst value (unit by kind: m, m/s, m/s², rad, rad/s, rad/s², s, or a norm).
    pub value: f64,
    /// The limit it was held against, same unit.
    pub limit: f64,
    /// Which part of the arm, for the joint kinds (the joint, 0-based) and for
    /// [`IssueKind::Collision`] (the obstacle and body, see
    /// [`super::collision_of`]); 0 for the others.
    pub part: usize,
}

impl Issue {
    /// The message: lowercase, no full stop, with the worst value, its limit and where.
    pub fn message(&self) -> String {
        let (v, l, t) = (self.value, self.limit, self.t);
        let mm = |x: f64| format!("{:.1} mm", x * 1000.0);
        let deg = |x: f64| format!("{:.1}°", x.to_degrees());
        let what = match self.kind {
            IssueKind::Timing => {
                format!("sample time {v:.6} s is off the {l:.6} s sample period")
            }
            IssueKind::NonFinite => format!("the pose at {t:.3} s is not a finite number"),
            IssueKind::NonUnitQuaternion => {
                format!("the orientation at {t:.3} s is not a unit quaternion (norm {v:.6})")
            }
            IssueKind::QuaternionSignFlip => {
                format!("the orientation quaternion flips sign at {t:.3} s")
            }
            IssueKind::PositionJump => format!(
                "the tool jumps {} between two samples at {t:.3} s (limit {})",
                mm(v),
                mm(l)
            ),
            IssueKind::OrientationJump => format!(
                "the tool turns {} between two samples at {t:.3} s (limit {})",
                deg(v),
                deg(l)
            ),
            IssueKind::Speed => format!(
                "tool speed {:.1} mm/s at {t:.3} s exceeds the limit of {:.1} mm/s",
                v * 1e3,
                l * 1e3
            ),
            IssueKind::Acceleration => format!(
                "tool acceleration {v:.2} m/s² at {t:.3} s exceeds the limit of {l:.2} m/s²"
            ),
            IssueKind::AngularSpeed => format!(
                "tool angular speed {v:.3} rad/s at {t:.3} s exceeds the limit of {l:.3} rad/s"
            ),
            IssueKind::AngularAcceleration => format!(
                "tool angular acceleration {v:.2} rad/s² at {t:.3} s exceeds the limit of {l:.2} rad/s²"
            ),
            IssueKind::NotAtRest => format!(
                "the program {} moving at {:.1} mm/s instead of at rest (limit {:.1} mm/s)",
                if self.first_sample == 0 { "starts" } else { "ends" },
                v * 1000.0,
                l * 1000.0
            ),
            IssueKind::TravelThroughBoard => {
                let place = if v < 0.0 {
                    format!("{} below the surface", mm(-v))
                } else {
                    format!("{} above the surface", mm(v))
                };
                format!(
                    "travel passes {place} at {t:.3} s, closer than the clearance of {}",
                    mm(l)
                )
            }
            IssueKind::TooDeep => format!(
                "the tool reaches {} below the surface at {t:.3} s, deeper than the limit of {}",
                mm(v),
                mm(l)
            ),
            IssueKind::SideTilt => format!(
                "the blade tilts {} to one side at {t:.3} s, more than the limit of {}",
                deg(v),
                deg(l)
            ),
            IssueKind::JointPosition => format!(
                "joint {} reaches {v:.3} rad at {t:.3} s, beyond its limit of {l:.3} rad",
                self.part + 1
            ),
            IssueKind::JointSpeed => format!(
                "joint {} turns at {v:.2} rad/s at {t:.3} s, faster than its limit of {l:.2} rad/s",
                self.part + 1
            ),
            IssueKind::JointAcceleration => format!(
                "joint {} accelerates at {v:.2} rad/s² at {t:.3} s, beyond its limit of {l:.2} rad/s²",
                self.part + 1
            ),
            IssueKind::JointJerk => format!(
                "joint {}'s jerk is {v:.0} rad/s³ at {t:.3} s, beyond its limit of {l:.0} rad/s³",
                self.part + 1
            ),
            IssueKind::Collision => {
                let (obstacle, tool) = super::joints::collision_of(self.part);
                format!(
                    "{} comes within {} of {} at {t:.3} s, closer than {}",
                    if tool { "the tool" } else { "the arm" },
                    mm(v.max(0.0)),
                    obstacle.name(),
                    mm(l)
                )
            }
        };
        let over = if self.count > 1 {
            format!(" (over {} samples)", self.count)
        } else {
            String::new()
        };
        format!("{what} in {}{over}", self.location.describe())
    }
}
