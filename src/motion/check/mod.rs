//! Checks on a finished trajectory, before anything is written.
//!
//! The output drives a robot into wood, so every trajectory is checked sample by sample:
//! timing at the declared period, finite values, unit quaternions without sign flips, no
//! pose jumps between consecutive samples, Cartesian and angular speed and acceleration
//! (finite differences) within the arm's limits, rest at both ends, travel never closer to
//! the board than the clearance, and cuts never deeper than the depth limit. Each
//! [`Issue`] names its [`Location`] (the cut, or the travel between two cuts, that caused
//! it) so the compile can report it at that cut's source span; runs of consecutive
//! offending samples of one kind and place are merged into one issue with the worst value.
//! See `docs/travel-and-checks.md` for every limit and its default.

mod issue;

pub use issue::{Issue, IssueKind, Location};

use super::{rotation_vector, Sample, SegmentKind, Trajectory};
use crate::drawing::Settings;
use nalgebra::Vector3;
use serde::Serialize;

/// The FR3's published Cartesian angular speed limit (rad/s, libfranka's
/// `kMaxRotationalVelocity` before its safety margins).
pub const FR3_MAX_ANGULAR_SPEED: f64 = 2.5;
/// The FR3's published Cartesian angular acceleration limit (rad/s²).
pub const FR3_MAX_ANGULAR_ACCEL: f64 = 17.0;
/// Default largest position step between consecutive samples (m).
pub const DEFAULT_MAX_STEP: f64 = 0.010;
/// Default largest orientation step between consecutive samples (rad, 5°).
pub const DEFAULT_MAX_STEP_ANGLE: f64 = 5.0 * std::f64::consts::PI / 180.0;
/// Default largest speed over the first and last sample interval (m/s).
pub const DEFAULT_REST_SPEED: f64 = 0.005;

/// The limits the checks hold a trajectory to.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Thresholds {
    /// Height of the board surface (m, robot base frame).
    pub surface_z: f64,
    /// Least height above the surface for travel and home moves (m).
    pub clearance: f64,
    /// Deepest allowed TCP position below the surface on a cut's path (m, positive).
    pub max_depth: f64,
    /// Largest Cartesian speed (m/s).
    pub max_speed: f64,
    /// Largest Cartesian acceleration (m/s²).
    pub max_accel: f64,
    /// Largest angular speed (rad/s).
    pub max_angular_speed: f64,
    /// Largest angular acceleration (rad/s²).
    pub max_angular_accel: f64,
    /// Largest position step between consecutive samples (m).
    pub max_step: f64,
    /// Largest orientation step between consecutive samples (rad).
    pub max_step_angle: f64,
    /// Largest speed over the first and the last sample interval (m/s).
    pub rest_speed: f64,
    /// Largest deviation of a quaternion's norm from 1.
    pub unit_tolerance: f64,
    /// Largest deviation of a sample time from `n * period` (s).
    pub time_tolerance: f64,
}

impl Thresholds {
    /// The thresholds of a program: board, clearance and limits from its settings, angular
    /// limits the FR3's, steps and tolerances the defaults above.
    pub fn from_settings(settings: &Settings) -> Self {
        Thresholds {
            surface_z: settings.workpiece.surface_z,
            clearance: settings.travel.clearance,
            max_depth: settings.limits.max_depth,
            max_speed: settings.limits.max_speed,
            max_accel: settings.limits.max_accel,
            max_angular_speed: FR3_MAX_ANGULAR_SPEED,
            max_angular_accel: FR3_MAX_ANGULAR_ACCEL,
            max_step: DEFAULT_MAX_STEP,
            max_step_angle: DEFAULT_MAX_STEP_ANGLE,
            rest_speed: DEFAULT_REST_SPEED,
            unit_tolerance: 1e-6,
            time_tolerance: 1e-6,
        }
    }
}

/// Collects issues, merging runs of consecutive samples of one kind and place.
struct Collector {
    issues: Vec<Issue>,
}

impl Collector {
    fn add(
        &mut self,
        kind: IssueKind,
        location: Location,
        sample: usize,
        t: f64,
        value: f64,
        limit: f64,
    ) {
        if let Some(last) = self
            .issues
            .iter_mut()
            .rev()
            .find(|i| i.kind == kind && i.location == location)
        {
            if last.first_sample + last.count == sample {
                last.count += 1;
                let worse = if kind.lower_is_worse() {
                    value < last.value
                } else {
                    value > last.value
                };
                if worse {
                    last.value = value;
                    last.t = t;
                }
                return;
            }
        }
        self.issues.push(Issue {
            kind,
            location,
            first_sample: sample,
            count: 1,
            t,
            value,
            limit,
        });
    }
}

/// The location of each sample, tracking the last cut seen for travel and the return.
fn locations(samples: &[Sample]) -> Vec<Location> {
    let mut last_cut = None;
    samples
        .iter()
        .map(|s| {
            let loc = match (s.kind, s.cut) {
                (k, Some(c)) if k.is_cut_path() => Location::Cut { cut: c },
                (k, None) if k.is_cut_path() => Location::Travel {
                    from: last_cut,
                    to: None,
                },
                (SegmentKind::Travel, to) => Location::Travel { from: last_cut, to },
                (_, Some(to)) => Location::HomeApproach { to: Some(to) },
                _ => Location::HomeReturn { from: last_cut },
            };
            if s.kind.is_cut_path() && s.cut.is_some() {
                last_cut = s.cut;
            }
            loc
        })
        .collect()
}

fn finite(s: &Sample) -> bool {
    s.pose.position.iter().all(|v| v.is_finite())
        && s.pose
            .orientation
            .quaternion()
            .coords
            .iter()
            .all(|v| v.is_finite())
}

/// Linear velocity, angular velocity and the interval they were taken over.
type Rates = (Vector3<f64>, Vector3<f64>, f64);

/// Checks a trajectory and returns its issues, ordered by first sample and kind.
pub fn check(traj: &Trajectory, th: &Thresholds) -> Vec<Issue> {
    let samples = &traj.samples;
    let loc = locations(samples);
    let mut c = Collector { issues: Vec::new() };
    let period_ok = traj.period.is_finite() && traj.period > 0.0;
    // Per-sample checks, and which samples are sound enough for differences.
    let mut sound = vec![true; samples.len()];
    for (n, s) in samples.iter().enumerate() {
        let (t, l) = (s.t, loc[n]);
        if period_ok {
            let due = n as f64 * traj.period;
            let off = (s.t - due).abs();
            if off.is_nan() || off > th.time_tolerance {
                c.add(IssueKind::Timing, l, n, t, s.t, traj.period);
            }
        } else if n == 0 {
            c.add(IssueKind::Timing, l, n, t, traj.period, traj.period);
        }
        if !finite(s) || !s.t.is_finite() {
            c.add(IssueKind::NonFinite, l, n, t, f64::NAN, 0.0);
            sound[n] = false;
            continue;
        }
        let norm = s.pose.orientation.quaternion().norm();
        if (norm - 1.0).abs() > th.unit_tolerance {
            c.add(IssueKind::NonUnitQuaternion, l, n, t, norm, 1.0);
            sound[n] = false;
        }
        let height = s.pose.position.z - th.surface_z;
        if s.kind.is_cut_path() {
            if -height > th.max_depth + 1e-9 {
                c.add(IssueKind::TooDeep, l, n, t, -height, th.max_depth);
            }
        } else if height < th.clearance - 1e-9 {
            c.add(IssueKind::TravelThroughBoard, l, n, t, height, th.clearance);
        }
    }
    // Differences between consecutive samples.
    let mut vel: Vec<Option<Rates>> = vec![None; samples.len()];
    for n in 1..samples.len() {
        let (a, b) = (&samples[n - 1], &samples[n]);
        if !(sound[n - 1] && sound[n]) {
            continue;
        }
        let (t, l) = (b.t, loc[n]);
        let dot = a.pose.orientation.coords.dot(&b.pose.orientation.coords);
        if dot < 0.0 {
            c.add(IssueKind::QuaternionSignFlip, l, n, t, dot, 0.0);
        }
        let step = (b.pose.position - a.pose.position).norm();
        if step > th.max_step {
            c.add(IssueKind::PositionJump, l, n, t, step, th.max_step);
        }
        let rotation = rotation_vector(&(b.pose.orientation * a.pose.orientation.inverse()));
        let turn = rotation.norm();
        if turn > th.max_step_angle {
            c.add(IssueKind::OrientationJump, l, n, t, turn, th.max_step_angle);
        }
        let dt = b.t - a.t;
        if dt.is_nan() || dt <= 0.0 {
            if period_ok {
                c.add(IssueKind::Timing, l, n, t, b.t, traj.period);
            }
            continue;
        }
        let v = (b.pose.position - a.pose.position) / dt;
        // World-frame angular velocity (rad/s).
        let w = rotation / dt;
        if v.norm() > th.max_speed {
            c.add(IssueKind::Speed, l, n, t, v.norm(), th.max_speed);
        }
        if w.norm() > th.max_angular_speed {
            c.add(
                IssueKind::AngularSpeed,
                l,
                n,
                t,
                w.norm(),
                th.max_angular_speed,
            );
        }
        vel[n] = Some((v, w, dt));
    }
    for n in 1..samples.len().saturating_sub(1) {
        let (Some((v0, w0, d0)), Some((v1, w1, d1))) = (vel[n], vel[n + 1]) else {
            continue;
        };
        let h = 0.5 * (d0 + d1);
        let (acc, alpha) = ((v1 - v0).norm() / h, (w1 - w0).norm() / h);
        let (t, l) = (samples[n].t, loc[n]);
        if acc > th.max_accel {
            c.add(IssueKind::Acceleration, l, n, t, acc, th.max_accel);
        }
        if alpha > th.max_angular_accel {
            c.add(
                IssueKind::AngularAcceleration,
                l,
                n,
                t,
                alpha,
                th.max_angular_accel,
            );
        }
    }
    // Rest at both ends.
    let n = samples.len();
    if n >= 2 {
        for (i, k) in [(1, 0), (n - 1, n - 1)] {
            if let Some((v, _, _)) = vel[i] {
                if v.norm() > th.rest_speed {
                    c.add(
                        IssueKind::NotAtRest,
                        loc[k],
                        k,
                        samples[k].t,
                        v.norm(),
                        th.rest_speed,
                    );
                }
            }
        }
    }
    let mut issues = c.issues;
    issues.sort_by_key(|i| (i.first_sample, i.kind));
    issues
}
