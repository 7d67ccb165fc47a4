//! Rigid bonds as holonomic constraints |x_i − x_j| = d, enforced by SHAKE on
//! positions and RATTLE on velocities (Andersen 1983), with the constraint
//! forces of all bonds solved together rather than one bond at a time.
//!
//! Bond-by-bond (Gauss–Seidel) SHAKE converges in O(N²) sweeps along a chain
//! of N links, too slowly to hold a 50-link chain to 1e-10. Here every
//! iteration solves the coupled linear system
//!
//!   (2 R W Rᵀ) λ = g,
//!
//! R the bond vectors, W the inverse masses (or inverse drag coefficients for
//! the overdamped integrator), directly: the matrix couples two bonds only
//! when they share a particle, so with bonds numbered along their chains it
//! is banded (a ring adds one full row), and a Cholesky factorisation of its
//! envelope costs O(bonds) for chains. For positions the system is the
//! linearisation of |s(λ)|² = d² about the previous step's bonds, repeated
//! until every bond holds to `TOL` (two or three passes); for velocities it
//! is linear and solved once. A frozen end has weight 0 and does not move.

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

/// Where two bonds share a particle: row `k`, column `l` < `k`.
#[derive(Debug, Clone, Copy)]
struct Coupling {
    k: usize,
    l: usize,
    /// The shared particle.
    p: u32,
    /// +1 when the particle has the same role (first or second end) in both.
    sign: f64,
}

/// The rigid bonds of a run, with the structure and scratch of the solver.
#[derive(Debug, Clone, Default)]
pub struct Constraints {
    /// All rods.
    pub rods: Vec<Rod>,
    /// Outer iterations of the last SHAKE.
    pub last_iterations: usize,
    /// First column of each row's envelope.
    first: Vec<usize>,
    /// Start of each row in `env` (row k holds columns first[k]..=k).
    row: Vec<usize>,
    /// The envelope of the matrix, then of its Cholesky factor.
    env: Vec<f64>,
    /// 1 / L_kk: substitution multiplies, since a division's latency
    /// serialises along a chain.
    inv_diag: Vec<f64>,
    couplings: Vec<Coupling>,
    live: Vec<bool>,
    dir: Vec<V3>,
    x: Vec<f64>,
    /// The factor in `env` is that of the current positions (left by RATTLE,
    /// and exactly what the next SHAKE would build from its old positions).
    cached: bool,
    /// The multipliers of the last SHAKE, a first guess for the next: the
    /// constraint forces change little from step to step.
    warm: Vec<f64>,
}

impl Constraints {
    /// The rigid bonds of a model.
    pub fn new(model: &Model) -> Constraints {
        let rods: Vec<Rod> = model
            .bonds
            .iter()
            .filter_map(|b| match b.style {
                BondStyle::Rigid { r0 } => Some(Rod {
                    i: b.i,
                    j: b.j,
                    d2: r0 * r0,
                    interaction: b.interaction,
                }),
                BondStyle::Harmonic { .. } => None,
            })
            .collect();
        let m = rods.len();
        // Bonds at each particle, to find the couplings.
        let mut at: std::collections::BTreeMap<u32, Vec<(usize, f64)>> = Default::default();
        for (k, r) in rods.iter().enumerate() {
            at.entry(r.i).or_default().push((k, 1.0));
            at.entry(r.j).or_default().push((k, -1.0));
        }
        let mut couplings = Vec::new();
        let mut first: Vec<usize> = (0..m).collect();
        for (&p, list) in &at {
            for (a, &(k1, s1)) in list.iter().enumerate() {
                for &(k2, s2) in &list[..a] {
                    let (k, l) = if k1 > k2 { (k1, k2) } else { (k2, k1) };
                    if k == l {
                        continue;
                    }
                    couplings.push(Coupling {
                        k,
                        l,
                        p,
                        sign: s1 * s2,
                    });
                    first[k] = first[k].min(l);
                }
            }
        }
        let mut row = Vec::with_capacity(m + 1);
        let mut len = 0;
        for (k, &f) in first.iter().enumerate() {
            row.push(len);
            len += k - f + 1;
        }
        row.push(len);
        Constraints {
            rods,
            last_iterations: 0,
            first,
            row,
            env: vec![0.0; len],
            inv_diag: vec![0.0; m],
            couplings,
            live: vec![false; m],
            dir: vec![[0.0; 3]; m],
            x: vec![0.0; m],
            cached: false,
            warm: vec![0.0; m],
        }
    }

    /// Whether there are any.
    pub fn is_empty(&self) -> bool {
        self.rods.is_empty()
    }

    /// Forget the cached factorisation (the set of acting rods changed).
    pub fn invalidate(&mut self) {
        self.cached = false;
        self.warm.iter_mut().for_each(|l| *l = 0.0);
    }

    /// Move the ends of every live rod by multipliers `l` along `dir`
    /// (`warm`: the step's accumulated multipliers, else the last correction).
    fn displace(&self, warm: bool, pos: &mut [V3], w: &[f64]) {
        let l = if warm { &self.warm } else { &self.x };
        for (k, r) in self.rods.iter().enumerate() {
            if !self.live[k] || l[k] == 0.0 {
                continue;
            }
            let (i, j) = (r.i as usize, r.j as usize);
            for c in 0..3 {
                let d = l[k] * self.dir[k][c];
                pos[i][c] -= w[i] * d;
                pos[j][c] += w[j] * d;
            }
        }
    }

    fn select_live(&mut self, w: &[f64], active: &[bool]) {
        for (k, r) in self.rods.iter().enumerate() {
            self.live[k] =
                active[r.interaction as usize] && w[r.i as usize] + w[r.j as usize] > 0.0;
        }
    }

    #[inline]
    fn at(&self, k: usize, l: usize) -> usize {
        self.row[k] + (l - self.first[k])
    }

    /// Assemble 2 R W Rᵀ from `dir` and factor it in place (L Lᵀ). Bonds
    /// that are not live get an identity row, so their λ is 0.
    fn factor(&mut self, w: &[f64]) -> bool {
        self.env.iter_mut().for_each(|x| *x = 0.0);
        for k in 0..self.rods.len() {
            let d = self.dir[k];
            let r = self.rods[k];
            let a = self.at(k, k);
            self.env[a] = if self.live[k] {
                2.0 * (w[r.i as usize] + w[r.j as usize])
                    * (d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
            } else {
                1.0
            };
        }
        for c in &self.couplings {
            if !(self.live[c.k] && self.live[c.l]) {
                continue;
            }
            let (a, b) = (self.dir[c.k], self.dir[c.l]);
            let v = 2.0 * c.sign * w[c.p as usize] * (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
            let idx = self.at(c.k, c.l);
            self.env[idx] += v;
        }
        // Envelope Cholesky, row by row: row i holds columns first[i]..=i.
        let (first, row) = (&self.first, &self.row);
        for i in 0..self.rods.len() {
            let fi = first[i];
            let (done, rest) = self.env.split_at_mut(row[i]);
            let ri = &mut rest[..=i - fi];
            for j in fi..=i {
                let fj = first[j];
                let from = fi.max(fj);
                let mut sum = ri[j - fi];
                if j == i {
                    for v in &ri[from - fi..j - fi] {
                        sum -= v * v;
                    }
                    if !(sum > 0.0) {
                        return false;
                    }
                    ri[i - fi] = sum.sqrt();
                    self.inv_diag[i] = 1.0 / ri[i - fi];
                } else {
                    let rj = &done[row[j]..row[j + 1]];
                    for (a, b) in ri[from - fi..j - fi].iter().zip(&rj[from - fj..j - fj]) {
                        sum -= a * b;
                    }
                    ri[j - fi] = sum * self.inv_diag[j];
                }
            }
        }
        true
    }

    /// Solve L Lᵀ x = x in place.
    fn substitute(&mut self) {
        let n = self.rods.len();
        let (first, row, env, x, inv) = (
            &self.first,
            &self.row,
            &self.env,
            &mut self.x,
            &self.inv_diag,
        );
        for i in 0..n {
            let ri = &env[row[i]..row[i + 1]];
            let fi = first[i];
            let mut s = x[i];
            for (l, xk) in ri[..i - fi].iter().zip(&x[fi..i]) {
                s -= l * xk;
            }
            x[i] = s * inv[i];
        }
        for i in (0..n).rev() {
            let ri = &env[row[i]..row[i + 1]];
            let fi = first[i];
            let xi = x[i] * inv[i];
            x[i] = xi;
            for (l, xk) in ri[..i - fi].iter().zip(&mut x[fi..i]) {
                *xk -= l * xi;
            }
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
        // Linearised about the old bonds (s·r0 ≈ r0·r0): one factorisation
        // serves every pass, and after a RATTLE it is already there.
        let factored = if self.cached {
            true
        } else {
            self.select_live(w, active);
            for (k, r) in self.rods.iter().enumerate() {
                self.dir[k] = geom.delta(old[r.i as usize], old[r.j as usize]);
            }
            self.factor(w)
        };
        self.cached = false;
        self.displace(true, pos, w);
        for it in 0..MAX_ITER {
            let mut worst = 0.0f64;
            let mut worst_rod = None;
            for (k, r) in self.rods.iter().enumerate() {
                if !self.live[k] {
                    self.x[k] = 0.0;
                    continue;
                }
                let s = geom.delta(pos[r.i as usize], pos[r.j as usize]);
                let g = s[0] * s[0] + s[1] * s[1] + s[2] * s[2] - r.d2;
                let rel = g.abs() / (2.0 * r.d2);
                if !(rel <= worst) {
                    worst = rel;
                    worst_rod = Some(*r);
                }
                self.x[k] = g;
            }
            if worst <= TOL {
                self.last_iterations = it;
                // The velocities take the whole displacement at once: the
                // accumulated multipliers along the same directions.
                let inv_dt = 1.0 / dt;
                for (k, r) in self.rods.iter().enumerate() {
                    if !self.live[k] || self.warm[k] == 0.0 {
                        continue;
                    }
                    let (i, j) = (r.i as usize, r.j as usize);
                    for c in 0..3 {
                        let d = self.warm[k] * self.dir[k][c] * inv_dt;
                        vel[i][c] -= w[i] * d;
                        vel[j][c] += w[j] * d;
                    }
                }
                return Ok(());
            }
            if !factored || !worst.is_finite() || it + 1 == MAX_ITER {
                return Err(NoConvergence {
                    rod: worst_rod.unwrap_or(self.rods[0]),
                    error: worst,
                });
            }
            self.substitute();
            self.displace(false, pos, w);
            for k in 0..self.rods.len() {
                self.warm[k] += self.x[k];
            }
        }
        unreachable!("the loop returns on its last iteration")
    }

    /// RATTLE: remove the velocity components along every constraint, so
    /// that d|r|²/dt = 0, to the precision of the linear solve. Fails if a
    /// bond would still change its length by more than `TOL` of itself in
    /// one step `dt`.
    pub fn rattle(
        &mut self,
        pos: &[V3],
        vel: &mut [V3],
        w: &[f64],
        dt: f64,
        geom: &Geometry,
        active: &[bool],
    ) -> Result<(), NoConvergence> {
        self.select_live(w, active);
        for (k, r) in self.rods.iter().enumerate() {
            let (i, j) = (r.i as usize, r.j as usize);
            let d = geom.delta(pos[i], pos[j]);
            self.dir[k] = d;
            // 2 r·(v_i − v_j) = d|r|²/dt; the matrix carries the factor 2.
            self.x[k] = if self.live[k] {
                2.0 * (d[0] * (vel[i][0] - vel[j][0])
                    + d[1] * (vel[i][1] - vel[j][1])
                    + d[2] * (vel[i][2] - vel[j][2]))
            } else {
                0.0
            };
        }
        if !self.factor(w) {
            return Err(NoConvergence {
                rod: self.rods[0],
                error: f64::NAN,
            });
        }
        // Positions do not move until the next SHAKE, whose matrix this is.
        self.cached = true;
        self.substitute();
        for (k, r) in self.rods.iter().enumerate() {
            if !self.live[k] {
                continue;
            }
            let (i, j) = (r.i as usize, r.j as usize);
            let l = self.x[k];
            for c in 0..3 {
                vel[i][c] -= w[i] * l * self.dir[k][c];
                vel[j][c] += w[j] * l * self.dir[k][c];
            }
        }
        for (k, r) in self.rods.iter().enumerate() {
            if !self.live[k] {
                continue;
            }
            let (i, j) = (r.i as usize, r.j as usize);
            let d = self.dir[k];
            let rv = d[0] * (vel[i][0] - vel[j][0])
                + d[1] * (vel[i][1] - vel[j][1])
                + d[2] * (vel[i][2] - vel[j][2]);
            let rel = rv.abs() * dt / r.d2;
            if !(rel <= 1e3 * TOL) {
                return Err(NoConvergence {
                    rod: *r,
                    error: rel,
                });
            }
        }
        Ok(())
    }
}
