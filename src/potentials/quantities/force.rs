//! `record force`: the total force on the particle.

use super::{Particles, PerParticle};
use crate::potentials::vector::V3;
use crate::units::Dimension;

/// Total force F of the last evaluation (every interaction and fix), N.
/// On a frozen particle, the reaction of the interactions on it (its pairs
/// with mobile particles, bonds, angles, dihedrals, fixes): the engine sums
/// it only in runs with a `force` sensor over a frozen particle
/// (`engine::forces::Forces::enable_reaction`).
#[derive(Debug, Clone, Copy)]
pub struct Force;

impl PerParticle for Force {
    const NAME: &'static str = "force";
    const DIMENSION: Dimension = Dimension::FORCE;
    const DOC: &'static str = "total force F on the particle (interactions and fixes); on a frozen one, the reaction on it (below)";
    type Value = V3;
    #[inline(always)]
    fn read(p: &Particles<'_>, i: usize) -> V3 {
        p.force[i]
    }
}
