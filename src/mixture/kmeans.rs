//! k-means with greedy k-means++ seeding and Lloyd iterations, the default way the
//! mixture is initialised when no labels are given.
//!
//! It follows scikit-learn's `KMeans(n_init=1)` (greedy k-means++ with
//! `2 + floor(ln k)` local trials, Lloyd iterations until the labels stop changing or the
//! squared centre shift falls below `1e-4` times the mean per-feature variance, at most
//! 300 iterations, empty clusters moved to the samples farthest from their centres), but
//! draws its random numbers from a seeded ChaCha8 stream, not numpy's Mersenne Twister:
//! bit parity with scikit-learn's k-means initialisation is not claimed. (Parity of the
//! mixture itself is tested from given labels.)

use nalgebra::{DMatrix, DVector};
use rand::Rng;

/// The result of [`kmeans`].
#[derive(Clone, Debug, PartialEq)]
pub struct KMeans {
    /// Cluster centres.
    pub centers: Vec<DVector<f64>>,
    /// The index of the nearest centre for every sample.
    pub labels: Vec<usize>,
    /// Sum of squared distances of the samples to their nearest centre.
    pub inertia: f64,
    /// Lloyd iterations run.
    pub n_iter: usize,
}

/// Maximum Lloyd iterations (sklearn's `KMeans.max_iter`).
pub const MAX_ITER: usize = 300;
/// Relative tolerance on the centre shift (sklearn's `KMeans.tol`).
pub const TOL: f64 = 1e-4;

fn sq_dist_row(x: &DMatrix<f64>, r: usize, c: &DVector<f64>) -> f64 {
    let mut s = 0.0;
    for j in 0..x.ncols() {
        let v = x[(r, j)] - c[j];
        s += v * v;
    }
    s
}

fn sq_dist_rows(x: &DMatrix<f64>, a: usize, b: usize) -> f64 {
    let mut s = 0.0;
    for j in 0..x.ncols() {
        let v = x[(a, j)] - x[(b, j)];
        s += v * v;
    }
    s
}

/// Greedy k-means++ seeding: the indices of `k` samples of `x` (rows) chosen as centres.
///
/// The first centre is uniform; each next one is the best (lowest potential) of
/// `2 + floor(ln k)` candidates drawn with probability proportional to the squared
/// distance to the nearest centre so far. Requires `1 <= k <= x.nrows()`.
pub fn kmeans_plusplus_indices<R: Rng>(x: &DMatrix<f64>, k: usize, rng: &mut R) -> Vec<usize> {
    let n = x.nrows();
    assert!(k >= 1 && k <= n, "k-means++ needs 1 <= k <= n_samples");
    let n_local_trials = 2 + (k as f64).ln().floor() as usize;
    let first = rng.random_range(0..n);
    let mut indices = vec![first];
    let mut closest: Vec<f64> = (0..n).map(|r| sq_dist_rows(x, r, first)).collect();
    let mut pot: f64 = closest.iter().sum();
    while indices.len() < k {
        let mut cumsum = Vec::with_capacity(n);
        let mut acc = 0.0;
        for &d in &closest {
            acc += d;
            cumsum.push(acc);
        }
        let mut best: Option<(f64, usize, Vec<f64>)> = None;
        for _ in 0..n_local_trials {
            let target = rng.random::<f64>() * pot;
            let cand = cumsum.partition_point(|&c| c < target).min(n - 1);
            let dists: Vec<f64> = (0..n)
                .map(|r| closest[r].min(sq_dist_rows(x, r, cand)))
                .collect();
            let p: f64 = dists.iter().sum();
            if best.as_ref().is_none_or(|(bp, _, _)| p < *bp) {
                best = Some((p, cand, dists));
            }
        }
        let (p, cand, dists) = best.expect("at least two local trials");
        pot = p;
        closest = dists;
        indices.push(cand);
    }
    indices
}

/// Nearest centre and squared distance for every sample.
fn assign(x: &DMatrix<f64>, centers: &[DVector<f64>]) -> (Vec<usize>, Vec<f64>) {
    (0..x.nrows())
        .map(|r| {
            let mut best = (0, f64::INFINITY);
            for (j, c) in centers.iter().enumerate() {
                let d = sq_dist_row(x, r, c);
                if d < best.1 {
                    best = (j, d);
                }
            }
            best
        })
        .unzip()
}

/// k-means of the rows of `x` into `k` clusters: k-means++ seeding from `rng`, then
/// Lloyd iterations. Deterministic for a given generator state. Requires
/// `1 <= k <= x.nrows()` and finite data (the mixture checks both before calling).
pub fn kmeans<R: Rng>(x: &DMatrix<f64>, k: usize, rng: &mut R) -> KMeans {
    let (n, d) = x.shape();
    let mut centers: Vec<DVector<f64>> = kmeans_plusplus_indices(x, k, rng)
        .into_iter()
        .map(|i| x.row(i).transpose())
        .collect();
    let mean_var = x.column_iter().map(|c| c.variance()).sum::<f64>() / d as f64;
    let tol = TOL * mean_var;
    let (mut labels, mut dists) = assign(x, &centers);
    let mut n_iter = 0;
    while n_iter < MAX_ITER {
        n_iter += 1;
        let mut sums = vec![DVector::<f64>::zeros(d); k];
        let mut counts = vec![0usize; k];
        for r in 0..n {
            sums[labels[r]] += x.row(r).transpose();
            counts[labels[r]] += 1;
        }
        // Empty clusters take the samples farthest from their centres.
        let mut far: Vec<usize> = (0..n).collect();
        far.sort_by(|&a, &b| dists[b].total_cmp(&dists[a]).then(a.cmp(&b)));
        let mut far = far.into_iter();
        let mut new_centers = Vec::with_capacity(k);
        for j in 0..k {
            if counts[j] > 0 {
                new_centers.push(&sums[j] / counts[j] as f64);
            } else {
                let r = far.next().unwrap_or(0);
                new_centers.push(x.row(r).transpose());
            }
        }
        let shift: f64 = centers
            .iter()
            .zip(&new_centers)
            .map(|(a, b)| (a - b).norm_squared())
            .sum();
        centers = new_centers;
        let (new_labels, new_dists) = assign(x, &centers);
        let unchanged = new_labels == labels;
        labels = new_labels;
        dists = new_dists;
        if unchanged || shift <= tol {
            break;
        }
    }
    let inertia = dists.iter().sum();
    KMeans {
        centers,
        labels,
        inertia,
        n_iter,
    }
}
