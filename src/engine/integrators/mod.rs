//! Integrators: how a step moves the particles from their forces.
//!
//! A step is a fixed list of phases (see `Simulation::step`); an integrator
//! owns two of them: [`Integrator::advance`] moves the particles from the
//! forces of the last evaluation, [`Integrator::complete`] finishes the step
//! once the new forces are known. It also says how drag enters (as a force,
//! or as the mobility of an overdamped particle) and what weight each
//! particle has in the constraint solver. A new integrator is a file here
//! and one variant of [`Integrator`].

mod overdamped;
mod verlet;

pub use overdamped::Overdamped;
pub use verlet::Verlet;

use super::error::EngineError;
use super::forces::Forces;
use super::langevin::Langevin;
use super::state::State;
use crate::model::{self, Model};

/// What an integrator's phases read besides the state.
pub struct Phase<'a> {
    /// Langevin fixes.
    pub baths: &'a [Langevin],
    /// Whether each model interaction acts now.
    pub active: &'a [bool],
    /// Time step, s.
    pub dt: f64,
    /// Index of the step being taken (its noise counter).
    pub step: u64,
    /// 2 or 3.
    pub dim: usize,
}

/// The scene's integrator.
#[derive(Debug, Clone)]
pub enum Integrator {
    /// Velocity Verlet (`integrator verlet`).
    Verlet(Verlet),
    /// Inertia-free motion at v = F/γ (`integrator overdamped`).
    Overdamped(Overdamped),
}

impl Integrator {
    /// The integrator a model asks for, with its per-particle data.
    pub fn new(
        model: &Model,
        state: &State,
        forces: &Forces,
        baths: &[Langevin],
        active: &[bool],
    ) -> Result<Integrator, EngineError> {
        Ok(match model.scene.integrator {
            model::Integrator::Verlet => Integrator::Verlet(Verlet::new(state)),
            model::Integrator::Overdamped => {
                Integrator::Overdamped(Overdamped::new(state, forces, baths, active)?)
            }
        })
    }

    /// Move the particles from the forces of the last evaluation.
    pub fn advance(&mut self, state: &mut State, p: &Phase) {
        match self {
            Integrator::Verlet(v) => v.advance(state, p),
            Integrator::Overdamped(o) => o.advance(state, p),
        }
    }

    /// Finish the step once the new forces are known.
    pub fn complete(&mut self, state: &mut State, p: &Phase) {
        match self {
            Integrator::Verlet(v) => v.complete(state, p),
            Integrator::Overdamped(_) => {}
        }
    }

    /// Whether drag fixes act as forces (otherwise they are the mobility).
    pub fn drag_as_force(&self) -> bool {
        matches!(self, Integrator::Verlet(_))
    }

    /// Whether velocities carry momentum, so that the rigid bonds' length
    /// rates are corrected after the last kick (RATTLE).
    pub fn rattles(&self) -> bool {
        matches!(self, Integrator::Verlet(_))
    }

    /// Constraint weights per particle: 1/m (Verlet) or 1/γ (overdamped).
    pub fn weights(&self) -> &[f64] {
        match self {
            Integrator::Verlet(v) => &v.weight,
            Integrator::Overdamped(o) => &o.weight,
        }
    }

    /// The acting interactions changed at `step`: the mobility may have.
    pub fn switched(
        &mut self,
        state: &State,
        forces: &Forces,
        baths: &[Langevin],
        active: &[bool],
        step: u64,
    ) -> Result<(), EngineError> {
        match self {
            Integrator::Verlet(_) => Ok(()),
            Integrator::Overdamped(o) => o.switched(state, forces, baths, active, step),
        }
    }

    /// Particles changed type: masses and frozen flags may have.
    pub fn retyped(&mut self, state: &State) {
        if let Integrator::Verlet(v) = self {
            v.weight.copy_from_slice(&state.inv_mass);
        }
    }
}
