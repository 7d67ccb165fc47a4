//! Networks inside the time loop. A classifier fires once, when the sensors
//! that feed it have recorded their last frame (input layer: each sensor's
//! frames, frame-major, the sensors in the order of `from`); a controller
//! (`every T`) fires at steps n, 2n, … on the latest `window` frames of
//! each sensor (the earliest frame repeated while fewer are recorded). Then
//! each layer fires in turn, and the switches wired to its outputs
//! (`switch … when net.layer[i] < x`) and the drives that read them act on
//! the physics from the next force evaluation on. Firing allocates nothing:
//! the input and the activations live in buffers sized when it is wired.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::model::Compare;
use crate::model::{LiveExpr, Model, SwitchTrigger};
use crate::neural::policy::ActionDistribution;
use crate::neural::rl::Episode;
use crate::neural::Trained;

use super::error::{EngineError, SetupError};
use super::sensors::Recorder;
use super::track::{centroid, Where};

/// A switch that waits for a neuron.
#[derive(Debug, Clone)]
pub(super) struct NeuronSwitch {
    /// Index of its rule in `Model::switches`.
    pub rule: usize,
    pub layer: usize,
    pub neuron: usize,
    pub compare: Compare,
    pub threshold: f64,
    pub targets: Vec<u32>,
    pub on: bool,
}

/// Where a policy's actions come from.
#[derive(Debug, Clone)]
pub enum ActionSource {
    /// The network: actions drawn from its distribution (training) or its
    /// mode (evaluation).
    Policy {
        /// Draw (true) or take the mode.
        explore: bool,
    },
    /// A baseline: every action 0.
    Zero,
    /// A baseline: actions drawn without reading the network (on or off
    /// with probability ½, or normal about 0 with the distribution's σ).
    Random,
    /// A baseline: each action an expression of the time and the sensors.
    Exprs(Vec<LiveExpr>),
}

/// A policy acting through a network: its outputs parametrise the
/// distribution its actions are drawn from (or whose mode they take), the
/// actions replace the output layer's values (so that switches and drives
/// read them), and the episode is recorded for training. A baseline acts
/// in its place through the same outputs.
#[derive(Debug, Clone)]
pub struct Acting {
    /// How outputs become actions.
    pub dist: ActionDistribution,
    /// Where the actions come from.
    pub source: ActionSource,
    /// The draws, from the episode's seed.
    rng: ChaCha8Rng,
    /// The reward, read at each control step for the action before it and
    /// at the episode's end.
    pub(super) reward: Option<LiveExpr>,
    /// The memory of the reward's `change(…)`s.
    pub(super) memory: Vec<f64>,
    /// What the policy did.
    pub episode: Episode,
    /// Stack of the reward's (and a baseline's actions') evaluation.
    pub(super) stack: Vec<f64>,
    action: Vec<f64>,
    /// The score, read once at the episode's end (`None`: none declared).
    pub(super) score: Option<LiveExpr>,
    /// Its value then (NaN before, or when it could not be read).
    pub score_value: f64,
    /// For an agent: its centroid at each control step, m (D values per
    /// step, unwrapped from its first particle across periodic axes).
    pub track: Vec<f64>,
}

impl Acting {
    /// A policy of distribution `dist` drawing from `seed`, rewarded by
    /// `reward`.
    pub fn new(
        dist: ActionDistribution,
        seed: u64,
        explore: bool,
        reward: Option<LiveExpr>,
    ) -> Acting {
        Acting::with_source(dist, ActionSource::Policy { explore }, seed, reward)
    }

    /// Actions from `source` (a baseline, or the policy), rewarded by
    /// `reward`; `dist` says how the network's outputs would be read.
    pub fn with_source(
        dist: ActionDistribution,
        source: ActionSource,
        seed: u64,
        reward: Option<LiveExpr>,
    ) -> Acting {
        let depth = reward.as_ref().map_or(0, |r| r.depth);
        let depth = match &source {
            ActionSource::Exprs(v) => v.iter().map(|e| e.depth).fold(depth, usize::max),
            _ => depth,
        };
        let slots = reward.as_ref().map_or(0, |r| r.slots());
        Acting {
            score: None,
            score_value: f64::NAN,
            track: Vec::new(),
            dist,
            source,
            rng: ChaCha8Rng::seed_from_u64(seed),
            reward,
            memory: vec![f64::NAN; slots],
            episode: Episode::default(),
            stack: Vec::with_capacity(depth),
            action: Vec::new(),
        }
    }

    /// Read `score` at the episode's end.
    pub fn with_score(mut self, score: Option<LiveExpr>) -> Acting {
        if let Some(s) = &score {
            self.stack.reserve(s.depth);
        }
        self.score = score;
        self
    }

    /// Choose the actions for the network output `out` at `time`; their
    /// log-probability under the policy.
    fn choose(&mut self, out: &[f64], time: f64, recorders: &[Recorder]) -> f64 {
        match &self.source {
            ActionSource::Policy { explore: true } => {
                return self.dist.sample(out, &mut self.rng, &mut self.action)
            }
            ActionSource::Policy { explore: false } => self.dist.mode(out, &mut self.action),
            ActionSource::Zero => self.action.fill(0.0),
            ActionSource::Random => match &self.dist {
                ActionDistribution::Bernoulli => {
                    for a in self.action.iter_mut() {
                        *a = f64::from(self.rng.random::<f64>() < 0.5);
                    }
                }
                ActionDistribution::Gaussian { log_std } => {
                    for (k, a) in self.action.iter_mut().enumerate() {
                        *a = log_std[k].exp()
                            * crate::neural::policy::standard_normal(&mut self.rng);
                    }
                }
            },
            ActionSource::Exprs(exprs) => {
                let sensor = |s: u32, c: u32| recorders[s as usize].latest(c as usize);
                for (k, e) in exprs.iter().enumerate() {
                    self.action[k] = e
                        .eval(time, |_, _, _| None, sensor, &mut self.stack)
                        .unwrap_or(0.0);
                }
            }
        }
        self.dist.log_prob(out, &self.action)
    }
}

/// What a checkpoint keeps of a wired network: its activations at its last
/// fire and the fire before (recurrent layers read them), its fires and the
/// switches held, and of a policy acting through it what it drew and did.
/// Floats as bit patterns.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Saved {
    #[serde(with = "super::checkpoint::bits::columns")]
    activations: Vec<Vec<f64>>,
    #[serde(with = "super::checkpoint::bits::columns")]
    previous: Vec<Vec<f64>>,
    fired_at: Option<u64>,
    fires: u64,
    fired_switches: Vec<usize>,
    held: Vec<usize>,
    acting: Option<ActingSaved>,
}

/// The state of an acting policy between two steps.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
struct ActingSaved {
    /// Words of the episode's random stream used so far (the stream itself
    /// is made again from the seed when the policy is attached).
    word_pos: u128,
    #[serde(with = "super::checkpoint::bits")]
    memory: Vec<f64>,
    episode: Episode,
    #[serde(with = "super::checkpoint::bits")]
    action: Vec<f64>,
    score_value: u64,
    #[serde(with = "super::checkpoint::bits")]
    track: Vec<f64>,
}

/// A trained network (`neural::Trained`) of a scene's `network`, wired into a
/// run: its input sensor and the switches its outputs drive.
#[derive(Debug, Clone)]
pub struct WiredNetwork {
    /// The weights, normalisations and history.
    pub trained: Trained,
    /// Index of the network in the model.
    pub(super) index: usize,
    /// The sensors (recorders) feeding the input layer, in order.
    pub(super) sensors: Vec<usize>,
    /// Fires every this many steps; `None`: once, when its sensors are
    /// complete.
    pub(super) every: Option<u64>,
    /// Latest frames read of each sensor (a controller's).
    window: usize,
    pub(super) switches: Vec<NeuronSwitch>,
    /// Activations of every layer at the last fire (input normalised);
    /// empty before.
    activations: Vec<Vec<f64>>,
    /// The activations of the fire before, which recurrent layers read
    /// (swapped with `activations` at each fire; empty before the second).
    previous: Vec<Vec<f64>>,
    /// The raw input of the last fire (scratch).
    input: Vec<f64>,
    /// The normalised input (scratch).
    scaled: Vec<f64>,
    /// Step at which it last fired.
    pub fired_at: Option<u64>,
    /// How many times it fired.
    pub fires: u64,
    /// The switches whose condition held when it last fired: indices into
    /// `Model::switches`, in the order written.
    pub fired_switches: Vec<usize>,
    /// The same, as indices into `switches` (scratch).
    held: Vec<usize>,
    /// A policy acting through it (reinforcement learning); `None`: its
    /// outputs are its neurons' values.
    pub acting: Option<Acting>,
    /// For a copy of an `each` network: its agent's particles (their
    /// centroid is tracked while a policy acts).
    agent: Vec<u32>,
}

impl WiredNetwork {
    /// Its state between two steps, for a checkpoint.
    pub fn save(&self) -> Saved {
        Saved {
            activations: self.activations.clone(),
            previous: self.previous.clone(),
            fired_at: self.fired_at,
            fires: self.fires,
            fired_switches: self.fired_switches.clone(),
            held: self.held.clone(),
            acting: self.acting.as_ref().map(|a| ActingSaved {
                word_pos: a.rng.get_word_pos(),
                memory: a.memory.clone(),
                episode: a.episode.clone(),
                action: a.action.clone(),
                score_value: a.score_value.to_bits(),
                track: a.track.clone(),
            }),
        }
    }

    /// Put back a saved state (of the same network, acting as it did).
    pub fn restore(&mut self, s: Saved) -> Result<(), super::checkpoint::CheckpointError> {
        let shape = |saved: usize, now: usize| super::checkpoint::CheckpointError::Shape {
            what: "acting policies on a network",
            saved,
            now,
        };
        if s.acting.is_some() != self.acting.is_some() {
            return Err(shape(
                usize::from(s.acting.is_some()),
                usize::from(self.acting.is_some()),
            ));
        }
        if s.held.iter().any(|&k| k >= self.switches.len()) {
            return Err(super::checkpoint::CheckpointError::Shape {
                what: "switches on a network (at least)",
                saved: s.held.iter().max().map_or(0, |&k| k + 1),
                now: self.switches.len(),
            });
        }
        self.activations = s.activations;
        self.previous = s.previous;
        self.fired_at = s.fired_at;
        self.fires = s.fires;
        self.fired_switches = s.fired_switches;
        self.held = s.held;
        if let (Some(a), Some(saved)) = (self.acting.as_mut(), s.acting) {
            a.rng.set_word_pos(saved.word_pos);
            a.memory = saved.memory;
            a.episode = saved.episode;
            a.action = saved.action;
            a.score_value = f64::from_bits(saved.score_value);
            a.track = saved.track;
        }
        Ok(())
    }

    /// Bind a trained network to the model's network of the same name (or
    /// to the first copy of an `each` network of that name).
    pub fn new(model: &Model, trained: Trained) -> Result<WiredNetwork, EngineError> {
        let Some(n) = copies(model, &trained.name).next() else {
            return Err(SetupError::NetworkUnknown {
                name: trained.name.clone(),
            }
            .into());
        };
        WiredNetwork::wire(model, n, trained)
    }

    /// Bind a trained network to the model's network `n`.
    pub fn wire(model: &Model, n: usize, trained: Trained) -> Result<WiredNetwork, EngineError> {
        trained
            .validate()
            .map_err(|why| SetupError::NetworkMalformed { why })?;
        let net = &model.networks[n];
        let sizes: Vec<usize> = net.layers.iter().map(|l| l.size).collect();
        if sizes != trained.mlp.sizes {
            return Err(SetupError::NetworkShape {
                name: net.name.clone(),
                trained: trained
                    .mlp
                    .sizes
                    .iter()
                    .map(|s| s.to_string())
                    .collect::<Vec<_>>()
                    .join("-"),
                scene: net.shape(),
            }
            .into());
        }
        let sensors: Vec<usize> = net.layers[0].from.iter().map(|&k| k as usize).collect();
        if sensors.is_empty() {
            return Err(SetupError::NetworkWithoutSensor {
                name: net.name.clone(),
            }
            .into());
        }
        let switches: Vec<NeuronSwitch> = model
            .switches
            .iter()
            .enumerate()
            .filter_map(|(rule, s)| match s.trigger {
                SwitchTrigger::When {
                    network,
                    layer,
                    neuron,
                    compare,
                    threshold,
                } if network as usize == n => Some(NeuronSwitch {
                    rule,
                    layer: layer as usize,
                    neuron: neuron as usize,
                    compare,
                    threshold,
                    targets: s.targets.clone(),
                    on: s.on,
                }),
                _ => None,
            })
            .collect();
        let inputs = net.layers[0].size;
        let n_switches = switches.len();
        let mut activations = Vec::with_capacity(sizes.len());
        let mut previous = Vec::with_capacity(sizes.len());
        for &k in &sizes {
            activations.push(Vec::with_capacity(k));
            previous.push(Vec::with_capacity(k));
        }
        Ok(WiredNetwork {
            trained,
            index: n,
            sensors,
            every: net.every.map(|e| e.steps),
            window: net.layers[0].window,
            switches,
            activations,
            previous,
            input: Vec::with_capacity(inputs),
            scaled: Vec::with_capacity(inputs),
            fired_at: None,
            fires: 0,
            fired_switches: Vec::with_capacity(n_switches),
            held: Vec::with_capacity(n_switches),
            acting: None,
            agent: net.agent.as_ref().map_or(Vec::new(), |a| a.members.clone()),
        })
    }

    /// The model's name of the network it is wired to (`bots[3].brain`
    /// for a copy).
    pub fn name<'m>(&self, model: &'m Model) -> &'m str {
        &model.networks[self.index].name
    }

    /// Let `acting` act through this network, in a run of `total_steps`
    /// steps (its episode's buffers are sized for every control step).
    pub fn act(&mut self, mut acting: Acting, total_steps: u64) -> Result<(), EngineError> {
        let outputs = self.trained.mlp.sizes.last().copied().unwrap_or(0);
        let inputs = self.trained.mlp.sizes.first().copied().unwrap_or(0);
        if let ActionDistribution::Gaussian { log_std } = &acting.dist {
            if log_std.len() != outputs {
                return Err(SetupError::NetworkMalformed {
                    why: format!("{} spreads for {outputs} outputs", log_std.len()),
                }
                .into());
            }
        }
        let Some(every) = self.every else {
            return Err(SetupError::NetworkMalformed {
                why: format!(
                    "`{}` fires once; a policy acts through a network that fires `every` interval",
                    self.trained.name
                ),
            }
            .into());
        };
        let steps = (total_steps / every) as usize + 1;
        acting.episode = Episode::with_capacity(inputs, outputs, steps);
        acting.action = vec![0.0; outputs];
        if !self.agent.is_empty() {
            acting.track = Vec::with_capacity(3 * steps);
        }
        self.acting = Some(acting);
        Ok(())
    }

    /// Whether it fires at `step`, with its sensors' recordings.
    pub(super) fn due(&self, step: u64, recorders: &[Recorder]) -> bool {
        match self.every {
            Some(n) => {
                step > 0
                    && step.is_multiple_of(n)
                    && self
                        .sensors
                        .iter()
                        .all(|&k| recorders[k].signal.frames() > 0)
            }
            None => {
                self.fired_at.is_none() && self.sensors.iter().all(|&k| recorders[k].complete())
            }
        }
    }

    /// Gather the input from the sensors' recordings: every frame of each
    /// (once), or the latest `window` frames of each (every interval).
    fn gather(&mut self, recorders: &[Recorder]) {
        self.input.clear();
        for &k in &self.sensors {
            let sig = &recorders[k].signal;
            match self.every {
                None => self.input.extend_from_slice(&sig.values),
                Some(_) => {
                    let ch = sig.channels.len();
                    let frames = sig.frames();
                    for w in 0..self.window {
                        // Frame frames − window + w, or the first while
                        // fewer are recorded.
                        let f = (frames + w).saturating_sub(self.window);
                        self.input
                            .extend_from_slice(&sig.values[f * ch..(f + 1) * ch]);
                    }
                }
            }
        }
    }

    /// Fire on the sensors' recordings at `step`; the indices into
    /// `switches` whose condition holds are left in `held`. `at` is where
    /// the particles are (an agent's centroid is tracked from it).
    pub(super) fn fire_on(&mut self, recorders: &[Recorder], step: u64, time: f64, at: Where) {
        self.gather(recorders);
        self.trained
            .inputs
            .apply_into(&self.input, &mut self.scaled);
        if self.trained.mlp.is_recurrent() {
            // The fire before is the memory (none before the first).
            std::mem::swap(&mut self.activations, &mut self.previous);
            let prev: &[Vec<f64>] = if self.fires > 0 { &self.previous } else { &[] };
            self.trained
                .mlp
                .forward_step(&self.scaled, prev, &mut self.activations);
        } else {
            self.trained
                .mlp
                .forward_into(&self.scaled, &mut self.activations);
        }
        if let Some(a) = &mut self.acting {
            let out = self.activations.len() - 1;
            let logp = a.choose(&self.activations[out], time, recorders);
            let e = &mut a.episode;
            e.obs.extend_from_slice(&self.scaled);
            e.actions.extend_from_slice(&a.action);
            e.logp.push(logp);
            e.steps.push(step);
            if !self.agent.is_empty() {
                let c = centroid(&self.agent, at);
                a.track.extend_from_slice(&c[..at.dim]);
            }
            // Switches and drives read the actions.
            self.activations[out].copy_from_slice(&a.action);
        }
        self.held.clear();
        self.fired_switches.clear();
        for (k, s) in self.switches.iter().enumerate() {
            if s.compare
                .holds(self.activations[s.layer][s.neuron], s.threshold)
            {
                self.held.push(k);
                self.fired_switches.push(s.rule);
            }
        }
        self.fired_at = Some(step);
        self.fires += 1;
    }

    /// The switches whose condition held at the last fire: (targets, on).
    pub(super) fn held(&self) -> impl Iterator<Item = (&[u32], bool)> + '_ {
        self.held
            .iter()
            .map(|&k| (self.switches[k].targets.as_slice(), self.switches[k].on))
    }

    /// The value of neuron `neuron` of layer `layer` once fired.
    pub fn neuron(&self, layer: usize, neuron: usize) -> Option<f64> {
        self.fired_at?;
        self.activations.get(layer)?.get(neuron).copied()
    }

    /// Activations of every layer at the last fire (the input normalised),
    /// once fired.
    pub fn activations(&self) -> Option<&[Vec<f64>]> {
        self.fired_at.map(|_| self.activations.as_slice())
    }

    /// The network's output layer once fired.
    pub fn output(&self) -> Option<&[f64]> {
        self.fired_at?;
        self.activations.last().map(|v| v.as_slice())
    }
}

/// The model's networks a trained network of this name is wired to: the
/// network of that name, or every copy of the `each` network.
pub fn copies<'m>(model: &'m Model, name: &'m str) -> impl Iterator<Item = usize> + 'm {
    model
        .networks
        .iter()
        .enumerate()
        .filter(move |(_, n)| n.family() == name)
        .map(|(k, _)| k)
}

/// Whether a model has switches that wait for a network.
pub fn network_switches(model: &crate::model::Model) -> usize {
    model
        .switches
        .iter()
        .filter(|s| matches!(s.trigger, crate::model::SwitchTrigger::When { .. }))
        .count()
}
