//! `carvec cuts FILE`: the lowered cuts of a program, as a table or as JSON.
//!
//! The table shows, per cut: its index, source line, kind, start and end (mm, workpiece
//! coordinates), length (mm), sweep of an arc (deg), resolved overrides and the pattern
//! call chain. `--json` prints the whole drawing (settings and cuts, SI units) with each
//! cut's observations sampled at equal arc length and its local frame.

use super::check::{load, print_diagnostics_to, print_stdout, MessageFormat};
use crate::compile::explain::{source_ref, SourceRef};
use crate::compile::program::resolve_library;
use crate::drawing::{Cut, Drawing};
use crate::geom::{sample, Curve, Observations};
use crate::span::SourceMap;
use clap::Args;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `carvec cuts`.
#[derive(Debug, Args)]
pub struct CutsArgs {
    /// The `.carve` program (`-`: read it from standard input).
    pub file: PathBuf,
    /// Print the whole drawing as JSON (SI units: metres, radians, m/s) instead of a
    /// table, with each cut's observations and local frame.
    #[arg(long)]
    pub json: bool,
    /// Arc length (mm) over which the local frame's y-axis is averaged; default: the
    /// skill library's `preparation.frame_window_length` (4.8 mm for the built-in one),
    /// as the compile uses it.
    #[arg(long, value_name = "MM")]
    pub frame_window: Option<f64>,
    /// How to print diagnostics: `human`, or `json`, one object per line (on stderr:
    /// stdout carries the cuts).
    #[arg(long, value_enum, default_value_t = MessageFormat::Human)]
    pub message_format: MessageFormat,
}

/// Runs `carvec cuts`.
pub fn run(args: CutsArgs) -> ExitCode {
    let ev = match load(&args.file) {
        Ok(ev) => ev,
        Err(code) => return code,
    };
    print_diagnostics_to(&ev.diagnostics, &ev.sources, args.message_format, true);
    let Some(drawing) = &ev.drawing else {
        return ExitCode::from(1);
    };
    if args.json {
        let window = match args.frame_window {
            Some(mm) if mm.is_finite() && mm >= 0.0 => mm * 1e-3,
            Some(mm) => {
                eprintln!("error: `--frame-window` must be a length of 0 mm or more, found {mm}");
                return ExitCode::from(2);
            }
            // The window the compile samples with: the library's own.
            None => match resolve_library(drawing) {
                Ok((choice, _)) => choice.model().library.preparation.frame_window_length,
                Err(d) => {
                    print_diagnostics_to(&[*d], &ev.sources, args.message_format, true);
                    return ExitCode::from(1);
                }
            },
        };
        match drawing_json(drawing, &ev.sources, window) {
            Ok(text) => print_stdout(&format!("{text}\n")),
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(1);
            }
        }
    } else {
        print_stdout(&table(drawing, &ev.sources));
    }
    ExitCode::SUCCESS
}

fn mm(v: f64) -> String {
    let s = format!("{:.3}", v * 1e3);
    if s == "-0.000" {
        "0.000".into()
    } else {
        s
    }
}

fn point_mm(p: [f64; 2]) -> String {
    format!("({}, {})", mm(p[0]), mm(p[1]))
}

/// The kind, start, end, length and sweep of a curve.
fn summary(c: &Curve) -> (&'static str, [f64; 2], [f64; 2], f64, Option<f64>) {
    match c {
        Curve::Line { from, to } => ("line", *from, *to, dist(*from, *to), None),
        Curve::Arc {
            center,
            radius,
            start,
            sweep,
        } => {
            let at = |a: f64| [center[0] + radius * a.cos(), center[1] + radius * a.sin()];
            (
                "arc",
                at(*start),
                at(start + sweep),
                radius * sweep.abs(),
                Some(*sweep),
            )
        }
        Curve::Polyline { points } => {
            let l = points.windows(2).map(|w| dist(w[0], w[1])).sum();
            (
                "polyline",
                points[0],
                *points.last().expect("two points or more"),
                l,
                None,
            )
        }
    }
}

fn dist(p: [f64; 2], q: [f64; 2]) -> f64 {
    (q[0] - p[0]).hypot(q[1] - p[1])
}

/// The table of cuts, one row per cut, columns aligned.
pub fn table(d: &Drawing, sources: &SourceMap) -> String {
    let header = [
        "#",
        "line",
        "kind",
        "start (mm)",
        "end (mm)",
        "length mm",
        "sweep deg",
        "plane mm",
        "tilt deg",
        "skill",
        "samples",
        "patterns",
    ];
    let mut rows: Vec<Vec<String>> = vec![header.iter().map(|s| s.to_string()).collect()];
    for (i, c) in d.cuts.iter().enumerate() {
        rows.push(row(i, c, sources));
    }
    let mut out = super::table::render(&rows, &[], false, |_, _| None);
    let _ = writeln!(
        out,
        "{} cut{}",
        d.cuts.len(),
        if d.cuts.len() == 1 { "" } else { "s" }
    );
    out
}

fn row(i: usize, c: &Cut, sources: &SourceMap) -> Vec<String> {
    let (kind, start, end, length, sweep) = summary(&c.curve);
    let file = sources.get(c.span.file);
    let (line, _) = file.line_col(c.span.start as usize);
    let o = &c.overrides;
    let chain: Vec<&str> = c.call_chain.iter().map(|f| f.pattern.as_str()).collect();
    vec![
        i.to_string(),
        format!("{}:{}", file.name, line + 1),
        kind.to_string(),
        point_mm(start),
        point_mm(end),
        mm(length),
        sweep
            .map(|s| format!("{:.2}", s.to_degrees()))
            .unwrap_or_else(|| "-".into()),
        // A cut that asks for its groove has its plane solved by the compile.
        o.target.map_or_else(
            || mm(o.plane_offset),
            |t| format!("{}={}", t.kind.name(), mm(t.value)),
        ),
        format!("{:.2}", o.tool_tilt.to_degrees()),
        o.skill.clone().unwrap_or_else(|| "auto".into()),
        o.samples.to_string(),
        if chain.is_empty() {
            "-".into()
        } else {
            chain.join(" > ")
        },
    ]
}

/// One cut with its observations, for JSON.
#[derive(Serialize)]
struct JsonCut<'a> {
    index: usize,
    source: SourceRef,
    curve: &'a Curve,
    length: f64,
    overrides: &'a crate::drawing::Overrides,
    call_chain: Vec<&'a str>,
    observations: Observations,
}

/// The whole drawing, for JSON.
#[derive(Serialize)]
struct JsonDrawing<'a> {
    settings: &'a crate::drawing::Settings,
    frame_window: f64,
    cuts: Vec<JsonCut<'a>>,
}

/// The drawing as pretty JSON: settings, and per cut its curve, overrides, source
/// position, pattern chain, and observations sampled at equal arc length with the local
/// frame averaged over `window` metres.
pub fn drawing_json(d: &Drawing, sources: &SourceMap, window: f64) -> Result<String, String> {
    let mut cuts = Vec::with_capacity(d.cuts.len());
    for (index, c) in d.cuts.iter().enumerate() {
        let source = source_ref(d, sources, index);
        let observations = sample(&c.curve, c.overrides.samples, window)
            .map_err(|e| format!("cut {index} ({}:{}): {e}", source.file, source.line))?;
        cuts.push(JsonCut {
            index,
            source,
            curve: &c.curve,
            length: c.curve.length(),
            overrides: &c.overrides,
            call_chain: c.call_chain.iter().map(|f| f.pattern.as_str()).collect(),
            observations,
        });
    }
    let out = JsonDrawing {
        settings: &d.settings,
        frame_window: window,
        cuts,
    };
    serde_json::to_string_pretty(&out).map_err(|e| format!("cannot write the drawing as JSON: {e}"))
}
