//! The model of the carver: how a person moves a gouge through one cut, as ranges that
//! each demonstration draws its own values from.
//!
//! Every range is an estimate from carving practice given in DESIGN.md ("Demonstrations"),
//! not a measurement from the study, whose data were not published; the few figures that
//! do come from the study (families, counts, lengths, radii, the 36.8 x 8.9 x 1.16 mm
//! reference cut) are marked. `docs/skills/synthetic-demonstrations.md` lists them all.

use super::path::CutPath;
use rand::Rng;
use serde::Serialize;

/// A closed interval `(low, high)` a parameter is drawn from uniformly.
pub type Range = (f64, f64);

/// The ranges of the carver's motion (lengths in mm, angles in degrees, times in s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CarverModel {
    /// Still time before the approach starts (s).
    pub still_start: Range,
    /// Still time after the retract ends (s).
    pub still_end: Range,
    /// Duration of the approach from above to the entry point (s).
    pub approach_time: Range,
    /// Height of the approach start above the surface (mm).
    pub approach_height: Range,
    /// Distance of the approach start behind the entry point (mm).
    pub approach_back: Range,
    /// How much steeper the shaft is while hovering than at entry (deg).
    pub hover_extra: Range,
    /// Shaft angle to the surface at entry (deg).
    pub entry_angle: Range,
    /// Shaft angle to the surface while cutting (deg).
    pub cut_angle: Range,
    /// How much the shaft is lowered further at the end to lift the edge out (deg).
    pub exit_lowering: Range,
    /// Mean cutting speed (mm/s).
    pub cut_speed: Range,
    /// Whole demonstration, still ends included (s).
    pub total_time: Range,
    /// Fraction of the cut spent speeding up at entry (and the depth rising).
    pub ramp_in: Range,
    /// Fraction of the cut spent slowing down at exit (and the depth falling).
    pub ramp_out: Range,
    /// Relative amplitude of the slow speed fluctuation while cutting.
    pub speed_wobble: Range,
    /// Deepest point of the cut below the surface (mm).
    pub depth: Range,
    /// Amplitude of the sideways deviation from the drawn cut (mm).
    pub lateral_wobble: Range,
    /// Amplitude of the heading deviation from the tangent (deg).
    pub heading_wobble: Range,
    /// Amplitude of the shaft angle fluctuation while cutting (deg).
    pub angle_wobble: Range,
    /// Roll toward the arc centre times the radius (deg * mm): 90 gives 6 deg at 15 mm.
    pub roll_gain: Range,
    /// Fastest turn of the heading along an arc (deg/s): tight arcs are cut slower.
    pub max_turn_rate: f64,
    /// Standard deviation of the carver's habitual roll on any cut (deg).
    pub roll_bias_sd: f64,
    /// Duration of the lift-out (s).
    pub lift_time: Range,
    /// Forward travel during the lift-out (mm).
    pub lift_forward: Range,
    /// Rise during the lift-out (mm).
    pub lift_rise: Range,
    /// Duration of the retract (s).
    pub retract_time: Range,
    /// Final height above the surface after the retract (mm).
    pub retract_height: Range,
    /// Travel back toward the carver during the retract (mm).
    pub retract_back: Range,
    /// Shaft angle to the surface at the end of the retract (deg).
    pub retract_angle: Range,
}

impl Default for CarverModel {
    fn default() -> Self {
        CarverModel {
            still_start: (0.2, 0.6),
            still_end: (0.2, 0.6),
            approach_time: (0.8, 1.4),
            approach_height: (20.0, 40.0),
            approach_back: (10.0, 20.0),
            hover_extra: (5.0, 15.0),
            entry_angle: (25.0, 35.0),
            cut_angle: (15.0, 20.0),
            exit_lowering: (4.0, 8.0),
            cut_speed: (8.0, 20.0),
            total_time: (4.0, 8.0),
            ramp_in: (0.15, 0.3),
            ramp_out: (0.15, 0.3),
            speed_wobble: (0.0, 0.15),
            depth: (0.8, 1.5),
            lateral_wobble: (0.0, 0.3),
            heading_wobble: (0.0, 1.0),
            angle_wobble: (0.0, 0.5),
            roll_gain: (60.0, 120.0),
            max_turn_rate: 85.0,
            roll_bias_sd: 0.5,
            lift_time: (0.4, 0.7),
            lift_forward: (3.0, 8.0),
            lift_rise: (8.0, 15.0),
            retract_time: (0.6, 1.0),
            retract_height: (30.0, 50.0),
            retract_back: (0.0, 10.0),
            retract_angle: (25.0, 40.0),
        }
    }
}

/// One demonstration's own values, drawn from a [`CarverModel`] (SI units: m, rad, s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarverParams {
    /// Still time before the approach (s).
    pub still_start: f64,
    /// Approach duration (s).
    pub approach_time: f64,
    /// Cut duration (s).
    pub cut_time: f64,
    /// Lift-out duration (s).
    pub lift_time: f64,
    /// Retract duration (s).
    pub retract_time: f64,
    /// Still time after the retract (s).
    pub still_end: f64,
    /// Approach start height above the surface (m).
    pub approach_height: f64,
    /// Approach start distance behind the entry (m).
    pub approach_back: f64,
    /// Shaft angle while hovering at the approach start (rad).
    pub hover_angle: f64,
    /// Shaft angle at entry (rad).
    pub entry_angle: f64,
    /// Shaft angle while cutting (rad).
    pub cut_angle: f64,
    /// Shaft angle at the end of the cut (rad).
    pub exit_angle: f64,
    /// Entry ramp as a fraction of the cut.
    pub ramp_in: f64,
    /// Exit ramp as a fraction of the cut.
    pub ramp_out: f64,
    /// Relative speed fluctuation amplitude.
    pub speed_wobble: f64,
    /// Deepest point below the surface (m).
    pub depth: f64,
    /// Sideways deviation amplitude (m).
    pub lateral_wobble: f64,
    /// Heading deviation amplitude (rad).
    pub heading_wobble: f64,
    /// Shaft angle fluctuation amplitude (rad).
    pub angle_wobble: f64,
    /// Phases of the three fluctuations (rad) and their number of cycles per cut.
    pub wobble_phase: [f64; 4],
    /// Cycles per cut of the fluctuations.
    pub wobble_cycles: [f64; 4],
    /// Roll toward the arc centre while cutting (rad, positive tips the blade left).
    pub roll: f64,
    /// Lift-out forward travel (m).
    pub lift_forward: f64,
    /// Lift-out rise (m).
    pub lift_rise: f64,
    /// Final height after the retract (m).
    pub retract_height: f64,
    /// Travel back during the retract (m).
    pub retract_back: f64,
    /// Shaft angle at the end of the retract (rad).
    pub retract_angle: f64,
}

fn uni<R: Rng>(r: Range, rng: &mut R) -> f64 {
    if r.1 > r.0 {
        rng.random_range(r.0..=r.1)
    } else {
        r.0
    }
}

impl CarverModel {
    /// Draws one demonstration's parameters for a cut.
    ///
    /// The cutting speed is drawn within the part of `cut_speed` that keeps the whole
    /// demonstration within `total_time` and the heading's turn below `max_turn_rate` at
    /// the peak speed; when no speed can (very long or very short cuts), the bound
    /// nearest to a fitting speed is used (never below `cut_speed`'s lower bound).
    pub fn draw<R: Rng>(&self, path: &CutPath, rng: &mut R) -> CarverParams {
        let deg = |r: Range, rng: &mut R| uni(r, rng).to_radians();
        let mm = |r: Range, rng: &mut R| uni(r, rng) * 1e-3;
        let still_start = uni(self.still_start, rng);
        let still_end = uni(self.still_end, rng);
        let approach_time = uni(self.approach_time, rng);
        let lift_time = uni(self.lift_time, rng);
        let retract_time = uni(self.retract_time, rng);
        let others = still_start + still_end + approach_time + lift_time + retract_time;
        let ramp_in = uni(self.ramp_in, rng);
        let ramp_out = uni(self.ramp_out, rng);
        let speed_wobble = uni(self.speed_wobble, rng);
        let len_mm = path.length() * 1e3;
        // Peak over mean speed: the ramps take half their share of the time.
        let peak = (1.0 + speed_wobble) / (1.0 - 0.5 * (ramp_in + ramp_out));
        let kappa_mm = path.curvature().abs() * 1e-3;
        let turn_cap = if kappa_mm > 0.0 {
            self.max_turn_rate.to_radians() / kappa_mm / peak
        } else {
            f64::INFINITY
        };
        let v_max = self.cut_speed.1.min(turn_cap).max(self.cut_speed.0);
        let v_lo = self
            .cut_speed
            .0
            .max(len_mm / (self.total_time.1 - others).max(1e-3));
        let v_hi = v_max.min(len_mm / (self.total_time.0 - others).max(1e-3));
        let speed = if v_lo <= v_hi {
            uni((v_lo, v_hi), rng)
        } else if v_lo > v_max {
            v_max
        } else {
            self.cut_speed.0
        };
        let entry_angle = deg(self.entry_angle, rng);
        let cut_angle = deg(self.cut_angle, rng);
        let exit_angle = cut_angle - deg(self.exit_lowering, rng);
        let hover_angle = entry_angle + deg(self.hover_extra, rng);
        let roll_gain = uni(self.roll_gain, rng);
        let roll_bias = rand_distr::Distribution::sample(
            &rand_distr::Normal::new(0.0, self.roll_bias_sd).expect("finite sd"),
            rng,
        );
        // deg*mm times 1/m curvature: (deg*mm) * (1/m) = deg * 1e-3.
        let roll = (roll_gain * path.curvature() * 1e-3 + roll_bias).to_radians();
        let tau = std::f64::consts::TAU;
        CarverParams {
            still_start,
            approach_time,
            cut_time: len_mm / speed,
            lift_time,
            retract_time,
            still_end,
            approach_height: mm(self.approach_height, rng),
            approach_back: mm(self.approach_back, rng),
            hover_angle,
            entry_angle,
            cut_angle,
            exit_angle,
            ramp_in,
            ramp_out,
            speed_wobble,
            depth: mm(self.depth, rng),
            lateral_wobble: mm(self.lateral_wobble, rng),
            heading_wobble: deg(self.heading_wobble, rng),
            angle_wobble: deg(self.angle_wobble, rng),
            wobble_phase: [0; 4].map(|_| rng.random_range(0.0..tau)),
            wobble_cycles: [0; 4].map(|_| rng.random_range(0.5..2.0)),
            roll,
            lift_forward: mm(self.lift_forward, rng),
            lift_rise: mm(self.lift_rise, rng),
            retract_height: mm(self.retract_height, rng),
            retract_back: mm(self.retract_back, rng),
            retract_angle: deg(self.retract_angle, rng),
        }
    }
}

impl CarverParams {
    /// Duration of the whole demonstration (s).
    pub fn total_time(&self) -> f64 {
        self.still_start
            + self.approach_time
            + self.cut_time
            + self.lift_time
            + self.retract_time
            + self.still_end
    }
}
