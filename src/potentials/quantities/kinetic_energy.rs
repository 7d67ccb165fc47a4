//! `record kinetic_energy`: the particle's translational kinetic energy.

use super::{Particles, PerParticle};
use crate::units::Dimension;

/// Translational kinetic energy ½ m |v|², J.
#[derive(Debug, Clone, Copy)]
pub struct KineticEnergy;

impl PerParticle for KineticEnergy {
    const NAME: &'static str = "kinetic_energy";
    const DIMENSION: Dimension = Dimension::ENERGY;
    const DOC: &'static str = "translational kinetic energy ½ m v²";
    type Value = f64;
    #[inline(always)]
    fn read(p: &Particles<'_>, i: usize) -> f64 {
        let v = p.vel[i];
        0.5 * p.mass[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    }
}
