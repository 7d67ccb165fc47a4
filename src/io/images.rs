//! Periodic image flags: how many times each particle has been wrapped
//! across each periodic axis since the start of the run, so that the
//! unwrapped position is `pos + image ⊙ L` (L the box lengths), as LAMMPS's
//! `ix iy iz`.
//!
//! The engine wraps a particle that crosses a periodic bound back into the
//! box; [`Images::update`], called after every step, counts those wraps
//! from the jump of the wrapped position: a particle that moves less than
//! half a box length per step (the engine's step guard stops a run long
//! before that) jumps by about ±L exactly when it was wrapped.

use crate::model::{Boundary, Scene};
use crate::potentials::vector::V3;

/// Image flags of every particle, and the positions of the last step
/// (saved whole in a checkpoint: a restarted trajectory counts on).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Images {
    /// Box length of each periodic axis, m; 0 for an axis that does not wrap.
    period: [f64; 3],
    /// Positions at the last update, m (empty when no axis wraps).
    last: Vec<V3>,
    /// Image flags per particle (all 0 when no axis wraps).
    flags: Vec<[i32; 3]>,
}

impl Images {
    /// Flags for `pos`, the positions at the start of the run (all 0).
    pub fn new(scene: &Scene, pos: &[V3]) -> Images {
        let mut period = [0.0; 3];
        for (k, a) in scene.axes.iter().enumerate().take(3) {
            if a.boundary == Boundary::Periodic {
                period[k] = a.hi - a.lo;
            }
        }
        let wraps = period.iter().any(|&l| l > 0.0);
        Images {
            period,
            last: if wraps { pos.to_vec() } else { Vec::new() },
            flags: vec![[0; 3]; pos.len()],
        }
    }

    /// Count the wraps of one step that moved the particles to `pos`.
    /// Allocates nothing.
    #[inline]
    pub fn update(&mut self, pos: &[V3]) {
        if self.last.is_empty() {
            return;
        }
        for k in 0..3 {
            let l = self.period[k];
            if l <= 0.0 {
                continue;
            }
            let half = 0.5 * l;
            for ((p, q), f) in pos.iter().zip(&mut self.last).zip(&mut self.flags) {
                let d = p[k] - q[k];
                if d < -half {
                    f[k] += 1;
                } else if d > half {
                    f[k] -= 1;
                }
                q[k] = p[k];
            }
        }
    }

    /// The image flags, by particle.
    pub fn flags(&self) -> &[[i32; 3]] {
        &self.flags
    }

    /// The box length of each periodic axis, m (0 where it does not wrap).
    pub fn period(&self) -> [f64; 3] {
        self.period
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Axis, Integrator};

    fn scene() -> Scene {
        Scene {
            name: "s".into(),
            dimension: 2,
            axes: vec![
                Axis {
                    lo: 0.0,
                    hi: 10.0,
                    boundary: Boundary::Periodic,
                },
                Axis {
                    lo: 0.0,
                    hi: 10.0,
                    boundary: Boundary::Reflect,
                },
            ],
            timestep: 1.0,
            steps: 0,
            integrator: Integrator::Verlet,
            output: String::new(),
            trajectory_every: None,
            trajectory_formats: vec![],
            signal_formats: vec![],
            skin: 0.0,
            max_stretch: 0.5,
            seed: 0,
            hash: String::new(),
        }
    }

    #[test]
    fn wraps_are_counted_both_ways_on_periodic_axes_only() {
        let mut pos = vec![[9.5, 5.0, 0.0], [0.5, 9.9, 0.0]];
        let mut im = Images::new(&scene(), &pos);
        // The first crosses hi three times going up, the second lo three times going down.
        let mut unwrapped: [f64; 2] = [9.5, 0.5];
        for _ in 0..30 {
            unwrapped[0] += 0.9;
            unwrapped[1] -= 0.7;
            pos[0][0] = unwrapped[0].rem_euclid(10.0);
            pos[1][0] = unwrapped[1].rem_euclid(10.0);
            // The reflecting axis jumps, but never counts.
            pos[1][1] = if pos[1][1] > 5.0 { 0.1 } else { 9.9 };
            im.update(&pos);
            for i in 0..2 {
                let u = pos[i][0] + f64::from(im.flags()[i][0]) * 10.0;
                assert!((u - unwrapped[i]).abs() < 1e-9, "{u} vs {}", unwrapped[i]);
                assert_eq!(im.flags()[i][1], 0);
            }
        }
        assert_eq!(im.flags()[0][0], 3);
        assert_eq!(im.flags()[1][0], -3);
    }
}
