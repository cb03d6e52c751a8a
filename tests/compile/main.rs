//! The compiler from drawing to trajectory: adapting cuts, timing, the examples and the
//! standard patterns' examples (evaluated and compiled, snapshotted), every carve block of
//! the README and `docs/` and the figures they quote, the streamed compile,
//! the compile diagnostics, `carvec simulate`'s pictures, `carvec import` of SVG drawings, the `.json` distribution, the fixture's reach and the tool's
//! flange-to-TCP transform as the output headers give it.
//!
//! One integration-test crate of several (see `docs/architecture.md`, "Tests"): each file
//! here is a module, so they build and link as one binary.

/// Runs the `carvec` binary (shared with the `cli` test crate).
#[path = "../cli/common.rs"]
mod common;
mod evaluated;
mod joint_table;
mod std_examples;

mod adapt;
mod docs_examples;
mod examples;
mod examples_cli;
mod fixture_reach;
mod import;
mod json_distribution;
mod order;
mod programs;
mod programs_arms;
mod simulate;
mod simulate_picture;
mod stream;
mod streaming;
mod study_table;
mod timing;
mod tool_transform;
mod traj_snapshots;
mod ui;
