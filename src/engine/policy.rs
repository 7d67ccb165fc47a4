//! Policies acting through networks (reinforcement learning): the reward
//! each action earns, read before the next and at the episode's end.

use crate::model::{LiveExpr, Model};

use super::error::EngineError;
use super::network::{Acting, WiredNetwork};
use super::Simulation;

impl Simulation {
    /// Read network `k`'s reward now, for its policy's last action (NaN
    /// while a neuron or sensor it reads has no value yet); before its
    /// first action, only to start the reward's `change`s from now.
    pub(super) fn reward(&mut self, k: usize) {
        let acted = self.networks[k].fires > 0;
        let Some(a) = self.networks[k].acting.as_mut() else {
            return;
        };
        // Moved out for the evaluation, which reads every network.
        let mut stack = std::mem::take(&mut a.stack);
        let mut memory = std::mem::take(&mut a.memory);
        let r = self.networks[k]
            .acting
            .as_ref()
            .and_then(|a| a.reward.as_ref())
            .map(|e| self.read(e, &mut stack, &mut memory));
        if let Some(a) = self.networks[k].acting.as_mut() {
            a.stack = stack;
            a.memory = memory;
            if let (Some(r), true) = (r, acted) {
                a.episode.rewards.push(r);
            }
        }
    }

    /// End the episodes of the policies acting: each is rewarded for its
    /// last action, and its score read. Call once, after the last step.
    pub fn finish_episodes(&mut self) {
        for k in 0..self.networks.len() {
            let w = &self.networks[k];
            let pending = w
                .acting
                .as_ref()
                .is_some_and(|a| a.episode.rewards.len() < a.episode.len());
            if pending {
                self.reward(k);
            }
            self.score(k);
        }
    }

    /// Read network `k`'s policy's score now (NaN if a sensor or neuron
    /// it reads has no value).
    fn score(&mut self, k: usize) {
        let Some(a) = self.networks[k].acting.as_mut() else {
            return;
        };
        let mut stack = std::mem::take(&mut a.stack);
        let v = self.networks[k]
            .acting
            .as_ref()
            .and_then(|a| a.score.as_ref())
            .map(|e| self.read(e, &mut stack, &mut []));
        if let Some(a) = self.networks[k].acting.as_mut() {
            a.stack = stack;
            a.score_value = v.unwrap_or(f64::NAN);
        }
    }

    /// The value of a policy's live expression now, on `stack` with the
    /// memory of its `change`s (NaN while a neuron or sensor it reads has
    /// no value).
    fn read(&self, e: &LiveExpr, stack: &mut Vec<f64>, memory: &mut [f64]) -> f64 {
        let neuron = |net: u32, layer: u32, n: u32| {
            self.networks
                .iter()
                .find(|w| w.index == net as usize)
                .and_then(|w| w.neuron(layer as usize, n as usize))
        };
        let sensor = |s: u32, c: u32| self.recorders[s as usize].latest(c as usize);
        e.eval_with(self.time(), neuron, sensor, stack, memory)
            .unwrap_or(f64::NAN)
    }

    /// Attach a trained network through whose model networks the actings
    /// act (a policy of reinforcement learning): `(n, acting)` for each
    /// agent, `n` the network's index in the model (one for a network,
    /// every copy for an `each` network, all with the same weights).
    pub fn attach_policy(
        &mut self,
        model: &Model,
        trained: crate::neural::Trained,
        actings: Vec<(u32, Acting)>,
    ) -> Result<(), EngineError> {
        for (n, acting) in actings {
            let mut w = WiredNetwork::wire(model, n as usize, trained.clone())?;
            w.act(acting, self.total_steps)?;
            self.networks.push(w);
        }
        Ok(())
    }
}
