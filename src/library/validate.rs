//! Loading and validating skill library files.
//!
//! A library drives a robot into wood, so a damaged file must never load half-way:
//! [`parse_library`] checks the format tag and version, every dimension, finite
//! numbers, probabilities, phases, and that every covariance is symmetric and
//! positive definite, and reports the first problem with its exact place
//! ("component 2 `arc_cw`: covariance is not positive definite").

use super::format::{Component, SkillLibrary, Stats, FORMAT_TAG, FORMAT_VERSION};
use nalgebra::DMatrix;
use std::fmt;
use std::path::Path;

/// Why a library could not be loaded.
#[derive(Debug, Clone, PartialEq)]
pub struct LibraryError {
    /// The file (or `built-in`).
    pub source: String,
    /// Where in the library (`component 2 \`arc_cw\``, `basis`, `line 3, column 5`).
    pub location: Option<String>,
    /// What is wrong (lowercase, no full stop).
    pub message: String,
}

impl fmt::Display for LibraryError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "skill library `{}`", self.source)?;
        if let Some(loc) = &self.location {
            write!(f, ", {loc}")?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for LibraryError {}

/// Symmetry tolerance relative to the largest diagonal entry.
pub const SYMMETRY_TOLERANCE: f64 = 1e-9;

/// Largest library file: 64 MiB. The file is parsed whole before it is checked, so
/// this bounds the memory a crafted file can take.
pub const MAX_LIBRARY_BYTES: u64 = 64 << 20;
/// Most basis functions per state dimension (`basis.count`, `learn --basis-count`).
pub const MAX_BASIS_COUNT: usize = 100;
/// Most state dimensions (`state_layout`).
pub const MAX_STATE_DIMS: usize = 16;
/// Most weights per skill (basis count × state dimensions): the covariance is this
/// squared.
pub const MAX_WEIGHTS: usize = 600;
/// Most phase steps a demonstration is resampled to (`preparation.steps`).
pub const MAX_STEPS: usize = 10_000;
/// Most observations a drawn cut is recognised with (`preparation.observation_samples`).
pub const MAX_OBSERVATION_SAMPLES: usize = 1_000;
/// Most skills in one library.
pub const MAX_COMPONENTS: usize = 100;

/// Reads and validates a library file.
pub fn load_library(path: &Path) -> Result<SkillLibrary, LibraryError> {
    let name = path.display().to_string();
    let fail = |message: String| LibraryError {
        source: name.clone(),
        location: None,
        message,
    };
    let bytes = crate::input::read_bounded(path, MAX_LIBRARY_BYTES)
        .map_err(|e| fail(format!("cannot read the file: {e}")))?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let before = &e.as_bytes()[..at];
        let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
        let column = at
            - before
                .iter()
                .rposition(|&b| b == b'\n')
                .map_or(0, |i| i + 1)
            + 1;
        LibraryError {
            source: name.clone(),
            location: Some(format!("line {line}, column {column}")),
            message: format!("not UTF-8 text (invalid byte at offset {at})"),
        }
    })?;
    parse_library(&name, &text)
}

/// Parses and validates library JSON; `source` names it in messages.
pub fn parse_library(source: &str, text: &str) -> Result<SkillLibrary, LibraryError> {
    let err = |location: Option<String>, message: String| LibraryError {
        source: source.to_string(),
        location,
        message,
    };
    // A library of this version parses straight into its types (the built-in one is
    // read at every compile: 2 MB, where building a generic JSON value first took as
    // long as the rest of a short compile). Only a file that does not parse is read as a
    // generic value, so that an old or foreign file gets the message about its tag or
    // version rather than about the first field it lacks.
    match serde_json::from_str::<SkillLibrary>(text) {
        Ok(lib) => {
            check_tag(Some(lib.format.as_str())).map_err(|(l, m)| err(l, m))?;
            check_version(Some(&serde_json::Value::from(lib.version)))
                .map_err(|(l, m)| err(l, m))?;
            validate(&lib).map_err(|(location, message)| err(location, message))?;
            Ok(lib)
        }
        Err(e) => {
            let value: serde_json::Value = serde_json::from_str(text).map_err(|e| {
                err(
                    Some(format!("line {}, column {}", e.line(), e.column())),
                    format!("not valid JSON: {}", strip_position(&e.to_string())),
                )
            })?;
            check_tag(value.get("format").and_then(|v| v.as_str())).map_err(|(l, m)| err(l, m))?;
            check_version(value.get("version")).map_err(|(l, m)| err(l, m))?;
            Err(err(
                Some(format!("line {}, column {}", e.line(), e.column())),
                format!("malformed library: {}", strip_position(&e.to_string())),
            ))
        }
    }
}

/// The library's `format` tag is [`FORMAT_TAG`].
fn check_tag(tag: Option<&str>) -> Result<(), Problem> {
    match tag {
        Some(FORMAT_TAG) => Ok(()),
        Some(other) => Err((
            None,
            format!("not a skill library (format is `{other}`, expected `{FORMAT_TAG}`)"),
        )),
        None => Err((
            None,
            format!("not a skill library (no `format: \"{FORMAT_TAG}\"` field)"),
        )),
    }
}

/// The library's `version` is [`FORMAT_VERSION`].
fn check_version(version: Option<&serde_json::Value>) -> Result<(), Problem> {
    match version {
        Some(v) => match v.as_u64() {
            Some(n) if n == FORMAT_VERSION as u64 => Ok(()),
            Some(n) => Err((
                Some("version".into()),
                format!(
                    "unsupported version {n}; this carvec reads version {FORMAT_VERSION}, \
                     relearn the library with `carvec learn`"
                ),
            )),
            None => Err((
                Some("version".into()),
                format!("`version` must be a whole number, found {v}"),
            )),
        },
        None => Err((None, "missing `version`".into())),
    }
}

fn strip_position(msg: &str) -> String {
    match msg.find(" at line ") {
        Some(i) => msg[..i].to_string(),
        None => msg.to_string(),
    }
}

type Problem = (Option<String>, String);

fn at(location: &str, message: impl Into<String>) -> Problem {
    (Some(location.to_string()), message.into())
}

/// Checks every invariant of a parsed library.
pub fn validate(lib: &SkillLibrary) -> Result<(), Problem> {
    if !(2..=MAX_BASIS_COUNT).contains(&lib.basis.count) {
        return Err(at(
            "basis",
            format!(
                "`count` must be from 2 to {MAX_BASIS_COUNT}, found {}",
                lib.basis.count
            ),
        ));
    }
    positive("basis", "width", lib.basis.width)?;
    let dofs = lib.state_layout.len();
    if dofs == 0 {
        return Err(at("state_layout", "no state dimensions"));
    }
    if dofs > MAX_STATE_DIMS {
        return Err(at(
            "state_layout",
            format!("{dofs} state dimensions, at most {MAX_STATE_DIMS} are allowed"),
        ));
    }
    let mut seen = std::collections::BTreeSet::new();
    if let Some(dup) = lib.state_layout.iter().find(|s| !seen.insert(s.as_str())) {
        return Err(at("state_layout", format!("`{dup}` is listed twice")));
    }
    // Both factors are bounded above, so the product cannot overflow.
    let n = lib.basis.count * dofs;
    if n > MAX_WEIGHTS {
        return Err(at(
            "basis",
            format!(
                "{} basis functions × {dofs} state dimensions = {n} weights per skill, \
                 at most {MAX_WEIGHTS} are allowed",
                lib.basis.count
            ),
        ));
    }
    for required in ["px", "py"] {
        if !lib.state_layout.iter().any(|s| s == required) {
            return Err(at(
                "state_layout",
                format!(
                    "missing `{required}`: recognition observes the position in the board plane"
                ),
            ));
        }
    }
    non_negative("ridge_lambda", "ridge_lambda", lib.ridge_lambda)?;
    positive("noise", "recognition", lib.noise.recognition)?;
    positive("noise", "conditioning", lib.noise.conditioning)?;
    if lib.noise.state.len() != dofs {
        return Err(at(
            "noise",
            format!(
                "`state` has {} values but the state has {dofs} dimensions",
                lib.noise.state.len()
            ),
        ));
    }
    for &s in &lib.noise.state {
        non_negative("noise", "state", s)?;
    }
    positive("preparation", "window", lib.preparation.window)?;
    positive(
        "preparation",
        "frame_window_length",
        lib.preparation.frame_window_length,
    )?;
    count_in("preparation", "steps", lib.preparation.steps, MAX_STEPS)?;
    non_negative("preparation", "still_speed", lib.preparation.still_speed)?;
    count_in(
        "preparation",
        "observation_samples",
        lib.preparation.observation_samples,
        MAX_OBSERVATION_SAMPLES,
    )?;
    if lib.components.is_empty() {
        return Err(at("components", "the library has no skills"));
    }
    if lib.components.len() > MAX_COMPONENTS {
        return Err(at(
            "components",
            format!(
                "{} skills, at most {MAX_COMPONENTS} are allowed",
                lib.components.len()
            ),
        ));
    }
    let mut names = std::collections::BTreeSet::new();
    for (k, c) in lib.components.iter().enumerate() {
        let loc = format!("component {k} `{}`", c.name);
        if !names.insert(c.name.as_str()) {
            return Err(at(&loc, "duplicate skill name"));
        }
        validate_component(c, n, &loc)?;
    }
    let total: f64 = lib.components.iter().map(|c| c.weight).sum();
    if (total - 1.0).abs() > 1e-6 {
        return Err(at(
            "components",
            format!("mixing weights sum to {total}, expected 1"),
        ));
    }
    Ok(())
}

fn validate_component(c: &Component, n: usize, loc: &str) -> Result<(), Problem> {
    if c.name.is_empty() || !c.name.chars().all(|ch| ch.is_alphanumeric() || ch == '_') {
        return Err(at(
            loc,
            "skill names are letters, digits and `_` (they are written in carve programs)",
        ));
    }
    if !(c.weight.is_finite() && (0.0..=1.0).contains(&c.weight)) {
        return Err(at(loc, format!("weight {} is not in [0, 1]", c.weight)));
    }
    if c.mean.len() != n {
        return Err(at(
            loc,
            format!(
                "mean has {} values, expected {n} (basis count × state dimensions)",
                c.mean.len()
            ),
        ));
    }
    if let Some(i) = c.mean.iter().position(|v| !v.is_finite()) {
        return Err(at(loc, format!("mean value {i} is not a finite number")));
    }
    if c.covariance.len() != n {
        return Err(at(
            loc,
            format!("covariance has {} rows, expected {n}", c.covariance.len()),
        ));
    }
    for (i, row) in c.covariance.iter().enumerate() {
        if row.len() != n {
            return Err(at(
                loc,
                format!("covariance row {i} has {} values, expected {n}", row.len()),
            ));
        }
        if let Some(j) = row.iter().position(|v| !v.is_finite()) {
            return Err(at(
                loc,
                format!("covariance entry ({i}, {j}) is not a finite number"),
            ));
        }
    }
    let m = DMatrix::from_fn(n, n, |i, j| c.covariance[i][j]);
    let scale = (0..n)
        .map(|i| m[(i, i)].abs())
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    for i in 0..n {
        for j in 0..i {
            let d = (m[(i, j)] - m[(j, i)]).abs();
            if d > SYMMETRY_TOLERANCE * scale {
                return Err(at(
                    loc,
                    format!("covariance is not symmetric: entries ({i}, {j}) and ({j}, {i}) differ by {d:e}"),
                ));
            }
        }
    }
    if m.cholesky().is_none() {
        return Err(at(loc, "covariance is not positive definite"));
    }
    if !((0.0..1.0).contains(&c.cut_start) && c.cut_start < c.cut_end && c.cut_end <= 1.0) {
        return Err(at(
            loc,
            format!(
                "cut phases must satisfy 0 <= cut_start < cut_end <= 1, found {} and {}",
                c.cut_start, c.cut_end
            ),
        ));
    }
    stats(loc, "duration", &c.duration, true)?;
    stats(loc, "cut_length", &c.cut_length, true)?;
    if let Some(s) = &c.cut_sweep {
        stats(loc, "cut_sweep", s, false)?;
    }
    if let Some(s) = &c.cut_curvature {
        stats(loc, "cut_curvature", s, false)?;
    }
    stats(
        loc,
        "training_log_likelihood",
        &c.training_log_likelihood,
        false,
    )?;
    Ok(())
}

fn stats(loc: &str, field: &str, s: &Stats, positive_values: bool) -> Result<(), Problem> {
    let all = [s.mean, s.std, s.min, s.max];
    if all.iter().any(|v| !v.is_finite()) {
        return Err(at(
            loc,
            format!("`{field}` has a value that is not a finite number"),
        ));
    }
    if s.std < 0.0 || s.min > s.max || s.mean < s.min - 1e-12 || s.mean > s.max + 1e-12 {
        return Err(at(
            loc,
            format!("`{field}` statistics are inconsistent (min <= mean <= max, std >= 0)"),
        ));
    }
    if positive_values && s.min <= 0.0 {
        return Err(at(loc, format!("`{field}` must be positive")));
    }
    Ok(())
}

/// A count from 2 to `max`.
fn count_in(loc: &str, field: &str, v: usize, max: usize) -> Result<(), Problem> {
    if (2..=max).contains(&v) {
        Ok(())
    } else {
        Err(at(
            loc,
            format!("`{field}` must be from 2 to {max}, found {v}"),
        ))
    }
}

fn positive(loc: &str, field: &str, v: f64) -> Result<(), Problem> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(at(
            loc,
            format!("`{field}` must be a positive number, found {v}"),
        ))
    }
}

fn non_negative(loc: &str, field: &str, v: f64) -> Result<(), Problem> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(at(
            loc,
            format!("`{field}` must be zero or positive, found {v}"),
        ))
    }
}
