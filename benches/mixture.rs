//! Learning speed of the mixture: the fit on a 124 x 120 data set shaped like the ProMP
//! weight vectors of the shipped demonstrations (fixture
//! `tests/fixtures/bgmm/promp_like_n124_d120.json`), started from the family labels and
//! from seeded k-means (sklearn's default `init_params="kmeans"`).
//!
//! Run: `cargo bench --bench mixture`. scikit-learn's figure for the same data and starts
//! comes from `python3 scripts/bgmm_timing.py`; both are in `docs/performance.md`.

use std::hint::black_box;

use carvec::mixture::{BayesianGaussianMixture, BgmmParams};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::DMatrix;
use serde_json::Value;

fn fixture() -> (DMatrix<f64>, Vec<usize>) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/bgmm/promp_like_n124_d120.json"
    );
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let rows: Vec<Vec<f64>> = doc["X"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect()
        })
        .collect();
    let x = DMatrix::from_fn(rows.len(), rows[0].len(), |r, c| rows[r][c]);
    let labels = doc["init_labels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap() as usize)
        .collect();
    (x, labels)
}

fn bench(c: &mut Criterion) {
    let (x, labels) = fixture();
    let mut g = c.benchmark_group("bgmm_fit_124x120");
    let p4 = BgmmParams::with_components(4);
    g.bench_function("from_labels_k4", |b| {
        b.iter(|| BayesianGaussianMixture::fit_from_labels(black_box(&x), &labels, &p4).unwrap())
    });
    g.bench_function("kmeans_k4", |b| {
        b.iter(|| BayesianGaussianMixture::fit(black_box(&x), &p4).unwrap())
    });
    let p10 = BgmmParams::with_components(10);
    g.bench_function("kmeans_k10", |b| {
        b.iter(|| BayesianGaussianMixture::fit(black_box(&x), &p10).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
