//! One episode of a reinforcement-learning experiment: a run of the scene
//! (parameters drawn for its run index) with the policy, or a baseline,
//! acting through the policy network every control step.
//!
//! An episode is a pure function of (scene, seed, run index, row index,
//! controller, policy weights): the model is built from (seed, run index),
//! the actions are drawn from a stream seeded by (seed, row index), and
//! nothing else is read, so any worker (thread or rank) makes the same
//! episode.

use serde::{Deserialize, Serialize};

use super::super::log::Row;
use super::super::simulate::model;
use super::super::EnsembleError;
use crate::engine::network::{Acting, ActionSource};
use crate::engine::Simulation;
use crate::model::{BaselineKind, SceneSource};
use crate::neural::policy::ActionDistribution;
use crate::neural::rl::Episode;
use crate::neural::Trained;
use crate::provenance::Provenance;

/// Who acts in an episode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Controller<'a> {
    /// The policy, drawing its actions (training).
    Explore,
    /// The policy, taking its distribution's mode (evaluation).
    Greedy,
    /// Baseline `k` of the experiment.
    Baseline(usize, &'a str),
}

impl Controller<'_> {
    /// Its name in the logs and reports.
    pub fn name(&self) -> String {
        match self {
            Controller::Explore | Controller::Greedy => "policy".into(),
            Controller::Baseline(_, n) => format!("baseline {n}"),
        }
    }
}

/// A finished episode as logged in `episodes.jsonl`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EpisodeRow {
    /// What it was made from.
    pub provenance: Provenance,
    /// Its row: training episodes 0 … episodes − 1, then the evaluation
    /// episodes of the policy and of each baseline in turn.
    pub index: u64,
    /// The run index its model was built from.
    pub run: u64,
    /// `policy`, or `baseline NAME`.
    pub controller: String,
    /// Whether the actions were drawn (training) or the mode taken.
    pub explore: bool,
    /// Hash of the policy network that acted (a row made by another policy
    /// is redone on resume); empty for a baseline.
    pub policy: String,
    /// Σ of its rewards, the reward's SI unit (for agents, the mean over
    /// them of each one's Σ).
    pub total_reward: f64,
    /// The experiment's `score` at the episode's end (the mean over the
    /// agents), if it declares one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub score: Option<f64>,
    /// Steps simulated (fewer than the scene's if a `stop when` held).
    pub steps: u64,
    /// Observations, actions, log-probabilities and rewards (of the first
    /// agent, for an `each` network).
    pub episode: Episode,
    /// The same, of the other agents, in order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub others: Vec<Episode>,
    /// For agents: each one's centroid at each control step, m (D values
    /// per step).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub tracks: Vec<Vec<f64>>,
}

impl EpisodeRow {
    /// Every agent's episode, the first agent's first.
    pub fn agents(&self) -> impl Iterator<Item = &Episode> {
        std::iter::once(&self.episode).chain(&self.others)
    }
}

impl Row for EpisodeRow {
    fn provenance(&self) -> &Provenance {
        &self.provenance
    }
    fn index(&self) -> u64 {
        self.index
    }
}

/// The seed of agent `agent`'s action draws in row `index`.
fn draw_seed(seed: u64, index: u64, agent: usize) -> u64 {
    use crate::engine::noise::mix;
    let first = mix(mix(seed ^ 0x243f_6a88_85a3_08d3) ^ index);
    match agent {
        0 => first,
        k => mix(first ^ mix(k as u64)),
    }
}

/// What one episode needs besides its indices.
pub struct EpisodeSpec<'a> {
    /// The scene.
    pub src: &'a SceneSource,
    /// `--seed`, if given (the scene's otherwise).
    pub seed: Option<u64>,
    /// The seed in force.
    pub seed_used: u64,
    /// The policy network (its weights, input normalisation and
    /// distribution) and its hash.
    pub policy: &'a Trained,
    /// Its hash.
    pub policy_hash: &'a str,
    /// How actions are drawn before any learning (the random baseline's
    /// spread).
    pub initial: &'a ActionDistribution,
}

/// Simulate row `index` (built from run `run`) with `who` acting.
pub fn simulate(
    spec: &EpisodeSpec,
    index: u64,
    run: u64,
    who: Controller,
) -> Result<EpisodeRow, EnsembleError> {
    let m = model(spec.src, spec.seed, run, None)?;
    let fail = |e: crate::engine::EngineError| EnsembleError::Run {
        run,
        message: format!("{e} ({})", e.hint()),
    };
    // The experiment as built for this run (a baseline's actions may read
    // parameters drawn per run).
    let l = &m.learning[0];
    let dist = spec
        .policy
        .policy
        .clone()
        .unwrap_or(ActionDistribution::Bernoulli);
    let mut actings = Vec::with_capacity(l.agents.len());
    for (k, &n) in l.agents.iter().enumerate() {
        let (dist, source) = match who {
            Controller::Explore => (dist.clone(), ActionSource::Policy { explore: true }),
            Controller::Greedy => (dist.clone(), ActionSource::Policy { explore: false }),
            Controller::Baseline(b, _) => {
                let source = match &l.baselines[b].kind {
                    BaselineKind::None => ActionSource::Zero,
                    BaselineKind::Random => ActionSource::Random,
                    BaselineKind::Actions { actions } => ActionSource::Exprs(actions[k].clone()),
                };
                (spec.initial.clone(), source)
            }
        };
        let acting = Acting::with_source(
            dist,
            source,
            draw_seed(spec.seed_used, index, k),
            Some(l.rewards[k].clone()),
        )
        .with_score(l.scores.get(k).cloned());
        actings.push((n, acting));
    }
    let mut sim = Simulation::new(&m).map_err(fail)?;
    let mut policy = spec.policy.clone();
    // The policy network acts through `acting`, not in its learnt mode.
    policy.policy = None;
    sim.attach_policy(&m, policy, actings).map_err(fail)?;
    while sim.step_index() < m.scene.steps && sim.stopped().is_none() {
        if let Some(signal) = crate::interrupt::requested() {
            return Err(EnsembleError::Interrupted { signal });
        }
        sim.step().map_err(fail)?;
    }
    sim.finish_episodes();
    let steps = sim.step_index();
    let mut episodes = Vec::with_capacity(l.agents.len());
    let mut tracks = Vec::new();
    let mut scores = Vec::new();
    for w in &mut sim.networks {
        let a = w.acting.take().expect("the policy was attached acting");
        if !a.track.is_empty() {
            tracks.push(a.track);
        }
        scores.push(a.score_value);
        episodes.push(a.episode);
    }
    let n = episodes.len() as f64;
    let total_reward = episodes.iter().map(Episode::total_reward).sum::<f64>() / n;
    let score = (!l.scores.is_empty()).then(|| scores.iter().sum::<f64>() / n);
    let mut episodes = episodes.into_iter();
    let episode = episodes
        .next()
        .expect("a policy acts through one network at least");
    Ok(EpisodeRow {
        provenance: Provenance::of(spec.src, spec.seed_used),
        index,
        run,
        controller: who.name(),
        explore: who == Controller::Explore,
        policy: match who {
            Controller::Baseline(..) => String::new(),
            _ => spec.policy_hash.to_string(),
        },
        total_reward,
        score,
        steps,
        episode,
        others: episodes.collect(),
        tracks,
    })
}
