//! Geometry generators: `particle`, `line`, `polyline`, `ring`, `rect`,
//! `disk` (and `box`, `sphere` in 3-D): particles placed by a rule.

use crate::syntax::ast::{self, Arg};
use crate::units::{Dimension, BOLTZMANN};

use super::build::{Builder, Scope};
use super::catalogue;
use crate::limit::MAX_PARTICLES;

use super::geometry::{self, Lattice};
use super::groups::Key;
use super::params::Stream;
use super::props::{keys, Props};
use super::value::Value;

/// Names a per-particle expression reads as the particle's coordinates.
const COORDINATES: &[&str] = &["x", "y", "z"];

impl<'a> Builder<'a> {
    pub(super) fn generator(&mut self, g: &'a ast::Generator, scope: &Scope) {
        let kind = g.kind.name.as_str();
        let schema = match kind {
            "particle" => keys::PARTICLE,
            "line" => keys::LINE,
            "polyline" => keys::POLYLINE,
            "ring" => keys::RING,
            "rect" => keys::RECT,
            _ => keys::DISK,
        };
        let mut p = Props::new(&g.body, kind, schema);
        if self.reserved_group_name(&g.name) {
            p.abandon();
            return;
        }
        let mut path = scope.prefix.clone();
        path.push(Key::Name(g.name.name.clone()));
        if self.groups.exists(&path) {
            self.error(catalogue::duplicate_generator(&g.name, &path));
            p.abandon();
            return;
        }
        let ty = p
            .require(self, "type", "NAME")
            .and_then(|t| self.prop_type(t));
        let velocity_prop = p.get(self, "velocity");
        let p_velocity = velocity_prop.and_then(|v| match v.args.as_slice() {
            [ast::Arg::Expr(e)] => Some(e),
            _ => None,
        });
        // `velocity thermal T` (the call `thermal(T)`, see dmp.pest): drawn
        // once the particles are placed.
        let thermal = p_velocity.and_then(|e| match &e.kind {
            ast::ExprKind::Call { name, args } if name.name == "thermal" => Some((e, args)),
            _ => None,
        });
        let mut temperature = None;
        let velocity = match (velocity_prop, thermal) {
            (Some(_), Some((e, args))) => {
                temperature = self.thermal_temperature(e, args, scope);
                temperature.map(|_| [0.0; 3])
            }
            // A field is checked at the origin here, then evaluated per particle.
            (Some(v), None) if p_velocity.is_some_and(|e| e.mentions(COORDINATES)) => {
                let at = self.at_point(scope, [0.0; 3]);
                self.prop_vector(v, Dimension::VELOCITY, &at)
            }
            (Some(v), None) => self.prop_vector(v, Dimension::VELOCITY, scope),
            (None, _) => Some([0.0; 3]),
        };
        let points = match kind {
            "particle" => p
                .require(self, "at", "(0 um, 0 um)")
                .and_then(|a| self.prop_vector(a, Dimension::LENGTH, scope))
                .map(|a| vec![a]),
            "line" => self.gen_line(&mut p, scope),
            "polyline" => self.gen_polyline(&mut p, scope),
            "ring" => self.gen_ring(&mut p, scope),
            "rect" | "disk" => self.gen_fill(&mut p, kind, scope),
            _ => unreachable!("the grammar admits only known generators"),
        };
        let overrides: Vec<_> = p.assignments();
        p.finish(self);
        let (Some(ty), Some(points), Some(velocity)) = (ty, points, velocity) else {
            self.poisoned.push(path);
            return;
        };
        if points.is_empty() {
            self.poisoned.push(path.clone());
            self.error(catalogue::generator_empty(&g.name));
            return;
        }
        if self.particles.len() + points.len() > MAX_PARTICLES {
            self.error(catalogue::too_many_particles(
                g.span,
                format!("the scene would hold more than {MAX_PARTICLES} particles"),
                "use a larger spacing or a smaller count",
            ));
            return;
        }
        let world: Vec<[f64; 3]> = points.iter().map(|&q| scope.transform.point(q)).collect();
        let vel = scope.transform.direction(velocity);
        let ids = self.add_particles(&path, ty, &world, vel);
        // A velocity that reads x, y, z is a field: evaluated per particle
        // at its position in the generator's own frame.
        if let Some(v) = p_velocity.filter(|v| thermal.is_none() && v.mentions(COORDINATES)) {
            for (k, &q) in points.iter().enumerate() {
                let at = self.at_point(scope, q);
                let Some(u) = self.eval_vector(v, Dimension::VELOCITY, &at) else {
                    break;
                };
                self.particles.velocity[ids[k] as usize] = scope.transform.direction(u);
            }
        }
        if let Some(t) = temperature {
            self.thermal_velocities(&path, ty, &ids, t);
        }
        if kind == "ring" {
            self.rings.insert(path.clone());
        }
        for a in overrides {
            let field = a.value.mentions(COORDINATES);
            let first = if field {
                self.at_point(scope, points[0])
            } else {
                scope.clone()
            };
            let Some((v, d)) = self.eval_any_scalar(&a.value, &first) else {
                continue;
            };
            let carried = self.types[ty as usize]
                .properties
                .iter()
                .find(|q| q.name == a.name.name)
                .map(|q| q.dimension);
            match carried {
                None => {
                    let tname = self.types[ty as usize].name.clone();
                    self.error(catalogue::property_not_carried(&a.name, &tname));
                }
                Some(dim) if dim != d => {
                    self.error(super::catalogue::wrong_dimension(a.value.span, dim, d, ""))
                }
                Some(_) => {
                    if let Some(col) = self
                        .particles
                        .properties
                        .iter_mut()
                        .find(|c| c.name == a.name.name)
                    {
                        for &i in &ids {
                            col.values[i as usize] = v;
                        }
                    }
                    if field {
                        let c = self
                            .particles
                            .properties
                            .iter()
                            .position(|c| c.name == a.name.name);
                        for (k, &q) in points.iter().enumerate().skip(1) {
                            let at = self.at_point(scope, q);
                            let Some(x) = self.eval_scalar(&a.value, d, &at) else {
                                break;
                            };
                            if let Some(c) = c {
                                self.particles.properties[c].values[ids[k] as usize] = x;
                            }
                        }
                    }
                }
            }
        }
    }

    pub(super) fn count_or_spacing(
        &mut self,
        p: &mut Props<'a>,
        length: Option<f64>,
        scope: &Scope,
    ) -> Option<(Option<usize>, Option<f64>)> {
        let count = p.get(self, "count");
        let spacing = p.get(self, "spacing");
        match (count, spacing) {
            (Some(c), Some(s)) if length.is_some() => {
                self.conflict(c, s);
                None
            }
            (c, s) => {
                let c = match c {
                    Some(c) => Some(self.prop_count(c, 1, MAX_PARTICLES as i64, scope)? as usize),
                    None => None,
                };
                let s = match s {
                    Some(s) => Some(self.prop_positive(s, Dimension::LENGTH, true, scope)?),
                    None => None,
                };
                if c.is_none() && s.is_none() {
                    self.error(catalogue::missing_one_of(
                        p.head(),
                        format!("this {} needs `count` or `spacing`", p.what),
                        "how many particles?",
                        "add `count 10` or `spacing 2 um`",
                    ));
                    return None;
                }
                Some((c, s))
            }
        }
    }

    pub(super) fn limit_count(&mut self, n: f64, p: &Props<'a>) -> Option<usize> {
        if n.is_nan() || n > MAX_PARTICLES as f64 {
            self.error(catalogue::too_many_particles(
                p.head(),
                format!(
                    "this {} would make more than {MAX_PARTICLES} particles",
                    p.what
                ),
                "use a larger spacing",
            ));
            return None;
        }
        Some(n as usize)
    }

    pub(super) fn gen_line(&mut self, p: &mut Props<'a>, scope: &Scope) -> Option<Vec<[f64; 3]>> {
        let from = p
            .require(self, "from", "(0 um, 0 um)")
            .and_then(|f| self.prop_vector(f, Dimension::LENGTH, scope));
        let to = p.get(self, "to");
        let dir = p.get(self, "direction");
        match (to, dir) {
            (Some(t), Some(d)) => {
                self.conflict(t, d);
                None
            }
            (Some(t), None) => {
                let to = self.prop_vector(t, Dimension::LENGTH, scope);
                let from = from?;
                let to = to?;
                let len = geometry::distance(from, to);
                let (count, spacing) = self.count_or_spacing(p, Some(len), scope)?;
                match (count, spacing) {
                    (Some(n), _) => Some(geometry::line_between(from, to, n)),
                    (None, Some(s)) => {
                        let n = self.limit_count(geometry::count_for_spacing(len, s), p)?;
                        let dir = if len > 0.0 {
                            [
                                (to[0] - from[0]) / len,
                                (to[1] - from[1]) / len,
                                (to[2] - from[2]) / len,
                            ]
                        } else {
                            [0.0; 3]
                        };
                        Some(geometry::line_along(from, dir, s, n))
                    }
                    (None, None) => None,
                }
            }
            (None, Some(d)) => {
                let dir = self.prop_vector(d, Dimension::NONE, scope);
                let (count, spacing) = self.count_or_spacing(p, None, scope)?;
                let (from, dir) = (from?, dir?);
                let norm = (dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]).sqrt();
                if norm == 0.0 {
                    self.error(catalogue::zero_vector(
                        d.span,
                        "the direction is zero",
                        "zero vector",
                        None,
                    ));
                    return None;
                }
                let unit = [dir[0] / norm, dir[1] / norm, dir[2] / norm];
                let (Some(n), Some(s)) = (count, spacing) else {
                    self.error(catalogue::missing_one_of(
                        p.head(),
                        "a line with a `direction` needs both `count` and `spacing`".into(),
                        "incomplete line",
                        "add `count 14` and `spacing 2 um`, or give `to` instead of `direction`",
                    ));
                    return None;
                };
                Some(geometry::line_along(from, unit, s, n))
            }
            (None, None) => {
                self.error(catalogue::missing_one_of(
                    p.head(),
                    "a line needs `to` or `direction`".into(),
                    "where does it go?",
                    "add `to (10 um, 0 um)` or `direction (1, 0)`",
                ));
                None
            }
        }
    }

    pub(super) fn gen_polyline(
        &mut self,
        p: &mut Props<'a>,
        scope: &Scope,
    ) -> Option<Vec<[f64; 3]>> {
        let points = p.require(self, "points", "(0 um, 0 um), (10 um, 0 um)");
        let spacing = p
            .require(self, "spacing", "1 um")
            .and_then(|s| self.prop_positive(s, Dimension::LENGTH, true, scope));
        let closed = p
            .get(self, "closed")
            .and_then(|c| self.prop_flag(c, scope))
            .unwrap_or(false);
        let points = points?;
        let mut verts = Vec::new();
        for a in &points.args {
            match a {
                Arg::Expr(e) => verts.push(self.eval_vector(e, Dimension::LENGTH, scope)?),
                Arg::Range(_, _, s) => {
                    self.error(catalogue::range_given(*s, "points", "vectors"));
                    return None;
                }
            }
        }
        if verts.len() < 2 {
            self.error(catalogue::polyline_too_short(points.span));
            return None;
        }
        let spacing = spacing?;
        let total: f64 = verts
            .windows(2)
            .map(|w| geometry::distance(w[0], w[1]))
            .sum();
        self.limit_count(total / spacing + 2.0, p)?;
        Some(geometry::polyline(&verts, spacing, closed))
    }

    pub(super) fn gen_ring(&mut self, p: &mut Props<'a>, scope: &Scope) -> Option<Vec<[f64; 3]>> {
        let center = match p.get(self, "center") {
            Some(c) => self.prop_vector(c, Dimension::LENGTH, scope),
            None => Some([0.0; 3]),
        };
        let radius = self.radius_or_diameter(p, scope);
        let phase = match p.get(self, "phase") {
            Some(a) => self.prop_scalar(a, Dimension::NONE, scope),
            None => Some(0.0),
        };
        let (count, spacing) = self.count_or_spacing(p, Some(0.0), scope)?;
        let (center, r, phase) = (center?, radius?, phase?);
        let n = match (count, spacing) {
            (Some(n), _) => n,
            (None, Some(s)) => self.limit_count((std::f64::consts::TAU * r / s).round(), p)?,
            (None, None) => return None,
        };
        if n < 3 {
            self.error(catalogue::ring_too_small(p.head(), n));
            return None;
        }
        Some(geometry::ring(center, r, n, phase))
    }

    /// A scope in which `x`, `y`, `z` are the coordinates of point `q`, m.
    pub(super) fn at_point(&self, scope: &Scope, q: [f64; 3]) -> Scope {
        let mut vars = std::collections::HashMap::new();
        for (name, x) in COORDINATES.iter().zip(q) {
            vars.insert(name.to_string(), Value::Scalar(x, Dimension::LENGTH));
        }
        std::rc::Rc::new(super::build::Frame {
            vars,
            parent: Some(scope.clone()),
            prefix: scope.prefix.clone(),
            transform: scope.transform,
            placing: scope.placing.clone(),
        })
    }

    pub(super) fn radius_or_diameter(&mut self, p: &mut Props<'a>, scope: &Scope) -> Option<f64> {
        let r = p.get(self, "radius");
        let d = p.get(self, "diameter");
        match (r, d) {
            (Some(r), Some(d)) => {
                self.conflict(r, d);
                None
            }
            (Some(r), None) => self.prop_positive(r, Dimension::LENGTH, true, scope),
            (None, Some(d)) => self
                .prop_positive(d, Dimension::LENGTH, true, scope)
                .map(|d| d / 2.0),
            (None, None) => {
                self.error(catalogue::missing_one_of(
                    p.head(),
                    format!("this {} needs `diameter` or `radius`", p.what),
                    "how large?",
                    "add `diameter 30 um`",
                ));
                None
            }
        }
    }

    pub(super) fn gen_fill(
        &mut self,
        p: &mut Props<'a>,
        kind: &str,
        scope: &Scope,
    ) -> Option<Vec<[f64; 3]>> {
        let spacing = p
            .require(self, "spacing", "1 um")
            .and_then(|s| self.prop_positive(s, Dimension::LENGTH, true, scope));
        let lattice = match p.get(self, "lattice") {
            Some(l) => match self.prop_keyword(l, &["square", "hex"])? {
                "hex" if self.dim == 3 => {
                    self.error(catalogue::wrong_dimensionality(
                        l.span,
                        "the hex lattice is 2-D only",
                        "hex in 3-D",
                        "use `lattice square`",
                    ));
                    return None;
                }
                "hex" => Lattice::Hex,
                _ => Lattice::Square,
            },
            None => Lattice::Square,
        };
        let dim = self.dim;
        if kind == "rect" {
            let from = p
                .require(self, "from", "(0 um, 0 um)")
                .and_then(|f| self.prop_vector(f, Dimension::LENGTH, scope));
            let to = p
                .require(self, "to", "(10 um, 10 um)")
                .and_then(|t| self.prop_vector(t, Dimension::LENGTH, scope));
            let (from, to, s) = (from?, to?, spacing?);
            let lo = [from[0].min(to[0]), from[1].min(to[1]), from[2].min(to[2])];
            let hi = [from[0].max(to[0]), from[1].max(to[1]), from[2].max(to[2])];
            let pts = geometry::fill(lo, hi, s, lattice, dim, MAX_PARTICLES, |_| true);
            self.filled(pts, p)
        } else {
            let center = match p.get(self, "center") {
                Some(c) => self.prop_vector(c, Dimension::LENGTH, scope),
                None => Some([0.0; 3]),
            };
            let r = self.radius_or_diameter(p, scope);
            let (c, r, s) = (center?, r?, spacing?);
            let lo = [c[0] - r, c[1] - r, if dim == 3 { c[2] - r } else { c[2] }];
            let hi = [c[0] + r, c[1] + r, if dim == 3 { c[2] + r } else { c[2] }];
            let tol = 1e-9 * s;
            let pts = geometry::fill(lo, hi, s, lattice, dim, MAX_PARTICLES, |q| {
                geometry::distance(q, c) <= r + tol
            });
            self.filled(pts, p)
        }
    }

    pub(super) fn filled(
        &mut self,
        pts: Option<Vec<[f64; 3]>>,
        p: &Props<'a>,
    ) -> Option<Vec<[f64; 3]>> {
        match pts {
            Some(v) => Some(v),
            None => {
                self.limit_count(f64::INFINITY, p);
                None
            }
        }
    }
}

impl Builder<'_> {
    /// The temperature of `velocity thermal T`: one value, a temperature,
    /// not negative.
    fn thermal_temperature(
        &mut self,
        e: &ast::Expr,
        args: &[ast::CallArg],
        scope: &Scope,
    ) -> Option<f64> {
        let [ast::CallArg { name: None, value }] = args else {
            let found = match args.len() {
                0 => "nothing".to_string(),
                1 => "a named argument".to_string(),
                n => format!("{n} values"),
            };
            self.error(catalogue::thermal_form(e.span, &found));
            return None;
        };
        let (t, d) = self.eval_any_scalar(value, scope)?;
        if d != Dimension::TEMPERATURE {
            self.error(catalogue::wrong_dimension(
                value.span,
                Dimension::TEMPERATURE,
                d,
                "`velocity thermal` takes the temperature of the velocities: `velocity thermal 300 K`",
            ));
            return None;
        }
        if t < 0.0 {
            let shown = super::readers::show(t, d);
            self.error(catalogue::not_positive(
                value.span,
                "velocity thermal",
                false,
                &shown,
            ));
            return None;
        }
        Some(t)
    }

    /// Maxwell–Boltzmann velocities at temperature `t` (K) for the
    /// particles `ids` of type `ty`, just placed at `path`: each component
    /// normal with variance k_B T / m, then the mass-weighted mean
    /// subtracted so that they carry no momentum. The draws come from the
    /// stream of (seed, run index, `velocity thermal PATH`): the same for a
    /// run whatever else the scene holds; a nominal build draws as run 0,
    /// as the Langevin noise does. Frozen particles stay at rest.
    fn thermal_velocities(&mut self, path: &[Key], ty: u32, ids: &[u32], t: f64) {
        let (mass, frozen) = (self.types[ty as usize].mass, self.types[ty as usize].frozen);
        if frozen || mass <= 0.0 || ids.is_empty() {
            return;
        }
        let run = self.model.realization.run_index.unwrap_or(0);
        let name = format!("velocity thermal {}", super::groups::PathDisplay(path));
        let mut draws = Stream::new(self.params.seed, run, &name);
        let sd = (BOLTZMANN * t / mass).sqrt();
        let (mut momentum, mut total) = ([0.0; 3], 0.0);
        for &i in ids {
            let mut v = [0.0; 3];
            for (c, x) in v.iter_mut().enumerate().take(self.dim) {
                *x = sd * draws.normal();
                momentum[c] += mass * *x;
            }
            total += mass;
            self.particles.velocity[i as usize] = v;
        }
        let mean = momentum.map(|p| p / total);
        for &i in ids {
            let v = &mut self.particles.velocity[i as usize];
            for c in 0..3 {
                v[c] -= mean[c];
            }
        }
    }
}
