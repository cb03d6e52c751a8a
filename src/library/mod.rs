//! Skill libraries: the versioned file format, validation, learning and the built-in one.
