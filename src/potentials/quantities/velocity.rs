//! `record velocity`: how fast the particle moves.

use super::{Particles, PerParticle};
use crate::potentials::vector::V3;
use crate::units::Dimension;

/// Velocity v, m/s.
#[derive(Debug, Clone, Copy)]
pub struct Velocity;

impl PerParticle for Velocity {
    const NAME: &'static str = "velocity";
    const DIMENSION: Dimension = Dimension::VELOCITY;
    const DOC: &'static str = "velocity v";
    type Value = V3;
    #[inline(always)]
    fn read(p: &Particles<'_>, i: usize) -> V3 {
        p.vel[i]
    }
}
