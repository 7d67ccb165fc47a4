//! Recurrent (Elman) layers: a layer that reads its own activations of the
//! step before, a_l(t) = σ_l(W_l a_{l−1}(t) + U_l a_l(t−1) + b_l) with
//! a_l(−1) = 0 (Elman 1990), the network's memory between the fires of a
//! controller; and backpropagation through time over a sequence of steps
//! (Werbos 1990).
//!
//! A feed-forward network is the case with no recurrent layer: its step is
//! [`Mlp::forward_into`] bit for bit.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::mlp::{activate, slope, Grads, Mlp};

impl Mlp {
    /// Make the layers marked in `layers` (one flag per layer after the
    /// input) recurrent, with U_l drawn uniformly in ±1/√n_l from `seed`
    /// (a spectral radius below 1, so that the memory fades).
    pub fn with_recurrent(mut self, layers: &[bool], seed: u64) -> Mlp {
        if !layers.iter().any(|&r| r) {
            self.recurrent = vec![];
            return self;
        }
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        self.recurrent = (0..self.weights.len())
            .map(|l| {
                let n = self.sizes[l + 1];
                if layers.get(l).copied().unwrap_or(false) {
                    let limit = 1.0 / (n as f64).sqrt();
                    (0..n * n)
                        .map(|_| rng.random_range(-limit..limit))
                        .collect()
                } else {
                    vec![]
                }
            })
            .collect();
        self
    }

    /// Whether any layer is recurrent.
    pub fn is_recurrent(&self) -> bool {
        self.recurrent.iter().any(|u| !u.is_empty())
    }

    /// Whether layer l + 1 (weight index l) is recurrent.
    fn recurrent_at(&self, l: usize) -> Option<&[f64]> {
        self.recurrent
            .get(l)
            .filter(|u| !u.is_empty())
            .map(|u| u.as_slice())
    }

    /// One step: the activations for input `x` into `acts`, the recurrent
    /// layers reading `prev`, the activations of the step before (empty, or
    /// of another shape: the first step, a zero state). No allocation once
    /// `acts` has the network's sizes.
    pub fn forward_step(&self, x: &[f64], prev: &[Vec<f64>], acts: &mut Vec<Vec<f64>>) {
        // Feed-forward, or the first step (a zero state): the plain pass is
        // the step.
        if !self.is_recurrent() || prev.len() != self.sizes.len() {
            self.forward_into(x, acts);
            return;
        }
        acts.resize_with(self.sizes.len(), Vec::new);
        acts[0].clear();
        acts[0].extend_from_slice(x);
        for l in 0..self.weights.len() {
            let memory = self.recurrent_at(l).map(|u| (u, &prev[l + 1]));
            self.layer_into(l, acts, memory);
        }
    }

    /// Layer l + 1 from layer l in `acts`, with U h(t−1) if recurrent.
    fn layer_into(&self, l: usize, acts: &mut [Vec<f64>], memory: Option<(&[f64], &Vec<f64>)>) {
        let (n_in, n_out) = (self.sizes[l], self.sizes[l + 1]);
        let (done, rest) = acts.split_at_mut(l + 1);
        let input = &done[l];
        let out = &mut rest[0];
        out.clear();
        let w = &self.weights[l];
        for o in 0..n_out {
            let row = &w[o * n_in..(o + 1) * n_in];
            let mut z = self.biases[l][o] + row.iter().zip(input).map(|(a, b)| a * b).sum::<f64>();
            if let Some((u, h)) = memory {
                let urow = &u[o * n_out..(o + 1) * n_out];
                z += urow.iter().zip(h).map(|(a, b)| a * b).sum::<f64>();
            }
            out.push(activate(self.activations[l], z));
        }
    }

    /// The activations of every step of a sequence of inputs, from a zero
    /// state.
    pub fn forward_sequence(&self, xs: &[&[f64]]) -> Vec<Vec<Vec<f64>>> {
        let mut out: Vec<Vec<Vec<f64>>> = Vec::with_capacity(xs.len());
        for (t, x) in xs.iter().enumerate() {
            let mut acts = Vec::new();
            let prev: &[Vec<f64>] = if t > 0 { &out[t - 1] } else { &[] };
            self.forward_step(x, prev, &mut acts);
            out.push(acts);
        }
        out
    }

    /// Backpropagation through time: add to `g` the gradient of
    /// Σ_t dy_t · y_t / n, where `seq` holds the activations of each step
    /// ([`Self::forward_sequence`]) and `dys` ∂ℓ/∂y of each step's output.
    pub fn backward_sequence(
        &self,
        seq: &[Vec<Vec<f64>>],
        dys: &[Vec<f64>],
        n: f64,
        g: &mut Grads,
    ) {
        let layers = self.weights.len();
        // ∂ℓ/∂a_{l+1}(t) that reaches step t from step t + 1 through U_l.
        let mut carry: Vec<Vec<f64>> = (0..layers).map(|l| vec![0.0; self.sizes[l + 1]]).collect();
        for t in (0..seq.len()).rev() {
            let acts = &seq[t];
            let mut dh: Vec<f64> = dys[t].clone();
            for l in (0..layers).rev() {
                let (n_in, n_out) = (self.sizes[l], self.sizes[l + 1]);
                let u = self.recurrent_at(l);
                if u.is_some() {
                    for (d, c) in dh.iter_mut().zip(&carry[l]) {
                        *d += c;
                    }
                }
                let delta: Vec<f64> = dh
                    .iter()
                    .zip(&acts[l + 1])
                    .map(|(&d, &y)| d * slope(self.activations[l], y))
                    .collect();
                let input = &acts[l];
                for (o, d) in delta.iter().enumerate() {
                    g.biases[l][o] += d / n;
                    let row = &mut g.weights[l][o * n_in..(o + 1) * n_in];
                    for (gw, a) in row.iter_mut().zip(input) {
                        *gw += d * a / n;
                    }
                }
                if let Some(u) = u {
                    if t > 0 {
                        let h = &seq[t - 1][l + 1];
                        for (o, d) in delta.iter().enumerate() {
                            let row = &mut g.recurrent[l][o * n_out..(o + 1) * n_out];
                            for (gu, a) in row.iter_mut().zip(h) {
                                *gu += d * a / n;
                            }
                        }
                    }
                    carry[l] = (0..n_out)
                        .map(|i| {
                            delta
                                .iter()
                                .enumerate()
                                .map(|(o, d)| d * u[o * n_out + i])
                                .sum()
                        })
                        .collect();
                }
                if l > 0 {
                    let w = &self.weights[l];
                    dh = (0..n_in)
                        .map(|i| {
                            delta
                                .iter()
                                .enumerate()
                                .map(|(o, d)| d * w[o * n_in + i])
                                .sum()
                        })
                        .collect();
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Activation;

    fn net() -> Mlp {
        Mlp::new(
            &[3, 5, 4, 2],
            &[Activation::Tanh, Activation::Logistic, Activation::Linear],
            3,
        )
        .with_recurrent(&[true, true, false], 9)
    }

    /// Σ_t c_t · y_t over a sequence.
    fn objective(m: &Mlp, xs: &[&[f64]], cs: &[Vec<f64>]) -> f64 {
        m.forward_sequence(xs)
            .iter()
            .zip(cs)
            .map(|(a, c)| {
                a.last()
                    .unwrap()
                    .iter()
                    .zip(c)
                    .map(|(y, c)| y * c)
                    .sum::<f64>()
            })
            .sum()
    }

    #[test]
    fn backpropagation_through_time_matches_finite_differences() {
        let mut rng = ChaCha8Rng::seed_from_u64(21);
        let m = net();
        let xs: Vec<Vec<f64>> = (0..6)
            .map(|_| (0..3).map(|_| rng.random_range(-1.0..1.0)).collect())
            .collect();
        let xs: Vec<&[f64]> = xs.iter().map(|x| x.as_slice()).collect();
        let cs: Vec<Vec<f64>> = (0..6)
            .map(|_| (0..2).map(|_| rng.random_range(-1.0..1.0)).collect())
            .collect();
        let mut g = Grads::zeros(&m);
        m.backward_sequence(&m.forward_sequence(&xs), &cs, 1.0, &mut g);
        let h = 1e-6;
        let mut worst = 0.0f64;
        let mut checked = 0;
        let mut check = |fd: f64, an: f64| {
            worst = worst.max((fd - an).abs() / fd.abs().max(1e-4));
            checked += 1;
        };
        let bump = |part: usize, l: usize, k: usize, d: f64| {
            let mut p = m.clone();
            match part {
                0 => p.weights[l][k] += d,
                1 => p.biases[l][k] += d,
                _ => p.recurrent[l][k] += d,
            }
            p
        };
        for l in 0..m.weights.len() {
            for (part, len, grad) in [
                (0, m.weights[l].len(), &g.weights[l]),
                (1, m.biases[l].len(), &g.biases[l]),
                (2, m.recurrent[l].len(), &g.recurrent[l]),
            ] {
                for k in 0..len {
                    let fd = (objective(&bump(part, l, k, h), &xs, &cs)
                        - objective(&bump(part, l, k, -h), &xs, &cs))
                        / (2.0 * h);
                    check(fd, grad[k]);
                }
            }
        }
        // W, b and U of both recurrent layers, W and b of the output.
        assert_eq!(checked, 95, "parameters checked");
        assert!(worst < 1e-6, "relative gradient error {worst:e}");
    }

    #[test]
    fn a_recurrent_layer_remembers_and_a_feed_forward_step_is_the_plain_pass() {
        let m = net();
        let x = [0.3, -0.2, 0.5];
        let (mut a, mut b) = (Vec::new(), Vec::new());
        m.forward_step(&x, &[], &mut a);
        m.forward_step(&x, &a, &mut b);
        assert_ne!(a.last(), b.last(), "the second step reads the first");
        let ff = Mlp::new(&[3, 5, 2], &[Activation::Tanh, Activation::Linear], 3);
        let mut c = Vec::new();
        ff.forward_step(&x, &b, &mut c);
        assert_eq!(c, ff.forward_all(&x));
    }
}
