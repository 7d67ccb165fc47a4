//! `record position`: where the particle is.

use super::{Particles, PerParticle};
use crate::potentials::vector::V3;
use crate::units::Dimension;

/// Position x, m (inside the box on periodic axes).
#[derive(Debug, Clone, Copy)]
pub struct Position;

impl PerParticle for Position {
    const NAME: &'static str = "position";
    const DIMENSION: Dimension = Dimension::LENGTH;
    const DOC: &'static str = "position x (inside the box on periodic axes)";
    type Value = V3;
    #[inline(always)]
    fn read(p: &Particles<'_>, i: usize) -> V3 {
        p.pos[i]
    }
}
