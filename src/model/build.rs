//! The builder: AST of all files → [`Model`] for one realization.
//!
//! It runs in two passes. The first walks the statements, evaluates
//! parameters on demand, instances components and loops and generates every
//! particle and group. Statements that refer to groups (bonds, kernels,
//! fixes, sensors, networks, switches, experiments) are kept with their scope
//! and resolved in the second pass ([`super::resolve`]), once every particle
//! exists, so that the order of statements never matters.

use std::collections::HashMap;
use std::rc::Rc;

use crate::diagnostics::{Diagnostic, Sink, Sources};
use crate::syntax::ast::{self, Expr, Ident, Item, Stmt};
use crate::syntax::Span;

use super::catalogue;
use super::geometry::Transform;
use super::groups::{GroupTree, Key, PathIndex};
use super::params::Params;
use super::types::*;
use super::value::Value;

/// A lexical frame: local bindings, the instance path and the transform.
#[derive(Debug)]
pub(super) struct Frame {
    pub vars: HashMap<String, Value>,
    pub parent: Option<Scope>,
    pub prefix: Vec<Key>,
    pub transform: Transform,
    /// Components being placed, innermost last (for recursion errors).
    pub placing: Vec<String>,
}

pub(super) type Scope = Rc<Frame>;

/// A `group x = selection` statement, resolved on first use.
pub(super) struct Alias<'a> {
    pub path: Vec<Key>,
    pub expr: &'a Expr,
    pub scope: Scope,
    pub name: Span,
    /// 0 pending, 1 being resolved, 2 done.
    pub state: u8,
}

/// Indices over the builder's selections and failed groups, kept in step
/// with the lists (which only grow) by [`Builder::sync_group_indices`].
#[derive(Default)]
pub(super) struct GroupLookup {
    /// The paths of `aliases[..aliases]`, with their positions.
    pub alias_paths: PathIndex,
    pub aliases: usize,
    /// The paths of `poisoned[..poisoned]`, as a trie and as a set.
    pub poisoned_paths: PathIndex,
    pub poisoned_set: std::collections::HashSet<Vec<Key>>,
    pub poisoned: usize,
    /// Selections being resolved because a selection uses them.
    pub nested: usize,
    /// No alias before this one is still pending or being resolved.
    pub first_open: usize,
}

/// A statement kept for the second pass with the scope it appeared in.
pub(super) struct Deferred<'a> {
    pub stmt: &'a Stmt,
    pub scope: Scope,
}

pub(super) struct Builder<'a> {
    pub sources: &'a Sources,
    pub sink: Sink,
    pub dim: usize,
    pub params: Params<'a>,
    pub types: Vec<ParticleType>,
    pub type_index: HashMap<String, u32>,
    pub type_spans: Vec<Span>,
    pub components: HashMap<String, &'a ast::Component>,
    pub particles: Particles,
    pub groups: GroupTree,
    pub deferred: Vec<Deferred<'a>>,
    pub aliases: Vec<Alias<'a>>,
    /// The paths of `aliases`, to find a name defined twice without a scan.
    pub alias_paths: std::collections::HashSet<Vec<Key>>,
    /// Groups left empty by an error already reported: selecting them
    /// reports nothing more.
    pub poisoned: Vec<Vec<Key>>,
    /// Indices over `aliases` and `poisoned`, so that a selection finds
    /// what it matches without scanning every group: see
    /// [`Self::sync_group_indices`].
    pub lookup: GroupLookup,
    pub iterations: usize,
    /// Paths of the interactions, parallel to `model.interactions`.
    pub interaction_keys: Vec<Vec<Key>>,
    /// The same, for duplicate checks.
    pub interaction_set: std::collections::HashSet<Vec<Key>>,
    /// Name spans of the networks and experiments built, parallel to the model's lists.
    pub network_spans: Vec<Span>,
    pub experiment_spans: Vec<Span>,
    /// The same, of the reinforcement-learning experiments.
    pub learning_spans: Vec<Span>,
    /// Name spans of the fields built, parallel to the model's list.
    pub field_spans: Vec<Span>,
    /// The instance path of each copy of an `each` network, by network
    /// index: an experiment's reward is read inside it.
    pub agent_prefixes: HashMap<usize, Vec<Key>>,
    /// Full names of every sensor declared, built or not: a reference to one
    /// that failed to build is no new error.
    pub declared_sensors: std::collections::HashSet<String>,
    /// Names of every experiment declared, built or not, in order, and
    /// whether it has an `outcome` block (what `stop when decided` reads:
    /// one that failed to build is no new error).
    pub declared_experiments: Vec<(String, bool)>,
    /// Groups made by `ring`: `along` them closes the loop.
    pub rings: std::collections::HashSet<Vec<Key>>,
    /// While a reward is compiled: the memory slots its `change(…)`s took
    /// so far; `None` elsewhere, where `change` is refused.
    pub change_slots: Option<u32>,
    /// While a field is compiled: the coordinates `x`, `y`, `z` are live
    /// (the position it is read at); elsewhere they are ordinary names.
    pub coordinates: bool,
    pub model: Model,
}

impl<'a> Builder<'a> {
    pub fn new(sources: &'a Sources, realization: Realization) -> Builder<'a> {
        Builder {
            sources,
            sink: Sink::default(),
            dim: 2,
            params: Params::new(realization.clone()),
            types: vec![],
            type_index: HashMap::new(),
            type_spans: vec![],
            components: HashMap::new(),
            particles: Particles::default(),
            groups: GroupTree::new(),
            deferred: vec![],
            aliases: vec![],
            alias_paths: Default::default(),
            poisoned: vec![],
            lookup: GroupLookup::default(),
            iterations: 0,
            interaction_keys: vec![],
            interaction_set: Default::default(),
            network_spans: vec![],
            experiment_spans: vec![],
            learning_spans: vec![],
            field_spans: vec![],
            agent_prefixes: HashMap::new(),
            declared_sensors: Default::default(),
            declared_experiments: vec![],
            rings: Default::default(),
            change_slots: None,
            coordinates: false,
            model: Model {
                scene: Scene {
                    name: String::new(),
                    dimension: 2,
                    axes: vec![],
                    timestep: 0.0,
                    steps: 0,
                    integrator: Integrator::Verlet,
                    output: String::new(),
                    trajectory_every: None,
                    trajectory_formats: vec![],
                    signal_formats: vec![],
                    skin: 0.0,
                    max_stretch: 0.5,
                    seed: 0,
                    hash: String::new(),
                },
                realization,
                parameters: vec![],
                types: vec![],
                particles: Particles::default(),
                groups: vec![],
                interactions: vec![],
                bonds: vec![],
                angles: vec![],
                dihedrals: vec![],
                pairs: vec![],
                fixes: vec![],
                sensors: vec![],
                fields: vec![],
                networks: vec![],
                switches: vec![],
                drives: vec![],
                stops: vec![],
                transitions: vec![],
                experiments: vec![],
                learning: vec![],
            },
        }
    }

    pub fn error(&mut self, d: Diagnostic) {
        self.sink.push(d);
    }

    /// `all` always means every particle, so no group may take that name.
    pub fn reserved_group_name(&mut self, name: &Ident) -> bool {
        if name.name != "all" {
            return false;
        }
        self.error(catalogue::reserved_all(name.span));
        true
    }

    pub fn global_scope() -> Scope {
        Rc::new(Frame {
            vars: HashMap::new(),
            parent: None,
            prefix: vec![],
            transform: Transform::identity(),
            placing: vec![],
        })
    }

    /// Build everything from the items of all files (imports already
    /// expanded, in load order).
    pub fn build(
        mut self,
        items: &[&'a Item],
        overrides: &'a [(Ident, Expr)],
    ) -> Result<Model, Vec<Diagnostic>> {
        // Declarations first: names are global and order-free.
        let mut scene: Option<&'a ast::Named> = None;
        for item in items {
            match item {
                Item::Param(b) => self.declare_param(b),
                Item::Component(c) => {
                    if let Some(prev) = self.components.get(&c.name.name) {
                        let prev = prev.name.span;
                        self.error(catalogue::duplicate_name("component", &c.name, prev));
                    } else {
                        self.components.insert(c.name.name.clone(), c);
                    }
                }
                Item::Scene(s) => {
                    if let Some(prev) = scene {
                        self.error(catalogue::second_scene(&s.name, prev.name.span));
                    } else {
                        scene = Some(s);
                    }
                }
                _ => {}
            }
        }
        self.apply_overrides(items, overrides);

        let global = Self::global_scope();
        match scene {
            Some(s) => self.scene(s, &global),
            None => self.error(catalogue::missing_scene()),
        }
        for item in items {
            if let Item::Type(t) = item {
                self.declare_type(t, &global);
            }
        }
        // Fields before any sensor reads one.
        for item in items {
            if let Item::Field(f) = item {
                self.field(f, &global);
            }
        }

        // First pass: geometry.
        let stmts: Vec<&'a Stmt> = items
            .iter()
            .filter_map(|i| match i {
                Item::Stmt(s) => Some(s),
                _ => None,
            })
            .collect();
        self.walk(&stmts, &global);

        // Second pass: everything that refers to groups.
        self.resolve_all();

        // Parameters nobody used are still checked and reported.
        self.evaluate_unused_params();
        let parameters = self.params.finish(self.sources);

        if !self.sink.is_empty() {
            return Err(self.sink.into_sorted());
        }
        let mut model = self.model;
        model.parameters = parameters;
        model.types = self.types;
        model.particles = self.particles;
        model.groups = self
            .groups
            .nodes()
            .map(|n| Group {
                path: super::groups::PathDisplay(&n.path).to_string(),
                members: n.members.clone(),
            })
            .collect();
        Ok(model)
    }

    fn declare_param(&mut self, b: &'a ast::Binding) {
        if super::eval::CONSTANTS
            .iter()
            .any(|(c, _, _)| *c == b.name.name)
        {
            self.error(catalogue::reserved_constant(&b.name));
            return;
        }
        if let Err(prev) = self.params.declare(&b.name, &b.value) {
            self.error(catalogue::duplicate_name("parameter", &b.name, prev));
        }
    }

    fn apply_overrides(&mut self, items: &[&'a Item], overrides: &'a [(Ident, Expr)]) {
        // A population's assignments replace parameter definitions.
        if let Some(pop) = self.model.realization.population.clone() {
            let mut found = false;
            for item in items {
                let Item::Stmt(Stmt::Experiment(e)) = item else {
                    continue;
                };
                for entry in &e.body.entries {
                    let ast::Entry::Block(b) = entry else {
                        continue;
                    };
                    if b.kind.name != "population" || b.name.as_ref().map(|n| &n.name) != Some(&pop)
                    {
                        continue;
                    }
                    found = true;
                    for entry in &b.body.entries {
                        if let ast::Entry::Assign(a) = entry {
                            if let Err(d) = self.params.replace(&a.name, &a.value) {
                                self.error(d);
                            }
                        }
                    }
                }
            }
            if !found {
                self.error(catalogue::unknown_population(&pop));
            }
        }
        for (name, value) in overrides {
            if let Err(d) = self.params.replace(name, value) {
                self.error(d);
            }
        }
    }

    /// Walk statements: `let` bindings first (in order), then the rest.
    pub fn walk(&mut self, stmts: &[&'a Stmt], scope: &Scope) {
        let mut vars = HashMap::new();
        let has_lets = stmts.iter().any(|s| matches!(s, Stmt::Let(_)));
        let scope = if has_lets {
            let frame = Rc::new(Frame {
                vars: HashMap::new(),
                parent: Some(scope.clone()),
                prefix: scope.prefix.clone(),
                transform: scope.transform,
                placing: scope.placing.clone(),
            });
            let mut current = frame;
            for s in stmts {
                if let Stmt::Let(b) = s {
                    if vars.contains_key(&b.name.name) {
                        self.error(catalogue::duplicate_binding(&b.name));
                        continue;
                    }
                    if let Some(v) = self.eval(&b.value, &current) {
                        vars.insert(b.name.name.clone(), v);
                        current = Rc::new(Frame {
                            vars: vars.clone(),
                            parent: Some(scope.clone()),
                            prefix: scope.prefix.clone(),
                            transform: scope.transform,
                            placing: scope.placing.clone(),
                        });
                    } else {
                        // Poison the name so that uses do not report it as unknown.
                        vars.insert(b.name.name.clone(), Value::Str(POISON.into()));
                    }
                }
            }
            Rc::new(Frame {
                vars,
                parent: Some(scope.clone()),
                prefix: scope.prefix.clone(),
                transform: scope.transform,
                placing: scope.placing.clone(),
            })
        } else {
            scope.clone()
        };
        for s in stmts {
            self.stmt(s, &scope);
        }
    }

    fn stmt(&mut self, s: &'a Stmt, scope: &Scope) {
        match s {
            Stmt::Let(_) => {}
            Stmt::Place(p) => self.place(p, scope),
            Stmt::For(f) => self.for_loop(f, scope),
            Stmt::Group(g) if self.reserved_group_name(&g.name) => {}
            Stmt::Group(g) => match &g.content {
                ast::GroupContent::Body(body) => {
                    let mut prefix = scope.prefix.clone();
                    prefix.push(Key::Name(g.name.name.clone()));
                    if self.groups.exists(&prefix) {
                        self.error(catalogue::duplicate_group(&g.name, &prefix));
                    }
                    self.groups.ensure(&prefix);
                    let inner = child(scope, prefix, scope.transform);
                    let body: Vec<&Stmt> = body.iter().collect();
                    self.walk(&body, &inner);
                }
                ast::GroupContent::Select(_) => self.defer(s, scope),
            },
            Stmt::Generator(g) => self.generator(g, scope),
            _ => self.defer(s, scope),
        }
    }

    fn defer(&mut self, stmt: &'a Stmt, scope: &Scope) {
        self.deferred.push(Deferred {
            stmt,
            scope: scope.clone(),
        });
    }
}

/// Value a failed `let` leaves behind so that its uses stay quiet.
pub(super) const POISON: &str = "\u{0}poison";

pub(super) fn child(scope: &Scope, prefix: Vec<Key>, transform: Transform) -> Scope {
    Rc::new(Frame {
        vars: HashMap::new(),
        parent: Some(scope.clone()),
        prefix,
        transform,
        placing: scope.placing.clone(),
    })
}

/// The IR holds its own comparison, so that it imports nothing from the syntax.
impl From<crate::syntax::ast::Compare> for super::Compare {
    fn from(c: crate::syntax::ast::Compare) -> super::Compare {
        use crate::syntax::ast::Compare as C;
        match c {
            C::Less => super::Compare::Less,
            C::LessEq => super::Compare::LessEq,
            C::Greater => super::Compare::Greater,
            C::GreaterEq => super::Compare::GreaterEq,
        }
    }
}
