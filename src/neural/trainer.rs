//! Training in stages, so that a network can learn while the simulations
//! that feed it are still running.
//!
//! A [`Trainer`] keeps its weights, optimiser state and shuffling stream
//! from one stage to the next. Each stage refits the min–max normalisation
//! (eqs. 5–6) on the samples it is given and trains on them for a number of
//! epochs; the last stage sees the whole training set for the full epochs,
//! so the saved normalisation is the training set's and the network has
//! had at least what batch training gives it. [`schedule`] fixes the stages from
//! counts alone, so the result never depends on when samples arrived.

use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::{optim, LossKind, MinMax, Mlp, Trained};
use crate::model::{Loss, Network, Normalize, Training};

/// One stage of a training schedule.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Stage {
    /// Training samples it trains on: the first `samples` by run index.
    pub samples: usize,
    /// Epochs it runs.
    pub epochs: usize,
}

/// The stages for `train` samples arriving over time. Each time another
/// `batch` samples are in, a warm-up stage trains on those so far for their
/// share of `epochs` (in proportion to the samples, rounded down and
/// cumulated; a stage that would get no epoch is skipped); the last stage
/// then trains `epochs` epochs on every sample, as batch training would,
/// starting from the warmed-up weights. With `train <= batch` this is one
/// stage: plain batch training.
pub fn schedule(train: usize, batch: usize, epochs: usize) -> Vec<Stage> {
    if train == 0 {
        return vec![];
    }
    let batch = batch.max(1);
    let mut out = Vec::new();
    let mut given = 0;
    let mut n = batch;
    while n < train {
        let upto = epochs * n / train;
        if upto > given {
            out.push(Stage {
                samples: n,
                epochs: upto - given,
            });
            given = upto;
        }
        n += batch;
    }
    out.push(Stage {
        samples: train,
        epochs,
    });
    out
}

/// One start of the network: its weights, optimiser state, shuffling
/// stream and loss history.
struct Start {
    mlp: Mlp,
    opt: optim::Optim,
    rng: ChaCha8Rng,
    history: Vec<f64>,
}

impl Start {
    /// The loss after the last epoch (+∞ before any, or if it is NaN), by
    /// which the kept start is chosen.
    fn final_loss(&self) -> f64 {
        match self.history.last() {
            Some(l) if !l.is_nan() => *l,
            _ => f64::INFINITY,
        }
    }
}

/// The seed of start `r`: start 0 uses the experiment's seed itself, so
/// that `restarts 1` is plain training.
fn start_seed(seed: u64, r: usize) -> u64 {
    seed.wrapping_add((r as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15))
}

/// A network being trained, stage after stage, from one or more starts.
pub struct Trainer {
    name: String,
    starts: Vec<Start>,
    loss: LossKind,
    batch: usize,
    input_normalize: Normalize,
    target_normalize: Normalize,
    inputs: MinMax,
    targets: MinMax,
}

impl Trainer {
    /// Fresh networks as the scene declares them (`training.restarts` of
    /// them), weights drawn from `seed` and seeds derived from it.
    pub fn new(
        net: &Network,
        training: &Training,
        target_normalize: Normalize,
        seed: u64,
    ) -> Trainer {
        let sizes: Vec<usize> = net.layers.iter().map(|l| l.size).collect();
        let acts: Vec<_> = net.layers.iter().skip(1).map(|l| l.activation).collect();
        let starts = (0..training.restarts.max(1))
            .map(|r| {
                let seed = start_seed(seed, r);
                let mlp = Mlp::new(&sizes, &acts, seed);
                Start {
                    opt: optim::Optim::new(training.optimizer, training.learning_rate, &mlp),
                    rng: ChaCha8Rng::seed_from_u64(seed ^ 0x5eed_5eed),
                    history: Vec::new(),
                    mlp,
                }
            })
            .collect();
        Trainer {
            name: net.name.clone(),
            starts,
            loss: match training.loss {
                Loss::Mse => LossKind::Mse,
                Loss::CrossEntropy => LossKind::CrossEntropy,
            },
            batch: training.batch.max(1),
            input_normalize: net.normalize,
            target_normalize,
            inputs: MinMax::identity(sizes[0]),
            targets: MinMax::identity(*sizes.last().unwrap_or(&1)),
        }
    }

    /// Refit the normalisations on these raw samples and train every start
    /// on them for `epochs` epochs of shuffled mini-batches.
    pub fn stage(&mut self, inputs: &[&[f64]], targets: &[&[f64]], epochs: usize) {
        if self.input_normalize == Normalize::MinMax {
            self.inputs = MinMax::fit(inputs);
        }
        if self.target_normalize == Normalize::MinMax {
            self.targets = MinMax::fit(targets);
        }
        let xs: Vec<Vec<f64>> = inputs.iter().map(|x| self.inputs.apply(x)).collect();
        let ts: Vec<Vec<f64>> = targets.iter().map(|t| self.targets.apply(t)).collect();
        let all_x: Vec<&[f64]> = xs.iter().map(|v| v.as_slice()).collect();
        let all_t: Vec<&[f64]> = ts.iter().map(|v| v.as_slice()).collect();
        let mut order: Vec<usize> = (0..xs.len()).collect();
        for st in &mut self.starts {
            for _ in 0..epochs {
                order.shuffle(&mut st.rng);
                for batch in order.chunks(self.batch) {
                    let bx: Vec<&[f64]> = batch.iter().map(|&i| all_x[i]).collect();
                    let bt: Vec<&[f64]> = batch.iter().map(|&i| all_t[i]).collect();
                    let (_, g) = st.mlp.loss_and_grad(&bx, &bt, self.loss);
                    st.opt.update(&mut st.mlp, &g);
                }
                st.history.push(st.mlp.loss(&all_x, &all_t, self.loss));
            }
        }
    }

    /// The trained network, tagged with the scene it was trained on: of the
    /// starts, the one with the lowest final training loss (the first on a
    /// tie). The validation set plays no part in the choice.
    pub fn finish(self, scene_hash: &str) -> Trained {
        let rank: Vec<f64> = self.starts.iter().map(Start::final_loss).collect();
        let kept = (0..self.starts.len())
            .min_by(|&a, &b| rank[a].total_cmp(&rank[b]))
            .unwrap_or(0);
        let restart_losses: Vec<f64> = self
            .starts
            .iter()
            .map(|s| s.history.last().copied().unwrap_or(f64::NAN))
            .collect();
        let best = self
            .starts
            .into_iter()
            .nth(kept)
            .expect("a trainer has at least one start");
        Trained {
            name: self.name,
            scene_hash: scene_hash.to_string(),
            mlp: best.mlp,
            inputs: self.inputs,
            targets: self.targets,
            loss_history: best.history,
            provenance: None,
            policy: None,
            restart_losses: if restart_losses.len() > 1 {
                restart_losses
            } else {
                Vec::new()
            },
            kept_start: kept,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_schedule_warms_up_on_the_runs_so_far_and_ends_with_every_epoch_on_every_sample() {
        let pairs = |s: Vec<Stage>| -> Vec<(usize, usize)> {
            s.iter().map(|s| (s.samples, s.epochs)).collect()
        };
        assert_eq!(
            pairs(schedule(150, 100, 1000)),
            vec![(100, 666), (150, 1000)]
        );
        assert_eq!(pairs(schedule(20, 100, 1000)), vec![(20, 1000)]);
        // More warm-up stages than epochs: those without an epoch are skipped.
        assert_eq!(pairs(schedule(10, 1, 3)), vec![(4, 1), (7, 1), (10, 3)]);
        assert!(schedule(0, 100, 1000).is_empty());
    }

    #[test]
    fn a_diverged_start_is_never_kept_and_its_loss_survives_save_and_load() {
        use crate::model::Activation;
        let net =
            super::super::fixtures::network([2, 3, 1], Activation::Logistic, Normalize::MinMax);
        let training = Training {
            restarts: 3,
            ..super::super::fixtures::adam(2, 5, 0.01, Loss::Mse)
        };
        let mut t = Trainer::new(&net, &training, Normalize::MinMax, 1);
        let xs = [[0.0, 1.0], [1.0, 0.0], [1.0, 1.0]];
        let ys = [[0.2], [0.7], [0.4]];
        let x: Vec<&[f64]> = xs.iter().map(|v| v.as_slice()).collect();
        let y: Vec<&[f64]> = ys.iter().map(|v| v.as_slice()).collect();
        t.stage(&x, &y, 5);
        // Start 0 diverged: its loss is NaN, which compares with nothing and
        // must never win.
        t.starts[0].history.push(f64::NAN);
        let trained = t.finish("h");
        assert_ne!(trained.kept_start, 0);
        assert!(trained.restart_losses[0].is_nan());
        let path = std::env::temp_dir().join(format!("dmp-nan-{}.json", std::process::id()));
        std::fs::write(&path, trained.to_json().unwrap()).unwrap();
        let back = super::Trained::from_json(&std::fs::read(&path).unwrap())
            .expect("a NaN loss loads back");
        std::fs::remove_file(&path).unwrap();
        assert!(back.restart_losses[0].is_nan());
        assert_eq!(back.restart_losses[1..], trained.restart_losses[1..]);
        assert_eq!(back.mlp, trained.mlp);
    }
}
