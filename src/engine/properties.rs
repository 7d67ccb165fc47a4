//! Per-particle properties that evolve during a run: the kernels that make
//! a property change add to its rate; each step advances it by
//! T ← T + Δt · dT/dt with the rates at the step's starting positions and
//! (under Verlet) half-step velocities; `fix hold` then resets what it
//! holds.

use crate::model::{FixStyle, Model};

use super::methods::MethodKernel;
use super::state::State;

/// A compiled `fix hold`.
#[derive(Debug, Clone)]
struct Hold {
    interaction: u32,
    on: Vec<u32>,
    types: Option<Vec<u32>>,
    column: usize,
    value: f64,
}

/// Which property columns evolve, and the holds.
#[derive(Debug, Clone, Default)]
pub struct Properties {
    evolving: Vec<usize>,
    holds: Vec<Hold>,
}

impl Properties {
    /// The members of each hold (transitions move particles in and out),
    /// for a checkpoint.
    pub fn hold_members(&self) -> Vec<Vec<u32>> {
        self.holds.iter().map(|h| h.on.clone()).collect()
    }

    /// Put back saved members of the holds.
    pub fn set_hold_members(
        &mut self,
        on: Vec<Vec<u32>>,
    ) -> Result<(), super::checkpoint::CheckpointError> {
        if on.len() != self.holds.len() {
            return Err(super::checkpoint::CheckpointError::Shape {
                what: "holds",
                saved: on.len(),
                now: self.holds.len(),
            });
        }
        for (h, on) in self.holds.iter_mut().zip(on) {
            h.on = on;
        }
        Ok(())
    }

    /// What evolves in `model` given its compiled kernels.
    pub fn new(model: &Model, methods: &[MethodKernel]) -> Properties {
        let mut evolving: Vec<usize> = methods
            .iter()
            .filter_map(|m| m.evolves())
            .map(|c| c as usize)
            .collect();
        evolving.sort_unstable();
        evolving.dedup();
        let n = model.particles.len();
        let holds = model
            .fixes
            .iter()
            .filter_map(|f| match f.style {
                FixStyle::Hold { property, value } => Some(Hold {
                    interaction: f.interaction,
                    on: super::forces::sorted_if_typed(
                        super::forces::members(&f.on, n),
                        &f.on_types,
                    ),
                    types: f.on_types.clone(),
                    column: property as usize,
                    value,
                }),
                _ => None,
            })
            .collect();
        Properties { evolving, holds }
    }

    /// Particle `p` changed from type `from` to `to`: holds written as types
    /// take it in, and set its value at once, or let it go.
    pub fn retype(&mut self, p: u32, from: u32, to: u32, state: &mut State, active: &[bool]) {
        for h in &mut self.holds {
            if super::transitions::follow(&mut h.on, h.types.as_deref(), p, from, to)
                && active[h.interaction as usize]
            {
                state.props[h.column][p as usize] = h.value;
            }
        }
    }

    /// Whether anything evolves or is held.
    pub fn any(&self) -> bool {
        !self.evolving.is_empty() || !self.holds.is_empty()
    }

    /// Allocate the rate columns and apply the holds active at the start.
    pub fn prepare(&self, state: &mut State, active: &[bool]) {
        for &c in &self.evolving {
            state.rates[c] = vec![0.0; state.len()];
        }
        self.hold(state, active);
    }

    /// Advance the evolving properties by `dt` (s) and re-apply the holds.
    pub fn advance(&self, state: &mut State, dt: f64, active: &[bool], methods: &[MethodKernel]) {
        for &c in &self.evolving {
            let State { props, rates, .. } = &mut *state;
            for (x, r) in props[c].iter_mut().zip(&rates[c]) {
                *x += dt * r;
            }
        }
        for m in methods {
            if active[m.interaction as usize] {
                m.after_update(state);
            }
        }
        self.hold(state, active);
    }

    fn hold(&self, state: &mut State, active: &[bool]) {
        for h in &self.holds {
            if active[h.interaction as usize] {
                let col = &mut state.props[h.column];
                for &i in &h.on {
                    col[i as usize] = h.value;
                }
            }
        }
    }
}
