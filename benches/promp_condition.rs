//! Per-cut cost of the skill stage with precomputed gains: recognition over all
//! components (exact joint log-likelihood and posterior), conditioning of the winner and
//! sampling its mean path. D = 6, L = 20, m = 50, four components, 200 output samples.
//!
//! Run: `cargo bench --bench promp_condition`

use carvec::promp::{Basis, Gaussian, Observed, Precomputed, Trajectory};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;

fn component(traj: &Trajectory, rng: &mut ChaCha8Rng) -> Gaussian {
    let p = traj.weight_len();
    let a = DMatrix::from_fn(p, p, |_, _| rng.random_range(-1.0..1.0) * 1e-3);
    Gaussian {
        mean: DVector::from_fn(p, |_, _| rng.random_range(-0.03..0.03)),
        cov: &a * a.transpose() + DMatrix::identity(p, p) * 1e-6,
    }
}

fn bench(c: &mut Criterion) {
    let traj = Trajectory::new(Basis::default(), 6);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let m = 50;
    let pre: Vec<(f64, Precomputed)> = (0..4)
        .map(|k| {
            let g = component(&traj, &mut rng);
            let obs = Observed::drawn(0.3 + 0.02 * k as f64, 0.7, m, 5e-4);
            (0.25f64.ln(), Precomputed::new(&traj, &g, &obs).unwrap())
        })
        .collect();
    let out_phi = traj.basis.matrix(&carvec::promp::basis::even_phases(200));
    let values: Vec<f64> = (0..2 * m).map(|_| rng.random_range(-0.03..0.03)).collect();
    c.bench_function(
        "cut: recognise 4 components + condition + sample 200",
        |b| {
            b.iter(|| {
                let evs: Vec<_> = pre
                    .iter()
                    .map(|(_, p)| p.evidence(black_box(&values)).unwrap())
                    .collect();
                let lls: Vec<f64> = evs
                    .iter()
                    .zip(&pre)
                    .map(|(e, (lw, _))| lw + e.log_likelihood)
                    .collect();
                let max = lls.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
                let lse = max + lls.iter().map(|l| (l - max).exp()).sum::<f64>().ln();
                let (k, _) = lls
                    .iter()
                    .enumerate()
                    .max_by(|a, b| a.1.total_cmp(b.1))
                    .unwrap();
                let mean = pre[k].1.posterior_mean_from(&evs[k]);
                let path = traj.states_from_matrix(&out_phi, &mean);
                black_box((lse, path))
            })
        },
    );
    c.bench_function("part: recognise 4 components", |b| {
        b.iter(|| {
            let s: f64 = pre
                .iter()
                .map(|(lw, p)| lw + p.log_likelihood(black_box(&values)).unwrap())
                .sum();
            black_box(s)
        })
    });
    c.bench_function("part: condition one component", |b| {
        b.iter(|| black_box(pre[0].1.posterior_mean(black_box(&values)).unwrap()))
    });
    let mean = pre[0].1.posterior_mean(&values).unwrap();
    c.bench_function("part: sample 200 states", |b| {
        b.iter(|| black_box(traj.states_from_matrix(&out_phi, black_box(&mean))))
    });
    c.bench_function("precompute one component (m = 50)", |b| {
        let g = component(&traj, &mut rng);
        let obs = Observed::drawn(0.3, 0.7, m, 5e-4);
        b.iter(|| black_box(Precomputed::new(&traj, &g, &obs).unwrap()))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
