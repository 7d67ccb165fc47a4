//! Weakly compressible SPH.
//!
//! Density by the continuity equation, dρ_i/dt = Σ_j m_j v_ij · ∇_i W_ij;
//! pressure by the Tait equation; momentum
//! dv_i/dt = −Σ_j m_j (p_i/ρ_i² + p_j/ρ_j² + Π_ij) ∇_i W_ij
//!           + Σ_j m_j (μ_i + μ_j)/(ρ_i ρ_j) · (r_ij · ∇_i W_ij)/(r² + η²) · v_ij,
//! with Monaghan's artificial viscosity Π_ij and Morris's laminar term.
//! With `delta` the continuity equation of a fluid particle gains the
//! density diffusion of Molteni & Colagrossi (2009) from the other fluid
//! particles, 2 δ h c0 Σ_j (m_j/ρ_j) (ρ_i − ρ_j) (r_ij · ∇_i W_ij)/r², which
//! tends to δ h c0 ∇²ρ: it damps the high-frequency pressure noise of
//! weakly compressible SPH and conserves the mass Σ (m_i/ρ_i) ρ_i.
//! Frozen particles of the set are boundary particles: their density
//! evolves by the same continuity sum (never below ρ0), and their pressure
//! pushes the fluid back (dynamic boundary particles); in the viscous term
//! they move at 2 v_w − ṽ, ṽ the fluid velocity interpolated at them, which
//! puts the no-slip condition on the wall surface (Adami, Hu & Adams 2012).
//! In 2-D the masses
//! are spread over the slab thickness, so that densities are in kg/m³.

use crate::model::{BoundMethod, Selection};
use crate::potentials::methods::Sph;

use super::super::geometry::Geometry;
use super::super::neighbors::NeighborList;
use super::super::state::State;
use super::smoothing::Smoothing;
use super::{add_rates, rows, Context, Kernel};
use crate::potentials::vector::V3;

/// An SPH kernel ready to evaluate.
#[derive(Debug, Clone)]
pub struct SphTerm {
    /// Its parameters.
    p: Sph,
    /// Density column (kg/m³).
    density: u32,
    w: Smoothing,
    /// Tait's B = ρ0 c0² / γ, Pa.
    b: f64,
    /// p/ρ² of each particle in the last evaluation, m⁵/(kg·s²) (scratch):
    /// computed once per particle, not once per pair.
    pressure: Vec<f64>,
    /// Acceleration of each particle (scratch), m/s².
    out: Vec<V3>,
    /// Density rate of each particle (scratch), kg/(m³·s).
    drho: Vec<f64>,
    /// Whether each particle belongs to the set.
    member: Vec<bool>,
    /// Velocity a boundary particle shows the fluid's viscous term,
    /// 2 v_w − ṽ with ṽ the kernel-weighted velocity of the fluid around
    /// it (Adami et al. 2012): no slip at the wall surface (scratch).
    ghost: Vec<V3>,
}

impl Kernel for SphTerm {
    type Decl = Sph;

    /// Compiled for the particles of both sides of the kernel (its set).
    fn new(p: Sph, bound: &BoundMethod, cx: &Context) -> SphTerm {
        let n = cx.n;
        let mut member = vec![false; n];
        for x in [&cx.kernel.a, &cx.kernel.b] {
            match x {
                Selection::All => member.iter_mut().for_each(|m| *m = true),
                Selection::Members(v) => v.iter().for_each(|&i| member[i as usize] = true),
            }
        }
        SphTerm {
            member,
            ghost: vec![[0.0; 3]; n],
            p,
            density: bound.column("density"),
            w: Smoothing::new(p.kernel, p.h, cx.dimension),
            b: p.rho0 * p.c0 * p.c0 / p.exponent,
            pressure: vec![0.0; n],
            out: vec![[0.0; 3]; n],
            drho: vec![0.0; n],
        }
    }

    fn apply(&mut self, bit: u16, state: &mut State, nl: &NeighborList, geom: &Geometry) {
        self.forces(bit, state, nl, geom);
    }

    fn rates(
        &mut self,
        bit: u16,
        pos: &[V3],
        state: &mut State,
        nl: &NeighborList,
        geom: &Geometry,
    ) {
        self.density_rates(bit, pos, state, nl, geom);
    }

    fn after_update(&self, state: &mut State) {
        self.clamp_boundary(state);
    }
}

impl SphTerm {
    /// Pressure at density ρ, Pa.
    #[inline]
    pub fn pressure(&self, rho: f64) -> f64 {
        let x = rho / self.p.rho0;
        let e = self.p.exponent;
        let rel = if e == 1.0 {
            x - 1.0
        } else if e == 7.0 {
            let x2 = x * x;
            x2 * x2 * x2 * x - 1.0
        } else {
            x.powf(e) - 1.0
        };
        self.b * rel + self.p.background
    }

    fn forces(&mut self, bit: u16, state: &mut State, nl: &NeighborList, geom: &Geometry) {
        let dc = self.density as usize;
        {
            let rho = &state.props[dc];
            let mut pressure = std::mem::take(&mut self.pressure);
            for (p, &r) in pressure.iter_mut().zip(rho) {
                // NaN for particles outside the fluid (they carry no density).
                *p = self.pressure(r) / (r * r);
            }
            self.pressure = pressure;
        }
        let State {
            pos,
            vel,
            mass,
            frozen,
            props,
            ..
        } = &*state;
        let rho = &props[dc];
        let (w, p) = (&self.w, &self.p);
        let support2 = (2.0 * p.h) * (2.0 * p.h);
        let eta2 = 0.01 * p.h * p.h;
        let inv_t = 1.0 / p.thickness;
        let member = &self.member;
        if p.mu > 0.0 {
            rows(&mut self.ghost, |i, g| {
                *g = vel[i];
                if !(frozen[i] && member[i]) {
                    return;
                }
                let (mut sw, mut sv) = (0.0, [0.0; 3]);
                for nb in nl.row(i) {
                    let j = nb.j as usize;
                    if nb.kernels & bit == 0 || frozen[j] {
                        continue;
                    }
                    let d = geom.delta(pos[i], pos[j]);
                    let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                    if r2 < support2 {
                        let wij = w.w(r2.sqrt());
                        sw += wij;
                        for c in 0..3 {
                            sv[c] += wij * vel[j][c];
                        }
                    }
                }
                if sw > 0.0 {
                    for c in 0..3 {
                        g[c] = 2.0 * vel[i][c] - sv[c] / sw;
                    }
                }
            });
        }
        let (pr, ghost) = (&self.pressure, &self.ghost);
        rows(&mut self.out, |i, slot| {
            *slot = [0.0; 3];
            if frozen[i] {
                return;
            }
            if !member[i] {
                return;
            }
            let (xi, vi, ri, pi_r2) = (pos[i], vel[i], rho[i], pr[i]);
            let mut acc = [0.0; 3];
            for nb in nl.row(i) {
                if nb.kernels & bit == 0 {
                    continue;
                }
                let j = nb.j as usize;
                let d = geom.delta(xi, pos[j]);
                let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                if r2 >= support2 {
                    continue;
                }
                let g = w.grad_over_r(r2.sqrt());
                let vj = vel[j];
                let v = [vi[0] - vj[0], vi[1] - vj[1], vi[2] - vj[2]];
                let vr = v[0] * d[0] + v[1] * d[1] + v[2] * d[2];
                let mj = mass[j] * inv_t;
                let rj = rho[j];
                let mut s = pi_r2 + pr[j];
                if p.alpha > 0.0 && vr < 0.0 {
                    let mu = p.h * vr / (r2 + eta2);
                    s -= p.alpha * p.c0 * mu / (0.5 * (ri + rj));
                }
                let radial = -mj * s * g;
                if p.mu > 0.0 {
                    let visc = mj * 2.0 * p.mu / (ri * rj) * g * r2 / (r2 + eta2);
                    let vj = if frozen[j] { ghost[j] } else { vj };
                    for c in 0..3 {
                        acc[c] += visc * (vi[c] - vj[c]);
                    }
                }
                for c in 0..3 {
                    acc[c] += radial * d[c];
                }
            }
            *slot = acc;
        });
        let State {
            force,
            mass,
            frozen,
            ..
        } = state;
        for (i, a) in self.out.iter().enumerate() {
            if !frozen[i] {
                for c in 0..3 {
                    force[i][c] += mass[i] * a[c];
                }
            }
        }
    }

    /// The continuity equation, dρ_i/dt = Σ_j m_j v_ij · ∇_i W_ij, at
    /// positions `pos` (the start of the step) with the state's
    /// velocities (the half step): density and velocity then advance as the
    /// positions and velocities of Störmer–Verlet, which keeps sound waves
    /// stable (a density advanced with full-step velocities grows them).
    fn density_rates(
        &mut self,
        bit: u16,
        pos: &[V3],
        state: &mut State,
        nl: &NeighborList,
        geom: &Geometry,
    ) {
        let State {
            vel,
            mass,
            frozen,
            props,
            ..
        } = &*state;
        let rho = &props[self.density as usize];
        let w = &self.w;
        let support2 = (2.0 * self.p.h) * (2.0 * self.p.h);
        let inv_t = 1.0 / self.p.thickness;
        // The diffusion acts between fluid particles only (boundary
        // particles hold their own density law).
        let diffusion = 2.0 * self.p.delta * self.p.h * self.p.c0;
        let member = &self.member;
        rows(&mut self.drho, |i, rate| {
            *rate = 0.0;
            let (xi, vi) = (pos[i], vel[i]);
            let diffuse = diffusion > 0.0 && member[i] && !frozen[i];
            for nb in nl.row(i) {
                if nb.kernels & bit == 0 {
                    continue;
                }
                let j = nb.j as usize;
                let d = geom.delta(xi, pos[j]);
                let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                if r2 >= support2 {
                    continue;
                }
                let vj = vel[j];
                let vr = (vi[0] - vj[0]) * d[0] + (vi[1] - vj[1]) * d[1] + (vi[2] - vj[2]) * d[2];
                let g = w.grad_over_r(r2.sqrt());
                let mj = mass[j] * inv_t;
                *rate += mj * g * vr;
                if diffuse && member[j] && !frozen[j] {
                    // (r_ij · ∇_i W_ij)/r² = g.
                    *rate += diffusion * mj / rho[j] * (rho[i] - rho[j]) * g;
                }
            }
        });
        add_rates(&mut state.rates[self.density as usize], &self.drho);
    }

    /// Boundary particles never fall below the reference density, so that
    /// a wall never pulls the fluid in.
    fn clamp_boundary(&self, state: &mut State) {
        let dc = self.density as usize;
        let State { frozen, props, .. } = state;
        for ((r, &f), &m) in props[dc].iter_mut().zip(frozen.iter()).zip(&self.member) {
            if f && m && *r < self.p.rho0 {
                *r = self.p.rho0;
            }
        }
    }
}
