//! Top-level parameters: declaration, overrides, lazy evaluation in
//! dependency order, and sampling of distributions per run.
//!
//! Each parameter draws from its own random stream, seeded from the scene
//! seed, the run index and the parameter's name, so a value depends on
//! nothing else: adding a parameter never changes another's draw.
//!
//! A parameter's dependencies are evaluated before it, walking the graph
//! with an explicit stack: a chain of any length (`p1 = p0 + 1`, `p2 = p1 +
//! 1`, …, written in either order) takes no stack depth, and lookups go
//! through a hash index, so a scene of n parameters checks in O(n).

use std::collections::HashMap;

use rand::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::diagnostics::{did_you_mean, Diagnostic, Sources};
use crate::syntax::ast::{Expr, ExprKind, Ident, Segment};
use crate::syntax::Span;

use super::build::Builder;
use super::catalogue;
use super::types::{Distribution, Parameter, Realization};
use super::value::Value;

#[derive(Debug, Clone)]
enum State {
    Pending,
    Evaluating,
    Done(Value),
    Failed,
}

#[derive(Debug)]
struct Slot<'a> {
    name: Ident,
    expr: &'a Expr,
    /// The definition in the scene, when `expr` overrides it.
    original: &'a Expr,
    overridden: bool,
    state: State,
    random: bool,
    distribution: Option<Distribution>,
}

/// The random stream of one parameter's evaluation.
#[derive(Debug)]
pub(super) struct Draws {
    rng: ChaCha8Rng,
    /// Nominal builds take each distribution's mean.
    nominal: bool,
    /// Whether a distribution was drawn.
    pub random: bool,
    /// The distribution, when the whole expression is one.
    pub top: Option<Distribution>,
    /// Span of the whole definition.
    pub root: Span,
}

impl Draws {
    fn unit(&mut self) -> f64 {
        // 53 random bits → [0, 1).
        (self.rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A draw from `d` (its mean in a nominal build).
    pub fn sample(&mut self, d: Distribution) -> f64 {
        self.random = true;
        match d {
            Distribution::Uniform { lo, hi } if self.nominal => 0.5 * (lo + hi),
            Distribution::Normal { mean, .. } if self.nominal => mean,
            Distribution::Uniform { lo, hi } => lo + (hi - lo) * self.unit(),
            Distribution::Normal { mean, sd } => {
                // Box–Muller; 1 − u keeps the logarithm finite.
                let u1 = 1.0 - self.unit();
                let u2 = self.unit();
                mean + sd * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
            }
        }
    }
}

/// FNV-1a, 64-bit: a hash whose value never changes between builds.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

fn stream_seed(seed: u64, run: u64, name: &str) -> u64 {
    let mut bytes = seed.to_le_bytes().to_vec();
    bytes.extend_from_slice(&run.to_le_bytes());
    bytes.extend_from_slice(name.as_bytes());
    fnv1a(&bytes)
}

/// A named random stream of a run other than a parameter's (a
/// generator's thermal velocities): seeded, as a parameter's is, from the
/// seed, the run index and its name, so its draws depend on nothing else.
#[derive(Debug)]
pub(super) struct Stream(ChaCha8Rng);

impl Stream {
    pub fn new(seed: u64, run: u64, name: &str) -> Stream {
        Stream(ChaCha8Rng::seed_from_u64(stream_seed(seed, run, name)))
    }

    /// A standard normal number (Box–Muller, as a parameter's `±` draws).
    pub fn normal(&mut self) -> f64 {
        let mut unit = || (self.0.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
        let u1 = 1.0 - unit();
        let u2 = unit();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

/// The parameter table.
#[derive(Debug)]
pub(super) struct Params<'a> {
    slots: Vec<Slot<'a>>,
    /// Slot of each name.
    by_name: HashMap<String, usize>,
    realization: Realization,
    /// The seed in force (the realization's, or the scene's).
    pub seed: u64,
    /// Streams of the parameters being evaluated, innermost last.
    pub stack: Vec<Draws>,
}

impl<'a> Params<'a> {
    pub fn new(realization: Realization) -> Params<'a> {
        Params {
            slots: vec![],
            by_name: HashMap::new(),
            seed: realization.seed.unwrap_or(0),
            realization,
            stack: vec![],
        }
    }

    fn index(&self, name: &str) -> Option<usize> {
        self.by_name.get(name).copied()
    }

    /// Declare a parameter; on a duplicate, returns the first one's span.
    pub fn declare(&mut self, name: &Ident, expr: &'a Expr) -> Result<(), Span> {
        if let Some(i) = self.index(&name.name) {
            return Err(self.slots[i].name.span);
        }
        self.by_name.insert(name.name.clone(), self.slots.len());
        self.slots.push(Slot {
            name: name.clone(),
            expr,
            original: expr,
            overridden: false,
            state: State::Pending,
            random: false,
            distribution: None,
        });
        Ok(())
    }

    /// Replace a parameter's definition (`--set` or a population).
    pub fn replace(&mut self, name: &Ident, expr: &'a Expr) -> Result<(), Diagnostic> {
        match self.index(&name.name) {
            Some(i) => {
                self.slots[i].expr = expr;
                self.slots[i].overridden = true;
                Ok(())
            }
            None => {
                let help = did_you_mean(&name.name, self.names(), || {
                    "only parameters declared with `param` can be set".into()
                });
                Err(catalogue::unknown_name(
                    name.span,
                    "parameter",
                    &name.name,
                    "not a parameter",
                    help,
                ))
            }
        }
    }

    /// Names of all parameters.
    pub fn names(&self) -> impl Iterator<Item = &str> + Clone {
        self.slots.iter().map(|s| s.name.name.as_str())
    }

    /// Whether `name` is a parameter.
    pub fn contains(&self, name: &str) -> bool {
        self.index(name).is_some()
    }

    /// The parameters with their values, in declaration order.
    pub fn finish(&self, sources: &Sources) -> Vec<Parameter> {
        self.slots
            .iter()
            .filter_map(|s| match &s.state {
                State::Done(v) => Some(Parameter {
                    name: s.name.name.clone(),
                    dimension: v.dimension().unwrap_or_default(),
                    value: v.numbers(),
                    source: source_text(sources, s.expr.span),
                    distribution: s.distribution,
                    random: s.random,
                    overridden: s.overridden,
                }),
                _ => None,
            })
            .collect()
    }
}

impl<'a> Builder<'a> {
    /// The value of a parameter, evaluating it (and what it depends on) on
    /// first use. `None` after reporting an error.
    pub(super) fn param(&mut self, name: &Ident) -> Option<Value> {
        let i = self.params.index(&name.name)?;
        if matches!(self.params.slots[i].state, State::Pending) {
            self.dependencies_first(i);
        }
        self.param_at(i, name)
    }

    /// Evaluate the pending parameters slot `root` uses, deepest first, so
    /// that evaluating each finds what it reads already done. A use of a
    /// parameter whose own dependencies are still being walked closes a
    /// cycle: it is reported here, once, and that parameter fails.
    fn dependencies_first(&mut self, root: usize) {
        // Each entry: a slot and the uses of other parameters still to
        // visit, in the order evaluation would meet them (reversed, to pop).
        let mut walk: Vec<(usize, Vec<(usize, Ident)>)> = vec![(root, self.uses(root))];
        let mut walking = std::collections::HashSet::from([root]);
        while let Some((slot, uses)) = walk.last_mut() {
            let slot = *slot;
            let Some((dep, at)) = uses.pop() else {
                walk.pop();
                walking.remove(&slot);
                if slot != root {
                    let name = self.params.slots[slot].name.clone();
                    self.param_at(slot, &name);
                }
                continue;
            };
            if walking.contains(&dep) {
                if matches!(self.params.slots[dep].state, State::Pending) {
                    self.cycle(dep, &at);
                }
            } else if matches!(self.params.slots[dep].state, State::Pending) {
                walking.insert(dep);
                let next = self.uses(dep);
                walk.push((dep, next));
            }
        }
    }

    /// The parameters slot `i`'s definition (and, when overridden, the
    /// scene's own definition, which is evaluated for its dimension) reads,
    /// last first.
    fn uses(&self, i: usize) -> Vec<(usize, Ident)> {
        let slot = &self.params.slots[i];
        let mut out = Vec::new();
        let mut todo: Vec<&Expr> = vec![slot.original];
        if slot.overridden {
            todo.push(slot.expr);
        }
        // Depth-first, left to right: the order evaluation reads names in.
        while let Some(e) = todo.pop() {
            match &e.kind {
                ExprKind::Number { .. } | ExprKind::Bool(_) | ExprKind::Str(_) => {}
                ExprKind::Path(p) => {
                    if let Some(n) = p.as_name() {
                        if let Some(j) = self.params.index(&n.name) {
                            out.push((j, n.clone()));
                        }
                    }
                    for seg in p.segments.iter().rev() {
                        if let Segment::Index(x) = seg {
                            todo.push(x);
                        }
                    }
                }
                ExprKind::Call { args, .. } => todo.extend(args.iter().rev().map(|a| &a.value)),
                ExprKind::Vector(v) => todo.extend(v.iter().rev()),
                ExprKind::Neg(x) => todo.push(x),
                ExprKind::Binary { lhs, rhs, .. } => todo.extend([&**rhs, &**lhs]),
                ExprKind::PlusMinus { center, spread } => todo.extend([&**spread, &**center]),
            }
        }
        out.reverse();
        out
    }

    /// Report that the use `at` of slot `i` closes a cycle, and fail it.
    fn cycle(&mut self, i: usize, at: &Ident) {
        let def = self.params.slots[i].name.span;
        self.error(catalogue::param_cycle(at, def));
        self.params.slots[i].state = State::Failed;
    }

    /// The value of slot `i`, evaluating its definition if it is pending
    /// (`name` is the use that asks, for a cycle's report).
    fn param_at(&mut self, i: usize, name: &Ident) -> Option<Value> {
        match self.params.slots[i].state.clone() {
            State::Done(v) => return Some(v),
            State::Failed => return None,
            State::Evaluating => {
                self.cycle(i, name);
                return None;
            }
            State::Pending => {}
        }
        self.params.slots[i].state = State::Evaluating;
        let r = &self.params.realization;
        let nominal = r.run_index.is_none();
        let seed = stream_seed(self.params.seed, r.run_index.unwrap_or(0), &name.name);
        let expr = self.params.slots[i].expr;
        self.params.stack.push(Draws {
            rng: ChaCha8Rng::seed_from_u64(seed),
            nominal,
            random: false,
            top: None,
            root: expr.span,
        });
        let global = Self::global_scope();
        let v = self.eval(expr, &global);
        let draws = self.params.stack.pop().expect("pushed above");
        let slot = &mut self.params.slots[i];
        // A cycle found below may have failed this slot already.
        if matches!(slot.state, State::Failed) {
            return None;
        }
        slot.random = draws.random;
        slot.distribution = draws.top;
        let (overridden, original) = (slot.overridden, slot.original);
        let v = match v {
            // An override keeps the dimension of the scene's definition.
            Some(v) if overridden => {
                self.params.stack.push(Draws {
                    rng: ChaCha8Rng::seed_from_u64(seed),
                    nominal: true,
                    random: false,
                    top: None,
                    root: original.span,
                });
                let o = self.eval(original, &global);
                self.params.stack.pop();
                match o.and_then(|o| o.dimension()) {
                    Some(d) if v.dimension() != Some(d) => {
                        let found = v.dimension().unwrap_or_default();
                        self.error(
                            super::catalogue::wrong_dimension(expr.span, d, found, "")
                                .note(original.span, "the parameter's definition"),
                        );
                        None
                    }
                    _ => Some(v),
                }
            }
            v => v,
        };
        let slot = &mut self.params.slots[i];
        match v {
            Some(v) => {
                slot.state = State::Done(v.clone());
                Some(v)
            }
            None => {
                slot.state = State::Failed;
                None
            }
        }
    }

    /// Check a population's replacement for a parameter: it must evaluate,
    /// and keep the dimension of the parameter's definition.
    pub(super) fn check_override(&mut self, name: &Ident, expr: &Expr) {
        let Some(current) = self.param(name) else {
            return;
        };
        self.params.stack.push(Draws {
            rng: ChaCha8Rng::seed_from_u64(0),
            nominal: true,
            random: false,
            top: None,
            root: expr.span,
        });
        let global = Self::global_scope();
        let v = self.eval(expr, &global);
        self.params.stack.pop();
        if let (Some(v), Some(d)) = (v, current.dimension()) {
            if v.dimension() != Some(d) {
                let found = v.dimension().unwrap_or_default();
                self.error(super::catalogue::wrong_dimension(
                    expr.span,
                    d,
                    found,
                    &format!("`{}` is {d}", name.name),
                ));
            }
        }
    }

    /// Evaluate the parameters nothing referred to, so their errors show.
    pub(super) fn evaluate_unused_params(&mut self) {
        for i in 0..self.params.slots.len() {
            if matches!(self.params.slots[i].state, State::Pending) {
                let name = self.params.slots[i].name.clone();
                self.param(&name);
            }
        }
    }
}

/// The text a span covers.
pub(super) fn source_text(sources: &Sources, span: Span) -> String {
    let text = &sources.get(span.file).text;
    text.get(span.start as usize..span.end as usize)
        .unwrap_or_default()
        .to_string()
}
