//! Checks on a finished trajectory, before anything is written.
//!
//! The output drives a robot into wood, so every trajectory is checked sample by sample:
//! timing at the declared period, finite values, unit quaternions without sign flips, no
//! pose jumps between consecutive samples, Cartesian and angular speed and acceleration
//! (finite differences) within the arm's limits, rest at both ends, travel never closer to
//! the board than the clearance, cuts never deeper than the depth limit nor leaning the
//! blade to one side beyond the side-tilt limit. With the arm given ([`Checker::with_joints`],
//! [`check_with_joints`]) the written joints are checked too ([`joints`]): position,
//! velocity, acceleration and jerk limits, and clearance from the cell. Each
//! [`Issue`] names its [`Location`] (the cut, or the travel between two cuts, that caused
//! it) so the compile can report it at that cut's source span; runs of consecutive
//! offending samples of one kind and place are merged into one issue with the worst value.
//! See `docs/travel-and-checks.md` for every limit and its default.

mod issue;
mod joints;

pub use joints::{collision_of, collision_part};

pub use issue::{Issue, IssueKind, Location};

use super::joints::RobotConfig;
use super::{rotation_vector, Sample, SegmentKind, Trajectory};
use crate::drawing::Settings;
use nalgebra::Vector3;
use serde::Serialize;

pub use crate::eval::settings::{FR3_MAX_ANGULAR_ACCEL, FR3_MAX_ANGULAR_SPEED};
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
    /// Largest sideways tilt of the blade on a cut's path (rad).
    pub max_side_tilt: f64,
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
    /// The thresholds of a program: board, clearance and limits from its settings, steps
    /// and tolerances the defaults above.
    pub fn from_settings(settings: &Settings) -> Self {
        Thresholds {
            surface_z: settings.workpiece.surface_z,
            clearance: settings.travel.clearance,
            max_depth: settings.limits.max_depth,
            max_side_tilt: settings.limits.max_side_tilt,
            max_speed: settings.limits.max_speed,
            max_accel: settings.limits.max_accel,
            max_angular_speed: settings.limits.max_angular_speed,
            max_angular_accel: settings.limits.max_angular_accel,
            max_step: DEFAULT_MAX_STEP,
            max_step_angle: DEFAULT_MAX_STEP_ANGLE,
            rest_speed: DEFAULT_REST_SPEED,
            unit_tolerance: 1e-6,
            time_tolerance: 1e-6,
        }
    }
}

/// One offending sample (or sample pair), before merging.
#[derive(Debug, Clone, Copy)]
struct Finding {
    kind: IssueKind,
    sample: usize,
    t: f64,
    value: f64,
    limit: f64,
    /// The joint or obstacle ([`Issue::part`]).
    part: usize,
}

/// Collects findings into issues, merging runs of consecutive samples of one kind and place.
#[derive(Default)]
struct Collector {
    issues: Vec<Issue>,
    /// The latest issue of each kind and place.
    last: std::collections::HashMap<(IssueKind, Location), usize>,
}

impl Collector {
    fn add(&mut self, f: Finding, location: Location) {
        if let Some(&i) = self.last.get(&(f.kind, location)) {
            let last = &mut self.issues[i];
            if last.first_sample + last.count == f.sample {
                last.count += 1;
                let worse = if f.kind.lower_is_worse() {
                    f.value < last.value
                } else {
                    f.value > last.value
                };
                if worse {
                    last.value = f.value;
                    last.t = f.t;
                    last.part = f.part;
                }
                return;
            }
        }
        self.last.insert((f.kind, location), self.issues.len());
        self.issues.push(Issue {
            kind: f.kind,
            location,
            first_sample: f.sample,
            count: 1,
            t: f.t,
            value: f.value,
            limit: f.limit,
            part: f.part,
        });
    }
}

/// Runs `f` over chunks of `0..len` in parallel and concatenates the results in order.
fn par_ranges<T: Send>(len: usize, f: impl Fn(std::ops::Range<usize>) -> Vec<T> + Sync) -> Vec<T> {
    use rayon::prelude::*;
    const CHUNK: usize = 8192;
    let chunks: Vec<std::ops::Range<usize>> = (0..len.div_ceil(CHUNK))
        .map(|c| c * CHUNK..((c + 1) * CHUNK).min(len))
        .collect();
    let parts: Vec<Vec<T>> = chunks.into_par_iter().map(&f).collect();
    parts.into_iter().flatten().collect()
}

/// The location of a sample, given the last cut seen before it (updated).
fn location(s: &Sample, last_cut: &mut Option<usize>) -> Location {
    let loc = match (s.kind, s.cut) {
        (k, Some(c)) if k.is_cut_path() => Location::Cut { cut: c },
        (k, None) if k.is_cut_path() => Location::Travel {
            from: *last_cut,
            to: None,
        },
        (SegmentKind::Travel, to) => Location::Travel {
            from: *last_cut,
            to,
        },
        (_, Some(to)) => Location::HomeApproach { to: Some(to) },
        _ => Location::HomeReturn { from: *last_cut },
    };
    if s.kind.is_cut_path() && s.cut.is_some() {
        *last_cut = s.cut;
    }
    loc
}

fn finite(s: &Sample) -> bool {
    s.t.is_finite()
        && s.pose.position.iter().all(|v| v.is_finite())
        && s.pose
            .orientation
            .quaternion()
            .coords
            .iter()
            .all(|v| v.is_finite())
}

fn unit(s: &Sample, th: &Thresholds) -> bool {
    (s.pose.orientation.quaternion().norm() - 1.0).abs() <= th.unit_tolerance
}

/// The angle of the tool's x-axis (across the blade) out of the horizontal board plane
/// (rad): how far the blade leans to one side.
fn side_tilt(s: &Sample) -> f64 {
    let x = s.pose.orientation * Vector3::x();
    x.z.abs().min(1.0).asin()
}

/// Linear velocity, angular velocity and the interval they were taken over.
type Rates = (Vector3<f64>, Vector3<f64>, f64);

/// Samples the checks take at a time: [`check`] feeds a whole trajectory in blocks of
/// this size and a streamed compile feeds the blocks it samples, so both find the same
/// issues.
pub const BLOCK: usize = 65_536;

/// Checks a trajectory and returns its issues, ordered by first sample and kind.
pub fn check(traj: &Trajectory, th: &Thresholds) -> Vec<Issue> {
    let mut checker = Checker::new(th, traj.period);
    for block in traj.samples.chunks(BLOCK) {
        checker.feed(block);
    }
    checker.finish()
}

/// [`check`], and the written joints held to `robot`'s limits and cell.
pub fn check_with_joints(traj: &Trajectory, th: &Thresholds, robot: &RobotConfig) -> Vec<Issue> {
    let mut checker = Checker::new(th, traj.period).with_joints(robot);
    for block in traj.samples.chunks(BLOCK) {
        checker.feed(block);
    }
    checker.finish()
}

/// The last sample fed, carried to the next block.
#[derive(Debug, Clone, Copy)]
struct Carry {
    sample: Sample,
    location: Location,
    sound: bool,
    /// Rates of the pair ending at this sample.
    vel: Option<Rates>,
}

/// The checks over a stream of samples fed in order, block by block ([`Checker::feed`]);
/// [`Checker::finish`] returns the issues. Memory stays bounded by the block size.
pub struct Checker<'a> {
    th: &'a Thresholds,
    period: f64,
    period_ok: bool,
    /// Global index of the next sample.
    next: usize,
    last_cut: Option<usize>,
    carry: Option<Carry>,
    /// The first sample's time and location, and the rates of the first pair.
    first: Option<(f64, Location)>,
    first_vel: Option<Rates>,
    collector: Collector,
    joints: Option<joints::JointChecks<'a>>,
}

impl<'a> Checker<'a> {
    /// A checker for samples at `period` held to `th`.
    pub fn new(th: &'a Thresholds, period: f64) -> Self {
        Checker {
            th,
            period,
            period_ok: period.is_finite() && period > 0.0,
            next: 0,
            last_cut: None,
            carry: None,
            first: None,
            first_vel: None,
            collector: Collector::default(),
            joints: None,
        }
    }

    /// The same checker, also holding the samples' joints to `robot`'s limits and cell.
    pub fn with_joints(mut self, robot: &'a RobotConfig) -> Self {
        self.joints = Some(joints::JointChecks::new(robot));
        self
    }

    /// Checks the next block of samples (the samples following those fed before).
    pub fn feed(&mut self, block: &[Sample]) {
        let len = block.len();
        if len == 0 {
            return;
        }
        let th = self.th;
        let (period, period_ok) = (self.period, self.period_ok);
        let base = self.next;
        let loc: Vec<Location> = block
            .iter()
            .map(|s| location(s, &mut self.last_cut))
            .collect();
        if self.first.is_none() {
            self.first = Some((block[0].t, loc[0]));
        }
        let finding = |kind, sample, t, value, limit| Finding {
            kind,
            sample,
            t,
            value,
            limit,
            part: 0,
        };
        // Per-sample checks; a sample is sound when it is finite with a unit quaternion.
        let sound: Vec<bool> = par_ranges(len, |r| {
            r.map(|i| finite(&block[i]) && unit(&block[i], th))
                .collect()
        });
        let per_sample = par_ranges(len, |r| {
            let mut out = Vec::new();
            for i in r {
                let n = base + i;
                let s = &block[i];
                let t = s.t;
                if period_ok {
                    let off = (s.t - n as f64 * period).abs();
                    if off.is_nan() || off > th.time_tolerance {
                        out.push(finding(IssueKind::Timing, n, t, s.t, period));
                    }
                } else if n == 0 {
                    out.push(finding(IssueKind::Timing, n, t, period, period));
                }
                if !finite(s) {
                    out.push(finding(IssueKind::NonFinite, n, t, f64::NAN, 0.0));
                    continue;
                }
                let norm = s.pose.orientation.quaternion().norm();
                if !unit(s, th) {
                    out.push(finding(IssueKind::NonUnitQuaternion, n, t, norm, 1.0));
                }
                let height = s.pose.position.z - th.surface_z;
                if s.kind.is_cut_path() {
                    if -height > th.max_depth + 1e-9 {
                        out.push(finding(IssueKind::TooDeep, n, t, -height, th.max_depth));
                    }
                    let lean = side_tilt(s);
                    if lean > th.max_side_tilt {
                        let limit = th.max_side_tilt;
                        out.push(finding(IssueKind::SideTilt, n, t, lean, limit));
                    }
                } else if height < th.clearance - 1e-9 {
                    out.push(finding(
                        IssueKind::TravelThroughBoard,
                        n,
                        t,
                        height,
                        th.clearance,
                    ));
                }
            }
            out
        });
        let carry = self.carry;
        // The sample before block index `i` and whether it is sound.
        let before = |i: usize| -> Option<(&Sample, bool)> {
            if i > 0 {
                Some((&block[i - 1], sound[i - 1]))
            } else {
                carry.as_ref().map(|c| (&c.sample, c.sound))
            }
        };
        // Differences between consecutive sound samples: (findings, velocities) per pair.
        let pairs: Vec<(Option<Rates>, Vec<Finding>)> = par_ranges(len, |r| {
            r.map(|i| {
                let mut out = Vec::new();
                let n = base + i;
                let Some((a, a_sound)) = before(i) else {
                    return (None, out);
                };
                if !(a_sound && sound[i]) {
                    return (None, out);
                }
                let b = &block[i];
                let t = b.t;
                let dot = a.pose.orientation.coords.dot(&b.pose.orientation.coords);
                if dot < 0.0 {
                    out.push(finding(IssueKind::QuaternionSignFlip, n, t, dot, 0.0));
                }
                let step = (b.pose.position - a.pose.position).norm();
                if step > th.max_step {
                    out.push(finding(IssueKind::PositionJump, n, t, step, th.max_step));
                }
                let rotation =
                    rotation_vector(&(b.pose.orientation * a.pose.orientation.inverse()));
                let turn = rotation.norm();
                if turn > th.max_step_angle {
                    out.push(finding(
                        IssueKind::OrientationJump,
                        n,
                        t,
                        turn,
                        th.max_step_angle,
                    ));
                }
                let dt = b.t - a.t;
                if dt.is_nan() || dt <= 0.0 {
                    if period_ok {
                        out.push(finding(IssueKind::Timing, n, t, b.t, period));
                    }
                    return (None, out);
                }
                let v = (b.pose.position - a.pose.position) / dt;
                // World-frame angular velocity (rad/s).
                let w = rotation / dt;
                if v.norm() > th.max_speed {
                    out.push(finding(IssueKind::Speed, n, t, v.norm(), th.max_speed));
                }
                if w.norm() > th.max_angular_speed {
                    out.push(finding(
                        IssueKind::AngularSpeed,
                        n,
                        t,
                        w.norm(),
                        th.max_angular_speed,
                    ));
                }
                (Some((v, w, dt)), out)
            })
            .collect()
        });
        // Accelerations at sample `n` need the rates of the pairs ending at `n` and
        // `n + 1`: for the carried sample (`j = 0`) and every block sample but the last.
        let vel = |j: usize| -> Option<Rates> {
            if j == 0 {
                carry.and_then(|c| c.vel)
            } else {
                pairs[j - 1].0
            }
        };
        let accels = par_ranges(len, |r| {
            let mut out = Vec::new();
            for j in r {
                // `j` indexes [carry, block[0], …]: sample `base + j - 1`.
                let (Some((v0, w0, d0)), Some((v1, w1, d1))) = (vel(j), pairs[j].0) else {
                    continue;
                };
                let h = 0.5 * (d0 + d1);
                let (acc, alpha) = ((v1 - v0).norm() / h, (w1 - w0).norm() / h);
                let (n, t) = if j == 0 {
                    let c = carry.expect("rates at the carried sample");
                    (base - 1, c.sample.t)
                } else {
                    (base + j - 1, block[j - 1].t)
                };
                if acc > th.max_accel {
                    out.push(finding(IssueKind::Acceleration, n, t, acc, th.max_accel));
                }
                if alpha > th.max_angular_accel {
                    out.push(finding(
                        IssueKind::AngularAcceleration,
                        n,
                        t,
                        alpha,
                        th.max_angular_accel,
                    ));
                }
            }
            out
        });
        let loc_of = |n: usize| -> Location {
            if n >= base {
                loc[n - base]
            } else {
                carry.expect("the carried sample").location
            }
        };
        let pair_findings = pairs.iter().flat_map(|p| p.1.iter().copied());
        let joint_findings = match &mut self.joints {
            Some(j) => j.feed(block, base),
            None => Vec::new(),
        };
        for f in per_sample
            .into_iter()
            .chain(pair_findings)
            .chain(accels)
            .chain(joint_findings)
        {
            self.collector.add(f, loc_of(f.sample));
        }
        if base <= 1 && base + len > 1 {
            self.first_vel = pairs[1 - base].0;
        }
        self.carry = Some(Carry {
            sample: block[len - 1],
            location: loc[len - 1],
            sound: sound[len - 1],
            vel: pairs[len - 1].0,
        });
        self.next = base + len;
    }

    /// The issues of everything fed, ordered by first sample and kind (rest at both ends
    /// is checked here).
    pub fn finish(self) -> Vec<Issue> {
        let mut c = self.collector;
        let th = self.th;
        let len = self.next;
        if let (true, Some((t0, loc0)), Some(last)) = (len >= 2, self.first, self.carry) {
            let ends = [
                (self.first_vel, 0, t0, loc0),
                (last.vel, len - 1, last.sample.t, last.location),
            ];
            for (vel, k, t, location) in ends {
                if let Some((v, _, _)) = vel {
                    if v.norm() > th.rest_speed {
                        c.add(
                            Finding {
                                kind: IssueKind::NotAtRest,
                                sample: k,
                                t,
                                value: v.norm(),
                                limit: th.rest_speed,
                                part: 0,
                            },
                            location,
                        );
                    }
                }
            }
        }
        let mut issues = c.issues;
        issues.sort_by_key(|i| (i.first_sample, i.kind));
        issues
    }
}
