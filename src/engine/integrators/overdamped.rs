//! Overdamped (Brownian) dynamics: no inertia, v = F/γ + u, with the
//! Langevin baths' Brownian displacements.

use super::Phase;
use crate::engine::error::{EngineError, SetupError};
use crate::engine::forces::Forces;
use crate::engine::langevin::Langevin;
use crate::engine::state::State;
use crate::potentials::vector::V3;

/// Inertia-free motion.
#[derive(Debug, Clone)]
pub struct Overdamped {
    /// Drag coefficient per particle, kg/s.
    gamma: Vec<f64>,
    /// Flow velocity per particle, m/s.
    flow: Vec<V3>,
    /// Constraint weights, 1/γ (s/kg; 0 for frozen particles).
    pub(super) weight: Vec<f64>,
}

impl Overdamped {
    pub(super) fn new(
        state: &State,
        forces: &Forces,
        baths: &[Langevin],
        active: &[bool],
    ) -> Result<Overdamped, EngineError> {
        let (gamma, flow) = mobility(forces, baths, state.len(), active);
        if let Some(i) = (0..state.len()).find(|&i| !state.frozen[i] && gamma[i] <= 0.0) {
            return Err(SetupError::NoDrag { particle: i }.into());
        }
        let weight = gamma
            .iter()
            .zip(&state.frozen)
            .map(|(&g, &f)| if f { 0.0 } else { 1.0 / g })
            .collect();
        Ok(Overdamped {
            gamma,
            flow,
            weight,
        })
    }

    /// x += dt (F/γ + u), then the baths' displacements.
    pub(super) fn advance(&mut self, state: &mut State, p: &Phase) {
        let State {
            pos,
            vel,
            force,
            mobile,
            ..
        } = &mut *state;
        let (gamma, flow) = (&self.gamma, &self.flow);
        for &i in mobile.iter() {
            let i = i as usize;
            for c in 0..3 {
                vel[i][c] = force[i][c] / gamma[i] + flow[i][c];
                pos[i][c] += p.dt * vel[i][c];
            }
        }
        for t in p.baths {
            if p.active[t.interaction as usize] {
                t.kick_overdamped(state, &self.gamma, p.dt, p.step, p.dim);
            }
        }
    }

    /// A drag switched off or on changes the mobility, and the constraint
    /// weights 1/γ with it.
    pub(super) fn switched(
        &mut self,
        state: &State,
        forces: &Forces,
        baths: &[Langevin],
        active: &[bool],
        step: u64,
    ) -> Result<(), EngineError> {
        let (g, f) = mobility(forces, baths, state.len(), active);
        if let Some(&i) = state.mobile.iter().find(|&&i| g[i as usize] <= 0.0) {
            return Err(SetupError::SwitchedOffDrag {
                step,
                particle: i as usize,
            }
            .into());
        }
        for &i in &state.mobile {
            self.weight[i as usize] = 1.0 / g[i as usize];
        }
        self.gamma = g;
        self.flow = f;
        Ok(())
    }
}

/// Per-particle drag coefficient, kg/s, and the flow it drags towards, from
/// the active drag and Langevin fixes.
fn mobility(forces: &Forces, baths: &[Langevin], n: usize, active: &[bool]) -> (Vec<f64>, Vec<V3>) {
    let (mut gamma, mut flow) = forces.drag(n, active);
    for t in baths {
        if active[t.interaction as usize] {
            for &i in &t.on {
                let i = i as usize;
                // The bath is at rest: the γ-weighted mean flow shrinks.
                let g = gamma[i] + t.gamma;
                for c in 0..3 {
                    flow[i][c] *= gamma[i] / g;
                }
                gamma[i] = g;
            }
        }
    }
    (gamma, flow)
}
