//! `dmp ensemble --measure-scaling`: the numbers of the scale model of an
//! ensemble across ranks, measured here, and the efficiency they predict.
//!
//! Measured: a run's cost on one thread (the median of a few), the bytes
//! of a record (a log row, as it travels) and of a phase's context (the
//! network or policy every rank is sent), and rank 0's own work per record
//! in isolation: decoding it, appending it to the log (written and synced),
//! and the training it feeds (the supervised trainer's stages, or one
//! policy update per batch). The model ([`Scaling::efficiency`]) assumes
//! runs of equal cost, one thread per rank, rank 0 serving while it
//! simulates, and a network fast enough that a record's transfer is small
//! against its absorption (the bytes are reported to check that).

use std::time::Instant;

use serde::Serialize;

use super::learning::{self, episode_at, EpisodeRow, EpisodeSpec};
use super::log::Log;
use super::ranks::{run_at, Work};
use super::{network_hash, EnsembleError, EnsembleOptions, RunResult};
use crate::model::SceneSource;
use crate::neural::learner::Learner;
use crate::provenance::Provenance;

/// What was measured, s and bytes.
#[derive(Debug, Clone, Serialize)]
pub struct Scaling {
    /// The experiment.
    pub experiment: String,
    /// `supervised` or `reinforcement`.
    pub kind: &'static str,
    /// Runs (or episodes) sampled for the costs.
    pub sampled: usize,
    /// A run's cost on one thread, s: training runs (or episodes).
    pub run_seconds: f64,
    /// A validation run's (or an evaluation episode's), s.
    pub closed_loop_seconds: f64,
    /// Training runs (episodes), validation runs (evaluation episodes).
    pub counts: (usize, usize),
    /// Episodes per batch (reinforcement learning), 0 otherwise.
    pub batch: usize,
    /// A record's bytes, as it travels to rank 0.
    pub record_bytes: usize,
    /// A phase's context (the network, the policy), sent to every rank.
    pub broadcast_bytes: usize,
    /// Rank 0's time per record: decode, append to the log and sync.
    pub absorb_seconds: f64,
    /// Rank 0's estimate of a run's length, per run (building its model).
    pub estimate_seconds: f64,
    /// Training on rank 0: the supervised trainer's last stage (what
    /// follows the last training run), or one policy update.
    pub train_seconds: f64,
    /// The supervised trainer's stages in all (they overlap the runs).
    pub train_total_seconds: f64,
}

fn median(mut xs: Vec<f64>) -> f64 {
    xs.sort_by(f64::total_cmp);
    xs.get(xs.len() / 2).copied().unwrap_or(0.0)
}

fn timed<T>(f: impl FnOnce() -> T) -> (T, f64) {
    let t = Instant::now();
    let r = f();
    (r, t.elapsed().as_secs_f64())
}

/// Rank 0's time per record: decode the bytes, append and sync, `n` times
/// into a scratch log in `dir`.
fn absorb<T: Serialize + serde::de::DeserializeOwned>(
    dir: &std::path::Path,
    record: &T,
    n: usize,
) -> Result<f64, EnsembleError> {
    let bytes = serde_json::to_vec(record).map_err(std::io::Error::other)?;
    let path = dir.join("scaling-scratch.jsonl");
    let log = Log::open(&path, 0, n)?;
    let (r, secs) = timed(|| -> Result<(), EnsembleError> {
        for _ in 0..n {
            let r: T = serde_json::from_slice(&bytes).map_err(std::io::Error::other)?;
            log.append(&r, &|_, _| {})?;
        }
        Ok(())
    });
    r?;
    drop(log);
    let _ = std::fs::remove_file(&path);
    Ok(secs / n as f64)
}

/// Measure the scale model of the scene's experiment: `sample` runs (or
/// episodes) of each kind, one at a time.
pub fn measure(
    src: &SceneSource,
    opts: &EnsembleOptions,
    sample: usize,
) -> Result<Scaling, EnsembleError> {
    let nominal = src
        .nominal()
        .map_err(|d| EnsembleError::Setup(src.sources.render(&d, false)))?;
    std::fs::create_dir_all(&opts.out).map_err(|e| crate::io::atomic::at(&opts.out, e))?;
    let sample = sample.max(1);
    let seed = opts.seed.unwrap_or(nominal.scene.seed);
    let provenance = Provenance::of(src, seed);
    if let Some(e) = nominal.experiments.first() {
        let pops: Vec<String> = e.populations.iter().map(|p| p.name.clone()).collect();
        let total = opts.runs.unwrap_or(e.runs);
        let train = (total * e.train).div_ceil(e.runs.max(1)).min(total);
        let validate = (total - train).min((total * e.validate).div_ceil(e.runs.max(1)));
        let mut open = Vec::new();
        let mut costs = Vec::new();
        for i in 0..sample as u64 {
            let (r, s) = timed(|| run_at(src, opts.seed, &pops, i, None));
            open.push(r?);
            costs.push(s);
        }
        // The trainer on `train` records (the sampled ones, cycled: its
        // cost depends on their number, not their values).
        let net = &nominal.networks[e.network as usize];
        let (tx, rx) = std::sync::mpsc::channel();
        for i in 0..train {
            let mut r = open[i % open.len()].clone();
            r.run = i as u64;
            let _ = tx.send(r);
        }
        drop(tx);
        let clock = Instant::now();
        let (trained, stages) =
            super::stream::train(rx, net, e, train, seed, &nominal.scene.hash, clock)
                .ok_or_else(|| EnsembleError::Setup("the trainer did not finish".into()))?;
        let hash = network_hash(&trained);
        let closed = e.outcome.is_some();
        let mut closed_costs = Vec::new();
        let mut record = open[0].clone();
        for i in train as u64..(train + sample.min(validate.max(1))) as u64 {
            let network = closed.then_some((&trained, hash.as_str()));
            let (r, s) = timed(|| run_at(src, opts.seed, &pops, i, network));
            record = r?;
            closed_costs.push(s);
        }
        let work = Work::Runs {
            provenance,
            seed: opts.seed,
            network: Some((trained.clone(), hash)),
        };
        let (_, estimate) = timed(|| {
            for i in 0..sample as u64 {
                super::declared_steps(
                    src,
                    opts.seed,
                    i,
                    Some(&pops[i as usize % pops.len()]),
                    true,
                );
            }
        });
        return Ok(Scaling {
            experiment: e.name.clone(),
            kind: "supervised",
            sampled: sample,
            run_seconds: median(costs),
            closed_loop_seconds: median(closed_costs),
            counts: (train, validate),
            batch: 0,
            record_bytes: serde_json::to_vec(&record)
                .map_or(0, |b| b.len())
                .max(serde_json::to_vec(&open[0]).map_or(0, |b| b.len())),
            broadcast_bytes: serde_json::to_vec(&work).map_or(0, |b| b.len()),
            absorb_seconds: absorb::<RunResult>(&opts.out, &record, 200)?,
            estimate_seconds: estimate / sample as f64,
            train_seconds: stages.last().map_or(0.0, |s| s.seconds),
            train_total_seconds: stages.iter().map(|s| s.seconds).sum(),
        });
    }
    let Some(l) = nominal.learning.first().cloned() else {
        return Err(EnsembleError::Setup(
            "the scene declares no `experiment`".into(),
        ));
    };
    let episodes = opts.runs.unwrap_or(l.episodes);
    let evaluate = opts.evaluate.unwrap_or(l.evaluate);
    let batch = l.training.batch.min(episodes).max(1);
    let net = &nominal.networks[l.network as usize];
    let mut learner = Learner::new(net, &l.training, seed);
    let initial = learner.policy.dist.clone();
    let policy = learner.trained(net.family(), &nominal.scene.hash);
    let hash = network_hash(&policy);
    let spec = EpisodeSpec {
        src,
        seed: opts.seed,
        seed_used: seed,
        policy: &policy,
        policy_hash: &hash,
        initial: &initial,
    };
    let mut rows: Vec<EpisodeRow> = Vec::new();
    let mut costs = Vec::new();
    for i in 0..sample as u64 {
        let (r, s) = timed(|| episode_at(&spec, &l, episodes.max(sample), evaluate, i));
        rows.push(r?);
        costs.push(s);
    }
    let mut eval_costs = Vec::new();
    for k in 0..sample.min(evaluate.max(1)) as u64 {
        let i = episodes as u64 + k;
        let (r, s) = timed(|| episode_at(&spec, &l, episodes, evaluate.max(1), i));
        r?;
        eval_costs.push(s);
    }
    // One update from a batch of the sampled episodes, cycled; the first
    // update also fits the scales, so the second is timed.
    let agents: Vec<&crate::neural::rl::Episode> = (0..batch)
        .flat_map(|k| rows[k % rows.len()].agents())
        .collect();
    learner.update(&agents);
    let (_, update) = timed(|| learner.update(&agents));
    let work = Work::Episodes {
        provenance,
        seed: opts.seed,
        policy: policy.clone(),
        hash: hash.clone(),
        initial,
        episodes,
        evaluate,
    };
    let (_, estimate) = timed(|| {
        for i in 0..sample as u64 {
            super::declared_steps(
                src,
                opts.seed,
                learning::run_of(episodes, evaluate, i),
                None,
                false,
            );
        }
    });
    let controllers = 1 + l.baselines.len();
    Ok(Scaling {
        experiment: l.name.clone(),
        kind: "reinforcement",
        sampled: sample,
        run_seconds: median(costs),
        closed_loop_seconds: median(eval_costs),
        counts: (episodes, controllers * evaluate),
        batch,
        record_bytes: serde_json::to_vec(&rows[0]).map_or(0, |b| b.len()),
        broadcast_bytes: serde_json::to_vec(&work).map_or(0, |b| b.len()),
        absorb_seconds: absorb::<EpisodeRow>(&opts.out, &rows[0], 50)?,
        estimate_seconds: estimate / sample as f64,
        train_seconds: update,
        train_total_seconds: update * episodes.div_ceil(batch) as f64,
    })
}

impl Scaling {
    /// The wall time the model predicts on `n` ranks of one thread each, s.
    ///
    /// Every phase of `m` tasks of cost c on n ranks takes ⌈m/n⌉·c, unless
    /// rank 0, absorbing a record every `absorb_seconds`, is slower: then
    /// m·absorb. Rank 0 first estimates every run's length (longest
    /// first), m·estimate. Supervised: the training runs, then the trainer's
    /// last stage (or, if longer, all its stages: they run one after the
    /// other), then the validation runs. Reinforcement learning: each
    /// batch, then its update, then the evaluation episodes. Every phase
    /// also sends its context to the n − 1 other ranks (at `bandwidth`
    /// bytes per second).
    pub fn seconds(&self, n: usize, bandwidth: f64) -> f64 {
        let n = n.max(1);
        let phase = |m: usize, c: f64| {
            let sim = m.div_ceil(n) as f64 * c;
            let root = if n > 1 {
                m as f64 * self.absorb_seconds
            } else {
                0.0
            };
            sim.max(root)
                + m as f64 * self.estimate_seconds
                + (n - 1) as f64 * self.broadcast_bytes as f64 / bandwidth
        };
        let (train, validate) = self.counts;
        if self.batch == 0 {
            // The stages run one after the other as their runs come in: the
            // trainer ends its last stage after the last run, and no sooner
            // than all its stages take.
            let runs = phase(train, self.run_seconds);
            (runs + self.train_seconds).max(self.train_total_seconds)
                + phase(validate, self.closed_loop_seconds)
        } else {
            let mut t = 0.0;
            let mut start = 0;
            while start < train {
                let end = (start + self.batch).min(train);
                t += phase(end - start, self.run_seconds) + self.train_seconds;
                start = end;
            }
            t + phase(validate, self.closed_loop_seconds)
        }
    }

    /// Parallel efficiency on `n` ranks: T(1) / (n·T(n)).
    pub fn efficiency(&self, n: usize, bandwidth: f64) -> f64 {
        self.seconds(1, bandwidth) / (n as f64 * self.seconds(n, bandwidth))
    }

    /// The ranks beyond which rank 0 cannot absorb the records as fast as
    /// they come: a run's cost over rank 0's time per record.
    pub fn root_bound(&self) -> f64 {
        self.run_seconds.min(self.closed_loop_seconds) / self.absorb_seconds.max(1e-12)
    }
}

/// The report of [`measure`], as Markdown.
pub fn markdown(s: &Scaling, ranks: &[usize], bandwidth: f64) -> String {
    let mut out = format!(
        "scale model of `{}` ({}), measured on one thread, {} sampled:\n\n",
        s.experiment, s.kind, s.sampled
    );
    let (a, b) = if s.batch == 0 {
        ("training run", "validation run")
    } else {
        ("training episode", "evaluation episode")
    };
    out += &format!(
        "| quantity | value |\n|---|---|\n| {a}s, {b}s | {}, {} |\n| {a} | {:.3} s |\n| {b} | {:.3} s |\n",
        s.counts.0, s.counts.1, s.run_seconds, s.closed_loop_seconds
    );
    if s.batch > 0 {
        out += &format!(
            "| episodes per batch (an update between batches) | {} |\n",
            s.batch
        );
    }
    out += &format!(
        "| record (to rank 0) | {} bytes |\n| broadcast (to every rank, per phase) | {} bytes |\n| rank 0 per record: decode, log, sync | {:.3} ms ({:.0} records/s) |\n| rank 0 per run: its length estimate | {:.3} ms |\n| rank 0 training: {} | {:.3} s |\n| rank 0 records/s needed at 1,000 ranks | {:.0} |\n\n",
        s.record_bytes,
        s.broadcast_bytes,
        s.absorb_seconds * 1e3,
        1.0 / s.absorb_seconds.max(1e-12),
        s.estimate_seconds * 1e3,
        if s.batch == 0 { "the last stage, after the last training run" } else { "one update" },
        s.train_seconds,
        1000.0 / s.run_seconds.min(s.closed_loop_seconds).max(1e-12),
    );
    out += "| ranks | predicted wall time | efficiency |\n|---|---|---|\n";
    for &n in ranks {
        out += &format!(
            "| {n} | {:.1} s | {:.0} % |\n",
            s.seconds(n, bandwidth),
            100.0 * s.efficiency(n, bandwidth)
        );
    }
    out += &format!(
        "\nrank 0 keeps up with about {:.0} ranks of one thread (a run's cost over its time per record)\n",
        s.root_bound()
    );
    out
}
