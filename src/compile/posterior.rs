//! A cut's path from any weight vector, and paths drawn from the cut's conditioned
//! posterior (`carvec explain --samples`, `docs/simulation.md`, "Uncertainty").
//!
//! A cut's nominal path is its posterior mean weights `mu+` turned into poses
//! ([`posed`]): the states `Phi(z) w` at the fixed path phases, each made a pose in the
//! cut's local frame, lowered by the local `plane_offset`, turned by `tool_tilt` about
//! the tool's x-axis, placed on the workpiece in the robot base frame, and lowered by a
//! solved offset (a `depth=` or `width=` target). A [`Placement`] holds those
//! adjustments, so a drawn weight vector becomes a path in exactly the same way
//! ([`crate::compile::adapt::AdaptedCut::path_with`]), at the same times: the spread of
//! the drawn paths is the spread of the weights, nothing else.
//!
//! Draws are `w = mu+ + A u`, `u` standard normal and `A = V sqrt(Lambda)` from the
//! eigendecomposition of the posterior covariance `Sigma+ = V Lambda V^T` (conditioning
//! makes `Sigma+` nearly singular in the observed directions, where a Cholesky factor
//! can fail; eigenvalues a rounding below zero count as zero), so `A A^T = Sigma+`.
//! The state noise `Sigma_y` is not added: it is independent at every phase, a jitter
//! around a path rather than a path. Draw `j` of the cut with drawing index `i` takes its
//! normals from ChaCha8 stream `2^32 i + j` of the seed ([`draw_rng`]): the same numbers
//! on every run, for any thread count and whatever the number of draws (draw `j` is the
//! same in 10 draws as in 100).

use crate::motion::Pose;
use crate::promp::state_to_pose;
use crate::skills::SkillModel;
use nalgebra::{DMatrix, DMatrixView, DVector, Isometry3, SymmetricEigen, UnitQuaternion};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// How a cut's states become poses in the robot base frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Placement {
    /// The cut's local frame in the robot base frame.
    pub place: Isometry3<f64>,
    /// `tool_tilt` as a rotation applied on the right of each local pose.
    pub tilt: UnitQuaternion<f64>,
    /// Added to every local height before placing (the cut's `plane_offset`; 0 for a
    /// cut with a `depth=` or `width=` target).
    pub local_offset: f64,
    /// Added to every placed height (the offset solved for a target; 0 otherwise). The
    /// cut's frame is level, so this too moves the path along the board's normal.
    pub world_offset: f64,
}

/// The poses of weights `w` at the path phases ([`crate::skills::path_phases`]) under
/// `placement`, consecutive quaternions kept in one hemisphere, and each pose's depth
/// below the board's surface (m, positive = below).
pub fn posed(model: &SkillModel, w: &DVector<f64>, placement: &Placement) -> (Vec<Pose>, Vec<f64>) {
    let l = model.trajectory.basis.len();
    let wm = DMatrixView::from_slice(w.as_slice(), l, model.trajectory.dofs);
    let states = model.path_basis() * wm; // (PATH_INTERVALS + 1) x D
    let n = states.nrows();
    let mut below = Vec::with_capacity(n);
    let mut poses = Vec::with_capacity(n);
    let mut last_q: Option<UnitQuaternion<f64>> = None;
    // A library's state may have fewer than the six pose dimensions (zeros then).
    let mut y = [0.0; 6];
    let used = model.trajectory.dofs.min(6);
    for i in 0..n {
        for (d, v) in y.iter_mut().enumerate().take(used) {
            *v = states[(i, d)];
        }
        let mut local = state_to_pose(&y);
        local.translation.z += placement.local_offset;
        local.rotation *= placement.tilt;
        below.push(-local.translation.z - placement.world_offset);
        let world = placement.place * local;
        let mut q = world.rotation;
        // Keep consecutive quaternions in one hemisphere (no sign flips in the output).
        if let Some(prev) = last_q {
            if prev.coords.dot(&q.coords) < 0.0 {
                q = UnitQuaternion::new_unchecked(-q.into_inner());
            }
        }
        last_q = Some(q);
        let mut position = world.translation.vector;
        position.z += placement.world_offset;
        poses.push(Pose::new(position, q));
    }
    (poses, below)
}

/// The random numbers of draw `draw` of the cut with drawing index `cut`: ChaCha8
/// stream `2^32 cut + draw` of `seed`.
pub fn draw_rng(seed: u64, cut: usize, draw: usize) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(((cut as u64) << 32) | (draw as u64 & 0xffff_ffff));
    rng
}

/// Draws weight vectors from a Gaussian `N(mean, cov)` with a positive semi-definite
/// `cov`.
#[derive(Debug, Clone)]
pub struct WeightSampler {
    /// `A` with `A A^T = cov` (`P x P`).
    factor: DMatrix<f64>,
}

impl WeightSampler {
    /// The sampler of covariance `cov` (symmetric, positive semi-definite up to
    /// rounding).
    pub fn new(cov: &DMatrix<f64>) -> WeightSampler {
        let eig = SymmetricEigen::new(cov.clone());
        let mut factor = eig.eigenvectors;
        for (j, lambda) in eig.eigenvalues.iter().enumerate() {
            let s = lambda.max(0.0).sqrt();
            factor.column_mut(j).scale_mut(s);
        }
        WeightSampler { factor }
    }

    /// `A A^T`: the covariance the draws have (equal to the one given up to rounding,
    /// with its rounding-negative eigenvalues set to zero).
    pub fn covariance(&self) -> DMatrix<f64> {
        &self.factor * self.factor.transpose()
    }

    /// One draw around `mean` from `rng`'s standard normals (`P` of them, in order).
    pub fn draw(&self, mean: &DVector<f64>, rng: &mut ChaCha8Rng) -> DVector<f64> {
        let u = DVector::from_fn(self.factor.ncols(), |_, _| StandardNormal.sample(rng));
        let mut w = mean.clone();
        w.gemv(1.0, &self.factor, &u, 1.0);
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sample covariance of many draws is the covariance asked for, also for a
    /// singular one (where a Cholesky factor fails), and draws depend only on the seed,
    /// the cut and the draw's number.
    #[test]
    fn draws_have_the_asked_mean_and_covariance() {
        let a = DMatrix::from_fn(4, 3, |i, j| ((i * 3 + j * 5) % 7) as f64 * 0.1 - 0.3);
        let cov = &a * a.transpose(); // rank 3 of 4
        assert!(cov
            .clone()
            .cholesky()
            .is_none_or(|c| c.l().diagonal().min() < 1e-7));
        let mean = DVector::from_vec(vec![1.0, -2.0, 0.5, 0.0]);
        let s = WeightSampler::new(&cov);
        assert!((s.covariance() - &cov).amax() < 1e-12);
        let n = 40_000;
        let draws: Vec<DVector<f64>> = (0..n)
            .map(|j| s.draw(&mean, &mut draw_rng(3, 1, j)))
            .collect();
        let m = draws.iter().sum::<DVector<f64>>() / n as f64;
        let c = draws
            .iter()
            .map(|w| (w - &m) * (w - &m).transpose())
            .sum::<DMatrix<f64>>()
            / (n - 1) as f64;
        let scale = cov.amax();
        assert!(
            (&m - &mean).amax() < 4.0 * scale.sqrt() / (n as f64).sqrt(),
            "{m}"
        );
        assert!((&c - &cov).amax() < 0.03 * scale, "{c} vs {cov}");
        assert_eq!(s.draw(&mean, &mut draw_rng(3, 1, 7)), draws[7]);
        assert_ne!(s.draw(&mean, &mut draw_rng(4, 1, 7)), draws[7]);
        assert_ne!(s.draw(&mean, &mut draw_rng(3, 2, 7)), draws[7]);
    }

    /// The oracle: the tool centre points of many paths drawn for a cut (a `width=` arc
    /// with a `tool_tilt`, so with a solved offset), at one phase, have the mean and the
    /// covariance the posterior predicts there, `Phi mu+` and `Phi Sigma+ Phi^T`, placed
    /// on the board as the cut is.
    #[test]
    fn drawn_paths_spread_as_the_posterior_predicts() {
        use crate::compile::adapt::adapt_cut;
        use crate::eval::evaluate_source;
        use crate::library::builtin::builtin_model;
        use nalgebra::{Matrix3, Vector3};
        let src = "units mm\nworkpiece surface_z=-18.2 origin=(420, -100) heading=30deg\n\
                   cut arc center (40, 10) radius 22 from 180deg to 90deg cw with width=8, \
                   tool_tilt=3deg\n";
        let d = evaluate_source("t.carve", src, None)
            .drawing
            .expect("evaluates");
        let model = builtin_model();
        let a = adapt_cut(&d.cuts[0], 0, &d.settings, model).expect("adapts");
        assert!(a.placement.world_offset != 0.0 && a.placement.local_offset == 0.0);
        let cov = a.conditioning.posterior_cov();
        let sampler = WeightSampler::new(cov);
        let (i, z) = (50, 0.5);
        let (m, c) = model.trajectory.distribution(&a.weights, cov, &[], z);
        let p = &a.placement;
        let r = p.place.rotation.to_rotation_matrix().into_inner();
        let local = Vector3::new(m[0], m[1], m[2] + p.local_offset);
        let want_mean = p.place * nalgebra::Point3::from(local) + Vector3::z() * p.world_offset;
        let want_cov: Matrix3<f64> = r * c.fixed_view::<3, 3>(0, 0) * r.transpose();
        // Not a trivial spread: the depth wavers by a tenth of a millimetre or more.
        assert!(want_cov[(2, 2)].sqrt() > 1e-4, "{want_cov}");
        let n = 20_000;
        let at: Vec<Vector3<f64>> = (0..n)
            .map(|j| {
                let w = sampler.draw(&a.weights, &mut draw_rng(9, 0, j));
                a.path_with(model, &w).poses[i].position
            })
            .collect();
        let mean = at.iter().sum::<Vector3<f64>>() / n as f64;
        let got_cov = at
            .iter()
            .map(|x| (x - mean) * (x - mean).transpose())
            .sum::<Matrix3<f64>>()
            / (n - 1) as f64;
        for k in 0..3 {
            let se = (want_cov[(k, k)] / n as f64).sqrt();
            assert!(
                (mean[k] - want_mean[k]).abs() < 4.5 * se,
                "mean {k}: {} vs {} (se {se})",
                mean[k],
                want_mean[k]
            );
            for l in 0..3 {
                let scale = (want_cov[(k, k)] * want_cov[(l, l)]).sqrt();
                assert!(
                    (got_cov[(k, l)] - want_cov[(k, l)]).abs() < 0.05 * scale,
                    "cov ({k}, {l}): {got_cov} vs {want_cov}"
                );
            }
        }
    }
}
