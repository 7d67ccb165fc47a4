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
    /// A vector (2 or 3 components, rotated with the component that places
    /// it) rather than a scalar.
    pub vector: bool,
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
    /// The slab a 2-D particle method spreads its particles' mass over
    /// (m): required in a 2-D scene, refused in 3-D, where it is 1.
    Slab,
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
    /// In (0, 1] (a coefficient of restitution).
    Fraction,
    /// One of these bare words, written as a keyword (`kernel cubic`); the
    /// value is its index in the list, and a [`Default::Value`] is an index
    /// too.
    Keyword(&'static [&'static str]),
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
            vector: false,
            doc,
        }
    }

    /// A vector parameter, zero when absent (a flow, a force, an
    /// acceleration).
    pub const fn vector(
        key: &'static str,
        dimension: Dimension,
        default: Default,
        example: &'static str,
        doc: &'static str,
    ) -> Param {
        Param {
            key,
            dimension,
            default,
            range: Range::Any,
            example,
            vector: true,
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
            vector: false,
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
                Range::Fraction => x > 0.0 && x <= 1.0,
                Range::Keyword(words) => x >= 0.0 && x.fract() == 0.0 && (x as usize) < words.len(),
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
                Range::Fraction => "in (0, 1]",
                Range::Keyword(_) => "one of the keywords listed",
            })
        }
    }
}

/// The values read for a potential's parameters, in the order of its
/// declaration (a scalar in the first of three slots, a vector in all
/// three), the rest value of the tuple it is built for, and the number of
/// particles it acts on.
#[derive(Debug, Clone, PartialEq)]
pub struct Values<'a> {
    params: &'a [Param],
    values: Vec<Option<[f64; 3]>>,
    rest: f64,
    members: usize,
}

impl<'a> Values<'a> {
    /// Values for `params`: `values[k]` for `params[k]`, `None` where the
    /// key was not given (defaults are applied here).
    pub fn new(params: &'a [Param], values: Vec<Option<[f64; 3]>>) -> Values<'a> {
        debug_assert_eq!(params.len(), values.len());
        let values = params
            .iter()
            .zip(values)
            .map(|(p, v)| match (v, p.default) {
                (None, Default::Value(x)) => Some([
                    x,
                    if p.vector { x } else { 0.0 },
                    if p.vector { x } else { 0.0 },
                ]),
                (v, _) => v,
            })
            .collect();
        Values {
            params,
            values,
            rest: f64::NAN,
            members: 0,
        }
    }

    /// Values from a flat list, as [`crate::potentials::Potential::values`]
    /// writes them: one number per scalar, three per vector.
    pub fn from_flat(params: &'a [Param], flat: &[f64]) -> Values<'a> {
        let mut at = 0;
        let values = params
            .iter()
            .map(|p| {
                let n = if p.vector { 3 } else { 1 };
                let mut v = [0.0; 3];
                v[..n].copy_from_slice(&flat[at..at + n]);
                at += n;
                Some(v)
            })
            .collect();
        Values::new(params, values)
    }

    /// The same values for a tuple whose rest length, angle or dihedral is
    /// `rest` (m or rad).
    pub fn at_rest(&self, rest: f64) -> Values<'a> {
        Values {
            rest,
            ..self.clone()
        }
    }

    /// The same values for a fix acting on `n` particles.
    pub fn on_members(&self, n: usize) -> Values<'a> {
        Values {
            members: n,
            ..self.clone()
        }
    }

    /// Make these the values of a fix acting on `n` particles, in place.
    pub fn set_members(&mut self, n: usize) {
        self.members = n;
    }

    /// Set parameter `k` (in declaration order) to `v` (SI; a scalar in the
    /// first slot), in place.
    pub fn set(&mut self, k: usize, v: [f64; 3]) {
        self.values[k] = Some(v);
    }

    /// The number of particles a fix acts on (0 when not a fix).
    pub fn members(&self) -> usize {
        self.members
    }

    fn slot(&self, key: &str) -> Option<[f64; 3]> {
        let k = self.params.iter().position(|p| p.key == key);
        debug_assert!(k.is_some(), "`{key}` is not declared");
        k.and_then(|k| self.values[k])
    }

    /// The value of a scalar `key`, SI; `None` when it was not given and
    /// has no fixed default. Keys are the declared ones (checked in debug
    /// builds).
    pub fn get(&self, key: &str) -> Option<f64> {
        self.slot(key).map(|v| v[0])
    }

    /// The value of a key that is required or has a fixed default.
    pub fn value(&self, key: &str) -> f64 {
        self.get(key).unwrap_or(f64::NAN)
    }

    /// The value of a vector `key` with no fixed default, SI, when it was
    /// given; `None` when absent (or NaN, as `values()` writes an absent
    /// one).
    pub fn given_vector(&self, key: &str) -> Option<[f64; 3]> {
        self.slot(key).filter(|v| v.iter().all(|x| !x.is_nan()))
    }

    /// The value of a vector `key`, SI (zero when absent).
    pub fn vector(&self, key: &str) -> [f64; 3] {
        self.slot(key).unwrap_or([0.0; 3])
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
