//! The step's constraint phases: the rigid bonds' lengths held after the
//! drift (SHAKE) and their length rates after the last kick (RATTLE).

use super::error::EngineError;
use super::rigid;
use super::state::State;
use super::Simulation;

impl Simulation {
    /// Hold the rigid bonds' lengths after the drift (SHAKE).
    pub(super) fn shake(&mut self, next: u64) -> Result<(), EngineError> {
        if self.rigid.is_empty() {
            return Ok(());
        }
        let State { pos, vel, .. } = &mut self.state;
        self.rigid
            .shake(
                pos,
                &self.old,
                vel,
                self.integrator.weights(),
                self.dt,
                &self.geom,
                &self.active,
            )
            .map_err(|e| constraint_error(&self.names, next, e))?;
        self.stats.max_constraint_iterations = self
            .stats
            .max_constraint_iterations
            .max(self.rigid.last_iterations);
        self.stats.constraint_iterations += self.rigid.last_iterations as u64;
        Ok(())
    }

    /// Hold the rigid bonds' length rates after the last kick (RATTLE;
    /// under velocity Verlet only).
    pub(super) fn rattle(&mut self, next: u64) -> Result<(), EngineError> {
        if self.rigid.is_empty() || !self.integrator.rattles() {
            return Ok(());
        }
        let State { pos, vel, .. } = &mut self.state;
        self.rigid
            .rattle(
                pos,
                vel,
                self.integrator.weights(),
                self.dt,
                &self.geom,
                &self.active,
            )
            .map_err(|e| constraint_error(&self.names, next, e))
    }

    /// Whether the model's rigid bonds hold (largest relative length error).
    pub fn max_rod_error(&self) -> f64 {
        self.rigid.max_error(&self.state.pos, &self.geom)
    }
}

/// A constraint that did not converge, as the run's error.
fn constraint_error(names: &[String], step: u64, e: rigid::NoConvergence) -> EngineError {
    EngineError::Constraint {
        step,
        i: e.rod.i as usize,
        j: e.rod.j as usize,
        interaction: names[e.rod.interaction as usize].clone(),
        error: e.error,
    }
}
