//! A constant acceleration (gravity): F = m a on each particle.

use serde::{Deserialize, Serialize};

use super::OneBody;
use crate::potentials::vector::V3;
use crate::potentials::{Default, Param, Potential, Values};
use crate::units::Dimension;

/// The same acceleration for every particle of the fix.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Accel {
    /// The acceleration, m/s².
    pub accel: V3,
}

impl Potential for Accel {
    const NAME: &'static str = "accel";
    const FORMULA: &'static str = "F = m · accel on each particle";
    const PARAMS: &'static [Param] = &[Param::vector(
        "accel",
        Dimension::ACCELERATION,
        Default::Required,
        "(4e-3 m/s^2, 0 m/s^2)",
        "the acceleration",
    )];

    fn build(v: &Values) -> Result<Accel, String> {
        Ok(Accel {
            accel: v.vector("accel"),
        })
    }

    fn values(&self) -> Vec<f64> {
        self.accel.to_vec()
    }

    fn examples() -> Vec<Accel> {
        vec![Accel {
            accel: [0.0, -9.81, 0.0],
        }]
    }
}

impl OneBody for Accel {
    #[inline(always)]
    fn force(&self, _: V3, _: V3, m: f64) -> (f64, V3) {
        let a = self.accel;
        (0.0, [m * a[0], m * a[1], m * a[2]])
    }
}
