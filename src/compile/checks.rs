//! From trajectory check issues to diagnostics.
//!
//! `motion::check` finds what is wrong with the finished trajectory and where (a cut, or
//! the travel into it); this module gives every kind of issue its own stable code, keeps
//! the worst run of each kind and place, and writes the message a maker reads: at the
//! responsible cut's `cut` statement with its pattern call chain, the value and the limit
//! with units, and a `help:` saying how to fix it or where the limit is set. Kinds that
//! a valid program cannot trigger (carvec builds every path at rest, on the sample grid,
//! finite, unit and sign-continuous) are internal guards and say so.

use super::program::chain_notes;
use crate::diag::{codes, Code, Diagnostic};
use crate::drawing::Drawing;
use crate::eval::settings::{
    DEFAULT_CLEARANCE, DEFAULT_MAX_DEPTH, DEFAULT_MAX_SIDE_TILT, FR3_MAX_ACCEL,
    FR3_MAX_ANGULAR_ACCEL, FR3_MAX_ANGULAR_SPEED, FR3_MAX_SPEED,
};
use crate::motion::{Issue, IssueKind, Location};

/// The stable code of each kind of trajectory check.
pub fn code(kind: IssueKind) -> Code {
    match kind {
        IssueKind::TooDeep => codes::CUT_TOO_DEEP,
        IssueKind::TravelThroughBoard => codes::TRAVEL_THROUGH_BOARD,
        IssueKind::SideTilt => codes::SIDE_TILT,
        IssueKind::Speed => codes::SPEED_LIMIT,
        IssueKind::Acceleration => codes::ACCELERATION_LIMIT,
        IssueKind::AngularSpeed => codes::ANGULAR_SPEED_LIMIT,
        IssueKind::AngularAcceleration => codes::ANGULAR_ACCELERATION_LIMIT,
        IssueKind::PositionJump => codes::POSITION_JUMP,
        IssueKind::OrientationJump => codes::ORIENTATION_JUMP,
        IssueKind::JointPosition => codes::JOINT_POSITION_LIMIT,
        IssueKind::JointSpeed => codes::JOINT_SPEED_LIMIT,
        IssueKind::JointAcceleration => codes::JOINT_ACCELERATION_LIMIT,
        IssueKind::JointJerk => codes::JOINT_JERK_LIMIT,
        IssueKind::Collision => codes::CELL_COLLISION,
        IssueKind::NotAtRest => codes::NOT_AT_REST,
        IssueKind::Timing => codes::SAMPLE_TIMING,
        IssueKind::NonFinite => codes::NON_FINITE_POSE,
        IssueKind::NonUnitQuaternion => codes::NON_UNIT_QUATERNION,
        IssueKind::QuaternionSignFlip => codes::QUATERNION_SIGN_FLIP,
    }
}

/// True for the kinds no valid program can trigger: they guard against carvec's own
/// errors (the motion stage builds paths at rest at both ends, on the sample grid, with
/// finite poses and unit, sign-continuous quaternions).
pub fn is_internal(kind: IssueKind) -> bool {
    matches!(
        kind,
        IssueKind::NotAtRest
            | IssueKind::Timing
            | IssueKind::NonFinite
            | IssueKind::NonUnitQuaternion
            | IssueKind::QuaternionSignFlip
    )
}

fn mm(x: f64) -> String {
    format!("{:.1} mm", x * 1e3)
}

/// How to fix an issue, naming the limit's setting and default, if a fix is known.
pub fn help(issue: &Issue) -> Option<String> {
    let deg = |x: f64| format!("{:.0}°", x.to_degrees());
    Some(match issue.kind {
        IssueKind::TooDeep => format!(
            "plan the cut shallower (a higher `plane_offset`), or raise the limit knowingly \
             with `limits max_depth=...` ({} by default)",
            mm(DEFAULT_MAX_DEPTH)
        ),
        IssueKind::TravelThroughBoard => match issue.location {
            Location::HomeApproach { .. } | Location::HomeReturn { .. } => format!(
                "put `home at=(x, y, z)` at least the clearance above the board, or lower \
                 `travel clearance=...` ({} by default)",
                mm(DEFAULT_CLEARANCE)
            ),
            _ => format!(
                "the cut starts or ends inside the clearance: lower `travel clearance=...` \
                 ({} by default), or check the cut's skill and `plane_offset`",
                mm(DEFAULT_CLEARANCE)
            ),
        },
        IssueKind::SideTilt => format!(
            "draw the cut like the skill's demonstrations, name another `skill=`, or raise \
             the limit knowingly with `limits max_side_tilt=...` ({} by default)",
            deg(DEFAULT_MAX_SIDE_TILT)
        ),
        IssueKind::Speed => format!(
            "slow the cut with a lower `speed=` or the travel with `travel speed=...`, or \
             raise `limits max_speed=...` (at most the FR3's {FR3_MAX_SPEED:.1} m/s)"
        ),
        IssueKind::Acceleration => format!(
            "lengthen the cut or slow it with a lower `speed=`, or raise \
             `limits max_accel=...` (at most the FR3's {FR3_MAX_ACCEL:.1} m/s²)"
        ),
        IssueKind::AngularSpeed => format!(
            "slow the cut with a lower `speed=` or draw a gentler curve, or raise \
             `limits max_angular_speed=...` (at most the FR3's {FR3_MAX_ANGULAR_SPEED:.1} rad/s)"
        ),
        IssueKind::AngularAcceleration => format!(
            "slow the cut with a lower `speed=` or draw a gentler curve, or raise \
             `limits max_angular_accel=...` (at most the FR3's {FR3_MAX_ANGULAR_ACCEL:.1} rad/s²)"
        ),
        IssueKind::PositionJump | IssueKind::OrientationJump => {
            "slow the cut with a lower `speed=`, or sample the output finer with `--rate` \
             (the limit is per sample)"
                .to_string()
        }
        IssueKind::JointPosition
        | IssueKind::JointSpeed
        | IssueKind::JointAcceleration
        | IssueKind::JointJerk => "slow the cut with a lower `speed=`, or move or turn the board \
             (`workpiece origin=`, `heading=`) so that the arm works in front of its base; \
             `carvec explain` shows each cut's joint margin"
            .to_string(),
        IssueKind::Collision => "move the board away from the robot's base (`workpiece \
             origin=`), or give its true `thickness` and `size` (the checks place the table \
             and the board from them)"
            .to_string(),
        _ => return None,
    })
}

/// One issue per kind and place: the worst run (farthest beyond its limit), with the
/// sample counts of all runs added up. Keeps the order of first appearance.
pub fn worst_per_kind_and_place(issues: Vec<Issue>) -> Vec<Issue> {
    let mut worst: Vec<Issue> = Vec::new();
    let mut index = std::collections::HashMap::new();
    for issue in issues {
        match index.get(&(issue.kind, issue.location)) {
            Some(&i) => {
                let w: &mut Issue = &mut worst[i];
                let count = w.count + issue.count;
                if (issue.value - issue.limit).abs() > (w.value - w.limit).abs() {
                    *w = issue;
                }
                w.count = count;
            }
            None => {
                index.insert((issue.kind, issue.location), worst.len());
                worst.push(issue);
            }
        }
    }
    worst
}

/// The diagnostic of one issue, at its responsible cut (the last cut if none is named).
/// A travel also labels the cut it leaves.
pub fn diagnostic(issue: &Issue, drawing: &Drawing) -> Diagnostic {
    let last = drawing.cuts.len().saturating_sub(1);
    let cut = &drawing.cuts[issue.location.responsible_cut().unwrap_or(last)];
    let mut d = Diagnostic::error(code(issue.kind), cut.span, issue.message())
        .with_primary_label(format!("in {}", issue.location.describe()));
    if let Location::Travel {
        from: Some(from),
        to: Some(_),
    } = issue.location
    {
        d = d.with_label(drawing.cuts[from].span, "the travel starts after this cut");
    }
    if is_internal(issue.kind) {
        d = d.with_note(
            "this check guards against an internal error of carvec, not a mistake in the \
             program: please report it with the program",
        );
    }
    if let Some(h) = help(issue) {
        d = d.with_help(h);
    }
    chain_notes(d, cut)
}

/// The diagnostics of a trajectory's issues: one per kind and place, in order of first
/// appearance.
pub fn diagnostics(issues: Vec<Issue>, drawing: &Drawing) -> Vec<Diagnostic> {
    worst_per_kind_and_place(issues)
        .iter()
        .map(|i| diagnostic(i, drawing))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_has_its_own_code_in_the_compile_section() {
        let mut ids: Vec<&str> = IssueKind::ALL.iter().map(|&k| code(k).id).collect();
        assert!(ids.iter().all(|id| id.starts_with("E07")), "{ids:?}");
        ids.sort();
        ids.dedup();
        assert_eq!(ids.len(), IssueKind::ALL.len());
        for k in IssueKind::ALL {
            assert!(codes::ALL.contains(&code(k)), "{k:?} not registered");
            // Internal guards are catalogued as such; the others have a fix.
            assert_eq!(
                code(k).title.contains("internal guard"),
                is_internal(k),
                "{k:?}"
            );
        }
    }

    #[test]
    fn the_worst_run_of_a_kind_and_place_is_kept_with_all_samples_counted() {
        let issue = |value: f64, first: usize, cut: usize| Issue {
            kind: IssueKind::Speed,
            location: Location::Cut { cut },
            first_sample: first,
            count: 2,
            t: first as f64 * 0.01,
            value,
            limit: 1.0,
            part: 0,
        };
        let merged = worst_per_kind_and_place(vec![
            issue(1.5, 10, 0),
            issue(1.2, 20, 1),
            issue(2.0, 30, 0),
        ]);
        assert_eq!(merged.len(), 2);
        assert_eq!((merged[0].value, merged[0].count), (2.0, 4));
        assert_eq!((merged[1].value, merged[1].count), (1.2, 2));
    }
}
