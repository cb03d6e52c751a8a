//! The Cartesian program: the cuts joined by Cartesian travel, without joints.
//!
//! Between consecutive cuts the tool lifts to the travel height, moves level to above the
//! next cut, and descends onto the next cut's first pose; the lift and the descent are
//! the spans of [`super::travel`], the level move runs rest to rest on a minimum-jerk
//! profile while the orientation turns by SLERP (shortest arc). Durations: each span gets
//! the least duration (10% grid) that keeps within the travel bounds, and the level move
//! of each chain is stretched so the next cut starts on the output sample grid. The
//! program starts at rest at the home pose (the header's `home`, or above the first cut),
//! in the first cut's first orientation, and ends there.
//!
//! This is what `carvec` compiles by default. Its samples carry no joints: the joint-space
//! program ([`super::plan`]) is planned by `carvec joints` while it is made robust enough
//! to be the default (see `docs/robots.md`).

use super::interp::CutInterp;
use super::quintic::{fit, is_still, rest_to_rest_duration, End, Quintic};
use super::sample::{sample, Body, Piece, Plan, Turn};
use super::travel::{
    end_state, ramp_point, safe_quintic, start_state, validate_program, within_samples, State,
    MAX_SAMPLES,
};
use super::{CutPath, MotionConfig, MotionError, Pose, SegmentKind, Trajectory};
use nalgebra::{UnitQuaternion, Vector3};

/// Joins the whole program without sampling it: home approach, cuts joined by travel,
/// return home. Cuts are taken in the order given; a program of `max_samples` samples or
/// more at `config.period` is an error.
pub fn plan<'a>(
    cuts: &'a [CutPath],
    config: &MotionConfig,
    max_samples: usize,
) -> Result<Plan<'a>, MotionError> {
    validate_program(cuts, config)?;
    let first = &cuts[0];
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
        alpha: Vector3::zeros(),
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
            body: Body::Cut(interp.clone(), (c.cut_start, c.cut_end)),
            track: None,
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
    within_samples(t, config.period, max_samples)?;
    Ok(Plan {
        pieces,
        before: None,
        last: true,
        end: t,
        period: config.period,
        home: Pose::new(home_pos, q_home),
        home_joints: [f64::NAN; crate::robot::arm::MAX_DOF],
        robot: config.robot.clone(),
        tracks: Vec::new(),
        joints: false,
    })
}

/// Builds the whole program: home approach, cuts joined by travel, return home, sampled
/// at the output period. At most [`MAX_SAMPLES`] samples (they are all held in memory).
pub fn build(cuts: &[CutPath], config: &MotionConfig) -> Result<Trajectory, MotionError> {
    Ok(sample(&plan(cuts, config, MAX_SAMPLES)?))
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
    let w_from = End {
        v: from.w,
        a: from.alpha,
        ..zero
    };
    let w_to = End {
        v: to.w,
        a: to.alpha,
        ..zero
    };
    let (lift_a, lift_b, lift_p) = fit(&from.pos, &End::rest(a), pos_b, min);
    let (_, _, lift_r) = fit(&w_from, &zero, rot_b, min);
    let angle = rotation_angle(&from.q, &to.q);
    let move_t =
        rest_to_rest_duration((b - a).norm(), pos_b).max(rest_to_rest_duration(angle, rot_b));
    let (down_a, down_b, down_p) = fit(&End::rest(b), &to.pos, pos_b, min);
    let (_, _, down_r) = fit(&zero, &w_to, rot_b, min);
    let (lift_t, down_t) = (lift_p.max(lift_r), down_p.max(down_r));
    let lift_still = is_still(&from.pos, &End::rest(a))
        && from.w == Vector3::zeros()
        && from.alpha == Vector3::zeros();
    let move_still = (b - a).norm() < 1e-12 && angle < 1e-12;
    let down_still = is_still(&End::rest(b), &to.pos)
        && to.w == Vector3::zeros()
        && to.alpha == Vector3::zeros();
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
            track: None,
        });
        *t += d;
    }
}

fn rotation_angle(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> f64 {
    super::rotation_vector(&(a.inverse() * b)).norm()
}
