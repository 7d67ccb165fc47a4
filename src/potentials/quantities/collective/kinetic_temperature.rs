//! `record kinetic_temperature`: the temperature of a selection's motion.

use super::{CollectiveQuantity, Observed, Operands};
use crate::units::{Dimension, BOLTZMANN};

/// The kinetic temperature of the selection `of`, K: T = 2 K / (N_f k_B),
/// K = Σ ½ m v² over `of` (translation only: a DEM particle's spin is not
/// counted) and N_f its degrees of freedom, D per particle that moves and
/// has a mass (none for a frozen particle or a neuron), less one per acting
/// rigid bond (shared equally between the bond's moving ends, so a bond
/// with one end in `of` takes ½ from it). The centre-of-mass motion is not
/// subtracted and takes no degrees of freedom: right in a bath, which does
/// not conserve momentum; in an isolated run at zero total momentum the
/// reading is low by the factor (N_f − D)/N_f (LAMMPS's `compute temp`
/// divides by N_f − D). NaN when the selection has no degree of freedom.
#[derive(Debug, Clone, Copy)]
pub struct KineticTemperature;

impl CollectiveQuantity for KineticTemperature {
    const NAME: &'static str = "kinetic_temperature";
    const DIMENSION: Dimension = Dimension::TEMPERATURE;
    const DOC: &'static str = "temperature 2 K / (N_f k_B) of the selection `of`, N_f = D per moving particle less one per rigid bond";
    const OPERANDS: Operands = Operands::Of;
    const EVALUATES: bool = false;
    const THERMAL: bool = true;
    type Value = f64;
    #[inline]
    fn read(o: &Observed<'_>, _: u32) -> f64 {
        if o.dof <= 0.0 {
            return f64::NAN;
        }
        2.0 * o.kinetic(o.of) / (o.dof * BOLTZMANN)
    }
}
