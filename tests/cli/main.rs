//! The `carvec` binary's commands and the files around it: `check` and `cuts`, `demos
//! synth`, `explain`, `import`, `preview`, `watch`, the command line's conventions, the editor
//! files and the documentation's links.
//!
//! One integration-test crate of several (see `docs/architecture.md`, "Tests"): each file
//! here is a module, so they build and link as one binary.

mod common;

mod check_cuts;
mod conventions;
mod demos;
mod docs_links;
mod editors;
mod explain;
mod explain_samples;
mod fmt;
mod hostile;
mod import;
mod preview;
mod recordings;
mod watch;
