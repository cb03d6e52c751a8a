//! Learning the shipped synthetic demonstration set end to end (`carvec learn`'s work:
//! reading the CSV files, preparation, regression, mixture, scoring), and the two halves
//! separately.

use carvec::demos::io::{load_dir, LoadOptions};
use carvec::library::builtin::BUILTIN_DEMOS;
use carvec::library::learn::{learn, LearnOptions};
use criterion::{criterion_group, criterion_main, Criterion};
use std::path::Path;

fn bench(c: &mut Criterion) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(BUILTIN_DEMOS);
    let opts = LearnOptions::default();
    let mut g = c.benchmark_group("learn_shipped_set");
    g.sample_size(10);
    g.bench_function("read_and_learn", |b| {
        b.iter(|| {
            let set = load_dir(&dir, &LoadOptions::default()).unwrap();
            learn(&set, &opts, &mut |_| {}).unwrap()
        })
    });
    g.bench_function("read_csv_only", |b| {
        b.iter(|| load_dir(&dir, &LoadOptions::default()).unwrap())
    });
    let set = load_dir(&dir, &LoadOptions::default()).unwrap();
    g.bench_function("learn_only", |b| {
        b.iter(|| learn(&set, &opts, &mut |_| {}).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
