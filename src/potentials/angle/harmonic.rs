//! Harmonic angle spring, eq. 1 of Alexiadis (2019): E = ½ k (θ − θ0)²
//! (LAMMPS `angle_style harmonic` with K = k/2).
//!
//! By default the force is the exact gradient of E (see [`super::Arms`]).
//! With `sin_floor` s > 0 it follows LAMMPS's `angle_harmonic.cpp` instead,
//! operation by operation: θ = acos(û·v̂) (the cosine clamped to [−1, 1]),
//! and the 1/sin θ of the force with sin θ replaced by s where it is smaller
//! (LAMMPS's `SMALL` = 0.001), so that a dmp run can follow a LAMMPS run of
//! the same model to rounding. Near a straight or folded joint that force is
//! no longer the gradient of E: it is k (θ − θ0)/s instead of
//! k (θ − θ0)/sin θ, too weak by sin θ / s.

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
    /// LAMMPS's convention when > 0 (dimensionless, < 1): the floor of
    /// sin θ in the force; 0, the default, is the exact gradient.
    #[serde(default)]
    pub sin_floor: f64,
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
        Param::optional(
            "sin_floor",
            Dimension::NONE,
            Default::Value(0.0),
            Range::NonNegative,
            "1e-3",
            "below 1; when > 0, LAMMPS's convention (`angle_style harmonic`, 1e-3): θ = acos(û·v̂) and sin θ replaced by this floor where smaller in the force, which is then not the exact gradient of E; 0: the exact gradient",
        ),
    ];

    fn build(v: &Values) -> Result<Harmonic, String> {
        let sin_floor = v.value("sin_floor");
        if sin_floor >= 1.0 {
            return Err(format!(
                "`sin_floor {sin_floor}` is a floor of sin θ: below 1 (LAMMPS uses 1e-3)"
            ));
        }
        Ok(Harmonic {
            k: v.value("k"),
            // A rest angle given within rounding of π is π.
            theta0: v.or_rest("theta0").min(std::f64::consts::PI),
            sin_floor,
        })
    }

    fn values(&self) -> Vec<f64> {
        vec![self.k, self.theta0, self.sin_floor]
    }

    fn examples() -> Vec<Harmonic> {
        vec![
            Harmonic {
                k: 2.5e-14,
                theta0: std::f64::consts::PI,
                sin_floor: 0.0,
            },
            Harmonic {
                k: 1e-19,
                theta0: 1.9,
                sin_floor: 0.0,
            },
            // LAMMPS's convention: the exact gradient wherever sin θ ≥ 1e-3.
            Harmonic {
                k: 1e-19,
                theta0: 1.9,
                sin_floor: 1e-3,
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
