//! `record displacement`: how far the particle is from where it started.

use super::{Particles, PerParticle};
use crate::potentials::vector::V3;
use crate::units::Dimension;

/// Displacement x − x0 from the particle's position at the start of the
/// run, m: on a periodic axis the minimum image (the shortest way round,
/// between −L/2 and L/2 for a box of length L), as the tethers measure it.
/// So it is the tether's offset (`tether_force` = −k `displacement` for
/// one tether of stiffness k), not an unwrapped path: a particle that
/// travels more than half a periodic box comes back to small values.
#[derive(Debug, Clone, Copy)]
pub struct Displacement;

impl PerParticle for Displacement {
    const NAME: &'static str = "displacement";
    const DIMENSION: Dimension = Dimension::LENGTH;
    const DOC: &'static str = "displacement x − x0 from the start of the run (minimum image on periodic axes, as the tethers measure it)";
    type Value = V3;
    #[inline(always)]
    fn read(p: &Particles<'_>, i: usize) -> V3 {
        let (x, x0) = (p.pos[i], p.pos0[i]);
        let mut d = [x[0] - x0[0], x[1] - x0[1], x[2] - x0[2]];
        for (dk, &l) in d.iter_mut().zip(&p.period) {
            // The same arithmetic as the engine's minimum image.
            if l > 0.0 {
                if *dk > 0.5 * l {
                    *dk -= l;
                } else if *dk < -0.5 * l {
                    *dk += l;
                }
            }
        }
        d
    }
}
