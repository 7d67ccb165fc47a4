//! `network`: layers of neurons.

use crate::syntax::ast::{self, ExprKind};

use super::super::build::{Builder, Frame, Scope};
use super::super::catalogue;
use super::super::groups::{Key, PatKey, PathDisplay};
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
        let every = match p.get(self, "every") {
            Some(x) => {
                let Some(t) = self.prop_positive(x, crate::units::Dimension::TIME, true, scope)
                else {
                    return;
                };
                let dt = self.model.scene.timestep;
                let steps = (t / dt).round().max(1.0) as u64;
                Some(Every {
                    interval: steps as f64 * dt,
                    steps,
                })
            }
            None => None,
        };
        let each = p.get(self, "each");
        let blocks = p.blocks("layer");
        p.finish(self);
        if blocks.is_empty() {
            self.error(catalogue::network_without_layers(&n.name));
            return;
        }
        let Some(each) = each else {
            let Some(layers) = self.layers(&blocks, every, scope) else {
                return;
            };
            self.push_network(n, scope, layers, normalize, every, None);
            return;
        };
        // One copy per agent, its sensors and name inside the agent.
        let Some(agents) = self.agents(each, scope) else {
            return;
        };
        let (family, _) = self.name_of(scope, Some(&n.name), "network", n.span);
        for (k, (path, members)) in agents.into_iter().enumerate() {
            let here: Scope = std::rc::Rc::new(Frame {
                vars: Default::default(),
                parent: Some(scope.clone()),
                prefix: path.clone(),
                transform: scope.transform,
                placing: scope.placing.clone(),
            });
            let before = self.sink.pushed();
            let Some(layers) = self.layers(&blocks, every, &here) else {
                return;
            };
            let agent = Agent {
                family: family.clone(),
                instance: PathDisplay(&path).to_string(),
                index: k,
                members,
            };
            if !self.push_network(n, &here, layers, normalize, every, Some(agent)) {
                return;
            }
            self.agent_prefixes
                .insert(self.model.networks.len() - 1, path);
            // One copy's problems are every copy's.
            if self.sink.pushed() > before {
                return;
            }
        }
    }

    /// The agents `each PATH` names: the component instances at PATH
    /// (`bots` is every `bots[i]`), each with its particles.
    fn agents(&mut self, each: &ast::Property, scope: &Scope) -> Option<Vec<(Vec<Key>, Vec<u32>)>> {
        let e = self.one_arg(each)?;
        let ExprKind::Path(path) = &e.kind else {
            self.error(catalogue::each_not_instances(e.span, "a path"));
            return None;
        };
        let mut pat: Vec<PatKey> = scope.prefix.iter().map(PatKey::of).collect();
        pat.push(PatKey::Name(path.head.name.clone()));
        for seg in &path.segments {
            pat.push(match seg {
                ast::Segment::Field(n) => PatKey::Name(n.name.clone()),
                ast::Segment::AnyField(_) => PatKey::AnyName,
                ast::Segment::Index(x) => PatKey::Index(self.eval_integer(x, scope)?),
                ast::Segment::AnyIndex(_) => PatKey::AnyIndex,
            });
        }
        if !matches!(pat.last(), Some(PatKey::Index(_) | PatKey::AnyIndex)) {
            pat.push(PatKey::AnyIndex);
        }
        let found: Vec<(Vec<Key>, Vec<u32>)> = self
            .groups
            .select(&pat)
            .into_iter()
            .filter(|node| !node.leaf && !node.members.is_empty())
            .map(|node| (node.path.clone(), node.members.clone()))
            .collect();
        if found.is_empty() {
            let text = super::super::params::source_text(self.sources, e.span);
            self.error(catalogue::each_not_instances(e.span, &text));
            return None;
        }
        Some(found)
    }

    /// The layers of a network whose statement stands in `scope`.
    fn layers(
        &mut self,
        blocks: &[&'a ast::Block],
        every: Option<Every>,
        scope: &Scope,
    ) -> Option<Vec<Layer>> {
        let mut layers: Vec<Layer> = Vec::new();
        let mut ok = true;
        for (idx, b) in blocks.iter().enumerate() {
            let mut lp = Props::new(&b.body, "layer", keys::LAYER);
            let name = match &b.name {
                Some(nm) => nm.name.clone(),
                None => format!("layer{idx}"),
            };
            if layers.iter().any(|l| l.name == name) {
                self.error(catalogue::duplicate_layer(
                    b.name.as_ref().map_or(b.kind.span, |n| n.span),
                    &name,
                ));
                ok = false;
            }
            let from = lp.get(self, "from");
            let size = lp.get(self, "size");
            let window = lp.get(self, "window");
            let recurrent = lp.get(self, "recurrent");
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
            let window = match (window, every, idx) {
                (None, _, _) => Some(1),
                (Some(w), Some(_), 0) => {
                    self.prop_count(w, 1, 1_000_000, scope).map(|x| x as usize)
                }
                (Some(w), _, _) => {
                    self.error(catalogue::window_without_every(w.key.span, idx == 0));
                    None
                }
            };
            // Memory between fires: a hidden layer of a controller.
            let last = idx + 1 == blocks.len();
            let recurrent = match recurrent {
                None => Some(false),
                Some(r) => match self.prop_flag(r, scope) {
                    Some(true) if idx == 0 || last || every.is_none() => {
                        self.error(catalogue::recurrent_misplaced(r.key.span, idx == 0 || last));
                        None
                    }
                    x => x,
                },
            };
            let sensors = match (idx, from) {
                (0, Some(f)) => self.sensor_refs(f, scope),
                (0, None) => {
                    self.error(catalogue::input_without_sensor(b.kind.span));
                    None
                }
                (_, Some(f)) => {
                    self.error(catalogue::sensor_not_input(f.key.span));
                    None
                }
                (_, None) => Some(Vec::new()),
            };
            let (Some(size), Some(activation), Some(sensors), Some(window), Some(recurrent)) =
                (size, activation, sensors, window, recurrent)
            else {
                ok = false;
                continue;
            };
            let size = if idx == 0 {
                // Once: every frame of each sensor; every interval: the
                // latest `window` frames of each.
                let mut values = 0;
                let mut parts = Vec::new();
                let mut bounded = true;
                for &k in &sensors {
                    let s = &self.model.sensors[k as usize];
                    let n = match every {
                        Some(_) => Some(window * s.channels),
                        None => s.size(),
                    };
                    let Some(n) = n else {
                        self.error(catalogue::sensor_without_frames(b.kind.span, &s.name));
                        bounded = false;
                        break;
                    };
                    let frames = if every.is_some() {
                        window as u64
                    } else {
                        s.frames.unwrap_or(0)
                    };
                    parts.push((s.name.clone(), s.channels, frames));
                    values += n;
                }
                if !bounded {
                    ok = false;
                    continue;
                }
                match size {
                    Some(sz) if sz != values => {
                        let span = b.body.span;
                        if let [(sname, ch, fr)] = parts.as_slice() {
                            self.error(catalogue::input_size_mismatch(
                                span, &name, sz, sname, values, *ch, *fr,
                            ));
                        } else {
                            self.error(catalogue::inputs_size_mismatch(
                                span, &name, sz, values, &parts,
                            ));
                        }
                        ok = false;
                        continue;
                    }
                    _ => values,
                }
            } else {
                match size {
                    Some(sz) => sz,
                    None => {
                        self.error(catalogue::layer_without_size(b.kind.span, &name));
                        ok = false;
                        continue;
                    }
                }
            };
            layers.push(Layer {
                name,
                size,
                activation,
                from: sensors,
                window,
                recurrent,
            });
        }
        ok.then_some(layers)
    }

    /// Add the network built; false if its name is taken.
    fn push_network(
        &mut self,
        n: &'a ast::Network,
        scope: &Scope,
        layers: Vec<Layer>,
        normalize: Normalize,
        every: Option<Every>,
        agent: Option<Agent>,
    ) -> bool {
        let (name, _) = self.name_of(scope, Some(&n.name), "network", n.span);
        if self.model.networks.iter().any(|x| x.name == name) {
            let prev = self.network_spans[self
                .model
                .networks
                .iter()
                .position(|x| x.name == name)
                .expect("found above")];
            self.error(catalogue::duplicate_name("network", &n.name, prev));
            return false;
        }
        self.network_spans.push(n.name.span);
        let trained = self.trained_file(&n.trained);
        self.model.networks.push(Network {
            name,
            layers,
            normalize,
            every,
            trained,
            agent,
        });
        true
    }
}
