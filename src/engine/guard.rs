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

use rayon::prelude::*;

use super::error::EngineError;
use super::neighbors::{parallel, CHUNK};
use super::Simulation;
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

    /// The first mobile particle whose step, its speed times `dt` (m),
    /// exceeds the limit, if any; updates [`Self::worst`]. The speed rather
    /// than the difference of positions: it needs no minimum image (this
    /// runs every step, over every mobile particle), and a step of a stable
    /// run is its velocity times dt to within dt²F/m, while a blow-up makes
    /// both huge.
    pub fn check(&mut self, vel: &[V3], mobile: &[u32], dt: f64) -> Option<Jump> {
        let limit2 = self.limit * self.limit / (dt * dt);
        let speed2 = |c: &[u32]| {
            c.iter().fold(0.0f64, |w, &i| {
                let v = vel[i as usize];
                w.max(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
            })
        };
        // The largest is the same whichever way the chunks are combined.
        let worst2 = if parallel(mobile.len()) {
            mobile
                .par_chunks(CHUNK)
                .map(speed2)
                .reduce(|| 0.0, f64::max)
        } else {
            speed2(mobile)
        };
        if worst2 > limit2 {
            let i = mobile.iter().map(|&i| i as usize).find(|&i| {
                let v = vel[i];
                v[0] * v[0] + v[1] * v[1] + v[2] * v[2] > limit2
            })?;
            let v = vel[i];
            let moved = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt() * dt;
            self.worst = self.worst.max(moved / self.range);
            return Some(Jump { particle: i, moved });
        }
        self.worst = self.worst.max(worst2.sqrt() * dt / self.range);
        None
    }
}

/// The first mobile particle whose position or velocity is not finite, and
/// which of the two.
pub fn non_finite(mobile: &[u32], pos: &[V3], vel: &[V3]) -> Option<(usize, &'static str)> {
    let finite = |v: &V3| v.iter().all(|x| x.is_finite());
    let i = mobile
        .iter()
        .map(|&i| i as usize)
        .find(|&i| !finite(&pos[i]) || !finite(&vel[i]))?;
    Some((
        i,
        if finite(&pos[i]) {
            "velocity"
        } else {
            "position"
        },
    ))
}

impl Simulation {
    /// Stop on a non-finite state, an over-stretched bond or a particle
    /// that jumped too far in one step ([`guard`]).
    pub(super) fn guard(&mut self) -> Result<(), EngineError> {
        if let Some(g) = &mut self.step_guard {
            let s = &self.state;
            if let Some(j) = g.check(&s.vel, &s.mobile, self.dt) {
                return Err(EngineError::Jump {
                    step: self.step,
                    particle: j.particle,
                    path: self.particle_paths[j.particle].clone(),
                    moved: j.moved,
                    limit: g.limit,
                });
            }
        }
        let s = &self.state;
        if let Some((i, what)) = non_finite(&s.mobile, &s.pos, &s.vel) {
            return Err(EngineError::NonFinite {
                step: self.step,
                particle: i,
                path: self.particle_paths[i].clone(),
                what,
            });
        }
        // Found by the bond loop of the last force evaluation, at these
        // positions (the second half of the step changes velocities only).
        if let Some((n, stretch)) = self.forces.stretched {
            let b = &self.forces.bonds[n];
            return Err(EngineError::Stretch {
                step: self.step,
                i: b.i as usize,
                j: b.j as usize,
                interaction: self.names[b.interaction as usize].clone(),
                stretch: 100.0 * stretch,
                limit: 100.0 * self.max_stretch,
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_move_past_half_the_range_is_caught_and_a_small_one_is_not() {
        let mut g = StepGuard::new(1e-6).unwrap();
        let dt = 1e-3;
        // 0.1 um and 0.2 um in one step: small moves.
        let slow = [[1e-4, 0.0, 0.0], [0.0, 2e-4, 0.0]];
        assert_eq!(g.check(&slow, &[0, 1], dt), None);
        assert!((g.worst - 0.2).abs() < 1e-9, "{}", g.worst);
        // 0.6 of the range in one step is a jump, found at that particle.
        let fast = [[1e-4, 0.0, 0.0], [6e-4, 0.0, 0.0]];
        let j = g.check(&fast, &[0, 1], dt).expect("caught");
        assert_eq!(j.particle, 1);
        assert!((j.moved - 0.6e-6).abs() < 1e-15);
        // A particle that is not mobile is not looked at.
        assert_eq!(g.check(&fast, &[0], dt), None);
        assert_eq!(StepGuard::new(0.0).map(|g| g.limit), None);
    }
}
