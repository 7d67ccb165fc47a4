//! Interactions in general: their names, the particles they join (`along`,
//! `between`, `on`) and the dispatch to each kind's resolver.

use crate::diagnostics::did_you_mean;
use crate::syntax::ast::{self, Arg, Expr, ExprKind};
use crate::syntax::Span;

use super::super::build::{Builder, Scope};
use super::super::catalogue;
use super::super::groups::{Key, PathDisplay};
use super::super::props::{keys, Props};
use super::super::types::*;
use crate::potentials::angle::Angle;
use crate::potentials::bond::{self, Bond};
use crate::potentials::dihedral::Dihedral;
use crate::potentials::fixes::Fix;
use crate::potentials::methods::Method;
use crate::potentials::pair::Pair;
use crate::potentials::{Entry, Param};

impl<'a> Builder<'a> {
    pub(in crate::model) fn name_of(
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

    pub(in crate::model) fn new_interaction(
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
            self.error(catalogue::duplicate_interaction(n.span, &name));
            return None;
        }
        self.interaction_set.insert(keys.clone());
        self.interaction_keys.push(keys);
        self.model.interactions.push(Interaction {
            name,
            kind,
            style: i.style.name.clone(),
            active,
            span: i.span,
        });
        Some(self.model.interactions.len() as u32 - 1)
    }

    pub(in crate::model) fn style_error(&mut self, i: &ast::Interaction, styles: &[&str]) {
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
        self.error(catalogue::unknown_name(
            i.style.span,
            &format!("{} style", i.kind.name),
            &i.style.name,
            "unknown style",
            help,
        ));
    }

    /// The particles listed by a property's arguments, concatenated.
    pub(in crate::model) fn chain(&mut self, p: &ast::Property, scope: &Scope) -> Option<Vec<u32>> {
        let mut out = Vec::new();
        let mut ok = true;
        for a in &p.args {
            match a {
                Arg::Expr(e) => match self.select(e, scope) {
                    Some(m) => out.extend(m),
                    None => ok = false,
                },
                Arg::Range(_, _, s) => {
                    self.error(catalogue::range_not_particles(*s, "particles"));
                    ok = false;
                }
            }
        }
        if p.args.is_empty() {
            self.error(catalogue::nothing_listed(p.span, &p.key.name));
            return None;
        }
        ok.then_some(out)
    }

    /// Exactly `n` single particles.
    pub(in crate::model) fn singles(
        &mut self,
        p: &ast::Property,
        n: usize,
        scope: &Scope,
    ) -> Option<Vec<u32>> {
        if p.args.len() != n {
            self.error(catalogue::between_arity(p.span, n, p.args.len()));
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
                    self.error(catalogue::range_not_particles(*s, "a particle"));
                    ok = false;
                }
            }
        }
        ok.then_some(out)
    }

    /// Whether `along` walks back to its start: a single ring, unless `closed` says otherwise.
    pub(in crate::model) fn closed(
        &mut self,
        p: &mut Props<'a>,
        along: &ast::Property,
        scope: &Scope,
    ) -> bool {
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

    /// Read an interaction statement: its style picks the keys it accepts
    /// from the registries (`crate::potentials`) or the fixed schemas of the
    /// particle methods and fixes.
    pub(in crate::model) fn interaction(&mut self, i: &'a ast::Interaction, scope: &Scope) {
        let (kind, style) = (i.kind.name.as_str(), i.style.name.as_str());
        let Some(schema) = schema(kind, style) else {
            return self.style_error(i, &styles(kind));
        };
        let mut p = Props::new(&i.body, format!("{kind} {style}"), &schema);
        let active = p
            .get(self, "active")
            .and_then(|a| self.prop_flag(a, scope))
            .unwrap_or(true);
        match kind {
            "bond" => self.bond(i, &mut p, scope, active),
            "angle" => self.angle(i, &mut p, scope, active),
            "dihedral" => self.dihedral(i, &mut p, scope, active),
            "pair" => self.pair(i, &mut p, scope, active),
            _ => self.fix(i, &mut p, scope, active),
        }
        p.finish(self);
    }

    /// The tuples of `n` particles an `along` or `between` property makes.
    pub(in crate::model) fn topology(
        &mut self,
        p: &mut Props<'a>,
        n: usize,
        scope: &Scope,
    ) -> Option<Vec<Vec<u32>>> {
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
                    self.error(catalogue::along_too_short(a.span, n, chain.len()));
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
            (None, Some(b)) => {
                if let Some(c) = p.get(self, "closed") {
                    self.error(catalogue::closed_without_along(
                        c.key.span, &p.what, b.key.span,
                    ));
                }
                Some(vec![self.singles(b, n, scope)?])
            }
            (None, None) => {
                p.get(self, "closed");
                self.error(catalogue::joins_nothing(p.head(), &p.what));
                None
            }
        }
    }
}

/// Keys every bonded interaction takes besides its potential's.
const BONDED: &[&str] = &["active", "along", "between", "closed"];
/// Keys every pair kernel takes besides its potential's.
const PAIRED: &[&str] = &["active", "between", "exclude"];

/// Keys every one-body fix takes besides its force's.
const FIXED: &[&str] = &["active", "on"];

/// The keys an interaction of `kind` and `style` accepts, if the style exists.
fn schema(kind: &str, style: &str) -> Option<Vec<&'static str>> {
    let with = |common: &[&'static str], params: &'static [Param]| {
        let mut keys = common.to_vec();
        keys.extend(params.iter().map(|p| p.key));
        keys
    };
    Some(match (kind, style) {
        ("bond", bond::RIGID) => with(BONDED, bond::RIGID_PARAMS),
        ("bond", s) => with(BONDED, Entry::find(Bond::REGISTRY, s)?.params),
        ("angle", s) => with(BONDED, Entry::find(Angle::REGISTRY, s)?.params),
        ("dihedral", s) => with(BONDED, Entry::find(Dihedral::REGISTRY, s)?.params),
        ("pair", s) if Method::forms(s).next().is_some() => {
            // Every key of every form: a key of another form than the one
            // selected is refused by the method's reader, with the reason.
            let mut keys = PAIRED.to_vec();
            for (e, _) in Method::forms(s) {
                for p in e.params {
                    if !keys.contains(&p.key) {
                        keys.push(p.key);
                    }
                }
            }
            keys
        }
        ("pair", s) => with(PAIRED, Entry::find(Pair::REGISTRY, s)?.params),
        ("fix", "langevin") => keys::FIX_LANGEVIN.to_vec(),
        ("fix", "hold") => keys::FIX_HOLD.to_vec(),
        ("fix", "freeze") => keys::FIX_FREEZE.to_vec(),
        ("fix", s) => with(FIXED, Entry::find(Fix::REGISTRY, s)?.params),
        _ => return None,
    })
}

/// Every style of an interaction kind, for "did you mean".
pub(in crate::model) fn styles(kind: &str) -> Vec<&'static str> {
    match kind {
        "bond" => [bond::RIGID]
            .into_iter()
            .chain(Entry::names(Bond::REGISTRY))
            .collect(),
        "angle" => Entry::names(Angle::REGISTRY),
        "dihedral" => Entry::names(Dihedral::REGISTRY),
        "pair" => {
            let mut names = Entry::names(Pair::REGISTRY);
            for name in Entry::names(Method::REGISTRY) {
                if !names.contains(&name) {
                    names.push(name);
                }
            }
            names
        }
        _ => Entry::names(Fix::REGISTRY)
            .into_iter()
            .chain(["freeze", "langevin", "hold"])
            .collect(),
    }
}
