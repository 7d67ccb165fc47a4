//! The second pass: statements that refer to particles and groups.

use crate::diagnostics::{did_you_mean, Code, Diagnostic};
use crate::syntax::ast::{self, Arg, Expr, ExprKind, Stmt};
use crate::syntax::Span;
use crate::units::Dimension;

use super::build::{Builder, Scope};
use super::groups::{matches, Key, PatKey, PathDisplay};
use super::props::{keys, Props};
use super::select::empty;
use super::types::*;

impl<'a> Builder<'a> {
    pub(super) fn resolve_all(&mut self) {
        let deferred = std::mem::take(&mut self.deferred);
        // Named selections first: everything else may use them.
        let order: [fn(&Stmt) -> bool; 6] = [
            |s| matches!(s, Stmt::Group(_)),
            |s| matches!(s, Stmt::Interaction(_) | Stmt::Transition(_)),
            |s| matches!(s, Stmt::Sensor(_)),
            |s| matches!(s, Stmt::Network(_)),
            |s| matches!(s, Stmt::Switch(_)),
            |s| matches!(s, Stmt::Experiment(_)),
        ];
        for (n, wanted) in order.into_iter().enumerate() {
            if n == 1 {
                for k in 0..self.aliases.len() {
                    self.resolve_alias(k);
                }
                // Transitions first: a kernel of a type only a transition
                // fills may start empty.
                for d in deferred.iter() {
                    if let Stmt::Transition(t) = d.stmt {
                        let scope = d.scope.clone();
                        self.transition(t, &scope);
                    }
                }
            }
            for d in deferred.iter().filter(|d| wanted(d.stmt)) {
                let scope = d.scope.clone();
                match d.stmt {
                    Stmt::Group(g) => self.alias(g, &scope),
                    Stmt::Interaction(i) => self.interaction(i, &scope),
                    Stmt::Sensor(s) => self.sensor(s, &scope),
                    Stmt::Network(n) => self.network(n, &scope),
                    Stmt::Switch(s) => self.switch(s, &scope),
                    Stmt::Experiment(e) => self.experiment(e, &scope),
                    _ => {}
                }
            }
        }
    }

    /// Register a `group x = …` selection; it is resolved when first used
    /// or at the end of the alias pass, whichever comes first.
    fn alias(&mut self, g: &'a ast::GroupStmt, scope: &Scope) {
        let ast::GroupContent::Select(e) = &g.content else {
            return;
        };
        if self.reserved_group_name(&g.name) {
            return;
        }
        let mut path = scope.prefix.clone();
        path.push(Key::Name(g.name.name.clone()));
        if self.groups.exists(&path) || self.aliases.iter().any(|a| a.path == path) {
            self.error(
                Diagnostic::new(
                    Code::NameDuplicate,
                    g.name.span,
                    format!("group `{}` is defined twice", PathDisplay(&path)),
                )
                .label("defined again here")
                .help("give the selection another name"),
            );
            return;
        }
        self.aliases.push(super::build::Alias {
            path,
            expr: e,
            scope: scope.clone(),
            name: g.name.span,
            state: 0,
        });
    }

    /// Resolve alias `k` (and, through `select`, any alias it uses).
    pub(super) fn resolve_alias(&mut self, k: usize) {
        match self.aliases[k].state {
            1 => {
                let a = &self.aliases[k];
                let d = Diagnostic::new(
                    Code::GroupCycle,
                    a.name,
                    format!("group `{}` is defined through itself", PathDisplay(&a.path)),
                )
                .label("its selection uses it")
                .help("a selection cannot contain itself");
                self.aliases[k].state = 2;
                self.error(d);
                return;
            }
            2 => return,
            _ => {}
        }
        self.aliases[k].state = 1;
        let (expr, scope, path) = (
            self.aliases[k].expr,
            self.aliases[k].scope.clone(),
            self.aliases[k].path.clone(),
        );
        let members = self.select(expr, &scope);
        if self.aliases[k].state == 1 {
            if let Some(m) = members {
                self.groups.define(&path, m);
            }
        }
        self.aliases[k].state = 2;
    }

    fn name_of(
        &self,
        scope: &Scope,
        name: Option<&ast::Ident>,
        kind: &str,
        span: Span,
    ) -> (String, Vec<Key>) {
        let mut keys = scope.prefix.clone();
        match name {
            Some(n) => {
                keys.push(Key::Name(n.name.clone()));
                (PathDisplay(&keys).to_string(), keys)
            }
            None => {
                // `@` cannot be written in a path, so switches never match
                // an unnamed interaction.
                let (line, _) = self.sources.line_col(span.file, span.start);
                let base = PathDisplay(&keys).to_string();
                let sep = if base.is_empty() { "" } else { "." };
                let label = format!("{kind}@{line}");
                keys.push(Key::Name(label.clone()));
                (format!("{base}{sep}{label}"), keys)
            }
        }
    }

    fn new_interaction(
        &mut self,
        i: &ast::Interaction,
        scope: &Scope,
        kind: InteractionKind,
        active: bool,
    ) -> Option<u32> {
        let (name, keys) = self.name_of(scope, i.name.as_ref(), &i.kind.name, i.span);
        if let Some(n) = i
            .name
            .as_ref()
            .filter(|_| self.interaction_set.contains(&keys))
        {
            self.error(
                Diagnostic::new(
                    Code::NameDuplicate,
                    n.span,
                    format!("interaction `{name}` is defined twice"),
                )
                .label("defined again here")
                .help("give each named interaction its own name"),
            );
            return None;
        }
        self.interaction_set.insert(keys.clone());
        self.interaction_keys.push(keys);
        self.model.interactions.push(Interaction {
            name,
            kind,
            style: i.style.name.clone(),
            active,
        });
        Some(self.model.interactions.len() as u32 - 1)
    }

    fn style_error(&mut self, i: &ast::Interaction, styles: &[&str]) {
        let help = did_you_mean(&i.style.name, styles.iter().copied(), || {
            format!(
                "`{}` styles are {}",
                i.kind.name,
                styles
                    .iter()
                    .map(|s| format!("`{s}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        });
        self.error(
            Diagnostic::new(
                Code::NameUnknown,
                i.style.span,
                format!("unknown {} style `{}`", i.kind.name, i.style.name),
            )
            .label("unknown style")
            .help(help),
        );
    }

    /// The particles listed by a property's arguments, concatenated.
    fn chain(&mut self, p: &ast::Property, scope: &Scope) -> Option<Vec<u32>> {
        let mut out = Vec::new();
        let mut ok = true;
        for a in &p.args {
            match a {
                Arg::Expr(e) => match self.select(e, scope) {
                    Some(m) => out.extend(m),
                    None => ok = false,
                },
                Arg::Range(_, _, s) => {
                    self.error(
                        Diagnostic::new(Code::ValueKind, *s, "expected particles, found a range")
                            .label("a range"),
                    );
                    ok = false;
                }
            }
        }
        if p.args.is_empty() {
            self.error(
                Diagnostic::new(
                    Code::PropertyArity,
                    p.span,
                    format!("`{}` needs at least one group", p.key.name),
                )
                .label("nothing listed"),
            );
            return None;
        }
        ok.then_some(out)
    }

    /// Exactly `n` single particles.
    fn singles(&mut self, p: &ast::Property, n: usize, scope: &Scope) -> Option<Vec<u32>> {
        if p.args.len() != n {
            self.error(
                Diagnostic::new(
                    Code::PropertyArity,
                    p.span,
                    format!("`between` takes {n} particles here, found {}", p.args.len()),
                )
                .label("wrong number of particles")
                .help(format!("list {n} particles separated by commas")),
            );
            return None;
        }
        let mut out = Vec::new();
        let mut ok = true;
        for a in &p.args {
            match a {
                Arg::Expr(e) => match self.select_one(e, scope) {
                    Some(x) => out.push(x),
                    None => ok = false,
                },
                Arg::Range(_, _, s) => {
                    self.error(
                        Diagnostic::new(Code::ValueKind, *s, "expected a particle, found a range")
                            .label("a range"),
                    );
                    ok = false;
                }
            }
        }
        ok.then_some(out)
    }

    /// Whether `along` walks back to its start: a single ring, unless `closed` says otherwise.
    fn closed(&mut self, p: &mut Props<'a>, along: &ast::Property, scope: &Scope) -> bool {
        if let Some(c) = p.get(self, "closed") {
            return self.prop_flag(c, scope).unwrap_or(false);
        }
        match along.args.as_slice() {
            [Arg::Expr(Expr {
                kind: ExprKind::Path(path),
                ..
            })] => {
                let mut keys = scope.prefix.clone();
                keys.push(Key::Name(path.head.name.clone()));
                let simple = path
                    .segments
                    .iter()
                    .all(|s| matches!(s, ast::Segment::Field(_)));
                if simple {
                    for s in &path.segments {
                        if let ast::Segment::Field(n) = s {
                            keys.push(Key::Name(n.name.clone()));
                        }
                    }
                    self.rings.contains(&keys)
                } else {
                    false
                }
            }
            _ => false,
        }
    }

    fn interaction(&mut self, i: &'a ast::Interaction, scope: &Scope) {
        let schema = match (i.kind.name.as_str(), i.style.name.as_str()) {
            ("bond", "rigid") => keys::BOND_RIGID,
            ("bond", "harmonic") => keys::BOND_HARMONIC,
            ("angle", "harmonic") => keys::ANGLE,
            ("pair", "soft") => keys::PAIR_SOFT,
            ("pair", "lj") => keys::PAIR_LJ,
            ("pair", "sph") => keys::PAIR_SPH,
            ("pair", "dem") => keys::PAIR_DEM,
            ("pair", "conduction") => keys::PAIR_CONDUCTION,
            ("fix", "langevin") => keys::FIX_LANGEVIN,
            ("fix", "hold") => keys::FIX_HOLD,
            ("fix", "tether") => keys::FIX_TETHER,
            ("fix", "drag") => keys::FIX_DRAG,
            ("fix", "stokes") => keys::FIX_STOKES,
            ("fix", "force") => keys::FIX_FORCE,
            ("fix", "accel") => keys::FIX_ACCEL,
            ("fix", "freeze") => keys::FIX_FREEZE,
            (kind, _) => {
                let styles: &[&str] = match kind {
                    "bond" => &["rigid", "harmonic"],
                    "angle" => &["harmonic"],
                    "pair" => &["soft", "lj", "sph", "dem", "conduction"],
                    _ => &[
                        "tether", "drag", "stokes", "force", "accel", "freeze", "langevin", "hold",
                    ],
                };
                return self.style_error(i, styles);
            }
        };
        let mut p = Props::new(&i.body, format!("{} {}", i.kind.name, i.style.name), schema);
        let active = p
            .get(self, "active")
            .and_then(|a| self.prop_flag(a, scope))
            .unwrap_or(true);
        match i.kind.name.as_str() {
            "bond" => self.bond(i, &mut p, scope, active),
            "angle" => self.angle(i, &mut p, scope, active),
            "pair" => self.pair(i, &mut p, scope, active),
            _ => self.fix(i, &mut p, scope, active),
        }
        p.finish(self);
    }

    fn bond(&mut self, i: &'a ast::Interaction, p: &mut Props<'a>, scope: &Scope, active: bool) {
        let harmonic = i.style.name == "harmonic";
        let k = if harmonic {
            p.require(self, "k", "0.2 N/m")
                .and_then(|k| self.prop_positive(k, Dimension::STIFFNESS, true, scope))
        } else {
            Some(0.0)
        };
        let length = match p.get(self, "length") {
            Some(l) => self
                .prop_positive(l, Dimension::LENGTH, true, scope)
                .map(Some),
            None => Some(None),
        };
        let pairs = self.topology(p, 2, scope);
        let (Some(k), Some(length), Some(pairs)) = (k, length, pairs) else {
            return;
        };
        let Some(id) = self.new_interaction(i, scope, InteractionKind::Bond, active) else {
            return;
        };
        for w in pairs {
            let (a, b) = (w[0], w[1]);
            let r = super::geometry::distance(
                self.particles.position[a as usize],
                self.particles.position[b as usize],
            );
            let r0 = length.unwrap_or(r);
            if r0 <= 0.0 || a == b {
                self.error(
                    Diagnostic::new(
                        Code::ValueRange,
                        i.span,
                        format!("bond between particles {a} and {b} has zero length"),
                    )
                    .label("coincident particles")
                    .help("two particles of a bond stand at the same place; check the geometry"),
                );
                return;
            }
            let style = if harmonic {
                BondStyle::Harmonic { k, r0 }
            } else {
                BondStyle::Rigid { r0 }
            };
            self.model.bonds.push(Bond {
                i: a,
                j: b,
                interaction: id,
                style,
            });
        }
    }

    /// The tuples of `n` particles an `along` or `between` property makes.
    fn topology(&mut self, p: &mut Props<'a>, n: usize, scope: &Scope) -> Option<Vec<Vec<u32>>> {
        let along = p.get(self, "along");
        let between = p.get(self, "between");
        match (along, between) {
            (Some(a), Some(b)) => {
                self.conflict(a, b);
                None
            }
            (Some(a), None) => {
                let closed = self.closed(p, a, scope);
                let chain = self.chain(a, scope)?;
                if chain.len() < n {
                    self.error(
                        Diagnostic::new(
                            Code::GroupEmpty,
                            a.span,
                            format!(
                                "`along` needs at least {n} particles, found {}",
                                chain.len()
                            ),
                        )
                        .label("too short")
                        .help("list more particles, e.g. `along root, stem`"),
                    );
                    return None;
                }
                let m = chain.len();
                let count = if closed { m } else { m + 1 - n };
                Some(
                    (0..count)
                        .map(|s| (0..n).map(|k| chain[(s + k) % m]).collect())
                        .collect(),
                )
            }
            (None, Some(b)) => Some(vec![self.singles(b, n, scope)?]),
            (None, None) => {
                p.get(self, "closed");
                self.error(
                    Diagnostic::new(
                        Code::PropertyMissing,
                        p.head(),
                        format!("this {} needs `along` or `between`", p.what),
                    )
                    .label("joins nothing")
                    .help("add `along GROUP` or `between a, b`"),
                );
                None
            }
        }
    }

    fn angle(&mut self, i: &'a ast::Interaction, p: &mut Props<'a>, scope: &Scope, active: bool) {
        let k = p
            .require(self, "k", "2.5e-14 J")
            .and_then(|k| self.prop_positive(k, Dimension::ENERGY, true, scope));
        let theta0 = match p.get(self, "theta0") {
            Some(t) => {
                let v = self.prop_scalar(t, Dimension::NONE, scope);
                match v {
                    Some(v) if !(0.0..=std::f64::consts::PI + 1e-12).contains(&v) => {
                        self.error(
                            Diagnostic::new(
                                Code::ValueRange,
                                t.span,
                                format!(
                                    "`theta0` must lie in [0, 180] deg, found {:.4} deg",
                                    v.to_degrees()
                                ),
                            )
                            .label("out of range")
                            .help("angles between bonds lie between 0 and 180 deg"),
                        );
                        return;
                    }
                    Some(v) => Some(Some(v.min(std::f64::consts::PI))),
                    None => None,
                }
            }
            None => Some(None),
        };
        let triples = self.topology(p, 3, scope);
        let (Some(k), Some(theta0), Some(triples)) = (k, theta0, triples) else {
            return;
        };
        let Some(id) = self.new_interaction(i, scope, InteractionKind::Angle, active) else {
            return;
        };
        for t in triples {
            let th = theta0.unwrap_or_else(|| {
                let [a, b, c] = [t[0], t[1], t[2]].map(|x| self.particles.position[x as usize]);
                angle_at(a, b, c)
            });
            self.model.angles.push(Angle {
                i: t[0],
                j: t[1],
                l: t[2],
                interaction: id,
                k,
                theta0: th,
            });
        }
    }

    fn pair(&mut self, i: &'a ast::Interaction, p: &mut Props<'a>, scope: &Scope, active: bool) {
        let style = match i.style.name.as_str() {
            "soft" => {
                let a = p
                    .require(self, "A", "5e-15 J")
                    .and_then(|a| self.prop_positive(a, Dimension::ENERGY, true, scope));
                let rc = p
                    .require(self, "rc", "2 um")
                    .and_then(|r| self.prop_positive(r, Dimension::LENGTH, true, scope));
                match (a, rc) {
                    (Some(a), Some(rc)) => Some(PairStyle::Soft { a, rc }),
                    _ => None,
                }
            }
            "sph" => self.sph(p, scope),
            "dem" => self.dem(p, scope),
            "conduction" => self.conduction(p, scope),
            _ => {
                let eps = p
                    .require(self, "epsilon", "1e-21 J")
                    .and_then(|a| self.prop_positive(a, Dimension::ENERGY, true, scope));
                let sigma = p
                    .require(self, "sigma", "1 um")
                    .and_then(|a| self.prop_positive(a, Dimension::LENGTH, true, scope));
                let rc = match p.get(self, "rc") {
                    Some(r) => self.prop_positive(r, Dimension::LENGTH, true, scope),
                    None => sigma.map(|s| 2.5 * s),
                };
                match (eps, sigma, rc) {
                    (Some(epsilon), Some(sigma), Some(rc)) => {
                        Some(PairStyle::LennardJones { epsilon, sigma, rc })
                    }
                    _ => None,
                }
            }
        };
        let mut exclude = Exclusion::default();
        if let Some(x) = p.get(self, "exclude") {
            for a in &x.args {
                let Arg::Expr(e) = a else { continue };
                match self.keyword(e, "exclusion", &["bonded", "angles", "none"]) {
                    Some("bonded") => exclude.bonded = true,
                    Some("angles") => exclude.angles = true,
                    _ => {}
                }
            }
        }
        let mut types = (None, None);
        let sides = match p.require(self, "between", "all, all") {
            Some(b) => match b.args.as_slice() {
                [Arg::Expr(x)] => {
                    types = (self.type_set(x), self.type_set(x));
                    self.select(x, scope).map(|s| (s.clone(), s))
                }
                [Arg::Expr(x), Arg::Expr(y)] => {
                    types = (self.type_set(x), self.type_set(y));
                    let a = self.select(x, scope);
                    let b = self.select(y, scope);
                    a.zip(b)
                }
                _ => {
                    self.error(
                        Diagnostic::new(
                            Code::PropertyArity,
                            b.span,
                            "`between` takes one or two groups for a pair kernel",
                        )
                        .label("expected `A, B`")
                        .help("write `between all, all` or `between type(cell), type(wall)`"),
                    );
                    None
                }
            },
            None => None,
        };
        let (Some(style), Some((a, b))) = (style, sides) else {
            return;
        };
        // A side of types that a transition fills may start empty.
        if (a.is_empty() && !self.fillable(&types.0)) || (b.is_empty() && !self.fillable(&types.1))
        {
            self.error(empty(i.span, "this pair kernel acts on an empty group"));
            return;
        }
        let Some(style) = self.bind_pair(style, &a, &b, &types, i) else {
            return;
        };
        let Some(id) = self.new_interaction(i, scope, InteractionKind::Pair, active) else {
            return;
        };
        let n = self.particles.len();
        let sel = |m: Vec<u32>| {
            if m.len() == n {
                Selection::All
            } else {
                Selection::Members(m)
            }
        };
        self.model.pairs.push(PairKernel {
            interaction: id,
            a: sel(a),
            b: sel(b),
            style,
            exclude,
            a_types: types.0,
            b_types: types.1,
        });
    }

    fn fix(&mut self, i: &'a ast::Interaction, p: &mut Props<'a>, scope: &Scope, active: bool) {
        // A set: naming a particle twice does not apply the fix twice.
        let on_prop = p.require(self, "on", "GROUP");
        let on_types = on_prop.and_then(|o| self.types_of_args(&o.args));
        let on = on_prop.and_then(|o| self.chain(o, scope)).map(dedupe);
        let style = match i.style.name.as_str() {
            "tether" => p
                .require(self, "k", "0.01 N/m")
                .and_then(|k| self.prop_positive(k, Dimension::STIFFNESS, true, scope))
                .map(|k| FixStyle::Tether { k }),
            "drag" | "stokes" => {
                let flow = match p.get(self, "flow") {
                    Some(f) => self
                        .prop_vector(f, Dimension::VELOCITY, scope)
                        .map(|v| scope.transform.direction(v)),
                    None => Some([0.0; 3]),
                };
                let gamma = if i.style.name == "drag" {
                    p.require(self, "gamma", "2e-8 kg/s")
                        .and_then(|g| self.prop_positive(g, Dimension::DAMPING, true, scope))
                } else {
                    // Stokes' law F = 3πμdv for the whole body, shared equally (eq. 2).
                    let mu = p
                        .require(self, "mu", "1 mPa*s")
                        .and_then(|m| self.prop_positive(m, Dimension::VISCOSITY, true, scope));
                    let d = p
                        .require(self, "diameter", "30 um")
                        .and_then(|d| self.prop_positive(d, Dimension::LENGTH, true, scope));
                    match (mu, d, &on) {
                        (Some(mu), Some(d), Some(on)) if !on.is_empty() => {
                            Some(3.0 * std::f64::consts::PI * mu * d / on.len() as f64)
                        }
                        _ => None,
                    }
                };
                match (gamma, flow) {
                    (Some(gamma), Some(flow)) => Some(FixStyle::Drag { gamma, flow }),
                    _ => None,
                }
            }
            "force" => p
                .require(self, "force", "(2e-11 N, 0 N)")
                .and_then(|f| self.prop_vector(f, Dimension::FORCE, scope))
                .map(|f| FixStyle::Force {
                    force: scope.transform.direction(f),
                }),
            "accel" => p
                .require(self, "accel", "(4e-3 m/s^2, 0 m/s^2)")
                .and_then(|f| self.prop_vector(f, Dimension::ACCELERATION, scope))
                .map(|a| FixStyle::Accel {
                    accel: scope.transform.direction(a),
                }),
            "langevin" => self.langevin(p, scope),
            "hold" => self.hold(p, scope, on.as_deref()),
            // The schema admitted only the styles above and `freeze`.
            _ => Some(FixStyle::Freeze),
        };
        let (Some(on), Some(style)) = (on, style) else {
            return;
        };
        if on.is_empty() && !self.fillable(&on_types) {
            self.error(empty(i.span, "this fix acts on an empty group"));
            return;
        }
        let Some(id) = self.new_interaction(i, scope, InteractionKind::Fix, active) else {
            return;
        };
        let on = if on.len() == self.particles.len() {
            Selection::All
        } else {
            Selection::Members(on)
        };
        self.model.fixes.push(Fix {
            interaction: id,
            on,
            style,
            on_types,
        });
    }

    fn sensor(&mut self, s: &'a ast::Named, scope: &Scope) {
        self.declared_sensors.insert(qualified(scope, &s.name.name));
        let mut p = Props::new(&s.body, "sensor", keys::SENSOR);
        let quantity = p.require(self, "record", "tether_force").and_then(|q| {
            let e = self.one_arg(q)?;
            let word = match &e.kind {
                ExprKind::Path(path) => path.as_name().map(|n| n.name.clone()),
                _ => None,
            };
            let builtin = [
                "position",
                "velocity",
                "force",
                "tether_force",
                "kinetic_energy",
            ];
            match word.as_deref() {
                Some("position") => Some(SensorQuantity::Position),
                Some("velocity") => Some(SensorQuantity::Velocity),
                Some("force") => Some(SensorQuantity::Force),
                Some("tether_force") => Some(SensorQuantity::TetherForce),
                Some("kinetic_energy") => Some(SensorQuantity::KineticEnergy),
                Some(w) if self.particles.properties.iter().any(|c| c.name == w) => {
                    Some(SensorQuantity::Property(w.to_string()))
                }
                _ => {
                    let mut names: Vec<String> = builtin.iter().map(|s| s.to_string()).collect();
                    names.extend(self.particles.properties.iter().map(|c| c.name.clone()));
                    let w = word.unwrap_or_default();
                    let help = did_you_mean(&w, names.iter().map(|s| s.as_str()), || {
                        format!("a sensor records one of {}", names.join(", "))
                    });
                    self.error(
                        Diagnostic::new(
                            Code::NameUnknown,
                            e.span,
                            format!("unknown quantity `{w}`"),
                        )
                        .label("cannot record this")
                        .help(help),
                    );
                    None
                }
            }
        });
        let of = p
            .require(self, "of", "GROUP")
            .and_then(|o| self.chain(o, scope))
            .map(dedupe);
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
        let vector = matches!(
            quantity,
            Some(
                SensorQuantity::Position
                    | SensorQuantity::Velocity
                    | SensorQuantity::Force
                    | SensorQuantity::TetherForce
            )
        );
        let component = match p.get(self, "component") {
            Some(c) if vector => match self.prop_keyword(c, &["x", "y", "z", "magnitude", "all"]) {
                Some("x") => Some(SensorComponent::X),
                Some("y") => Some(SensorComponent::Y),
                Some("z") if self.dim == 3 => Some(SensorComponent::Z),
                Some("z") => {
                    self.error(
                        Diagnostic::new(Code::ValueKind, c.span, "a 2-D scene has no z component")
                            .label("z in 2-D"),
                    );
                    None
                }
                Some("all") => Some(SensorComponent::All),
                Some(_) => Some(SensorComponent::Magnitude),
                None => None,
            },
            Some(c) => {
                self.error(
                    Diagnostic::new(
                        Code::ValueKind,
                        c.span,
                        "a scalar quantity has no components",
                    )
                    .label("not a vector quantity"),
                );
                None
            }
            None => Some(if vector {
                SensorComponent::Magnitude
            } else {
                SensorComponent::X
            }),
        };
        let reduce = match p.get(self, "reduce") {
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
            Some(every),
            Some(frames),
            Some(start),
            Some(component),
            Some(reduce),
            Some(sample),
        ) = (
            quantity, of, every, frames, start, component, reduce, sample,
        )
        else {
            return;
        };
        if of.is_empty() {
            self.error(empty(s.name.span, "this sensor reads an empty group"));
            return;
        }
        let per = if component == SensorComponent::All {
            self.dim
        } else {
            1
        };
        let channels = per * if reduce == Reduce::None { of.len() } else { 1 };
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
                self.error(
                    Diagnostic::new(Code::ValueKind, s.name.span, format!("sensor `{}` reads `{name}`, which type `{tname}` does not carry", s.name.name))
                        .label("some particles lack the property")
                        .help(format!("declare `{name} = …` in type `{tname}`, or read only particles that carry it")),
                );
                return;
            }
        }
        let dimension = match &quantity {
            SensorQuantity::Position => Dimension::LENGTH,
            SensorQuantity::Velocity => Dimension::VELOCITY,
            SensorQuantity::Force | SensorQuantity::TetherForce => Dimension::FORCE,
            SensorQuantity::KineticEnergy => Dimension::ENERGY,
            SensorQuantity::Property(n) => self
                .particles
                .properties
                .iter()
                .find(|c| &c.name == n)
                .map_or(Dimension::NONE, |c| c.dimension),
        };
        let (name, _) = self.name_of(scope, Some(&s.name), "sensor", s.span);
        if self.model.sensors.iter().any(|x| x.name == name) {
            self.error(
                Diagnostic::new(
                    Code::NameDuplicate,
                    s.name.span,
                    format!("sensor `{name}` is defined twice"),
                )
                .label("defined again here")
                .help("give each sensor its own name"),
            );
            return;
        }
        self.model.sensors.push(Sensor {
            name,
            quantity,
            component,
            reduce,
            sample,
            of,
            start,
            every,
            every_steps,
            frames,
            channels,
            dimension,
        });
    }

    fn network(&mut self, n: &'a ast::Named, scope: &Scope) {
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
            self.error(super::build::duplicate("network", &n.name, prev));
            return;
        }
        self.network_spans.push(n.name.span);
        self.model.networks.push(Network {
            name,
            layers,
            normalize,
        });
    }

    pub(super) fn sensor_ref(&mut self, f: &ast::Property, scope: &Scope) -> Option<u32> {
        let e = self.one_arg(f)?;
        let name = match &e.kind {
            ExprKind::Path(p) => Some(super::params::source_text(self.sources, p.span)),
            _ => None,
        };
        let Some(name) = name else {
            self.error(
                Diagnostic::new(
                    Code::ValueKind,
                    e.span,
                    format!("`{}` takes a sensor name", f.key.name),
                )
                .label("not a name"),
            );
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
                self.error(
                    Diagnostic::new(
                        Code::NameUnknown,
                        e.span,
                        format!("unknown sensor `{name}`"),
                    )
                    .label("no such sensor")
                    .help(help),
                );
                None
            }
        }
    }

    fn switch(&mut self, s: &'a ast::Switch, scope: &Scope) {
        let mut pat = vec![PatKey::Name(s.target.head.name.clone())];
        for seg in &s.target.segments {
            pat.push(match seg {
                ast::Segment::Field(n) => PatKey::Name(n.name.clone()),
                ast::Segment::AnyField(_) => PatKey::AnyName,
                ast::Segment::Index(e) => match self.eval_integer(e, scope) {
                    Some(i) => PatKey::Index(i),
                    None => return,
                },
                ast::Segment::AnyIndex(_) => PatKey::AnyIndex,
            });
        }
        // Inside the current instance first, then from the top.
        let mut candidates = Vec::new();
        if !scope.prefix.is_empty() {
            let mut rel: Vec<PatKey> = scope
                .prefix
                .iter()
                .map(|k| match k {
                    Key::Name(n) => PatKey::Name(n.clone()),
                    Key::Index(i) => PatKey::Index(*i),
                })
                .collect();
            rel.extend_from_slice(&pat);
            candidates.push(rel);
        }
        candidates.push(pat);
        let targets: Vec<u32> = candidates
            .iter()
            .map(|pat| {
                self.interaction_keys
                    .iter()
                    .enumerate()
                    .filter(|(_, k)| matches(pat, k))
                    .map(|(i, _)| i as u32)
                    .collect::<Vec<u32>>()
            })
            .find(|t| !t.is_empty())
            .unwrap_or_default();
        if targets.is_empty() {
            let names: Vec<&str> = self
                .model
                .interactions
                .iter()
                .map(|i| i.name.as_str())
                .collect();
            let text = super::params::source_text(self.sources, s.target.span);
            let help = did_you_mean(&text, names.iter().copied(), || {
                "name the interaction: `angle harmonic hinge { … }`".into()
            });
            self.error(
                Diagnostic::new(
                    Code::NameUnknown,
                    s.target.span,
                    format!("no interaction matches `{text}`"),
                )
                .label("nothing to switch")
                .help(help),
            );
            return;
        }
        let trigger = match &s.trigger {
            ast::Trigger::At(t) => {
                let Some(time) = self.eval_scalar(t, Dimension::TIME, scope) else {
                    return;
                };
                if time < 0.0 {
                    self.error(
                        Diagnostic::new(
                            Code::ValueRange,
                            t.span,
                            "a switch time cannot be negative",
                        )
                        .label("negative"),
                    );
                    return;
                }
                let step = (time / self.model.scene.timestep).round() as u64;
                SwitchTrigger::At { time, step }
            }
            ast::Trigger::When { lhs, cmp, rhs } => {
                let Some((network, layer, neuron)) = self.neuron_ref(lhs, scope) else {
                    return;
                };
                let Some(threshold) = self.eval_scalar(rhs, Dimension::NONE, scope) else {
                    return;
                };
                SwitchTrigger::When {
                    network,
                    layer,
                    neuron,
                    compare: *cmp,
                    threshold,
                }
            }
        };
        self.model.switches.push(SwitchRule {
            targets,
            on: s.on,
            trigger,
        });
    }

    /// `net.layer` or `net.layer[i]`.
    fn neuron_ref(&mut self, e: &Expr, scope: &Scope) -> Option<(u32, u32, u32)> {
        let bad = |b: &mut Builder| {
            b.error(
                Diagnostic::new(
                    Code::ValueKind,
                    e.span,
                    "a switch condition reads a neuron: `network.layer` or `network.layer[i]`",
                )
                .label("not a neuron")
                .help("write e.g. `when classifier.output < 0.5`"),
            );
            None
        };
        let ExprKind::Path(p) = &e.kind else {
            return bad(self);
        };
        // `a.b.net.layer[i]`: the last name is the layer, everything before
        // it the network's path.
        let (layer, index, net_segments) = match p.segments.as_slice() {
            [rest @ .., ast::Segment::Field(l)] => (l, None, rest),
            [rest @ .., ast::Segment::Field(l), ast::Segment::Index(i)] => (l, Some(i), rest),
            _ => return bad(self),
        };
        let mut net_name = p.head.name.clone();
        for seg in net_segments {
            match seg {
                ast::Segment::Field(n) => {
                    net_name.push('.');
                    net_name.push_str(&n.name);
                }
                ast::Segment::Index(i) => {
                    let k = self.eval_integer(i, scope)?;
                    net_name.push_str(&format!("[{k}]"));
                }
                _ => return bad(self),
            }
        }
        let local = qualified(scope, &net_name);
        let found = self
            .model
            .networks
            .iter()
            .position(|n| n.name == local)
            .or_else(|| self.model.networks.iter().position(|n| n.name == net_name));
        let Some(net) = found else {
            let names: Vec<&str> = self
                .model
                .networks
                .iter()
                .map(|n| n.name.as_str())
                .collect();
            let help = did_you_mean(&net_name, names.iter().copied(), || {
                "declare it with `network NAME { … }`".into()
            });
            self.error(
                Diagnostic::new(
                    Code::NameUnknown,
                    p.head.span,
                    format!("unknown network `{net_name}`"),
                )
                .label("no such network")
                .help(help),
            );
            return None;
        };
        let layers = &self.model.networks[net].layers;
        let Some(li) = layers.iter().position(|l| l.name == layer.name) else {
            let names: Vec<String> = layers.iter().map(|l| l.name.clone()).collect();
            let help = did_you_mean(&layer.name, names.iter().map(|s| s.as_str()), || {
                format!("its layers are {}", names.join(", "))
            });
            self.error(
                Diagnostic::new(
                    Code::NameUnknown,
                    layer.span,
                    format!("network `{}` has no layer `{}`", p.head.name, layer.name),
                )
                .label("no such layer")
                .help(help),
            );
            return None;
        };
        let size = layers[li].size;
        let neuron = match index {
            Some(i) => {
                let k = self.eval_integer(i, scope)?;
                if k < 0 || k as usize >= size {
                    self.error(
                        Diagnostic::new(
                            Code::ValueRange,
                            i.span,
                            format!(
                                "layer `{}` has {size} neurons; index {k} is out of range",
                                layer.name
                            ),
                        )
                        .label("out of range"),
                    );
                    return None;
                }
                k as u32
            }
            None if size == 1 => 0,
            None => {
                self.error(
                    Diagnostic::new(
                        Code::SelectorNotOne,
                        p.span,
                        format!("layer `{}` has {size} neurons; say which", layer.name),
                    )
                    .label("which neuron?")
                    .help(format!("write `{}.{}[0]`", p.head.name, layer.name)),
                );
                return None;
            }
        };
        Some((net as u32, li as u32, neuron))
    }

    fn experiment(&mut self, x: &'a ast::Named, scope: &Scope) {
        let mut p = Props::new(&x.body, "experiment", keys::EXPERIMENT);
        let runs = p
            .require(self, "runs", "300")
            .and_then(|r| self.prop_count(r, 1, 10_000_000, scope));
        let train = p
            .require(self, "train", "150")
            .and_then(|r| self.prop_count(r, 1, 10_000_000, scope));
        let validate = match p.get(self, "validate") {
            Some(v) => self.prop_count(v, 0, 10_000_000, scope),
            None => runs.zip(train).map(|(r, t)| (r - t).max(0)),
        };
        let target = p.require(self, "target", "PARAMETER").and_then(|t| {
            let e = self.one_arg(t)?;
            match &e.kind {
                ExprKind::Path(path)
                    if path
                        .as_name()
                        .is_some_and(|n| self.params.contains(&n.name)) =>
                {
                    Some(path.head.name.clone())
                }
                _ => {
                    let text = super::params::source_text(self.sources, e.span);
                    let help = did_you_mean(&text, self.params.names(), || {
                        "the target is a parameter declared with `param`".into()
                    });
                    self.error(
                        Diagnostic::new(
                            Code::NameUnknown,
                            e.span,
                            format!("the target `{text}` is not a parameter"),
                        )
                        .label("not a parameter")
                        .help(help),
                    );
                    None
                }
            }
        });
        let target_normalize = match p.get(self, "normalize") {
            Some(n) => match self.prop_keyword(n, &["minmax", "none"]) {
                Some("none") => Normalize::None,
                _ => Normalize::MinMax,
            },
            None => Normalize::MinMax,
        };
        let network = match p.get(self, "network") {
            Some(n) => {
                let e = self.one_arg(n);
                e.and_then(|e| {
                    let text = super::params::source_text(self.sources, e.span);
                    match self.model.networks.iter().position(|n| n.name == text) {
                        Some(i) => Some(i as u32),
                        None => {
                            let names: Vec<&str> = self
                                .model
                                .networks
                                .iter()
                                .map(|n| n.name.as_str())
                                .collect();
                            let help = did_you_mean(&text, names.iter().copied(), || {
                                "declare it with `network NAME { … }`".into()
                            });
                            self.error(
                                Diagnostic::new(
                                    Code::NameUnknown,
                                    e.span,
                                    format!("unknown network `{text}`"),
                                )
                                .label("no such network")
                                .help(help),
                            );
                            None
                        }
                    }
                })
            }
            None if self.model.networks.len() == 1 => Some(0),
            None => {
                self.error(
                    Diagnostic::new(
                        Code::PropertyMissing,
                        x.name.span,
                        "this experiment needs `network`",
                    )
                    .label("which network is trained?")
                    .help("add `network NAME`"),
                );
                None
            }
        };
        let mut populations = Vec::new();
        for b in p.blocks("population") {
            let Some(name) = &b.name else {
                self.error(
                    Diagnostic::new(
                        Code::PropertyMissing,
                        b.kind.span,
                        "a population needs a name",
                    )
                    .label("unnamed")
                    .help("write `population soft { … }`"),
                );
                continue;
            };
            let mut bp = Props::new(&b.body, "population", keys::POPULATION);
            let mut overrides = Vec::new();
            for a in bp.assignments() {
                if !self.params.contains(&a.name.name) {
                    let help = did_you_mean(&a.name.name, self.params.names(), || {
                        "a population sets parameters declared with `param`".into()
                    });
                    self.error(
                        Diagnostic::new(
                            Code::NameUnknown,
                            a.name.span,
                            format!("unknown parameter `{}`", a.name.name),
                        )
                        .label("not a parameter")
                        .help(help),
                    );
                    continue;
                }
                // Checked here, nominally, so `dmp check` catches what a run
                // of this population would trip on.
                self.check_override(&a.name, &a.value);
                overrides.push((
                    a.name.name.clone(),
                    super::params::source_text(self.sources, a.value.span),
                ));
            }
            bp.finish(self);
            if populations.iter().any(|q: &Population| q.name == name.name) {
                self.error(
                    Diagnostic::new(
                        Code::NameDuplicate,
                        name.span,
                        format!("population `{}` is defined twice", name.name),
                    )
                    .label("defined again here")
                    .help("give each population its own name"),
                );
                continue;
            }
            populations.push(Population {
                name: name.name.clone(),
                overrides,
            });
        }
        let blocks = p.blocks("training");
        if let Some(extra) = blocks.get(1) {
            self.error(
                Diagnostic::new(
                    Code::PropertyDuplicate,
                    extra.kind.span,
                    "an experiment has one `training` block",
                )
                .label("a second `training` block")
                .help("merge the two blocks")
                .note(blocks[0].kind.span, "the first one"),
            );
        }
        let training = match blocks.as_slice() {
            [] => Some(Training {
                batch: 100,
                epochs: 1000,
                optimizer: Optimizer::Adam {
                    beta1: 0.9,
                    beta2: 0.999,
                },
                learning_rate: 0.01,
                loss: Loss::Mse,
                restarts: 1,
            }),
            [t, ..] => self.training(t, scope),
        };
        let outcome = self.outcome_blocks(&mut p, &populations, scope);
        p.finish(self);
        let (Some(runs), Some(train), Some(validate), Some(target), Some(network), Some(training)) =
            (runs, train, validate, target, network, training)
        else {
            return;
        };
        if train + validate > runs {
            self.error(
                Diagnostic::new(
                    Code::ValueRange,
                    x.name.span,
                    format!("train ({train}) + validate ({validate}) exceed the {runs} runs"),
                )
                .label("more runs used than made")
                .help("raise `runs` or lower `train`/`validate`"),
            );
            return;
        }
        if let Some(prev) = self
            .model
            .experiments
            .iter()
            .position(|e| e.name == x.name.name)
        {
            let prev = self.experiment_spans[prev];
            self.error(super::build::duplicate("experiment", &x.name, prev));
            return;
        }
        self.experiment_spans.push(x.name.span);
        self.model.experiments.push(Experiment {
            name: x.name.name.clone(),
            runs: runs as usize,
            train: train as usize,
            validate: validate as usize,
            populations,
            target,
            target_normalize,
            network,
            training,
            outcome,
        });
    }

    fn training(&mut self, t: &'a ast::Block, scope: &Scope) -> Option<Training> {
        let mut p = Props::new(&t.body, "training", keys::TRAINING);
        let batch = match p.get(self, "batch") {
            Some(b) => self.prop_count(b, 1, 1_000_000, scope),
            None => Some(100),
        };
        let epochs = match p.get(self, "epochs") {
            Some(b) => self.prop_count(b, 1, 100_000_000, scope),
            None => Some(1000),
        };
        let lr = match p.get(self, "learning_rate") {
            Some(l) => self.prop_positive(l, Dimension::NONE, true, scope),
            None => Some(0.01),
        };
        let momentum_prop = p.get(self, "momentum");
        let momentum = match momentum_prop {
            Some(m) => match self.prop_scalar(m, Dimension::NONE, scope) {
                Some(x) if !(0.0..1.0).contains(&x) => {
                    self.error(
                        Diagnostic::new(
                            Code::ValueRange,
                            m.span,
                            format!("`momentum` must lie in [0, 1), found {x}"),
                        )
                        .label("out of range")
                        .help("typical values are 0.9 or 0.99"),
                    );
                    None
                }
                x => x,
            },
            None => Some(0.0),
        };
        let optimizer = match p.get(self, "optimizer") {
            Some(o) => match self.prop_keyword(o, &["sgd", "adam"]) {
                Some("sgd") => momentum.map(|m| Optimizer::Sgd { momentum: m }),
                Some(_) if momentum_prop.is_some() => {
                    let m = momentum_prop.expect("checked");
                    self.error(
                        Diagnostic::new(
                            Code::PropertyConflict,
                            m.key.span,
                            "`momentum` applies to `optimizer sgd` only",
                        )
                        .label("not used by adam")
                        .help("remove it, or use `optimizer sgd`"),
                    );
                    None
                }
                Some(_) => Some(Optimizer::Adam {
                    beta1: 0.9,
                    beta2: 0.999,
                }),
                None => None,
            },
            None => Some(Optimizer::Adam {
                beta1: 0.9,
                beta2: 0.999,
            }),
        };
        let loss = match p.get(self, "loss") {
            Some(l) => match self.prop_keyword(l, &["mse", "cross_entropy"]) {
                Some("mse") => Some(Loss::Mse),
                Some(_) => Some(Loss::CrossEntropy),
                None => None,
            },
            None => Some(Loss::Mse),
        };
        let restarts = match p.get(self, "restarts") {
            Some(r) => self.prop_count(r, 1, 1000, scope),
            None => Some(1),
        };
        p.finish(self);
        Some(Training {
            batch: batch? as usize,
            epochs: epochs? as usize,
            optimizer: optimizer?,
            learning_rate: lr?,
            loss: loss?,
            restarts: restarts? as usize,
        })
    }
}

/// The particles in order, each once.
fn dedupe(v: Vec<u32>) -> Vec<u32> {
    let mut seen = std::collections::HashSet::new();
    v.into_iter().filter(|x| seen.insert(*x)).collect()
}

/// `name` as written inside the current instance (`cell.name`).
pub(super) fn qualified_name(scope: &Scope, name: &str) -> String {
    qualified(scope, name)
}

fn qualified(scope: &Scope, name: &str) -> String {
    if scope.prefix.is_empty() {
        name.to_string()
    } else {
        format!("{}.{name}", PathDisplay(&scope.prefix))
    }
}

/// The angle at `b` between `b→a` and `b→c`, rad.
pub(super) fn angle_at(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> f64 {
    let u = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let v = [c[0] - b[0], c[1] - b[1], c[2] - b[2]];
    let cross = [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ];
    let sin = (cross[0] * cross[0] + cross[1] * cross[1] + cross[2] * cross[2]).sqrt();
    let cos = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    // atan2 keeps full precision near 0 and π, where acos does not.
    sin.atan2(cos)
}
