//! Networks, switches and training settings.

use serde::{Deserialize, Serialize};

use super::*;

/// Neuron activation functions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Activation {
    /// 1 / (1 + e^−x)
    Logistic,
    /// tanh x
    Tanh,
    /// max(0, x)
    Relu,
    /// x
    Linear,
}

/// A layer of neurons.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Layer {
    /// Layer name.
    pub name: String,
    /// Number of neurons (≥ 1).
    pub size: usize,
    /// Activation (ignored for an input layer).
    pub activation: Activation,
    /// For the input layer: the sensors whose frames feed it, concatenated
    /// in this order (empty for the other layers).
    pub from: Vec<u32>,
    /// For the input layer of a network that fires `every` interval: how
    /// many of each sensor's latest frames it reads (1 otherwise).
    #[serde(default = "one")]
    pub window: usize,
    /// A hidden layer of a controller that also reads its own activations
    /// of the fire before (an Elman layer: the network's memory).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub recurrent: bool,
}

fn one() -> usize {
    1
}

/// How often a controller network fires.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Every {
    /// The interval, s.
    pub interval: f64,
    /// The interval in steps (≥ 1): it fires at steps n, 2n, …
    pub steps: u64,
}

/// Input or target normalisation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Normalize {
    /// Raw values.
    None,
    /// (x − min) / (max − min) over the training set (eq. 5, eq. 6).
    MinMax,
}

/// A fully connected feed-forward network whose first layer reads sensors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Network {
    /// Network name.
    pub name: String,
    /// Layers, input first.
    pub layers: Vec<Layer>,
    /// Input normalisation.
    pub normalize: Normalize,
    /// A controller fires every interval, reading its sensors' latest
    /// frames; `None`: it fires once, when its sensors are complete.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub every: Option<Every>,
    /// The file of its trained weights, if the scene names one
    /// (`trained "…"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trained: Option<TrainedFile>,
    /// For a copy of a network declared `each PATH`: the agent it sits on.
    /// The copies share their weights (one trained file, one policy).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub agent: Option<Agent>,
}

/// The agent a copy of an `each` network sits on: a component instance,
/// whose sensors it reads and whose interactions its drives act on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Agent {
    /// The name the copies share (`brain`; the copy is `bots[3].brain`):
    /// their weights', the trained file's, the experiment's `network`.
    pub family: String,
    /// The instance (`bots[3]`).
    pub instance: String,
    /// Its index among the copies, in instance order.
    pub index: usize,
    /// The instance's particles.
    pub members: Vec<u32>,
}

/// The file a scene names for a network's trained weights: `trained "…"`,
/// a path relative to the scene file that says it. `dmp run` and `dmp check`
/// read it (`crate::io::network::scene_networks`); building a model never
/// does, and `dmp ensemble`, which writes such files, ignores it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrainedFile {
    /// The path as written in the scene.
    pub written: String,
    /// The path read: `written` joined to the folder of the file holding
    /// the clause (that file's canonical path, so not written in `dmp
    /// model`'s JSON, which stays the same on every machine).
    #[serde(skip)]
    pub path: std::path::PathBuf,
    /// The path as shown in messages: `written` joined to the folder of the
    /// file's shown name (as an import's is), e.g.
    /// `scenes/sorter_case1.network.json`.
    pub shown: String,
    /// Where the path string stands in the scene, for diagnostics.
    #[serde(skip)]
    pub span: crate::source::Span,
}

impl Network {
    /// The name its weights go by: its own, or for a copy of an `each`
    /// network the name the copies share.
    pub fn family(&self) -> &str {
        self.agent.as_ref().map_or(&self.name, |a| &a.family)
    }

    /// `165-3-1`.
    pub fn shape(&self) -> String {
        self.layers
            .iter()
            .map(|l| l.size.to_string())
            .collect::<Vec<_>>()
            .join("-")
    }
}

/// When a switch fires.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum SwitchTrigger {
    /// At a time.
    At {
        /// Time, s.
        time: f64,
        /// The step at which it takes effect.
        step: u64,
    },
    /// When a network output crosses a threshold (evaluated when the network
    /// fires).
    When {
        /// Network index.
        network: u32,
        /// Layer index.
        layer: u32,
        /// Neuron index in the layer.
        neuron: u32,
        /// Comparison `output cmp threshold`.
        compare: Compare,
        /// Threshold.
        threshold: f64,
    },
}

/// Switch interactions on or off.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SwitchRule {
    /// Interactions affected.
    pub targets: Vec<u32>,
    /// `true` switches on.
    pub on: bool,
    /// When.
    pub trigger: SwitchTrigger,
}

/// Optimisers.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Optimizer {
    /// Mini-batch gradient descent with momentum.
    Sgd {
        /// Momentum in [0, 1).
        momentum: f64,
    },
    /// Adam.
    Adam {
        /// First-moment decay.
        beta1: f64,
        /// Second-moment decay.
        beta2: f64,
    },
}

/// Loss functions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Loss {
    /// Mean squared error.
    Mse,
    /// Binary cross-entropy.
    CrossEntropy,
}

/// Training settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Training {
    /// Mini-batch size (≥ 1).
    pub batch: usize,
    /// Epochs (≥ 1).
    pub epochs: usize,
    /// Optimiser.
    pub optimizer: Optimizer,
    /// Learning rate (> 0).
    pub learning_rate: f64,
    /// Loss.
    pub loss: Loss,
    /// Networks trained side by side from different initial weights (≥ 1);
    /// the one with the lowest final training loss is kept, so that one
    /// start stuck on a plateau (a constant output) does not decide.
    pub restarts: usize,
}
