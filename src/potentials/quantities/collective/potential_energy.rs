//! `record potential_energy`: the potential energy of named interactions.

use super::{CollectiveQuantity, Observed, Operands};
use crate::units::Dimension;

/// The potential energy of one interaction (a `pair`, `bond`, `angle`,
/// `dihedral` or `fix tether` statement), J: the sum over its pairs,
/// bonds, angles, torsions or tethered particles, 0 while it is switched
/// off. Pairs of two frozen particles are never evaluated, so their
/// (constant) energy is left out. One channel per interaction; the sensor's
/// `reduce sum` gives their total.
#[derive(Debug, Clone, Copy)]
pub struct PotentialEnergy;

impl CollectiveQuantity for PotentialEnergy {
    const NAME: &'static str = "potential_energy";
    const DIMENSION: Dimension = Dimension::ENERGY;
    const DOC: &'static str =
        "potential energy of each interaction named by `interactions` (one channel each; `reduce sum` totals them)";
    const OPERANDS: Operands = Operands::Interactions;
    const EVALUATES: bool = true;
    const THERMAL: bool = false;
    type Value = f64;
    #[inline]
    fn read(o: &Observed<'_>, member: u32) -> f64 {
        o.energy[member as usize]
    }
}
