//! Stokes drag of a body, eq. 2 of Alexiadis (2019): F = 3π μ d (u − v) for
//! the whole body of diameter d, shared equally by its N particles, so
//! each feels −γ (v − u) with γ = 3π μ d / N.

use serde::{Deserialize, Serialize};

use super::drag::linear;
use super::OneBody;
use crate::potentials::vector::V3;
use crate::potentials::{Default, Param, Potential, Range, Values};
use crate::units::Dimension;

/// The Stokes drag of a sphere (a disk's section in 2-D) shared by its particles.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Stokes {
    /// Dynamic viscosity μ, Pa·s (> 0).
    pub mu: f64,
    /// Diameter of the body d, m (> 0).
    pub diameter: f64,
    /// Velocity of the surrounding liquid u, m/s.
    pub flow: V3,
    /// Number of particles sharing it (≥ 1).
    pub members: usize,
    /// γ = 3π μ d / N, kg/s.
    #[serde(skip)]
    gamma: f64,
}

impl Potential for Stokes {
    const NAME: &'static str = "stokes";
    const FORMULA: &'static str =
        "a drag with γ = 3πμd / N, N the particles in `on`: the body's Stokes drag (eq. 2) shared equally";
    const PARAMS: &'static [Param] = &[
        Param::vector(
            "flow",
            Dimension::VELOCITY,
            Default::Value(0.0),
            "(1 mm/s, 0 mm/s)",
            "velocity of the liquid",
        ),
        Param::required("mu", Dimension::VISCOSITY, Range::Positive, "1 mPa*s", "viscosity μ"),
        Param::required(
            "diameter",
            Dimension::LENGTH,
            Range::Positive,
            "30 um",
            "diameter d of the body",
        ),
    ];

    fn build(v: &Values) -> Result<Stokes, String> {
        let members = v.members();
        if members == 0 {
            return Err("it acts on no particle".into());
        }
        let (mu, diameter) = (v.value("mu"), v.value("diameter"));
        Ok(Stokes {
            mu,
            diameter,
            flow: v.vector("flow"),
            members,
            gamma: 3.0 * std::f64::consts::PI * mu * diameter / members as f64,
        })
    }

    fn values(&self) -> Vec<f64> {
        vec![self.flow[0], self.flow[1], self.flow[2], self.mu, self.diameter]
    }

    fn examples() -> Vec<Stokes> {
        let params = Self::PARAMS;
        let v = Values::from_flat(params, &[1e-3, 0.0, 0.0, 1e-3, 30e-6]).on_members(44);
        vec![Stokes::build(&v).expect("a valid example")]
    }
}

impl OneBody for Stokes {
    #[inline(always)]
    fn force(&self, _: V3, v: V3, _: f64) -> (f64, V3) {
        (0.0, linear(self.gamma, self.flow, v))
    }

    fn drag(&self) -> Option<(f64, V3)> {
        Some((self.gamma, self.flow))
    }
}
