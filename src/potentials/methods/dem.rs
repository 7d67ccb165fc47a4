//! DEM contacts between spheres (disks in 2-D) of the particles' radii: a
//! linear spring and dashpot along the line of centres,
//! F_n = k_n δ − γ_n v_n with the overlap δ = R_i + R_j − r, and a
//! regularised Coulomb force across it, −min(γ_n |v_t|, μ |F_n|) v̂_t
//! (Cundall & Strack 1979). γ_n is set per pair from the restitution e and
//! the reduced mass m*: γ_n = 2 √(m* k_n) (−ln e) / √(π² + ln² e). With
//! friction the particles turn (τ = −R n × F_t); a rolling resistance μ_r
//! adds a torque μ_r R* |F_n| against the relative rotation,
//! R* = R_i R_j/(R_i + R_j). The kernel is `engine/methods/dem.rs`.

use serde::{Deserialize, Serialize};

use super::{Frozen, Meta, PairMethod};
use crate::potentials::{Default, Param, Potential, Range, Values};
use crate::units::Dimension;

/// The parameters of a DEM contact.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Dem {
    /// Normal stiffness, N/m (> 0).
    pub kn: f64,
    /// Normal coefficient of restitution, in (0, 1].
    pub restitution: f64,
    /// Coulomb friction coefficient, dimensionless (≥ 0).
    pub friction: f64,
    /// Rolling resistance μ_r, dimensionless (≥ 0).
    pub rolling: f64,
}

impl Potential for Dem {
    const NAME: &'static str = "dem";
    const FORMULA: &'static str =
        "F_n = k_n δ − γ_n v_n, δ = Rᵢ + Rⱼ − r; F_t = −min(γ_n |v_t|, μ |F_n|) v̂_t; γ_n = 2 √(m* k_n) (−ln e)/√(π² + ln² e)";
    const PARAMS: &'static [Param] = &[
        Param::required(
            "kn",
            Dimension::STIFFNESS,
            Range::Positive,
            "1000 N/m",
            "normal stiffness",
        ),
        Param::optional(
            "restitution",
            Dimension::NONE,
            Default::Value(1.0),
            Range::Fraction,
            "0.5",
            "normal coefficient of restitution e (a contact cannot give back more energy than it took)",
        ),
        Param::optional(
            "friction",
            Dimension::NONE,
            Default::Value(0.0),
            Range::NonNegative,
            "0.5",
            "Coulomb coefficient μ",
        ),
        Param::optional(
            "rolling",
            Dimension::NONE,
            Default::Value(0.0),
            Range::NonNegative,
            "0.1",
            "rolling resistance μ_r",
        ),
    ];

    fn build(v: &Values) -> Result<Dem, String> {
        Ok(Dem {
            kn: v.value("kn"),
            restitution: v.value("restitution"),
            friction: v.value("friction"),
            rolling: v.value("rolling"),
        })
    }

    fn values(&self) -> Vec<f64> {
        vec![self.kn, self.restitution, self.friction, self.rolling]
    }

    fn examples() -> Vec<Dem> {
        vec![
            Dem {
                kn: 1000.0,
                restitution: 0.5,
                friction: 0.5,
                rolling: 0.1,
            },
            Dem {
                kn: 1e5,
                restitution: 1.0,
                friction: 0.0,
                rolling: 0.0,
            },
        ]
    }
}

impl PairMethod for Dem {
    const META: Meta = Meta {
        selected_by: None,
        form: "the DEM contact",
        columns: &[],
        evolves: None,
        radius: true,
        frozen: Frozen::Skipped,
    };

    fn cutoff(&self) -> f64 {
        0.0
    }

    fn rotates(&self) -> bool {
        self.friction > 0.0 || self.rolling > 0.0
    }
}
