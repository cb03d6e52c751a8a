//! Motion back end for a 1,000-cut naguri-like panel: travel generation and sampling
//! (100 Hz), the trajectory checks, and `.traj` writing, separately and together.
//!
//! `cargo bench --bench motion`; figures in `docs/performance.md`. Before the criterion
//! groups (wall time) it prints the process CPU time per stage (user + system, from
//! `/proc/self/stat`, mean of 5 runs), which a loaded shared machine inflates far less.

#[path = "../tests/motion/common.rs"]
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
        setup: None,
        library: "default".into(),
        source: "panel.carve".into(),
    };
    let traj = build(&cuts, &config).unwrap();
    eprintln!(
        "1,000 cuts: {} samples, {:.0} s of motion",
        traj.samples.len(),
        traj.duration()
    );
    cpu_times(&cuts, &config, &thresholds, &meta, &traj);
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

/// Process CPU time so far (s), from `/proc/self/stat` (Linux; `None` elsewhere).
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name (which is in parentheses and may hold spaces).
    let rest = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split(' ').collect();
    let ticks: f64 = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0) // USER_HZ is 100 on Linux
}

fn cpu_times(
    cuts: &[carvec::motion::CutPath],
    config: &MotionConfig,
    thresholds: &Thresholds,
    meta: &Meta,
    traj: &carvec::motion::Trajectory,
) {
    let runs = 5;
    let measure = |name: &str, f: &dyn Fn()| {
        let Some(start) = cpu_seconds() else { return };
        for _ in 0..runs {
            f();
        }
        let used = cpu_seconds().unwrap_or(start) - start;
        eprintln!(
            "cpu time {name}: {:.0} ms per run",
            1000.0 * used / runs as f64
        );
    };
    measure("travel_and_sampling", &|| {
        black_box(build(cuts, config).unwrap());
    });
    measure("checks", &|| {
        black_box(check(traj, thresholds));
    });
    measure("write_traj", &|| {
        let p = Program {
            trajectory: traj,
            meta,
            cuts: &[],
        };
        black_box(Format::Traj.dialect().write(&p));
    });
}

criterion_group!(benches, motion);
criterion_main!(benches);
