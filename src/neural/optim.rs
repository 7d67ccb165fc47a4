//! Optimisers: mini-batch gradient descent with momentum, and Adam
//! (Kingma & Ba 2015).

use super::mlp::{Grads, Mlp};
use crate::model::Optimizer;

/// An optimiser with its state.
#[derive(Debug, Clone)]
pub struct Optim {
    kind: Optimizer,
    lr: f64,
    step: u64,
    /// First moments (or momentum), shaped like the parameters.
    m: Grads,
    /// Second moments (Adam).
    v: Grads,
}

fn zeros_like(net: &Mlp) -> Grads {
    Grads::zeros(net)
}

impl Optim {
    /// An optimiser for `net` with learning rate `lr`.
    pub fn new(kind: Optimizer, lr: f64, net: &Mlp) -> Optim {
        Optim {
            kind,
            lr,
            step: 0,
            m: zeros_like(net),
            v: zeros_like(net),
        }
    }

    /// Apply one update.
    pub fn update(&mut self, net: &mut Mlp, g: &Grads) {
        self.step += 1;
        let t = self.step as i32;
        let lr = self.lr;
        let kind = self.kind;
        let apply = |p: &mut [f64], g: &[f64], m: &mut [f64], v: &mut [f64]| match kind {
            Optimizer::Sgd { momentum } => {
                for k in 0..p.len() {
                    m[k] = momentum * m[k] + g[k];
                    p[k] -= lr * m[k];
                }
            }
            Optimizer::Adam { beta1, beta2 } => {
                let (c1, c2) = (1.0 - beta1.powi(t), 1.0 - beta2.powi(t));
                for k in 0..p.len() {
                    m[k] = beta1 * m[k] + (1.0 - beta1) * g[k];
                    v[k] = beta2 * v[k] + (1.0 - beta2) * g[k] * g[k];
                    p[k] -= lr * (m[k] / c1) / ((v[k] / c2).sqrt() + 1e-8);
                }
            }
        };
        for l in 0..net.weights.len() {
            apply(
                &mut net.weights[l],
                &g.weights[l],
                &mut self.m.weights[l],
                &mut self.v.weights[l],
            );
            apply(
                &mut net.biases[l],
                &g.biases[l],
                &mut self.m.biases[l],
                &mut self.v.biases[l],
            );
        }
        for l in 0..net.recurrent.len() {
            apply(
                &mut net.recurrent[l],
                &g.recurrent[l],
                &mut self.m.recurrent[l],
                &mut self.v.recurrent[l],
            );
        }
    }
}
