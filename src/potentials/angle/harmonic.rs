//! Harmonic angle spring, eq. 1 of Alexiadis (2019): E = ½ k (θ − θ0)²
//! (LAMMPS `angle_style harmonic` with K = k/2).

use serde::{Deserialize, Serialize};

use super::AnglePotential;
use crate::potentials::{Default, Param, Potential, Range, Values};
use crate::units::Dimension;

/// A harmonic spring on the angle at a joint.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Harmonic {
    /// Stiffness, J per rad² (> 0).
    pub k: f64,
    /// Rest angle, rad in [0, π].
    pub theta0: f64,
}

impl Potential for Harmonic {
    const NAME: &'static str = "harmonic";
    const FORMULA: &'static str = "E = ½ k (θ − θ0)² (eq. 1)";
    const PARAMS: &'static [Param] = &[
        Param::required("k", Dimension::ENERGY, Range::Positive, "2.5e-14 J", "stiffness, J per rad²"),
        Param::optional(
            "theta0",
            Dimension::NONE,
            Default::Rest,
            Range::Angle,
            "180 deg",
            "rest angle θ0",
        ),
    ];

    fn build(v: &Values) -> Result<Harmonic, String> {
        Ok(Harmonic {
            k: v.value("k"),
            // A rest angle given within rounding of π is π.
            theta0: v.or_rest("theta0").min(std::f64::consts::PI),
        })
    }

    fn values(&self) -> Vec<f64> {
        vec![self.k, self.theta0]
    }

    fn examples() -> Vec<Harmonic> {
        vec![
            Harmonic {
                k: 2.5e-14,
                theta0: std::f64::consts::PI,
            },
            Harmonic {
                k: 1e-19,
                theta0: 1.9,
            },
        ]
    }
}

impl AnglePotential for Harmonic {
    #[inline(always)]
    fn eval(&self, theta: f64) -> (f64, f64) {
        let d = theta - self.theta0;
        (0.5 * self.k * d * d, self.k * d)
    }
}
