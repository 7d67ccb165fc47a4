//! A constant force on each particle (LAMMPS `fix addforce`).

use serde::{Deserialize, Serialize};

use super::OneBody;
use crate::potentials::vector::V3;
use crate::potentials::{Default, Param, Potential, Values};
use crate::units::Dimension;

/// The same force on every particle of the fix.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Force {
    /// The force, N.
    pub force: V3,
}

impl Potential for Force {
    const NAME: &'static str = "force";
    const FORMULA: &'static str = "F = force on each particle";
    const PARAMS: &'static [Param] = &[Param::vector(
        "force",
        Dimension::FORCE,
        Default::Required,
        "(2e-11 N, 0 N)",
        "the force",
    )];

    fn build(v: &Values) -> Result<Force, String> {
        Ok(Force {
            force: v.vector("force"),
        })
    }

    fn values(&self) -> Vec<f64> {
        self.force.to_vec()
    }

    fn examples() -> Vec<Force> {
        vec![Force {
            force: [2e-11, -1e-12, 0.0],
        }]
    }
}

impl OneBody for Force {
    #[inline(always)]
    fn force(&self, _: V3, _: V3, _: f64) -> (f64, V3) {
        (0.0, self.force)
    }
}
