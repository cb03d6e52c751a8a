//! Motion back end for a 1,000-cut naguri-like panel: travel generation and sampling
//! (100 Hz), the trajectory checks, and `.traj` writing, separately and together.
//!
//! `cargo bench --bench motion`; figures in `docs/performance.md`.

#[path = "../tests/motion_common/mod.rs"]
mod motion_common;

use carvec::motion::format::{Format, Meta, Program, ToolInfo};
use carvec::motion::{build, check, MotionConfig, Thresholds};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn motion(c: &mut Criterion) {
    let settings = motion_common::settings(Some([0.4, 0.0, 0.25]));
    let config = MotionConfig::from_settings(&settings, 0.01);
    let thresholds = Thresholds::from_settings(&settings);
    let cuts = motion_common::panel(1000, 200);
    let meta = Meta {
        tool: ToolInfo::from_tool(&settings.tool),
        library: "default".into(),
        source: "panel.carve".into(),
    };
    let traj = build(&cuts, &config).unwrap();
    eprintln!(
        "1,000 cuts: {} samples, {:.0} s of motion",
        traj.samples.len(),
        traj.duration()
    );
    let mut group = c.benchmark_group("motion_1000_cuts");
    group.sample_size(10);
    group.bench_function("travel_and_sampling", |b| {
        b.iter(|| build(black_box(&cuts), &config).unwrap())
    });
    group.bench_function("checks", |b| {
        b.iter(|| check(black_box(&traj), &thresholds))
    });
    group.bench_function("write_traj", |b| {
        b.iter(|| {
            let p = Program {
                trajectory: black_box(&traj),
                meta: &meta,
                cuts: &[],
            };
            Format::Traj.dialect().write(&p)
        })
    });
    group.bench_function("all", |b| {
        b.iter(|| {
            let t = build(black_box(&cuts), &config).unwrap();
            let issues = check(&t, &thresholds);
            assert!(issues.is_empty());
            let p = Program {
                trajectory: &t,
                meta: &meta,
                cuts: &[],
            };
            Format::Traj.dialect().write(&p).len()
        })
    });
    group.finish();
}

criterion_group!(benches, motion);
criterion_main!(benches);
