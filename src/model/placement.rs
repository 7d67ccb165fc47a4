//! Placement: components instanced with their arguments and transforms,
//! `for` loops, and the particles they add.

use std::collections::HashMap;
use std::rc::Rc;

use crate::diagnostics::did_you_mean;
use crate::syntax::ast::{self, Expr, Ident, Stmt};
use crate::syntax::Span;
use crate::units::Dimension;

use super::build::*;
use super::catalogue;
use super::geometry::Transform;
use super::groups::Key;
use super::value::Value;
use crate::limit::MAX_ITERATIONS;

impl<'a> Builder<'a> {
    pub(super) fn place(&mut self, p: &'a ast::Place, scope: &Scope) {
        let Some(comp) = self.components.get(&p.component.name).copied() else {
            let names: Vec<&str> = self.components.keys().map(|s| s.as_str()).collect();
            let help = did_you_mean(&p.component.name, names.iter().copied(), || {
                "declare it with `component NAME(params) { … }`".into()
            });
            self.error(catalogue::unknown_name(
                p.component.span,
                "component",
                &p.component.name,
                "not declared",
                help,
            ));
            return;
        };
        if scope.placing.len() >= crate::limit::MAX_COMPONENT_DEPTH
            || scope.placing.contains(&comp.name.name)
        {
            self.error(catalogue::component_recursion(
                p.span,
                &comp.name.name,
                &scope.placing.join(" → "),
            ));
            return;
        }
        if !self.count_iteration(p.span) || self.reserved_group_name(&p.instance.head) {
            return;
        }
        let Some(instance) = self.instance_path(&p.instance, scope) else {
            return;
        };
        let mut prefix = scope.prefix.clone();
        prefix.extend(instance);
        if self.groups.exists(&prefix) {
            self.error(catalogue::duplicate_group(
                &Ident {
                    name: super::groups::PathDisplay(&prefix).to_string(),
                    span: p.instance.span,
                },
                &prefix,
            ));
            return;
        }
        self.groups.ensure(&prefix);

        // Arguments are evaluated where the placement stands.
        let Some(vars) = self.bind_args(comp, p, scope) else {
            self.poisoned.push(prefix);
            return;
        };

        let mut local = Transform::identity();
        for t in &p.transforms {
            let Some(step) = self.transform(t, scope) else {
                self.poisoned.push(prefix);
                return;
            };
            local = step.after(&local);
        }
        let transform = scope.transform.after(&local);
        let mut placing = scope.placing.clone();
        placing.push(comp.name.name.clone());
        let frame = Rc::new(Frame {
            vars,
            parent: None,
            prefix,
            transform,
            placing,
        });
        let body: Vec<&Stmt> = comp.body.iter().collect();
        self.walk(&body, &frame);
    }

    pub(super) fn bind_args(
        &mut self,
        comp: &'a ast::Component,
        p: &'a ast::Place,
        scope: &Scope,
    ) -> Option<HashMap<String, Value>> {
        let mut given: HashMap<String, (&Expr, Span)> = HashMap::new();
        let mut ok = true;
        for (i, a) in p.args.iter().enumerate() {
            let name = match &a.name {
                Some(n) => {
                    if !comp.params.iter().any(|cp| cp.name.name == n.name) {
                        let help = did_you_mean(
                            &n.name,
                            comp.params.iter().map(|cp| cp.name.name.as_str()),
                            || format!("`{}` takes {}", comp.name.name, param_list(comp)),
                        );
                        self.error(catalogue::component_param_unknown(n, &comp.name, help));
                        ok = false;
                        continue;
                    }
                    n.name.clone()
                }
                None => match comp.params.get(i) {
                    Some(cp) => cp.name.name.clone(),
                    None => {
                        self.error(catalogue::component_extra_argument(
                            a.value.span,
                            &comp.name.name,
                            comp.params.len(),
                            i + 1,
                            &param_list(comp),
                        ));
                        ok = false;
                        continue;
                    }
                },
            };
            if given
                .insert(name.clone(), (&a.value, a.value.span))
                .is_some()
            {
                self.error(catalogue::component_param_twice(a.value.span, &name));
                ok = false;
            }
        }
        let mut vars = HashMap::new();
        for cp in &comp.params {
            let value = match (given.get(&cp.name.name), &cp.default) {
                (Some((e, _)), _) => self.eval(e, scope),
                (None, Some(d)) => {
                    // Defaults see the parameters bound before them.
                    let frame = Rc::new(Frame {
                        vars: vars.clone(),
                        parent: None,
                        prefix: vec![],
                        transform: Transform::identity(),
                        placing: vec![],
                    });
                    self.eval(d, &frame)
                }
                (None, None) => {
                    self.error(catalogue::component_param_missing(
                        p.component.span.to(p.instance.span),
                        &comp.name.name,
                        &cp.name,
                    ));
                    ok = false;
                    continue;
                }
            };
            match value {
                Some(v) => {
                    vars.insert(cp.name.name.clone(), v);
                }
                None => ok = false,
            }
        }
        ok.then_some(vars)
    }

    pub(super) fn transform(&mut self, t: &'a ast::Transform, scope: &Scope) -> Option<Transform> {
        match t {
            ast::Transform::Translate(e) => {
                let v = self.eval_vector(e, Dimension::LENGTH, scope)?;
                Some(Transform::translation(v))
            }
            ast::Transform::Rotate { angle, axis, span } => {
                let a = self.eval_scalar(angle, Dimension::NONE, scope)?;
                let axis = match axis {
                    Some(ax) if self.dim == 3 => self.eval_vector(ax, Dimension::NONE, scope)?,
                    Some(ax) => {
                        self.error(catalogue::wrong_dimensionality(
                            ax.span,
                            "a 2-D rotation has no axis",
                            "not used in 2-D",
                            "remove `about …`: 2-D rotations turn about z",
                        ));
                        return None;
                    }
                    None => [0.0, 0.0, 1.0],
                };
                match Transform::rotation(a, axis) {
                    Some(r) => Some(r),
                    None => {
                        self.error(catalogue::zero_vector(
                            *span,
                            "the rotation axis is zero",
                            "zero axis",
                            Some("give a non-zero axis, e.g. `about (0, 0, 1)`"),
                        ));
                        None
                    }
                }
            }
            ast::Transform::Mirror { axis, span } => {
                if *axis >= self.dim {
                    self.error(catalogue::no_z_axis(*span, "mirror x or y"));
                    return None;
                }
                Some(Transform::mirror(*axis))
            }
        }
    }

    pub(super) fn for_loop(&mut self, f: &'a ast::ForLoop, scope: &Scope) {
        let (Some(a), Some(b)) = (
            self.eval_integer(&f.start, scope),
            self.eval_integer(&f.end, scope),
        ) else {
            return;
        };
        let body: Vec<&Stmt> = f.body.iter().collect();
        for i in a..b {
            if !self.count_iteration(f.span) {
                return;
            }
            let mut vars = HashMap::new();
            vars.insert(f.var.name.clone(), Value::number(i as f64));
            let frame = Rc::new(Frame {
                vars,
                parent: Some(scope.clone()),
                prefix: scope.prefix.clone(),
                transform: scope.transform,
                placing: scope.placing.clone(),
            });
            self.walk(&body, &frame);
        }
    }

    pub(super) fn count_iteration(&mut self, span: Span) -> bool {
        self.iterations += 1;
        if self.iterations > MAX_ITERATIONS {
            if self.iterations == MAX_ITERATIONS + 1 {
                self.error(catalogue::too_many_iterations(span));
            }
            return false;
        }
        true
    }

    /// Evaluate an instance path such as `cilia.up[i]` into keys.
    pub fn instance_path(&mut self, p: &'a ast::Path, scope: &Scope) -> Option<Vec<Key>> {
        let mut keys = vec![Key::Name(p.head.name.clone())];
        for s in &p.segments {
            match s {
                ast::Segment::Field(n) => keys.push(Key::Name(n.name.clone())),
                ast::Segment::Index(e) => keys.push(Key::Index(self.eval_integer(e, scope)?)),
                ast::Segment::AnyField(sp) | ast::Segment::AnyIndex(sp) => {
                    self.error(catalogue::wildcard_instance(*sp));
                    return None;
                }
            }
        }
        Some(keys)
    }

    /// Add particles of one type at scene positions to the group at `path`.
    pub fn add_particles(
        &mut self,
        path: &[Key],
        kind: u32,
        positions: &[[f64; 3]],
        velocity: [f64; 3],
    ) -> Vec<u32> {
        let first = self.particles.len() as u32;
        let ids: Vec<u32> = (first..first + positions.len() as u32).collect();
        self.particles.position.extend_from_slice(positions);
        self.particles
            .velocity
            .extend(std::iter::repeat_n(velocity, positions.len()));
        self.particles
            .kind
            .extend(std::iter::repeat_n(kind, positions.len()));
        let defaults = self.types[kind as usize].properties.clone();
        for col in &mut self.particles.properties {
            let v = defaults
                .iter()
                .find(|p| p.name == col.name)
                .map_or(f64::NAN, |p| p.default);
            col.values.extend(std::iter::repeat_n(v, positions.len()));
        }
        self.groups.add(path, &ids, true);
        ids
    }
}

fn param_list(c: &ast::Component) -> String {
    if c.params.is_empty() {
        return "no parameters".into();
    }
    c.params
        .iter()
        .map(|p| format!("`{}`", p.name.name))
        .collect::<Vec<_>>()
        .join(", ")
}
