//! Policies acting through networks (reinforcement learning): the reward
//! each action earns, read before the next and at the episode's end.

use crate::model::Model;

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
        let t = self.time();
        let (networks, recorders) = (&self.networks, &self.recorders);
        let neuron = |net: u32, layer: u32, n: u32| {
            networks
                .iter()
                .find(|w| w.index == net as usize)
                .and_then(|w| w.neuron(layer as usize, n as usize))
        };
        let sensor = |s: u32, c: u32| recorders[s as usize].latest(c as usize);
        let r = networks[k]
            .acting
            .as_ref()
            .and_then(|a| a.reward.as_ref())
            .map(|e| {
                e.eval_with(t, neuron, sensor, &mut stack, &mut memory)
                    .unwrap_or(f64::NAN)
            });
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
        let t = self.time();
        let (networks, recorders) = (&self.networks, &self.recorders);
        let neuron = |net: u32, layer: u32, n: u32| {
            networks
                .iter()
                .find(|w| w.index == net as usize)
                .and_then(|w| w.neuron(layer as usize, n as usize))
        };
        let sensor = |s: u32, c: u32| recorders[s as usize].latest(c as usize);
        let v = networks[k]
            .acting
            .as_ref()
            .and_then(|a| a.score.as_ref())
            .map(|e| e.eval(t, neuron, sensor, &mut stack).unwrap_or(f64::NAN));
        if let Some(a) = self.networks[k].acting.as_mut() {
            a.stack = stack;
            a.score_value = v.unwrap_or(f64::NAN);
        }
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
