//! The ranks of a job other than rank 0: what a phase's tasks are made
//! from ([`Work`], sent to them once a phase), how they make them (the
//! same functions as rank 0's own threads), and their errors on the way
//! back.
//!
//! A task is a pure function of the scene, the seed, its index and the
//! phase's network or policy, so a record made on another rank is the one
//! rank 0 would have made; it travels as the JSON of its log row (numbers
//! that read back exactly), and the network as its JSON, whose hash each
//! rank checks.

use serde::{Deserialize, Serialize};

use super::learning::{episode_at, EpisodeSpec};
use super::{network_hash, simulate, EnsembleError, RunResult};
use crate::cluster::{self, Link, Task};
use crate::model::SceneSource;
use crate::neural::policy::ActionDistribution;
use crate::neural::Trained;
use crate::provenance::Provenance;

/// What the tasks of a phase are made from.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(super) enum Work {
    /// Runs of a supervised ensemble: open loop (training), or in closed
    /// loop with the trained network and its hash (validation).
    Runs {
        /// Rank 0's, which every rank's scene must give.
        provenance: Provenance,
        /// `--seed`.
        seed: Option<u64>,
        /// The trained network, for closed loop.
        network: Option<(Trained, String)>,
    },
    /// Episodes of a reinforcement-learning experiment, acted by the
    /// policy (of hash `hash`) in force for them.
    Episodes {
        /// Rank 0's.
        provenance: Provenance,
        /// `--seed`.
        seed: Option<u64>,
        /// The policy.
        policy: Trained,
        /// Its hash.
        hash: String,
        /// The policy's distribution before any update.
        initial: ActionDistribution,
        /// Training episodes.
        episodes: usize,
        /// Evaluation episodes per controller.
        evaluate: usize,
    },
}

/// An [`EnsembleError`] on its way from a rank to rank 0.
#[derive(Debug, Serialize, Deserialize)]
pub(super) enum Failure {
    Run { run: u64, message: String },
    Interrupted { signal: i32 },
    Other(String),
}

impl Failure {
    fn encode(e: EnsembleError, rank: usize) -> String {
        let f = match e {
            EnsembleError::Run { run, message } => Failure::Run { run, message },
            EnsembleError::Interrupted { signal } => Failure::Interrupted { signal },
            e => Failure::Other(format!("rank {rank}: {e}")),
        };
        serde_json::to_string(&f).unwrap_or_default()
    }

    /// The error rank 0 reports.
    pub(super) fn decode(text: &str) -> EnsembleError {
        match serde_json::from_str(text) {
            Ok(Failure::Run { run, message }) => EnsembleError::Run { run, message },
            Ok(Failure::Interrupted { signal }) => EnsembleError::Interrupted { signal },
            Ok(Failure::Other(m)) => EnsembleError::Setup(m),
            Err(_) => EnsembleError::Setup(text.to_string()),
        }
    }
}

/// Run `i` of a supervised ensemble, of population `i mod P`: the same on
/// every rank.
pub(super) fn run_at(
    src: &SceneSource,
    seed: Option<u64>,
    pops: &[String],
    i: u64,
    network: Option<(&Trained, &str)>,
) -> Result<RunResult, EnsembleError> {
    simulate(
        src,
        seed,
        i,
        &pops[i as usize % pops.len()],
        network,
        |_, _| {},
    )
}

/// Serve rank 0 (on a rank other than 0) until the job ends, with
/// `threads` threads: `src` is this rank's reading of the scene (an error
/// fails every task with it, so rank 0 reports it).
pub fn serve(src: Result<&SceneSource, String>, link: &dyn Link, threads: usize) {
    let rank = link.rank();
    // The engine's own parallel loops (large systems) run in a pool of the
    // rank's `threads`, as rank 0's do in its `--jobs` pool, not in one of
    // every core per thread.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .stack_size(crate::limit::WORKER_STACK)
        .build()
        .ok();
    let pool = pool.as_ref();
    cluster::work(
        link,
        threads,
        crate::limit::WORKER_STACK,
        |ctx| match prepare(src.clone(), ctx, rank) {
            Ok(t) => match pool {
                Some(p) => Box::new(move |i| p.install(|| t(i))),
                None => t,
            },
            Err(why) => {
                let why = Failure::encode(EnsembleError::Setup(why), rank);
                Box::new(move |_| Err(why.clone()))
            }
        },
    )
}

/// The task function of a phase, from its context.
fn prepare<'a>(
    src: Result<&'a SceneSource, String>,
    ctx: &[u8],
    rank: usize,
) -> Result<Task<'a>, String> {
    let src = src?;
    let work: Work = serde_json::from_slice(ctx).map_err(|e| {
        format!("the phase sent by rank 0 cannot be read ({e}): is every rank the same dmp?")
    })?;
    let nominal = src.nominal().map_err(|d| src.sources.render(&d, false))?;
    let same = |p: &Provenance| {
        match Provenance::of(src, p.seed).difference(p) {
        None => Ok(()),
        Some(d) => Err(format!(
            "this rank's scene is not rank 0's: {d}; every rank must read the same files with the same --set"
        )),
    }
    };
    let bytes = |r: Result<Vec<u8>, serde_json::Error>| r.map_err(|e| e.to_string());
    match work {
        Work::Runs {
            provenance,
            seed,
            network,
        } => {
            same(&provenance)?;
            let Some(e) = nominal.experiments.first() else {
                return Err("the scene declares no `experiment`".into());
            };
            let pops: Vec<String> = e.populations.iter().map(|p| p.name.clone()).collect();
            if pops.is_empty() {
                return Err("the experiment has no population".into());
            }
            if let Some((t, hash)) = &network {
                if network_hash(t) != *hash {
                    return Err("the network did not arrive intact (its hash differs)".into());
                }
            }
            Ok(Box::new(move |i| {
                let net = network.as_ref().map(|(t, h)| (t, h.as_str()));
                run_at(src, seed, &pops, i, net)
                    .map_err(|e| Failure::encode(e, rank))
                    .and_then(|r| bytes(serde_json::to_vec(&r)))
            }))
        }
        Work::Episodes {
            provenance,
            seed,
            policy,
            hash,
            initial,
            episodes,
            evaluate,
        } => {
            same(&provenance)?;
            let Some(l) = nominal.learning.first().cloned() else {
                return Err("the scene declares no experiment with a `reward`".into());
            };
            if network_hash(&policy) != hash {
                return Err("the policy did not arrive intact (its hash differs)".into());
            }
            Ok(Box::new(move |i| {
                let spec = EpisodeSpec {
                    src,
                    seed,
                    seed_used: provenance.seed,
                    policy: &policy,
                    policy_hash: &hash,
                    initial: &initial,
                };
                episode_at(&spec, &l, episodes, evaluate, i)
                    .map_err(|e| Failure::encode(e, rank))
                    .and_then(|r| bytes(serde_json::to_vec(&r)))
            }))
        }
    }
}
