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
    /// Episodes in the batch.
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
        let policy = Policy {
            net: Mlp::new(&sizes, &acts, seed),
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
