//! Selections: which particles a group path, `type(…)`, `nearest(…)` or a
//! union `a + b − c` stands for.

use crate::diagnostics::did_you_mean;
use crate::syntax::ast::{self, BinOp, Expr, ExprKind};
use crate::units::Dimension;

use super::build::{Builder, Scope};
use super::catalogue;
use super::geometry::distance;
use super::groups::PatKey;

impl<'a> Builder<'a> {
    /// The index of the type `n` names; an unknown name is reported with
    /// the declared names it is closest to.
    pub(super) fn known_type(&mut self, n: &ast::Ident) -> Option<u32> {
        if let Some(&t) = self.type_index.get(&n.name) {
            return Some(t);
        }
        let names: Vec<&str> = self.type_index.keys().map(|s| s.as_str()).collect();
        let help = did_you_mean(&n.name, names.iter().copied(), || {
            "declare it with `type NAME { … }`".into()
        });
        self.error(catalogue::unknown_type(n.span, &n.name, help));
        None
    }

    /// The particles an expression selects, in order, without repeats.
    pub(super) fn select(&mut self, e: &Expr, scope: &Scope) -> Option<Vec<u32>> {
        match &e.kind {
            ExprKind::Path(p) if p.as_name().is_some_and(|n| n.name == "all") => {
                Some((0..self.particles.len() as u32).collect())
            }
            ExprKind::Path(p) => self.select_path(p, scope),
            ExprKind::Call { name, args } if name.name == "type" => {
                let [arg] = args.as_slice() else {
                    self.error(catalogue::selector_arity(
                        e.span,
                        "`type(…)` takes one type name",
                        None,
                    ));
                    return None;
                };
                let ExprKind::Path(tp) = &arg.value.kind else {
                    self.error(catalogue::type_selector_not_a_name(arg.value.span));
                    return None;
                };
                let Some(n) = tp.as_name() else {
                    self.error(catalogue::type_selector_not_a_name(arg.value.span));
                    return None;
                };
                let t = self.known_type(n)?;
                Some(
                    self.particles
                        .kind
                        .iter()
                        .enumerate()
                        .filter(|(_, &k)| k == t)
                        .map(|(i, _)| i as u32)
                        .collect(),
                )
            }
            ExprKind::Call { name, args } if name.name == "nearest" => {
                let [group, point] = args.as_slice() else {
                    self.error(catalogue::selector_arity(
                        e.span,
                        "`nearest(group, point)` takes two arguments",
                        Some("write `nearest(walls, (0 um, -1 um))`"),
                    ));
                    return None;
                };
                let members = self.select(&group.value, scope);
                let local = self.eval_vector(&point.value, Dimension::LENGTH, scope)?;
                let members = members?;
                let target = scope.transform.point(local);
                let best = members.iter().copied().min_by(|&a, &b| {
                    let da = distance(self.particles.position[a as usize], target);
                    let db = distance(self.particles.position[b as usize], target);
                    da.total_cmp(&db)
                });
                match best {
                    Some(b) => Some(vec![b]),
                    None => {
                        self.error(catalogue::empty_group(
                            group.value.span,
                            "the group searched by `nearest` is empty",
                        ));
                        None
                    }
                }
            }
            ExprKind::Binary {
                op: BinOp::Add | BinOp::Sub,
                ..
            } => {
                // `a + b - c + …` nests to the left: walked as a list, left
                // to right, so that its length takes no stack.
                let mut terms = vec![];
                let mut head = e;
                while let ExprKind::Binary {
                    op: op @ (BinOp::Add | BinOp::Sub),
                    lhs,
                    rhs,
                } = &head.kind
                {
                    terms.push((*op, &**rhs));
                    head = lhs;
                }
                let mut acc = self.select(head, scope);
                let mut seen: std::collections::HashSet<u32> =
                    acc.iter().flatten().copied().collect();
                for (op, rhs) in terms.into_iter().rev() {
                    let b = self.select(rhs, scope);
                    acc = match (acc, b) {
                        (Some(mut a), Some(b)) => {
                            if op == BinOp::Add {
                                a.extend(b.into_iter().filter(|x| seen.insert(*x)));
                            } else {
                                let b: std::collections::HashSet<u32> = b.into_iter().collect();
                                a.retain(|x| !b.contains(x));
                                seen.retain(|x| !b.contains(x));
                            }
                            Some(a)
                        }
                        _ => None,
                    };
                }
                acc
            }
            _ => {
                self.error(catalogue::not_a_selection(e.span));
                None
            }
        }
    }

    /// Exactly one particle.
    pub(super) fn select_one(&mut self, e: &Expr, scope: &Scope) -> Option<u32> {
        let s = self.select(e, scope)?;
        match s.as_slice() {
            [one] => Some(*one),
            many => {
                self.error(catalogue::not_one_particle(e.span, many.len()));
                None
            }
        }
    }

    fn select_path(&mut self, p: &ast::Path, scope: &Scope) -> Option<Vec<u32>> {
        let mut pat = vec![PatKey::Name(p.head.name.clone())];
        for s in &p.segments {
            pat.push(match s {
                ast::Segment::Field(n) => PatKey::Name(n.name.clone()),
                ast::Segment::AnyField(_) => PatKey::AnyName,
                ast::Segment::Index(e) => PatKey::Index(self.eval_integer(e, scope)?),
                ast::Segment::AnyIndex(_) => PatKey::AnyIndex,
            });
        }
        if let Some(m) = self.select_pattern(&pat, scope) {
            return Some(m);
        }
        // `stem[3]`, `stem[-1]`: a particle of each generated group matched.
        if let Some(PatKey::Index(i)) = pat.last() {
            if let Some(groups) = self.select_nodes(&pat[..pat.len() - 1], scope) {
                let mut out = Vec::new();
                for m in groups {
                    let n = m.len() as i64;
                    let k = if *i < 0 { n + i } else { *i };
                    if !(0..n).contains(&k) {
                        self.error(catalogue::index_out_of_range(p.span, *i, n));
                        return None;
                    }
                    out.push(m[k as usize]);
                }
                return Some(out);
            }
        }
        // A group left empty by an earlier error has reported why already.
        let mut rel: Vec<PatKey> = scope.prefix.iter().map(PatKey::of).collect();
        rel.extend_from_slice(&pat);
        self.sync_group_indices();
        let poisoned = &self.lookup.poisoned_paths;
        if !poisoned.matching(&pat).is_empty() || !poisoned.matching(&rel).is_empty() {
            return None;
        }
        // A selection that failed has reported why already.
        if self.lookup.alias_paths.matching(&pat).into_iter().any(|k| {
            let a = &self.aliases[k];
            a.state == 2 && !self.groups.exists(&a.path)
        }) {
            return None;
        }
        let mut names = self.groups.child_names(&scope.prefix);
        names.extend(self.groups.child_names(&[]));
        let help = did_you_mean(&p.head.name, names.iter().map(|s| s.as_str()), || {
            "name a generator, an instance, a `group`, `all`, `type(…)` or `nearest(…)`".into()
        });
        let shown = pattern_text(&pat);
        self.error(catalogue::no_group_matches(p.span, &shown, help));
        None
    }

    /// Members of the nodes a pattern matches (see [`Self::select_nodes`]),
    /// concatenated without repeats.
    fn select_pattern(&mut self, pat: &[PatKey], scope: &Scope) -> Option<Vec<u32>> {
        let groups = self.select_nodes(pat, scope)?;
        let mut out: Vec<u32> = Vec::new();
        let mut seen = std::collections::HashSet::new();
        for m in groups {
            for x in m {
                if seen.insert(x) {
                    out.push(x);
                }
            }
        }
        Some(out)
    }

    /// Members of each node a pattern matches, looked up inside the current
    /// instance first, then from the top. Nested matches (a node and its
    /// ancestor) are both returned; callers dedupe.
    fn select_nodes(&mut self, pat: &[PatKey], scope: &Scope) -> Option<Vec<Vec<u32>>> {
        let mut candidates = vec![];
        if !scope.prefix.is_empty() {
            let mut rel: Vec<PatKey> = scope.prefix.iter().map(PatKey::of).collect();
            rel.extend_from_slice(pat);
            candidates.push(rel);
        }
        candidates.push(pat.to_vec());
        for c in candidates {
            // A selection declared further on is resolved now; one being
            // resolved is resolved again, which reports the cycle.
            self.sync_group_indices();
            let pending: Vec<usize> = self
                .lookup
                .alias_paths
                .matching(&c)
                .into_iter()
                .filter(|&k| self.aliases[k].state < 2)
                .collect();
            // Resolving a selection waits on the ones it uses: a chain of
            // them is a chain of stack frames, so its length is bounded.
            let resolving = self.resolving();
            for k in pending {
                if self.aliases[k].state == 0 && resolving >= crate::limit::MAX_GROUP_DEPTH {
                    let a = &self.aliases[k];
                    let d = catalogue::group_chain_too_deep(a.name, &a.path);
                    // Failed: the groups that use it report nothing more.
                    self.aliases[k].state = 2;
                    self.error(d);
                    continue;
                }
                self.lookup.nested += 1;
                self.resolve_alias(k);
                self.lookup.nested -= 1;
            }
            self.sync_group_indices();
            let nodes = self.groups.select(&c);
            let poisoned = &self.lookup.poisoned_set;
            let failed = |n: &&super::groups::Node| {
                (0..=n.path.len()).any(|d| poisoned.contains(&n.path[..d]))
            };
            if !nodes.is_empty()
                && nodes.iter().all(|n| n.members.is_empty())
                && nodes.iter().any(failed)
            {
                return None;
            }
            if !nodes.is_empty() {
                return Some(nodes.into_iter().map(|n| n.members.clone()).collect());
            }
        }
        None
    }
}

impl Builder<'_> {
    /// Index the selections and failed groups added since the last call
    /// (both lists only grow).
    pub(super) fn sync_group_indices(&mut self) {
        let l = &mut self.lookup;
        for (k, a) in self.aliases.iter().enumerate().skip(l.aliases) {
            l.alias_paths.insert(&a.path, k);
        }
        l.aliases = self.aliases.len();
        for (k, p) in self.poisoned.iter().enumerate().skip(l.poisoned) {
            l.poisoned_paths.insert(p, k);
            l.poisoned_set.insert(p.clone());
        }
        l.poisoned = self.poisoned.len();
    }

    /// How many selections are being resolved now, each waiting on the
    /// next: those resolved because a selection uses them, and the one the
    /// alias pass is at, which every alias before it being resolved marks.
    fn resolving(&mut self) -> usize {
        let l = &mut self.lookup;
        while self.aliases.get(l.first_open).is_some_and(|a| a.state == 2) {
            l.first_open += 1;
        }
        let outer = self.aliases.get(l.first_open).is_some_and(|a| a.state == 1);
        l.nested + usize::from(outer)
    }
}

fn pattern_text(p: &[PatKey]) -> String {
    let mut s = String::new();
    for (i, k) in p.iter().enumerate() {
        match k {
            PatKey::Name(n) if i == 0 => s.push_str(n),
            PatKey::Name(n) => {
                s.push('.');
                s.push_str(n)
            }
            PatKey::AnyName => s.push_str(".*"),
            PatKey::Index(j) => s.push_str(&format!("[{j}]")),
            PatKey::AnyIndex => s.push_str("[*]"),
        }
    }
    s
}
