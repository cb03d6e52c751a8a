//! `carvec skills plot`: an SVG of every skill, like the study's Figure 3c.
//!
//! One row per component, one panel per degree of freedom: the mean of the state over
//! phase with a ±2σ band (`Phi_t Sigma Phi_t^T + Sigma_y`), the cutting segment
//! `[z_s, z_e]` shaded, and the surface line in the height panel. Positions are shown in
//! millimetres; orientations as the rotation-vector components in degrees (twice the
//! study's half-angle quaternion logarithm).

use super::SkillModel;
use crate::preview::svg::xml;
use std::fmt::Write as _;

const PANEL_W: f64 = 190.0;
const PANEL_H: f64 = 120.0;
const MARGIN_L: f64 = 150.0;
const MARGIN_T: f64 = 40.0;
const GAP: f64 = 18.0;
const STEPS: usize = 120;
const COLOURS: [&str; 6] = [
    "#1f77b4", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
];

fn dof_title(name: &str) -> (String, f64) {
    match name {
        "px" => ("x across the cut (mm)".into(), 1e3),
        "py" => ("y along the cut (mm)".into(), 1e3),
        "pz" => ("height above surface (mm)".into(), 1e3),
        "rx" | "ry" | "rz" => (
            format!("rotation {} (deg)", &name[1..]),
            2.0 * 180.0 / std::f64::consts::PI,
        ),
        other => (other.to_string(), 1.0),
    }
}

/// Renders the SVG.
pub fn plot_svg(model: &SkillModel) -> String {
    let lib = &model.library;
    let dofs = lib.state_layout.len();
    let rows = lib.components.len();
    let width = MARGIN_L + dofs as f64 * (PANEL_W + GAP) + 10.0;
    let height = MARGIN_T + rows as f64 * (PANEL_H + GAP + 14.0) + 20.0;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" font-family="sans-serif" font-size="10">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="10" y="20" font-size="14">skills of {} — mean ± 2σ over phase; shaded: cutting segment</text>"#,
        xml(&lib.provenance.demonstrations)
    );
    let phases: Vec<f64> = (0..=STEPS).map(|i| i as f64 / STEPS as f64).collect();
    for (k, c) in lib.components.iter().enumerate() {
        let y0 = MARGIN_T + k as f64 * (PANEL_H + GAP + 14.0) + 14.0;
        let _ = writeln!(
            s,
            r#"<text x="10" y="{:.1}" font-size="12" font-weight="bold">{}</text><text x="10" y="{:.1}">weight {:.3}</text><text x="10" y="{:.1}">{} demonstrations</text><text x="10" y="{:.1}">cut {:.1} mm</text>"#,
            y0 + 20.0,
            xml(&c.name),
            y0 + 36.0,
            c.weight,
            y0 + 50.0,
            c.demonstrations,
            y0 + 64.0,
            c.cut_length.mean * 1e3
        );
        let dist: Vec<(nalgebra::DVector<f64>, nalgebra::DMatrix<f64>)> = phases
            .iter()
            .map(|&z| {
                let var: Vec<f64> = lib.noise.state.iter().map(|v| v * v).collect();
                model.trajectory.distribution(
                    &model.components[k].mean,
                    &model.components[k].cov,
                    &var,
                    z,
                )
            })
            .collect();
        for d in 0..dofs {
            let x0 = MARGIN_L + d as f64 * (PANEL_W + GAP);
            let (title, scale) = dof_title(&lib.state_layout[d]);
            let mean: Vec<f64> = dist.iter().map(|(m, _)| m[d] * scale).collect();
            let sd: Vec<f64> = dist
                .iter()
                .map(|(_, c)| c[(d, d)].max(0.0).sqrt() * scale)
                .collect();
            let lo = mean
                .iter()
                .zip(&sd)
                .map(|(m, s)| m - 2.0 * s)
                .fold(f64::INFINITY, f64::min);
            let hi = mean
                .iter()
                .zip(&sd)
                .map(|(m, s)| m + 2.0 * s)
                .fold(f64::NEG_INFINITY, f64::max);
            let pad = ((hi - lo) * 0.05).max(1e-6);
            let (lo, hi) = (lo - pad, hi + pad);
            let px = |z: f64| x0 + z * PANEL_W;
            let py = |v: f64| y0 + PANEL_H - (v - lo) / (hi - lo) * PANEL_H;
            let _ = writeln!(
                s,
                r##"<rect x="{:.1}" y="{y0:.1}" width="{:.1}" height="{PANEL_H}" fill="#f2e6d0"/>"##,
                px(c.cut_start),
                (c.cut_end - c.cut_start) * PANEL_W
            );
            let _ = writeln!(
                s,
                r##"<rect x="{x0:.1}" y="{y0:.1}" width="{PANEL_W}" height="{PANEL_H}" fill="none" stroke="#888"/>"##
            );
            if lib.state_layout[d] == "pz" && lo < 0.0 && hi > 0.0 {
                let _ = writeln!(
                    s,
                    r##"<line x1="{x0:.1}" x2="{:.1}" y1="{:.2}" y2="{:.2}" stroke="#8b5a2b" stroke-dasharray="3,2"/>"##,
                    x0 + PANEL_W,
                    py(0.0),
                    py(0.0)
                );
            }
            let mut band = String::new();
            for (i, z) in phases.iter().enumerate() {
                let _ = write!(band, "{:.2},{:.2} ", px(*z), py(mean[i] + 2.0 * sd[i]));
            }
            for (i, z) in phases.iter().enumerate().rev() {
                let _ = write!(band, "{:.2},{:.2} ", px(*z), py(mean[i] - 2.0 * sd[i]));
            }
            let colour = COLOURS[d % COLOURS.len()];
            let _ = writeln!(
                s,
                r#"<polygon points="{}" fill="{colour}" fill-opacity="0.25" stroke="none"/>"#,
                band.trim_end()
            );
            let line: Vec<String> = phases
                .iter()
                .zip(&mean)
                .map(|(z, m)| format!("{:.2},{:.2}", px(*z), py(*m)))
                .collect();
            let _ = writeln!(
                s,
                r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="1.5"/>"#,
                line.join(" ")
            );
            let _ = writeln!(
                s,
                r##"<text x="{:.1}" y="{:.1}">{}</text><text x="{:.1}" y="{:.1}" fill="#555">{hi:.1}</text><text x="{:.1}" y="{:.1}" fill="#555">{lo:.1}</text>"##,
                x0,
                y0 - 3.0,
                xml(&title),
                x0 + 2.0,
                y0 + 10.0,
                x0 + 2.0,
                y0 + PANEL_H - 3.0
            );
        }
    }
    s.push_str("</svg>\n");
    s
}
