//! `record total_energy`: kinetic plus potential energy of the system.

use super::{CollectiveQuantity, Observed, Operands};
use crate::units::Dimension;

/// The total energy, J: the translational kinetic energy Σ ½ m v² of every
/// particle plus the potential energy of every interaction that has one
/// (as `potential_energy`). What velocity Verlet conserves when nothing
/// else acts: a drag, a Langevin bath, a `fix force` or `accel` (whose work
/// is not counted) or a switch changes it.
#[derive(Debug, Clone, Copy)]
pub struct TotalEnergy;

impl CollectiveQuantity for TotalEnergy {
    const NAME: &'static str = "total_energy";
    const DIMENSION: Dimension = Dimension::ENERGY;
    const DOC: &'static str =
        "kinetic energy Σ ½ m v² of every particle plus the potential energy of every interaction";
    const OPERANDS: Operands = Operands::System;
    const EVALUATES: bool = true;
    const THERMAL: bool = false;
    type Value = f64;
    #[inline]
    fn read(o: &Observed<'_>, _: u32) -> f64 {
        o.kinetic_all() + o.energy.iter().sum::<f64>()
    }
}
