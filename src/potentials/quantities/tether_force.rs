//! `record tether_force`: the force of the tether fixes on the particle.

use super::{Particles, PerParticle};
use crate::potentials::vector::V3;
use crate::units::Dimension;

/// Force of the active tether fixes −k (x − x0), N (0 on untethered
/// particles).
#[derive(Debug, Clone, Copy)]
pub struct TetherForce;

impl PerParticle for TetherForce {
    const NAME: &'static str = "tether_force";
    const DIMENSION: Dimension = Dimension::FORCE;
    const DOC: &'static str = "force −k (x − x0) of the tether fixes on the particle (0 on others)";
    type Value = V3;
    #[inline(always)]
    fn read(p: &Particles<'_>, i: usize) -> V3 {
        p.tether_force[i]
    }
}
