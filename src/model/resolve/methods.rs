//! The particle methods beyond the lattice spring model: the pair kernels
//! of the methods registry (SPH, DEM, heat conduction), the Langevin
//! thermostat and property holds. Each checks that every particle it acts
//! on carries the properties it reads and writes.

use crate::potentials::methods::{Method, DENSITY, SPECIFIC_HEAT, TEMPERATURE};
use crate::syntax::ast;
use crate::units::Dimension;

use super::super::build::{Builder, Scope};
use super::super::catalogue;
use super::super::props::Props;
use super::super::types::*;

impl<'a> Builder<'a> {
    /// A particle method of the registry: the form of its keyword that a
    /// selecting key picks (the default form otherwise), its parameters
    /// read against that form's declarations. A key of another form is a
    /// conflict.
    pub(in crate::model) fn method(
        &mut self,
        i: &ast::Interaction,
        p: &mut Props<'a>,
        scope: &Scope,
    ) -> Option<PairStyle> {
        let name = i.style.name.as_str();
        let selected = Method::forms(name)
            .find(|(_, m)| m.selected_by.is_some_and(|k| p.has(k)))
            .or_else(|| Method::forms(name).find(|(_, m)| m.selected_by.is_none()))?;
        let (entry, meta) = selected;
        for (other, om) in Method::forms(name).filter(|(e, _)| e.variant != entry.variant) {
            let foreign = other
                .params
                .iter()
                .find(|q| !entry.params.iter().any(|x| x.key == q.key) && p.has(q.key));
            if let Some(q) = foreign {
                let at = p.get(self, q.key).map_or(p.head(), |x| x.key.span);
                let required: Vec<&str> = entry
                    .params
                    .iter()
                    .filter(|x| x.default == crate::potentials::Default::Required)
                    .map(|x| x.key)
                    .collect();
                self.error(catalogue::method_form_conflict(
                    at, q.key, name, meta, om, &required,
                ));
                return None;
            }
        }
        let values = self.potential_values(p, entry.params, scope)?;
        match (entry.build)(&values) {
            Ok(method) => Some(PairStyle::Method(BoundMethod {
                method,
                columns: [0; MAX_COLUMNS],
                reach: 0.0,
            })),
            Err(why) => {
                self.refused(i, why);
                None
            }
        }
    }

    pub(in crate::model) fn langevin(
        &mut self,
        p: &mut Props<'a>,
        scope: &Scope,
    ) -> Option<FixStyle> {
        let t = p
            .require(self, "temperature", "300 K")
            .and_then(|x| self.prop_positive(x, Dimension::TEMPERATURE, true, scope));
        let g = p
            .require(self, "gamma", "1e-9 kg/s")
            .and_then(|x| self.prop_positive(x, Dimension::DAMPING, true, scope));
        Some(FixStyle::Langevin {
            temperature: t?,
            gamma: g?,
        })
    }

    /// `fix hold { NAME = value }`: exactly one property, carried by every
    /// particle held.
    pub(in crate::model) fn hold(
        &mut self,
        p: &mut Props<'a>,
        scope: &Scope,
        on: Option<&[u32]>,
    ) -> Option<FixStyle> {
        let bindings = p.assignments();
        let b = match bindings.as_slice() {
            [b] => *b,
            [] => {
                self.error(catalogue::hold_nothing(p.head()));
                return None;
            }
            [_, second, ..] => {
                self.error(catalogue::hold_second(second.span));
                return None;
            }
        };
        let name = b.name.name.clone();
        let column = self.column_of(&name, on?, b.name.span, "fix hold")?;
        let dim = self.particles.properties[column as usize].dimension;
        let value = self.eval_scalar(&b.value, dim, scope)?;
        Some(FixStyle::Hold {
            property: column,
            value,
        })
    }

    /// The column of property `name`, which every particle in `members`
    /// must carry; a diagnostic at `span` otherwise.
    pub(in crate::model) fn column_of(
        &mut self,
        name: &str,
        members: &[u32],
        span: crate::syntax::Span,
        what: &str,
    ) -> Option<u32> {
        let carries = |t: &ParticleType| t.properties.iter().any(|q| q.name == name);
        let lacking = members
            .iter()
            .map(|&m| self.particles.kind[m as usize] as usize)
            .find(|&k| !carries(&self.types[k]));
        if let Some(k) = lacking {
            let tname = self.types[k].name.clone();
            self.error(catalogue::lacks_property(
                span,
                what,
                name,
                &tname,
                false,
                &example_value(name),
            ));
            return None;
        }
        self.particles
            .properties
            .iter()
            .position(|c| c.name == name)
            .map(|c| c as u32)
    }

    /// Fill in what a particle method reads from its particles: property
    /// columns (checked for their dimension) and, for a method that reads
    /// radii, the contact reach. A central potential reads nothing.
    pub(in crate::model) fn bind_pair(
        &mut self,
        style: PairStyle,
        a: &[u32],
        b: &[u32],
        types: &(Option<Vec<u32>>, Option<Vec<u32>>),
        i: &ast::Interaction,
    ) -> Option<PairStyle> {
        let PairStyle::Method(mut bound) = style else {
            return Some(style);
        };
        let meta = bound.method.meta();
        let span = i.style.span;
        let what = format!("pair {}", i.style.name);
        let all: Vec<u32> = a.iter().chain(b).copied().collect();
        // Types a transition brings into the kernel must carry what it reads.
        let joining: Vec<u32> = types
            .0
            .iter()
            .chain(types.1.iter())
            .flatten()
            .copied()
            .filter(|t| self.model.transitions.iter().any(|x| x.to == *t))
            .collect();
        for (k, col) in meta.columns.iter().enumerate() {
            let (name, dim) = (col.name, col.dimension);
            if let Some(&t) = joining.iter().find(|&&t| {
                !self.types[t as usize]
                    .properties
                    .iter()
                    .any(|q| q.name == name)
            }) {
                let tname = self.types[t as usize].name.clone();
                self.error(catalogue::lacks_property(
                    span,
                    &what,
                    name,
                    &tname,
                    true,
                    &example_value(name),
                ));
                return None;
            }
            let c = self.column_of(name, &all, span, &what)?;
            let have = self.particles.properties[c as usize].dimension;
            if have != dim {
                self.error(catalogue::property_dimension(
                    span,
                    &what,
                    name,
                    dim,
                    have,
                    &example_value(name),
                ));
                return None;
            }
            bound.columns[k] = c;
        }
        if meta.radius {
            // Particles may join a side of types later: count the types'
            // radii too.
            let radius = |s: &Self, m: &[u32], t: &Option<Vec<u32>>| {
                m.iter()
                    .map(|&p| s.types[s.particles.kind[p as usize] as usize].radius)
                    .chain(t.iter().flatten().map(|&k| s.types[k as usize].radius))
                    .fold(0.0, f64::max)
            };
            if let Some(&p) = all
                .iter()
                .find(|&&p| self.types[self.particles.kind[p as usize] as usize].radius <= 0.0)
            {
                let tname = self.types[self.particles.kind[p as usize] as usize]
                    .name
                    .clone();
                self.error(catalogue::no_radius(span, &tname));
                return None;
            }
            bound.reach = radius(self, a, &types.0) + radius(self, b, &types.1);
        }
        Some(PairStyle::Method(bound))
    }
}

/// How a property the methods read is usually declared.
fn example_value(name: &str) -> String {
    [DENSITY, TEMPERATURE, SPECIFIC_HEAT]
        .iter()
        .chain(Method::META.iter().flat_map(|m| m.columns))
        .find(|c| c.name == name)
        .map_or(String::new(), |c| {
            format!(", e.g. `{name} = {}`", c.example)
        })
}
