//! What LAMMPS cannot run as dmp does: [`refuse`] makes the diagnostic,
//! [`Located`] finds the statements the model keeps no location for, and
//! the first stage refuses the constructs of the scene as a whole.

use std::collections::HashMap;

use super::Exporter;
use crate::diagnostics::{Code, Diagnostic};
use crate::model::{Integrator, SceneSource};
use crate::source::Span;
use crate::syntax::ast;

/// A construct LAMMPS cannot run as dmp does, at `span`; `help` says what
/// to write instead.
pub(super) fn refuse(
    span: Span,
    message: impl Into<String>,
    help: impl Into<String>,
) -> Diagnostic {
    Diagnostic::new(Code::ExportUnsupported, span, message)
        .label("LAMMPS cannot run this as dmp does")
        .help(help)
}

/// Statements the model does not keep a location for, found in the parsed
/// source: the scene block, its `integrator`, types, switches, drives and
/// transitions.
#[derive(Default)]
pub(super) struct Located {
    scene: Option<Span>,
    integrator: Option<Span>,
    types: HashMap<String, Span>,
    when_switches: Vec<Span>,
    drives: Vec<Span>,
    stops: Vec<Span>,
    transitions: Vec<Span>,
}

impl Located {
    pub(super) fn of(src: &SceneSource) -> Located {
        let mut l = Located::default();
        for (k, f) in src.sources.files().iter().enumerate() {
            let id = crate::source::FileId(k as u32);
            let Ok(file) = crate::syntax::parse(&f.text, id) else {
                continue;
            };
            for item in &file.items {
                match item {
                    ast::Item::Scene(s) => {
                        l.scene = Some(s.span);
                        for e in &s.body.entries {
                            if let ast::Entry::Property(p) = e {
                                if p.key.name == "integrator" {
                                    l.integrator = Some(p.span);
                                }
                            }
                        }
                    }
                    ast::Item::Type(t) => {
                        l.types.insert(t.name.name.clone(), t.span);
                    }
                    ast::Item::Component(c) => l.statements(&c.body),
                    ast::Item::Stmt(s) => l.statements(std::slice::from_ref(s)),
                    _ => {}
                }
            }
        }
        l
    }

    fn statements(&mut self, body: &[ast::Stmt]) {
        for s in body {
            match s {
                ast::Stmt::For(f) => self.statements(&f.body),
                ast::Stmt::Group(g) => {
                    if let ast::GroupContent::Body(b) = &g.content {
                        self.statements(b)
                    }
                }
                ast::Stmt::Switch(w) if matches!(w.trigger, ast::Trigger::When { .. }) => {
                    self.when_switches.push(w.span)
                }
                ast::Stmt::Drive(d) => self.drives.push(d.span),
                ast::Stmt::Stop(st) => self.stops.push(st.span),
                ast::Stmt::Transition(t) => self.transitions.push(t.span),
                _ => {}
            }
        }
    }

    pub(super) fn scene(&self) -> Span {
        self.scene.unwrap_or_default()
    }
}

impl Exporter<'_> {
    /// What LAMMPS has no counterpart for: the overdamped integrator,
    /// neurons, switches driven by networks, drives, `stop when` and
    /// transitions.
    pub(super) fn refusals(&mut self) {
        let (model, loc, sc) = (self.model, &self.loc, &self.model.scene);
        if sc.integrator == Integrator::Overdamped {
            self.errors.push(refuse(
                loc.integrator.unwrap_or(loc.scene()),
                "`integrator overdamped` has no LAMMPS integrator",
                "LAMMPS integrates with velocity Verlet (`fix nve`); write `integrator verlet`",
            ));
        }
        for t in &model.types {
            if t.neuron
                && model
                    .particles
                    .kind
                    .iter()
                    .any(|&k| model.types[k as usize].name == t.name)
            {
                self.errors.push(refuse(
                    loc.types.get(&t.name).copied().unwrap_or(loc.scene()),
                    format!("type `{}` is a neuron: LAMMPS has no neurons", t.name),
                    "export a scene of particles only",
                ));
            }
        }
        for s in &loc.when_switches {
            self.errors.push(refuse(
                *s,
                "a switch driven by a network output: LAMMPS has no network in its time loop",
                "a switch at a time (`switch … at t`) of a fix can be exported",
            ));
        }
        for s in &loc.drives {
            self.errors.push(refuse(
                *s,
                "a drive sets a parameter during the run: not exported",
                "LAMMPS's `fix adapt` changes some parameters in time, but not as dmp's drives do; export the scene without it",
            ));
        }
        for s in &loc.stops {
            self.errors.push(refuse(
                *s,
                "a `stop when` ends the run on a condition: not exported",
                "LAMMPS's `fix halt` stops on some thermodynamic conditions, not on dmp's sensors; export the scene without it",
            ));
        }
        for s in &loc.transitions {
            self.errors.push(refuse(
                *s,
                "a transition changes particles' types during the run: LAMMPS cannot",
                "export the scene without it",
            ));
        }
    }
}
