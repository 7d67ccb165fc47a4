//! Linear drag toward a flow: F = −γ (v − u) on each particle.

use serde::{Deserialize, Serialize};

use super::OneBody;
use crate::potentials::vector::V3;
use crate::potentials::{Default, Param, Potential, Range, Values};
use crate::units::Dimension;

/// A drag with a given coefficient per particle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Drag {
    /// Damping coefficient per particle γ, kg/s (> 0).
    pub gamma: f64,
    /// Velocity of the surrounding liquid u, m/s.
    pub flow: V3,
}

impl Potential for Drag {
    const NAME: &'static str = "drag";
    const FORMULA: &'static str = "F = −γ (v − flow) on each particle";
    const PARAMS: &'static [Param] = &[
        Param::vector(
            "flow",
            Dimension::VELOCITY,
            Default::Value(0.0),
            "(1 mm/s, 0 mm/s)",
            "velocity of the liquid",
        ),
        Param::required(
            "gamma",
            Dimension::DAMPING,
            Range::Positive,
            "2e-8 kg/s",
            "damping coefficient γ",
        ),
    ];

    fn build(v: &Values) -> Result<Drag, String> {
        Ok(Drag {
            gamma: v.value("gamma"),
            flow: v.vector("flow"),
        })
    }

    fn values(&self) -> Vec<f64> {
        vec![self.flow[0], self.flow[1], self.flow[2], self.gamma]
    }

    fn examples() -> Vec<Drag> {
        vec![Drag {
            gamma: 2e-8,
            flow: [1e-3, -2e-4, 0.0],
        }]
    }
}

/// −γ (v − u).
#[inline(always)]
pub(super) fn linear(gamma: f64, flow: V3, v: V3) -> V3 {
    [
        -gamma * (v[0] - flow[0]),
        -gamma * (v[1] - flow[1]),
        -gamma * (v[2] - flow[2]),
    ]
}

impl OneBody for Drag {
    #[inline(always)]
    fn force(&self, _: V3, v: V3, _: f64) -> (f64, V3) {
        (0.0, linear(self.gamma, self.flow, v))
    }

    fn drag(&self) -> Option<(f64, V3)> {
        Some((self.gamma, self.flow))
    }
}
