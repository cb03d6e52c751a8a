//! Reading and preparing the shipped synthetic demonstrations (124 files, 50 Hz):
//! the first two stages of `carvec learn`.
//!
//! Run: `cargo bench --bench demos_prepare`

use carvec::demos::{load_dir, prepare, LoadOptions, PrepareParams};
use carvec::promp::{regression::DEFAULT_LAMBDA, Basis};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::path::Path;

fn bench(c: &mut Criterion) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("stdlib/demos/synthetic");
    let opts = LoadOptions::default();
    c.bench_function("read shipped demonstrations", |b| {
        b.iter(|| black_box(load_dir(&dir, &opts).unwrap()))
    });
    let set = load_dir(&dir, &opts).unwrap();
    let params = PrepareParams::default();
    c.bench_function("prepare shipped demonstrations", |b| {
        b.iter(|| black_box(prepare(&set, &params, false).unwrap()))
    });
    let prep = prepare(&set, &params, false).unwrap();
    let basis = Basis::default();
    c.bench_function("ridge weights of shipped demonstrations", |b| {
        b.iter(|| black_box(prep.weights(&basis, DEFAULT_LAMBDA).unwrap()))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
