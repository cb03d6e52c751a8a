//! Skill libraries: the versioned file format, validation, learning and the built-in one.
//!
//! [`format`] is the serde schema, [`validate`] loads a file and checks every invariant.

pub mod format;
pub mod validate;

pub use format::SkillLibrary;
pub use validate::{load_library, parse_library, LibraryError};
