//! Reinforcement learning: returns and advantages of an episode, the
//! policy-gradient weights of REINFORCE and of PPO's clipped surrogate, and
//! the optimiser of a policy (its network and its log σ).
//!
//! Both methods update the policy by adding w_t ∇ log π(a_t | s_t) over the
//! steps of a batch of episodes ([`super::policy::Policy::add_log_prob_grad`]);
//! they differ in w_t:
//! * REINFORCE with a baseline (Williams 1992): w_t = −(G_t − b), G_t the
//!   discounted return from t on;
//! * PPO (Schulman et al. 2017): the clipped surrogate
//!   L = −min(r A, clip(r, 1 − ε, 1 + ε) A), r = π/π_old, whose gradient is
//!   −A r ∇ log π where the unclipped term is the smaller, and 0 where the
//!   clip holds; A from generalised advantage estimation (Schulman et al.
//!   2016).
//!
//! Gradients are of losses to minimise, so a descent step raises the
//! probability of actions with a positive advantage.

use super::mlp::Mlp;
use super::optim::Optim;
use super::policy::{ActionDistribution, Policy, PolicyGrads};
use crate::model::Optimizer;

/// What a policy did in one episode: at each control step k its
/// observation (the network's normalised input), its action, the
/// log-probability of the action, and the reward read at the next control
/// step (or at the episode's end) for it.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Episode {
    /// Values per observation.
    pub obs_size: usize,
    /// Values per action.
    pub action_size: usize,
    /// Observations, step-major.
    pub obs: Vec<f64>,
    /// Actions, step-major.
    pub actions: Vec<f64>,
    /// log π(action | observation) when it was taken.
    pub logp: Vec<f64>,
    /// The reward each action earned (one fewer than the actions until the
    /// episode is finished).
    pub rewards: Vec<f64>,
    /// The simulation step of each control step.
    pub steps: Vec<u64>,
}

impl Episode {
    /// An empty episode with room for `steps` control steps.
    pub fn with_capacity(obs_size: usize, action_size: usize, steps: usize) -> Episode {
        Episode {
            obs_size,
            action_size,
            obs: Vec::with_capacity(obs_size * steps),
            actions: Vec::with_capacity(action_size * steps),
            logp: Vec::with_capacity(steps),
            rewards: Vec::with_capacity(steps),
            steps: Vec::with_capacity(steps),
        }
    }

    /// Control steps taken.
    pub fn len(&self) -> usize {
        self.logp.len()
    }

    /// Whether none was taken.
    pub fn is_empty(&self) -> bool {
        self.logp.is_empty()
    }

    /// Observation k.
    pub fn observation(&self, k: usize) -> &[f64] {
        &self.obs[k * self.obs_size..(k + 1) * self.obs_size]
    }

    /// Action k.
    pub fn action(&self, k: usize) -> &[f64] {
        &self.actions[k * self.action_size..(k + 1) * self.action_size]
    }

    /// Σ of the rewards, undiscounted.
    pub fn total_reward(&self) -> f64 {
        self.rewards.iter().sum()
    }
}

/// G_t = Σ_{k ≥ t} γ^{k−t} r_k.
pub fn discounted_returns(rewards: &[f64], gamma: f64) -> Vec<f64> {
    let mut out = vec![0.0; rewards.len()];
    let mut g = 0.0;
    for t in (0..rewards.len()).rev() {
        g = rewards[t] + gamma * g;
        out[t] = g;
    }
    out
}

/// Generalised advantage estimates and the value targets of an episode:
/// δ_t = r_t + γ V_{t+1} − V_t (V after the last step is `last`, 0 for an
/// episode that ended), A_t = Σ_k (γλ)^k δ_{t+k}, and the targets
/// A_t + V_t. λ = 1 gives A_t = G_t − V_t; λ = 0 the one-step residual.
pub fn gae(
    rewards: &[f64],
    values: &[f64],
    last: f64,
    gamma: f64,
    lambda: f64,
) -> (Vec<f64>, Vec<f64>) {
    let n = rewards.len();
    let mut adv = vec![0.0; n];
    let mut a = 0.0;
    for t in (0..n).rev() {
        let next = if t + 1 < n { values[t + 1] } else { last };
        let delta = rewards[t] + gamma * next - values[t];
        a = delta + gamma * lambda * a;
        adv[t] = a;
    }
    let targets = adv.iter().zip(values).map(|(a, v)| a + v).collect();
    (adv, targets)
}

/// Advantages shifted and scaled to mean 0 and standard deviation 1 (left
/// as they are when they do not vary).
pub fn standardise(adv: &mut [f64]) {
    let n = adv.len().max(1) as f64;
    let mean = adv.iter().sum::<f64>() / n;
    let var = adv.iter().map(|a| (a - mean) * (a - mean)).sum::<f64>() / n;
    let sd = var.sqrt();
    for a in adv.iter_mut() {
        *a -= mean;
        if sd > 1e-12 {
            *a /= sd;
        }
    }
}

/// The weight of ∇ log π in the gradient of PPO's clipped surrogate loss
/// for one step: log π now and when the step was taken, its advantage and
/// the clip ε.
pub fn ppo_weight(logp: f64, logp_old: f64, advantage: f64, clip: f64) -> f64 {
    let r = (logp - logp_old).exp();
    let clipped = (advantage >= 0.0 && r > 1.0 + clip) || (advantage < 0.0 && r < 1.0 - clip);
    if clipped {
        0.0
    } else {
        -advantage * r
    }
}

/// PPO's clipped surrogate loss of one step (to minimise).
pub fn ppo_loss(logp: f64, logp_old: f64, advantage: f64, clip: f64) -> f64 {
    let r = (logp - logp_old).exp();
    -(r * advantage).min(r.clamp(1.0 - clip, 1.0 + clip) * advantage)
}

/// The optimiser of a policy: the network's, and Adam on log σ.
#[derive(Debug, Clone)]
pub struct PolicyOptim {
    net: Optim,
    /// Adam's moments and step for log σ.
    m: Vec<f64>,
    v: Vec<f64>,
    step: i32,
    lr: f64,
}

impl PolicyOptim {
    /// Adam with learning rate `lr` for `policy`.
    pub fn new(policy: &Policy, lr: f64) -> PolicyOptim {
        let k = match &policy.dist {
            ActionDistribution::Gaussian { log_std } => log_std.len(),
            ActionDistribution::Bernoulli => 0,
        };
        PolicyOptim {
            net: Optim::new(
                Optimizer::Adam {
                    beta1: 0.9,
                    beta2: 0.999,
                },
                lr,
                &policy.net,
            ),
            m: vec![0.0; k],
            v: vec![0.0; k],
            step: 0,
            lr,
        }
    }

    /// One descent step along `g`.
    pub fn update(&mut self, policy: &mut Policy, g: &PolicyGrads) {
        self.net.update(&mut policy.net, &g.net);
        if let ActionDistribution::Gaussian { log_std } = &mut policy.dist {
            self.step += 1;
            let (b1, b2) = (0.9f64, 0.999f64);
            let (c1, c2) = (1.0 - b1.powi(self.step), 1.0 - b2.powi(self.step));
            for k in 0..log_std.len() {
                self.m[k] = b1 * self.m[k] + (1.0 - b1) * g.log_std[k];
                self.v[k] = b2 * self.v[k] + (1.0 - b2) * g.log_std[k] * g.log_std[k];
                log_std[k] -= self.lr * (self.m[k] / c1) / ((self.v[k] / c2).sqrt() + 1e-8);
            }
        }
    }
}

/// A value network's regression step towards `targets` (MSE), with `optim`.
pub fn fit_values(value: &mut Mlp, optim: &mut Optim, obs: &[&[f64]], targets: &[f64]) -> f64 {
    let ts: Vec<[f64; 1]> = targets.iter().map(|&t| [t]).collect();
    let tr: Vec<&[f64]> = ts.iter().map(|t| t.as_slice()).collect();
    let (loss, g) = value.loss_and_grad(obs, &tr, super::LossKind::Mse);
    optim.update(value, &g);
    loss
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Activation;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn gae_is_the_return_minus_the_value_at_lambda_one_and_the_td_residual_at_zero() {
        let r = [1.0, -0.5, 2.0, 0.25];
        let v = [0.3, 0.1, -0.2, 0.6];
        let g = discounted_returns(&r, 0.9);
        let (a1, t1) = gae(&r, &v, 0.0, 0.9, 1.0);
        for t in 0..4 {
            assert!((a1[t] - (g[t] - v[t])).abs() < 1e-12);
            assert!((t1[t] - g[t]).abs() < 1e-12);
        }
        let (a0, _) = gae(&r, &v, 0.7, 0.9, 0.0);
        for t in 0..4 {
            let next = if t < 3 { v[t + 1] } else { 0.7 };
            assert!((a0[t] - (r[t] + 0.9 * next - v[t])).abs() < 1e-12);
        }
    }

    #[test]
    fn the_ppo_weight_is_the_derivative_of_its_surrogate_loss() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for _ in 0..200 {
            let old: f64 = rng.random_range(-3.0..0.0);
            let new = old + rng.random_range(-0.5..0.5);
            let adv = rng.random_range(-2.0..2.0);
            let h = 1e-7;
            // Away from the clip's corners, where the loss has no derivative.
            let r = (new - old).exp();
            if ((r - 1.2).abs() < 1e-4) || ((r - 0.8).abs() < 1e-4) {
                continue;
            }
            let fd =
                (ppo_loss(new + h, old, adv, 0.2) - ppo_loss(new - h, old, adv, 0.2)) / (2.0 * h);
            let w = ppo_weight(new, old, adv, 0.2);
            assert!(
                (fd - w).abs() < 1e-6 * (1.0 + w.abs()),
                "r {r}, A {adv}: {fd} vs {w}"
            );
        }
    }

    /// A contextual bandit: observation x in [−1, 1], reward −(a − x/2)²;
    /// the best policy is μ(x) = x/2.
    fn learn(ppo: bool) -> (f64, f64, f64) {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut policy = Policy {
            net: Mlp::new(&[1, 1], &[Activation::Linear], 3),
            dist: ActionDistribution::Gaussian {
                log_std: vec![-1.0],
            },
        };
        // Start far from the answer: μ(x) = −x, an error of 1.5 at the ends.
        policy.net.weights[0] = vec![-1.0];
        let mut opt = PolicyOptim::new(&policy, 0.02);
        let mut acts = Vec::new();
        let error = |p: &Policy| {
            (0..=20)
                .map(|k| {
                    let x = -1.0 + 0.1 * k as f64;
                    (p.net.forward(&[x])[0] - 0.5 * x).abs()
                })
                .fold(0.0, f64::max)
        };
        let before = error(&policy);
        // A learnt baseline V(x), as actor–critic methods have.
        let mut value = Mlp::new(&[1, 8, 1], &[Activation::Tanh, Activation::Linear], 5);
        let mut vopt = Optim::new(
            Optimizer::Adam {
                beta1: 0.9,
                beta2: 0.999,
            },
            0.01,
            &value,
        );
        for _ in 0..300 {
            let xs: Vec<[f64; 1]> = (0..32).map(|_| [rng.random_range(-1.0..1.0)]).collect();
            let mut batch = Vec::new();
            for x in &xs {
                let mut a = [0.0];
                let logp = policy.sample(x, &mut acts, &mut rng, &mut a);
                let reward = -(a[0] - 0.5 * x[0]).powi(2);
                batch.push((x, a, logp, reward));
            }
            let mut adv: Vec<f64> = batch.iter().map(|b| b.3 - value.forward(b.0)[0]).collect();
            standardise(&mut adv);
            let obs: Vec<&[f64]> = batch.iter().map(|b| b.0.as_slice()).collect();
            let rewards: Vec<f64> = batch.iter().map(|b| b.3).collect();
            for _ in 0..4 {
                fit_values(&mut value, &mut vopt, &obs, &rewards);
            }
            let epochs = if ppo { 4 } else { 1 };
            for _ in 0..epochs {
                let mut g = policy.zero_grads();
                for ((x, a, logp_old, _), &adv) in batch.iter().zip(&adv) {
                    let logp = policy.log_prob(*x, &mut acts, a);
                    let w = if ppo {
                        ppo_weight(logp, *logp_old, adv, 0.2)
                    } else {
                        -adv
                    };
                    policy.add_log_prob_grad(&acts, a, w, batch.len() as f64, &mut g);
                }
                opt.update(&mut policy, &g);
            }
        }
        // The learnt mean's largest error against x/2 over [−1, 1], before
        // and after, and the spread it ends with.
        let ActionDistribution::Gaussian { log_std } = &policy.dist else {
            unreachable!()
        };
        (before, error(&policy), log_std[0].exp())
    }

    #[test]
    fn reinforce_and_ppo_learn_the_best_action_of_a_bandit() {
        for ppo in [false, true] {
            let (before, after, sigma) = learn(ppo);
            eprintln!("bandit (ppo {ppo}): largest error of the mean {before:.3} -> {after:.4}, σ {sigma:.3}");
            // The error falls by ten times from the start and below the
            // initial spread e^-1 = 0.37 by five times.
            assert!(
                after < 0.1 * before && after < 0.075,
                "ppo {ppo}: {before} -> {after}"
            );
            // The spread shrinks: there is nothing left to explore.
            assert!(sigma < 0.2, "ppo {ppo}: σ {sigma}");
        }
    }
}
