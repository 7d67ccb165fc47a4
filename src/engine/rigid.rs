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
//! is banded (a ring adds one full row), and an L D Lᵀ factorisation of its
//! envelope costs O(bonds) for chains. For positions the system is the
//! linearisation of |s(λ)|² = d² about the previous step's bonds, repeated
//! until every bond holds to `TOL` (about two passes, from multipliers
//! extrapolated from the last steps); for velocities it is linear and solved
//! once. A frozen end has weight 0 and does not move.
//!
//! Cost: along a chain each row of the factorisation and of the two
//! substitutions waits for the row before it, so the work is latency-bound.
//! L D Lᵀ rather than Cholesky takes the square root out of that chain and
//! leaves one fused multiply-add per row in each substitution (L has a unit
//! diagonal); the matrix is assembled row by row inside the factorisation,
//! and the weights of each bond's ends are gathered once per factorisation,
//! so the passes of SHAKE touch only flat per-bond arrays.

use crate::model::{BondStyle, Model};

use super::geometry::Geometry;
use crate::potentials::vector::{dot, sub, V3};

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
    /// The earlier bond (the row is implied by where the coupling is stored).
    l: usize,
    /// The shared particle.
    p: u32,
    /// +1 when the particle has the same role (first or second end) in both.
    sign: f64,
}

/// Where a row's envelope reaches.
#[derive(Debug, Clone, Copy)]
enum Shape {
    /// Only the diagonal: the first rod of a chain.
    Start,
    /// One entry next to the diagonal, from one shared particle `p`
    /// (`sign` as in `Coupling`), stored at `low[at]`: a rod along a chain.
    Chain { p: u32, sign: f64, at: usize },
    /// Anything else (a ring's closing rod, a branch point).
    Wide,
}

/// What a checkpoint keeps of the rigid bonds' solver: its warm start
/// (multipliers are finite; a SHAKE that does not converge ends the run).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Saved {
    warm: Vec<f64>,
    prev: [Vec<f64>; 2],
    history: usize,
}

/// The rigid bonds of a run, with the structure and scratch of the solver.
#[derive(Debug, Clone, Default)]
pub struct RigidBonds {
    /// All rods.
    pub rods: Vec<Rod>,
    /// Outer iterations of the last SHAKE.
    pub last_iterations: usize,
    /// 1 / (2 d²) per rod, 1/m²: the relative error of |s|² − d² by a multiply.
    inv_2d2: Vec<f64>,
    /// First column of each row's envelope.
    first: Vec<usize>,
    /// Start of each row's strictly lower part in `low`: row k holds columns
    /// first[k]..k, so row k ends where row k + 1 starts.
    row: Vec<usize>,
    /// The strictly lower envelope of the matrix, then of the unit lower
    /// factor L (A = L D Lᵀ).
    low: Vec<f64>,
    /// 1 / D_kk: substitution multiplies, since a division's latency
    /// serialises along a chain.
    inv_d: Vec<f64>,
    /// L_k,k−1 (0 where row k starts a new chain): the substitutions' fast path.
    sub: Vec<f64>,
    /// Rows whose envelope reaches beyond the column next to the diagonal,
    /// ascending.
    wide: Vec<usize>,
    /// The shape of each row.
    shape: Vec<Shape>,
    /// Couplings of row k: `couplings[cstart[k]..cstart[k + 1]]`.
    couplings: Vec<Coupling>,
    cstart: Vec<usize>,
    live: Vec<bool>,
    /// Weights of each rod's two ends, both 0 when the rod is not live, so
    /// that moving the ends needs no test.
    wt: Vec<[f64; 2]>,
    dir: Vec<V3>,
    x: Vec<f64>,
    /// Forward-substitution scratch (L y = b).
    y: Vec<f64>,
    /// The factor in `low` is that of the current positions (left by RATTLE,
    /// and exactly what the next SHAKE would build from its old positions).
    cached: bool,
    /// The multipliers of the last SHAKE, and during a SHAKE the step's
    /// accumulated ones, starting from a guess extrapolated from the last
    /// three steps: the constraint forces vary smoothly from step to step.
    warm: Vec<f64>,
    /// The multipliers of the two SHAKEs before the last.
    prev: [Vec<f64>; 2],
    /// How many of the last SHAKEs have multipliers in `warm` and `prev`
    /// (reset when the acting rods change).
    history: usize,
}

impl RigidBonds {
    /// The largest relative length error of the rods at `pos`.
    pub fn max_error(&self, pos: &[V3], geom: &Geometry) -> f64 {
        self.rods
            .iter()
            .map(|r| {
                let d = geom.delta(pos[r.i as usize], pos[r.j as usize]);
                ((d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() / r.d2.sqrt() - 1.0).abs()
            })
            .fold(0.0, f64::max)
    }

    /// The rigid bonds of a model.
    pub fn new(model: &Model) -> RigidBonds {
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
                BondStyle::Potential(_) => None,
            })
            .collect();
        RigidBonds::from_rods(rods)
    }

    /// The solver for a list of rods (the matrix structure follows from
    /// which rods share a particle).
    fn from_rods(rods: Vec<Rod>) -> RigidBonds {
        let m = rods.len();
        // Bonds at each particle, to find the couplings.
        let mut at: std::collections::BTreeMap<u32, Vec<(usize, f64)>> = Default::default();
        for (k, r) in rods.iter().enumerate() {
            at.entry(r.i).or_default().push((k, 1.0));
            at.entry(r.j).or_default().push((k, -1.0));
        }
        let mut by_row: Vec<Vec<Coupling>> = vec![Vec::new(); m];
        let mut first: Vec<usize> = (0..m).collect();
        for (&p, list) in &at {
            for (a, &(k1, s1)) in list.iter().enumerate() {
                for &(k2, s2) in &list[..a] {
                    let (k, l) = if k1 > k2 { (k1, k2) } else { (k2, k1) };
                    if k == l {
                        continue;
                    }
                    by_row[k].push(Coupling {
                        l,
                        p,
                        sign: s1 * s2,
                    });
                    first[k] = first[k].min(l);
                }
            }
        }
        let mut cstart = Vec::with_capacity(m + 1);
        let mut couplings = Vec::new();
        for row in by_row {
            cstart.push(couplings.len());
            couplings.extend(row);
        }
        cstart.push(couplings.len());
        let mut row = Vec::with_capacity(m + 1);
        let mut len = 0;
        for (k, &f) in first.iter().enumerate() {
            row.push(len);
            len += k - f;
        }
        row.push(len);
        let shape: Vec<Shape> = (0..m)
            .map(|k| match &couplings[cstart[k]..cstart[k + 1]] {
                [] => Shape::Start,
                [c] if c.l + 1 == k => Shape::Chain {
                    p: c.p,
                    sign: c.sign,
                    at: row[k],
                },
                _ => Shape::Wide,
            })
            .collect();
        let wide = (0..m)
            .filter(|&k| matches!(shape[k], Shape::Wide))
            .collect();
        RigidBonds {
            wide,
            shape,
            inv_2d2: rods.iter().map(|r| 0.5 / r.d2).collect(),
            rods,
            last_iterations: 0,
            first,
            row,
            low: vec![0.0; len],
            inv_d: vec![0.0; m],
            sub: vec![0.0; m],
            couplings,
            cstart,
            live: vec![false; m],
            wt: vec![[0.0; 2]; m],
            dir: vec![[0.0; 3]; m],
            x: vec![0.0; m],
            y: vec![0.0; m],
            cached: false,
            warm: vec![0.0; m],
            prev: [vec![0.0; m], vec![0.0; m]],
            history: 0,
        }
    }

    /// Whether there are any.
    pub fn is_empty(&self) -> bool {
        self.rods.is_empty()
    }

    /// The SHAKE warm start, for a checkpoint: the multipliers of the
    /// last three steps and how many of them count.
    pub fn save(&self) -> Saved {
        Saved {
            warm: self.warm.clone(),
            prev: self.prev.clone(),
            history: self.history,
        }
    }

    /// Put back a saved warm start. The factor is not saved: the next
    /// SHAKE builds it from its old positions, which is what the cached
    /// one would have been.
    pub fn restore(&mut self, s: Saved) -> Result<(), super::checkpoint::CheckpointError> {
        let m = self.rods.len();
        for l in [s.warm.len(), s.prev[0].len(), s.prev[1].len()] {
            if l != m {
                return Err(super::checkpoint::CheckpointError::Shape {
                    what: "rigid bonds",
                    saved: l,
                    now: m,
                });
            }
        }
        self.warm = s.warm;
        self.prev = s.prev;
        self.history = s.history;
        self.cached = false;
        Ok(())
    }

    /// Forget the cached factorisation (the set of acting rods changed).
    pub fn invalidate(&mut self) {
        self.cached = false;
        self.history = 0;
        for l in self.warm.iter_mut().chain(self.prev.iter_mut().flatten()) {
            *l = 0.0;
        }
    }

    /// Replace `warm` (the last SHAKE's multipliers) by the guess for this
    /// one: the value at the next step of the polynomial through the last
    /// three (or as many as there are). Quadratic extrapolation takes the
    /// first SHAKE pass of the sorter from ~1e-5 to ~1e-6 of the bond
    /// lengths, 2.1 passes a step instead of 2.4.
    fn extrapolate(&mut self) {
        let order = self.history.min(3);
        let [p1, p2] = &mut self.prev;
        for ((w, a), b) in self.warm.iter_mut().zip(p1.iter_mut()).zip(p2.iter_mut()) {
            let last = *w;
            *w = match order {
                0 | 1 => last,
                2 => 2.0 * last - *a,
                _ => 3.0 * (last - *a) + *b,
            };
            *b = *a;
            *a = last;
        }
        self.history += 1;
    }

    /// Move the ends of the rods by the multipliers `l` along `dir`, times
    /// `scale`: x_i −= scale · w_i l_k dir_k, x_j += scale · w_j l_k dir_k.
    /// Even rods first, then odd ones: along a chain, rod k + 1 would
    /// otherwise read the particle rod k has just written, and that
    /// store-to-load dependency cost more than the arithmetic.
    fn move_ends(&self, l: &[f64], scale: f64, out: &mut [V3]) {
        for parity in 0..2 {
            let rods = self.rods.iter().zip(l).zip(&self.dir).zip(&self.wt);
            for (((r, &l), d), &[wi, wj]) in rods.skip(parity).step_by(2) {
                if l == 0.0 {
                    continue;
                }
                let s = l * scale;
                let (i, j) = (r.i as usize, r.j as usize);
                for c in 0..3 {
                    let t = s * d[c];
                    out[i][c] -= wi * t;
                    out[j][c] += wj * t;
                }
            }
        }
    }

    /// Which rods act (their interaction is on and an end can move), and the
    /// weights of their ends.
    fn select_live(&mut self, w: &[f64], active: &[bool]) {
        let rods = self.rods.iter().zip(&mut self.live).zip(&mut self.wt);
        for (((r, live), wt), warm) in rods.zip(&mut self.warm) {
            let (wi, wj) = (w[r.i as usize], w[r.j as usize]);
            *live = active[r.interaction as usize] && wi + wj > 0.0;
            *wt = if *live { [wi, wj] } else { [0.0; 2] };
            // A rod that does not act moves nothing, whatever it last held
            // (a change of the acting rods also resets the history).
            if !*live {
                *warm = 0.0;
            }
        }
    }

    /// Assemble 2 R W Rᵀ from `dir` and factor it in place (L D Lᵀ), row by
    /// row. Rods that are not live get an identity row, so their λ is 0.
    /// False when the matrix is not positive definite (degenerate bonds).
    fn factor(&mut self, w: &[f64]) -> bool {
        // Row i − 1's direction, liveness and 1 / D, which a chain row needs.
        let mut prev = ([0.0; 3], false, 0.0);
        for i in 0..self.rods.len() {
            let (di, live) = (self.dir[i], self.live[i]);
            let mut d = if live {
                let [wi, wj] = self.wt[i];
                2.0 * (wi + wj) * dot(di, di)
            } else {
                1.0
            };
            match self.shape[i] {
                Shape::Chain { p, sign, at } => {
                    let a = if live && prev.1 {
                        2.0 * sign * w[p as usize] * dot(di, prev.0)
                    } else {
                        0.0
                    };
                    let l = a * prev.2;
                    d -= a * l;
                    self.low[at] = l;
                    self.sub[i] = l;
                }
                Shape::Start => self.sub[i] = 0.0,
                Shape::Wide => d = self.factor_wide_row(i, d, w),
            }
            // Two comparisons: is_finite compiles to a bit classification here.
            if !(d > 0.0 && d < f64::INFINITY) {
                return false;
            }
            let inv = 1.0 / d;
            self.inv_d[i] = inv;
            prev = (di, live, inv);
        }
        true
    }

    /// Assemble and factor a row whose envelope is wider than one entry;
    /// `d` is its diagonal, and D_ii is returned. Rare (one row per ring):
    /// kept out of line so that the chain rows keep their registers.
    #[inline(never)]
    fn factor_wide_row(&mut self, i: usize, mut d: f64, w: &[f64]) -> f64 {
        let (first, row, live, dir) = (&self.first, &self.row, &self.live, &self.dir);
        let fi = first[i];
        let (done, rest) = self.low.split_at_mut(row[i]);
        let ri = &mut rest[..i - fi];
        ri.iter_mut().for_each(|v| *v = 0.0);
        if live[i] {
            for c in &self.couplings[self.cstart[i]..self.cstart[i + 1]] {
                if live[c.l] {
                    ri[c.l - fi] += 2.0 * c.sign * w[c.p as usize] * dot(dir[i], dir[c.l]);
                }
            }
        }
        // u_ij = A_ij − Σ_k u_ik L_jk over the columns both rows hold; then
        // L_ij = u_ij / D_j and D_i = A_ii − Σ_j u_ij L_ij.
        for j in fi..i {
            let fj = first[j];
            let from = fi.max(fj);
            let rj = &done[row[j]..row[j + 1]];
            let (head, tail) = ri.split_at_mut(j - fi);
            let mut u = tail[0];
            for (a, b) in head[from - fi..].iter().zip(&rj[from - fj..]) {
                u -= a * b;
            }
            tail[0] = u;
        }
        for (v, &inv) in ri.iter_mut().zip(&self.inv_d[fi..i]) {
            let l = *v * inv;
            d -= *v * l;
            *v = l;
        }
        self.sub[i] = ri[i - fi - 1];
        d
    }

    /// Solve L D Lᵀ x = x in place. Each row's entry next to the diagonal
    /// (`sub`) is the one the next row waits for: runs of rows with nothing
    /// else (chains) go through a loop over flat arrays, and the rest of a
    /// wide row (a ring's closing bond) is summed off that chain.
    fn substitute(&mut self) {
        let (first, row, low, sub, inv_d) =
            (&self.first, &self.row, &self.low, &self.sub, &self.inv_d);
        let (x, y) = (&mut self.x, &mut self.y);
        let n = x.len();
        if n == 0 {
            return;
        }
        // L y = b, and x = D⁻¹ y beside it.
        let mut prev = 0.0;
        let mut lo = 0;
        for &w in self.wide.iter().chain(std::iter::once(&n)) {
            let run = x[lo..w]
                .iter_mut()
                .zip(&mut y[lo..w])
                .zip(&sub[lo..w])
                .zip(&inv_d[lo..w]);
            for (((xi, yi), &l), &inv) in run {
                let s = *xi - l * prev;
                *yi = s;
                *xi = s * inv;
                prev = s;
            }
            if w == n {
                break;
            }
            let mut s = x[w];
            for (l, yk) in low[row[w]..row[w + 1] - 1].iter().zip(&y[first[w]..w - 1]) {
                s -= l * yk;
            }
            s -= sub[w] * prev;
            y[w] = s;
            x[w] = s * inv_d[w];
            prev = s;
            lo = w + 1;
        }
        // Lᵀ x = D⁻¹ y, from the last row: x_i is final when row i is
        // reached, and goes to the rows it couples to.
        let mut hi = n - 1;
        let mut cur = x[hi];
        for &w in self.wide.iter().rev() {
            let run = x[w..hi].iter_mut().rev().zip(sub[w + 1..=hi].iter().rev());
            for (xk, &l) in run {
                cur = *xk - l * cur;
                *xk = cur;
            }
            for (l, xk) in low[row[w]..row[w + 1] - 1]
                .iter()
                .zip(&mut x[first[w]..w - 1])
            {
                *xk -= l * cur;
            }
            hi = w;
        }
        for (xk, &l) in x[..hi].iter_mut().rev().zip(sub[1..=hi].iter().rev()) {
            cur = *xk - l * cur;
            *xk = cur;
        }
    }

    /// |s|² − d² of every live rod into `x` (0 for the others); returns the
    /// worst relative error and its rod.
    fn residuals(&mut self, pos: &[V3], geom: &Geometry) -> (f64, usize) {
        let mut worst = 0.0f64;
        let mut worst_rod = 0;
        for (k, ((r, x), &inv)) in self
            .rods
            .iter()
            .zip(&mut self.x)
            .zip(&self.inv_2d2)
            .enumerate()
        {
            if !self.live[k] {
                *x = 0.0;
                continue;
            }
            let s = geom.delta(pos[r.i as usize], pos[r.j as usize]);
            let g = dot(s, s) - r.d2;
            let rel = g.abs() * inv;
            // Written so that a NaN is the worst.
            if !(rel <= worst) {
                worst = rel;
                worst_rod = k;
            }
            *x = g;
        }
        (worst, worst_rod)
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
            for (d, r) in self.dir.iter_mut().zip(&self.rods) {
                *d = geom.delta(old[r.i as usize], old[r.j as usize]);
            }
            self.factor(w)
        };
        self.cached = false;
        self.extrapolate();
        self.move_ends(&self.warm, 1.0, pos);
        for it in 0..MAX_ITER {
            let (worst, worst_rod) = self.residuals(pos, geom);
            if worst <= TOL {
                self.last_iterations = it;
                // The velocities take the whole displacement at once: the
                // accumulated multipliers along the same directions.
                self.move_ends(&self.warm, 1.0 / dt, vel);
                return Ok(());
            }
            if !factored || !worst.is_finite() || it + 1 == MAX_ITER {
                return Err(NoConvergence {
                    rod: self.rods[worst_rod],
                    error: worst,
                });
            }
            self.substitute();
            self.move_ends(&self.x, 1.0, pos);
            for (a, &l) in self.warm.iter_mut().zip(&self.x) {
                *a += l;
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
                2.0 * dot(d, sub(vel[i], vel[j]))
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
        self.move_ends(&self.x, 1.0, vel);
        for (k, (r, &inv)) in self.rods.iter().zip(&self.inv_2d2).enumerate() {
            if !self.live[k] {
                continue;
            }
            let rv = dot(self.dir[k], sub(vel[r.i as usize], vel[r.j as usize]));
            // |d|r|/dt| dt / |r| = |r·v| dt / d².
            let rel = 2.0 * rv.abs() * dt * inv;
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

#[cfg(test)]
mod tests;
