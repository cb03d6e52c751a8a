//! Travel: joining the cuts into one timed program, and sampling it.
//!
//! Between consecutive cuts the tool lifts to the travel height, moves level to above the
//! next cut, and descends onto the next cut's first pose. The travel height is the safe
//! height above the surface, or higher when a cut ends or starts above it (so a lift never
//! moves down). Each of the three moves is a quintic span ([`super::quintic`]): the lift
//! leaves the cut with the cut's own velocity and acceleration and comes to rest at the
//! travel height above the point half a ramp distance (`0.75 |v|² / a`) along the cut's
//! exit velocity, so it slows down the way the cut was going instead of doubling back;
//! the level move runs rest to rest on a minimum-jerk profile while the orientation turns
//! by SLERP (shortest arc) from the last cut's final orientation to the next cut's first;
//! the descent starts at rest above the point half a ramp distance before the next cut's
//! start (against its entry velocity) and meets the cut with its velocity and acceleration.
//! During the lift and the descent the orientation is held, plus a blend `q ⊗ exp(r(t))`
//! with `r` a quintic in rotation vectors that carries the cut's end angular velocity
//! smoothly to zero. Nothing jumps at a join: position, velocity and acceleration (and
//! angular velocity) are continuous.
//!
//! Durations: each span gets the least duration (10% grid) that keeps within the travel
//! speed and acceleration (and the travel angular speed and acceleration), and the level
//! move of each chain is stretched so the next cut starts on the output sample grid.
//!
//! The program starts at rest at the home pose, moves to above the first cut and descends;
//! after the last cut it lifts and returns to the home pose, where it ends at rest. The
//! home position is the header's `home`; without one, the point the descent onto the
//! first cut starts from (at the safe height above and slightly before the cut's start). The home orientation is the first cut's first
//! orientation, so the program ends in the pose it started in.

use super::interp::CutInterp;
use super::quintic::{fit, is_still, rest_to_rest_duration, Bounds, End, Quintic};
use super::sample::{sample, Body, Piece, Plan, Turn};
use super::{CutPath, MotionError, Pose, SegmentKind, Trajectory};
use crate::drawing::Settings;
use nalgebra::{UnitQuaternion, Vector3};

/// Default output sample period (s): 100 Hz, a reference the controller interpolates.
pub const DEFAULT_PERIOD: f64 = 0.01;
/// Most samples a trajectory may have (about 2.3 days at 100 Hz, 1.8 GB in memory): a guard against a
/// program or a `--rate` that would exhaust memory.
pub const MAX_SAMPLES: usize = 20_000_000;
/// Most samples a streamed compile may write (sampled, checked and written block by
/// block, so memory does not grow with it): about 116 days at 100 Hz, 100 GB of `.traj`.
pub const MAX_STREAMED_SAMPLES: usize = 1_000_000_000;
/// Default travel acceleration (m/s²).
pub const DEFAULT_TRAVEL_ACCEL: f64 = 0.5;
/// Default angular speed of travel moves (rad/s).
pub const DEFAULT_TRAVEL_ANGULAR_SPEED: f64 = 1.0;
/// Default angular acceleration of travel moves (rad/s²).
pub const DEFAULT_TRAVEL_ANGULAR_ACCEL: f64 = 4.0;

/// What travel and sampling need from the program settings.
#[derive(Debug, Clone, PartialEq)]
pub struct MotionConfig {
    /// Output sample period (s).
    pub period: f64,
    /// Height of the board surface in the robot base frame (m).
    pub surface_z: f64,
    /// Travel height above the surface (m).
    pub safe_z: f64,
    /// Least height above the surface for travel (m).
    pub clearance: f64,
    /// Travel speed (m/s): the peak speed of a level move.
    pub travel_speed: f64,
    /// Travel acceleration bound (m/s²).
    pub travel_accel: f64,
    /// Travel angular speed bound (rad/s).
    pub travel_angular_speed: f64,
    /// Travel angular acceleration bound (rad/s²).
    pub travel_angular_accel: f64,
    /// Home position (m, robot base frame); `None` for above the first cut.
    pub home: Option<Vector3<f64>>,
}

impl MotionConfig {
    /// The configuration for a program's settings at an output period (s). The travel
    /// acceleration and angular bounds are the defaults, lowered to the program's limits
    /// where those are less.
    pub fn from_settings(settings: &Settings, period: f64) -> Self {
        MotionConfig {
            period,
            surface_z: settings.workpiece.surface_z,
            safe_z: settings.travel.safe_z,
            clearance: settings.travel.clearance,
            travel_speed: settings.travel.speed,
            travel_accel: DEFAULT_TRAVEL_ACCEL.min(settings.limits.max_accel),
            travel_angular_speed: DEFAULT_TRAVEL_ANGULAR_SPEED
                .min(settings.limits.max_angular_speed),
            travel_angular_accel: DEFAULT_TRAVEL_ANGULAR_ACCEL
                .min(settings.limits.max_angular_accel),
            home: settings.home.map(Vector3::from),
        }
    }

    /// Checks every value is finite and in range.
    pub fn validate(&self) -> Result<(), MotionError> {
        let positive = [
            ("period", self.period),
            ("travel speed", self.travel_speed),
            ("travel acceleration", self.travel_accel),
            ("travel angular speed", self.travel_angular_speed),
            ("travel angular acceleration", self.travel_angular_accel),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(MotionError::BadSetting {
                    name,
                    reason: format!("must be a positive number, found {v}"),
                });
            }
        }
        for (name, v) in [
            ("surface_z", self.surface_z),
            ("safe_z", self.safe_z),
            ("clearance", self.clearance),
        ] {
            if !v.is_finite() {
                return Err(MotionError::BadSetting {
                    name,
                    reason: format!("must be finite, found {v}"),
                });
            }
        }
        if self.home.is_some_and(|h| !h.iter().all(|v| v.is_finite())) {
            return Err(MotionError::BadSetting {
                name: "home",
                reason: "must be finite".into(),
            });
        }
        Ok(())
    }

    fn pos_bounds(&self) -> Bounds {
        Bounds {
            speed: self.travel_speed,
            accel: self.travel_accel,
        }
    }

    fn rot_bounds(&self) -> Bounds {
        Bounds {
            speed: self.travel_angular_speed,
            accel: self.travel_angular_accel,
        }
    }
}

/// Where and how the tool is at one end of a chain of travel moves.
#[derive(Debug, Clone, Copy)]
struct State {
    pos: End,
    q: UnitQuaternion<f64>,
    /// Body-frame angular velocity (rad/s).
    w: Vector3<f64>,
}

/// Joins the whole program without sampling it: home approach, cuts joined by travel,
/// return home. Cuts are taken in the order given; a program of `max_samples` samples or
/// more at `config.period` is an error.
pub fn plan<'a>(
    cuts: &'a [CutPath],
    config: &MotionConfig,
    max_samples: usize,
) -> Result<Plan<'a>, MotionError> {
    config.validate()?;
    for c in cuts {
        c.validate()?;
    }
    let Some(first) = cuts.first() else {
        return Err(MotionError::NoCuts);
    };
    let interps: Vec<CutInterp> = cuts.iter().map(CutInterp::new).collect();
    let floor = config.surface_z + config.safe_z;
    let q_home = first.poses[0].orientation;
    let start0 = start_state(&interps[0]);
    let home_pos = config
        .home
        .unwrap_or_else(|| ramp_point(config, &start0.pos, -1.0, floor));
    let home = State {
        pos: End::rest(home_pos),
        q: q_home,
        w: Vector3::zeros(),
    };
    let mut pieces: Vec<Piece> = Vec::new();
    let mut t = 0.0;
    let up0 = ramp_point(config, &start0.pos, -1.0, floor);
    chain(
        config,
        &mut pieces,
        &mut t,
        &home,
        home_pos,
        up0,
        &start0,
        SegmentKind::Home,
        Some(first.index),
    );
    for (i, (c, interp)) in cuts.iter().zip(&interps).enumerate() {
        let duration = c.duration();
        pieces.push(Piece {
            start: t,
            duration,
            kind: SegmentKind::Cut,
            cut: Some(c.index),
            body: Body::Cut(interp.clone(), c),
        });
        t += duration;
        if let Some(next) = cuts.get(i + 1) {
            let from = end_state(interp);
            let to = start_state(&interps[i + 1]);
            let height = floor.max(from.pos.p.z).max(to.pos.p.z);
            let a = ramp_point(config, &from.pos, 1.0, height);
            let b = ramp_point(config, &to.pos, -1.0, height);
            chain(
                config,
                &mut pieces,
                &mut t,
                &from,
                a,
                b,
                &to,
                SegmentKind::Travel,
                Some(next.index),
            );
        }
    }
    let from = end_state(interps.last().expect("cuts is not empty"));
    let up = ramp_point(config, &from.pos, 1.0, floor);
    chain(
        config,
        &mut pieces,
        &mut t,
        &from,
        up,
        home_pos,
        &home,
        SegmentKind::Home,
        None,
    );
    let count = (t / config.period).round();
    if count.is_nan() || count >= max_samples as f64 {
        return Err(MotionError::TooManySamples {
            samples: count,
            duration: t,
            max: max_samples,
        });
    }
    Ok(Plan {
        pieces,
        end: t,
        period: config.period,
        home: Pose::new(home_pos, q_home),
    })
}

/// Builds the whole program: home approach, cuts joined by travel, return home, sampled
/// at the output period. At most [`MAX_SAMPLES`] samples (they are all held in memory).
pub fn build(cuts: &[CutPath], config: &MotionConfig) -> Result<Trajectory, MotionError> {
    Ok(sample(&plan(cuts, config, MAX_SAMPLES)?))
}

/// Where a lift from a cut's end (`sign = 1`) comes to rest, or a descent onto a cut's
/// start (`sign = -1`) starts from: half the ramp distance along the cut's velocity (a span
/// from rest over that distance reaches the velocity on the smoothstep profile
/// `v (3τ² − 2τ³)`, peaking at the travel acceleration), raised to at least `height`.
fn ramp_point(config: &MotionConfig, end: &End, sign: f64, height: f64) -> Vector3<f64> {
    let ramp = 1.5 * end.v.norm() / config.travel_accel;
    let p = end.p + end.v * (sign * ramp / 2.0);
    Vector3::new(p.x, p.y, height.max(p.z))
}

fn start_state(c: &CutInterp) -> State {
    let (q, w) = c.start_rotation();
    State {
        pos: c.start(),
        q,
        w,
    }
}

fn end_state(c: &CutInterp) -> State {
    let (q, w) = c.end_rotation();
    State { pos: c.end(), q, w }
}

/// Appends lift (`from` to `a`), level move (`a` to `b`) and descent (`b` to `to`), the
/// level move (or the last span) stretched so that the chain ends on the sample grid.
#[allow(clippy::too_many_arguments)]
fn chain<'a>(
    config: &MotionConfig,
    pieces: &mut Vec<Piece<'a>>,
    t: &mut f64,
    from: &State,
    a: Vector3<f64>,
    b: Vector3<f64>,
    to: &State,
    kind: SegmentKind,
    cut: Option<usize>,
) {
    // Spans that must move (to match a cut's velocity) last at least one sample period.
    let min = config.period;
    let zero = End::rest(Vector3::zeros());
    let pos_b = config.pos_bounds();
    let rot_b = config.rot_bounds();
    let w_from = End { v: from.w, ..zero };
    let w_to = End { v: to.w, ..zero };
    let (lift_a, lift_b, lift_p) = fit(&from.pos, &End::rest(a), pos_b, min);
    let (_, _, lift_r) = fit(&w_from, &zero, rot_b, min);
    let angle = rotation_angle(&from.q, &to.q);
    let move_t =
        rest_to_rest_duration((b - a).norm(), pos_b).max(rest_to_rest_duration(angle, rot_b));
    let (down_a, down_b, down_p) = fit(&End::rest(b), &to.pos, pos_b, min);
    let (_, _, down_r) = fit(&zero, &w_to, rot_b, min);
    let (lift_t, down_t) = (lift_p.max(lift_r), down_p.max(down_r));
    let lift_still = is_still(&from.pos, &End::rest(a)) && from.w == Vector3::zeros();
    let move_still = (b - a).norm() < 1e-12 && angle < 1e-12;
    let down_still = is_still(&End::rest(b), &to.pos) && to.w == Vector3::zeros();
    let mut spans = Vec::with_capacity(3);
    if !lift_still {
        spans.push(0);
    }
    if !move_still {
        spans.push(1);
    }
    if !down_still {
        spans.push(2);
    }
    let mut durations = [lift_t, move_t, down_t];
    // Stretch the level move (rest to rest, so stretching only slows it), or else the
    // last span, so the chain ends on the grid.
    let total: f64 = spans.iter().map(|&i| durations[i]).sum();
    let stretch = if spans.contains(&1) {
        Some(1)
    } else {
        spans.last().copied()
    };
    if let Some(i) = stretch {
        let end = *t + total;
        let ticks = (end / config.period - 1e-9).ceil();
        durations[i] += (ticks * config.period - end).max(0.0);
    }
    let floor = config.surface_z + config.clearance;
    for i in spans {
        let d = durations[i];
        let (pos, turn) = match i {
            0 => (
                safe_quintic(&lift_a, &lift_b, d, floor),
                Turn::Blend(from.q, Quintic::new(&w_from, &zero, d)),
            ),
            1 => (
                Quintic::new(&End::rest(a), &End::rest(b), d),
                Turn::Slerp(from.q, to.q),
            ),
            _ => (
                safe_quintic(&down_a, &down_b, d, floor),
                Turn::Blend(to.q, Quintic::new(&zero, &w_to, d)),
            ),
        };
        pieces.push(Piece {
            start: *t,
            duration: d,
            kind,
            cut,
            body: Body::Move(Box::new((pos, turn))),
        });
        *t += d;
    }
}

/// The span from `a` to `b`; if a control point lies below `floor` (so the curve might),
/// the acceleration terms are dropped, which keeps position and velocity continuous.
fn safe_quintic(a: &End, b: &End, d: f64, floor: f64) -> Quintic {
    let hull_ok = |a: &End, b: &End| {
        let lowest = a.p.z.min(b.p.z);
        Quintic::control_points(a, b, d)
            .iter()
            .all(|p| p.z >= floor.min(lowest))
    };
    if hull_ok(a, b) {
        return Quintic::new(a, b, d);
    }
    let (a2, b2) = (
        End {
            a: Vector3::zeros(),
            ..*a
        },
        End {
            a: Vector3::zeros(),
            ..*b
        },
    );
    Quintic::new(&a2, &b2, d)
}

fn rotation_angle(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> f64 {
    super::rotation_vector(&(a.inverse() * b)).norm()
}
