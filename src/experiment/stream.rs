//! The trainer that learns while the training simulations still run.
//!
//! Finished training runs arrive in any order; the trainer takes them in
//! run-index order and starts each stage of the schedule
//! ([`crate::neural::schedule`]) as soon as the runs it needs are all in.
//! The stages depend only on counts, so the network is the same whatever
//! the number of jobs or the order in which runs finish.

use std::sync::mpsc::Receiver;
use std::time::Instant;

use serde::Serialize;

use super::RunResult;
use crate::model::{Experiment, Network};
use crate::neural::{Stage, Trained, Trainer};

/// When a stage ran, for the timing report (wall clock, not part of the
/// results).
#[derive(Debug, Clone, Serialize)]
pub struct StageTiming {
    /// The stage.
    pub stage: Stage,
    /// Training runs that had finished when it started (in any order).
    pub runs_finished: usize,
    /// Seconds since the ensemble started, when it started.
    pub started: f64,
    /// Seconds it took.
    pub seconds: f64,
}

/// Train on the runs that arrive on `rx` (`train` of them, run indices
/// 0 … train−1). Returns `None` if the channel closes before every stage
/// could run (a simulation failed).
pub fn train(
    rx: Receiver<RunResult>,
    net: &Network,
    e: &Experiment,
    train: usize,
    seed: u64,
    scene_hash: &str,
    clock: Instant,
) -> Option<(Trained, Vec<StageTiming>)> {
    let stages = crate::neural::schedule(train, e.training.batch, e.training.epochs);
    let mut trainer = Trainer::new(net, &e.training, e.target_normalize, seed);
    let mut slots: Vec<Option<RunResult>> = vec![None; train];
    let mut arrived = 0;
    let mut prefix = 0;
    let mut next = 0;
    let mut timing = Vec::new();
    while next < stages.len() {
        // Block for the next run only when no stage is ready.
        if prefix < stages[next].samples {
            let r = rx.recv().ok()?;
            let k = r.run as usize;
            if k < train && slots[k].is_none() {
                slots[k] = Some(r);
                arrived += 1;
            }
            while prefix < train && slots[prefix].is_some() {
                prefix += 1;
            }
            continue;
        }
        let s = stages[next];
        let start = Instant::now();
        let rows: Vec<&RunResult> = slots[..s.samples].iter().flatten().collect();
        let xs: Vec<&[f64]> = rows.iter().map(|r| r.fingerprint.as_slice()).collect();
        let ts: Vec<[f64; 1]> = rows.iter().map(|r| [r.target]).collect();
        let ts: Vec<&[f64]> = ts.iter().map(|t| t.as_slice()).collect();
        trainer.stage(&xs, &ts, s.epochs);
        timing.push(StageTiming {
            stage: s,
            runs_finished: arrived,
            started: start.duration_since(clock).as_secs_f64(),
            seconds: start.elapsed().as_secs_f64(),
        });
        next += 1;
    }
    Some((trainer.finish(scene_hash), timing))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Activation, Loss, Normalize, Population};

    fn setup() -> (Network, Experiment) {
        let net =
            crate::neural::fixtures::network([3, 2, 1], Activation::Logistic, Normalize::MinMax);
        let e = Experiment {
            name: "e".into(),
            runs: 50,
            train: 50,
            validate: 0,
            populations: vec![Population {
                name: "p".into(),
                overrides: vec![],
            }],
            target: "k".into(),
            target_normalize: Normalize::MinMax,
            network: 0,
            training: crate::neural::fixtures::adam(8, 40, 0.01, Loss::Mse),
            outcome: None,
        };
        (net, e)
    }

    fn run(i: u64) -> RunResult {
        let x = i as f64;
        RunResult {
            provenance: Default::default(),
            run: i,
            population: "p".into(),
            target: (x * 0.37).sin(),
            fingerprint: vec![x, (x * 1.3).cos(), x * x],
            closed_loop: None,
        }
    }

    fn trained(order: &[u64]) -> Trained {
        let (net, e) = setup();
        let (tx, rx) = std::sync::mpsc::channel();
        for &i in order {
            tx.send(run(i)).unwrap();
        }
        drop(tx);
        train(rx, &net, &e, 50, 3, "h", Instant::now())
            .expect("all runs came")
            .0
    }

    #[test]
    fn the_network_does_not_depend_on_the_order_runs_arrive_in() {
        let forward: Vec<u64> = (0..50).collect();
        let backward: Vec<u64> = (0..50).rev().collect();
        // Interleaved, with a duplicate that must be ignored.
        let mut mixed: Vec<u64> = (0..50).map(|i| (i * 17) % 50).collect();
        mixed.insert(10, 3);
        let a = trained(&forward);
        assert_eq!(a, trained(&backward));
        assert_eq!(a, trained(&mixed));
        // Warm-up stages every 8 runs, then 40 epochs on all 50.
        let stages = crate::neural::schedule(50, 8, 40);
        assert_eq!(stages.len(), 7);
        let epochs: usize = stages.iter().map(|s| s.epochs).sum();
        assert_eq!(a.loss_history.len(), epochs);
        // The last stage fitted the normalisation on every run.
        assert_eq!(a.inputs.max[2], 49.0 * 49.0);
    }

    #[test]
    fn a_missing_run_leaves_the_trainer_without_a_network() {
        let (net, e) = setup();
        let (tx, rx) = std::sync::mpsc::channel();
        for i in (0..50).filter(|&i| i != 20) {
            tx.send(run(i)).unwrap();
        }
        drop(tx);
        assert!(train(rx, &net, &e, 50, 3, "h", Instant::now()).is_none());
    }
}
