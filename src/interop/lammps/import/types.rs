//! Which atoms move, and the scene's types: their names, which of them are
//! frozen, and a LAMMPS group as a selection of whole types or of atoms.

use std::collections::BTreeSet;

use super::scene::SceneWriter;
use super::{atom_list, atom_name, dmp_name, note, INTEGRATORS};

impl SceneWriter {
    /// Which atoms move: those of the integrating fixes' groups (all of
    /// them without any), less those a `fix freeze` or a zero `fix
    /// setforce` on atoms at rest holds.
    pub(super) fn moving(&mut self) {
        let st = &self.st;
        let dim = self.dim;
        self.vel0 = self.d.velocities.iter().copied().collect();
        let mut integrated: BTreeSet<u64> = BTreeSet::new();
        let mut any_integrator = false;
        let mut still: BTreeSet<u64> = BTreeSet::new();
        for f in &st.fixes {
            let style = f.cmd.words[3].as_str();
            let g = &st.groups[&f.group];
            if INTEGRATORS.contains(&style) {
                any_integrator = true;
                integrated.extend(g.iter().copied());
                if style != "nve" {
                    note(
                        &mut self.unmapped,
                        &f.cmd,
                        format!("`fix {style}`: integrated as velocity Verlet (`fix nve`); its thermostat, barostat or rigid bodies are not mapped"),
                    );
                }
            }
            if style == "freeze" {
                still.extend(g.iter().copied());
            }
            if style == "setforce" {
                let w = &f.cmd.words[4..];
                let zero = w.len() >= 3
                    && w[..3].iter().enumerate().all(|(k, x)| {
                        x == "0"
                            || x == "0.0"
                            || x.parse::<f64>() == Ok(0.0)
                            || (x == "NULL" && k == 2 && dim == 2)
                    });
                if zero && g.iter().all(|&id| self.velocity(id) == [0.0; 3]) && w.len() == 3 {
                    still.extend(g.iter().copied());
                } else {
                    note(
                        &mut self.unmapped,
                        &f.cmd,
                        "`fix setforce` other than 0 0 0 on atoms at rest: not mapped",
                    );
                }
            }
        }
        if !any_integrator {
            if let Some((c, _)) = &st.run {
                note(&mut self.unmapped, c, "no `fix nve` (or other integrator): LAMMPS would move no atom; the scene moves them all");
            }
            integrated = st.groups["all"].clone();
        }
        self.integrated = integrated;
        self.still = still;
    }

    /// The velocity an atom starts with: set by `velocity … set`, else the
    /// data file's.
    pub(super) fn velocity(&self, id: u64) -> [f64; 3] {
        self.st
            .velocity
            .get(&id)
            .copied()
            .or_else(|| self.vel0.get(&id).copied())
            .unwrap_or([0.0; 3])
    }

    /// Whether an atom does not move.
    pub(super) fn frozen(&self, id: u64) -> bool {
        !self.integrated.contains(&id) || self.still.contains(&id)
    }

    /// The types: named after a group that is exactly that type, else the
    /// Masses comment, else t<N>; frozen when all their atoms are.
    pub(super) fn type_names(&mut self) {
        let (st, d, nt) = (&self.st, &self.d, self.nt);
        let mut per_type = vec![0usize; nt + 1];
        let mut frozen_count = vec![0usize; nt + 1];
        for a in &d.atoms {
            per_type[a.kind] += 1;
            if self.frozen(a.id) {
                frozen_count[a.kind] += 1;
            }
        }
        let mut names: Vec<String> = Vec::with_capacity(nt + 1);
        names.push(String::new());
        let mut taken: BTreeSet<String> = BTreeSet::new();
        for t in 1..=nt {
            let whole = |g: &str| {
                st.groups.get(g).is_some_and(|s| {
                    s.len() == per_type[t]
                        && d.atoms
                            .iter()
                            .filter(|a| a.kind == t)
                            .all(|a| s.contains(&a.id))
                })
            };
            let candidates = st
                .type_groups
                .iter()
                .filter(|(g, k)| *k == t && whole(g))
                .map(|(g, _)| g.clone())
                .chain(d.type_names[t - 1].iter().map(|c| {
                    // A name in backquotes (as `dmp export` writes them), else
                    // the comment's first word.
                    match c.split('`').nth(1) {
                        Some(n) if c.matches('`').count() >= 2 => n.to_string(),
                        _ => c.split_whitespace().next().unwrap_or("").to_string(),
                    }
                }));
            let mut name = format!("t{t}");
            for c in candidates {
                if let Some(n) = dmp_name(&c) {
                    if !taken.contains(&n) && !atom_name(&n) {
                        name = n;
                        break;
                    }
                }
            }
            while taken.contains(&name) {
                name.push('_');
            }
            taken.insert(name.clone());
            names.push(name);
        }
        let type_frozen: Vec<bool> = (0..=nt)
            .map(|t| t > 0 && per_type[t] > 0 && frozen_count[t] == per_type[t])
            .collect();
        self.per_type = per_type;
        self.names = names;
        self.taken = taken;
        self.type_frozen = type_frozen;
    }

    /// A selection of a LAMMPS group: all, whole types, or atoms; with the
    /// types when it is whole types.
    pub(super) fn selection(&self, ids: &BTreeSet<u64>) -> (String, Option<Vec<usize>>) {
        let (d, nt, per_type, names) = (&self.d, self.nt, &self.per_type, &self.names);
        if ids.len() == d.atoms.len() {
            return ("all".into(), Some((1..=nt).collect()));
        }
        let mut ts: Vec<usize> = Vec::new();
        let mut whole = true;
        for t in 1..=nt {
            let n = d
                .atoms
                .iter()
                .filter(|a| a.kind == t && ids.contains(&a.id))
                .count();
            if n == per_type[t] && n > 0 {
                ts.push(t);
            } else if n > 0 {
                whole = false;
            }
        }
        if whole && !ts.is_empty() {
            let s = ts
                .iter()
                .map(|&t| format!("type({})", names[t]))
                .collect::<Vec<_>>()
                .join(" + ");
            return (s, Some(ts));
        }
        let v: Vec<u64> = ids.iter().copied().collect();
        (atom_list(&v), None)
    }
}
