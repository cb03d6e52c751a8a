//! Writing each robot-program dialect for `examples/panel.carve` (1,000 cuts): the
//! program compiled once, then each dialect's text built from the checked trajectory
//! (target reduction, orientation conversion, formatting; no file). Also the number
//! formatter alone: a million joint-like numbers (9 decimals) into a byte buffer
//! (`push_fixed_bytes`, the rows' and ROS 2 points' path) and into a `String`
//! (`push_fixed`, `itoa`'s digits, the path every number took before).
//!
//! Run: `cargo bench --bench dialects`; figures in `docs/performance.md`.

use carvec::compile::program::{compile, CompileOptions, DEFAULT_PERIOD};
use carvec::dialect::{Dialect, Options};
use carvec::eval::evaluate_path;
use carvec::motion::format::{push_fixed, push_fixed_bytes, Program};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::path::Path;

fn dialects(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/panel.carve");
    let drawing = evaluate_path(&path).drawing.expect("panel evaluates");
    let opts = CompileOptions {
        period: DEFAULT_PERIOD,
        source: "panel.carve".into(),
    };
    let compiled = compile(&drawing, &opts).0.expect("panel compiles");
    let program = Program {
        trajectory: &compiled.trajectory,
        meta: &compiled.meta,
        cuts: &compiled.cut_meta,
    };
    let options = Options {
        name: "panel".into(),
        ..Options::default()
    };
    let mut group = c.benchmark_group("dialects_panel");
    group.sample_size(10);
    for d in Dialect::ALL {
        let bytes: usize = d
            .write(&program, &options)
            .expect("panel writes")
            .iter()
            .map(|f| f.text.len())
            .sum();
        eprintln!("{}: {bytes} bytes", d.name());
        group.bench_function(d.name(), |b| {
            b.iter(|| black_box(d.write(black_box(&program), &options).expect("writes")))
        });
    }
    group.finish();
}

fn numbers(c: &mut Criterion) {
    // Angles in [-3, 3) rad from a fixed linear congruential sequence.
    let mut state = 12_345u64;
    let xs: Vec<f64> = (0..1_000_000)
        .map(|_| {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 6.0
        })
        .collect();
    let mut group = c.benchmark_group("numbers_1m");
    group.sample_size(20);
    group.bench_function("push_fixed_bytes", |b| {
        let mut out = Vec::with_capacity(14 * xs.len());
        b.iter(|| {
            out.clear();
            for &x in &xs {
                push_fixed_bytes(&mut out, x, 9);
            }
            black_box(out.len())
        })
    });
    group.bench_function("push_fixed (String)", |b| {
        let mut out = String::with_capacity(14 * xs.len());
        b.iter(|| {
            out.clear();
            for &x in &xs {
                push_fixed(&mut out, x, 9);
            }
            black_box(out.len())
        })
    });
    group.finish();
}

criterion_group!(benches, numbers, dialects);
criterion_main!(benches);
