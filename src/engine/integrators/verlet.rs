//! Velocity Verlet, with the Langevin baths' exact Ornstein–Uhlenbeck half
//! steps before and after it (OBABO) and the particles' spins kicked with
//! their torques.

use rayon::prelude::*;

use super::Phase;
use crate::engine::neighbors::{parallel, CHUNK};
use crate::engine::state::State;
use crate::potentials::vector::V3;

/// One chunk of positions, velocities, forces and inverse masses.
type KickDriftChunk<'a> = (((&'a mut [V3], &'a mut [V3]), &'a [V3]), &'a [f64]);

/// Velocity Verlet.
#[derive(Debug, Clone)]
pub struct Verlet {
    /// Constraint weights, 1/m (1/kg; 0 for frozen particles).
    pub(super) weight: Vec<f64>,
}

impl Verlet {
    pub(super) fn new(state: &State) -> Verlet {
        Verlet {
            weight: state.inv_mass.clone(),
        }
    }

    /// O, half a B (kick) and A (drift).
    pub(super) fn advance(&mut self, state: &mut State, p: &Phase) {
        let dt = p.dt;
        baths(state, p, 0);
        state.spin_kick(0.5 * dt);
        let State {
            pos,
            vel,
            force,
            inv_mass,
            mobile,
            ..
        } = state;
        if !parallel(pos.len()) {
            for &i in mobile.iter() {
                let i = i as usize;
                kick_drift(&mut pos[i], &mut vel[i], force[i], inv_mass[i], dt);
            }
        } else {
            pos.par_chunks_mut(CHUNK)
                .zip(vel.par_chunks_mut(CHUNK))
                .zip(force.par_chunks(CHUNK))
                .zip(inv_mass.par_chunks(CHUNK))
                .for_each(|(((p, v), f), w): KickDriftChunk| {
                    for k in 0..p.len() {
                        kick_drift(&mut p[k], &mut v[k], f[k], w[k], dt);
                    }
                });
        }
    }

    /// The other half B, and O.
    pub(super) fn complete(&mut self, state: &mut State, p: &Phase) {
        let dt = p.dt;
        let State {
            vel,
            force,
            inv_mass,
            mobile,
            ..
        } = &mut *state;
        let kick = |((v, f), w): ((&mut [V3], &[V3]), &[f64])| {
            for k in 0..v.len() {
                half_kick(&mut v[k], f[k], w[k], dt);
            }
        };
        if !parallel(vel.len()) {
            for &i in mobile.iter() {
                let i = i as usize;
                half_kick(&mut vel[i], force[i], inv_mass[i], dt);
            }
        } else {
            vel.par_chunks_mut(CHUNK)
                .zip(force.par_chunks(CHUNK))
                .zip(inv_mass.par_chunks(CHUNK))
                .for_each(kick);
        }
        state.spin_kick(0.5 * dt);
        baths(state, p, 1);
    }
}

/// Half a step of every active Langevin bath.
fn baths(state: &mut State, p: &Phase, phase: u64) {
    for t in p.baths {
        if p.active[t.interaction as usize] {
            t.half_step(state, 0.5 * p.dt, p.step, phase, p.dim);
        }
    }
}

/// Half kick of velocity Verlet: v += ½ dt F w, with w = 1/m (m/s).
#[inline]
fn half_kick(v: &mut V3, f: V3, w: f64, dt: f64) {
    for c in 0..3 {
        v[c] += 0.5 * dt * f[c] * w;
    }
}

/// Half kick and drift: v += ½ dt F w, then x += dt v. A particle with
/// w = 0 (frozen, or without mass) is left alone.
#[inline]
fn kick_drift(p: &mut V3, v: &mut V3, f: V3, w: f64, dt: f64) {
    if w == 0.0 {
        return;
    }
    half_kick(v, f, w, dt);
    for c in 0..3 {
        p[c] += dt * v[c];
    }
}
