//! Sensor noise on recorded poses: independent Gaussian noise on each position
//! coordinate and a small random rotation (Gaussian rotation vector) applied in the base
//! frame, per recorded sample. DESIGN.md's estimate: about 0.1 mm and 0.1 degree.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::Rng;
use rand_distr::{Distribution, Normal};
use serde::Serialize;

/// Standard deviations of the pose noise.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SensorNoise {
    /// Per position coordinate (m).
    pub position_sd: f64,
    /// Per component of the rotation vector (rad).
    pub rotation_sd: f64,
}

impl Default for SensorNoise {
    fn default() -> Self {
        SensorNoise {
            position_sd: 1e-4,
            rotation_sd: 0.1f64.to_radians(),
        }
    }
}

impl SensorNoise {
    /// The poses as a sensor would report them.
    pub fn apply<R: Rng>(&self, poses: &[Isometry3<f64>], rng: &mut R) -> Vec<Isometry3<f64>> {
        // Both standard deviations are validated finite and non-negative by the caller;
        // a zero standard deviation is allowed (noise-free output).
        let np = Normal::new(0.0, self.position_sd).expect("finite position sd");
        let nr = Normal::new(0.0, self.rotation_sd).expect("finite rotation sd");
        poses
            .iter()
            .map(|pose| {
                let dp = Vector3::new(np.sample(rng), np.sample(rng), np.sample(rng));
                let dr = Vector3::new(nr.sample(rng), nr.sample(rng), nr.sample(rng));
                let rot = UnitQuaternion::from_scaled_axis(dr) * pose.rotation;
                Isometry3::from_parts(Translation3::from(pose.translation.vector + dp), rot)
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn noise_has_the_requested_spread() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let poses = vec![Isometry3::identity(); 4000];
        let n = SensorNoise::default();
        let out = n.apply(&poses, &mut rng);
        let var_p: f64 = out
            .iter()
            .map(|p| p.translation.vector.norm_squared())
            .sum::<f64>()
            / (3.0 * out.len() as f64);
        let var_r: f64 = out
            .iter()
            .map(|p| p.rotation.scaled_axis().norm_squared())
            .sum::<f64>()
            / (3.0 * out.len() as f64);
        assert!((var_p.sqrt() / n.position_sd - 1.0).abs() < 0.05);
        assert!((var_r.sqrt() / n.rotation_sd - 1.0).abs() < 0.05);
    }
}
