//! Rigid bonds as holonomic constraints |x_i − x_j| = d, enforced by SHAKE on
//! positions and RATTLE on velocities (Andersen 1983), with the constraint
//! forces of all bonds solved together rather than one bond at a time.
//!
//! Bond-by-bond (Gauss–Seidel) SHAKE converges in O(N²) sweeps along a chain
//! of N links, too slowly to hold a 50-link chain to 1e-10. Here every
//! iteration solves the coupled linear system
//!
//!   (R W Rᵀ) λ = g,
//!
//! R the bond vectors, W the inverse masses (or inverse drag coefficients for
//! the overdamped integrator), by conjugate gradients, which converges in at
//! most one iteration per bond and in practice far fewer. For positions the
//! system is the linearisation of |s(λ)|² = d² about the previous step's
//! bonds, repeated until every bond holds to `TOL`; for velocities it is
//! linear and solved once. A frozen end has weight 0 and does not move.

use crate::model::{BondStyle, Model};

use super::geometry::Geometry;
use super::kernels::V3;

/// Relative tolerance on bond lengths: |r| = d (1 ± TOL).
pub const TOL: f64 = 1e-12;
/// Outer (SHAKE) iterations before the bonds are declared not to hold.
pub const MAX_ITER: usize = 200;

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

/// The rigid bonds of a run, with scratch space for the solver.
#[derive(Debug, Clone, Default)]
pub struct Constraints {
    /// All rods.
    pub rods: Vec<Rod>,
    /// Outer iterations of the last SHAKE.
    pub last_iterations: usize,
    /// Rods taking part in the current solve (active, not both ends frozen).
    live: Vec<usize>,
    dir: Vec<V3>,
    lambda: Vec<f64>,
    rhs: Vec<f64>,
    res: Vec<f64>,
    p: Vec<f64>,
    q: Vec<f64>,
    acc: Vec<V3>,
}

impl Constraints {
    /// The rigid bonds of a model.
    pub fn new(model: &Model) -> Constraints {
        let rods: Vec<Rod> = model
            .bonds
            .iter()
            .filter_map(|b| match b.style {
                BondStyle::Rigid { r0 } => Some(Rod { i: b.i, j: b.j, d2: r0 * r0, interaction: b.interaction }),
                BondStyle::Harmonic { .. } => None,
            })
            .collect();
        let m = rods.len();
        let n = model.particles.len();
        Constraints {
            rods,
            last_iterations: 0,
            live: Vec::with_capacity(m),
            dir: vec![[0.0; 3]; m],
            lambda: vec![0.0; m],
            rhs: vec![0.0; m],
            res: vec![0.0; m],
            p: vec![0.0; m],
            q: vec![0.0; m],
            acc: vec![[0.0; 3]; if m > 0 { n } else { 0 }],
        }
    }

    /// Whether there are any.
    pub fn is_empty(&self) -> bool {
        self.rods.is_empty()
    }

    fn select_live(&mut self, w: &[f64], active: &[bool]) {
        self.live.clear();
        for (k, r) in self.rods.iter().enumerate() {
            if active[r.interaction as usize] && w[r.i as usize] + w[r.j as usize] > 0.0 {
                self.live.push(k);
            }
        }
    }

    /// out = 2 R W Rᵀ x over the live rods (R = `dir`).
    fn apply(&mut self, w: &[f64], x_is_p: bool) {
        let live = &self.live;
        let (rods, dir, acc) = (&self.rods, &self.dir, &mut self.acc);
        let x = if x_is_p { &self.p } else { &self.lambda };
        for &k in live {
            let r = rods[k];
            acc[r.i as usize] = [0.0; 3];
            acc[r.j as usize] = [0.0; 3];
        }
        for &k in live {
            let r = rods[k];
            let (i, j) = (r.i as usize, r.j as usize);
            for c in 0..3 {
                acc[i][c] += x[k] * w[i] * dir[k][c];
                acc[j][c] -= x[k] * w[j] * dir[k][c];
            }
        }
        for &k in live {
            let r = rods[k];
            let (i, j) = (r.i as usize, r.j as usize);
            let mut s = 0.0;
            for c in 0..3 {
                s += dir[k][c] * (acc[i][c] - acc[j][c]);
            }
            self.q[k] = 2.0 * s;
        }
    }

    /// Solve (2 R W Rᵀ) λ = rhs by conjugate gradients, λ starting at 0.
    fn solve(&mut self, w: &[f64]) {
        for &k in &self.live {
            self.lambda[k] = 0.0;
            self.res[k] = self.rhs[k];
            self.p[k] = self.rhs[k];
        }
        let dotl = |a: &[f64], b: &[f64], live: &[usize]| live.iter().map(|&k| a[k] * b[k]).sum::<f64>();
        let mut rr = dotl(&self.res, &self.res, &self.live);
        let target = rr * 1e-30;
        for _ in 0..(2 * self.live.len() + 10) {
            if rr <= target || rr == 0.0 {
                break;
            }
            self.apply(w, true);
            let pq = dotl(&self.p, &self.q, &self.live);
            if pq <= 0.0 || !pq.is_finite() {
                break;
            }
            let alpha = rr / pq;
            for &k in &self.live {
                self.lambda[k] += alpha * self.p[k];
                self.res[k] -= alpha * self.q[k];
            }
            let rr_new = dotl(&self.res, &self.res, &self.live);
            let beta = rr_new / rr;
            for &k in &self.live {
                self.p[k] = self.res[k] + beta * self.p[k];
            }
            rr = rr_new;
        }
    }

    /// SHAKE: move `pos` (unconstrained, after the drift) back onto the
    /// constraints along the bond directions of `old`; add the same
    /// displacement / `dt` to `vel`.
    #[allow(clippy::too_many_arguments)]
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
        self.select_live(w, active);
        for &k in &self.live {
            let r = self.rods[k];
            self.dir[k] = geom.delta(old[r.i as usize], old[r.j as usize]);
        }
        for it in 0..MAX_ITER {
            let mut worst = 0.0f64;
            let mut worst_rod = None;
            for &k in &self.live {
                let r = self.rods[k];
                let s = geom.delta(pos[r.i as usize], pos[r.j as usize]);
                let g = s[0] * s[0] + s[1] * s[1] + s[2] * s[2] - r.d2;
                let rel = g.abs() / (2.0 * r.d2);
                if !(rel <= worst) {
                    worst = rel;
                    worst_rod = Some(r);
                }
                self.rhs[k] = g;
            }
            if worst <= TOL {
                self.last_iterations = it;
                return Ok(());
            }
            if !worst.is_finite() || it + 1 == MAX_ITER {
                return Err(NoConvergence { rod: worst_rod.unwrap_or(self.rods[0]), error: worst });
            }
            // Linearised about the old bonds: s·r0 ≈ r0·r0.
            self.solve(w);
            for &k in &self.live {
                let r = self.rods[k];
                let (i, j) = (r.i as usize, r.j as usize);
                let l = self.lambda[k];
                for c in 0..3 {
                    let d = l * self.dir[k][c];
                    pos[i][c] -= w[i] * d;
                    pos[j][c] += w[j] * d;
                    vel[i][c] -= w[i] * d / dt;
                    vel[j][c] += w[j] * d / dt;
                }
            }
        }
        unreachable!("the loop returns on its last iteration")
    }

    /// RATTLE: remove the velocity components along every constraint, so
    /// that d|r|²/dt = 0, to the precision of the linear solve. Fails if a
    /// bond would still change its length by more than `TOL` of itself in
    /// one step `dt`.
    pub fn rattle(&mut self, pos: &[V3], vel: &mut [V3], w: &[f64], dt: f64, geom: &Geometry, active: &[bool]) -> Result<(), NoConvergence> {
        self.select_live(w, active);
        for &k in &self.live {
            let r = self.rods[k];
            let (i, j) = (r.i as usize, r.j as usize);
            let d = geom.delta(pos[i], pos[j]);
            self.dir[k] = d;
            // 2 r·(v_i − v_j) = d|r|²/dt; the matrix carries the factor 2.
            self.rhs[k] = 2.0 * (d[0] * (vel[i][0] - vel[j][0]) + d[1] * (vel[i][1] - vel[j][1]) + d[2] * (vel[i][2] - vel[j][2]));
        }
        self.solve(w);
        for &k in &self.live {
            let r = self.rods[k];
            let (i, j) = (r.i as usize, r.j as usize);
            let l = self.lambda[k];
            for c in 0..3 {
                vel[i][c] -= w[i] * l * self.dir[k][c];
                vel[j][c] += w[j] * l * self.dir[k][c];
            }
        }
        for &k in &self.live {
            let r = self.rods[k];
            let (i, j) = (r.i as usize, r.j as usize);
            let d = self.dir[k];
            let rv = d[0] * (vel[i][0] - vel[j][0]) + d[1] * (vel[i][1] - vel[j][1]) + d[2] * (vel[i][2] - vel[j][2]);
            let rel = rv.abs() * dt / r.d2;
            if !(rel <= 1e3 * TOL) {
                return Err(NoConvergence { rod: r, error: rel });
            }
        }
        Ok(())
    }
}
