//! Ensembles: many runs of one scene with parameters drawn per run, a
//! network trained on the training runs while they are still being
//! simulated, and the validation runs made with the trained network inside
//! their time loop, their physical outcome recorded.
//!
//! Run `i` belongs to population `i mod P` and is built from (seed, i,
//! population), so it is the same whichever thread runs it and whenever.
//! Each finished run is appended to `runs.jsonl` and flushed to disk before
//! the next is recorded, with its provenance (the dmp version, the scene's
//! hash, the seed, the overrides); `--resume` reads that file and redoes
//! nothing, and refuses a log made from anything else. The
//! trainer takes the training runs in run-index order with a schedule fixed
//! by counts ([`crate::neural::schedule`]), so the report depends only on
//! the runs' results, never on `--jobs` or the order runs finish in.

pub mod learning;
mod log;
pub mod ranks;
pub mod report;
pub mod scaling;
mod schedule;
pub mod simulate;
pub mod stream;

use std::path::PathBuf;
use std::sync::mpsc;
use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::interrupt;
use crate::io::lock::{FolderLock, LockError};
use crate::model::SceneSource;
use crate::neural::Trained;
use crate::provenance::Provenance;

pub use log::Resumed;
use log::{read_log, Log};
use ranks::{run_at, Work};
pub use report::{bayes_floor, markdown, BayesRule, Judged, Report, Routing};
use schedule::{longest_first, spread};
pub use simulate::{declared_steps, network_hash, simulate, ClosedLoop};
pub use stream::StageTiming;

/// What one run leaves: its fingerprint for the trainer and, for a
/// validation run in closed loop, what the network did and where the run
/// ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    /// What the run was made from; a row made from anything else is not
    /// resumed (a row without one reads as the default, which matches
    /// nothing).
    #[serde(default)]
    pub provenance: Provenance,
    /// Run index.
    pub run: u64,
    /// Population name.
    pub population: String,
    /// The target parameter's value in SI.
    pub target: f64,
    /// The network's input: the sensor's frames, frame-major.
    pub fingerprint: Vec<f64>,
    /// The closed-loop part of a validation run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub closed_loop: Option<ClosedLoop>,
}

/// Options of an ensemble.
#[derive(Debug, Clone, Default)]
pub struct EnsembleOptions {
    /// Runs in all (the experiment's `runs` by default); train and validate
    /// keep their proportions.
    pub runs: Option<usize>,
    /// Output folder.
    pub out: PathBuf,
    /// Seed (the scene's by default).
    pub seed: Option<u64>,
    /// Reuse the runs already in `out/runs.jsonl`.
    pub resume: bool,
    /// Draw the figures into `out/figures/` (the CLI does, after the run).
    pub figures: bool,
    /// Evaluation episodes per controller of a reinforcement-learning
    /// experiment (the experiment's `evaluate` by default).
    pub evaluate: Option<usize>,
    /// The command that asked for it, as the reports record it (empty from
    /// the library).
    pub command: Vec<String>,
    /// The other ranks of the job, when this is rank 0 of several: they
    /// take runs from the same queue as this process's threads (see
    /// [`ranks`]). The results are the same with any number of ranks.
    pub ranks: Option<std::sync::Arc<dyn crate::cluster::Link>>,
}

/// Wall-clock times of an ensemble, s (written to `timing.json`, apart
/// from the results, which do not depend on them).
#[derive(Debug, Clone, Default, Serialize)]
pub struct Timing {
    /// The whole ensemble.
    pub total: f64,
    /// Simulating the training runs (the trainer works meanwhile).
    pub training_runs: f64,
    /// From the last training run's end to the trained network.
    pub training_tail: f64,
    /// The trainer's busy time, all stages.
    pub training: f64,
    /// The validation runs, in closed loop.
    pub validation_runs: f64,
    /// Drawing the figures (their two extra runs included).
    pub figures: f64,
    /// Runs simulated now (not taken from a resumed log).
    pub simulated: usize,
    /// Worker threads (of this process).
    pub threads: usize,
    /// Processes of the job (1 without MPI).
    pub ranks: usize,
    /// Each training stage.
    pub stages: Vec<StageTiming>,
}

/// What an ensemble gives.
#[derive(Debug, Clone)]
pub struct Ensemble {
    /// The report (also in `results.json` and `results.md`).
    pub report: Report,
    /// The trained network (also in `network.json`).
    pub trained: Trained,
    /// Every run, by index.
    pub runs: Vec<RunResult>,
    /// Wall-clock times.
    pub timing: Timing,
    /// Figures written.
    pub figures: Vec<PathBuf>,
    /// What `--resume` made of the log.
    pub resumed: Option<Resumed>,
}

/// Why an ensemble failed.
#[derive(Debug, thiserror::Error)]
pub enum EnsembleError {
    /// The scene has no experiment or it cannot be run as an ensemble.
    #[error("{0}")]
    Setup(String),
    /// A run failed.
    #[error("run {run}: {message}")]
    Run {
        /// Run index.
        run: u64,
        /// Why.
        message: String,
    },
    /// Reading or writing the results failed.
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// `--resume` onto a log made from something else.
    #[error("cannot resume from {}: {why}", .log.display())]
    Foreign {
        /// The log.
        log: PathBuf,
        /// How many rows, which lines, and the difference.
        why: String,
    },
    /// Another process writes into the output folder, or it cannot be made.
    #[error(transparent)]
    Lock(#[from] LockError),
    /// SIGINT or SIGTERM.
    #[error("interrupted by {}", interrupt::name(*.signal))]
    Interrupted {
        /// The signal.
        signal: i32,
    },
}

impl EnsembleError {
    /// The exit code `dmp ensemble` gives: 1 for a scene or a run that
    /// failed, 2 for a log, folder or file that cannot be used, 128 + the
    /// signal for an interruption.
    pub fn exit_code(&self) -> u8 {
        match self {
            EnsembleError::Setup(_) | EnsembleError::Run { .. } => 1,
            EnsembleError::Io(_) | EnsembleError::Foreign { .. } | EnsembleError::Lock(_) => 2,
            EnsembleError::Interrupted { signal } => (128 + signal).clamp(0, 255) as u8,
        }
    }
}

/// What `summary.json` of an ensemble holds: how it ended, from what.
#[derive(Debug, Clone, Serialize)]
pub struct EnsembleSummary {
    /// `ok`, `failed` or `interrupted`.
    pub status: &'static str,
    /// Why it stopped early.
    pub error: Option<String>,
    /// What it was made from.
    pub provenance: Provenance,
    /// Runs the ensemble needs (training and validation).
    pub runs_needed: usize,
    /// Runs in `runs.jsonl` when it ended.
    pub runs_logged: usize,
    /// What `--resume` made of the log.
    pub resumed: Option<Resumed>,
}

/// What an ensemble knew when it ended, for its summary.
#[derive(Default)]
struct Ending {
    /// The folder's lock, once ours, released after the summary.
    lock: Option<FolderLock>,
    /// Whether the log was taken (a refused `--resume` writes nothing).
    started: bool,
    provenance: Provenance,
    needed: usize,
    logged: usize,
    resumed: Option<Resumed>,
}

/// Run the scene's (first) experiment. `progress(done, total)` is called
/// as runs finish. The output folder is locked meanwhile; however it ends
/// (but on a lock held by another), `summary.json` says how, and from what.
pub fn run(
    src: &SceneSource,
    opts: &EnsembleOptions,
    progress: impl Fn(usize, usize) + Sync,
) -> Result<Ensemble, EnsembleError> {
    let mut ending = Ending::default();
    let result = run_locked(src, opts, progress, &mut ending);
    if ending.lock.is_some() && ending.started {
        write_summary(
            &opts.out,
            &result,
            &ending.provenance,
            ending.needed,
            ending.logged,
            &ending.resumed,
        )?;
    }
    result
}

/// Write `OUT/summary.json`: how an experiment ended (`result`), from what,
/// and its log. The first error is the one to report: a summary that cannot
/// be written is an error only when all else went well.
fn write_summary<T>(
    out: &std::path::Path,
    result: &Result<T, EnsembleError>,
    provenance: &Provenance,
    needed: usize,
    logged: usize,
    resumed: &Option<Resumed>,
) -> Result<(), EnsembleError> {
    let summary = EnsembleSummary {
        status: match result {
            Ok(_) => "ok",
            Err(EnsembleError::Interrupted { .. }) => "interrupted",
            Err(_) => "failed",
        },
        error: result.as_ref().err().map(|e| e.to_string()),
        provenance: provenance.clone(),
        runs_needed: needed,
        runs_logged: logged,
        resumed: resumed.clone(),
    };
    let json = serde_json::to_vec_pretty(&summary).map_err(std::io::Error::other)?;
    let written = crate::io::atomic::write(&out.join("summary.json"), &json);
    if let (Ok(_), Err(e)) = (result, written) {
        return Err(e.into());
    }
    Ok(())
}

fn run_locked(
    src: &SceneSource,
    opts: &EnsembleOptions,
    progress: impl Fn(usize, usize) + Sync,
    ending: &mut Ending,
) -> Result<Ensemble, EnsembleError> {
    let clock = Instant::now();
    let nominal = src
        .nominal()
        .map_err(|d| EnsembleError::Setup(src.sources.render(&d, false)))?;
    let Some(e) = nominal.experiments.first().cloned() else {
        return Err(EnsembleError::Setup(
            "the scene declares no `experiment`".into(),
        ));
    };
    if e.populations.len() != 2 {
        return Err(EnsembleError::Setup(format!(
            "experiment `{}` has {} populations; an ensemble classifies two",
            e.name,
            e.populations.len()
        )));
    }
    let total = opts.runs.unwrap_or(e.runs);
    if !(1..=crate::limit::MAX_RUNS).contains(&total) {
        return Err(EnsembleError::Setup(format!(
            "an ensemble makes 1 to {} runs, not {total}",
            crate::limit::MAX_RUNS
        )));
    }
    let train = (total * e.train).div_ceil(e.runs.max(1)).min(total);
    let validate = (total - train).min((total * e.validate).div_ceil(e.runs.max(1)));
    let needed = train + validate;
    let lock = FolderLock::acquire(&opts.out)?;
    let seed = opts.seed.unwrap_or(nominal.scene.seed);
    let provenance = Provenance::of(src, seed);
    *ending = Ending {
        lock: Some(lock),
        provenance: provenance.clone(),
        needed,
        ..Ending::default()
    };
    let log_path = opts.out.join("runs.jsonl");
    if !opts.resume && log_path.exists() {
        std::fs::remove_file(&log_path).map_err(|e| crate::io::atomic::at(&log_path, e))?;
    }
    let pops: Vec<String> = e.populations.iter().map(|p| p.name.clone()).collect();
    let net = &nominal.networks[e.network as usize];
    let input = net.layers[0].size;
    // A row that does not fit this experiment (another population order, a
    // fingerprint of another size) is redone, not trusted.
    let (mut done, resumed) = read_log(
        &log_path,
        &provenance,
        |r: &RunResult| {
            r.fingerprint.len() == input && r.population == pops[r.run as usize % pops.len()]
        },
        needed,
    )?;
    let reused = resumed.kept;
    ending.started = true;
    ending.logged = reused;
    ending.resumed = opts.resume.then_some(resumed);
    let log = Log::open(&log_path, reused, needed)?;
    let pop_of = |i: u64| pops[i as usize % pops.len()].as_str();
    let mut timing = Timing {
        threads: rayon::current_num_threads(),
        ranks: opts.ranks.as_ref().map_or(1, |l| l.size()),
        ..Timing::default()
    };
    let ranks = opts.ranks.as_deref();

    // Training runs, streamed to the trainer as they finish: the longest
    // first within each stage's share of the runs, so every stage starts
    // as soon as it would in index order.
    let mut todo: Vec<u64> = (0..train as u64)
        .filter(|&i| done[i as usize].is_none())
        .collect();
    let stage_ends: Vec<usize> =
        crate::neural::schedule(train, e.training.batch, e.training.epochs)
            .iter()
            .map(|s| s.samples)
            .collect();
    longest_first(
        &mut todo,
        |i| declared_steps(src, opts.seed, i, Some(pop_of(i)), true),
        |i| stage_ends.partition_point(|&end| end <= i as usize),
    );
    let work = Work::Runs {
        provenance: provenance.clone(),
        seed: opts.seed,
        network: None,
    };
    timing.simulated += todo.len();
    let (tx, rx) = mpsc::channel::<RunResult>();
    let (fresh, trained) = std::thread::scope(|s| {
        let trainer =
            s.spawn(|| stream::train(rx, net, &e, train, seed, &nominal.scene.hash, clock));
        for r in done[..train].iter().flatten() {
            let _ = tx.send(r.clone());
        }
        let fresh = spread(
            ranks,
            &work,
            &todo,
            |i| run_at(src, opts.seed, &pops, i, None),
            |r: &RunResult| {
                log.append(r, &progress)?;
                let _ = tx.send(r.clone());
                Ok(())
            },
        );
        // The trainer sees the end of the runs.
        drop(tx);
        let sims_end = Instant::now();
        let trained = trainer.join().expect("the trainer does not panic");
        (fresh.map(|f| (f, sims_end)), trained)
    });
    ending.logged = log.logged();
    let (fresh, sims_end) = fresh?;
    for r in fresh {
        let k = r.run as usize;
        done[k] = Some(r);
    }
    let Some((mut trained, stages)) = trained else {
        return Err(EnsembleError::Setup(
            "the trainer did not get every training run".into(),
        ));
    };
    trained.provenance = Some(provenance.clone());
    timing.training_runs = sims_end.duration_since(clock).as_secs_f64();
    timing.training_tail = sims_end.elapsed().as_secs_f64();
    timing.training = stages.iter().map(|s| s.seconds).sum();
    crate::io::network::save(&trained, &opts.out.join("network.json"))?;
    crate::io::safetensors::save(&trained, &opts.out.join("network.safetensors"))?;

    // Validation runs: with an outcome, in closed loop with the trained
    // network; rows made with another network are redone.
    let validation_start = Instant::now();
    let hash = network_hash(&trained);
    let closed = e.outcome.is_some();
    let mut todo: Vec<u64> = (train as u64..needed as u64)
        .filter(|&i| match &done[i as usize] {
            None => true,
            Some(r) => match (&r.closed_loop, closed) {
                (Some(c), true) => c.network != hash,
                (None, false) => false,
                _ => true,
            },
        })
        .collect();
    timing.simulated += todo.len();
    // Nothing waits for part of them: the longest first, all in one block.
    longest_first(
        &mut todo,
        |i| declared_steps(src, opts.seed, i, Some(pop_of(i)), !closed),
        |_| 0,
    );
    let network = closed.then_some((&trained, hash.as_str()));
    let work = Work::Runs {
        provenance: provenance.clone(),
        seed: opts.seed,
        network: network.map(|(t, h)| (t.clone(), h.to_string())),
    };
    let fresh = spread(
        ranks,
        &work,
        &todo,
        |i| run_at(src, opts.seed, &pops, i, network),
        |r: &RunResult| Ok(log.append(r, &progress)?),
    );
    ending.logged = log.logged();
    let fresh = fresh?;
    for r in fresh {
        let k = r.run as usize;
        done[k] = Some(r);
    }
    timing.validation_runs = validation_start.elapsed().as_secs_f64();
    let runs: Vec<RunResult> = done
        .into_iter()
        .map(|r| r.expect("every run is done"))
        .collect();
    let (tr, va) = runs.split_at(train);
    let bayes = BayesRule::of(src, opts.seed, &e.target, &pops);
    let mut report = report::judge(
        &e.name,
        &e.target,
        pops,
        &trained,
        stages.iter().map(|s| s.stage).collect(),
        tr,
        va,
        bayes.as_ref(),
    );
    report.made_by = crate::provenance::Invocation::now(src, &opts.command);
    timing.stages = stages;
    let json = serde_json::to_vec_pretty(&report).map_err(std::io::Error::other)?;
    crate::io::atomic::write(&opts.out.join("results.json"), &json)?;
    crate::io::atomic::write(&opts.out.join("results.md"), markdown(&report).as_bytes())?;
    let mut ensemble = Ensemble {
        report,
        trained,
        runs,
        timing,
        figures: vec![],
        resumed: ending.resumed.clone(),
    };
    ensemble.timing.total = clock.elapsed().as_secs_f64();
    write_timing(opts, &ensemble.timing)?;
    Ok(ensemble)
}

/// Write `timing.json` (again, once the figures are drawn: the caller
/// draws them, since figures replay runs through this module).
pub fn write_timing(opts: &EnsembleOptions, timing: &Timing) -> Result<(), EnsembleError> {
    let json = serde_json::to_vec_pretty(timing).map_err(std::io::Error::other)?;
    crate::io::atomic::write(&opts.out.join("timing.json"), &json)?;
    Ok(())
}
