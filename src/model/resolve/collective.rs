//! The collective sensor quantities (`potential_energy`, `pressure`,
//! `kinetic_temperature`, …): which keys they take, which interactions
//! they read, where they apply, and the degrees of freedom a temperature
//! counts.

use crate::potentials::methods::Method;
use crate::syntax::ast::{self, ExprKind};

use super::super::build::{Builder, Scope};
use super::super::catalogue;
use super::super::props::Props;
use super::super::types::*;
use super::*;

impl<'a> Builder<'a> {
    /// Refuse `key` if given: the collective quantity `name` reads `operands`
    /// instead.
    pub(in crate::model) fn not_for(
        &mut self,
        p: &mut Props<'a>,
        key: &'static str,
        name: &str,
        operands: Operands,
    ) {
        if let Some(prop) = p.get(self, key) {
            let reads = match operands {
                Operands::System => "the whole system, no selection".to_string(),
                Operands::Box => "the whole box, no selection".to_string(),
                Operands::Of => "one selection, `of`".to_string(),
                Operands::FromTo => "two selections, `from` and `to`".to_string(),
                Operands::Interactions => {
                    "interactions, named by `interactions` (every one with a potential energy if none is named)".to_string()
                }
            };
            let help = format!("remove `{key}`: `{name}` reads {reads}");
            self.error(catalogue::sensor_key_not_for(
                prop.key.span,
                key,
                name,
                help,
            ));
        }
    }

    /// Refuse the collective quantities' keys on a per-particle quantity
    /// `name`.
    pub(in crate::model) fn not_for_particles(
        &mut self,
        p: &mut Props<'a>,
        keys: &[&'static str],
        name: &str,
    ) {
        for &key in keys {
            if let Some(prop) = p.get(self, key) {
                let help = format!(
                    "`{name}` is read particle by particle from `of`; `from` and `to` are the selections of `distance`, `interactions` those of `potential_energy`"
                );
                self.error(catalogue::sensor_key_not_for(
                    prop.key.span,
                    key,
                    name,
                    help,
                ));
            }
        }
    }

    /// Why interaction `k` has no potential energy dmp computes, if it has
    /// none.
    pub(in crate::model) fn no_potential_energy(&self, k: u32) -> Option<String> {
        let i = &self.model.interactions[k as usize];
        match i.kind {
            InteractionKind::Angle | InteractionKind::Dihedral => None,
            InteractionKind::Bond => (i.style == "rigid").then(|| {
                "a rigid bond is a constraint: it holds a length and stores no energy".to_string()
            }),
            InteractionKind::Pair => {
                let style = self
                    .model
                    .pairs
                    .iter()
                    .find(|p| p.interaction == k)
                    .map(|p| p.style);
                match style {
                    Some(PairStyle::Method(m)) => Some(match m.method {
                        Method::Sph(_) | Method::Dem(_) => format!(
                            "the energy of `pair {}` is not computed (its forces are not those of a potential energy of the pairs alone)",
                            i.style
                        ),
                        _ => format!("`pair {}` exerts no force: it has no potential energy", i.style),
                    }),
                    _ => None,
                }
            }
            InteractionKind::Fix => {
                let style = self
                    .model
                    .fixes
                    .iter()
                    .find(|f| f.interaction == k)
                    .map(|f| f.style);
                match style {
                    Some(FixStyle::Body(f)) if f.anchored() => None,
                    _ => Some(format!(
                        "a `fix {}` has no potential energy (only a tether's spring stores one)",
                        i.style
                    )),
                }
            }
        }
    }

    /// The first pair kernel whose forces have no potential energy dmp
    /// computes (SPH, DEM), as its interaction's name.
    pub(in crate::model) fn uncomputed_forces(&self) -> Option<String> {
        self.model
            .pairs
            .iter()
            .find(|p| {
                matches!(
                    p.style,
                    PairStyle::Method(m) if matches!(m.method, Method::Sph(_) | Method::Dem(_))
                )
            })
            .map(|p| {
                let i = &self.model.interactions[p.interaction as usize];
                format!("pair {} {}", i.style, i.name)
            })
    }

    /// The interactions an `interactions` key names, each with a potential
    /// energy. A path with `*` keeps the matches that have one; a plain
    /// path that names one without is refused.
    pub(in crate::model) fn energy_interactions(
        &mut self,
        list: &ast::Property,
        scope: &Scope,
    ) -> Option<Vec<u32>> {
        let mut out = Vec::new();
        let mut ok = true;
        for a in &list.args {
            let path = match a {
                ast::Arg::Expr(e) => match &e.kind {
                    ExprKind::Path(path) => Some(path),
                    _ => None,
                },
                ast::Arg::Range(..) => None,
            };
            let Some(path) = path else {
                let span = match a {
                    ast::Arg::Expr(e) => e.span,
                    ast::Arg::Range(_, _, s) => *s,
                };
                self.error(catalogue::not_an_interaction_name(span));
                ok = false;
                continue;
            };
            let Some(found) =
                self.interactions_at(&path.head, &path.segments, path.span, "record", scope)
            else {
                ok = false;
                continue;
            };
            let wild = path
                .segments
                .iter()
                .any(|g| matches!(g, ast::Segment::AnyField(_) | ast::Segment::AnyIndex(_)));
            let with: Vec<u32> = found
                .iter()
                .copied()
                .filter(|&k| self.no_potential_energy(k).is_none())
                .collect();
            if with.is_empty() || (!wild && with.len() < found.len()) {
                let k = found
                    .iter()
                    .copied()
                    .find(|&k| self.no_potential_energy(k).is_some())
                    .unwrap_or(found[0]);
                let why = self.no_potential_energy(k).unwrap_or_default();
                let name = self.model.interactions[k as usize].name.clone();
                self.error(catalogue::no_potential_energy(path.span, &name, &why));
                ok = false;
                continue;
            }
            out.extend(with);
        }
        ok.then(|| dedupe(out))
    }

    /// Every interaction with a potential energy, for a `potential_energy`
    /// that names none; refused when a kernel's energy is not computed
    /// (the total would leave it out).
    pub(in crate::model) fn every_energy_interaction(
        &mut self,
        at: crate::syntax::Span,
        name: &str,
    ) -> Option<Vec<u32>> {
        if let Some(kernel) = self.uncomputed_forces() {
            self.error(catalogue::sensor_energy_not_computed(at, name, &kernel));
            return None;
        }
        let all: Vec<u32> = (0..self.model.interactions.len() as u32)
            .filter(|&k| self.no_potential_energy(k).is_none())
            .collect();
        if all.is_empty() {
            self.error(catalogue::no_interaction_with_energy(at, name));
            return None;
        }
        Some(all)
    }

    /// Whether collective quantity `q` can be recorded in this scene (and
    /// of the selection `of`), after reporting why not.
    pub(in crate::model) fn collective_applies(
        &mut self,
        q: Collective,
        sensor: &ast::Ident,
        of: &[u32],
    ) -> bool {
        let name = q.name();
        let e = q.entry();
        if e.thermal && self.model.scene.integrator == Integrator::Overdamped {
            self.error(catalogue::sensor_needs_inertia(sensor.span, name));
            return false;
        }
        match e.operands {
            Operands::Box => {
                let open = self
                    .model
                    .scene
                    .axes
                    .iter()
                    .position(|a| a.boundary == Boundary::Open || !(a.hi - a.lo).is_finite());
                if let Some(k) = open {
                    self.error(catalogue::sensor_needs_bounded_box(
                        sensor.span,
                        name,
                        ["x", "y", "z"][k],
                    ));
                    return false;
                }
                let rigid = self
                    .model
                    .bonds
                    .iter()
                    .find(|b| matches!(b.style, BondStyle::Rigid { .. }));
                if let Some(b) = rigid {
                    let n = self.model.interactions[b.interaction as usize].name.clone();
                    self.error(catalogue::sensor_virial_not_computed(
                        sensor.span,
                        name,
                        &format!("bond rigid {n}"),
                        "the virial of the constraint forces of rigid bonds is not computed",
                    ));
                    return false;
                }
                if let Some(kernel) = self.uncomputed_forces() {
                    self.error(catalogue::sensor_virial_not_computed(
                        sensor.span,
                        name,
                        &kernel,
                        "the virial of the particle methods' forces is not computed",
                    ));
                    return false;
                }
            }
            Operands::System if e.evaluates => {
                if let Some(kernel) = self.uncomputed_forces() {
                    self.error(catalogue::sensor_energy_not_computed(
                        sensor.span,
                        name,
                        &kernel,
                    ));
                    return false;
                }
            }
            Operands::Of if self.degrees_of_freedom(of) <= 0.0 => {
                self.error(catalogue::sensor_no_freedom(
                    sensor.span,
                    &sensor.name,
                    name,
                ));
                return false;
            }
            _ => {}
        }
        true
    }

    /// The degrees of freedom of `of` at the start of the run: D per
    /// particle that is not frozen and has a mass, less one per rigid bond
    /// that acts from the start, shared between its moving ends (the
    /// engine counts the same at every frame).
    pub(in crate::model) fn degrees_of_freedom(&self, of: &[u32]) -> f64 {
        let n = self.particles.len();
        let mut moving: Vec<bool> = (0..n)
            .map(|i| {
                let t = &self.types[self.particles.kind[i] as usize];
                !t.frozen && t.mass > 0.0
            })
            .collect();
        for f in &self.model.fixes {
            if matches!(f.style, FixStyle::Freeze)
                && self.model.interactions[f.interaction as usize].active
            {
                match &f.on {
                    Selection::All => moving.iter_mut().for_each(|m| *m = false),
                    Selection::Members(ms) => ms.iter().for_each(|&i| moving[i as usize] = false),
                }
            }
        }
        let mut member = vec![false; n];
        for &i in of {
            member[i as usize] = true;
        }
        let mut dof = self.dim as f64 * of.iter().filter(|&&i| moving[i as usize]).count() as f64;
        for b in &self.model.bonds {
            if !matches!(b.style, BondStyle::Rigid { .. })
                || !self.model.interactions[b.interaction as usize].active
            {
                continue;
            }
            let (i, j) = (b.i as usize, b.j as usize);
            let ends = moving[i] as u8 + moving[j] as u8;
            if ends == 0 {
                continue;
            }
            let share = 1.0 / ends as f64;
            for p in [i, j] {
                if moving[p] && member[p] {
                    dof -= share;
                }
            }
        }
        dof
    }
}
