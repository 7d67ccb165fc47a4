//! The second pass: statements that refer to particles and groups, one
//! file per construct.

mod angle;
mod bond;
mod collective;
mod dihedral;
mod drive;
mod experiment;
mod field;
mod fix;
mod learning;
mod methods;
mod network;
mod outcome;
mod pair;
mod potential;
mod sensor;
mod stop;
mod switch;
mod topology;
mod trained;
mod transition;

use crate::syntax::ast::{self, Stmt};

use super::build::{Builder, Scope};
use super::catalogue;
use super::groups::{Key, PathDisplay};

impl<'a> Builder<'a> {
    pub(in crate::model) fn resolve_all(&mut self) {
        let deferred = std::mem::take(&mut self.deferred);
        // Named selections first: everything else may use them.
        self.declared_experiments = deferred
            .iter()
            .filter_map(|d| match d.stmt {
                Stmt::Experiment(e) => Some((
                    e.name.name.clone(),
                    e.body
                        .entries
                        .iter()
                        .any(|x| matches!(x, ast::Entry::Block(b) if b.kind.name == "outcome")),
                )),
                _ => None,
            })
            .collect();
        // Stops after experiments: `stop when decided` reads an outcome.
        let order: [fn(&Stmt) -> bool; 7] = [
            |s| matches!(s, Stmt::Group(_)),
            |s| matches!(s, Stmt::Interaction(_) | Stmt::Transition(_)),
            |s| matches!(s, Stmt::Sensor(_)),
            |s| matches!(s, Stmt::Network(_)),
            |s| matches!(s, Stmt::Switch(_) | Stmt::Drive(_)),
            |s| matches!(s, Stmt::Experiment(_)),
            |s| matches!(s, Stmt::Stop(_)),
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
                    Stmt::Drive(d) => self.drive(d, &scope),
                    Stmt::Stop(s) => self.stop(s, &scope),
                    Stmt::Experiment(e) => self.experiment(e, &scope),
                    _ => {}
                }
            }
        }
    }

    /// Register a `group x = …` selection; it is resolved when first used
    /// or at the end of the alias pass, whichever comes first.
    pub(in crate::model) fn alias(&mut self, g: &'a ast::GroupStmt, scope: &Scope) {
        let ast::GroupContent::Select(e) = &g.content else {
            return;
        };
        if self.reserved_group_name(&g.name) {
            return;
        }
        let mut path = scope.prefix.clone();
        path.push(Key::Name(g.name.name.clone()));
        if self.groups.exists(&path) || self.alias_paths.contains(&path) {
            self.error(catalogue::duplicate_selection(&g.name, &path));
            return;
        }
        self.alias_paths.insert(path.clone());
        self.aliases.push(super::build::Alias {
            path,
            expr: e,
            scope: scope.clone(),
            name: g.name.span,
            state: 0,
        });
    }

    /// Resolve alias `k` (and, through `select`, any alias it uses).
    pub(in crate::model) fn resolve_alias(&mut self, k: usize) {
        match self.aliases[k].state {
            1 => {
                let a = &self.aliases[k];
                let d = catalogue::group_cycle(a.name, &a.path);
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
}

/// The particles in order, each once.
pub(in crate::model) fn dedupe(v: Vec<u32>) -> Vec<u32> {
    let mut seen = std::collections::HashSet::new();
    v.into_iter().filter(|x| seen.insert(*x)).collect()
}

/// `name` as written inside the current instance (`cell.name`).
pub(in crate::model) fn qualified_name(scope: &Scope, name: &str) -> String {
    qualified(scope, name)
}

pub(in crate::model) fn qualified(scope: &Scope, name: &str) -> String {
    if scope.prefix.is_empty() {
        name.to_string()
    } else {
        format!("{}.{name}", PathDisplay(&scope.prefix))
    }
}

/// The angle at `b` between `b→a` and `b→c`, rad.
pub(in crate::model) fn angle_at(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> f64 {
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
