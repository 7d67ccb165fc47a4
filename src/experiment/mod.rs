//! Ensembles: many runs of one scene with parameters drawn per run, a
//! network trained on the training runs while they are still being
//! simulated, and the validation runs made with the trained network inside
//! their time loop, their physical outcome recorded.
//!
//! Run `i` belongs to population `i mod P` and is built from (seed, i,
//! population), so it is the same whichever thread runs it and whenever.
//! Each finished run is appended to `runs.jsonl` and flushed to disk before
//! the next is recorded; `--resume` reads that file and redoes nothing. The
//! trainer takes the training runs in run-index order with a schedule fixed
//! by counts ([`crate::neural::schedule`]), so the report depends only on
//! the runs' results, never on `--jobs` or the order runs finish in.

pub mod report;
pub mod simulate;
pub mod stream;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::{mpsc, Mutex};
use std::time::Instant;

use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::model::SceneSource;
use crate::neural::Trained;

pub use report::{bayes_floor, markdown, BayesRule, Judged, Report, Routing};
pub use simulate::{network_hash, simulate, ClosedLoop};
pub use stream::StageTiming;

/// What one run leaves: its fingerprint for the trainer and, for a
/// validation run in closed loop, what the network did and where the run
/// ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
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
    /// Draw the figures into `out/figures/`.
    pub figures: bool,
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
    /// Worker threads.
    pub threads: usize,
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
}

fn read_done(path: &Path) -> Vec<RunResult> {
    let Ok(text) = std::fs::read_to_string(path) else {
        return vec![];
    };
    // A line cut short by an interruption is simply redone.
    text.lines()
        .filter_map(|l| serde_json::from_str(l).ok())
        .collect()
}

/// The durable log of finished runs, shared by the workers.
struct Log {
    file: Mutex<(std::fs::File, usize)>,
    total: usize,
}

impl Log {
    fn append(
        &self,
        r: &RunResult,
        progress: &(impl Fn(usize, usize) + Sync),
    ) -> std::io::Result<()> {
        let mut line = serde_json::to_string(r).map_err(std::io::Error::other)?;
        line.push('\n');
        let mut guard = self
            .file
            .lock()
            .expect("no thread panics while holding the log");
        guard.0.write_all(line.as_bytes())?;
        guard.0.sync_data()?;
        guard.1 += 1;
        progress(guard.1, self.total);
        Ok(())
    }
}

/// Run `f` on every index of `todo` on the worker threads, handing out the
/// indices in order, so that runs finish roughly in run-index order and the
/// trainer's stages can start while later runs still simulate (rayon's
/// `par_iter` would split the range in halves). The results come back in
/// no particular order; the first error stops the hand-out.
fn in_order(
    todo: &[u64],
    f: impl Fn(u64) -> Result<RunResult, EnsembleError> + Sync,
) -> Result<Vec<RunResult>, EnsembleError> {
    let next = AtomicUsize::new(0);
    let out = Mutex::new(Vec::with_capacity(todo.len()));
    let failed: Mutex<Option<EnsembleError>> = Mutex::new(None);
    rayon::scope(|s| {
        for _ in 0..rayon::current_num_threads().min(todo.len()) {
            s.spawn(|_| loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                if k >= todo.len() {
                    break;
                }
                match f(todo[k]) {
                    Ok(r) => out.lock().expect("no worker panics").push(r),
                    Err(e) => {
                        failed.lock().expect("no worker panics").get_or_insert(e);
                        // No more runs are handed out.
                        next.store(todo.len(), Ordering::Relaxed);
                        break;
                    }
                }
            });
        }
    });
    match failed.into_inner().expect("no worker panics") {
        Some(e) => Err(e),
        None => Ok(out.into_inner().expect("no worker panics")),
    }
}

/// Run the scene's (first) experiment. `progress(done, total)` is called as
/// runs finish.
pub fn run(
    src: &SceneSource,
    opts: &EnsembleOptions,
    progress: impl Fn(usize, usize) + Sync,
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
    std::fs::create_dir_all(&opts.out)?;
    let log_path = opts.out.join("runs.jsonl");
    if !opts.resume && log_path.exists() {
        std::fs::remove_file(&log_path)?;
    }
    let pops: Vec<String> = e.populations.iter().map(|p| p.name.clone()).collect();
    let net = &nominal.networks[e.network as usize];
    let input = net.layers[0].size;
    // A row that does not fit this experiment (another population order, a
    // fingerprint of another size) is redone, not trusted.
    let mut done: Vec<Option<RunResult>> = vec![None; needed];
    for r in read_done(&log_path) {
        let k = r.run as usize;
        if k < needed && r.fingerprint.len() == input && r.population == pops[k % pops.len()] {
            done[k] = Some(r);
        }
    }
    // A row cut by an interruption is dropped from the log too, so that the
    // next row starts on a line of its own instead of running on from it.
    if let Ok(bytes) = std::fs::read(&log_path) {
        if bytes.last().is_some_and(|&b| b != b'\n') {
            let keep = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
            std::fs::OpenOptions::new()
                .write(true)
                .open(&log_path)?
                .set_len(keep as u64)?;
        }
    }
    let file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&log_path)?;
    let reused = done.iter().filter(|d| d.is_some()).count();
    let log = Log {
        file: Mutex::new((file, reused)),
        total: needed,
    };
    let seed = opts.seed.unwrap_or(nominal.scene.seed);
    let pop_of = |i: u64| pops[i as usize % pops.len()].as_str();
    let mut timing = Timing {
        threads: rayon::current_num_threads(),
        ..Timing::default()
    };

    // Training runs, streamed to the trainer as they finish.
    let todo: Vec<u64> = (0..train as u64)
        .filter(|&i| done[i as usize].is_none())
        .collect();
    timing.simulated += todo.len();
    let (tx, rx) = mpsc::channel::<RunResult>();
    let (fresh, trained) = std::thread::scope(|s| {
        let trainer =
            s.spawn(|| stream::train(rx, net, &e, train, seed, &nominal.scene.hash, clock));
        for r in done[..train].iter().flatten() {
            let _ = tx.send(r.clone());
        }
        let fresh = in_order(&todo, |i| {
            let r = simulate(src, opts.seed, i, pop_of(i), None, |_, _| {})?;
            log.append(&r, &progress)?;
            let _ = tx.send(r.clone());
            Ok(r)
        });
        // The trainer sees the end of the runs.
        drop(tx);
        let sims_end = Instant::now();
        let trained = trainer.join().expect("the trainer does not panic");
        (fresh.map(|f| (f, sims_end)), trained)
    });
    let (fresh, sims_end) = fresh?;
    for r in fresh {
        let k = r.run as usize;
        done[k] = Some(r);
    }
    let Some((trained, stages)) = trained else {
        return Err(EnsembleError::Setup(
            "the trainer did not get every training run".into(),
        ));
    };
    timing.training_runs = sims_end.duration_since(clock).as_secs_f64();
    timing.training_tail = sims_end.elapsed().as_secs_f64();
    timing.training = stages.iter().map(|s| s.seconds).sum();
    trained.save(&opts.out.join("network.json"))?;

    // Validation runs: with an outcome, in closed loop with the trained
    // network; rows made with another network are redone.
    let validation_start = Instant::now();
    let hash = network_hash(&trained);
    let closed = e.outcome.is_some();
    let todo: Vec<u64> = (train as u64..needed as u64)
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
    let network = closed.then_some((&trained, hash.as_str()));
    let fresh = in_order(&todo, |i| {
        let r = simulate(src, opts.seed, i, pop_of(i), network, |_, _| {})?;
        log.append(&r, &progress)?;
        Ok(r)
    })?;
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
    let report = report::judge(
        &e.name,
        pops,
        &trained,
        stages.iter().map(|s| s.stage).collect(),
        tr,
        va,
        bayes.as_ref(),
    );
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
    };
    if opts.figures {
        let start = Instant::now();
        ensemble.figures = crate::figures::draw(src, opts, &ensemble)?;
        ensemble.timing.figures = start.elapsed().as_secs_f64();
    }
    ensemble.timing.total = clock.elapsed().as_secs_f64();
    let json = serde_json::to_vec_pretty(&ensemble.timing).map_err(std::io::Error::other)?;
    crate::io::atomic::write(&opts.out.join("timing.json"), &json)?;
    Ok(ensemble)
}
