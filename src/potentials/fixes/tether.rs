//! Tether, eq. 4 of Alexiadis (2019): a spring of rest length 0 to the
//! particle's start, E = ½ k |x − x0|², F = −k (x − x0).

use serde::{Deserialize, Serialize};

use super::OneBody;
use crate::potentials::vector::V3;
use crate::potentials::{Param, Potential, Range, Values};
use crate::units::Dimension;

/// A spring to the particle's initial position.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Tether {
    /// Stiffness, N/m (> 0).
    pub k: f64,
}

impl Potential for Tether {
    const NAME: &'static str = "tether";
    const FORMULA: &'static str = "E = ½ k |x − x0|², x0 the initial position (eq. 4)";
    const PARAMS: &'static [Param] = &[Param::required(
        "k",
        Dimension::STIFFNESS,
        Range::Positive,
        "0.01 N/m",
        "stiffness",
    )];

    fn build(v: &Values) -> Result<Tether, String> {
        Ok(Tether { k: v.value("k") })
    }

    fn values(&self) -> Vec<f64> {
        vec![self.k]
    }

    fn examples() -> Vec<Tether> {
        vec![Tether { k: 0.01 }]
    }
}

impl OneBody for Tether {
    #[inline(always)]
    fn force(&self, d: V3, _: V3, _: f64) -> (f64, V3) {
        let k = self.k;
        (
            0.5 * k * (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]),
            [-k * d[0], -k * d[1], -k * d[2]],
        )
    }

    fn anchored(&self) -> bool {
        true
    }

    fn recorded(&self) -> bool {
        true
    }
}
