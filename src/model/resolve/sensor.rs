//! `sensor`: recorders, and references to them.

use crate::diagnostics::did_you_mean;
use crate::syntax::ast::{self, ExprKind};
use crate::units::Dimension;

use super::super::build::{Builder, Scope};
use super::super::catalogue::{self, empty_group};
use super::super::props::{keys, Props};
use super::super::types::*;
use super::*;

impl<'a> Builder<'a> {
    pub(in crate::model) fn sensor(&mut self, s: &'a ast::Named, scope: &Scope) {
        self.declared_sensors.insert(qualified(scope, &s.name.name));
        let mut p = Props::new(&s.body, "sensor", keys::SENSOR);
        let quantity = p.require(self, "record", "tether_force").and_then(|q| {
            let e = self.one_arg(q)?;
            let word = match &e.kind {
                ExprKind::Path(path) => path.as_name().map(|n| n.name.clone()),
                _ => None,
            };
            if let Some(q) = word.as_deref().and_then(Quantity::find) {
                return Some(SensorQuantity::Builtin(q));
            }
            if let Some(q) = word.as_deref().and_then(Collective::find) {
                return Some(SensorQuantity::Collective(q));
            }
            match word.as_deref() {
                Some(w) if self.particles.properties.iter().any(|c| c.name == w) => {
                    Some(SensorQuantity::Property(w.to_string()))
                }
                Some(w) if self.model.fields.iter().any(|f| f.name == w) => {
                    Some(SensorQuantity::Field(w.to_string()))
                }
                _ => {
                    let mut names: Vec<String> = Quantity::names()
                        .chain(Collective::names())
                        .map(String::from)
                        .collect();
                    names.extend(self.particles.properties.iter().map(|c| c.name.clone()));
                    names.extend(self.model.fields.iter().map(|f| f.name.clone()));
                    let w = word.unwrap_or_default();
                    // What other codes call them (LAMMPS's thermo keywords).
                    let alias = match w.as_str() {
                        "temperature" | "temp" | "T" => Some("kinetic_temperature"),
                        "pe" | "epair" | "energy" => Some("potential_energy"),
                        "ke" => Some("kinetic_energy"),
                        "etotal" | "total" => Some("total_energy"),
                        "press" | "P" => Some("pressure"),
                        "end_to_end" | "separation" => Some("distance"),
                        _ => None,
                    };
                    let help = match alias {
                        Some(a) => format!("did you mean `{a}`?"),
                        None => did_you_mean(&w, names.iter().map(|s| s.as_str()), || {
                            format!("a sensor records one of {}", names.join(", "))
                        }),
                    };
                    self.error(catalogue::unknown_name(
                        e.span,
                        "quantity",
                        &w,
                        "cannot record this",
                        help,
                    ));
                    None
                }
            }
        });
        // The keys a collective quantity's operands take instead of `of`;
        // an unknown quantity (already reported) reads `of` as before.
        let operands = quantity
            .as_ref()
            .and_then(SensorQuantity::collective)
            .map(Collective::operands);
        let name = quantity.as_ref().map_or("", |q| q.name()).to_string();
        let of = match operands {
            None | Some(Operands::Of) => p
                .require(self, "of", "GROUP")
                .and_then(|o| self.chain(o, scope))
                .map(dedupe),
            Some(o) => {
                self.not_for(&mut p, "of", &name, o);
                Some(Vec::new())
            }
        };
        let (from, to) = if operands == Some(Operands::FromTo) {
            let mut side = |key: &'static str, example: &str| {
                p.require(self, key, example)
                    .and_then(|o| self.chain(o, scope))
                    .map(dedupe)
            };
            (side("from", "chain[0]"), side("to", "chain[-1]"))
        } else {
            if let Some(o) = operands {
                self.not_for(&mut p, "from", &name, o);
                self.not_for(&mut p, "to", &name, o);
            } else if quantity.is_some() {
                self.not_for_particles(&mut p, &["from", "to"], &name);
            }
            (Some(Vec::new()), Some(Vec::new()))
        };
        let interactions = if operands == Some(Operands::Interactions) {
            match p.get(self, "interactions") {
                Some(list) => self.energy_interactions(list, scope),
                None => self.every_energy_interaction(s.name.span, &name),
            }
        } else {
            if let Some(o) = operands {
                self.not_for(&mut p, "interactions", &name, o);
            } else if quantity.is_some() {
                self.not_for_particles(&mut p, &["interactions"], &name);
            }
            Some(Vec::new())
        };
        let thickness = match (operands, p.get(self, "thickness")) {
            (_, None) => Some(None),
            // The quantity is unknown (and reported).
            (None, Some(_)) if quantity.is_none() => None,
            (Some(Operands::Box), Some(t)) if self.dim == 2 => self
                .prop_positive(t, Dimension::LENGTH, true, scope)
                .map(Some),
            (_, Some(t)) => {
                let help = if operands == Some(Operands::Box) {
                    format!("remove it: a 3-D box has a volume, and `{name}` is per volume")
                } else {
                    "remove it: `thickness` is the slab of a 2-D `pressure`".to_string()
                };
                self.error(catalogue::sensor_key_not_for(
                    t.key.span,
                    "thickness",
                    &name,
                    help,
                ));
                None
            }
        };
        let every = p
            .require(self, "every", "10 ms")
            .and_then(|e| self.prop_positive(e, Dimension::TIME, true, scope));
        let frames = match p.get(self, "frames") {
            Some(f) => self
                .prop_count(f, 1, 100_000_000, scope)
                .map(|n| Some(n as u64)),
            None => Some(None),
        };
        let start = match p.get(self, "start") {
            Some(t) => self.prop_positive(t, Dimension::TIME, false, scope),
            None => Some(0.0),
        };
        let vector = quantity.as_ref().is_some_and(SensorQuantity::vector);
        let component = match p.get(self, "component") {
            Some(c) if vector => match self.prop_keyword(c, &["x", "y", "z", "magnitude", "all"]) {
                Some("x") => Some(SensorComponent::X),
                Some("y") => Some(SensorComponent::Y),
                Some("z") if self.dim == 3 => Some(SensorComponent::Z),
                Some("z") => {
                    self.error(catalogue::no_z_component(c.span));
                    None
                }
                Some("all") => Some(SensorComponent::All),
                Some(_) => Some(SensorComponent::Magnitude),
                None => None,
            },
            Some(c) => {
                self.error(catalogue::scalar_has_no_components(c.span));
                None
            }
            None => Some(if vector {
                SensorComponent::Magnitude
            } else {
                SensorComponent::X
            }),
        };
        let single = operands.is_some_and(|o| o != Operands::Interactions);
        let reduce = match p.get(self, "reduce") {
            Some(r) if single => {
                let help = format!(
                    "remove it: `{name}` is one value of {} already",
                    match operands {
                        Some(Operands::Of) => "its selection",
                        Some(Operands::FromTo) => "its two selections",
                        Some(Operands::Box) => "the box",
                        _ => "the system",
                    }
                );
                self.error(catalogue::sensor_key_not_for(
                    r.key.span, "reduce", &name, help,
                ));
                None
            }
            Some(r) => match self.prop_keyword(r, &["none", "sum", "mean", "max", "min"]) {
                Some("sum") => Some(Reduce::Sum),
                Some("mean") => Some(Reduce::Mean),
                Some("max") => Some(Reduce::Max),
                Some("min") => Some(Reduce::Min),
                Some(_) => Some(Reduce::None),
                None => None,
            },
            None => Some(Reduce::None),
        };
        let sample = match p.get(self, "sample") {
            Some(x) => match self.prop_keyword(x, &["instant", "mean"]) {
                Some("mean") => Some(Sampling::Mean),
                Some(_) => Some(Sampling::Instant),
                None => None,
            },
            None => Some(Sampling::Instant),
        };
        p.finish(self);
        let (
            Some(quantity),
            Some(of),
            Some(from),
            Some(to),
            Some(interactions),
            Some(thickness),
            Some(every),
            Some(frames),
            Some(start),
            Some(component),
            Some(reduce),
            Some(sample),
        ) = (
            quantity,
            of,
            from,
            to,
            interactions,
            thickness,
            every,
            frames,
            start,
            component,
            reduce,
            sample,
        )
        else {
            return;
        };
        let empty = match operands {
            None | Some(Operands::Of) => of.is_empty(),
            Some(Operands::FromTo) => from.is_empty() || to.is_empty(),
            _ => false,
        };
        if empty {
            self.error(empty_group(s.name.span, "this sensor reads an empty group"));
            return;
        }
        if let Some(q) = quantity.collective() {
            if !self.collective_applies(q, &s.name, &of) {
                return;
            }
        }
        let per = if component == SensorComponent::All {
            self.dim
        } else {
            1
        };
        let members = match operands {
            None => of.len(),
            Some(Operands::Interactions) => interactions.len(),
            Some(_) => 1,
        };
        let channels = per * if reduce == Reduce::None { members } else { 1 };
        let dt = self.model.scene.timestep;
        let every_steps = (every / dt).round().max(1.0) as u64;
        // What is recorded: a whole number of steps.
        let every = every_steps as f64 * dt;
        if let SensorQuantity::Property(name) = &quantity {
            let carries = |t: &ParticleType| t.properties.iter().any(|q| &q.name == name);
            if let Some(&i) = of
                .iter()
                .find(|&&i| !carries(&self.types[self.particles.kind[i as usize] as usize]))
            {
                let tname = self.types[self.particles.kind[i as usize] as usize]
                    .name
                    .clone();
                self.error(catalogue::sensor_property_not_carried(
                    s.name.span,
                    &s.name.name,
                    name,
                    &tname,
                ));
                return;
            }
        }
        let dimension = match &quantity {
            SensorQuantity::Builtin(q) => q.dimension(),
            SensorQuantity::Collective(q) => q.dimension(self.dim, thickness.is_some()),
            SensorQuantity::Property(n) => self
                .particles
                .properties
                .iter()
                .find(|c| &c.name == n)
                .map_or(Dimension::NONE, |c| c.dimension),
            SensorQuantity::Field(n) => self
                .model
                .fields
                .iter()
                .find(|f| &f.name == n)
                .map_or(Dimension::NONE, |f| f.dimension),
        };
        let (name, _) = self.name_of(scope, Some(&s.name), "sensor", s.span);
        if self.model.sensors.iter().any(|x| x.name == name) {
            self.error(catalogue::defined_twice(s.name.span, "sensor", &name));
            return;
        }
        self.model.sensors.push(Sensor {
            name,
            quantity,
            component,
            reduce,
            sample,
            of,
            from,
            to,
            interactions,
            thickness,
            start,
            every,
            every_steps,
            frames,
            channels,
            dimension,
        });
    }

    /// The sensors a `from` lists, in order.
    pub(in crate::model) fn sensor_refs(
        &mut self,
        f: &ast::Property,
        scope: &Scope,
    ) -> Option<Vec<u32>> {
        let mut out = Vec::with_capacity(f.args.len());
        let mut ok = true;
        for a in &f.args {
            match a {
                ast::Arg::Expr(e) => match self.sensor_named(e, &f.key.name, scope) {
                    Some(k) => out.push(k),
                    None => ok = false,
                },
                ast::Arg::Range(_, _, span) => {
                    self.error(catalogue::not_a_sensor_name(*span, &f.key.name));
                    ok = false;
                }
            }
        }
        if out.is_empty() && ok {
            self.error(catalogue::not_a_sensor_name(f.span, &f.key.name));
            return None;
        }
        ok.then_some(out)
    }

    pub(in crate::model) fn sensor_ref(&mut self, f: &ast::Property, scope: &Scope) -> Option<u32> {
        let e = self.one_arg(f)?;
        self.sensor_named(e, &f.key.name, scope)
    }

    /// The sensor an expression names.
    fn sensor_named(&mut self, e: &ast::Expr, key: &str, scope: &Scope) -> Option<u32> {
        let name = match &e.kind {
            ExprKind::Path(p) => Some(super::super::params::source_text(self.sources, p.span)),
            _ => None,
        };
        let Some(name) = name else {
            self.error(catalogue::not_a_sensor_name(e.span, key));
            return None;
        };
        let local = qualified(scope, &name);
        let found = self
            .model
            .sensors
            .iter()
            .position(|s| s.name == local)
            .or_else(|| self.model.sensors.iter().position(|s| s.name == name));
        match found {
            Some(i) => Some(i as u32),
            None => {
                let names: Vec<&str> = self.model.sensors.iter().map(|s| s.name.as_str()).collect();
                let help = did_you_mean(&name, names.iter().copied(), || {
                    "declare it with `sensor NAME { record …; of …; every …; frames … }`".into()
                });
                self.error(catalogue::unknown_sensor(e.span, &name, help));
                None
            }
        }
    }
}
