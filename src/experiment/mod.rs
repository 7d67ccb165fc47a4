//! Ensembles: many runs of one scene with parameters drawn per run, their
//! fingerprints collected, a network trained on the training runs and
//! judged on the validation runs.
//!
//! Run `i` belongs to population `i mod P` and is built from (seed, i,
//! population), so it is the same whichever thread runs it and whenever.
//! Each finished run is appended to `runs.jsonl` and flushed to disk before
//! the next is recorded; `--resume` reads that file and redoes nothing. The
//! report depends only on the runs' results, never on `--jobs`.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::engine::Simulation;
use crate::model::{Model, Realization, SceneSource};
use crate::neural::{self, Trained};

/// What one run leaves for the trainer.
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
}

/// Options of an ensemble.
#[derive(Debug, Clone)]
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
}

/// Validation outcome of one run.
#[derive(Debug, Clone, Serialize)]
pub struct Judged {
    /// Run index.
    pub run: u64,
    /// Population.
    pub population: String,
    /// True normalised target k*.
    pub truth: f64,
    /// Network output.
    pub predicted: f64,
}

/// The report of an ensemble.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// Experiment name.
    pub experiment: String,
    /// Runs used for training and validation.
    pub train: usize,
    /// Validation runs.
    pub validate: usize,
    /// Population names, in order: the first is the "low" class (k* < 0.5).
    pub populations: Vec<String>,
    /// Training loss (the experiment's loss function) after the last epoch.
    pub train_loss: f64,
    /// Mean squared error of the trained network on the normalised
    /// validation targets.
    pub validation_loss: f64,
    /// Share of validation runs whose prediction falls on the wrong side of
    /// 0.5 for their population label.
    pub error_by_population: f64,
    /// Share of validation runs whose prediction falls on the other side of
    /// 0.5 from their true k*.
    pub error_by_true_target: f64,
    /// Confusion matrix by population: rows true, columns predicted.
    pub confusion: [[usize; 2]; 2],
    /// The least error by population label that any classifier reading only
    /// the target could reach, when both populations draw it uniformly
    /// (equal priors): half the overlap integral of min(p_soft, p_rigid).
    pub bayes_floor: Option<f64>,
    /// Every validation run.
    pub validation: Vec<Judged>,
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

fn build(src: &SceneSource, r: &Realization, run: u64) -> Result<Model, EnsembleError> {
    src.build(r).map_err(|d| EnsembleError::Run {
        run,
        message: src.sources.render(&d, false),
    })
}

/// Run one simulation until the network's sensor is complete and return its
/// fingerprint.
fn simulate(
    src: &SceneSource,
    seed: Option<u64>,
    run: u64,
    population: &str,
) -> Result<RunResult, EnsembleError> {
    let r = Realization {
        seed,
        run_index: Some(run),
        population: Some(population.to_string()),
    };
    let m = build(src, &r, run)?;
    let e = &m.experiments[0];
    let net = &m.networks[e.network as usize];
    let sensor = net.layers[0]
        .from
        .expect("the model checks that the input layer reads a sensor") as usize;
    let target = m
        .parameters
        .iter()
        .find(|p| p.name == e.target)
        .map_or(f64::NAN, |p| p.value[0]);
    let mut sim = Simulation::new(&m).map_err(|e| EnsembleError::Run {
        run,
        message: e.to_string(),
    })?;
    // Stop as soon as the fingerprint is complete: the rest of the run
    // cannot change it.
    let frames = m.sensors[sensor].frames.unwrap_or(0) as usize;
    while sim.step_index() < m.scene.steps {
        sim.step().map_err(|e| EnsembleError::Run {
            run,
            message: format!("{e} ({})", e.hint()),
        })?;
        if sim
            .signals()
            .nth(sensor)
            .is_some_and(|s| s.frames() >= frames)
        {
            break;
        }
    }
    let signal = sim.signals().nth(sensor).expect("the sensor exists");
    if signal.frames() < frames {
        return Err(EnsembleError::Run {
            run,
            message: format!(
                "the run ended before sensor `{}` recorded its {frames} frames",
                signal.name
            ),
        });
    }
    Ok(RunResult {
        run,
        population: population.to_string(),
        target,
        fingerprint: signal.values.clone(),
    })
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

/// Run the scene's (first) experiment. `progress(done, total)` is called as
/// runs finish.
pub fn run(
    src: &SceneSource,
    opts: &EnsembleOptions,
    progress: impl Fn(usize, usize) + Sync,
) -> Result<(Report, Trained), EnsembleError> {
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
    let train = (total * e.train).div_ceil(e.runs.max(1)).min(total);
    let validate = (total - train).min((total * e.validate).div_ceil(e.runs.max(1)));
    let needed = train + validate;
    std::fs::create_dir_all(&opts.out)?;
    let log = opts.out.join("runs.jsonl");
    if !opts.resume && log.exists() {
        std::fs::remove_file(&log)?;
    }
    let mut done: Vec<Option<RunResult>> = vec![None; needed];
    let pops: Vec<String> = e.populations.iter().map(|p| p.name.clone()).collect();
    let net = &nominal.networks[e.network as usize];
    let input = net.layers[0].size;
    // A row that does not fit this experiment (another population order, a
    // fingerprint of another size) is redone, not trusted.
    for r in read_done(&log) {
        let k = r.run as usize;
        if k < needed && r.fingerprint.len() == input && r.population == pops[k % pops.len()] {
            done[k] = Some(r);
        }
    }
    let todo: Vec<u64> = (0..needed as u64)
        .filter(|&i| done[i as usize].is_none())
        .collect();
    let file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&log)?;
    let sink = Mutex::new((file, needed - todo.len()));
    let fresh: Vec<Result<RunResult, EnsembleError>> = todo
        .par_iter()
        .map(|&i| {
            let r = simulate(src, opts.seed, i, &pops[i as usize % pops.len()])?;
            let mut line = serde_json::to_string(&r).map_err(std::io::Error::other)?;
            line.push('\n');
            let mut guard = sink.lock().expect("no thread panics while holding the log");
            guard.0.write_all(line.as_bytes())?;
            guard.0.sync_data()?;
            guard.1 += 1;
            progress(guard.1, needed);
            Ok(r)
        })
        .collect();
    for r in fresh {
        let r = r?;
        let k = r.run as usize;
        done[k] = Some(r);
    }
    let results: Vec<RunResult> = done
        .into_iter()
        .map(|r| r.expect("every run is done"))
        .collect();

    // Train on the first `train` runs, judge the rest.
    let (tr, va) = results.split_at(train);
    let xs: Vec<Vec<f64>> = tr.iter().map(|r| r.fingerprint.clone()).collect();
    let ts: Vec<Vec<f64>> = tr.iter().map(|r| vec![r.target]).collect();
    let seed = opts.seed.unwrap_or(nominal.scene.seed);
    let trained = neural::train(
        net,
        &e.training,
        e.target_normalize,
        &xs,
        &ts,
        seed,
        &nominal.scene.hash,
    );
    trained.save(&opts.out.join("network.json"))?;
    let loss = |rs: &[RunResult]| {
        let x: Vec<Vec<f64>> = rs
            .iter()
            .map(|r| trained.inputs.apply(&r.fingerprint))
            .collect();
        let t: Vec<Vec<f64>> = rs
            .iter()
            .map(|r| trained.targets.apply(&[r.target]))
            .collect();
        let xr: Vec<&[f64]> = x.iter().map(|v| v.as_slice()).collect();
        let tr: Vec<&[f64]> = t.iter().map(|v| v.as_slice()).collect();
        trained.mlp.loss(&xr, &tr, neural::LossKind::Mse)
    };
    let mut confusion = [[0usize; 2]; 2];
    let mut wrong_pop = 0;
    let mut wrong_true = 0;
    let validation: Vec<Judged> = va
        .iter()
        .map(|r| {
            let predicted = trained.predict(&r.fingerprint)[0];
            let truth = trained.targets.apply(&[r.target])[0];
            let label = pops.iter().position(|p| *p == r.population).unwrap_or(0);
            let class = usize::from(predicted >= 0.5);
            confusion[label][class] += 1;
            wrong_pop += usize::from(class != label);
            wrong_true += usize::from((predicted >= 0.5) != (truth >= 0.5));
            Judged {
                run: r.run,
                population: r.population.clone(),
                truth,
                predicted,
            }
        })
        .collect();
    let n = validation.len().max(1) as f64;
    let bayes_floor = bayes_floor(src, opts.seed, &e.target, &pops);
    let report = Report {
        experiment: e.name.clone(),
        train,
        validate: validation.len(),
        populations: pops,
        train_loss: trained.loss_history.last().copied().unwrap_or(f64::NAN),
        validation_loss: loss(va),
        error_by_population: wrong_pop as f64 / n,
        error_by_true_target: wrong_true as f64 / n,
        confusion,
        bayes_floor,
        validation,
    };
    let json = serde_json::to_vec_pretty(&report).map_err(std::io::Error::other)?;
    crate::io::atomic::write(&opts.out.join("results.json"), &json)?;
    crate::io::atomic::write(&opts.out.join("results.md"), markdown(&report).as_bytes())?;
    Ok((report, trained))
}

/// The Bayes floor of two populations whose target is uniform on an
/// interval each: with equal priors, the best rule errs on half the overlap
/// of the two densities, ½ ∫ min(p₁, p₂) dk.
pub fn bayes_floor(
    src: &SceneSource,
    seed: Option<u64>,
    target: &str,
    pops: &[String],
) -> Option<f64> {
    let mut ranges = Vec::new();
    for p in pops {
        let r = Realization {
            seed,
            run_index: None,
            population: Some(p.clone()),
        };
        let m = src.build(&r).ok()?;
        match m
            .parameters
            .iter()
            .find(|q| q.name == target)?
            .distribution?
        {
            crate::model::Distribution::Uniform { lo, hi } if hi > lo => ranges.push((lo, hi)),
            _ => return None,
        }
    }
    let [(a0, a1), (b0, b1)] = ranges[..] else {
        return None;
    };
    let overlap = (a1.min(b1) - a0.max(b0)).max(0.0);
    let density = (1.0 / (a1 - a0)).min(1.0 / (b1 - b0));
    Some(0.5 * overlap * density)
}

/// The report as a Markdown table.
pub fn markdown(r: &Report) -> String {
    format!(
        "# {}\n\n| | |\n|---|---|\n| training runs | {} |\n| validation runs | {} |\n| final training loss (the experiment's loss) | {:.4e} |\n| validation MSE on the normalised target | {:.4e} |\n| validation error by population | {:.1} % |\n| validation error against the true k* < 0.5 side | {:.1} % |\n| Bayes floor by population label | {} |\n\nConfusion (rows: true population, columns: predicted):\n\n| | {} | {} |\n|---|---|---|\n| {} | {} | {} |\n| {} | {} | {} |\n",
        r.experiment,
        r.train,
        r.validate,
        r.train_loss,
        r.validation_loss,
        100.0 * r.error_by_population,
        100.0 * r.error_by_true_target,
        r.bayes_floor.map_or("—".to_string(), |b| format!("{:.1} %", 100.0 * b)),
        r.populations[0],
        r.populations[1],
        r.populations[0],
        r.confusion[0][0],
        r.confusion[0][1],
        r.populations[1],
        r.confusion[1][0],
        r.confusion[1][1],
    )
}
