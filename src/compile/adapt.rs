//! Adapting one drawn cut: recognise its skill, condition it on the drawing, time it,
//! adjust it and place it in the robot base frame.
//!
//! 1. Sample the curve into observations at equal arc length in its local frame
//!    ([`crate::geom::sample`]): the library's `observation_samples` for recognition
//!    (so the log-likelihood compares with the training range), the cut's `samples` for
//!    conditioning.
//! 2. Recognise ([`SkillModel::recognize`]); the cut's `skill` override, if any, picks
//!    the component instead (the posterior is still reported).
//! 3. Condition the chosen component on the observations ([`SkillModel::adapt`]).
//! 4. Time it ([`super::timing::PhaseClock`]) and evaluate the adapted mean over the
//!    component's whole phase (approach, cut, retract) at the fixed phases
//!    [`crate::skills::path_phases`]: one product of the library's precomputed basis rows
//!    ([`SkillModel::path_basis`]) with the weights, no basis function evaluated per cut.
//! 5. Adjust: `plane_offset` moves the path along the surface normal (negative =
//!    deeper); `tool_tilt` rotates the tool frame about its own x-axis (positive =
//!    steeper: the tool's x-axis points to the left of the cutting direction, so a
//!    positive rotation swings the shaft toward the vertical).
//! 6. Place: the cut's local frame on the workpiece, the workpiece in the robot base
//!    frame as the program header says.
//!
//! Steps 4 to 6 are [`super::posterior::posed`] with the cut's [`Placement`], kept in
//! the adapted cut, so that weights drawn from its posterior become paths the same way
//! ([`AdaptedCut::path_with`]).

use super::posterior::{posed, Placement};
use super::timing::{rate_excess, PhaseClock};
use crate::drawing::{Cut, Limits, Settings};
use crate::geom::sample::{sample, Observations};
use crate::motion::{CutPath, Pose};
use crate::promp::condition::Precomputed;
use crate::skills::recognize::{Likelihood, Recognition};
use crate::skills::{path_phases, SkillModel};
use nalgebra::{DVector, Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use std::sync::Arc;

/// One cut after adaptation.
#[derive(Debug, Clone)]
pub struct AdaptedCut {
    /// Index of the cut in the drawing.
    pub index: usize,
    /// The posterior over all skills.
    pub recognition: Recognition,
    /// The component used.
    pub component: usize,
    /// True when the cut's `skill` override chose it.
    pub forced: bool,
    /// The observations conditioned on (the cut's `samples`).
    pub observations: Observations,
    /// Posterior mean of the weights.
    pub weights: DVector<f64>,
    /// Gain, posterior covariance and friends of the conditioning.
    pub conditioning: Arc<Precomputed>,
    /// Clock of the cut.
    pub clock: PhaseClock,
    /// Drawn length (m).
    pub length: f64,
    /// How far the drawn curve turns (rad, counter-clockwise positive).
    pub sweep: f64,
    /// Deepest point of the path below the surface (m, positive = below), after
    /// `plane_offset`.
    pub depth: f64,
    /// The plane offset the path is planned at (m, negative = deeper): the cut's
    /// `plane_offset`, or the one solved for its `depth` or `width`.
    pub plane_offset: f64,
    /// What solving the cut's `depth` or `width` gave; `None` without a target.
    pub solved: Option<crate::simulate::target::Solved>,
    /// Largest distance in the board plane between the adapted cutting segment and the
    /// drawing (m).
    pub deviation: f64,
    /// How many times longer the cutting segment was made than its length-scaled timing,
    /// when the cutting-time floor slowed the cut down to the arm's limits (see
    /// [`super::timing`]); `None` when it kept the timing.
    pub slowed: Option<f64>,
    /// The timed path in the robot base frame.
    pub path: CutPath,
    /// How the weights became the path's poses (frame, tilt, offsets).
    pub placement: Placement,
}

impl AdaptedCut {
    /// The path weights `w` give this cut: placed, adjusted and timed as its own path
    /// (`path_with(model, &self.weights)` is [`AdaptedCut::path`]), for weights drawn
    /// from its posterior ([`super::posterior`]).
    pub fn path_with(&self, model: &SkillModel, w: &DVector<f64>) -> CutPath {
        CutPath {
            poses: posed(model, w, &self.placement).0,
            ..self.path.clone()
        }
    }

    /// The drawn cut's shape, as the out-of-distribution test compares it.
    pub fn shape(&self) -> super::ood::Shape {
        super::ood::Shape {
            length: self.length,
            sweep: self.sweep,
        }
    }
}

/// Why a cut could not be adapted.
#[derive(Debug, Clone, PartialEq)]
pub enum AdaptError {
    /// The `skill` override names no skill of the library.
    UnknownSkill(String),
    /// The curve could not be sampled.
    Sampling(String),
    /// The math failed (a degenerate library).
    Numeric(String),
    /// No plane offset within the limits gives the groove the cut's `depth` or `width`
    /// asks for: what is reachable.
    Unreachable(String),
}

/// The rigid transform from the robot base frame to the workpiece (drawing) frame.
pub fn workpiece_frame(settings: &Settings) -> Isometry3<f64> {
    let w = &settings.workpiece;
    Isometry3::from_parts(
        Translation3::new(w.origin[0], w.origin[1], w.surface_z),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), w.heading),
    )
}

/// The cut's local frame in the robot base frame: its frame on the workpiece placed as
/// the program header places the workpiece.
pub fn cut_frame(settings: &Settings, obs: &Observations) -> Isometry3<f64> {
    workpiece_frame(settings) * local_frame(obs)
}

/// The cut's local frame on the workpiece (z up, origin on the surface).
pub fn local_frame(obs: &Observations) -> Isometry3<f64> {
    let f = &obs.frame;
    let m = Matrix3::new(
        f.x_axis.x, f.y_axis.x, 0.0, //
        f.x_axis.y, f.y_axis.y, 0.0, //
        0.0, 0.0, 1.0,
    );
    Isometry3::from_parts(
        Translation3::new(f.origin.x, f.origin.y, 0.0),
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m)),
    )
}

/// Adapts cut `index` of a drawing.
pub fn adapt_cut(
    cut: &Cut,
    index: usize,
    settings: &Settings,
    model: &SkillModel,
) -> Result<AdaptedCut, AdaptError> {
    let lib = &model.library;
    let window = lib.preparation.frame_window_length;
    let m_rec = lib.preparation.observation_samples;
    let m = cut.overrides.samples;
    let obs = sample(&cut.curve, m, window).map_err(|e| AdaptError::Sampling(e.to_string()))?;
    let rec_obs = if m == m_rec {
        None
    } else {
        Some(sample(&cut.curve, m_rec, window).map_err(|e| AdaptError::Sampling(e.to_string()))?)
    };
    let recognition = model
        .recognize(&rec_obs.as_ref().unwrap_or(&obs).local, Likelihood::Exact)
        .map_err(|e| AdaptError::Numeric(e.to_string()))?;
    let (component, forced) = match &cut.overrides.skill {
        Some(name) => (
            model
                .find(name)
                .ok_or_else(|| AdaptError::UnknownSkill(name.clone()))?,
            true,
        ),
        None => (recognition.best, false),
    };
    let (weights, conditioning) = model
        .adapt(component, &obs.local)
        .map_err(|e| AdaptError::Numeric(e.to_string()))?;

    let c = &lib.components[component];
    let length = cut.curve.length();
    let total = c.duration.mean;
    let mut cutting = match cut.overrides.speed {
        Some(v) => length / v,
        None => (c.cut_end - c.cut_start) * total * length / c.cut_length.mean,
    };
    let clock_for = |cutting: f64| {
        PhaseClock::new(
            c.cut_start * total,
            cutting,
            (1.0 - c.cut_end) * total,
            c.cut_start,
            c.cut_end,
        )
    };
    let mut clock = clock_for(cutting);
    let mut times: Vec<f64> = path_phases().map(|z| clock.time(z)).collect();
    // A cut asking for a depth or a width is planned at 0 and moved to the solved plane.
    let mut placement = Placement {
        place: cut_frame(settings, &obs),
        tilt: crate::library::conventions::tilt_rotation(&model.library, cut.overrides.tool_tilt),
        local_offset: match cut.overrides.target {
            None => cut.overrides.plane_offset,
            Some(_) => 0.0,
        },
        world_offset: 0.0,
    };
    let (mut poses, mut below) = posed(model, &weights, &placement);
    let (plane_offset, solved) = match &cut.overrides.target {
        None => (placement.local_offset, None),
        Some(target) => {
            let planned = CutPath {
                index,
                times: times.clone(),
                poses: poses.clone(),
                cut_start: clock.cut_start(),
                cut_end: clock.cut_end(),
            };
            let setup = crate::simulate::Setup::new(settings, crate::simulate::DEFAULT_RESOLUTION)
                .map_err(AdaptError::Numeric)?;
            let s = crate::simulate::target::solve(
                &planned,
                deepest(&below),
                target,
                settings.limits.max_depth,
                &setup,
            )
            .map_err(AdaptError::Unreachable)?;
            // The cut's frame is level: its normal is the base frame's z (as `posed`
            // moves a path by `world_offset`).
            placement.world_offset = s.plane_offset;
            for p in &mut poses {
                p.position.z += s.plane_offset;
            }
            for b in &mut below {
                *b -= s.plane_offset;
            }
            (s.plane_offset, Some(s))
        }
    };
    // The poses sit at fixed phases; only their times depend on the clock, so the
    // cutting time's floor (see `super::timing`) just re-times them.
    let limits = &settings.limits;
    // A written speed is kept as written.
    let in_cut = match cut.overrides.speed {
        None => rate_excess(&times, &poses, limits, (clock.cut_start(), clock.cut_end())),
        Some(_) => 0.0,
    };
    let longer = (in_cut > 1.0)
        .then(|| stretched_cutting_time(cutting, in_cut, &times, &clock_for, &poses, limits))
        .flatten();
    let slowed = longer.map(|l| l / cutting);
    if let Some(longer) = longer {
        cutting = longer;
        clock = clock_for(cutting);
        for (t, z) in times.iter_mut().zip(path_phases()) {
            *t = clock.time(z);
        }
    }
    let depth = deepest(&below);
    let deviation = deviation(&conditioning, &weights, &obs);
    Ok(AdaptedCut {
        index,
        recognition,
        component,
        forced,
        path: CutPath {
            index,
            times,
            poses,
            cut_start: clock.cut_start(),
            cut_end: clock.cut_end(),
        },
        observations: obs,
        weights,
        conditioning,
        clock,
        length,
        sweep: cut.curve.sweep(),
        depth,
        plane_offset,
        solved,
        deviation,
        slowed,
        placement,
    })
}

/// A longer cutting time for a cut whose poses, timed with `cutting` by `clock_for`
/// (pose times `times`), go `in_cut > 1` times beyond [`super::timing::RATE_MARGIN`] of
/// the limits in the cutting segment: stretched by the excess (up to three times), and
/// kept only if it lowers the excess over the whole path (with limits far below what the
/// skill needs, stretching the cut would only move the peak into the approach or
/// retract). `None` keeps `cutting`.
fn stretched_cutting_time(
    cutting: f64,
    in_cut: f64,
    times: &[f64],
    clock_for: &dyn Fn(f64) -> PhaseClock,
    poses: &[Pose],
    limits: &Limits,
) -> Option<f64> {
    let whole = |times: &[f64]| rate_excess(times, poses, limits, (0.0, f64::INFINITY));
    let mut best = (whole(times), None);
    let mut trial = cutting * in_cut * 1.02;
    for _ in 0..3 {
        let clock = clock_for(trial);
        let t: Vec<f64> = path_phases().map(|z| clock.time(z)).collect();
        let w = whole(&t);
        if w < best.0 {
            best = (w, Some(trial));
        }
        let in_cut = rate_excess(&t, poses, limits, (clock.cut_start(), clock.cut_end()));
        if in_cut <= 1.0 {
            break;
        }
        trial *= in_cut * 1.02;
    }
    best.1
}

/// The largest of values sampled at equal phase steps, refined by the vertex of the
/// parabola through the largest sample and its neighbours (the samples alone can miss
/// the peak between them by a few hundredths of a millimetre).
fn deepest(v: &[f64]) -> f64 {
    let Some((i, &peak)) = v.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)) else {
        return f64::NEG_INFINITY;
    };
    if i == 0 || i + 1 == v.len() {
        return peak;
    }
    let (a, b, c) = (v[i - 1], peak, v[i + 1]);
    let curvature = a - 2.0 * b + c;
    if curvature >= 0.0 {
        return peak;
    }
    b - (c - a) * (c - a) / (8.0 * curvature)
}

/// Largest distance in the local board plane between the adapted path at the
/// observation phases and the observed (drawn) points, from the conditioning's own basis
/// rows at those phases.
fn deviation(pre: &Precomputed, w: &DVector<f64>, obs: &Observations) -> f64 {
    let at = pre.observed(w);
    at.chunks_exact(2)
        .zip(&obs.local)
        .map(|(y, p)| ((y[0] - p.x).powi(2) + (y[1] - p.y).powi(2)).sqrt())
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::evaluate_source;
    use crate::library::builtin::builtin_model;
    use crate::motion::interp::CutInterp;
    use crate::promp::state_to_pose;

    /// The phase at time `t` of a clock (bisection: the clock is strictly increasing).
    fn phase_at(clock: &PhaseClock, t: f64) -> f64 {
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if clock.time(mid) < t {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// A cut's own weights, made a path as drawn weights are, give its path bit for bit:
    /// with a `plane_offset`, a solved `width=` or `depth=`, and a `tool_tilt`.
    #[test]
    fn the_mean_weights_give_the_cut_its_own_path() {
        let model = builtin_model();
        let ev = evaluate_source(
            "rope.carve",
            include_str!("../../examples/rope.carve"),
            None,
        );
        let d = ev.drawing.expect("the example evaluates");
        let mut targets = 0;
        for (k, cut) in d.cuts.iter().enumerate() {
            let a = adapt_cut(cut, k, &d.settings, model).expect("adapts");
            targets += usize::from(a.solved.is_some());
            let p = a.path_with(model, &a.weights);
            assert_eq!(p.poses, a.path.poses, "cut {k}");
            assert_eq!(
                (p.times, p.cut_start),
                (a.path.times.clone(), a.path.cut_start)
            );
            let other = a.path_with(model, &(&a.weights * 1.001));
            assert_ne!(other.poses, a.path.poses, "cut {k}");
        }
        assert!(targets > 0 && targets < d.cuts.len(), "{targets}");
    }

    /// Motion interpolates a cut's 101 poses; at the 100 Hz output times that stays close
    /// to the exact adapted mean, and the angular acceleration it adds is small (SLERP
    /// between poses made the angular velocity jump at every pose).
    #[test]
    fn interpolated_paths_follow_the_exact_mean() {
        let model = builtin_model();
        let mut worst = (0.0f64, 0.0f64, 0.0f64);
        for (name, src) in [
            ("rope", include_str!("../../examples/rope.carve")),
            ("flower", include_str!("../../examples/flower.carve")),
        ] {
            let ev = evaluate_source(&format!("{name}.carve"), src, None);
            let d = ev.drawing.expect("the example evaluates");
            for (k, cut) in d.cuts.iter().enumerate() {
                let a = adapt_cut(cut, k, &d.settings, model).expect("adapts");
                let place = cut_frame(&d.settings, &a.observations);
                let tilt = crate::library::conventions::tilt_rotation(
                    &model.library,
                    cut.overrides.tool_tilt,
                );
                let exact = |t: f64| {
                    let y = model.trajectory.state(&a.weights, phase_at(&a.clock, t));
                    let mut local = state_to_pose(y.as_slice());
                    local.translation.z += a.plane_offset;
                    local.rotation *= tilt;
                    place * local
                };
                let interp = CutInterp::new(&a.path);
                let dt = 0.01;
                let n = (a.clock.duration() / dt) as usize;
                let rate = |q0: &UnitQuaternion<f64>, q1: &UnitQuaternion<f64>| {
                    (q0.inverse() * q1).scaled_axis() / dt
                };
                let (mut prev, mut prev_exact) = (None, None);
                let mut peak = (0.0f64, 0.0f64);
                for i in 0..n {
                    let t = i as f64 * dt;
                    let (p, q) = (interp.pose(t), exact(t));
                    worst.0 = worst.0.max((p.position - q.translation.vector).norm());
                    worst.1 = worst.1.max(p.orientation.angle_to(&q.rotation));
                    let w = rate(&p.orientation, &interp.pose(t + dt).orientation);
                    let we = rate(&q.rotation, &exact(t + dt).rotation);
                    if let (Some(pw), Some(pe)) = (prev, prev_exact) {
                        let (acc, acc_exact): (Vector3<f64>, Vector3<f64>) = (w - pw, we - pe);
                        peak.0 = peak.0.max(acc.norm() / dt);
                        peak.1 = peak.1.max(acc_exact.norm() / dt);
                    }
                    prev = Some(w);
                    prev_exact = Some(we);
                }
                worst.2 = worst.2.max(peak.0 - peak.1);
            }
        }
        eprintln!(
            "interpolated vs exact mean: {:.4} mm, {:.4}°, peak angular acceleration {:+.2} rad/s²",
            worst.0 * 1e3,
            worst.1.to_degrees(),
            worst.2
        );
        assert!(worst.0 < 0.02e-3, "position off by {} m", worst.0);
        assert!(
            worst.1 < 0.02f64.to_radians(),
            "orientation off by {} rad",
            worst.1
        );
        assert!(worst.2 < 0.5, "interpolation adds {} rad/s²", worst.2);
    }
}
