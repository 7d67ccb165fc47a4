//! The scene block and particle types.

use crate::diagnostics::did_you_mean;
use crate::syntax::ast::{self, Arg, Property};
use crate::units::Dimension;

use super::build::{Builder, Scope};
use super::catalogue;
use crate::limit::MAX_STEPS;

use super::props::{keys, Props};
use super::types::*;

impl<'a> Builder<'a> {
    pub(super) fn scene(&mut self, s: &'a ast::Named, scope: &Scope) {
        let mut p = Props::new(&s.body, "scene", keys::SCENE);
        let scene = &mut self.model.scene;
        scene.name = s.name.name.clone();
        // The seed comes first: parameters drawn while reading the rest use it.
        if let Some(s) = p.get(self, "seed") {
            if let Some(n) = self.prop_count(s, 0, i64::MAX, scope) {
                self.model.scene.seed = n as u64;
            }
        }
        self.params.seed = self.model.realization.seed.unwrap_or(self.model.scene.seed);
        let dim = match p.require(self, "dimension", "2") {
            Some(d) => self.prop_count(d, 2, 3, scope).unwrap_or(2) as usize,
            None => 2,
        };
        self.dim = dim;
        self.model.scene.dimension = dim;

        let mut axes = Vec::new();
        for (i, key) in ["x", "y", "z"].into_iter().enumerate().take(dim) {
            let axis = match p.get(self, key) {
                Some(prop) => self.axis(prop, scope),
                None => None,
            };
            axes.push(axis.unwrap_or(Axis {
                lo: f64::NEG_INFINITY,
                hi: f64::INFINITY,
                boundary: Boundary::Open,
            }));
            let _ = i;
        }
        if dim == 2 {
            if let Some(z) = p.get(self, "z") {
                self.error(catalogue::no_z_axis(
                    z.key.span,
                    "remove it, or set `dimension 3`",
                ));
            }
        }
        self.model.scene.axes = axes;

        let dt = p
            .require(self, "timestep", "1 us")
            .and_then(|t| self.prop_positive(t, Dimension::TIME, true, scope));
        let duration = p.get(self, "duration");
        let steps = p.get(self, "steps");
        let n_steps = match (duration, steps) {
            (Some(d), Some(s)) => {
                self.conflict(d, s);
                None
            }
            (Some(d), None) => {
                let t = self.prop_positive(d, Dimension::TIME, true, scope);
                match (t, dt) {
                    (Some(t), Some(dt)) => {
                        let n = (t / dt).round().max(1.0);
                        if n > MAX_STEPS as f64 {
                            self.error(catalogue::too_many_steps(
                                d.span,
                                &format!("{n:e}"),
                                &format!("{MAX_STEPS:e}"),
                            ));
                            None
                        } else {
                            Some(n as u64)
                        }
                    }
                    _ => None,
                }
            }
            (None, Some(s)) => self.prop_count(s, 0, i64::MAX, scope).map(|n| n as u64),
            (None, None) => Some(0),
        };
        let n_steps = match n_steps {
            Some(n) if n > MAX_STEPS => {
                let at = duration.or(steps).map_or(p.head(), |q| q.span);
                self.error(catalogue::too_many_steps(
                    at,
                    &n.to_string(),
                    &MAX_STEPS.to_string(),
                ));
                None
            }
            n => n,
        };
        self.model.scene.timestep = dt.unwrap_or(1.0);
        self.model.scene.steps = n_steps.unwrap_or(0);

        self.model.scene.integrator = match p.get(self, "integrator") {
            Some(i) => match self.prop_keyword(i, &["verlet", "overdamped"]) {
                Some("overdamped") => Integrator::Overdamped,
                _ => Integrator::Verlet,
            },
            None => Integrator::Verlet,
        };
        self.model.scene.output = match p.get(self, "output") {
            Some(o) => self.prop_string(o, scope).unwrap_or_default(),
            None => format!("out/{}", s.name.name),
        };
        self.model.scene.trajectory_every = match p.get(self, "trajectory") {
            Some(t) => {
                let every = self.prop_positive(t, Dimension::TIME, true, scope);
                every.map(|e| (e / self.model.scene.timestep).round().max(1.0) as u64)
            }
            None => None,
        };
        if let Some(f) = p.get(self, "trajectory_format") {
            let words = self.prop_keywords(f, &["xyz", "dump", "vtu"]);
            self.model.scene.trajectory_formats = words
                .into_iter()
                .map(|w| match w {
                    "dump" => TrajectoryFormat::Dump,
                    "vtu" => TrajectoryFormat::Vtu,
                    _ => TrajectoryFormat::Xyz,
                })
                .collect();
        }
        if let Some(f) = p.get(self, "signal_format") {
            let words = self.prop_keywords(f, &["csv", "npy"]);
            self.model.scene.signal_formats = words
                .into_iter()
                .map(|w| match w {
                    "npy" => SignalFormat::Npy,
                    _ => SignalFormat::Csv,
                })
                .collect();
        }
        self.model.scene.skin = match p.get(self, "skin") {
            Some(k) => self
                .prop_positive(k, Dimension::LENGTH, true, scope)
                .unwrap_or(0.0),
            None => 0.0,
        };
        if let Some(m) = p.get(self, "max_stretch") {
            if let Some(x) = self.prop_positive(m, Dimension::NONE, true, scope) {
                self.model.scene.max_stretch = x;
            }
        }
        p.finish(self);
    }

    /// A list of bare words out of `choices`, `xyz, dump`: each once, in
    /// the order written; a word that is not a choice is reported and left out.
    fn prop_keywords(&mut self, prop: &'a Property, choices: &[&'static str]) -> Vec<&'static str> {
        let mut words: Vec<&'static str> = Vec::new();
        for arg in &prop.args {
            match arg {
                Arg::Expr(e) => {
                    if let Some(w) = self.keyword(e, &prop.key.name, choices) {
                        if !words.contains(&w) {
                            words.push(w);
                        }
                    }
                }
                Arg::Range(_, _, s) => {
                    self.error(catalogue::range_given(
                        *s,
                        &prop.key.name,
                        "a list of formats",
                    ));
                }
            }
        }
        words
    }

    /// `x -10 um .. 270 um, periodic`.
    fn axis(&mut self, prop: &'a Property, scope: &Scope) -> Option<Axis> {
        let (range, boundary) = match prop.args.as_slice() {
            [Arg::Range(a, b, s)] => ((a, b, *s), None),
            [Arg::Range(a, b, s), Arg::Expr(k)] => ((a, b, *s), Some(k)),
            _ => {
                self.error(catalogue::axis_form(prop.span, &prop.key.name));
                return None;
            }
        };
        let lo = self.eval_scalar(range.0, Dimension::LENGTH, scope);
        let hi = self.eval_scalar(range.1, Dimension::LENGTH, scope);
        let boundary = match boundary {
            Some(k) => match self.keyword(k, "boundary", &["periodic", "reflect", "open"])? {
                "periodic" => Boundary::Periodic,
                "reflect" => Boundary::Reflect,
                _ => Boundary::Open,
            },
            None => Boundary::Open,
        };
        let (lo, hi) = (lo?, hi?);
        if hi <= lo {
            self.error(catalogue::empty_axis(range.2, &prop.key.name));
            return None;
        }
        Some(Axis { lo, hi, boundary })
    }

    pub(super) fn declare_type(&mut self, t: &'a ast::TypeDecl, scope: &Scope) {
        if let Some(&i) = self.type_index.get(&t.name.name) {
            let prev = self.type_spans[i as usize];
            self.error(super::catalogue::duplicate_name("type", &t.name, prev));
            return;
        }
        let mut p = Props::new(&t.body, format!("type `{}`", t.name.name), keys::TYPE);
        let neuron = p
            .get(self, "neuron")
            .and_then(|f| self.prop_flag(f, scope))
            .unwrap_or(false);
        let mass = match p.get(self, "mass") {
            Some(m) => self
                .prop_positive(m, Dimension::MASS, true, scope)
                .unwrap_or(1.0),
            None if neuron => 0.0,
            None => {
                self.error(catalogue::type_without_mass(&t.name));
                1.0
            }
        };
        let radius = p
            .get(self, "radius")
            .and_then(|r| self.prop_positive(r, Dimension::LENGTH, false, scope))
            .unwrap_or(0.0);
        let frozen = p
            .get(self, "frozen")
            .and_then(|f| self.prop_flag(f, scope))
            .unwrap_or(false);
        let mut properties = Vec::new();
        for a in p.assignments() {
            if properties
                .iter()
                .any(|q: &PropertyDecl| q.name == a.name.name)
            {
                self.error(catalogue::duplicate_type_property(&a.name));
                continue;
            }
            if let Some((v, d)) = self.eval_any_scalar(&a.value, scope) {
                properties.push(PropertyDecl {
                    name: a.name.name.clone(),
                    dimension: d,
                    default: v,
                });
            }
        }
        p.finish(self);
        // Every property any type carries gets a column.
        for q in &properties {
            match self.particles.properties.iter().find(|c| c.name == q.name) {
                Some(c) if c.dimension != q.dimension => {
                    let span = t.name.span;
                    let (cd, qd) = (c.dimension, q.dimension);
                    self.error(super::catalogue::wrong_dimension(
                        span,
                        cd,
                        qd,
                        &format!("property `{}` has one dimension in every type", q.name),
                    ));
                }
                Some(_) => {}
                None => self.particles.properties.push(PropertyColumn {
                    name: q.name.clone(),
                    dimension: q.dimension,
                    values: vec![],
                }),
            }
        }
        self.type_index
            .insert(t.name.name.clone(), self.types.len() as u32);
        self.type_spans.push(t.name.span);
        self.types.push(ParticleType {
            name: t.name.name.clone(),
            mass,
            radius,
            frozen,
            neuron,
            properties,
        });
    }

    /// Resolve a `type NAME` property.
    pub(super) fn prop_type(&mut self, p: &Property) -> Option<u32> {
        let e = self.one_arg(p)?;
        let name = match &e.kind {
            ast::ExprKind::Path(path) => path.as_name(),
            _ => None,
        };
        let Some(name) = name else {
            self.error(catalogue::not_a_type_name(e.span));
            return None;
        };
        match self.type_index.get(&name.name) {
            Some(&i) => Some(i),
            None => {
                let names: Vec<&str> = self.type_index.keys().map(|s| s.as_str()).collect();
                let help = did_you_mean(&name.name, names.iter().copied(), || {
                    "declare it with `type NAME { mass … }`".into()
                });
                self.error(catalogue::unknown_type(name.span, &name.name, help));
                None
            }
        }
    }
}
