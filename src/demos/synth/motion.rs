//! The motion of one demonstration in the cut's own frame: still start, approach from
//! above and behind, entry, the cut, lift-out, retract, still end.
//!
//! Each segment between rests follows a minimum-jerk time law; along the cut the speed
//! ramps up at entry, fluctuates slowly and ramps down at exit, tabulated at 1 kHz (the
//! rate a Franka logs at) and integrated to the travelled arc length. The pose is
//! described by the tool centre point position (m, z up from the surface), the heading
//! of the shaft in the board plane, the shaft's angle to the surface and the roll of the
//! blade about the heading; [`super::place`] turns that into a tool frame.

use super::model::CarverParams;
use super::path::CutPath;
use std::f64::consts::TAU;

/// The integration rate of the cutting speed profile (Hz).
pub const SIM_RATE: f64 = 1000.0;

/// A tool pose in the cut's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalPose {
    /// Tool centre point (m); z = 0 is the wood surface, negative is in the wood.
    pub p: [f64; 3],
    /// Direction of the shaft in the board plane (rad from the cut's +x).
    pub heading: f64,
    /// Angle between the shaft and the surface (rad, positive: handle up).
    pub angle: f64,
    /// Roll of the blade about the heading (rad, positive tips the blade's y to the left).
    pub roll: f64,
}

/// Minimum-jerk time law on [0, 1].
pub fn min_jerk(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    x * x * x * (10.0 - 15.0 * x + 6.0 * x * x)
}

fn cubic_bezier(p: [[f64; 3]; 4], t: f64) -> [f64; 3] {
    let u = 1.0 - t;
    let w = [u * u * u, 3.0 * u * u * t, 3.0 * u * t * t, t * t * t];
    let mut out = [0.0; 3];
    for (k, o) in out.iter_mut().enumerate() {
        *o = (0..4).map(|i| w[i] * p[i][k]).sum();
    }
    out
}

fn lerp3(a: [f64; 3], b: [f64; 3], t: f64) -> [f64; 3] {
    [
        a[0] + (b[0] - a[0]) * t,
        a[1] + (b[1] - a[1]) * t,
        a[2] + (b[2] - a[2]) * t,
    ]
}

/// One demonstration's motion, ready to be evaluated at any time.
#[derive(Debug, Clone)]
pub struct Motion {
    path: CutPath,
    prm: CarverParams,
    /// Segment boundaries: approach start, cut start, lift start, retract start,
    /// still end start, end (s).
    bounds: [f64; 6],
    /// Travelled fraction of the cut length at each 1 kHz step of the cut.
    progress: Vec<f64>,
}

impl Motion {
    /// Lays the carver's parameters onto a cut.
    pub fn new(path: CutPath, prm: CarverParams) -> Motion {
        let mut b = [0.0; 6];
        b[0] = prm.still_start;
        b[1] = b[0] + prm.approach_time;
        b[2] = b[1] + prm.cut_time;
        b[3] = b[2] + prm.lift_time;
        b[4] = b[3] + prm.retract_time;
        b[5] = b[4] + prm.still_end;
        let n = ((prm.cut_time * SIM_RATE).ceil() as usize).max(2);
        let mut progress = Vec::with_capacity(n + 1);
        let mut acc = 0.0;
        progress.push(0.0);
        for k in 0..n {
            let tau = (k as f64 + 0.5) / n as f64;
            let wobble = 1.0
                + prm.speed_wobble * (TAU * prm.wobble_cycles[0] * tau + prm.wobble_phase[0]).sin();
            acc += ramp(tau / prm.ramp_in) * ramp((1.0 - tau) / prm.ramp_out) * wobble;
            progress.push(acc);
        }
        let total = acc.max(1e-12);
        for v in progress.iter_mut() {
            *v /= total;
        }
        Motion {
            path,
            prm,
            bounds: b,
            progress,
        }
    }

    /// The drawn cut.
    pub fn path(&self) -> &CutPath {
        &self.path
    }

    /// The carver's parameters.
    pub fn params(&self) -> &CarverParams {
        &self.prm
    }

    /// Total duration (s).
    pub fn duration(&self) -> f64 {
        self.bounds[5]
    }

    /// Start and end time of the cut (s).
    pub fn cut_interval(&self) -> (f64, f64) {
        (self.bounds[1], self.bounds[2])
    }

    /// Travelled fraction of the cut at normalised cut time `tau`.
    fn progress_at(&self, tau: f64) -> f64 {
        let n = self.progress.len() - 1;
        let x = tau.clamp(0.0, 1.0) * n as f64;
        let i = (x.floor() as usize).min(n - 1);
        let f = x - i as f64;
        self.progress[i] * (1.0 - f) + self.progress[i + 1] * f
    }

    /// The envelope that fades the fluctuations in and out along the cut.
    fn envelope(&self, u: f64) -> f64 {
        ramp(u / self.prm.ramp_in) * ramp((1.0 - u) / self.prm.ramp_out)
    }

    fn wobble(&self, k: usize, u: f64) -> f64 {
        (TAU * self.prm.wobble_cycles[k] * u + self.prm.wobble_phase[k]).sin() * self.envelope(u)
    }

    /// The sideways deviation's amplitude (m), limited so that its own curvature stays
    /// below 10 1/m (a 100 mm radius): a hand wavers, it does not zigzag.
    fn lateral_amplitude(&self) -> f64 {
        let k = TAU * self.prm.wobble_cycles[1] / self.path.length();
        self.prm.lateral_wobble.min(10.0 / (k * k))
    }

    /// The sideways deviation (m) at travelled fraction `u`: a slow sine faded in and out
    /// over the whole cut (`sin^2`), so the path stays smooth where the depth ramps.
    fn lateral(&self, u: f64) -> f64 {
        let fade = (std::f64::consts::PI * u).sin().powi(2);
        self.lateral_amplitude()
            * fade
            * (TAU * self.prm.wobble_cycles[1] * u + self.prm.wobble_phase[1]).sin()
    }

    /// The pose on the cut at travelled fraction `u`.
    fn cut_pose(&self, u: f64) -> LocalPose {
        let prm = &self.prm;
        let (xy, tangent) = self.path.at(u * self.path.length());
        let lateral = self.lateral(u);
        // The blade points where it goes: the sideways deviation turns the heading too.
        let du = 1e-4;
        let (u0, u1) = ((u - du).max(0.0), (u + du).min(1.0));
        let slope = (self.lateral(u1) - self.lateral(u0)) / ((u1 - u0) * self.path.length());
        let (nx, ny) = (-tangent.sin(), tangent.cos());
        // The depth breathes by up to 5% below its peak `prm.depth`, never beyond it.
        let depth = prm.depth * self.envelope(u) * (1.0 - 0.025 * (1.0 - self.wobble(3, u)));
        // The handle lowers over the entry ramp, but over at least 10 mm of the cut (or
        // 45% of a short one): a hand does not flick the gouge.
        let stretch = |r: f64| r.max((0.010 / self.path.length()).min(0.45));
        let (a_in, a_out) = (stretch(prm.ramp_in), stretch(prm.ramp_out));
        let angle = prm.entry_angle
            + (prm.cut_angle - prm.entry_angle) * ramp(u / a_in)
            + (prm.exit_angle - prm.cut_angle) * ramp((u - (1.0 - a_out)) / a_out)
            + prm.angle_wobble * self.wobble(2, u);
        LocalPose {
            p: [xy[0] + lateral * nx, xy[1] + lateral * ny, -depth],
            heading: tangent + slope.atan() + prm.heading_wobble * self.wobble(0, u),
            angle,
            roll: prm.roll,
        }
    }

    /// The pose at time `t` (s), clamped to the demonstration.
    pub fn pose_at(&self, t: f64) -> LocalPose {
        let prm = &self.prm;
        let b = &self.bounds;
        let frac = |t0: f64, t1: f64| min_jerk((t - t0) / (t1 - t0).max(1e-9));
        let entry = self.cut_pose(0.0);
        let exit = self.cut_pose(1.0);
        if t < b[1] {
            // Still, then the approach: down from above and behind, gliding in along
            // the shaft at the end.
            let s = if t < b[0] { 0.0 } else { frac(b[0], b[1]) };
            let (c, sn) = (entry.heading.cos(), entry.heading.sin());
            let (h, back) = (prm.approach_height, prm.approach_back);
            let p0 = [-back * c, -back * sn, h];
            let p1 = [p0[0], p0[1], 0.5 * h];
            let glide = 0.5 * back;
            let (ca, sa) = (prm.entry_angle.cos(), prm.entry_angle.sin());
            let p2 = [-glide * ca * c, -glide * ca * sn, glide * sa];
            let p3 = entry.p;
            return LocalPose {
                p: cubic_bezier([p0, p1, p2, p3], s),
                heading: entry.heading,
                angle: prm.hover_angle + (prm.entry_angle - prm.hover_angle) * s,
                roll: prm.roll * s,
            };
        }
        if t < b[2] {
            let tau = (t - b[1]) / (b[2] - b[1]).max(1e-9);
            return self.cut_pose(self.progress_at(tau));
        }
        let (c, sn) = (exit.heading.cos(), exit.heading.sin());
        let x = exit.p;
        let (f, r) = (prm.lift_forward, prm.lift_rise);
        let lifted = [x[0] + f * c, x[1] + f * sn, x[2] + r];
        if t < b[3] {
            let s = frac(b[2], b[3]);
            let p1 = [x[0] + 0.4 * f * c, x[1] + 0.4 * f * sn, x[2] + 0.1 * r];
            let p2 = [x[0] + f * c, x[1] + f * sn, x[2] + 0.5 * r];
            return LocalPose {
                p: cubic_bezier([x, p1, p2, lifted], s),
                ..exit
            };
        }
        let back = prm.retract_back;
        let top = [
            lifted[0] - back * c,
            lifted[1] - back * sn,
            prm.retract_height.max(lifted[2]),
        ];
        let s = if t < b[4] { frac(b[3], b[4]) } else { 1.0 };
        LocalPose {
            p: lerp3(lifted, top, s),
            heading: exit.heading,
            angle: exit.angle + (prm.retract_angle - exit.angle) * s,
            roll: prm.roll * (1.0 - s),
        }
    }
}

/// A smooth ramp from 0 (x <= 0) to 1 (x >= 1) with zero first and second derivatives
/// at both ends.
pub fn ramp(x: f64) -> f64 {
    min_jerk(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::demos::synth::model::CarverModel;
    use rand::SeedableRng;

    #[test]
    fn motion_is_continuous_and_starts_and_ends_still() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let path = CutPath::Arc {
            radius: 0.02,
            sweep: 1.5,
            ccw: true,
        };
        let prm = CarverModel::default().draw(&path, &mut rng);
        let m = Motion::new(path, prm);
        let n = (m.duration() * 1000.0) as usize;
        let mut last = m.pose_at(0.0);
        for k in 1..=n {
            let p = m.pose_at(k as f64 / 1000.0);
            let d: f64 = (0..3)
                .map(|i| (p.p[i] - last.p[i]).powi(2))
                .sum::<f64>()
                .sqrt();
            // At most 0.1 m/s, and rotations within the FR3's 2.5 rad/s.
            assert!(d < 1e-4, "jump of {d} m at step {k}");
            assert!((p.angle - last.angle).abs() < 2.5e-3, "step {k}");
            assert!((p.heading - last.heading).abs() < 2.5e-3, "step {k}");
            assert!((p.roll - last.roll).abs() < 2.5e-3, "step {k}");
            last = p;
        }
        let a = m.pose_at(0.0);
        let b = m.pose_at(prm.still_start * 0.5);
        assert_eq!(a, b);
        assert!(m.pose_at(m.duration()).p[2] > 0.02);
    }
}
