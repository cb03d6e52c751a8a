//! The robot the demonstrations were recorded with and the carving is done on: a Franka
//! Research 3 with a hand gouge on a fixture.
//!
//! [`fr3`] holds the published kinematics and the conservative joint limits, [`fixture`]
//! the flange to tool transform (`F_T_EE`), [`ik`] a numerical inverse kinematics that
//! decides whether a tool pose, or a whole trajectory, can be held by the arm. Kinesthetic
//! demonstrations are held by the arm itself, so synthetic ones must pass this check.
//!
//! [`arm`] is the abstraction the joint planner works with; [`franka`] implements it for
//! the FR3 (Franka's published limits, continuation IK on the redundant arm), [`ur5e`]
//! and [`kr6_r900`] for two six-axis arms with closed-form inverses ([`analytic`]);
//! [`certify`] bounds what a Newton step of the FR3's continuation solve leaves, [`trig`]
//! carries joint angles' sines and cosines along a densely sampled path.

pub mod analytic;
pub mod arm;
pub mod certify;
pub mod fixture;
pub mod fr3;
pub mod franka;
pub mod ik;
pub mod kr6_r900;
pub mod raw;
pub mod trig;
pub mod ur5e;

pub use fixture::GougeFixture;
pub use fr3::{flange_pose, tool_pose, within_limits, Joints, DOF, QD_MAX, Q_MAX, Q_MIN, READY};
pub use ik::{solve, track, IkOptions};

/// The names [`arm_by_name`] knows, as a program selects an arm (`robot model=ur5e`).
pub const ARM_NAMES: &[&str] = &["fr3", "ur5e", "kr6_r900"];

/// The arm a program selects by `name`, or `None` for a name not in [`ARM_NAMES`].
pub fn arm_by_name(name: &str) -> Option<&'static dyn arm::Arm> {
    static UR5E: ur5e::Ur5e = ur5e::Ur5e;
    static KR6_R900: kr6_r900::Kr6R900 = kr6_r900::Kr6R900;
    match name {
        "fr3" => Some(&franka::FR3),
        "ur5e" => Some(&UR5E),
        "kr6_r900" => Some(&KR6_R900),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_listed_arm_is_found_under_its_own_name() {
        for name in ARM_NAMES {
            let arm = arm_by_name(name).expect("listed");
            assert_eq!(arm.name(), *name);
            assert_eq!(arm.joint_names().len(), arm.dof());
            assert!(arm.limits().within(&arm.ready(), arm.dof(), 0.0));
        }
        assert!(arm_by_name("ur10").is_none());
    }
}
