//! The parameters of a registered potential, read from its block against
//! their declarations ([`crate::potentials::Param`]).

use crate::potentials::{Default, Param, Range, Values};
use crate::syntax::ast;
use crate::units::Dimension;

use super::super::build::{Builder, Scope};
use super::super::catalogue;
use super::super::props::Props;

impl<'a> Builder<'a> {
    /// Every declared parameter of a potential, in declaration order: each
    /// required one present, each present one of its dimension and range.
    /// `None` after any error (each reported).
    pub(in crate::model) fn potential_values(
        &mut self,
        p: &mut Props<'a>,
        params: &'static [Param],
        scope: &Scope,
    ) -> Option<Values<'static>> {
        let mut values = Vec::with_capacity(params.len());
        let mut ok = true;
        for param in params {
            let given = match param.default {
                Default::Required => p.require(self, param.key, param.example),
                _ => p.get(self, param.key),
            };
            if param.default == Default::Slab {
                // A 2-D slab is required in 2-D and refused in 3-D, where
                // a particle's mass fills its own volume.
                let what = p.what.clone();
                match (self.dim, given) {
                    (2, None) => {
                        self.error(catalogue::slab_missing(
                            p.head(),
                            &what,
                            param.key,
                            param.example,
                        ));
                        ok = false;
                        values.push(None);
                        continue;
                    }
                    (2, Some(_)) => {}
                    (_, Some(g)) => {
                        self.error(catalogue::slab_in_3d(g.span, param.key));
                        ok = false;
                        values.push(None);
                        continue;
                    }
                    (_, None) => {
                        values.push(Some([1.0, 0.0, 0.0]));
                        continue;
                    }
                }
            }
            let value = match given {
                None => None,
                Some(g) if param.vector => {
                    // Directions turn with the component that places them;
                    // a point (a length vector, a tether's anchor) is
                    // placed with it.
                    let point = param.dimension == Dimension::LENGTH;
                    let v = self.prop_vector(g, param.dimension, scope).map(|v| {
                        if point {
                            scope.transform.point(v)
                        } else {
                            scope.transform.direction(v)
                        }
                    });
                    ok &= v.is_some();
                    v
                }
                Some(g) => {
                    let x = self.param_value(g, param, scope);
                    ok &= x.is_some();
                    x.map(|x| [x, 0.0, 0.0])
                }
            };
            ok &= given.is_some() || param.default != Default::Required;
            values.push(value);
        }
        ok.then(|| Values::new(params, values))
    }

    /// One parameter's value, SI, checked against its range.
    fn param_value(&mut self, g: &ast::Property, param: &Param, scope: &Scope) -> Option<f64> {
        match param.range {
            Range::Positive => self.prop_positive(g, param.dimension, true, scope),
            Range::NonNegative => self.prop_positive(g, param.dimension, false, scope),
            Range::Multiplicity => self.prop_count(g, 1, 1_000, scope).map(|n| n as f64),
            Range::Any | Range::Phase => self.prop_scalar(g, param.dimension, scope),
            Range::Keyword(words) => {
                let w = self.prop_keyword(g, words)?;
                words.iter().position(|x| *x == w).map(|k| k as f64)
            }
            Range::Fraction => {
                let x = self.prop_positive(g, param.dimension, true, scope)?;
                if x > 1.0 {
                    self.error(catalogue::above_one(g.span, param.key, x));
                    return None;
                }
                Some(x)
            }
            Range::Angle => {
                let x = self.prop_scalar(g, param.dimension, scope)?;
                if param.check(x).is_some() {
                    self.error(catalogue::angle_out_of_range(g.span, param.key, x));
                    return None;
                }
                Some(x)
            }
        }
    }

    /// A potential refused by its own check of its parameters together.
    pub(in crate::model) fn refused(&mut self, i: &ast::Interaction, why: String) {
        self.error(catalogue::refused(
            i.span,
            &i.kind.name,
            &i.style.name,
            &why,
        ));
    }
}
