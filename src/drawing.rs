//! The drawing: what evaluation of a carve program produces.
//!
//! A [`Drawing`] is the program's settings plus its cuts in order. Each [`Cut`] is a
//! 2D curve in workpiece coordinates (metres, x/y on the board surface, origin and
//! heading as the header's `workpiece` places it), its resolved overrides, the span of
//! its `cut` statement and the chain of pattern calls that produced it. Everything is
//! in SI units: metres, radians, seconds.

use crate::geom::Curve;
use crate::span::Span;
use serde::Serialize;

/// Where the skill library comes from.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SkillsChoice {
    /// The built-in library.
    Default,
    /// A library file (path resolved relative to the file that named it).
    File {
        /// Resolved path.
        path: std::path::PathBuf,
        /// Where it was named.
        #[serde(skip)]
        span: Span,
    },
}

/// The board and where it lies in the robot base frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Workpiece {
    /// Height of the board's top surface in the robot base frame (m).
    pub surface_z: f64,
    /// Robot base frame (x, y) of the drawing origin (m).
    pub origin: [f64; 2],
    /// Angle of the drawing's x-axis from the robot base x-axis (rad, counter-clockwise).
    pub heading: f64,
    /// Board size (width along drawing x, height along drawing y, m), for the preview and
    /// bounds checks; `None` when not given.
    pub size: Option<[f64; 2]>,
}

/// Travel moves between cuts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Travel {
    /// Height above the board surface for travel (m).
    pub safe_z: f64,
    /// Travel speed (m/s).
    pub speed: f64,
    /// Least height above the surface allowed outside cuts (m).
    pub clearance: f64,
}

/// Limits that the compile checks enforce.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Limits {
    /// Deepest allowed tool position below the surface (m, positive).
    pub max_depth: f64,
    /// Largest allowed `tool_tilt` magnitude (rad).
    pub max_tilt: f64,
    /// Largest sideways tilt of the blade on a cut's path (rad): the angle of the tool's
    /// x-axis (across the blade) out of the board plane.
    pub max_side_tilt: f64,
    /// Largest Cartesian tool speed (m/s).
    pub max_speed: f64,
    /// Largest Cartesian tool acceleration (m/s²).
    pub max_accel: f64,
    /// Largest tool angular speed (rad/s).
    pub max_angular_speed: f64,
    /// Largest tool angular acceleration (rad/s²).
    pub max_angular_accel: f64,
}

/// The tool and its mounting.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Tool {
    /// A name for the output header.
    pub name: String,
    /// Flange-to-TCP translation (m), in the flange frame.
    pub tcp_offset: [f64; 3],
    /// Pitch of the shaft from the flange axis (rad).
    pub tcp_pitch: f64,
}

/// Per-cut adjustments, resolved: program defaults (`set`) overridden per cut (`with`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Overrides {
    /// Shift of the cut's plane along the surface normal (m, negative = deeper).
    pub plane_offset: f64,
    /// Extra rotation about the tool's x-axis (rad, positive = steeper).
    pub tool_tilt: f64,
    /// A skill chosen by name instead of by recognition.
    pub skill: Option<String>,
    /// Number of observation points along the cut.
    pub samples: usize,
    /// Cutting speed along the drawn curve (m/s), instead of the skill's own timing.
    pub speed: Option<f64>,
}

/// Program-wide settings from the header.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Settings {
    /// The length unit plain numbers are taken in where a length is expected.
    pub units: crate::units::Unit,
    /// Which skill library to use.
    pub skills: SkillsChoice,
    /// The board.
    pub workpiece: Workpiece,
    /// Travel moves.
    pub travel: Travel,
    /// Home position in the robot base frame (m): start and end of the program.
    pub home: Option<[f64; 3]>,
    /// Limits for checks.
    pub limits: Limits,
    /// Tool and mounting.
    pub tool: Tool,
    /// Program-wide override defaults.
    pub defaults: Overrides,
}

/// One frame of the pattern call chain that produced a cut.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CallFrame {
    /// Pattern called.
    pub pattern: String,
    /// Span of the call statement.
    #[serde(skip)]
    pub span: Span,
}

/// One cut of the drawing.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Cut {
    /// The curve in workpiece coordinates (m).
    pub curve: Curve,
    /// Resolved overrides.
    pub overrides: Overrides,
    /// The span of the `cut` statement.
    #[serde(skip)]
    pub span: Span,
    /// Pattern calls from the outermost to the innermost.
    pub call_chain: Vec<CallFrame>,
}

/// A whole evaluated program.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Drawing {
    /// Settings from the header.
    pub settings: Settings,
    /// Cuts in program order.
    pub cuts: Vec<Cut>,
}
