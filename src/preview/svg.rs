//! Small helpers for writing SVG by hand: fixed-precision numbers (so the same input
//! gives the same bytes), escaping, polyline data, the depth colour map and axis ticks.

use std::fmt::Write as _;

/// A coordinate with two decimals, never `-0.00`.
pub fn n(v: f64) -> String {
    let s = format!("{v:.2}");
    if s == "-0.00" {
        "0.00".into()
    } else {
        s
    }
}

/// Escapes text for an SVG text node or attribute.
pub fn xml(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The `points` attribute of a polyline through `pts` (SVG pixels).
pub fn points(pts: &[(f64, f64)]) -> String {
    let mut s = String::with_capacity(pts.len() * 14);
    for (i, (x, y)) in pts.iter().enumerate() {
        if i > 0 {
            s.push(' ');
        }
        let _ = write!(s, "{},{}", n(*x), n(*y));
    }
    s
}

/// Drops points closer than `min` (pixels) to the last kept one, keeping both ends, so
/// long dense paths stay small in the file without a visible change.
pub fn thin(pts: &[(f64, f64)], min: f64) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(pts.len());
    for (i, p) in pts.iter().enumerate() {
        let keep = match out.last() {
            None => true,
            Some(q) => i + 1 == pts.len() || (p.0 - q.0).hypot(p.1 - q.1) >= min,
        };
        if keep {
            out.push(*p);
        }
    }
    out
}

/// Stops of the depth colour map (a viridis-like ramp: light and yellow for shallow,
/// dark blue-violet for deep), sampled evenly.
const RAMP: [(u8, u8, u8); 7] = [
    (253, 231, 37),
    (144, 215, 67),
    (53, 183, 121),
    (33, 145, 140),
    (49, 104, 142),
    (68, 57, 131),
    (68, 1, 84),
];

/// The colour of `t` in [0, 1] on the depth ramp, as `#rrggbb`.
pub fn ramp(t: f64) -> String {
    let (r, g, b) = ramp_rgb(t);
    format!("#{r:02x}{g:02x}{b:02x}")
}

/// The colour of `t` in [0, 1] on the depth ramp, as red, green and blue (the depth
/// map of `carvec simulate -o` uses it too).
pub fn ramp_rgb(t: f64) -> (u8, u8, u8) {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) } * (RAMP.len() - 1) as f64;
    let i = (t.floor() as usize).min(RAMP.len() - 2);
    let f = t - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * f).round() as u8;
    let (a, b) = (RAMP[i], RAMP[i + 1]);
    (mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Colours for skills (by library index) in the side view.
pub const SKILL_COLOURS: [&str; 6] = [
    "#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#17becf",
];

/// A "nice" tick step (1, 2 or 5 times a power of ten) giving about `count` ticks over
/// `span`.
pub fn nice_step(span: f64, count: f64) -> f64 {
    if !(span.is_finite() && span > 0.0) {
        return 1.0;
    }
    let raw = span / count.max(1.0);
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    let k = if m <= 1.0 {
        1.0
    } else if m <= 2.0 {
        2.0
    } else if m <= 5.0 {
        5.0
    } else {
        10.0
    };
    k * p
}

/// Tick values `k · step` within `[lo, hi]`.
pub fn ticks(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// A tick label: as many decimals as the step needs (0.25 gets two).
pub fn tick_label(v: f64, step: f64) -> String {
    let decimals = (0..6)
        .find(|&d| {
            let scaled = step * 10f64.powi(d);
            (scaled - scaled.round()).abs() < 1e-6
        })
        .unwrap_or(6) as usize;
    let s = format!("{v:.decimals$}");
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_and_ticks() {
        assert_eq!(n(-0.001), "0.00");
        assert_eq!(n(1.005), "1.00");
        assert_eq!(nice_step(220.0, 10.0), 50.0);
        assert_eq!(nice_step(200.0, 10.0), 20.0);
        assert_eq!(nice_step(7.0, 5.0), 2.0);
        assert_eq!(ticks(-3.0, 9.5, 2.0), vec![-2.0, 0.0, 2.0, 4.0, 6.0, 8.0]);
        assert_eq!(tick_label(-0.0, 0.5), "0.0");
        assert_eq!(tick_label(0.75, 0.25), "0.75");
        assert_eq!(tick_label(40.0, 20.0), "40");
        assert_eq!(ramp(0.0), "#fde725");
        assert_eq!(ramp(1.0), "#440154");
    }

    #[test]
    fn thinning_keeps_the_ends() {
        let pts: Vec<(f64, f64)> = (0..=100).map(|i| (i as f64 * 0.1, 0.0)).collect();
        let t = thin(&pts, 1.0);
        assert_eq!(t.first(), pts.first());
        assert_eq!(t.last(), pts.last());
        assert!(t.len() <= 12, "{}", t.len());
    }
}
