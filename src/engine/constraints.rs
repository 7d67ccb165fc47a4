//! Rigid bonds as holonomic constraints |x_i − x_j| = d, enforced by SHAKE on
//! positions and RATTLE on velocities (Andersen 1983), iterated Gauss–Seidel
//! over all constraints until every one holds to a relative tolerance.
//!
//! Weights are inverse masses for Verlet and inverse drag coefficients for
//! the overdamped integrator; a frozen end has weight 0 and does not move.

use crate::model::{BondStyle, Model};

use super::geometry::Geometry;
use super::kernels::V3;

/// Relative tolerance on bond lengths: |r| = d (1 ± TOL).
pub const TOL: f64 = 1e-12;
/// Iterations before a constraint is declared not to converge.
pub const MAX_ITER: usize = 5000;

/// One rigid bond.
#[derive(Debug, Clone, Copy)]
pub struct Rod {
    /// First end.
    pub i: u32,
    /// Second end.
    pub j: u32,
    /// Length squared, m².
    pub d2: f64,
    /// Model interaction index.
    pub interaction: u32,
}

/// Why the constraints could not be satisfied.
#[derive(Debug, Clone, Copy)]
pub struct NoConvergence {
    /// The worst constraint.
    pub rod: Rod,
    /// Its relative length error.
    pub error: f64,
}

/// The rigid bonds of a run.
#[derive(Debug, Clone, Default)]
pub struct Constraints {
    /// All rods.
    pub rods: Vec<Rod>,
    /// Iterations of the last call.
    pub last_iterations: usize,
}

impl Constraints {
    /// The rigid bonds of a model.
    pub fn new(model: &Model) -> Constraints {
        let rods = model
            .bonds
            .iter()
            .filter_map(|b| match b.style {
                BondStyle::Rigid { r0 } => Some(Rod { i: b.i, j: b.j, d2: r0 * r0, interaction: b.interaction }),
                BondStyle::Harmonic { .. } => None,
            })
            .collect();
        Constraints { rods, last_iterations: 0 }
    }

    /// Whether there are any.
    pub fn is_empty(&self) -> bool {
        self.rods.is_empty()
    }

    /// SHAKE: move `pos` (unconstrained, after the drift) back onto the
    /// constraints along the bond directions of `old`; add the same
    /// displacement / `dt` to `vel`.
    pub fn shake(
        &mut self,
        pos: &mut [V3],
        old: &[V3],
        vel: &mut [V3],
        w: &[f64],
        dt: f64,
        geom: &Geometry,
        active: &[bool],
    ) -> Result<(), NoConvergence> {
        for it in 0..MAX_ITER {
            let mut worst = 0.0f64;
            let mut worst_rod = None;
            for rod in &self.rods {
                if !active[rod.interaction as usize] {
                    continue;
                }
                let (i, j) = (rod.i as usize, rod.j as usize);
                let (wi, wj) = (w[i], w[j]);
                if wi + wj == 0.0 {
                    continue;
                }
                let s = geom.delta(pos[i], pos[j]);
                let diff = s[0] * s[0] + s[1] * s[1] + s[2] * s[2] - rod.d2;
                let rel = diff.abs() / (2.0 * rod.d2);
                if rel > worst {
                    worst = rel;
                    worst_rod = Some(*rod);
                }
                if rel <= TOL {
                    continue;
                }
                let r = geom.delta(old[i], old[j]);
                let sr = s[0] * r[0] + s[1] * r[1] + s[2] * r[2];
                if sr <= 0.0 || !sr.is_finite() {
                    // The bond turned by more than 90° in one step.
                    return Err(NoConvergence { rod: *rod, error: f64::INFINITY });
                }
                let g = diff / (2.0 * sr * (wi + wj));
                for c in 0..3 {
                    pos[i][c] -= g * wi * r[c];
                    pos[j][c] += g * wj * r[c];
                    vel[i][c] -= g * wi * r[c] / dt;
                    vel[j][c] += g * wj * r[c] / dt;
                }
            }
            if worst <= TOL {
                self.last_iterations = it;
                return Ok(());
            }
            if !worst.is_finite() {
                break;
            }
            if it + 1 == MAX_ITER {
                if let Some(rod) = worst_rod {
                    return Err(NoConvergence { rod, error: worst });
                }
            }
        }
        Err(NoConvergence { rod: self.rods[0], error: f64::NAN })
    }

    /// RATTLE: remove the velocity components along every constraint, so
    /// that d|r|²/dt = 0.
    pub fn rattle(&mut self, pos: &[V3], vel: &mut [V3], w: &[f64], geom: &Geometry, active: &[bool]) -> Result<(), NoConvergence> {
        for it in 0..MAX_ITER {
            let mut worst = 0.0f64;
            let mut worst_rod = None;
            for rod in &self.rods {
                if !active[rod.interaction as usize] {
                    continue;
                }
                let (i, j) = (rod.i as usize, rod.j as usize);
                let (wi, wj) = (w[i], w[j]);
                if wi + wj == 0.0 {
                    continue;
                }
                let r = geom.delta(pos[i], pos[j]);
                let dv = [vel[i][0] - vel[j][0], vel[i][1] - vel[j][1], vel[i][2] - vel[j][2]];
                let rv = r[0] * dv[0] + r[1] * dv[1] + r[2] * dv[2];
                let r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
                let speed = (dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2]).sqrt();
                let rel = if speed > 0.0 { rv.abs() / (r2.sqrt() * speed) } else { 0.0 };
                if rel > worst {
                    worst = rel;
                    worst_rod = Some(*rod);
                }
                if rel <= TOL {
                    continue;
                }
                let k = rv / (r2 * (wi + wj));
                for c in 0..3 {
                    vel[i][c] -= k * wi * r[c];
                    vel[j][c] += k * wj * r[c];
                }
            }
            if worst <= TOL {
                self.last_iterations = self.last_iterations.max(it);
                return Ok(());
            }
            if it + 1 == MAX_ITER {
                if let Some(rod) = worst_rod {
                    return Err(NoConvergence { rod, error: worst });
                }
            }
        }
        Err(NoConvergence { rod: self.rods[0], error: f64::NAN })
    }
}
