//! The blow-up guard that also works in periodic boxes.
//!
//! A run that blows up in a closed box ends with positions that are not
//! finite, which the engine's own check catches; in a periodic box the
//! positions are wrapped back and stay finite however fast the particles
//! go. What gives a blow-up away in any box is the step: a stable
//! integration moves a particle a small fraction of its interaction range
//! per step (about 1 % in the shipped scenes), and one that crosses
//! [`MAX_STEP_FRACTION`] of it in a single step jumps over the forces that
//! should have stopped it.

use super::geometry::Geometry;
use crate::potentials::vector::V3;

/// Largest move of one particle in one step, as a fraction of the scene's
/// interaction range (the largest pair cutoff).
pub const MAX_STEP_FRACTION: f64 = 0.5;

/// The largest one-step move allowed, and the largest seen.
#[derive(Debug, Clone)]
pub struct StepGuard {
    /// Largest move allowed in one step, m.
    pub limit: f64,
    /// Largest move seen so far, as a fraction of the range (for reports).
    pub worst: f64,
    range: f64,
}

/// A particle that moved too far in one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jump {
    /// The particle.
    pub particle: usize,
    /// How far it moved, m.
    pub moved: f64,
}

impl StepGuard {
    /// The guard of a scene whose largest pair cutoff is `range` (m); none
    /// without pair interactions, whose scenes have no range to measure by
    /// (their blow-ups stretch bonds, which the engine checks, or leave the
    /// positions non-finite).
    pub fn new(range: f64) -> Option<StepGuard> {
        (range > 0.0 && range.is_finite()).then_some(StepGuard {
            limit: MAX_STEP_FRACTION * range,
            worst: 0.0,
            range,
        })
    }

    /// The first mobile particle (in index order, so the same on any thread
    /// count) that moved more than the limit from `old` to `pos`, measured
    /// by the minimum image. Allocates nothing.
    pub fn check(
        &mut self,
        old: &[V3],
        pos: &[V3],
        mobile: &[u32],
        geom: &Geometry,
    ) -> Option<Jump> {
        let limit2 = self.limit * self.limit;
        let mut worst2: f64 = 0.0;
        for &i in mobile {
            let i = i as usize;
            let d = geom.delta(pos[i], old[i]);
            let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            worst2 = worst2.max(r2);
            if r2 > limit2 {
                self.worst = self.worst.max(r2.sqrt() / self.range);
                return Some(Jump {
                    particle: i,
                    moved: r2.sqrt(),
                });
            }
        }
        self.worst = self.worst.max(worst2.sqrt() / self.range);
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_move_past_half_the_range_is_caught_and_a_small_one_is_not() {
        let scene = crate::model::load_str(
            "g.dmp",
            "scene s { dimension 2; x 0 um .. 10 um, periodic; y 0 um .. 10 um, periodic; timestep 1 us; steps 1 }",
        )
        .unwrap()
        .nominal()
        .unwrap()
        .scene;
        let geom = Geometry::new(&scene);
        let mut g = StepGuard::new(1e-6).unwrap();
        let old = [[1e-6, 1e-6, 0.0], [5e-6, 5e-6, 0.0]];
        let small = [[1.1e-6, 1e-6, 0.0], [5e-6, 5.2e-6, 0.0]];
        assert_eq!(g.check(&old, &small, &[0, 1], &geom), None);
        assert!((g.worst - 0.2).abs() < 1e-9, "{}", g.worst);
        // Across the periodic boundary, 0.2 um is a small move.
        let wrapped = [[9.9e-6, 1e-6, 0.0], [5e-6, 5e-6, 0.0]];
        let old2 = [[0.1e-6, 1e-6, 0.0], [5e-6, 5e-6, 0.0]];
        assert_eq!(g.check(&old2, &wrapped, &[0, 1], &geom), None);
        // 0.6 of the range in one step is a jump, found at that particle.
        let far = [[1e-6, 1e-6, 0.0], [5.6e-6, 5e-6, 0.0]];
        let j = g.check(&old, &far, &[0, 1], &geom).expect("caught");
        assert_eq!(j.particle, 1);
        assert!((j.moved - 0.6e-6).abs() < 1e-15);
        assert_eq!(StepGuard::new(0.0).map(|g| g.limit), None);
    }
}
