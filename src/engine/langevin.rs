//! `fix langevin`: the Langevin bath.
//!
//! Under velocity Verlet, each step begins and ends with half a step of the
//! exact Ornstein–Uhlenbeck process dv = −(γ/m) v dt + √(2γ k_B T)/m dW:
//! v ← c v + √((1 − c²) k_B T / m) ξ with c = exp(−γ Δt / 2m) (the OBABO
//! splitting). Free particles then hold equipartition exactly and diffuse
//! with D = k_B T / γ. Under the overdamped integrator the fix is a drag γ
//! and the Brownian displacement √(2 γ k_B T Δt) ξ / γ_total.

use crate::model::{FixStyle, Model};

use super::noise::Noise;
use super::state::State;

/// Boltzmann's constant, J/K.
pub const K_B: f64 = 1.380_649e-23;

/// One Langevin fix, compiled.
#[derive(Debug, Clone)]
pub struct Langevin {
    /// Model interaction index.
    pub interaction: u32,
    /// Particles it acts on.
    pub on: Vec<u32>,
    /// Types whose particles it follows (see `model::Fix::on_types`).
    pub types: Option<Vec<u32>>,
    /// Temperature, K.
    pub temperature: f64,
    /// Friction per particle, kg/s.
    pub gamma: f64,
    noise: Noise,
}

impl Langevin {
    /// The Langevin fixes of a model, with noise streams of this run.
    pub fn compile(model: &Model) -> Vec<Langevin> {
        let seed = model.realization.seed.unwrap_or(model.scene.seed);
        let run = model.realization.run_index.unwrap_or(0);
        let n = model.particles.len();
        model
            .fixes
            .iter()
            .filter_map(|f| match f.style {
                FixStyle::Langevin { temperature, gamma } => Some(Langevin {
                    interaction: f.interaction,
                    on: super::forces::sorted_if_typed(
                        super::forces::members(&f.on, n),
                        &f.on_types,
                    ),
                    types: f.on_types.clone(),
                    temperature,
                    gamma,
                    noise: Noise::new(seed, run, f.interaction),
                }),
                _ => None,
            })
            .collect()
    }

    /// Half a step (`half` = Δt/2, s) of the velocity process; `phase`
    /// tells the two halves of step `step` apart.
    pub fn half_step(&self, state: &mut State, half: f64, step: u64, phase: u64, dim: usize) {
        let State {
            vel, mass, frozen, ..
        } = state;
        for &i in &self.on {
            let i = i as usize;
            if frozen[i] {
                continue;
            }
            let m = mass[i];
            let c = (-self.gamma * half / m).exp();
            let s = ((1.0 - c * c) * K_B * self.temperature / m).sqrt();
            for k in 0..dim {
                let xi = self.noise.normal(2 * step + phase, i as u64, k as u64);
                vel[i][k] = c * vel[i][k] + s * xi;
            }
        }
    }

    /// The Brownian displacement of one overdamped step over `dt` (s) for
    /// particles whose total drag is `gamma_total` (kg/s), added to the
    /// positions and, as a velocity, to the velocities.
    pub fn kick_overdamped(
        &self,
        state: &mut State,
        gamma_total: &[f64],
        dt: f64,
        step: u64,
        dim: usize,
    ) {
        let State {
            pos, vel, frozen, ..
        } = state;
        let q = (2.0 * self.gamma * K_B * self.temperature * dt).sqrt();
        for &i in &self.on {
            let i = i as usize;
            if frozen[i] {
                continue;
            }
            let s = q / gamma_total[i];
            for k in 0..dim {
                let dx = s * self.noise.normal(2 * step, i as u64, k as u64);
                pos[i][k] += dx;
                vel[i][k] += dx / dt;
            }
        }
    }
}
