//! A fully connected feed-forward network: the neurons of a scene's
//! `network` block, their synapses (weights) and biases, with
//! backpropagation.
//!
//! Layer l maps a_{l-1} to a_l = σ_l(W_l a_{l-1} + b_l); W_l is stored row
//! by row (output neuron by output neuron). The input layer has no weights.
//! A recurrent (Elman) layer also reads its own activations of the step
//! before: a_l(t) = σ_l(W_l a_{l-1}(t) + U_l a_l(t−1) + b_l), with
//! a_l(−1) = 0; its forward step and backpropagation through time are in
//! [`super::recurrent`].

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::model::Activation;

/// σ(x).
#[inline]
pub fn activate(a: Activation, x: f64) -> f64 {
    match a {
        Activation::Logistic => 1.0 / (1.0 + (-x).exp()),
        Activation::Tanh => x.tanh(),
        Activation::Relu => x.max(0.0),
        Activation::Linear => x,
    }
}

/// dσ/dx expressed through y = σ(x) (all four admit it).
#[inline]
pub fn slope(a: Activation, y: f64) -> f64 {
    match a {
        Activation::Logistic => y * (1.0 - y),
        Activation::Tanh => 1.0 - y * y,
        Activation::Relu => {
            if y > 0.0 {
                1.0
            } else {
                0.0
            }
        }
        Activation::Linear => 1.0,
    }
}

/// Loss functions over the outputs of one sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LossKind {
    /// ½ Σ (y − t)² averaged over the batch.
    Mse,
    /// −Σ [t ln y + (1 − t) ln(1 − y)] averaged over the batch (outputs in (0, 1)).
    CrossEntropy,
}

/// Weights and biases of a network.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Mlp {
    /// Neurons per layer, input first.
    pub sizes: Vec<usize>,
    /// Activation of each layer after the input.
    pub activations: Vec<Activation>,
    /// W_l, `sizes[l] × sizes[l-1]`, row-major, for l = 1..L.
    pub weights: Vec<Vec<f64>>,
    /// b_l for l = 1..L.
    pub biases: Vec<Vec<f64>>,
    /// U_l, `sizes[l] × sizes[l]`, row-major, for l = 1..L: empty for a
    /// feed-forward layer; the whole list empty for a feed-forward network.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub recurrent: Vec<Vec<f64>>,
}

/// Gradients with the shape of an [`Mlp`]'s parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Grads {
    /// ∂L/∂W_l.
    pub weights: Vec<Vec<f64>>,
    /// ∂L/∂b_l.
    pub biases: Vec<Vec<f64>>,
    /// ∂L/∂U_l (the shape of [`Mlp::recurrent`]).
    pub recurrent: Vec<Vec<f64>>,
}

impl Grads {
    /// Zero gradients for `net`.
    pub fn zeros(net: &Mlp) -> Grads {
        Grads {
            weights: net.weights.iter().map(|w| vec![0.0; w.len()]).collect(),
            biases: net.biases.iter().map(|b| vec![0.0; b.len()]).collect(),
            recurrent: net.recurrent.iter().map(|u| vec![0.0; u.len()]).collect(),
        }
    }
}

impl Mlp {
    /// A network with Glorot-uniform weights and zero biases, drawn from
    /// `seed`. `activations` has one entry per layer after the input.
    pub fn new(sizes: &[usize], activations: &[Activation], seed: u64) -> Mlp {
        assert_eq!(
            activations.len() + 1,
            sizes.len(),
            "one activation per non-input layer"
        );
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut weights = Vec::new();
        let mut biases = Vec::new();
        for l in 1..sizes.len() {
            let (n_in, n_out) = (sizes[l - 1], sizes[l]);
            let limit = (6.0 / (n_in + n_out) as f64).sqrt();
            weights.push(
                (0..n_in * n_out)
                    .map(|_| rng.random_range(-limit..limit))
                    .collect(),
            );
            biases.push(vec![0.0; n_out]);
        }
        Mlp {
            sizes: sizes.to_vec(),
            activations: activations.to_vec(),
            weights,
            biases,
            recurrent: vec![],
        }
    }

    /// Activations of every layer for input `x` (the first is `x` itself).
    pub fn forward_all(&self, x: &[f64]) -> Vec<Vec<f64>> {
        let mut acts = vec![x.to_vec()];
        for l in 0..self.weights.len() {
            let (n_in, n_out) = (self.sizes[l], self.sizes[l + 1]);
            let prev = &acts[l];
            let w = &self.weights[l];
            let out: Vec<f64> = (0..n_out)
                .map(|o| {
                    let row = &w[o * n_in..(o + 1) * n_in];
                    let z =
                        self.biases[l][o] + row.iter().zip(prev).map(|(a, b)| a * b).sum::<f64>();
                    activate(self.activations[l], z)
                })
                .collect();
            acts.push(out);
        }
        acts
    }

    /// [`Self::forward_all`] into `acts`, which keeps its buffers: once
    /// they have the network's sizes, no allocation.
    pub fn forward_into(&self, x: &[f64], acts: &mut Vec<Vec<f64>>) {
        acts.resize_with(self.sizes.len(), Vec::new);
        acts[0].clear();
        acts[0].extend_from_slice(x);
        for l in 0..self.weights.len() {
            let (n_in, n_out) = (self.sizes[l], self.sizes[l + 1]);
            let (done, rest) = acts.split_at_mut(l + 1);
            let prev = &done[l];
            let out = &mut rest[0];
            out.clear();
            let w = &self.weights[l];
            for o in 0..n_out {
                let row = &w[o * n_in..(o + 1) * n_in];
                let z = self.biases[l][o] + row.iter().zip(prev).map(|(a, b)| a * b).sum::<f64>();
                out.push(activate(self.activations[l], z));
            }
        }
    }

    /// Add to `g` the gradient of Σ_k dy_k · y_k / n with respect to every
    /// weight and bias, where y = the output of the forward pass whose
    /// activations are `acts` and `dy` = ∂ℓ/∂y of one sample
    /// (backpropagation; dividing by the batch size `n` here keeps the
    /// supervised trainer's sums bit for bit).
    pub fn backward(&self, acts: &[Vec<f64>], dy: &[f64], n: f64, g: &mut Grads) {
        let last = self.activations.len() - 1;
        let y = &acts[acts.len() - 1];
        // δ_L = ∂ℓ/∂z_L.
        let mut delta: Vec<f64> = dy
            .iter()
            .zip(y)
            .map(|(&d, &y)| d * slope(self.activations[last], y))
            .collect();
        for l in (0..self.weights.len()).rev() {
            let n_in = self.sizes[l];
            let prev = &acts[l];
            for (o, d) in delta.iter().enumerate() {
                g.biases[l][o] += d / n;
                let row = &mut g.weights[l][o * n_in..(o + 1) * n_in];
                for (gw, a) in row.iter_mut().zip(prev) {
                    *gw += d * a / n;
                }
            }
            if l > 0 {
                let w = &self.weights[l];
                delta = (0..n_in)
                    .map(|i| {
                        let back: f64 = delta
                            .iter()
                            .enumerate()
                            .map(|(o, d)| d * w[o * n_in + i])
                            .sum();
                        back * slope(self.activations[l - 1], prev[i])
                    })
                    .collect();
            }
        }
    }

    /// Output for input `x`.
    pub fn forward(&self, x: &[f64]) -> Vec<f64> {
        self.forward_all(x).pop().unwrap_or_default()
    }

    /// Mean loss over a batch and its gradient with respect to every weight
    /// and bias, by backpropagation.
    pub fn loss_and_grad(&self, xs: &[&[f64]], ts: &[&[f64]], loss: LossKind) -> (f64, Grads) {
        let mut g = Grads::zeros(self);
        let mut total = 0.0;
        let n = xs.len().max(1) as f64;
        for (x, t) in xs.iter().zip(ts) {
            let acts = self.forward_all(x);
            let y = acts.last().expect("at least the input layer");
            // ∂ℓ/∂y of the sample.
            let dy: Vec<f64> = y
                .iter()
                .zip(t.iter())
                .map(|(&y, &t)| match loss {
                    LossKind::Mse => {
                        total += 0.5 * (y - t) * (y - t);
                        y - t
                    }
                    LossKind::CrossEntropy => {
                        let yc = y.clamp(1e-12, 1.0 - 1e-12);
                        total -= t * yc.ln() + (1.0 - t) * (1.0 - yc).ln();
                        // With a logistic output, times σ'(z) this is y − t.
                        (yc - t) / (yc * (1.0 - yc))
                    }
                })
                .collect();
            self.backward(&acts, &dy, n, &mut g);
        }
        (total / n, g)
    }

    /// Mean loss over a batch.
    pub fn loss(&self, xs: &[&[f64]], ts: &[&[f64]], loss: LossKind) -> f64 {
        self.loss_and_grad(xs, ts, loss).0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn data() -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let xs: Vec<Vec<f64>> = (0..7)
            .map(|_| (0..5).map(|_| rng.random_range(0.0..1.0)).collect())
            .collect();
        let ts: Vec<Vec<f64>> = (0..7)
            .map(|_| (0..2).map(|_| rng.random_range(0.1..0.9)).collect())
            .collect();
        (xs, ts)
    }

    #[test]
    fn gradients_match_finite_differences() {
        for (acts, loss) in [
            ([Activation::Logistic, Activation::Logistic], LossKind::Mse),
            (
                [Activation::Tanh, Activation::Logistic],
                LossKind::CrossEntropy,
            ),
            ([Activation::Relu, Activation::Linear], LossKind::Mse),
        ] {
            let net = Mlp::new(&[5, 4, 2], &acts, 9);
            let (xs, ts) = data();
            let xr: Vec<&[f64]> = xs.iter().map(|v| v.as_slice()).collect();
            let tr: Vec<&[f64]> = ts.iter().map(|v| v.as_slice()).collect();
            let (_, g) = net.loss_and_grad(&xr, &tr, loss);
            let h = 1e-6;
            let mut worst = 0.0f64;
            for l in 0..net.weights.len() {
                for k in 0..net.weights[l].len() {
                    let mut p = net.clone();
                    let mut m = net.clone();
                    p.weights[l][k] += h;
                    m.weights[l][k] -= h;
                    let fd = (p.loss(&xr, &tr, loss) - m.loss(&xr, &tr, loss)) / (2.0 * h);
                    worst = worst.max((fd - g.weights[l][k]).abs() / fd.abs().max(1e-6));
                }
                for k in 0..net.biases[l].len() {
                    let mut p = net.clone();
                    let mut m = net.clone();
                    p.biases[l][k] += h;
                    m.biases[l][k] -= h;
                    let fd = (p.loss(&xr, &tr, loss) - m.loss(&xr, &tr, loss)) / (2.0 * h);
                    worst = worst.max((fd - g.biases[l][k]).abs() / fd.abs().max(1e-6));
                }
            }
            assert!(
                worst < 1e-5,
                "{acts:?} {loss:?}: relative gradient error {worst:e}"
            );
        }
    }
}
