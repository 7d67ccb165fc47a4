//! One run of a model with its outputs: the trajectory, the recorded signals
//! and `summary.json`, each written atomically. A run that fails or is
//! interrupted (SIGINT, SIGTERM) keeps what it computed: the trajectory and
//! signals up to that step are written and the summary says why it stopped.
//! An output that cannot be written is an error of its own ([`RunError::Output`]),
//! never a run reported as done; the output folder is locked for the run
//! ([`crate::io::lock`]).

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::engine::{Energies, EngineError, Simulation, Stats};
use crate::interrupt;
use crate::io::lock::{FolderLock, LockError};
use crate::io::trajectory::Trajectory;
use crate::io::{atomic, csv, names, npy};
use crate::model::{Model, SignalFormat, TrajectoryFormat};
use crate::provenance::Provenance;

pub mod checkpoint;
mod summary;
pub use checkpoint::{Checkpoint, CheckpointError, CHECKPOINT_FILE};
pub use summary::*;

/// Why a run did not end as planned.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The engine stopped it (a blow-up, a setup the engine refuses).
    #[error(transparent)]
    Engine(#[from] EngineError),
    /// An output could not be written: the path and the OS error.
    #[error("could not write an output: {0}")]
    Output(String),
    /// A checkpoint cannot be restored into this run (`--restart`).
    #[error("{0}")]
    Checkpoint(String),
    /// SIGINT or SIGTERM.
    #[error("interrupted by {} at step {step}", interrupt::name(*.signal))]
    Interrupted {
        /// The signal.
        signal: i32,
        /// The last step done.
        step: u64,
    },
    /// Another process writes into the output folder, or it cannot be made.
    #[error(transparent)]
    Lock(#[from] LockError),
}

impl RunError {
    /// The exit code `dmp` gives: 1 for a run the engine stopped, 2 for an
    /// output or folder that cannot be written, 128 + the signal for an
    /// interruption.
    pub fn exit_code(&self) -> u8 {
        match self {
            RunError::Engine(_) => 1,
            RunError::Output(_) | RunError::Lock(_) | RunError::Checkpoint(_) => 2,
            RunError::Interrupted { signal, .. } => (128 + signal).clamp(0, 255) as u8,
        }
    }

    /// What to try.
    pub fn hint(&self) -> &'static str {
        match self {
            RunError::Engine(e) => e.hint(),
            RunError::Output(_)
            | RunError::Lock(LockError::Folder { .. } | LockError::Io { .. }) => {
                "choose an --out folder that can be written, with room on its disk"
            }
            RunError::Interrupted { .. } => "run it again to compute the rest",
            RunError::Checkpoint(_) => {
                "restart with what the run that wrote the checkpoint had (scene, --set, --seed, --run-index, --population, networks, trajectory formats)"
            }
            RunError::Lock(LockError::Held { .. }) => "one dmp at a time writes into a folder",
        }
    }
}

/// How to run.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Output folder.
    pub out: PathBuf,
    /// Run this many steps instead of the scene's.
    pub steps: Option<u64>,
    /// Write no trajectory even if the scene asks for one.
    pub no_trajectory: bool,
    /// A trajectory frame every this many steps, instead of the scene's
    /// `trajectory` (and also when the scene has none).
    pub trajectory_every: Option<u64>,
    /// Trajectory formats instead of the scene's `trajectory_format` (empty:
    /// the scene's). Named formats write a trajectory even without an
    /// interval: then the first and last frames.
    pub trajectory_formats: Vec<TrajectoryFormat>,
    /// Signal formats instead of the scene's `signal_format` (empty: the
    /// scene's).
    pub signal_formats: Vec<SignalFormat>,
    /// Trained networks to drive the scene's `when` switches.
    pub networks: Vec<crate::neural::Trained>,
    /// What the run is made from (for `summary.json`); without it, the
    /// model's hash and seed, and no overrides.
    pub provenance: Option<Provenance>,
    /// Write `OUT/checkpoint.json` every this many steps (`None`: never).
    pub checkpoint_every: Option<u64>,
    /// Continue from this checkpoint (checked against the run by the
    /// caller, [`Checkpoint::check`]) instead of from step 0.
    pub restart: Option<Box<Checkpoint>>,
}

/// Run a model and write its outputs. `progress(step, total)` is called
/// every few hundred steps.
pub fn run(
    model: &Model,
    opts: &RunOptions,
    mut progress: impl FnMut(u64, u64),
) -> Result<Summary, Box<(Summary, RunError)>> {
    let fail = |summary: Summary, e: RunError| Err(Box::new((summary, e)));
    let base = || base_summary(model, opts);
    // Locked before anything is written, and for as long as anything is.
    let _lock = match FolderLock::acquire(&opts.out) {
        Ok(l) => l,
        Err(e) => return fail(base(), e.into()),
    };
    let mut sim = match Simulation::new(model) {
        Ok(s) => s,
        Err(e) => return stopped_before_start(model, opts, e.into()),
    };
    for t in &opts.networks {
        if let Err(e) = sim.attach(model, t.clone()) {
            return stopped_before_start(model, opts, e.into());
        }
    }
    if let Some(c) = &opts.restart {
        if let Err(e) = sim.restore(c.engine.clone()) {
            return stopped_before_start(model, opts, RunError::Checkpoint(e.to_string()));
        }
    }
    let total = opts.steps.unwrap_or(model.scene.steps);
    if sim.step_index() > total {
        let e = format!(
            "the checkpoint is at step {}, past the {total} steps of this run: give --steps as the run that wrote it did",
            sim.step_index()
        );
        return stopped_before_start(model, opts, RunError::Checkpoint(e));
    }
    let plan = TrajectoryPlan::of(model, opts);
    let mut traj = match &plan {
        Some(p) => {
            let frames = p.every.map_or(2, |e| total / e + 2) as usize;
            match Trajectory::create(model, &sim.state, &opts.out, &p.formats, total, frames) {
                Ok(t) => Some(t),
                Err(e) => {
                    return stopped_before_start(model, opts, RunError::Output(e.to_string()))
                }
            }
        }
        None => None,
    };
    if let (Some(t), Some(c)) = (traj.as_mut(), &opts.restart) {
        let resumed = match &c.trajectory {
            Some(m) => t.resume(m).map_err(|e| e.to_string()),
            None => Err("the checkpoint was written by a run without a trajectory".to_string()),
        };
        if let Err(e) = resumed {
            return stopped_before_start(model, opts, RunError::Checkpoint(e));
        }
    }
    let traj_every = plan.as_ref().map(|p| p.every);
    let mut io_error: Option<String> = None;
    let write_frame =
        |traj: &mut Option<Trajectory>, sim: &Simulation, io_error: &mut Option<String>| {
            if let Some(t) = traj.as_mut() {
                if let Err(e) = t.frame(&sim.state, sim.step_index(), sim.time()) {
                    *io_error = Some(e.to_string());
                }
            }
        };
    let periodic =
        |n: u64| traj_every.is_some_and(|every| every.is_some_and(|e| n.is_multiple_of(e)));
    // A restarted run has its first frames and initial energies already;
    // one restarted at its last step still owes that step's last frame.
    let e0 = match &opts.restart {
        Some(c) => {
            let n = sim.step_index();
            if n == total && traj_every.is_some() && !periodic(n) {
                write_frame(&mut traj, &sim, &mut io_error);
            }
            c.energy_initial
        }
        None => {
            write_frame(&mut traj, &sim, &mut io_error);
            sim.energies()
        }
    };
    let clock = Instant::now();
    let mut failure = None;
    let mut interrupted = None;
    let report_every = (total / 200).max(100);
    while sim.step_index() < total && io_error.is_none() && sim.stopped().is_none() {
        if let Some(sig) = interrupt::requested() {
            interrupted = Some(sig);
            break;
        }
        if let Err(e) = sim.step() {
            failure = Some(e);
            break;
        }
        let n = sim.step_index();
        if let Some(t) = traj.as_mut() {
            t.step(&sim.state);
        }
        // The checkpoint marks the trajectory after the step's regular
        // frame and before the last one of a run that ends here, which a
        // longer run continued from it would not write.
        let periodic = periodic(n);
        if periodic {
            write_frame(&mut traj, &sim, &mut io_error);
        }
        if opts.checkpoint_every.is_some_and(|c| n % c == 0) && io_error.is_none() {
            if let Err(e) = write_checkpoint(model, opts, &sim, e0, traj.as_mut()) {
                io_error = Some(e);
            }
        }
        if traj_every.is_some() && !periodic && n == total {
            write_frame(&mut traj, &sim, &mut io_error);
        }
        if n % report_every == 0 {
            progress(n, total);
        }
    }
    progress(sim.step_index(), total);
    let wall = clock.elapsed().as_secs_f64();
    // Keep what was computed, also when the run failed or was interrupted.
    if let Some(t) = traj {
        // A failed write has already lost frames: the files are not kept.
        if io_error.is_none() {
            if let Err(e) = t.finish() {
                io_error = Some(e.to_string());
            }
        }
    }
    let signal_formats = if !opts.signal_formats.is_empty() {
        opts.signal_formats.clone()
    } else if !model.scene.signal_formats.is_empty() {
        model.scene.signal_formats.clone()
    } else {
        vec![SignalFormat::Csv, SignalFormat::Npy]
    };
    let particle_names = if sim.signals().next().is_some() {
        names::particle_names(model)
    } else {
        Vec::new()
    };
    let mut signals = Vec::new();
    for s in sim.signals() {
        for f in &signal_formats {
            let mut bytes = Vec::new();
            let (written, ext) = match f {
                SignalFormat::Csv => (csv::write_signal(&mut bytes, s, &particle_names), "csv"),
                SignalFormat::Npy => (npy::write_signal(&mut bytes, s), "npy"),
            };
            if written.is_ok() {
                let path = opts.out.join("signals").join(format!("{}.{ext}", s.name));
                if let Err(e) = atomic::write(&path, &bytes) {
                    io_error.get_or_insert(e.to_string());
                }
            }
        }
        signals.push((s.name.clone(), s.frames()));
    }
    let outcome = model
        .experiments
        .first()
        .and_then(|e| e.outcome.as_ref())
        .map(|o| {
            let last = sim
                .signals()
                .nth(o.sensor as usize)
                .map(|s| s.values[s.values.len().saturating_sub(s.channels.len())..].to_vec())
                .unwrap_or_default();
            OutcomeSummary {
                sensor: model.sensors[o.sensor as usize].name.clone(),
                region: if last.is_empty() {
                    None
                } else {
                    o.classify(&last).map(|r| r.name.clone())
                },
                last_frame: last,
            }
        });
    let steps_done = sim.step_index();
    let error: Option<RunError> = match (io_error, failure, interrupted) {
        (Some(io), _, _) => Some(RunError::Output(io)),
        (None, Some(e), _) => Some(RunError::Engine(e)),
        (None, None, Some(signal)) => Some(RunError::Interrupted {
            signal,
            step: steps_done,
        }),
        (None, None, None) => None,
    };
    let mut summary = Summary {
        outcome,
        status: match &error {
            None => "ok",
            Some(RunError::Interrupted { .. }) => "interrupted",
            Some(_) => "failed",
        },
        error: error.as_ref().map(|e| e.to_string()),
        hint: error.as_ref().map(|e| e.hint().to_string()),
        steps_planned: total,
        steps_done,
        stopped_by: sim.stopped().map(|s| s.text.clone()),
        time: sim.time(),
        wall_seconds: wall,
        particle_steps_per_second: if wall > 0.0 {
            (model.particles.len() as f64 * steps_done as f64) / wall
        } else {
            0.0
        },
        energy_initial: e0,
        energy_final: sim.energies(),
        final_state: final_state(&sim),
        stats: sim.stats,
        signals,
        network_outputs: sim
            .networks
            .iter()
            .map(|b| {
                (
                    b.name(model).to_string(),
                    b.fired_at,
                    b.output().map(<[f64]>::to_vec).unwrap_or_default(),
                )
            })
            .collect(),
        switches_fired: switches_fired(model, &sim),
        ..base()
    };
    let error = match write_summary(opts, &summary) {
        Ok(()) => error,
        Err(e) => {
            let e = RunError::Output(e);
            summary.status = "failed";
            summary.error = Some(e.to_string());
            Some(e)
        }
    };
    match error {
        Some(e) => fail(summary, e),
        None => Ok(summary),
    }
}

/// Write `OUT/checkpoint.json` of the run now.
fn write_checkpoint(
    model: &Model,
    opts: &RunOptions,
    sim: &Simulation,
    e0: Energies,
    traj: Option<&mut Trajectory>,
) -> Result<(), String> {
    let trajectory = match traj {
        Some(t) => Some(t.mark().map_err(|e| e.to_string())?),
        None => None,
    };
    let c = Checkpoint {
        format: checkpoint::CHECKPOINT_FORMAT,
        provenance: base_summary(model, opts).provenance,
        run_index: model.realization.run_index,
        population: model.realization.population.clone(),
        energy_initial: e0,
        trajectory,
        engine: sim.snapshot(),
    };
    c.write(&opts.out).map_err(|e| e.to_string())
}

/// The switches the attached networks turned when they fired.
fn switches_fired(model: &Model, sim: &Simulation) -> Vec<SwitchFired> {
    let mut out = Vec::new();
    for w in &sim.networks {
        let Some(step) = w.fired_at else {
            continue;
        };
        for &r in &w.fired_switches {
            let Some(rule) = model.switches.get(r) else {
                continue;
            };
            let crate::model::SwitchTrigger::When {
                network,
                layer,
                neuron,
                compare,
                threshold,
            } = rule.trigger
            else {
                continue;
            };
            let condition = match model.networks.get(network as usize) {
                Some(n) => {
                    let l = n.layers.get(layer as usize);
                    let lname = l.map_or(format!("layer{layer}"), |l| l.name.clone());
                    let index = if l.is_some_and(|l| l.size > 1) {
                        format!("[{neuron}]")
                    } else {
                        String::new()
                    };
                    format!("{}.{lname}{index} {} {threshold}", n.name, compare.symbol())
                }
                None => format!("network {network} {} {threshold}", compare.symbol()),
            };
            out.push(SwitchFired {
                network: w.name(model).to_string(),
                step,
                condition,
                targets: rule
                    .targets
                    .iter()
                    .map(|&t| {
                        model
                            .interactions
                            .get(t as usize)
                            .map_or(format!("#{t}"), |i| i.name.clone())
                    })
                    .collect(),
                on: rule.on,
            });
        }
    }
    out
}

/// Which trajectory a run writes: its formats, and a frame every `every`
/// steps (`None`: only the first and the last).
struct TrajectoryPlan {
    formats: Vec<TrajectoryFormat>,
    every: Option<u64>,
}

impl TrajectoryPlan {
    /// The plan of a run of `model` with `opts`; `None` for no trajectory.
    /// The options' interval and formats replace the scene's; formats named
    /// (by either) write a trajectory even with no interval; with none
    /// named, an interval writes `xyz`.
    fn of(model: &Model, opts: &RunOptions) -> Option<TrajectoryPlan> {
        if opts.no_trajectory {
            return None;
        }
        let every = opts.trajectory_every.or(model.scene.trajectory_every);
        let named = if !opts.trajectory_formats.is_empty() {
            &opts.trajectory_formats
        } else {
            &model.scene.trajectory_formats
        };
        if named.is_empty() && every.is_none() {
            return None;
        }
        let formats = if named.is_empty() {
            vec![TrajectoryFormat::Xyz]
        } else {
            named.clone()
        };
        Some(TrajectoryPlan {
            formats,
            every: every.map(|e| e.max(1)),
        })
    }
}

fn write_summary(opts: &RunOptions, summary: &Summary) -> Result<(), String> {
    let json = serde_json::to_vec_pretty(summary).map_err(|e| e.to_string())?;
    atomic::write(&opts.out.join("summary.json"), &json).map_err(|e| e.to_string())
}

/// A run that stopped before its first step: its summary is written (an
/// output error replacing the first error if it cannot be).
fn stopped_before_start(
    model: &Model,
    opts: &RunOptions,
    e: RunError,
) -> Result<Summary, Box<(Summary, RunError)>> {
    let mut summary = Summary {
        status: "failed",
        error: Some(e.to_string()),
        hint: Some(e.hint().to_string()),
        ..base_summary(model, opts)
    };
    let e = match write_summary(opts, &summary) {
        Ok(()) => e,
        Err(io) => {
            let io = RunError::Output(io);
            summary.error = Some(format!("{e}; and {io}"));
            io
        }
    };
    Err(Box::new((summary, e)))
}

fn final_state(sim: &Simulation) -> FinalState {
    let s = &sim.state;
    let mut n = 0usize;
    let mut c = [0.0; 3];
    let mut v2 = 0.0;
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for i in 0..s.len() {
        if s.frozen[i] {
            continue;
        }
        n += 1;
        for k in 0..3 {
            c[k] += s.pos[i][k];
            lo[k] = lo[k].min(s.pos[i][k]);
            hi[k] = hi[k].max(s.pos[i][k]);
            v2 += s.vel[i][k] * s.vel[i][k];
        }
    }
    let d = n.max(1) as f64;
    if n == 0 {
        lo = [0.0; 3];
        hi = [0.0; 3];
    }
    FinalState {
        mobile: n,
        centroid: [c[0] / d, c[1] / d, c[2] / d],
        rms_speed: (v2 / d).sqrt(),
        min: lo,
        max: hi,
    }
}

/// The summary of a run that has not started: what the model says.
fn base_summary(model: &Model, opts: &RunOptions) -> Summary {
    let seed = model.realization.seed.unwrap_or(model.scene.seed);
    Summary {
        provenance: opts.provenance.clone().unwrap_or_else(|| Provenance {
            dmp_version: env!("CARGO_PKG_VERSION").to_string(),
            scene_hash: model.scene.hash.clone(),
            seed,
            overrides: vec![],
        }),
        outcome: None,
        status: "ok",
        error: None,
        hint: None,
        scene: model.scene.name.clone(),
        hash: model.scene.hash.clone(),
        seed,
        run_index: model.realization.run_index,
        population: model.realization.population.clone(),
        particles: model.particles.len(),
        steps_planned: model.scene.steps,
        steps_done: 0,
        stopped_by: None,
        timestep: model.scene.timestep,
        time: 0.0,
        wall_seconds: 0.0,
        particle_steps_per_second: 0.0,
        threads: rayon::current_num_threads(),
        energy_initial: Energies::default(),
        energy_final: Energies::default(),
        final_state: FinalState {
            mobile: 0,
            centroid: [0.0; 3],
            rms_speed: 0.0,
            min: [0.0; 3],
            max: [0.0; 3],
        },
        stats: Stats::default(),
        signals: vec![],
        network_switches: crate::engine::network_switches(model),
        network_outputs: vec![],
        switches_fired: vec![],
    }
}

/// The default output folder of a scene: the scene's `output`, relative to
/// the working directory.
pub fn default_out(model: &Model) -> PathBuf {
    Path::new(&model.scene.output).to_path_buf()
}
