//! One run of an ensemble: open loop until the fingerprint is complete (a
//! training run), or to the end with the trained network in the time loop
//! (a validation run), reading the experiment's outcome when it ends.

use serde::{Deserialize, Serialize};

use super::{EnsembleError, RunResult};
use crate::engine::Simulation;
use crate::model::{Model, Realization, SceneSource};
use crate::neural::Trained;
use crate::provenance::Provenance;

/// What a validation run did with the network in its time loop.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClosedLoop {
    /// Hash of the network that drove the run ([`network_hash`]); a row
    /// made with another network is redone on resume.
    pub network: String,
    /// The network's output neurons when it fired.
    pub output: Vec<f64>,
    /// The step it fired at.
    pub fired_at: u64,
    /// The last frame of the outcome's sensor, SI.
    pub last_frame: Vec<f64>,
    /// The outcome region that frame lies in, if any.
    pub region: Option<String>,
}

/// A hash that identifies a trained network (its JSON, FNV-1a).
pub fn network_hash(t: &Trained) -> String {
    let bytes = serde_json::to_vec(t).unwrap_or_default();
    format!("{:016x}", crate::model::fnv1a(&bytes))
}

/// The model of run `run` (of `population`, if the experiment has them).
pub fn model(
    src: &SceneSource,
    seed: Option<u64>,
    run: u64,
    population: Option<&str>,
) -> Result<Model, EnsembleError> {
    let r = Realization {
        seed,
        run_index: Some(run),
        population: population.map(str::to_string),
    };
    src.build(&r).map_err(|d| EnsembleError::Run {
        run,
        message: src.sources.render(&d, false),
    })
}

fn engine_error(run: u64) -> impl Fn(crate::engine::EngineError) -> EnsembleError {
    move |e| EnsembleError::Run {
        run,
        message: format!("{e} ({})", e.hint()),
    }
}

/// Run one simulation. Without a network it stops as soon as the network's
/// sensor is complete (the rest of the run cannot change the fingerprint).
/// With one, the network fires inside the time loop when its sensor is
/// complete, the run goes on to the scene's end, and the outcome is read.
/// `each` sees the simulation after every step (figures record frames).
pub fn simulate(
    src: &SceneSource,
    seed: Option<u64>,
    run: u64,
    population: &str,
    network: Option<(&Trained, &str)>,
    mut each: impl FnMut(&Model, &Simulation),
) -> Result<RunResult, EnsembleError> {
    let m = model(src, seed, run, Some(population))?;
    let e = &m.experiments[0];
    let net = &m.networks[e.network as usize];
    // The model checks that an experiment's network reads one sensor.
    let sensor = net.layers[0].from[0] as usize;
    let target = m
        .parameters
        .iter()
        .find(|p| p.name == e.target)
        .map_or(f64::NAN, |p| p.value[0]);
    let mut sim = Simulation::new(&m).map_err(engine_error(run))?;
    if let Some((t, _)) = network {
        sim.attach(&m, t.clone()).map_err(engine_error(run))?;
    }
    let frames = m.sensors[sensor].frames.unwrap_or(0) as usize;
    each(&m, &sim);
    while sim.step_index() < m.scene.steps && sim.stopped().is_none() {
        if let Some(signal) = crate::interrupt::requested() {
            return Err(EnsembleError::Interrupted { signal });
        }
        sim.step().map_err(engine_error(run))?;
        each(&m, &sim);
        if network.is_none()
            && sim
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
    let fingerprint = signal.values.clone();
    let closed_loop = match network {
        None => None,
        Some((_, hash)) => {
            let net = &sim.networks[0];
            let (Some(fired_at), Some(output)) = (net.fired_at, net.output()) else {
                return Err(EnsembleError::Run {
                    run,
                    message: "the network never fired".into(),
                });
            };
            let (last_frame, region) = match &e.outcome {
                Some(o) => {
                    let s = sim
                        .signals()
                        .nth(o.sensor as usize)
                        .expect("the outcome's sensor exists");
                    let c = s.channels.len();
                    let last = s.values[s.values.len().saturating_sub(c)..].to_vec();
                    let region = o.classify(&last).map(|r| r.name.clone());
                    (last, region)
                }
                None => (vec![], None),
            };
            Some(ClosedLoop {
                network: hash.to_string(),
                output: output.to_vec(),
                fired_at,
                last_frame,
                region,
            })
        }
    };
    Ok(RunResult {
        provenance: Provenance::of(src, seed.unwrap_or(m.scene.seed)),
        run,
        population: population.to_string(),
        target,
        fingerprint,
        closed_loop,
    })
}

/// The steps run `run` is declared to take, the estimate by which the
/// longest runs are handed out first: the scene's steps as built for this
/// run (its population's overrides and its drawn parameters), or for an
/// open-loop run (`open`) the step its fingerprint is complete at, if
/// sooner. A `stop when` may end a run earlier; that is not known before.
/// A run whose model cannot be built counts 0 (its error comes when it
/// runs).
pub fn declared_steps(
    src: &SceneSource,
    seed: Option<u64>,
    run: u64,
    population: Option<&str>,
    open: bool,
) -> u64 {
    let Ok(m) = model(src, seed, run, population) else {
        return 0;
    };
    let steps = m.scene.steps;
    if !open {
        return steps;
    }
    let sensor = m
        .experiments
        .first()
        .and_then(|e| m.networks.get(e.network as usize))
        .and_then(|n| n.layers.first())
        .and_then(|l| l.from.first())
        .and_then(|&s| m.sensors.get(s as usize));
    match sensor.and_then(|s| s.frames.map(|f| (s, f))) {
        Some((s, frames)) => {
            let first = (s.start / m.scene.timestep).ceil().max(0.0) as u64;
            steps.min(first + frames.saturating_sub(1) * s.every_steps)
        }
        None => steps,
    }
}
