//! `record pressure`: the virial pressure of the box.

use super::{CollectiveQuantity, Observed, Operands};
use crate::units::Dimension;

/// The virial pressure of the box, Pa: P = (Σ m v² + W) / (D V), Σ m v²
/// = 2 K over every particle (= N_f k_B T) and W = Σ_pairs r_ij · f_ij the
/// virial of the internal forces (pair kernels, bonds, angles, dihedrals;
/// r_ij the minimum image). One-body fixes are external forces and count
/// not. V is the box's volume; in 2-D its area times the sensor's
/// `thickness` (without one, the 2-D pressure, N/m: force per length of
/// boundary). The box must be bounded on every axis.
#[derive(Debug, Clone, Copy)]
pub struct Pressure;

impl CollectiveQuantity for Pressure {
    const NAME: &'static str = "pressure";
    const DIMENSION: Dimension = Dimension::PRESSURE;
    const DOC: &'static str = "virial pressure (Σ m v² + Σ r_ij · f_ij) / (D V) of the box (in 2-D without `thickness`: per area, N/m)";
    const OPERANDS: Operands = Operands::Box;
    const EVALUATES: bool = true;
    const THERMAL: bool = true;
    type Value = f64;
    #[inline]
    fn read(o: &Observed<'_>, _: u32) -> f64 {
        (2.0 * o.kinetic_all() + o.virial) / (o.dim as f64 * o.volume)
    }
}
