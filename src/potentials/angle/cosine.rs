//! Cosine angle spring, E = k (1 − cos(θ − θ0)) (LAMMPS `angle_style
//! cosine/shift` with U_min = 2k, up to its constant). With θ0 = 180° it is
//! LAMMPS `angle_style cosine`, E = K (1 + cos θ), the bending energy of a
//! discrete worm-like chain, whose persistence length is about k b /
//! (k_B T) for bonds of length b when k ≫ k_B T.
//!
//! k (J) is the stiffness at the minimum θ0: for small deviations
//! E ≈ ½ k (θ − θ0)², as `angle harmonic` with the same k, but the energy
//! is bounded by 2k and dE/dθ = k sin(θ − θ0) vanishes again opposite θ0.

use serde::{Deserialize, Serialize};

use super::AnglePotential;
use crate::potentials::{Default, Param, Potential, Range, Values};
use crate::units::Dimension;

/// A cosine spring on the angle at a joint.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Cosine {
    /// Stiffness, J (> 0).
    pub k: f64,
    /// Rest angle, rad in [0, π].
    pub theta0: f64,
}

impl Potential for Cosine {
    const NAME: &'static str = "cosine";
    const FORMULA: &'static str =
        "E = k (1 − cos(θ − θ0)) (θ0 = 180 deg: LAMMPS `angle_style cosine`, K (1 + cos θ))";
    const PARAMS: &'static [Param] = &[
        Param::required("k", Dimension::ENERGY, Range::Positive, "2.5e-14 J", "stiffness"),
        Param::optional(
            "theta0",
            Dimension::NONE,
            Default::Rest,
            Range::Angle,
            "180 deg",
            "rest angle θ0",
        ),
    ];

    fn build(v: &Values) -> Result<Cosine, String> {
        Ok(Cosine {
            k: v.value("k"),
            // A rest angle given within rounding of π is π.
            theta0: v.or_rest("theta0").min(std::f64::consts::PI),
        })
    }

    fn values(&self) -> Vec<f64> {
        vec![self.k, self.theta0]
    }

    fn examples() -> Vec<Cosine> {
        vec![
            Cosine {
                k: 2.5e-14,
                theta0: std::f64::consts::PI,
            },
            Cosine {
                k: 1e-19,
                theta0: 1.9,
            },
        ]
    }
}

impl AnglePotential for Cosine {
    #[inline(always)]
    fn eval(&self, theta: f64) -> (f64, f64) {
        let (sin, cos) = (theta - self.theta0).sin_cos();
        (self.k * (1.0 - cos), self.k * sin)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn straight_rest_is_lammps_cosine_and_small_bends_are_harmonic() {
        let k = 2.5e-14;
        let p = Cosine {
            k,
            theta0: std::f64::consts::PI,
        };
        for theta in [0.1, 1.0, 2.0, 3.0] {
            let (e, g) = p.eval(theta);
            // K (1 + cos θ) and its derivative −K sin θ.
            assert!((e - k * (1.0 + f64::cos(theta))).abs() < 1e-14 * k);
            assert!((g + k * f64::sin(theta)).abs() < 1e-14 * k);
        }
        // A bend of 1e-3 rad: ½ k δ² to relative order δ²/12.
        let d = 1e-3;
        let (e, _) = p.eval(std::f64::consts::PI - d);
        assert!((e - 0.5 * k * d * d).abs() < 1e-6 * e);
    }
}
