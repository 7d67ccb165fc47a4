//! Reinforcement learning: an experiment whose network is a policy that
//! acts on the physics every control step, trained from its episodes while
//! they run, then evaluated against the baselines the scene declares.
//!
//! The schedule depends only on counts. Training episodes 0 … E − 1 come in
//! batches of `batch`; every episode of batch b acts with the policy of
//! update b, so the batch's episodes simulate in parallel (on the worker
//! threads, or on any worker that can build the scene: an episode is a pure
//! function of its indices and the policy's weights), and update b + 1 is
//! made from batch b in episode-index order. The training log, the policy
//! and the report are therefore the same whatever `--jobs` is.
//!
//! Every finished episode is appended to `episodes.jsonl` and flushed
//! before the next is recorded. `--resume` keeps each logged episode whose
//! provenance is the current one and that was made by the policy now in
//! force at its batch (replaying the updates from the logged episodes
//! recomputes those policies exactly), so it redoes nothing that was
//! finished, and an interrupted experiment ends as an uninterrupted one.

pub mod episode;
pub mod report;

use std::time::Instant;

use super::log::{read_log, Log};
use super::ranks::Work;
use super::schedule::{longest_first, spread};
use super::{EnsembleError, EnsembleOptions, Resumed};
use crate::io::lock::FolderLock;
use crate::model::SceneSource;
use crate::neural::learner::{Learner, UpdateStats};
use crate::provenance::Provenance;

pub use episode::{Controller, EpisodeRow, EpisodeSpec};
pub use report::{Evaluated, LearningReport};

/// What a reinforcement-learning experiment gives.
#[derive(Debug, Clone)]
pub struct Learned {
    /// The report (also in `results.json` and `results.md`).
    pub report: LearningReport,
    /// The learnt policy (also in `policy.json`).
    pub policy: crate::neural::Trained,
    /// Every episode, by row.
    pub rows: Vec<EpisodeRow>,
    /// Episodes simulated now (not taken from a resumed log).
    pub simulated: usize,
    /// Wall-clock seconds, in all.
    pub seconds: f64,
    /// Of which training (the training episodes and the updates).
    pub training_seconds: f64,
    /// Worker threads.
    pub threads: usize,
    /// What `--resume` made of the log.
    pub resumed: Option<Resumed>,
    /// Figures written (the CLI draws them, after the run).
    pub figures: Vec<std::path::PathBuf>,
}

/// Run the scene's reinforcement-learning experiment. `progress(done,
/// total)` is called as episodes finish. The output folder is locked
/// meanwhile.
pub fn run(
    src: &SceneSource,
    opts: &EnsembleOptions,
    progress: impl Fn(usize, usize) + Sync,
) -> Result<Learned, EnsembleError> {
    let mut ending = Ending::default();
    let result = run_locked(src, opts, progress, &mut ending);
    // However it ends (but on a lock held by another), `summary.json` says
    // how, and from what, as an ensemble's does.
    if ending.lock.is_some() {
        super::write_summary(
            &opts.out,
            &result,
            &ending.provenance,
            ending.needed,
            ending.logged(),
            &ending.resumed,
        )?;
    }
    result
}

/// What an experiment knew when it ended, for its summary.
#[derive(Default)]
struct Ending {
    lock: Option<FolderLock>,
    provenance: Provenance,
    needed: usize,
    log: Option<std::sync::Arc<Log>>,
    resumed: Option<Resumed>,
}

impl Ending {
    fn logged(&self) -> usize {
        self.log.as_ref().map_or(0, |l| l.logged())
    }
}

fn run_locked(
    src: &SceneSource,
    opts: &EnsembleOptions,
    progress: impl Fn(usize, usize) + Sync,
    ending: &mut Ending,
) -> Result<Learned, EnsembleError> {
    let clock = Instant::now();
    let nominal = src
        .nominal()
        .map_err(|d| EnsembleError::Setup(src.sources.render(&d, false)))?;
    let Some(l) = nominal.learning.first().cloned() else {
        return Err(EnsembleError::Setup(
            "the scene declares no experiment with a `reward`".into(),
        ));
    };
    let episodes = opts.runs.unwrap_or(l.episodes);
    let batch = l.training.batch.min(episodes).max(1);
    let evaluate = opts.evaluate.unwrap_or(l.evaluate);
    let controllers = 1 + l.baselines.len();
    let needed = episodes + controllers * evaluate;
    if needed > crate::limit::MAX_RUNS {
        return Err(EnsembleError::Setup(format!(
            "the experiment makes {needed} episodes; at most {} are allowed",
            crate::limit::MAX_RUNS
        )));
    }
    let lock = FolderLock::acquire(&opts.out)?;
    let seed = opts.seed.unwrap_or(nominal.scene.seed);
    let provenance = Provenance::of(src, seed);
    *ending = Ending {
        lock: Some(lock),
        provenance: provenance.clone(),
        needed,
        ..Ending::default()
    };
    let log_path = opts.out.join("episodes.jsonl");
    if !opts.resume && log_path.exists() {
        std::fs::remove_file(&log_path).map_err(|e| crate::io::atomic::at(&log_path, e))?;
    }
    let net = &nominal.networks[l.network as usize];
    let inputs = net.layers[0].size;
    let outputs = net.layers.last().map_or(0, |x| x.size);
    let (mut done, resumed) = read_log::<EpisodeRow>(
        &log_path,
        &provenance,
        |r| {
            r.episode.obs_size == inputs
                && r.episode.action_size == outputs
                && r.controller == controller_at(&l, episodes, evaluate, r.index).name()
        },
        needed,
    )?;
    let log = std::sync::Arc::new(Log::open(&log_path, resumed.kept, needed)?);
    ending.log = Some(log.clone());
    ending.resumed = opts.resume.then(|| resumed.clone());
    let mut learner = Learner::new(net, &l.training, seed);
    let initial = learner.policy.dist.clone();
    let hash_of = |learner: &Learner| {
        let t = learner.trained(net.family(), &nominal.scene.hash);
        let h = super::network_hash(&t);
        (t, h)
    };
    let mut simulated = 0;
    let mut curve: Vec<UpdateStats> = Vec::new();
    let ranks = opts.ranks.as_deref();
    // What the other ranks need for the episodes acted by `policy`.
    let work = |policy: &crate::neural::Trained, hash: &str| Work::Episodes {
        provenance: provenance.clone(),
        seed: opts.seed,
        policy: policy.clone(),
        hash: hash.to_string(),
        initial: initial.clone(),
        episodes,
        evaluate,
    };
    // An episode's declared length: its run's steps (a `stop when` may end
    // it sooner).
    let length = &|i: u64| {
        let run = run_of(episodes, evaluate, i);
        super::declared_steps(src, opts.seed, run, None, false)
    };

    // Training: batch b acts with the policy of update b.
    let mut start = 0;
    while start < episodes {
        let end = (start + batch).min(episodes);
        let (policy, hash) = hash_of(&learner);
        let spec = EpisodeSpec {
            src,
            seed: opts.seed,
            seed_used: seed,
            policy: &policy,
            policy_hash: &hash,
            initial: &initial,
        };
        let mut todo: Vec<u64> = (start as u64..end as u64)
            .filter(|&i| done[i as usize].as_ref().is_none_or(|r| r.policy != hash))
            .collect();
        simulated += todo.len();
        // The update waits for the whole batch: the longest first.
        longest_first(&mut todo, length, |_| 0);
        let fresh = spread(
            ranks,
            &work(&policy, &hash),
            &todo,
            |i| episode_at(&spec, &l, episodes, evaluate, i),
            |r: &EpisodeRow| Ok(log.append(r, &progress)?),
        )?;
        for r in fresh {
            let k = r.index as usize;
            done[k] = Some(r);
        }
        // Every agent's episode: the agents share the policy.
        let rows: Vec<&crate::neural::rl::Episode> = done[start..end]
            .iter()
            .flat_map(|r| {
                r.as_ref()
                    .expect("every episode of the batch is done")
                    .agents()
            })
            .collect();
        curve.push(learner.update(&rows));
        start = end;
    }

    let training_seconds = clock.elapsed().as_secs_f64();

    // Evaluation: the policy's mode and each baseline on the same new runs.
    let (policy, hash) = hash_of(&learner);
    let spec = EpisodeSpec {
        src,
        seed: opts.seed,
        seed_used: seed,
        policy: &policy,
        policy_hash: &hash,
        initial: &initial,
    };
    let mut todo: Vec<u64> = (episodes as u64..needed as u64)
        .filter(|&i| match &done[i as usize] {
            None => true,
            Some(r) => r.controller == "policy" && r.policy != hash,
        })
        .collect();
    simulated += todo.len();
    longest_first(&mut todo, length, |_| 0);
    let fresh = spread(
        ranks,
        &work(&policy, &hash),
        &todo,
        |i| episode_at(&spec, &l, episodes, evaluate, i),
        |r: &EpisodeRow| Ok(log.append(r, &progress)?),
    )?;
    for r in fresh {
        let k = r.index as usize;
        done[k] = Some(r);
    }
    let rows: Vec<EpisodeRow> = done
        .into_iter()
        .map(|r| r.expect("every episode is done"))
        .collect();
    let mut report = report::judge(
        &l,
        provenance.clone(),
        &hash,
        learner.reward_scale,
        curve,
        &rows,
        episodes,
        evaluate,
    );
    report.made_by = crate::provenance::Invocation::now(src, &opts.command);
    let mut trained = policy;
    trained.provenance = Some(provenance);
    crate::io::network::save(&trained, &opts.out.join("policy.json"))?;
    crate::io::safetensors::save(&trained, &opts.out.join("policy.safetensors"))?;
    report::write(&report, &rows[..episodes], &opts.out)?;
    Ok(Learned {
        report,
        policy: trained,
        rows,
        simulated,
        seconds: clock.elapsed().as_secs_f64(),
        training_seconds,
        threads: rayon::current_num_threads(),
        resumed: opts.resume.then_some(resumed),
        figures: vec![],
    })
}

/// The run index row `index` is built from: its own for a training
/// episode; the evaluation rows of every controller share the runs
/// `episodes … episodes + evaluate − 1`.
pub fn run_of(episodes: usize, evaluate: usize, index: u64) -> u64 {
    let e = episodes as u64;
    if index < e {
        index
    } else {
        e + (index - e) % evaluate.max(1) as u64
    }
}

/// Row `index` of the experiment `l` (of `episodes` training episodes and
/// `evaluate` evaluation episodes per controller): the same on every rank.
pub fn episode_at(
    spec: &EpisodeSpec,
    l: &crate::model::Learning,
    episodes: usize,
    evaluate: usize,
    index: u64,
) -> Result<EpisodeRow, EnsembleError> {
    let who = controller_at(l, episodes, evaluate, index);
    episode::simulate(spec, index, run_of(episodes, evaluate, index), who)
}

/// Who acts in row `index`: the policy exploring (training), then, for
/// `evaluate` rows each, the policy's mode and each baseline in turn.
pub fn controller_at(
    l: &crate::model::Learning,
    episodes: usize,
    evaluate: usize,
    index: u64,
) -> Controller<'_> {
    let i = index as usize;
    if i < episodes {
        return Controller::Explore;
    }
    match (i - episodes) / evaluate.max(1) {
        0 => Controller::Greedy,
        j => Controller::Baseline(j - 1, &l.baselines[j - 1].name),
    }
}
