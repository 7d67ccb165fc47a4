//! Reinforcement learning: an experiment whose network is a policy that
//! acts every control step, rewarded by an expression of the sensors
//! (`experiment … { reward change(bolus); training { method ppo } }`).

use serde::{Deserialize, Serialize};

use super::*;

/// A reinforcement-learning experiment: episodes (runs, parameters drawn
/// per run index) in batches, the policy updated between batches, then
/// evaluation episodes with new run indices for the policy and each
/// baseline.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Learning {
    /// Name.
    pub name: String,
    /// The policy network: it fires `every` interval (for an `each`
    /// network, its first copy).
    pub network: u32,
    /// The networks that act, each an agent with its own reward: the
    /// policy network alone, or every copy of an `each` network (they
    /// share the policy's weights).
    pub agents: Vec<u32>,
    /// Each agent's reward of an action, read at the next control step
    /// (or at the episode's end), SI: the `reward` expression read inside
    /// the agent (its sensors).
    pub rewards: Vec<LiveExpr>,
    /// The reward's dimension, for the reports.
    pub reward_dimension: crate::units::Dimension,
    /// Each agent's `score`, read at the episode's end: what the report
    /// judges the controllers by besides their return (the mean over the
    /// agents). Empty without a `score`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub scores: Vec<LiveExpr>,
    /// The score's dimension.
    #[serde(default)]
    pub score_dimension: crate::units::Dimension,
    /// Training episodes (run indices 0 … episodes − 1).
    pub episodes: usize,
    /// Evaluation episodes per policy and baseline (run indices episodes …).
    pub evaluate: usize,
    /// What the learnt policy is compared with.
    pub baselines: Vec<Baseline>,
    /// How it learns.
    pub training: RlTraining,
}

/// How a policy learns.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RlTraining {
    /// The policy-gradient method.
    pub method: RlMethod,
    /// How the network's outputs become actions.
    pub actions: Actions,
    /// Episodes per update.
    pub batch: usize,
    /// Passes over each batch (PPO; REINFORCE makes one).
    pub epochs: usize,
    /// Adam's learning rate (policy and value network).
    pub learning_rate: f64,
    /// Discount per control step.
    pub gamma: f64,
    /// Generalised advantage estimation's λ (PPO).
    pub lambda: f64,
    /// PPO's clip ε.
    pub clip: f64,
    /// Hidden neurons of the value network (tanh; PPO).
    pub value_hidden: usize,
    /// Weight of the policy's entropy in the loss (a bonus for exploring).
    #[serde(default)]
    pub entropy: f64,
}

/// The policy-gradient method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RlMethod {
    /// REINFORCE with the batch's mean return at each step as baseline.
    Reinforce,
    /// PPO's clipped surrogate with GAE and a value network.
    Ppo,
}

/// How a policy's outputs become actions.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Actions {
    /// On (1) with the probability each (logistic) output gives, else off.
    Bernoulli,
    /// Normal about each output with a learnt spread, starting at `spread`.
    Gaussian {
        /// The initial σ, in the output's units.
        spread: f64,
    },
}

/// A controller the learnt policy is compared with.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Baseline {
    /// Name (`none`, `random`, or the block's).
    pub name: String,
    /// What it does.
    pub kind: BaselineKind,
}

/// What a baseline does in the policy's place.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum BaselineKind {
    /// Every action 0.
    None,
    /// Actions drawn at random: on or off with probability ½ (Bernoulli),
    /// or normal about 0 with the initial spread (Gaussian).
    Random,
    /// Each output's action an expression of the time and the sensors
    /// (`action …`, with `i` the output's index, read inside each agent).
    Actions {
        /// For each agent, one per output.
        actions: Vec<Vec<LiveExpr>>,
    },
}

impl Default for RlTraining {
    /// PPO's usual settings (Schulman et al. 2017), on/off actions.
    fn default() -> RlTraining {
        RlTraining {
            method: RlMethod::Ppo,
            actions: Actions::Bernoulli,
            batch: 8,
            epochs: 4,
            learning_rate: 3e-3,
            gamma: 0.99,
            lambda: 0.95,
            clip: 0.2,
            value_hidden: 32,
            entropy: 0.01,
        }
    }
}
