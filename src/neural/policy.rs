//! Stochastic policies for reinforcement learning: a network whose outputs
//! parametrise a distribution over actions, its log-probability and the
//! gradient of that log-probability with respect to every parameter.
//!
//! * Gaussian (continuous actions): a ~ N(μ(s), σ²) per output, μ the
//!   network's output and σ = e^{log σ}, one learnable log σ per output
//!   (independent of the state):
//!   log π(a|s) = Σ_k −½ ((a_k − μ_k)/σ_k)² − log σ_k − ½ log 2π.
//! * Bernoulli (on/off actions, the papers' contract/relax): a_k ∈ {0, 1}
//!   with p_k(s) the network's output (a logistic layer):
//!   log π(a|s) = Σ_k a_k ln p_k + (1 − a_k) ln(1 − p_k).
//!
//! In evaluation the action is the distribution's mode (μ, or p > ½).

use rand::Rng;
use serde::{Deserialize, Serialize};

use super::mlp::{Grads, Mlp};

/// How the outputs are read.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ActionDistribution {
    /// Normal about each output, with a learnt spread.
    Gaussian {
        /// log σ of each output.
        log_std: Vec<f64>,
    },
    /// On with the probability each output gives.
    Bernoulli,
}

/// A policy: a network and the distribution of its actions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Policy {
    /// The network; its output layer has one neuron per action.
    pub net: Mlp,
    /// How its outputs become actions.
    pub dist: ActionDistribution,
}

impl ActionDistribution {
    /// Draw actions for the network output `out` into `action`; their
    /// log-probability.
    pub fn sample(&self, out: &[f64], rng: &mut impl Rng, action: &mut [f64]) -> f64 {
        match self {
            ActionDistribution::Gaussian { log_std } => {
                for (k, a) in action.iter_mut().enumerate() {
                    *a = out[k] + log_std[k].exp() * standard_normal(rng);
                }
            }
            ActionDistribution::Bernoulli => {
                for (k, a) in action.iter_mut().enumerate() {
                    let p = out[k].clamp(P_MIN, 1.0 - P_MIN);
                    *a = if rng.random::<f64>() < p { 1.0 } else { 0.0 };
                }
            }
        }
        self.log_prob(out, action)
    }

    /// The most likely actions for the output `out` (μ, or on where p > ½).
    pub fn mode(&self, out: &[f64], action: &mut [f64]) {
        for (k, a) in action.iter_mut().enumerate() {
            *a = match self {
                ActionDistribution::Gaussian { .. } => out[k],
                ActionDistribution::Bernoulli => f64::from(out[k] > 0.5),
            };
        }
    }

    /// log π(action) for the network output `out`.
    pub fn log_prob(&self, out: &[f64], action: &[f64]) -> f64 {
        match self {
            ActionDistribution::Gaussian { log_std } => action
                .iter()
                .enumerate()
                .map(|(k, &a)| {
                    let z = (a - out[k]) / log_std[k].exp();
                    -0.5 * z * z - log_std[k] - HALF_LOG_2PI
                })
                .sum(),
            ActionDistribution::Bernoulli => action
                .iter()
                .enumerate()
                .map(|(k, &a)| {
                    let p = out[k].clamp(P_MIN, 1.0 - P_MIN);
                    a * p.ln() + (1.0 - a) * (1.0 - p).ln()
                })
                .sum(),
        }
    }
}

/// Gradients with the shape of a [`Policy`]'s parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct PolicyGrads {
    /// The network's.
    pub net: Grads,
    /// ∂/∂ log σ (Gaussian; empty otherwise).
    pub log_std: Vec<f64>,
}

/// Probabilities are kept in [P_MIN, 1 − P_MIN], so that a log-probability
/// stays finite.
const P_MIN: f64 = 1e-6;

/// ½ log 2π.
const HALF_LOG_2PI: f64 = 0.918_938_533_204_672_8;

impl Policy {
    /// Zero gradients for this policy.
    pub fn zero_grads(&self) -> PolicyGrads {
        PolicyGrads {
            net: Grads::zeros(&self.net),
            log_std: match &self.dist {
                ActionDistribution::Gaussian { log_std } => vec![0.0; log_std.len()],
                ActionDistribution::Bernoulli => Vec::new(),
            },
        }
    }

    /// Draw an action for observation `x` into `action`, with the forward
    /// pass left in `acts`; its log-probability.
    pub fn sample(
        &self,
        x: &[f64],
        acts: &mut Vec<Vec<f64>>,
        rng: &mut impl Rng,
        action: &mut [f64],
    ) -> f64 {
        self.net.forward_into(x, acts);
        self.dist.sample(&acts[acts.len() - 1], rng, action)
    }

    /// The most likely action for `x` (μ, or on where p > ½).
    pub fn mode(&self, x: &[f64], acts: &mut Vec<Vec<f64>>, action: &mut [f64]) {
        self.net.forward_into(x, acts);
        self.dist.mode(&acts[acts.len() - 1], action);
    }

    /// log π(action | x), with the forward pass left in `acts`.
    pub fn log_prob(&self, x: &[f64], acts: &mut Vec<Vec<f64>>, action: &[f64]) -> f64 {
        self.net.forward_into(x, acts);
        self.dist.log_prob(&acts[acts.len() - 1], action)
    }

    /// Add `weight` · ∇ log π(action | x) / `n` to `g`, where `acts` is the
    /// forward pass for `x` ([`Self::log_prob`] leaves it).
    pub fn add_log_prob_grad(
        &self,
        acts: &[Vec<f64>],
        action: &[f64],
        weight: f64,
        n: f64,
        g: &mut PolicyGrads,
    ) {
        let out = &acts[acts.len() - 1];
        let dy = self.log_prob_dy(out, action, weight, n, &mut g.log_std);
        self.net.backward(acts, &dy, n, &mut g.net);
    }

    /// `weight` · ∂ log π(action)/∂ output for the network output `out`
    /// (what backpropagation takes), with `weight` · ∂ log π/∂ log σ / `n`
    /// added to `log_std` (Gaussian).
    pub fn log_prob_dy(
        &self,
        out: &[f64],
        action: &[f64],
        weight: f64,
        n: f64,
        log_std_grad: &mut [f64],
    ) -> Vec<f64> {
        match &self.dist {
            ActionDistribution::Gaussian { log_std } => action
                .iter()
                .enumerate()
                .map(|(k, &a)| {
                    let s = log_std[k].exp();
                    let z = (a - out[k]) / s;
                    // ∂/∂ log σ of −½ z² − log σ is z² − 1.
                    log_std_grad[k] += weight * (z * z - 1.0) / n;
                    weight * z / s
                })
                .collect(),
            ActionDistribution::Bernoulli => action
                .iter()
                .enumerate()
                .map(|(k, &a)| {
                    let y = out[k];
                    if y <= P_MIN || y >= 1.0 - P_MIN {
                        // The clamp holds the probability: no gradient.
                        0.0
                    } else {
                        weight * (a / y - (1.0 - a) / (1.0 - y))
                    }
                })
                .collect(),
        }
    }

    /// Add `weight` · ∇H / `n` to `g`, H the entropy of the action
    /// distribution at the forward pass `acts` ([`Self::entropy`]).
    pub fn add_entropy_grad(&self, acts: &[Vec<f64>], weight: f64, n: f64, g: &mut PolicyGrads) {
        let out = &acts[acts.len() - 1];
        if let Some(dy) = self.entropy_dy(out, weight, n, &mut g.log_std) {
            self.net.backward(acts, &dy, n, &mut g.net);
        }
    }

    /// `weight` · ∂H/∂ output for the network output `out`, or `None` where
    /// the output does not enter H (Gaussian: then `weight` / `n` is added
    /// to each ∂/∂ log σ).
    pub fn entropy_dy(
        &self,
        out: &[f64],
        weight: f64,
        n: f64,
        log_std_grad: &mut [f64],
    ) -> Option<Vec<f64>> {
        match &self.dist {
            // H = Σ log σ_k + const: ∂H/∂ log σ_k = 1, and μ does not enter.
            ActionDistribution::Gaussian { .. } => {
                for d in log_std_grad.iter_mut() {
                    *d += weight / n;
                }
                None
            }
            ActionDistribution::Bernoulli => Some(
                out.iter()
                    .map(|&p| {
                        if p <= P_MIN || p >= 1.0 - P_MIN {
                            0.0
                        } else {
                            // ∂/∂p of −p ln p − (1 − p) ln(1 − p).
                            weight * ((1.0 - p) / p).ln()
                        }
                    })
                    .collect(),
            ),
        }
    }

    /// The entropy of the action distribution at the last forward pass
    /// `acts`, nats.
    pub fn entropy(&self, acts: &[Vec<f64>]) -> f64 {
        let out = &acts[acts.len() - 1];
        match &self.dist {
            ActionDistribution::Gaussian { log_std } => {
                log_std.iter().map(|l| l + 0.5 + HALF_LOG_2PI).sum()
            }
            ActionDistribution::Bernoulli => out
                .iter()
                .map(|&p| {
                    let p = p.clamp(P_MIN, 1.0 - P_MIN);
                    -(p * p.ln() + (1.0 - p) * (1.0 - p).ln())
                })
                .sum(),
        }
    }
}

/// A standard normal draw (Box–Muller), from two uniforms of `rng`.
pub fn standard_normal(rng: &mut impl Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Activation;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn policies() -> Vec<Policy> {
        vec![
            Policy {
                net: Mlp::new(&[4, 5, 3], &[Activation::Tanh, Activation::Linear], 2),
                dist: ActionDistribution::Gaussian {
                    log_std: vec![-0.3, 0.1, -1.0],
                },
            },
            Policy {
                net: Mlp::new(&[4, 5, 3], &[Activation::Tanh, Activation::Logistic], 5),
                dist: ActionDistribution::Bernoulli,
            },
        ]
    }

    /// Σ_i w_i log π(a_i | x_i) over a few samples.
    fn objective(p: &Policy, xs: &[Vec<f64>], actions: &[Vec<f64>], w: &[f64]) -> f64 {
        let mut acts = Vec::new();
        xs.iter()
            .zip(actions)
            .zip(w)
            .map(|((x, a), w)| w * p.log_prob(x, &mut acts, a))
            .sum()
    }

    #[test]
    fn log_prob_gradients_match_finite_differences() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        for p in policies() {
            let xs: Vec<Vec<f64>> = (0..6)
                .map(|_| (0..4).map(|_| rng.random_range(-1.0..1.0)).collect())
                .collect();
            let w: Vec<f64> = (0..6).map(|_| rng.random_range(-2.0..2.0)).collect();
            let mut acts = Vec::new();
            let actions: Vec<Vec<f64>> = xs
                .iter()
                .map(|x| {
                    let mut a = vec![0.0; 3];
                    p.sample(x, &mut acts, &mut rng, &mut a);
                    a
                })
                .collect();
            let mut g = p.zero_grads();
            for ((x, a), &wi) in xs.iter().zip(&actions).zip(&w) {
                p.log_prob(x, &mut acts, a);
                p.add_log_prob_grad(&acts, a, wi, 1.0, &mut g);
            }
            let h = 1e-6;
            let mut worst = 0.0f64;
            let mut check = |fd: f64, an: f64| {
                worst = worst.max((fd - an).abs() / fd.abs().max(1e-4));
            };
            for l in 0..p.net.weights.len() {
                for k in 0..p.net.weights[l].len() {
                    let (mut a, mut b) = (p.clone(), p.clone());
                    a.net.weights[l][k] += h;
                    b.net.weights[l][k] -= h;
                    let fd = (objective(&a, &xs, &actions, &w) - objective(&b, &xs, &actions, &w))
                        / (2.0 * h);
                    check(fd, g.net.weights[l][k]);
                }
                for k in 0..p.net.biases[l].len() {
                    let (mut a, mut b) = (p.clone(), p.clone());
                    a.net.biases[l][k] += h;
                    b.net.biases[l][k] -= h;
                    let fd = (objective(&a, &xs, &actions, &w) - objective(&b, &xs, &actions, &w))
                        / (2.0 * h);
                    check(fd, g.net.biases[l][k]);
                }
            }
            if let ActionDistribution::Gaussian { log_std } = &p.dist {
                for k in 0..log_std.len() {
                    let (mut a, mut b) = (p.clone(), p.clone());
                    let bump = |q: &mut Policy, d: f64| {
                        if let ActionDistribution::Gaussian { log_std } = &mut q.dist {
                            log_std[k] += d;
                        }
                    };
                    bump(&mut a, h);
                    bump(&mut b, -h);
                    let fd = (objective(&a, &xs, &actions, &w) - objective(&b, &xs, &actions, &w))
                        / (2.0 * h);
                    check(fd, g.log_std[k]);
                }
            }
            assert!(
                worst < 1e-5,
                "{:?}: relative gradient error {worst:e}",
                p.dist
            );
        }
    }

    #[test]
    fn entropy_gradients_match_finite_differences() {
        let mut rng = ChaCha8Rng::seed_from_u64(12);
        for p in policies() {
            let xs: Vec<Vec<f64>> = (0..5)
                .map(|_| (0..4).map(|_| rng.random_range(-1.0..1.0)).collect())
                .collect();
            let total = |q: &Policy| {
                let mut acts = Vec::new();
                xs.iter()
                    .map(|x| {
                        q.net.forward_into(x, &mut acts);
                        q.entropy(&acts)
                    })
                    .sum::<f64>()
            };
            let mut g = p.zero_grads();
            let mut acts = Vec::new();
            for x in &xs {
                p.net.forward_into(x, &mut acts);
                p.add_entropy_grad(&acts, 1.0, 1.0, &mut g);
            }
            let h = 1e-6;
            let mut worst = 0.0f64;
            for l in 0..p.net.weights.len() {
                for k in 0..p.net.weights[l].len() {
                    let (mut a, mut b) = (p.clone(), p.clone());
                    a.net.weights[l][k] += h;
                    b.net.weights[l][k] -= h;
                    let fd = (total(&a) - total(&b)) / (2.0 * h);
                    worst = worst.max((fd - g.net.weights[l][k]).abs() / fd.abs().max(1e-4));
                }
            }
            if let ActionDistribution::Gaussian { log_std } = &p.dist {
                for k in 0..log_std.len() {
                    let (mut a, mut b) = (p.clone(), p.clone());
                    for (q, d) in [(&mut a, h), (&mut b, -h)] {
                        if let ActionDistribution::Gaussian { log_std } = &mut q.dist {
                            log_std[k] += d;
                        }
                    }
                    let fd = (total(&a) - total(&b)) / (2.0 * h);
                    worst = worst.max((fd - g.log_std[k]).abs() / fd.abs().max(1e-4));
                }
            }
            assert!(worst < 1e-5, "{:?}: relative error {worst:e}", p.dist);
        }
    }

    #[test]
    fn gaussian_draws_have_the_mean_and_spread_of_the_policy() {
        let p = &policies()[0];
        let ActionDistribution::Gaussian { log_std } = &p.dist else {
            unreachable!()
        };
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        let x = [0.3, -0.2, 0.5, 0.1];
        let (mut acts, mut a) = (Vec::new(), vec![0.0; 3]);
        let n = 40_000;
        let mut sum = [0.0; 3];
        let mut sq = [0.0; 3];
        for _ in 0..n {
            p.sample(&x, &mut acts, &mut rng, &mut a);
            for k in 0..3 {
                sum[k] += a[k];
                sq[k] += a[k] * a[k];
            }
        }
        let mu = p.net.forward(&x);
        for k in 0..3 {
            let mean = sum[k] / n as f64;
            let var = sq[k] / n as f64 - mean * mean;
            let s = log_std[k].exp();
            // Five standard errors.
            assert!(
                (mean - mu[k]).abs() < 5.0 * s / (n as f64).sqrt(),
                "mean {mean} vs {}",
                mu[k]
            );
            assert!(
                (var.sqrt() / s - 1.0).abs() < 0.02,
                "spread {} vs {s}",
                var.sqrt()
            );
        }
    }
}
