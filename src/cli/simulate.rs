//! `carvec simulate FILE`: the groove every cut leaves, measured before any wood is cut.
//!
//! Evaluates the program, adapts every cut (as `carvec explain` does: a program whose
//! motion checks fail is still simulated), carves the cuts in the order carved into a
//! heightmap of the board at `--resolution` ([`crate::simulate`]) and prints one row per
//! cut: length, width and depth (mean and max over the groove's cross-sections), volume
//! and where the edge's corners were in the wood; `--json` prints
//! [`crate::simulate::report::SimulationReport`] instead (`docs/simulation.md`). With
//! `-o board.png` it also draws the carved board, a shaded relief or a depth map
//! (`--picture`, [`super::board_picture`]).
//! Diagnostics go to stderr. Exit code 0 when the program has no errors, 1 when it has,
//! 2 when the file cannot be read or a flag is wrong.

use super::board_picture::{PictureKind, Request};
use super::check::{load_with_library, print_diagnostics_to, MessageFormat};
use super::table::{render, stdout_colour, Style};
use crate::compile::program::adapt_all;
use crate::simulate::report::{report, simulate_cuts, SimulationReport};
use crate::simulate::{Setup, DEFAULT_RESOLUTION};
use clap::Args;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `carvec simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// The `.carve` program to simulate (`-`: read it from standard input).
    pub file: PathBuf,
    /// Print the simulation as JSON (SI units: metres, cubic metres) instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Cell size of the board's heightmap (mm), from 0.01 to 2.
    #[arg(long, value_name = "MM", default_value_t = DEFAULT_RESOLUTION * 1e3)]
    pub resolution: f64,
    /// How to print diagnostics: `human`, or `json`, one object per line (on stderr:
    /// stdout carries the simulation).
    #[arg(long, value_enum, default_value_t = MessageFormat::Human)]
    pub message_format: MessageFormat,
    #[arg(long, value_name = "ORDER", value_parser = ["program", "nearest"], help = super::check::ORDER_HELP)]
    pub order: Option<String>,
    /// Also draw the carved board into this PNG: the board to scale (`--px-per-mm`), y
    /// up, a scale bar and legend below it; the table (or JSON) is printed as without it.
    #[arg(short, long, value_name = "FILE.png")]
    pub output: Option<PathBuf>,
    /// The picture `-o` draws: `relief`, the board shaded as a map's relief (light from
    /// the north-west, azimuth 315°, altitude 45°, north = the board's +y), or `depth`,
    /// the depth below the surface on a colour ramp with its legend. [default: relief]
    #[arg(long, value_enum, value_name = "KIND", requires = "output")]
    pub picture: Option<PictureKind>,
    /// Pixels per millimetre of the picture (0.05 to 100, at most 40 Mpx) [default: 4,
    /// halved until the board fits in 4 Mpx: 2 for a 600 × 600 mm board].
    #[arg(long, value_name = "PX", requires = "output")]
    pub px_per_mm: Option<f64>,
}

/// Runs `carvec simulate`.
pub fn run(args: SimulateArgs) -> ExitCode {
    let picture = match &args.output {
        None => None,
        Some(path) => {
            let kind = args.picture.unwrap_or(PictureKind::Relief);
            match Request::new(path, kind, args.px_per_mm) {
                Ok(r) => Some(r),
                Err(m) => {
                    eprintln!("error: {m}");
                    return ExitCode::from(2);
                }
            }
        }
    };
    let with = match load_with_library(&args.file, args.message_format) {
        Ok(w) => w,
        Err(code) => return code,
    };
    let (mut ev, mut drawing) = (with.ev, with.drawing);
    let setup = match Setup::new(&drawing.settings, args.resolution * 1e-3) {
        Ok(s) => s,
        Err(m) => {
            eprintln!("error: `--resolution`: {m}");
            return ExitCode::from(2);
        }
    };
    super::check::order_cuts(&mut drawing, args.order.as_deref());
    let (cuts, diags) = adapt_all(&drawing, with.library.model());
    ev.diagnostics.extend(diags);
    print_diagnostics_to(&ev.diagnostics, &ev.sources, args.message_format, true);
    let sim = simulate_cuts(&cuts, &setup);
    if let Some(req) = &picture {
        let size = drawing.settings.workpiece.size;
        match super::board_picture::write(req, &sim.board, &setup, size) {
            Ok(d) => {
                if let Some(w) = &d.warning {
                    eprintln!("{w}");
                }
                eprintln!(
                    "{}: {} of the board, {} × {} px at {} px/mm (picture {} × {} px with its \
                     legend) -> {}",
                    super::check::shown(&args.file),
                    match req.kind {
                        PictureKind::Relief => "relief",
                        PictureKind::Depth => "depth map",
                    },
                    d.board_px.0,
                    d.board_px.1,
                    d.px_per_mm,
                    d.picture_px.0,
                    d.picture_px.1,
                    req.path.display()
                );
            }
            Err(m) => {
                eprintln!("error: {m}");
                return ExitCode::from(2);
            }
        }
    }
    let r = report(&drawing, &ev.sources, &cuts, &setup, &sim);
    super::check::print_result(
        args.json,
        &r,
        "simulation",
        || table(&r, stdout_colour()),
        &ev.diagnostics,
    )
}

const HEADER: [&str; 9] = [
    "#",
    "source",
    "length mm",
    "width mean",
    "width max",
    "depth mean",
    "depth max",
    "volume mm³",
    "corners in wood",
];

/// Millimetres with `d` decimals.
fn mm(v: f64, d: usize) -> String {
    format!("{:.*}", d, v * 1e3)
}

/// Where the corners were in the wood: `-`, or the total length and the first span
/// (`4.2 mm at 0.0-4.2`).
pub fn corners(g: &crate::simulate::Groove) -> String {
    match g.corners_in_wood.first() {
        None => "-".into(),
        Some(c) => {
            let more = g.corners_in_wood.len() - 1;
            format!(
                "{} mm at {}-{}{}",
                mm(g.corners_length(), 1),
                mm(c.from, 1),
                mm(c.to, 1),
                if more > 0 {
                    format!(" +{more}")
                } else {
                    String::new()
                }
            )
        }
    }
}

/// The table of `r`: a header, one row per cut and a summary.
pub fn table(r: &SimulationReport, colour: bool) -> String {
    let mut rows: Vec<Vec<String>> = vec![HEADER.iter().map(|s| s.to_string()).collect()];
    for c in &r.cuts {
        let g = &c.groove;
        rows.push(vec![
            c.index.to_string(),
            format!("{}:{}", c.source.file, c.source.line),
            mm(g.length, 1),
            mm(g.width_mean, 2),
            mm(g.width_max, 2),
            mm(g.depth_mean, 2),
            mm(g.depth_max, 2),
            format!("{:.1}", g.volume * 1e9),
            corners(g),
        ]);
    }
    let right = [true, false, true, true, true, true, true, true, false];
    let torn = |row: usize| row > 0 && !r.cuts[row - 1].groove.corners_in_wood.is_empty();
    let mut out = render(&rows, &right, colour, |row, k| match (row, k) {
        (0, _) => Some(Style::Bold),
        (row, 8) if torn(row) => Some(Style::Warn),
        _ => None,
    });
    let n = r.cuts.len();
    let _ = writeln!(
        out,
        "{n} cut{} simulated at {} mm cells with a {}: {:.1} mm³ removed, deepest {} mm; \
         heightmap {} tiles, {:.1} MB",
        if n == 1 { "" } else { "s" },
        r.resolution * 1e3,
        edge_text(&r.edge),
        r.board.volume * 1e9,
        mm(r.board.depth_max, 2),
        r.board.tiles,
        r.board.bytes as f64 / 1e6
    );
    let torn: usize = r
        .cuts
        .iter()
        .filter(|c| !c.groove.corners_in_wood.is_empty())
        .count();
    if torn > 0 {
        let _ = writeln!(
            out,
            "{torn} cut{} with an edge corner in the wood (torn sides: a groove as wide as the \
             tool; see docs/simulation.md#corners)",
            if torn == 1 { "" } else { "s" }
        );
    }
    if !r.not_simulated.is_empty() {
        let list: Vec<String> = r.not_simulated.iter().map(usize::to_string).collect();
        let _ = writeln!(
            out,
            "not simulated (see the errors above): {}",
            list.join(", ")
        );
    }
    out
}

/// The edge as a maker names it: `gouge 15 mm, radius 7.5 mm`.
pub fn edge_text(e: &crate::drawing::Edge) -> String {
    use crate::drawing::Edge;
    let n = |v: f64| format!("{}", (v * 1e4).round() / 10.0);
    match *e {
        Edge::Gouge { width, radius } => {
            format!("gouge {} mm wide, radius {} mm", n(width), n(radius))
        }
        Edge::Chisel { width } => format!("chisel {} mm wide", n(width)),
        Edge::Vtool { width, angle } => format!(
            "V-tool {} mm wide at {}°",
            n(width),
            (angle.to_degrees() * 10.0).round() / 10.0
        ),
    }
}
