//! Networks inside the time loop: when the sensor that feeds a network has
//! recorded its last frame, the network's neurons fire once (input layer:
//! the sensor's frames, frame-major; then each layer in turn) and the
//! switches wired to its outputs (`switch … when net.layer[i] < x`) act on
//! the physics from the next force evaluation on.

use crate::model::Compare;
use crate::model::{Model, SwitchTrigger};
use crate::neural::Trained;

use super::error::{EngineError, SetupError};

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

/// A trained network (`neural::Trained`) of a scene's `network`, wired into a
/// run: its input sensor and the switches its outputs drive.
#[derive(Debug, Clone)]
pub struct WiredNetwork {
    /// The weights, normalisations and history.
    pub trained: Trained,
    /// Index of the network in the model.
    pub(super) index: usize,
    /// Index of the sensor (recorder) feeding the input layer.
    pub(super) sensor: usize,
    pub(super) switches: Vec<NeuronSwitch>,
    /// Activations of every layer once fired (input normalised).
    pub activations: Option<Vec<Vec<f64>>>,
    /// Step at which it fired.
    pub fired_at: Option<u64>,
    /// The switches whose condition held when it fired: indices into
    /// `Model::switches`, in the order written.
    pub fired_switches: Vec<usize>,
}

impl WiredNetwork {
    /// Bind a trained network to the model's network of the same name.
    pub fn new(model: &Model, trained: Trained) -> Result<WiredNetwork, EngineError> {
        trained
            .validate()
            .map_err(|why| SetupError::NetworkMalformed { why })?;
        let Some(n) = model.networks.iter().position(|n| n.name == trained.name) else {
            return Err(SetupError::NetworkUnknown {
                name: trained.name.clone(),
            }
            .into());
        };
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
        let sensor = net.layers[0]
            .from
            .ok_or_else(|| SetupError::NetworkWithoutSensor {
                name: net.name.clone(),
            })? as usize;
        let switches = model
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
        Ok(WiredNetwork {
            trained,
            index: n,
            sensor,
            switches,
            activations: None,
            fired_at: None,
            fired_switches: Vec::new(),
        })
    }

    /// Fire on the sensor's frames: returns the (targets, on) of every
    /// switch whose condition holds.
    pub(super) fn fire(&mut self, frames: &[f64], step: u64) -> Vec<(Vec<u32>, bool)> {
        let x = self.trained.inputs.apply(frames);
        let acts = self.trained.mlp.forward_all(&x);
        let held: Vec<&NeuronSwitch> = self
            .switches
            .iter()
            .filter(|s| {
                let y = acts[s.layer][s.neuron];
                s.compare.holds(y, s.threshold)
            })
            .collect();
        self.fired_switches = held.iter().map(|s| s.rule).collect();
        let fired = held.iter().map(|s| (s.targets.clone(), s.on)).collect();
        self.activations = Some(acts);
        self.fired_at = Some(step);
        fired
    }

    /// The value of neuron `neuron` of layer `layer` once fired.
    pub fn neuron(&self, layer: usize, neuron: usize) -> Option<f64> {
        self.activations.as_ref()?.get(layer)?.get(neuron).copied()
    }

    /// The network's output layer once fired.
    pub fn output(&self) -> Option<&[f64]> {
        self.activations
            .as_ref()
            .and_then(|a| a.last())
            .map(|v| v.as_slice())
    }
}

/// Whether a model has switches that wait for a network.
pub fn network_switches(model: &crate::model::Model) -> usize {
    model
        .switches
        .iter()
        .filter(|s| matches!(s.trigger, crate::model::SwitchTrigger::When { .. }))
        .count()
}
