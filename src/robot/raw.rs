//! Small fixed-size pose arithmetic on plain arrays for the kinematics' inner loops.
//!
//! The inverse kinematics runs tens of thousands of times per generated data set, also
//! in unoptimised test builds; plain arrays keep that fast without changing the build
//! profile. The public API converts to and from nalgebra types at the edges.

// Index loops read like the matrix formulas they implement.
#![allow(clippy::needless_range_loop)]

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

/// A 3-vector.
pub type V3 = [f64; 3];
/// A 3x3 matrix, `m[row][col]`.
pub type M3 = [[f64; 3]; 3];

/// A rigid transform: rotation `r`, translation `p`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Raw {
    /// Rotation.
    pub r: M3,
    /// Translation.
    pub p: V3,
}

impl Raw {
    /// The identity.
    pub const IDENTITY: Raw = Raw {
        r: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        p: [0.0; 3],
    };

    /// `self * other`.
    pub fn mul(&self, o: &Raw) -> Raw {
        let mut r = [[0.0; 3]; 3];
        for (i, row) in r.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = self.r[i][0] * o.r[0][j] + self.r[i][1] * o.r[1][j] + self.r[i][2] * o.r[2][j];
            }
        }
        let mut p = self.p;
        for (i, v) in p.iter_mut().enumerate() {
            *v += self.r[i][0] * o.p[0] + self.r[i][1] * o.p[1] + self.r[i][2] * o.p[2];
        }
        Raw { r, p }
    }

    /// From a nalgebra isometry.
    pub fn from_iso(t: &Isometry3<f64>) -> Raw {
        let m = t.rotation.to_rotation_matrix().into_inner();
        let v = t.translation.vector;
        Raw {
            r: [0, 1, 2].map(|i| [m[(i, 0)], m[(i, 1)], m[(i, 2)]]),
            p: [v.x, v.y, v.z],
        }
    }

    /// To a nalgebra isometry.
    pub fn to_iso(&self) -> Isometry3<f64> {
        let r = &self.r;
        let m = Matrix3::new(
            r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2],
        );
        let rot = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m));
        Isometry3::from_parts(Translation3::new(self.p[0], self.p[1], self.p[2]), rot)
    }
}

/// The rotation vector (axis times angle) of `a * b^T`, i.e. the rotation taking `b` to `a`.
pub fn rotation_error(a: &M3, b: &M3) -> V3 {
    // c = a * b^T
    let mut c = [[0.0; 3]; 3];
    for (i, row) in c.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = a[i][0] * b[j][0] + a[i][1] * b[j][1] + a[i][2] * b[j][2];
        }
    }
    let v = [
        0.5 * (c[2][1] - c[1][2]),
        0.5 * (c[0][2] - c[2][0]),
        0.5 * (c[1][0] - c[0][1]),
    ];
    let s = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let cos = 0.5 * (c[0][0] + c[1][1] + c[2][2] - 1.0);
    if s < 1e-6 && cos < 0.0 {
        // Half a turn: fall back to the exact logarithm.
        let m = Matrix3::from_fn(|i, j| c[i][j]);
        let e = Rotation3::from_matrix_unchecked(m).scaled_axis();
        return [e.x, e.y, e.z];
    }
    let angle = s.atan2(cos);
    let k = if s < 1e-12 { 1.0 } else { angle / s };
    [v[0] * k, v[1] * k, v[2] * k]
}

/// Solves `a x = b` for a symmetric positive-definite 6x6 `a` (Cholesky); `None` if
/// `a` is not positive definite.
// The written-out sums include the empty ones (`0..0`, `6..6`).
#[allow(clippy::reversed_empty_ranges)]
pub fn solve_spd6(a: &[[f64; 6]; 6], b: &[f64; 6]) -> Option<[f64; 6]> {
    // Written out entry by entry (a continuation solve runs this for every output
    // sample): with constant bounds every inner sum unrolls. The sums run in the order of
    // the textbook loops, `s = a_ij - sum_{k<j} l_ik l_jk`.
    let mut l = [[0.0; 6]; 6];
    macro_rules! entry {
        ($i:literal, $j:literal) => {{
            let mut s = a[$i][$j];
            for k in 0..$j {
                s -= l[$i][k] * l[$j][k];
            }
            if $i == $j {
                if s <= 0.0 {
                    return None;
                }
                l[$i][$i] = s.sqrt();
            } else {
                l[$i][$j] = s / l[$j][$j];
            }
        }};
    }
    macro_rules! row {
        ($i:literal: $($j:literal)*) => {{ $(entry!($i, $j);)* }};
    }
    row!(0: 0);
    row!(1: 0 1);
    row!(2: 0 1 2);
    row!(3: 0 1 2 3);
    row!(4: 0 1 2 3 4);
    row!(5: 0 1 2 3 4 5);
    let mut y = [0.0; 6];
    macro_rules! forward {
        ($($i:literal)*) => {{
            $(
                let mut s = b[$i];
                for k in 0..$i {
                    s -= l[$i][k] * y[k];
                }
                y[$i] = s / l[$i][$i];
            )*
        }};
    }
    forward!(0 1 2 3 4 5);
    let mut x = [0.0; 6];
    macro_rules! back {
        ($($i:literal)*) => {{
            $(
                let mut s = y[$i];
                for k in $i + 1..6 {
                    s -= l[k][$i] * x[k];
                }
                x[$i] = s / l[$i][$i];
            )*
        }};
    }
    back!(5 4 3 2 1 0);
    Some(x)
}

/// Convenience: a nalgebra vector from an array.
pub fn v3(a: V3) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_errors() {
        let t = Isometry3::from_parts(
            Translation3::new(0.1, -0.2, 0.3),
            UnitQuaternion::from_euler_angles(0.3, -1.0, 2.5),
        );
        let back = Raw::from_iso(&t).to_iso();
        assert!((back.translation.vector - t.translation.vector).norm() < 1e-14);
        assert!(back.rotation.angle_to(&t.rotation) < 1e-12);
        let u = UnitQuaternion::from_euler_angles(0.31, -1.02, 2.49);
        let e = rotation_error(
            &Raw::from_iso(&Isometry3::from_parts(Translation3::identity(), u)).r,
            &Raw::from_iso(&t).r,
        );
        let want = (u * t.rotation.inverse()).scaled_axis();
        assert!((v3(e) - want).norm() < 1e-12);
        let a = [
            [4.0, 1.0, 0.0, 0.0, 0.0, 0.0],
            [1.0, 3.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 2.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 2.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 0.0, 2.0, 0.5],
            [0.0, 0.0, 0.0, 0.0, 0.5, 2.0],
        ];
        let x = solve_spd6(&a, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]).unwrap();
        for i in 0..6 {
            let r: f64 = (0..6).map(|j| a[i][j] * x[j]).sum();
            assert!((r - [1.0, 2.0, 3.0, 4.0, 5.0, 6.0][i]).abs() < 1e-12);
        }
    }

    #[test]
    fn the_cholesky_solve_matches_nalgebra_and_refuses_indefinite_matrices() {
        use nalgebra::{Matrix6, Vector6};
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for _ in 0..500 {
            let m = Matrix6::from_fn(|_, _| rng.random_range(-1.0..1.0));
            let spd = m * m.transpose() + Matrix6::identity() * 1e-3;
            let a: [[f64; 6]; 6] = std::array::from_fn(|i| std::array::from_fn(|j| spd[(i, j)]));
            let b: [f64; 6] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
            let x = solve_spd6(&a, &b).expect("positive definite");
            let want = spd.cholesky().unwrap().solve(&Vector6::from_row_slice(&b));
            let scale = want.norm().max(1.0);
            for i in 0..6 {
                assert!((x[i] - want[i]).abs() < 1e-9 * scale, "{x:?} {want}");
            }
            // Made indefinite by a negative direction.
            let bad = spd - Matrix6::identity() * (spd.symmetric_eigenvalues().min() + 0.1);
            let a: [[f64; 6]; 6] = std::array::from_fn(|i| std::array::from_fn(|j| bad[(i, j)]));
            assert_eq!(solve_spd6(&a, &b), None);
        }
    }
}
