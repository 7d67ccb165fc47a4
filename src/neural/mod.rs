//! Neurons: the information half of the particle–neuron duality.
//!
//! A scene's `network` block is a layered graph of neurons whose first layer
//! reads a sensor (hybrid neurons: the sorter's cilium roots) and whose
//! outputs drive switches (hybrid neurons: the gates). This module holds the
//! dense layers with backpropagation ([`mlp`]), the optimisers ([`optim`]),
//! min–max normalisation ([`normalize`]) and mini-batch training
//! ([`train`]), and the [`Trained`] network as it is saved: weights, the
//! normalisation of inputs and targets fitted on the training set, and the
//! hash of the scene it was trained on.

pub mod learner;
pub mod mlp;
pub mod normalize;
pub mod optim;
pub mod policy;
pub mod recurrent;
pub mod rl;
pub mod trainer;

use serde::{Deserialize, Serialize};

use crate::model::{Network, Normalize, Training};

pub use mlp::{LossKind, Mlp};
pub use normalize::MinMax;
pub use trainer::{schedule, Stage, Trainer};

/// Losses in JSON: a value that is not finite (a diverged start) is written
/// as `null`, which JSON has for it, and read back as NaN.
mod finite_or_null {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(v: &[f64], s: S) -> Result<S::Ok, S::Error> {
        let o: Vec<Option<f64>> = v.iter().map(|x| x.is_finite().then_some(*x)).collect();
        o.serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        let o: Vec<Option<f64>> = Vec::deserialize(d)?;
        Ok(o.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect())
    }
}

/// A trained network with everything needed to use it on new inputs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trained {
    /// Network name in the scene.
    pub name: String,
    /// Hash of the scene source it was trained on.
    pub scene_hash: String,
    /// Weights and biases.
    pub mlp: Mlp,
    /// Input normalisation (eq. 5), fitted on the training inputs.
    pub inputs: MinMax,
    /// Target normalisation (eq. 6), fitted on the training targets.
    pub targets: MinMax,
    /// Mean loss after each epoch (of the start that was kept).
    #[serde(with = "finite_or_null")]
    pub loss_history: Vec<f64>,
    /// With `restarts` > 1: each start's final training loss, in order (NaN
    /// for a start that diverged).
    #[serde(
        default,
        skip_serializing_if = "Vec::is_empty",
        with = "finite_or_null"
    )]
    pub restart_losses: Vec<f64>,
    /// The start that was kept (0 without restarts).
    #[serde(default)]
    pub kept_start: usize,
    /// What it was trained from (set by `dmp ensemble`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub provenance: Option<crate::provenance::Provenance>,
    /// A policy learnt by reinforcement: how its outputs become actions.
    /// A run then acts with the distribution's mode (μ, or on where
    /// p > ½), as the evaluation episodes did.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub policy: Option<policy::ActionDistribution>,
}

impl Trained {
    /// The network's (normalised) output for a raw input.
    pub fn predict(&self, raw: &[f64]) -> Vec<f64> {
        self.mlp.forward(&self.inputs.apply(raw))
    }

    /// The network as JSON (what `network.json` holds); the caller writes
    /// it (`crate::io::network`). Non-finite losses are written as null; a
    /// non-finite weight (a diverged network) is an error.
    pub fn to_json(&self) -> Result<Vec<u8>, String> {
        serde_json::to_vec_pretty(self).map_err(|e| e.to_string())
    }

    /// A network from its JSON, checked to be consistent.
    pub fn from_json(bytes: &[u8]) -> Result<Trained, String> {
        let t: Trained = serde_json::from_slice(bytes).map_err(|e| e.to_string())?;
        t.validate()?;
        Ok(t)
    }

    /// Whether the weights, biases, activations and normalisations fit the
    /// layer sizes.
    pub fn validate(&self) -> Result<(), String> {
        let m = &self.mlp;
        let s = &m.sizes;
        if s.len() < 2 || s.contains(&0) {
            return Err(format!(
                "layer sizes {s:?}: a network needs at least two non-empty layers"
            ));
        }
        if m.activations.len() != s.len() - 1
            || m.weights.len() != s.len() - 1
            || m.biases.len() != s.len() - 1
        {
            return Err(
                "one activation, weight matrix and bias vector per layer after the input".into(),
            );
        }
        for l in 1..s.len() {
            if m.weights[l - 1].len() != s[l] * s[l - 1] || m.biases[l - 1].len() != s[l] {
                return Err(format!(
                    "layer {l}: weights or biases do not match sizes {} x {}",
                    s[l],
                    s[l - 1]
                ));
            }
        }
        if !m.recurrent.is_empty() {
            if m.recurrent.len() != s.len() - 1 {
                return Err("one recurrent matrix (or none) per layer after the input".into());
            }
            for l in 1..s.len() {
                let u = m.recurrent[l - 1].len();
                if u != 0 && u != s[l] * s[l] {
                    return Err(format!(
                        "layer {l}: the recurrent weights do not match {0} x {0}",
                        s[l]
                    ));
                }
            }
        }
        let (n_in, n_out) = (s[0], s[s.len() - 1]);
        if self.inputs.min.len() != n_in || self.inputs.max.len() != n_in {
            return Err(format!(
                "the input normalisation has the wrong length for {n_in} inputs"
            ));
        }
        if self.targets.min.len() != n_out || self.targets.max.len() != n_out {
            return Err(format!(
                "the target normalisation has the wrong length for {n_out} outputs"
            ));
        }
        Ok(())
    }
}

/// Train the network a scene declares on raw inputs and raw targets.
/// Inputs and targets are min–max normalised as the scene says, the
/// weights are drawn from `seed`, and each epoch visits the samples in an
/// order shuffled from `seed`.
pub fn train(
    net: &Network,
    training: &Training,
    target_normalize: Normalize,
    inputs: &[Vec<f64>],
    targets: &[Vec<f64>],
    seed: u64,
    scene_hash: &str,
) -> Trained {
    let mut t = Trainer::new(net, training, target_normalize, seed);
    let rows: Vec<&[f64]> = inputs.iter().map(|v| v.as_slice()).collect();
    let trows: Vec<&[f64]> = targets.iter().map(|v| v.as_slice()).collect();
    t.stage(&rows, &trows, training.epochs);
    t.finish(scene_hash)
}

/// Networks and training settings for the unit tests.
#[cfg(test)]
pub(crate) mod fixtures {
    use crate::model::{Activation, Layer, Loss, Network, Normalize, Optimizer, Training};

    /// A linear input layer, one hidden layer and a logistic output, of
    /// `sizes` neurons.
    pub fn network(sizes: [usize; 3], hidden: Activation, normalize: Normalize) -> Network {
        let layer = |name: &str, size, activation| Layer {
            name: name.into(),
            size,
            activation,
            from: Vec::new(),
            window: 1,
            recurrent: false,
        };
        Network {
            every: None,
            name: "n".into(),
            layers: vec![
                layer("input", sizes[0], Activation::Linear),
                layer("hidden", sizes[1], hidden),
                layer("out", sizes[2], Activation::Logistic),
            ],
            normalize,
            trained: None,
            agent: None,
        }
    }

    /// Adam (β1 0.9, β2 0.999) from one start.
    pub fn adam(batch: usize, epochs: usize, learning_rate: f64, loss: Loss) -> Training {
        Training {
            batch,
            epochs,
            optimizer: Optimizer::Adam {
                beta1: 0.9,
                beta2: 0.999,
            },
            learning_rate,
            loss,
            restarts: 1,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Activation, Loss};

    fn xor_net() -> (Network, Training) {
        (
            fixtures::network([2, 4, 1], Activation::Tanh, Normalize::None),
            fixtures::adam(4, 2000, 0.05, Loss::CrossEntropy),
        )
    }

    /// The four XOR cases and their answers.
    fn xor_data() -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
        let xs = vec![
            vec![0.0, 0.0],
            vec![0.0, 1.0],
            vec![1.0, 0.0],
            vec![1.0, 1.0],
        ];
        let ts = vec![vec![0.0], vec![1.0], vec![1.0], vec![0.0]];
        (xs, ts)
    }

    #[test]
    fn a_small_network_learns_xor() {
        let (net, training) = xor_net();
        let (xs, ts) = xor_data();
        let t = train(&net, &training, Normalize::None, &xs, &ts, 1, "h");
        for (x, y) in xs.iter().zip(&ts) {
            let p = t.predict(x)[0];
            assert!((p - y[0]).abs() < 0.1, "xor{x:?} = {p}");
        }
        assert!(t.loss_history.last().unwrap() < &t.loss_history[0]);
    }

    #[test]
    fn training_is_reproducible_and_save_load_round_trips() {
        let (net, training) = xor_net();
        let (xs, ts) = xor_data();
        let short = Training {
            epochs: 50,
            ..training
        };
        let a = train(&net, &short, Normalize::MinMax, &xs, &ts, 7, "h");
        let b = train(&net, &short, Normalize::MinMax, &xs, &ts, 7, "h");
        assert_eq!(a, b, "same seed, same network");
        let path = std::env::temp_dir().join(format!("dmp-net-{}.json", std::process::id()));
        std::fs::write(&path, a.to_json().unwrap()).unwrap();
        let c = Trained::from_json(&std::fs::read(&path).unwrap()).unwrap();
        std::fs::remove_file(&path).unwrap();
        assert_eq!(a, c, "a saved network loads back the same");
        assert_eq!(a.predict(&[1.0, 0.0]), c.predict(&[1.0, 0.0]));
    }

    #[test]
    fn restarts_keep_the_start_with_the_lowest_training_loss() {
        let (net, training) = xor_net();
        let (xs, ts) = xor_data();
        let short = Training {
            epochs: 30,
            ..training
        };
        let one = train(&net, &short, Normalize::None, &xs, &ts, 7, "h");
        let four = Training {
            restarts: 4,
            ..short
        };
        let best = train(&net, &four, Normalize::None, &xs, &ts, 7, "h");
        let l = &best.restart_losses;
        assert_eq!(l.len(), 4);
        // Start 0 is plain training with the same seed.
        assert_eq!(l[0], *one.loss_history.last().unwrap());
        let low = l.iter().copied().fold(f64::INFINITY, f64::min);
        assert_eq!(*best.loss_history.last().unwrap(), low);
        assert_eq!(l[best.kept_start], low);
        // The starts differ (else the choice would mean nothing).
        assert!(l.iter().any(|&x| x != l[0]), "{l:?}");
        assert!(one.restart_losses.is_empty());
    }
}
