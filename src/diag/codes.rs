//! The registry of stable diagnostic codes.
//!
//! Every diagnostic carries a [`Code`]. Codes never change meaning once released;
//! `docs/diagnostics.md` has an entry and an example for each, and `tests/ui/` has at
//! least one case per code (a test checks both against [`ALL`]).
//!
//! Ranges: `E01xx` lexing and parsing, `E02xx` names and types, `E03xx` geometry and
//! evaluation, `E04xx` program settings and includes, `E05xx` limits,
//! `E06xx` skill libraries and demonstrations, `E07xx` compile checks, `Wxxxx` warnings.

use serde::Serialize;

/// A stable diagnostic code with a one-line title.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct Code {
    /// The code as printed, e.g. `E0101`.
    pub id: &'static str,
    /// What kind of problem it is, for the catalogue.
    #[serde(skip)]
    pub title: &'static str,
}

macro_rules! codes {
    ($($name:ident = $id:literal, $title:literal;)*) => {
        $(
            #[doc = $title]
            pub const $name: Code = Code { id: $id, title: $title };
        )*
        /// Every code, in catalogue order.
        pub const ALL: &[Code] = &[$($name),*];
    };
}

codes! {
    // Lexing and parsing.
    INVALID_TOKEN = "E0101", "a character or number the lexer does not understand";
    UNEXPECTED_TOKEN = "E0102", "the parser expected something else here";
    UNCLOSED_DELIMITER = "E0103", "an opening bracket without its closing partner";
    MISMATCHED_DELIMITER = "E0104", "a closing bracket that matches no opening one";
    MISSING_EQUALS = "E0105", "a setting, override or named argument without `=`";
    MISSING_BLOCK = "E0106", "a `for`, `if`, `pattern` or transform header without `{` on its line";
    ELSE_WITHOUT_IF = "E0107", "an `else` that follows no `if`";
    UNKNOWN_DIRECTION = "E0108", "an arc direction other than `cw` or `ccw`";
    UNKNOWN_GEOMETRY = "E0109", "a `cut` of something other than `line`, `arc` or `polyline`";
    BAD_UNITS = "E0110", "`units` followed by something other than a length unit";
    UNKNOWN_STATEMENT = "E0111", "a line that starts with a name but is no pattern call";
    POSITIONAL_AFTER_NAMED = "E0112", "a positional argument after a named one";
    CHAINED_COMPARISON = "E0113", "comparisons chained without `&&` (`a < b < c`)";
    // -- end of lexing and parsing (syntax) --

    // Names, types and units (eval).
    // -- end of names, types and units --

    // Geometry and evaluation (eval, geom).
    // -- end of geometry and evaluation --

    // Program settings and includes (eval).
    // -- end of settings and includes --

    // Limits against runaway programs (eval).
    // -- end of limits --

    // Skill libraries and demonstrations (library, demos).
    // -- end of libraries and demonstrations --

    // Compile checks (compile).
    // -- end of compile checks --

    // Warnings.
    // -- end of warnings --
}
