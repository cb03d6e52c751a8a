//! Trajectories from weights: the state at any phase, its distribution under
//! `N(mu, Sigma)`, and the conversion between state vectors and poses.
//!
//! For a weight vector `w`, `y(z) = Phi(z) w`; for `w ~ N(mu, Sigma)`, `y(z)` is Gaussian
//! with mean `Phi(z) mu` and covariance `Phi(z) Sigma Phi(z)^T + Sigma_y`. Because `Phi(z)`
//! is block-diagonal, entry `(d, e)` of that covariance is `phi^T Sigma_de phi` with
//! `Sigma_de` the `L x L` block of DoFs `d` and `e`; nothing of size `D x LD` is formed.
//!
//! State layout ([`STATE_LAYOUT`]): `[px, py, pz, rx, ry, rz]`, the position of the tool
//! centre point (m) and the study's half-angle quaternion logarithm of its orientation
//! (see [`super::quat`]), both in the cut's local frame.

use super::{quat, Basis};
use nalgebra::{DMatrix, DVector, Isometry3, Translation3, Vector3};

/// Names of the six state dimensions, in order.
pub const STATE_LAYOUT: [&str; 6] = ["px", "py", "pz", "rx", "ry", "rz"];

/// A basis and a number of DoFs: maps weights to states.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// The basis (`L` functions per DoF).
    pub basis: Basis,
    /// Number of DoFs `D`.
    pub dofs: usize,
}

impl Trajectory {
    /// A trajectory model with `dofs` DoFs on `basis`.
    pub fn new(basis: Basis, dofs: usize) -> Self {
        Trajectory { basis, dofs }
    }

    /// Length of a weight vector, `L * D`.
    pub fn weight_len(&self) -> usize {
        self.basis.len() * self.dofs
    }

    /// The state `Phi(z) w` (length `D`).
    pub fn state(&self, w: &DVector<f64>, z: f64) -> DVector<f64> {
        let phi = self.basis.eval(z);
        self.state_with(w, &phi)
    }

    /// The state for a precomputed basis row `phi = phi(z)`.
    pub fn state_with(&self, w: &DVector<f64>, phi: &DVector<f64>) -> DVector<f64> {
        let l = self.basis.len();
        assert_eq!(w.len(), l * self.dofs, "weight vector length");
        DVector::from_fn(self.dofs, |d, _| phi.dot(&w.rows(d * l, l)))
    }

    /// The states at many phases as a `T x D` matrix: `Phi W` with `W` the `L x D`
    /// reshaping of `w` (one matrix product).
    pub fn states(&self, w: &DVector<f64>, phases: &[f64]) -> DMatrix<f64> {
        let l = self.basis.len();
        let wm = DMatrix::from_column_slice(l, self.dofs, w.as_slice());
        self.basis.matrix(phases) * wm
    }

    /// The states for a precomputed `T x L` basis matrix (`Basis::matrix` of the output
    /// phases, computed once per sample count), as a `T x D` matrix.
    pub fn states_from_matrix(&self, phi: &DMatrix<f64>, w: &DVector<f64>) -> DMatrix<f64> {
        let l = self.basis.len();
        let wm = nalgebra::DMatrixView::from_slice(w.as_slice(), l, self.dofs);
        phi * wm
    }

    /// Standard deviation of every DoF at many phases (`T x D`): the square roots of the
    /// diagonal of `Phi(z) cov Phi(z)^T + Sigma_y`. For a conditioned component this does
    /// not depend on the drawing (`Sigma+` does not), so it can be computed once per
    /// component, sample count and output phases.
    pub fn std_path(&self, cov: &DMatrix<f64>, sigma_y: &[f64], phases: &[f64]) -> DMatrix<f64> {
        let l = self.basis.len();
        let phi = self.basis.matrix(phases); // T x L
        let mut out = DMatrix::zeros(phases.len(), self.dofs);
        for d in 0..self.dofs {
            let block = cov.view((d * l, d * l), (l, l));
            let ps = &phi * block; // T x L
            for t in 0..phases.len() {
                let v = ps.row(t).dot(&phi.row(t)) + sigma_y.get(d).copied().unwrap_or(0.0);
                out[(t, d)] = v.max(0.0).sqrt();
            }
        }
        out
    }

    /// Mean and covariance of the state at phase `z` under `N(mean, cov)` of the weights,
    /// plus the state noise `sigma_y` (per-DoF variances, added on the diagonal).
    pub fn distribution(
        &self,
        mean: &DVector<f64>,
        cov: &DMatrix<f64>,
        sigma_y: &[f64],
        z: f64,
    ) -> (DVector<f64>, DMatrix<f64>) {
        let l = self.basis.len();
        let phi = self.basis.eval(z);
        let m = self.state_with(mean, &phi);
        let mut c = DMatrix::zeros(self.dofs, self.dofs);
        for d in 0..self.dofs {
            for e in 0..=d {
                let block = cov.view((d * l, e * l), (l, l));
                let v = phi.dot(&(block * &phi));
                c[(d, e)] = v;
                c[(e, d)] = v;
            }
            c[(d, d)] += sigma_y.get(d).copied().unwrap_or(0.0);
        }
        (m, c)
    }
}

impl Trajectory {
    /// The cut start and end phases of a trajectory (e.g. a component's mean, giving the
    /// `z_s_k`, `z_e_k` that drawn cuts are embedded into): where its height `pz` (DoF 2;
    /// 0 is the wood surface in the local frame) first crosses below zero, and where it
    /// last comes back up. Evaluated at `samples` evenly spaced phases with the crossings
    /// interpolated linearly; `None` if it never goes below the surface and back.
    ///
    /// For a library learned from prepared demonstrations, prefer the aligned mean cut
    /// phases ([`crate::demos::Prepared::cut_start`], `cut_end`): every demonstration's
    /// cut lies exactly there, so every component's does. The zero crossing of a mean
    /// trajectory is ill-defined when carvers skim the surface before entering (the
    /// synthetic set's mean height hovers within 0.03 mm of zero for 6% of the phase) and
    /// then lands early, which misplaces the drawn observations (see
    /// `docs/skills/promp.md`, "Measured").
    pub fn cut_phases(&self, w: &DVector<f64>, samples: usize) -> Option<(f64, f64)> {
        let zs = super::basis::even_phases(samples.max(2));
        let states = self.states(w, &zs);
        let pz: Vec<f64> = (0..zs.len()).map(|t| states[(t, 2)]).collect();
        let cross = |i: usize| {
            let (a, b) = (pz[i - 1], pz[i]);
            zs[i - 1] + (zs[i] - zs[i - 1]) * (a / (a - b))
        };
        let s = (1..pz.len()).find(|&i| pz[i - 1] >= 0.0 && pz[i] < 0.0)?;
        let e = (s + 1..pz.len())
            .rev()
            .find(|&i| pz[i - 1] < 0.0 && pz[i] >= 0.0)?;
        Some((cross(s), cross(e)))
    }
}

/// The pose of a state `[p, log q]` (first six entries): translation `p`, rotation
/// `exp(log q)`.
pub fn state_to_pose(y: &[f64]) -> Isometry3<f64> {
    let r = quat::exp(&Vector3::new(y[3], y[4], y[5]));
    Isometry3::from_parts(Translation3::new(y[0], y[1], y[2]), r)
}

/// The state `[p, log q]` of a pose (study's log, flipped into `s >= 0`).
pub fn pose_to_state(pose: &Isometry3<f64>) -> [f64; 6] {
    let p = pose.translation.vector;
    let r = quat::log(&pose.rotation);
    [p.x, p.y, p.z, r.x, r.y, r.z]
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    #[test]
    fn distribution_matches_dense_block_diagonal() {
        let basis = Basis::new(4, 0.05);
        let traj = Trajectory::new(basis.clone(), 3);
        let n = traj.weight_len();
        let a = DMatrix::from_fn(n, n, |i, j| ((i * 7 + j * 3) % 11) as f64 * 0.1 - 0.4);
        let cov = &a * a.transpose() + DMatrix::identity(n, n) * 0.1;
        let mean = DVector::from_fn(n, |i, _| (i as f64 * 0.37).sin());
        let z = 0.31;
        let phi = basis.eval(z);
        let mut big = DMatrix::zeros(3, n);
        for d in 0..3 {
            for l in 0..4 {
                big[(d, d * 4 + l)] = phi[l];
            }
        }
        let (m, c) = traj.distribution(&mean, &cov, &[0.01, 0.02, 0.03], z);
        assert!((m - &big * &mean).amax() < 1e-12);
        let dense = &big * &cov * big.transpose()
            + DMatrix::from_diagonal(&DVector::from_vec(vec![0.01, 0.02, 0.03]));
        assert!((&c - dense).amax() < 1e-12);
        let std = traj.std_path(&cov, &[0.01, 0.02, 0.03], &[z]);
        for d in 0..3 {
            assert!((std[(0, d)] - c[(d, d)].sqrt()).abs() < 1e-12);
        }
        let states = traj.states(&mean, &[z, 0.9]);
        assert!((states.row(0).transpose() - traj.state(&mean, z)).amax() < 1e-12);
    }

    #[test]
    fn cut_phases_of_a_dip() {
        let basis = Basis::default();
        let traj = Trajectory::new(basis.clone(), 3);
        let zs = crate::promp::basis::even_phases(300);
        // pz = (z - 0.3)(z - 0.7): below zero exactly between 0.3 and 0.7
        let states = DMatrix::from_fn(300, 3, |t, d| {
            if d == 2 {
                (zs[t] - 0.3) * (zs[t] - 0.7)
            } else {
                0.0
            }
        });
        let w = crate::promp::Ridge::new(&basis, &zs, 1e-9)
            .unwrap()
            .fit(&states);
        let (s, e) = traj.cut_phases(&w, 1000).unwrap();
        assert!((s - 0.3).abs() < 1e-3 && (e - 0.7).abs() < 1e-3, "{s} {e}");
        assert!(traj.cut_phases(&DVector::zeros(60), 100).is_none());
    }

    #[test]
    fn pose_state_round_trip() {
        let pose = Isometry3::from_parts(
            Translation3::new(0.01, -0.02, 0.003),
            UnitQuaternion::from_euler_angles(2.5, 0.3, -1.0),
        );
        let back = state_to_pose(&pose_to_state(&pose));
        assert!((back.translation.vector - pose.translation.vector).norm() < 1e-15);
        assert!(back.rotation.angle_to(&pose.rotation) < 1e-12);
    }
}
