//! Parameters of a potential, declared once beside its formula.
//!
//! A [`Param`] says everything the rest of dmp needs about one key of an
//! interaction block: its name, its dimension, whether it is required or
//! what it defaults to, the values it may take, and an example. The model
//! reads a block against these declarations (so a key cannot be accepted
//! and then not read), `dmp check` prints them, and the language reference's
//! tables are checked against them.

use crate::units::Dimension;

/// One declared parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Param {
    /// The key as written in a scene (`A`, `rc`, `epsilon`).
    pub key: &'static str,
    /// Dimension of its value.
    pub dimension: Dimension,
    /// What an absent key means.
    pub default: Default,
    /// Values it may take.
    pub range: Range,
    /// A value with its unit, used in "add `k 0.2 N/m`" hints.
    pub example: &'static str,
    /// What it is, for the reference (one phrase).
    pub doc: &'static str,
}

/// What an absent parameter means.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Default {
    /// It must be given.
    Required,
    /// This value, SI.
    Value(f64),
    /// The value each bonded tuple has at the start (its length, angle or
    /// dihedral): a spring at rest where it was built.
    Rest,
    /// Computed by the potential from its other parameters; the text says
    /// how (`2.5 σ`).
    Computed(&'static str),
}

/// The values a parameter may take.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Range {
    /// Any finite value.
    Any,
    /// > 0.
    Positive,
    /// ≥ 0.
    NonNegative,
    /// An angle in [0, π] rad.
    Angle,
    /// A whole number ≥ 1 (a multiplicity).
    Multiplicity,
    /// Any angle, rad, taken modulo 2π (a torsion or a phase; the potential
    /// reduces it into (−π, π]).
    Phase,
}

impl Param {
    /// A required parameter.
    pub const fn required(
        key: &'static str,
        dimension: Dimension,
        range: Range,
        example: &'static str,
        doc: &'static str,
    ) -> Param {
        Param {
            key,
            dimension,
            default: Default::Required,
            range,
            example,
            doc,
        }
    }

    /// An optional parameter.
    pub const fn optional(
        key: &'static str,
        dimension: Dimension,
        default: Default,
        range: Range,
        example: &'static str,
        doc: &'static str,
    ) -> Param {
        Param {
            key,
            dimension,
            default,
            range,
            example,
            doc,
        }
    }

    /// Whether `x` (SI) is a value this parameter takes; `None` if so, else
    /// what it must be (`positive`, …).
    pub fn check(&self, x: f64) -> Option<&'static str> {
        let ok = x.is_finite()
            && match self.range {
                Range::Any => true,
                Range::Positive => x > 0.0,
                Range::NonNegative => x >= 0.0,
                Range::Angle => (0.0..=std::f64::consts::PI + 1e-12).contains(&x),
                Range::Multiplicity => x >= 1.0 && x.fract() == 0.0,
                Range::Phase => true,
            };
        if ok {
            None
        } else {
            Some(match self.range {
                Range::Any => "finite",
                Range::Positive => "positive",
                Range::NonNegative => "non-negative",
                Range::Angle => "an angle in [0, 180] deg",
                Range::Multiplicity => "a whole number of at least 1",
                Range::Phase => "a finite angle",
            })
        }
    }
}

/// The values read for a potential's parameters, in the order of its
/// declaration, and the rest value of the tuple it is built for.
#[derive(Debug, Clone, PartialEq)]
pub struct Values<'a> {
    params: &'a [Param],
    values: Vec<Option<f64>>,
    rest: f64,
}

impl<'a> Values<'a> {
    /// Values for `params`: `values[k]` for `params[k]`, `None` where the
    /// key was not given (defaults are applied here).
    pub fn new(params: &'a [Param], values: Vec<Option<f64>>) -> Values<'a> {
        debug_assert_eq!(params.len(), values.len());
        let values = params
            .iter()
            .zip(values)
            .map(|(p, v)| match (v, p.default) {
                (None, Default::Value(x)) => Some(x),
                (v, _) => v,
            })
            .collect();
        Values {
            params,
            values,
            rest: f64::NAN,
        }
    }

    /// The same values for a tuple whose rest length, angle or dihedral is
    /// `rest` (m or rad).
    pub fn at_rest(&self, rest: f64) -> Values<'a> {
        Values {
            rest,
            ..self.clone()
        }
    }

    /// The value of `key`, SI; `None` when it was not given and has no
    /// fixed default. Keys are the declared ones (checked in debug builds).
    pub fn get(&self, key: &str) -> Option<f64> {
        let k = self.params.iter().position(|p| p.key == key);
        debug_assert!(k.is_some(), "`{key}` is not declared");
        k.and_then(|k| self.values[k])
    }

    /// The value of a key that is required or has a fixed default.
    pub fn value(&self, key: &str) -> f64 {
        self.get(key).unwrap_or(f64::NAN)
    }

    /// The tuple's rest value (its initial length, angle or dihedral; m or
    /// rad), NaN when the values are not for a tuple.
    pub fn rest(&self) -> f64 {
        self.rest
    }

    /// The value of `key`, or the tuple's rest value when it was not given.
    pub fn or_rest(&self, key: &str) -> f64 {
        self.get(key).unwrap_or(self.rest)
    }
}
