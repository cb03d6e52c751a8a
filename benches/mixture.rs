//! Learning speed of the mixture: the fit on a 124 x 120 data set shaped like the ProMP
//! weight vectors of the shipped demonstrations (fixture
//! `tests/fixtures/bgmm/promp_like_n124_d120.json`), started from the family labels and
//! from seeded k-means (sklearn's default `init_params="kmeans"`), in wall time and in
//! process CPU time.
//!
//! Run: `cargo bench --bench mixture`. scikit-learn's figure for the same data and starts
//! comes from `python3 scripts/bgmm_timing.py`; both are in `docs/performance.md`.

use std::hint::black_box;
use std::time::Duration;

use carvec::mixture::{BayesianGaussianMixture, BgmmParams};
use criterion::measurement::{Measurement, ValueFormatter};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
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

/// Process CPU time (`CLOCK_PROCESS_CPUTIME_ID`): on a shared, loaded machine wall time
/// mostly measures the other processes; CPU time measures the work.
struct CpuTime;

fn cpu_now() -> Duration {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime only writes the timespec we pass.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    assert_eq!(rc, 0, "clock_gettime(CLOCK_PROCESS_CPUTIME_ID) failed");
    Duration::new(ts.tv_sec as u64, ts.tv_nsec as u32)
}

struct CpuFormatter;

impl ValueFormatter for CpuFormatter {
    fn scale_values(&self, typical: f64, values: &mut [f64]) -> &'static str {
        let (div, unit) = if typical < 1e3 {
            (1.0, "ns (cpu)")
        } else if typical < 1e6 {
            (1e3, "µs (cpu)")
        } else if typical < 1e9 {
            (1e6, "ms (cpu)")
        } else {
            (1e9, "s (cpu)")
        };
        for v in values.iter_mut() {
            *v /= div;
        }
        unit
    }
    fn scale_throughputs(&self, _: f64, _: &Throughput, _: &mut [f64]) -> &'static str {
        "ns (cpu)"
    }
    fn scale_for_machines(&self, _: &mut [f64]) -> &'static str {
        "ns"
    }
}

impl Measurement for CpuTime {
    type Intermediate = Duration;
    type Value = Duration;
    fn start(&self) -> Duration {
        cpu_now()
    }
    fn end(&self, start: Duration) -> Duration {
        cpu_now().saturating_sub(start)
    }
    fn add(&self, a: &Duration, b: &Duration) -> Duration {
        *a + *b
    }
    fn zero(&self) -> Duration {
        Duration::ZERO
    }
    fn to_f64(&self, v: &Duration) -> f64 {
        v.as_nanos() as f64
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        &CpuFormatter
    }
}

fn fits<M: Measurement>(c: &mut Criterion<M>, group: &str) {
    let (x, labels) = fixture();
    let mut g = c.benchmark_group(group);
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

fn wall(c: &mut Criterion) {
    fits(c, "bgmm_fit_124x120");
}

fn cpu(c: &mut Criterion<CpuTime>) {
    fits(c, "bgmm_fit_124x120_cpu");
}

criterion_group!(wall_time, wall);
criterion_group! {
    name = cpu_time;
    config = Criterion::default().with_measurement(CpuTime);
    targets = cpu
}
criterion_main!(wall_time, cpu_time);
