//! `network`: layers of neurons.

use crate::diagnostics::{Code, Diagnostic};
use crate::syntax::ast::{self};

use super::super::build::{Builder, Scope};
use super::super::props::{keys, Props};
use super::super::types::*;

impl<'a> Builder<'a> {
    pub(in crate::model) fn network(&mut self, n: &'a ast::Network, scope: &Scope) {
        let mut p = Props::new(&n.body, "network", keys::NETWORK);
        // Inputs are min–max normalised (eq. 5) unless the scene says not.
        let normalize = match p.get(self, "normalize") {
            Some(x) => match self.prop_keyword(x, &["minmax", "none"]) {
                Some("none") => Normalize::None,
                _ => Normalize::MinMax,
            },
            None => Normalize::MinMax,
        };
        let blocks = p.blocks("layer");
        p.finish(self);
        if blocks.is_empty() {
            self.error(
                Diagnostic::new(
                    Code::PropertyMissing,
                    n.name.span,
                    format!("network `{}` has no layers", n.name.name),
                )
                .label("no layers")
                .help("add `layer input { size 165; from SENSOR }` and further layers"),
            );
            return;
        }
        let mut layers: Vec<Layer> = Vec::new();
        let mut ok = true;
        for (idx, b) in blocks.iter().enumerate() {
            let mut lp = Props::new(&b.body, "layer", keys::LAYER);
            let name = match &b.name {
                Some(nm) => nm.name.clone(),
                None => format!("layer{idx}"),
            };
            if let Some(prev) = layers.iter().find(|l| l.name == name) {
                let _ = prev;
                self.error(
                    Diagnostic::new(
                        Code::NameDuplicate,
                        b.name.as_ref().map_or(b.kind.span, |n| n.span),
                        format!("layer `{name}` is defined twice"),
                    )
                    .label("defined again here"),
                );
                ok = false;
            }
            let from = lp.get(self, "from");
            let size = lp.get(self, "size");
            let activation = match lp.get(self, "activation") {
                Some(a) => match self.prop_keyword(a, &["logistic", "tanh", "relu", "linear"]) {
                    Some("logistic") => Some(Activation::Logistic),
                    Some("tanh") => Some(Activation::Tanh),
                    Some("relu") => Some(Activation::Relu),
                    Some(_) => Some(Activation::Linear),
                    None => None,
                },
                None => Some(Activation::Logistic),
            };
            lp.finish(self);
            let size = match size {
                Some(s) => self
                    .prop_count(s, 1, 1_000_000, scope)
                    .map(|x| Some(x as usize)),
                None => Some(None),
            };
            let sensor = match (idx, from) {
                (0, Some(f)) => self.sensor_ref(f, scope),
                (0, None) => {
                    self.error(
                        Diagnostic::new(
                            Code::PropertyMissing,
                            b.kind.span,
                            "the first layer of a network reads a sensor",
                        )
                        .label("no `from`")
                        .help("add `from SENSOR` to the input layer"),
                    );
                    None
                }
                (_, Some(f)) => {
                    self.error(
                        Diagnostic::new(
                            Code::PropertyUnknown,
                            f.key.span,
                            "only the first layer reads a sensor",
                        )
                        .label("not the input layer")
                        .help("move `from` to the first layer"),
                    );
                    None
                }
                (_, None) => Some(u32::MAX),
            };
            let (Some(size), Some(activation), Some(sensor)) = (size, activation, sensor) else {
                ok = false;
                continue;
            };
            let size = if idx == 0 {
                let s = &self.model.sensors[sensor as usize];
                let Some(values) = s.size() else {
                    self.error(
                        Diagnostic::new(
                            Code::ShapeMismatch,
                            b.kind.span,
                            format!(
                                "sensor `{}` records without a frame count, so its size is unknown",
                                s.name
                            ),
                        )
                        .label("unbounded input")
                        .help("give the sensor `frames N`"),
                    );
                    ok = false;
                    continue;
                };
                match size {
                    Some(sz) if sz != values => {
                        let (ch, fr) = (s.channels, s.frames.unwrap_or(0));
                        let sname = s.name.clone();
                        let span = b.body.span;
                        self.error(
                            Diagnostic::new(
                                Code::ShapeMismatch,
                                span,
                                format!("layer `{name}` has {sz} neurons, but sensor `{sname}` gives {values} values ({ch} channels × {fr} frames)"),
                            )
                            .label("sizes differ")
                            .help(format!("set `size {values}`, or change the sensor's channels or frames")),
                        );
                        ok = false;
                        continue;
                    }
                    _ => values,
                }
            } else {
                match size {
                    Some(sz) => sz,
                    None => {
                        self.error(
                            Diagnostic::new(
                                Code::PropertyMissing,
                                b.kind.span,
                                format!("layer `{name}` needs a `size`"),
                            )
                            .label("how many neurons?")
                            .help("add `size 3`"),
                        );
                        ok = false;
                        continue;
                    }
                }
            };
            layers.push(Layer {
                name,
                size,
                activation,
                from: (idx == 0).then_some(sensor),
            });
        }
        if !ok {
            return;
        }
        let (name, _) = self.name_of(scope, Some(&n.name), "network", n.span);
        if self.model.networks.iter().any(|x| x.name == name) {
            let prev = self.network_spans[self
                .model
                .networks
                .iter()
                .position(|x| x.name == name)
                .expect("found above")];
            self.error(super::super::catalogue::duplicate_name(
                "network", &n.name, prev,
            ));
            return;
        }
        self.network_spans.push(n.name.span);
        let trained = self.trained_file(&n.trained);
        self.model.networks.push(Network {
            name,
            layers,
            normalize,
            trained,
        });
    }
}
