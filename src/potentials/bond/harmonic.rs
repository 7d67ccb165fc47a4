//! Harmonic bond, E = ½ k (r − r0)² (LAMMPS `bond_style harmonic` with
//! K = k/2).

use serde::{Deserialize, Serialize};

use super::BondPotential;
use crate::potentials::{Default, Param, Potential, Range, Values};
use crate::units::Dimension;

/// A harmonic spring between two particles.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Harmonic {
    /// Stiffness, N/m (> 0).
    pub k: f64,
    /// Rest length, m (> 0).
    pub r0: f64,
}

impl Potential for Harmonic {
    const NAME: &'static str = "harmonic";
    const FORMULA: &'static str = "E = ½ k (r − r0)²";
    const PARAMS: &'static [Param] = &[
        Param::required("k", Dimension::STIFFNESS, Range::Positive, "0.2 N/m", "stiffness"),
        Param::optional(
            "length",
            Dimension::LENGTH,
            Default::Rest,
            Range::Positive,
            "2 um",
            "rest length r0",
        ),
    ];

    fn build(v: &Values) -> Result<Harmonic, String> {
        Ok(Harmonic {
            k: v.value("k"),
            r0: v.or_rest("length"),
        })
    }

    fn values(&self) -> Vec<f64> {
        vec![self.k, self.r0]
    }

    fn examples() -> Vec<Harmonic> {
        vec![
            Harmonic { k: 0.2, r0: 2e-6 },
            Harmonic {
                k: 300.0,
                r0: 1e-10,
            },
        ]
    }
}

impl BondPotential for Harmonic {
    #[inline(always)]
    fn eval(&self, r2: f64) -> (f64, f64) {
        let r = r2.sqrt();
        let dr = r - self.r0;
        let f = if r > 0.0 { -self.k * dr / r } else { 0.0 };
        (0.5 * self.k * dr * dr, f)
    }

    fn rest_length(&self) -> Option<f64> {
        Some(self.r0)
    }

    fn typical_length(&self) -> f64 {
        self.r0
    }
}
