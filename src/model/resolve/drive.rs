//! `drive`: a parameter of named interactions set during the run from the
//! time, neurons and sensors, its value compiled into a live expression
//! whose dimension is checked against the parameter's.

use crate::diagnostics::did_you_mean;
use crate::potentials::angle::Angle;
use crate::potentials::bond::{self, Bond};
use crate::potentials::dihedral::Dihedral;
use crate::potentials::fixes::Fix;
use crate::potentials::pair::Pair;
use crate::potentials::{Entry, Param};
use crate::syntax::ast::{self, BinOp, Expr, ExprKind};
use crate::units::Dimension;

use super::super::build::{Builder, Scope};
use super::super::catalogue;
use super::super::eval::CONSTANTS;
use super::super::types::*;

/// The functions a live expression may call.
const LIVE_FUNCTIONS: &str =
    "sqrt, abs, sin, cos, tan, exp, ln, log10, floor, ceil, round, tanh, step, min, max, atan2";

/// Why each kind of interaction outside the registries cannot be driven.
fn registry_params(kind: InteractionKind, style: &str) -> Result<&'static [Param], &'static str> {
    let found =
        match kind {
            InteractionKind::Bond if style == bond::RIGID => return Err(
                "a rigid bond is a constraint, not a potential: drive a `bond harmonic` instead",
            ),
            InteractionKind::Bond => Entry::find(Bond::REGISTRY, style).map(|e| e.params),
            InteractionKind::Angle => Entry::find(Angle::REGISTRY, style).map(|e| e.params),
            InteractionKind::Dihedral => Entry::find(Dihedral::REGISTRY, style).map(|e| e.params),
            InteractionKind::Pair => Entry::find(Pair::REGISTRY, style).map(|e| e.params),
            InteractionKind::Fix => Entry::find(Fix::REGISTRY, style).map(|e| e.params),
        };
    found.ok_or(match kind {
        InteractionKind::Pair => {
            "a particle method's parameters are compiled into its kernel: drive a central pair potential or a fix"
        }
        _ => "`freeze`, `langevin` and `hold` are phases of the step, not forces with parameters",
    })
}

impl<'a> Builder<'a> {
    pub(in crate::model) fn drive(&mut self, d: &'a ast::Drive, scope: &Scope) {
        let t = &d.target;
        let (Some(ast::Segment::Field(key)), Some(rest)) = (
            t.segments.last(),
            t.segments.get(..t.segments.len().saturating_sub(1)),
        ) else {
            self.error(catalogue::drive_without_key(t.span));
            return;
        };
        let path_span = crate::syntax::Span {
            end: key.span.start.saturating_sub(1).max(t.span.start),
            ..t.span
        };
        let Some(targets) = self.interactions_at(&t.head, rest, path_span, "drive", scope) else {
            return;
        };
        // Every interaction named must have the key, with one declaration.
        let mut declared: Option<(u32, Param)> = None;
        for &id in &targets {
            let it = &self.model.interactions[id as usize];
            let what = format!("{} {}", kind_word(it.kind), it.style);
            let name = it.name.clone();
            let params = match registry_params(it.kind, &it.style) {
                Ok(p) => p,
                Err(why) => {
                    self.error(catalogue::not_drivable(path_span, &name, &what, why));
                    return;
                }
            };
            let Some(k) = params.iter().position(|p| p.key == key.name) else {
                let keys: Vec<&str> = params.iter().map(|p| p.key).collect();
                let help = did_you_mean(&key.name, keys.iter().copied(), || {
                    if keys.is_empty() {
                        "it has no parameters".into()
                    } else {
                        format!("its parameters are {}", keys.join(", "))
                    }
                });
                self.error(catalogue::drive_unknown_key(
                    key.span, &key.name, &name, &what, help,
                ));
                return;
            };
            match declared {
                Some((_, p))
                    if p.dimension != params[k].dimension || p.vector != params[k].vector =>
                {
                    self.error(catalogue::not_drivable(
                        path_span,
                        &name,
                        &what,
                        "the interactions a drive names must give its key one dimension: drive them one by one",
                    ));
                    return;
                }
                Some(_) => {}
                None => declared = Some((k as u32, params[k])),
            }
        }
        let Some((k, param)) = declared else {
            return;
        };
        let dim = self.model.scene.dimension;
        let why = format!(
            "`{}` takes {}, e.g. `{}`",
            key.name, param.dimension, param.example
        );
        let value = match (&d.value.kind, param.vector) {
            (ExprKind::Vector(items), true) if items.len() == dim || items.len() == 3 => {
                let mut comps = Vec::with_capacity(3);
                for it in items {
                    comps.push(self.live_of(it, param.dimension, &why, scope));
                }
                let comps: Option<Vec<LiveExpr>> = comps.into_iter().collect();
                let Some(mut comps) = comps else {
                    return;
                };
                comps.resize(3, LiveExpr::constant(0.0));
                // Sensors record in the scene's frame, so a vector made
                // from their readings is already in it: turning it with the
                // component would turn it twice.
                if comps.iter().any(|e| e.reads_sensors()) {
                    comps
                } else {
                    turned(&comps, &scope.transform)
                }
            }
            (_, true) => {
                self.error(catalogue::drive_shape(d.value.span, &key.name, true, dim));
                return;
            }
            (ExprKind::Vector(_), false) => {
                self.error(catalogue::drive_shape(d.value.span, &key.name, false, dim));
                return;
            }
            (_, false) => match self.live_of(&d.value, param.dimension, &why, scope) {
                Some(e) => vec![e],
                None => return,
            },
        };
        // Two drives of one parameter would overwrite each other.
        if let Some(&id) = targets.iter().find(|&&id| {
            self.model
                .drives
                .iter()
                .any(|o| o.key == key.name && o.targets.contains(&id))
        }) {
            let name = self.model.interactions[id as usize].name.clone();
            self.error(catalogue::driven_twice(t.span, &key.name, &name));
            return;
        }
        let smooth = match &d.smooth {
            Some(e) => {
                let tau = self.eval_scalar(e, Dimension::TIME, scope);
                match tau {
                    Some(x) if x > 0.0 => Some(x),
                    Some(x) => {
                        self.error(catalogue::not_positive(
                            e.span,
                            "smooth",
                            true,
                            &super::super::readers::show(x, Dimension::TIME),
                        ));
                        return;
                    }
                    None => return,
                }
            }
            None => None,
        };
        let text = super::super::params::source_text(self.sources, t.span);
        self.model.drives.push(Drive {
            text,
            targets,
            key: key.name.clone(),
            param: k,
            value,
            smooth,
        });
    }

    /// `e` as a live expression of dimension `want`.
    pub(in crate::model) fn live_of(
        &mut self,
        e: &Expr,
        want: Dimension,
        why: &str,
        scope: &Scope,
    ) -> Option<LiveExpr> {
        let mut ops = Vec::new();
        let got = self.live(e, scope, &mut ops)?;
        if got != want {
            self.error(catalogue::wrong_dimension(e.span, want, got, why));
            return None;
        }
        Some(LiveExpr {
            depth: depth(&ops),
            ops,
        })
    }

    /// Whether `e` reads the time `t` or a neuron.
    fn is_live(&self, e: &Expr, scope: &Scope) -> bool {
        match &e.kind {
            ExprKind::Path(p) => match p.as_name() {
                Some(n) => {
                    !self.bound(&n.name, scope)
                        && (n.name == "t"
                            // In a field every other name is refused
                            // by `live` (coordinates, or the run's state).
                            || self.coordinates
                            || self.sensor_at(&n.name, scope).is_some())
                }
                None => true,
            },
            ExprKind::Call { name, args } => {
                name.name == "change" || args.iter().any(|a| self.is_live(&a.value, scope))
            }
            ExprKind::Vector(items) => items.iter().any(|x| self.is_live(x, scope)),
            ExprKind::Neg(x) => self.is_live(x, scope),
            ExprKind::Binary { lhs, rhs, .. } => {
                self.is_live(lhs, scope) || self.is_live(rhs, scope)
            }
            ExprKind::PlusMinus { center, spread } => {
                self.is_live(center, scope) || self.is_live(spread, scope)
            }
            ExprKind::Number { .. } | ExprKind::Bool(_) | ExprKind::Str(_) => false,
        }
    }

    /// The sensor called `name` here: inside the current instance first.
    fn sensor_at(&self, name: &str, scope: &Scope) -> Option<u32> {
        let local = super::qualified(scope, name);
        let s = &self.model.sensors;
        s.iter()
            .position(|x| x.name == local)
            .or_else(|| s.iter().position(|x| x.name == name))
            .map(|k| k as u32)
    }

    /// The sensor a path starts with: `s` or `s[k]` (its channel k).
    fn sensor_path(&self, p: &ast::Path, scope: &Scope) -> Option<u32> {
        match p.segments.as_slice() {
            [] | [ast::Segment::Index(_)] => self.sensor_at(&p.head.name, scope),
            _ => None,
        }
    }

    /// The sensor and channel `s` (one channel) or `s[k]` read.
    fn sensor_channel(&mut self, p: &ast::Path, scope: &Scope) -> Option<(u32, u32)> {
        let sensor = self.sensor_path(p, scope)?;
        let channels = self.model.sensors[sensor as usize].channels;
        let name = self.model.sensors[sensor as usize].name.clone();
        let channel = match p.segments.as_slice() {
            [ast::Segment::Index(i)] => {
                let k = self.eval_integer(i, scope)?;
                if k < 0 || k as usize >= channels {
                    self.error(catalogue::channel_out_of_range(i.span, &name, channels, k));
                    return None;
                }
                k as u32
            }
            _ if channels == 1 => 0,
            _ => {
                self.error(catalogue::which_channel(p.span, &name, channels));
                return None;
            }
        };
        Some((sensor, channel))
    }

    /// Whether `name` is a variable, a parameter or a constant here.
    fn bound(&self, name: &str, scope: &Scope) -> bool {
        let mut frame = Some(scope);
        while let Some(f) = frame {
            if f.vars.contains_key(name) {
                return true;
            }
            frame = f.parent.as_ref();
        }
        self.params.contains(name) || CONSTANTS.iter().any(|(c, _, _)| *c == name)
    }

    /// Compile `e` onto `ops`, postfix; its dimension. Parts that do not
    /// read the time or a neuron are evaluated now (random draws included,
    /// once per run).
    pub(in crate::model) fn live(
        &mut self,
        e: &Expr,
        scope: &Scope,
        ops: &mut Vec<LiveOp>,
    ) -> Option<Dimension> {
        if !self.is_live(e, scope) {
            let (value, d) = self.eval_any_scalar(e, scope)?;
            ops.push(LiveOp::Const { value });
            return Some(d);
        }
        match &e.kind {
            ExprKind::Path(p) if p.as_name().is_some_and(|n| n.name == "t") => {
                ops.push(LiveOp::Time);
                Some(Dimension::TIME)
            }
            ExprKind::Path(p)
                if self.coordinates && p.as_name().and_then(|n| coordinate(&n.name)).is_some() =>
            {
                let axis = p.as_name().and_then(|n| coordinate(&n.name)).unwrap_or(0);
                ops.push(LiveOp::Coordinate { axis });
                Some(Dimension::LENGTH)
            }
            ExprKind::Path(p) if self.sensor_path(p, scope).is_some() => {
                let (sensor, channel) = self.sensor_channel(p, scope)?;
                ops.push(LiveOp::Sensor { sensor, channel });
                Some(self.model.sensors[sensor as usize].dimension)
            }
            // A field is resolved before sensors and networks exist: what
            // remains is the run's state, which a field may not read.
            ExprKind::Path(p) if self.coordinates => {
                let text = super::super::params::source_text(self.sources, p.span);
                self.error(catalogue::field_reads_run(p.span, &text));
                None
            }
            ExprKind::Path(_) => {
                let (network, layer, neuron) = self.neuron_ref(e, scope)?;
                ops.push(LiveOp::Neuron {
                    network,
                    layer,
                    neuron,
                });
                Some(Dimension::NONE)
            }
            ExprKind::Neg(x) => {
                let d = self.live(x, scope, ops)?;
                ops.push(LiveOp::Neg);
                Some(d)
            }
            ExprKind::Binary { op, lhs, rhs } => self.live_binary(*op, lhs, rhs, e, scope, ops),
            ExprKind::Call { name, args } => {
                if let Some(a) = args.iter().find_map(|a| a.name.as_ref()) {
                    self.error(catalogue::named_argument(a.span, &name.name));
                    return None;
                }
                let f = name.name.as_str();
                if f == "change" {
                    let Some(slot) = self.change_slots else {
                        self.error(catalogue::change_outside_reward(name.span));
                        return None;
                    };
                    if args.len() != 1 {
                        self.error(catalogue::function_arity(e.span, f, 1, args.len()));
                        return None;
                    }
                    let d = self.live(&args[0].value, scope, ops)?;
                    self.change_slots = Some(slot + 1);
                    ops.push(LiveOp::Change { slot });
                    Some(d)
                } else if let Some(g) = Fn1::named(f) {
                    if args.len() != 1 {
                        self.error(catalogue::function_arity(e.span, f, 1, args.len()));
                        return None;
                    }
                    let d = self.live(&args[0].value, scope, ops)?;
                    let out = match g {
                        Fn1::Sqrt => d.root(2),
                        Fn1::Step => Some(Dimension::NONE),
                        Fn1::Abs | Fn1::Floor | Fn1::Ceil | Fn1::Round => Some(d),
                        _ if d.is_none() => Some(Dimension::NONE),
                        _ => None,
                    };
                    let Some(out) = out else {
                        self.error(catalogue::wrong_dimension(
                            args[0].value.span,
                            Dimension::NONE,
                            d,
                            &format!(
                                "`{f}` takes a dimensionless number (angles are in rad or deg)"
                            ),
                        ));
                        return None;
                    };
                    ops.push(LiveOp::Call1 { f: g });
                    Some(out)
                } else if let Some(g) = Fn2::named(f) {
                    if args.len() != 2 {
                        self.error(catalogue::function_arity(e.span, f, 2, args.len()));
                        return None;
                    }
                    let a = self.live(&args[0].value, scope, ops)?;
                    let b = self.live(&args[1].value, scope, ops)?;
                    if a != b {
                        self.error(catalogue::wrong_dimension(
                            args[1].value.span,
                            a,
                            b,
                            &format!("the arguments of `{f}` share a dimension"),
                        ));
                        return None;
                    }
                    ops.push(LiveOp::Call2 { f: g });
                    Some(if g == Fn2::Atan2 { Dimension::NONE } else { a })
                } else {
                    self.error(catalogue::live_function(name.span, f, LIVE_FUNCTIONS));
                    None
                }
            }
            ExprKind::Vector(_) => {
                self.error(catalogue::not_live(
                    e.span,
                    "a vector inside a value",
                    "write the vector's components as the drive's value: `(a, b)`",
                ));
                None
            }
            ExprKind::PlusMinus { .. } => {
                self.error(catalogue::not_live(
                    e.span,
                    "a random spread of a value read during the run",
                    "draw the spread into a `param` and use it here",
                ));
                None
            }
            ExprKind::Number { .. } | ExprKind::Bool(_) | ExprKind::Str(_) => None,
        }
    }

    fn live_binary(
        &mut self,
        op: BinOp,
        lhs: &Expr,
        rhs: &Expr,
        e: &Expr,
        scope: &Scope,
        ops: &mut Vec<LiveOp>,
    ) -> Option<Dimension> {
        if op == BinOp::Pow {
            let a = self.live(lhs, scope, ops)?;
            if self.is_live(rhs, scope) {
                self.error(catalogue::not_live(
                    rhs.span,
                    "an exponent",
                    "give the power a value known when the scene is built",
                ));
                return None;
            }
            let (n, dn) = self.eval_any_scalar(rhs, scope)?;
            if !dn.is_none() {
                self.error(catalogue::wrong_dimension(
                    rhs.span,
                    Dimension::NONE,
                    dn,
                    "an exponent is a number",
                ));
                return None;
            }
            let d = if a.is_none() {
                Some(Dimension::NONE)
            } else if n.fract() == 0.0 && n.abs() < 16.0 {
                a.powi(n as i32)
            } else {
                None
            };
            let Some(d) = d else {
                self.error(catalogue::wrong_dimension(
                    lhs.span,
                    Dimension::NONE,
                    a,
                    "a quantity with a unit takes whole powers only",
                ));
                return None;
            };
            ops.push(LiveOp::Pow { exponent: n });
            return Some(d);
        }
        let a = self.live(lhs, scope, ops)?;
        let b = self.live(rhs, scope, ops)?;
        let (d, o) = match op {
            BinOp::Add | BinOp::Sub => {
                if a != b {
                    self.error(catalogue::wrong_dimension(
                        rhs.span,
                        a,
                        b,
                        "the terms of a sum share a dimension",
                    ));
                    return None;
                }
                (
                    Some(a),
                    if op == BinOp::Add {
                        LiveOp::Add
                    } else {
                        LiveOp::Sub
                    },
                )
            }
            BinOp::Mul => (a.times(b), LiveOp::Mul),
            _ => (a.per(b), LiveOp::Div),
        };
        let Some(d) = d else {
            self.error(catalogue::wrong_dimension(
                e.span,
                a,
                b,
                "the product's dimension is out of range",
            ));
            return None;
        };
        ops.push(o);
        Some(d)
    }
}

/// The axis a coordinate's name stands for in a field.
fn coordinate(name: &str) -> Option<u8> {
    match name {
        "x" => Some(0),
        "y" => Some(1),
        "z" => Some(2),
        _ => None,
    }
}

/// The statement keyword of an interaction kind.
fn kind_word(k: InteractionKind) -> &'static str {
    match k {
        InteractionKind::Bond => "bond",
        InteractionKind::Angle => "angle",
        InteractionKind::Dihedral => "dihedral",
        InteractionKind::Pair => "pair",
        InteractionKind::Fix => "fix",
    }
}

/// The stack a postfix program needs.
pub(in crate::model) fn depth(ops: &[LiveOp]) -> usize {
    let (mut now, mut most) = (0usize, 0usize);
    for op in ops {
        match op {
            LiveOp::Const { .. }
            | LiveOp::Time
            | LiveOp::Coordinate { .. }
            | LiveOp::Neuron { .. }
            | LiveOp::Sensor { .. } => now += 1,
            LiveOp::Neg | LiveOp::Pow { .. } | LiveOp::Call1 { .. } | LiveOp::Change { .. } => {}
            _ => now = now.saturating_sub(1),
        }
        most = most.max(now);
    }
    most
}

/// The components of a vector turned by the transform of the component
/// that placed the drive: each a linear combination of the written ones
/// (constant parts folded).
fn turned(v: &[LiveExpr], transform: &super::super::geometry::Transform) -> Vec<LiveExpr> {
    let columns: Vec<[f64; 3]> = (0..3)
        .map(|j| {
            let mut e = [0.0; 3];
            e[j] = 1.0;
            transform.direction(e)
        })
        .collect();
    (0..3)
        .map(|i| {
            if let (Some(a), Some(b), Some(c)) =
                (v[0].as_constant(), v[1].as_constant(), v[2].as_constant())
            {
                return LiveExpr::constant(
                    columns[0][i] * a + columns[1][i] * b + columns[2][i] * c,
                );
            }
            let mut ops = Vec::new();
            let mut terms = 0;
            for (j, vj) in v.iter().enumerate() {
                let m = columns[j][i];
                if m == 0.0 {
                    continue;
                }
                ops.extend_from_slice(&vj.ops);
                if m != 1.0 {
                    ops.push(LiveOp::Const { value: m });
                    ops.push(LiveOp::Mul);
                }
                terms += 1;
                if terms > 1 {
                    ops.push(LiveOp::Add);
                }
            }
            if terms == 0 {
                return LiveExpr::constant(0.0);
            }
            LiveExpr {
                depth: depth(&ops),
                ops,
            }
        })
        .collect()
}
