//! The learner of a reinforcement-learning experiment: a policy (and, for
//! PPO, a value network) updated from batches of episodes.
//!
//! An update depends only on the batch, taken in episode-index order, and
//! on the learner's state, so a training run is the same whichever worker
//! (thread or rank) simulated which episode.
//!
//! Two quantities are fixed from the first batch on and kept with the
//! policy, so that the first batch can be made before anything is known
//! about the scene's scales:
//! * the inputs' min–max normalisation (with `normalize minmax`): the first
//!   batch acts on raw observations, and its observations fit it;
//! * the reward scale: the standard deviation of the first batch's rewards
//!   (per control step), by which rewards are divided for the returns,
//!   advantages and value targets (the logged rewards stay in SI).

use serde::{Deserialize, Serialize};

use super::mlp::Mlp;
use super::normalize::MinMax;
use super::optim::Optim;
use super::policy::{ActionDistribution, Policy};
use super::rl::{
    discounted_returns, fit_values, gae, ppo_loss, ppo_weight, standardise, Episode, PolicyOptim,
};
use super::Trained;
use crate::model::{Actions, Activation, Network, Normalize, Optimizer, RlMethod, RlTraining};

/// What one update saw and did (written to the training log).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UpdateStats {
    /// The update's index (0 for the first batch's).
    pub update: usize,
    /// Episodes in the batch (each agent's own, for the copies of an
    /// `each` network).
    pub episodes: usize,
    /// Mean undiscounted return of the batch's episodes (the reward's SI
    /// unit).
    pub mean_return: f64,
    /// The policy's surrogate loss before the update (PPO's clipped one,
    /// or REINFORCE's −Σ A log π / n).
    pub policy_loss: f64,
    /// The value network's loss after the update (PPO; 0 otherwise).
    pub value_loss: f64,
    /// Mean entropy of the action distribution over the batch, nats.
    pub entropy: f64,
    /// Mean log π_old − log π_new over the batch after the update (an
    /// estimate of the KL divergence the update moved the policy by).
    pub kl: f64,
}

/// A policy learning from episodes.
#[derive(Debug, Clone)]
pub struct Learner {
    /// The policy: network and action distribution.
    pub policy: Policy,
    /// The inputs' normalisation (identity until the first batch fits it).
    pub inputs: MinMax,
    /// Rewards are divided by this for learning (1 until the first batch).
    pub reward_scale: f64,
    /// Updates made.
    pub updates: usize,
    normalize: bool,
    value: Mlp,
    popt: PolicyOptim,
    vopt: Optim,
    t: RlTraining,
}

impl Learner {
    /// The initial policy for `net` (weights drawn from `seed`).
    pub fn new(net: &Network, t: &RlTraining, seed: u64) -> Learner {
        let sizes: Vec<usize> = net.layers.iter().map(|l| l.size).collect();
        let acts: Vec<Activation> = net.layers[1..].iter().map(|l| l.activation).collect();
        let outputs = *sizes.last().unwrap_or(&0);
        let dist = match t.actions {
            Actions::Bernoulli => ActionDistribution::Bernoulli,
            Actions::Gaussian { spread } => ActionDistribution::Gaussian {
                log_std: vec![spread.ln(); outputs],
            },
        };
        // Recurrent layers draw their weights from a stream of their own,
        // so a feed-forward policy starts as it always did.
        let memory: Vec<bool> = net.layers[1..].iter().map(|l| l.recurrent).collect();
        let policy = Policy {
            net: Mlp::new(&sizes, &acts, seed).with_recurrent(&memory, seed ^ 0x00e1_3a4d),
            dist,
        };
        // The value network reads the observation and the fraction of the
        // episode gone (the reward left depends on the time left).
        let value = Mlp::new(
            &[sizes[0] + 1, t.value_hidden, 1],
            &[Activation::Tanh, Activation::Linear],
            seed ^ 0x005e_ed0f_7a1e,
        );
        let adam = Optimizer::Adam {
            beta1: 0.9,
            beta2: 0.999,
        };
        Learner {
            popt: PolicyOptim::new(&policy, t.learning_rate),
            vopt: Optim::new(adam, t.learning_rate, &value),
            policy,
            inputs: MinMax::identity(sizes[0]),
            reward_scale: 1.0,
            updates: 0,
            normalize: net.normalize == Normalize::MinMax,
            value,
            t: t.clone(),
        }
    }

    /// The policy as a network to wire into a run (`scene_hash` of the
    /// scene it learns on).
    pub fn trained(&self, name: &str, scene_hash: &str) -> Trained {
        Trained {
            name: name.to_string(),
            scene_hash: scene_hash.to_string(),
            mlp: self.policy.net.clone(),
            inputs: self.inputs.clone(),
            targets: MinMax::identity(*self.policy.net.sizes.last().unwrap_or(&1)),
            loss_history: vec![],
            restart_losses: vec![],
            kept_start: 0,
            provenance: None,
            policy: Some(self.policy.dist.clone()),
        }
    }

    /// Update the policy from a batch of finished episodes (in
    /// episode-index order). Episodes without a control step are skipped.
    pub fn update(&mut self, batch: &[&Episode]) -> UpdateStats {
        let batch: Vec<&Episode> = batch.iter().copied().filter(|e| !e.is_empty()).collect();
        let mean_return =
            batch.iter().map(|e| e.total_reward()).sum::<f64>() / batch.len().max(1) as f64;
        if self.updates == 0 {
            self.fit_scales(&batch);
        }
        let gamma = self.t.gamma;
        let scale = self.reward_scale;
        let scaled: Vec<Vec<f64>> = batch
            .iter()
            .map(|e| e.rewards.iter().map(|r| finite(r / scale)).collect())
            .collect();
        let (mut adv, targets) = match self.t.method {
            RlMethod::Reinforce => (self.reinforce_advantages(&scaled), vec![]),
            RlMethod::Ppo => {
                let mut adv = Vec::new();
                let mut targets = Vec::new();
                for (e, r) in batch.iter().zip(&scaled) {
                    let v: Vec<f64> = (0..e.len())
                        .map(|k| self.value.forward(&value_input(e, k))[0])
                        .collect();
                    let (a, t) = gae(r, &v, 0.0, gamma, self.t.lambda);
                    adv.extend(a);
                    targets.extend(t);
                }
                (adv, targets)
            }
        };
        standardise(&mut adv);
        let n = adv.len().max(1) as f64;
        let epochs = match self.t.method {
            RlMethod::Reinforce => 1,
            RlMethod::Ppo => self.t.epochs,
        };
        let mut acts = Vec::new();
        let mut policy_loss = 0.0;
        let mut entropy = 0.0;
        for epoch in 0..epochs {
            let mut g = self.policy.zero_grads();
            let mut loss = 0.0;
            let mut h = 0.0;
            let mut s = 0;
            for e in &batch {
                if self.policy.net.is_recurrent() {
                    let (l, hh) = self.sequence_grads(e, &adv[s..s + e.len()], n, &mut g);
                    loss += l;
                    h += hh;
                    s += e.len();
                    continue;
                }
                for k in 0..e.len() {
                    let (obs, action) = (e.observation(k), e.action(k));
                    let logp = self.policy.log_prob(obs, &mut acts, action);
                    let (w, l) = match self.t.method {
                        RlMethod::Reinforce => (-adv[s], -adv[s] * logp),
                        RlMethod::Ppo => (
                            ppo_weight(logp, e.logp[k], adv[s], self.t.clip),
                            ppo_loss(logp, e.logp[k], adv[s], self.t.clip),
                        ),
                    };
                    self.policy.add_log_prob_grad(&acts, action, w, n, &mut g);
                    if self.t.entropy > 0.0 {
                        self.policy
                            .add_entropy_grad(&acts, -self.t.entropy, n, &mut g);
                    }
                    loss += l;
                    h += self.policy.entropy(&acts);
                    s += 1;
                }
            }
            if epoch == 0 {
                policy_loss = loss / n;
                entropy = h / n;
            }
            self.popt.update(&mut self.policy, &g);
        }
        let mut value_loss = 0.0;
        if self.t.method == RlMethod::Ppo {
            let inputs: Vec<Vec<f64>> = batch
                .iter()
                .flat_map(|e| (0..e.len()).map(|k| value_input(e, k)))
                .collect();
            let rows: Vec<&[f64]> = inputs.iter().map(|v| v.as_slice()).collect();
            for _ in 0..epochs {
                value_loss = fit_values(&mut self.value, &mut self.vopt, &rows, &targets);
            }
        }
        let mut kl = 0.0;
        for e in &batch {
            if self.policy.net.is_recurrent() {
                let seq = self.policy.net.forward_sequence(&observations(e));
                for (k, a) in seq.iter().enumerate() {
                    let out = &a[a.len() - 1];
                    kl += e.logp[k] - self.policy.dist.log_prob(out, e.action(k));
                }
                continue;
            }
            for k in 0..e.len() {
                kl += e.logp[k]
                    - self
                        .policy
                        .log_prob(e.observation(k), &mut acts, e.action(k));
            }
        }
        let stats = UpdateStats {
            update: self.updates,
            episodes: batch.len(),
            mean_return,
            policy_loss,
            value_loss,
            entropy,
            kl: kl / n,
        };
        self.updates += 1;
        stats
    }

    /// A recurrent policy's gradient over one episode, by backpropagation
    /// through time from a zero state at its first control step (as it
    /// acted): added to `g`; the episode's summed surrogate loss and
    /// entropy.
    fn sequence_grads(
        &self,
        e: &Episode,
        adv: &[f64],
        n: f64,
        g: &mut super::policy::PolicyGrads,
    ) -> (f64, f64) {
        let seq = self.policy.net.forward_sequence(&observations(e));
        let mut dys = Vec::with_capacity(e.len());
        let (mut loss, mut h) = (0.0, 0.0);
        for (k, acts) in seq.iter().enumerate() {
            let out = &acts[acts.len() - 1];
            let action = e.action(k);
            let logp = self.policy.dist.log_prob(out, action);
            let (w, l) = match self.t.method {
                RlMethod::Reinforce => (-adv[k], -adv[k] * logp),
                RlMethod::Ppo => (
                    ppo_weight(logp, e.logp[k], adv[k], self.t.clip),
                    ppo_loss(logp, e.logp[k], adv[k], self.t.clip),
                ),
            };
            let mut dy = self.policy.log_prob_dy(out, action, w, n, &mut g.log_std);
            if self.t.entropy > 0.0 {
                if let Some(d) = self
                    .policy
                    .entropy_dy(out, -self.t.entropy, n, &mut g.log_std)
                {
                    for (a, b) in dy.iter_mut().zip(d) {
                        *a += b;
                    }
                }
            }
            dys.push(dy);
            loss += l;
            h += self.policy.entropy(acts);
        }
        self.policy.net.backward_sequence(&seq, &dys, n, &mut g.net);
        (loss, h)
    }

    /// Fit the input normalisation and the reward scale on the first batch.
    fn fit_scales(&mut self, batch: &[&Episode]) {
        if self.normalize {
            let rows: Vec<&[f64]> = batch
                .iter()
                .flat_map(|e| (0..e.len()).map(|k| e.observation(k)))
                .collect();
            if !rows.is_empty() {
                self.inputs = MinMax::fit(&rows);
            }
        }
        let rewards: Vec<f64> = batch
            .iter()
            .flat_map(|e| e.rewards.iter().copied())
            .filter(|r| r.is_finite())
            .collect();
        let n = rewards.len().max(1) as f64;
        let mean = rewards.iter().sum::<f64>() / n;
        let sd = (rewards.iter().map(|r| (r - mean) * (r - mean)).sum::<f64>() / n).sqrt();
        if sd > 0.0 && sd.is_finite() {
            self.reward_scale = sd;
        }
    }

    /// REINFORCE's advantages: the discounted return from each step less
    /// the batch's mean return from the same control step (a baseline that
    /// knows the time left), episodes in order.
    fn reinforce_advantages(&self, rewards: &[Vec<f64>]) -> Vec<f64> {
        let returns: Vec<Vec<f64>> = rewards
            .iter()
            .map(|r| discounted_returns(r, self.t.gamma))
            .collect();
        let longest = returns.iter().map(|g| g.len()).max().unwrap_or(0);
        let mut mean = vec![0.0; longest];
        let mut count = vec![0usize; longest];
        for g in &returns {
            for (k, x) in g.iter().enumerate() {
                mean[k] += x;
                count[k] += 1;
            }
        }
        for k in 0..longest {
            mean[k] /= count[k].max(1) as f64;
        }
        returns
            .iter()
            .flat_map(|g| {
                g.iter()
                    .enumerate()
                    .map(|(k, x)| x - mean[k])
                    .collect::<Vec<_>>()
            })
            .collect()
    }
}

/// An episode's observations, in order.
fn observations(e: &Episode) -> Vec<&[f64]> {
    (0..e.len()).map(|k| e.observation(k)).collect()
}

/// The value network's input at control step k: the observation and the
/// fraction of the episode's control steps gone.
fn value_input(e: &Episode, k: usize) -> Vec<f64> {
    let mut x = e.observation(k).to_vec();
    x.push(k as f64 / e.len().max(1) as f64);
    x
}

/// A reward that could not be read (NaN) counts as none.
fn finite(x: f64) -> f64 {
    if x.is_finite() {
        x
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Layer, Network};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn network(recurrent: bool) -> Network {
        let layer = |name: &str, size, activation, recurrent| Layer {
            name: name.into(),
            size,
            activation,
            from: vec![],
            window: 1,
            recurrent,
        };
        Network {
            name: "p".into(),
            layers: vec![
                layer("in", 2, Activation::Linear, false),
                layer("memory", 4, Activation::Tanh, recurrent),
                layer("out", 3, Activation::Logistic, false),
            ],
            normalize: Normalize::None,
            every: None,
            trained: None,
            agent: None,
        }
    }

    /// An episode of `steps` control steps drawn from the learner's policy.
    fn episode(l: &Learner, steps: usize, rng: &mut ChaCha8Rng) -> Episode {
        let mut e = Episode::with_capacity(2, 3, steps);
        let obs: Vec<Vec<f64>> = (0..steps)
            .map(|_| vec![rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)])
            .collect();
        let rows: Vec<&[f64]> = obs.iter().map(|o| o.as_slice()).collect();
        for (k, acts) in l.policy.net.forward_sequence(&rows).iter().enumerate() {
            let mut a = vec![0.0; 3];
            let logp = l.policy.dist.sample(&acts[acts.len() - 1], rng, &mut a);
            e.obs.extend_from_slice(&obs[k]);
            e.actions.extend_from_slice(&a);
            e.logp.push(logp);
            e.rewards.push(rng.random_range(-1.0..1.0));
            e.steps.push(k as u64);
        }
        e
    }

    #[test]
    fn a_recurrent_policys_gradient_over_an_episode_matches_finite_differences() {
        let t = RlTraining {
            method: RlMethod::Reinforce,
            entropy: 0.05,
            ..RlTraining::default()
        };
        let l = Learner::new(&network(true), &t, 4);
        assert!(l.policy.net.is_recurrent());
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let e = episode(&l, 7, &mut rng);
        let adv: Vec<f64> = (0..7).map(|_| rng.random_range(-1.0..1.0)).collect();
        // The loss whose gradient sequence_grads adds: Σ_k −A_k log π(a_k)
        // − entropy · H_k, over the sequence from a zero state, / n.
        let n = 7.0;
        let loss = |p: &Policy| {
            let rows = observations(&e);
            p.net
                .forward_sequence(&rows)
                .iter()
                .enumerate()
                .map(|(k, acts)| {
                    let out = &acts[acts.len() - 1];
                    -adv[k] * p.dist.log_prob(out, e.action(k)) - 0.05 * p.entropy(acts)
                })
                .sum::<f64>()
                / n
        };
        let mut g = l.policy.zero_grads();
        l.sequence_grads(&e, &adv, n, &mut g);
        let h = 1e-6;
        let mut worst = 0.0f64;
        let net = &l.policy.net;
        for layer in 0..net.weights.len() {
            for (part, len) in [
                (0, net.weights[layer].len()),
                (1, net.biases[layer].len()),
                (2, net.recurrent[layer].len()),
            ] {
                for k in 0..len {
                    let bumped = |d: f64| {
                        let mut p = l.policy.clone();
                        match part {
                            0 => p.net.weights[layer][k] += d,
                            1 => p.net.biases[layer][k] += d,
                            _ => p.net.recurrent[layer][k] += d,
                        }
                        p
                    };
                    let fd = (loss(&bumped(h)) - loss(&bumped(-h))) / (2.0 * h);
                    let an = match part {
                        0 => g.net.weights[layer][k],
                        1 => g.net.biases[layer][k],
                        _ => g.net.recurrent[layer][k],
                    };
                    worst = worst.max((fd - an).abs() / fd.abs().max(1e-4));
                }
            }
        }
        assert!(worst < 1e-5, "relative gradient error {worst:e}");
    }

    #[test]
    fn a_feed_forward_policy_starts_as_before_recurrent_layers_existed() {
        let t = RlTraining::default();
        let l = Learner::new(&network(false), &t, 4);
        assert!(l.policy.net.recurrent.is_empty());
        assert_eq!(
            l.policy.net,
            Mlp::new(&[2, 4, 3], &[Activation::Tanh, Activation::Logistic], 4)
        );
    }
}
