//! Typed values of a block's properties: a scalar of a dimension, a
//! positive one, a vector, a whole number in a range, a keyword, a flag, a
//! string; each reports what is wrong with the value where it is written.

use crate::diagnostics::did_you_mean;
use crate::syntax::ast::{Arg, Expr, ExprKind, Property};
use crate::units::Dimension;

use super::build::{Builder, Scope};
use super::catalogue;

impl<'a> Builder<'a> {
    /// The single argument of a property.
    pub(super) fn one_arg<'p>(&mut self, p: &'p Property) -> Option<&'p Expr> {
        match p.args.as_slice() {
            [Arg::Expr(e)] => Some(e),
            [Arg::Range(_, _, s)] => {
                self.error(catalogue::range_given(*s, &p.key.name, "a value"));
                None
            }
            args => {
                self.error(catalogue::not_one_value(p.span, &p.key.name, args.len()));
                None
            }
        }
    }

    /// A scalar property of a dimension.
    pub(super) fn prop_scalar(
        &mut self,
        p: &Property,
        dim: Dimension,
        scope: &Scope,
    ) -> Option<f64> {
        let e = self.one_arg(p)?;
        self.eval_scalar(e, dim, scope)
    }

    /// A scalar property that must be > 0 (`strict`) or ≥ 0.
    pub(super) fn prop_positive(
        &mut self,
        p: &Property,
        dim: Dimension,
        strict: bool,
        scope: &Scope,
    ) -> Option<f64> {
        let x = self.prop_scalar(p, dim, scope)?;
        let bad = if strict { x <= 0.0 } else { x < 0.0 };
        if bad {
            let e = self.one_arg(p)?;
            self.error(catalogue::not_positive(
                e.span,
                &p.key.name,
                strict,
                &show(x, dim),
            ));
            return None;
        }
        Some(x)
    }

    /// A vector property.
    pub(super) fn prop_vector(
        &mut self,
        p: &Property,
        dim: Dimension,
        scope: &Scope,
    ) -> Option<[f64; 3]> {
        let e = self.one_arg(p)?;
        self.eval_vector(e, dim, scope)
    }

    /// A whole-number property in `[min, max]`.
    pub(super) fn prop_count(
        &mut self,
        p: &Property,
        min: i64,
        max: i64,
        scope: &Scope,
    ) -> Option<i64> {
        let e = self.one_arg(p)?;
        let n = self.eval_integer(e, scope)?;
        if n < min || n > max {
            self.error(catalogue::count_out_of_range(
                e.span,
                &p.key.name,
                n,
                min,
                max,
            ));
            return None;
        }
        Some(n)
    }

    /// A keyword property: a bare word out of `choices`.
    pub(super) fn prop_keyword(
        &mut self,
        p: &Property,
        choices: &[&'static str],
    ) -> Option<&'static str> {
        let e = self.one_arg(p)?;
        self.keyword(e, &p.key.name, choices)
    }

    /// A bare word out of `choices`.
    pub(super) fn keyword(
        &mut self,
        e: &Expr,
        what: &str,
        choices: &[&'static str],
    ) -> Option<&'static str> {
        let word = match &e.kind {
            ExprKind::Path(path) => path.as_name().map(|n| n.name.as_str()),
            _ => None,
        };
        let options = choices
            .iter()
            .map(|c| format!("`{c}`"))
            .collect::<Vec<_>>()
            .join(", ");
        let noun = noun(what);
        match word {
            Some(w) => match choices.iter().find(|c| **c == w) {
                Some(c) => Some(c),
                None => {
                    let help = did_you_mean(w, choices.iter().copied(), || {
                        format!("the {noun} is one of {options}")
                    });
                    self.error(catalogue::unknown_name(
                        e.span,
                        noun,
                        w,
                        format!("not {} {noun}", article(noun)),
                        help,
                    ));
                    None
                }
            },
            None => {
                self.error(catalogue::not_a_word(e.span, what, &options));
                None
            }
        }
    }

    /// A flag: no argument (true) or a boolean.
    pub(super) fn prop_flag(&mut self, p: &Property, scope: &Scope) -> Option<bool> {
        if p.args.is_empty() {
            return Some(true);
        }
        let e = self.one_arg(p)?;
        match self.eval(e, scope)? {
            super::value::Value::Bool(b) => Some(b),
            other => {
                self.error(catalogue::not_boolean(
                    e.span,
                    &p.key.name,
                    &other.describe(),
                ));
                None
            }
        }
    }

    /// A string property.
    pub(super) fn prop_string(&mut self, p: &Property, scope: &Scope) -> Option<String> {
        let e = self.one_arg(p)?;
        match self.eval(e, scope)? {
            super::value::Value::Str(s) => Some(s),
            other => {
                self.error(catalogue::not_string(
                    e.span,
                    &p.key.name,
                    &other.describe(),
                ));
                None
            }
        }
    }

    /// Report two properties that exclude each other.
    pub(super) fn conflict(&mut self, a: &Property, b: &Property) {
        self.error(catalogue::conflict(&a.key, &b.key));
    }
}

/// The noun for the value of a keyword property, for messages.
fn noun(key: &str) -> &str {
    match key {
        "normalize" => "normalisation",
        "reduce" => "reduction",
        "component" => "sensor component",
        "exclude" => "exclusion",
        k => k,
    }
}

/// `a` or `an`.
fn article(noun: &str) -> &'static str {
    if noun.starts_with(['a', 'e', 'i', 'o', 'u']) {
        "an"
    } else {
        "a"
    }
}

/// A value with its unit, for messages.
pub(super) fn show(x: f64, dim: Dimension) -> String {
    crate::units::format_quantity(x, dim)
}
