//! What LAMMPS cannot run as dmp does: [`refuse`] makes the diagnostic,
//! [`Located`] finds the statements the model keeps no location for.

use std::collections::HashMap;

use crate::diagnostics::{Code, Diagnostic};
use crate::model::SceneSource;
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
    pub(super) scene: Option<Span>,
    pub(super) integrator: Option<Span>,
    pub(super) types: HashMap<String, Span>,
    pub(super) when_switches: Vec<Span>,
    pub(super) drives: Vec<Span>,
    pub(super) stops: Vec<Span>,
    pub(super) transitions: Vec<Span>,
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
