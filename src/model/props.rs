//! Reading the entries of a block against what the block accepts.
//!
//! A [`Props`] hands out each key once and remembers every key asked for;
//! whatever is left at [`Props::finish`] is unknown and gets a "did you
//! mean" among the keys the block does accept.

use crate::diagnostics::did_you_mean;
use crate::syntax::ast::{Binding, Block, Body, Entry, Property};

use super::build::Builder;
use super::catalogue;

/// The keys each kind of block accepts: the schema of the language beyond
/// its grammar. `"="` admits `name = value` entries.
pub(super) mod keys {
    pub const SCENE: &[&str] = &[
        "dimension",
        "x",
        "y",
        "z",
        "timestep",
        "duration",
        "steps",
        "seed",
        "integrator",
        "output",
        "trajectory",
        "trajectory_format",
        "signal_format",
        "skin",
        "max_stretch",
    ];
    pub const TYPE: &[&str] = &["mass", "radius", "frozen", "neuron", "="];
    pub const PARTICLE: &[&str] = &["type", "velocity", "at", "="];
    pub const LINE: &[&str] = &[
        "type",
        "velocity",
        "from",
        "to",
        "direction",
        "count",
        "spacing",
        "=",
    ];
    pub const POLYLINE: &[&str] = &["type", "velocity", "points", "spacing", "closed", "="];
    pub const RING: &[&str] = &[
        "type", "velocity", "center", "radius", "diameter", "phase", "count", "spacing", "=",
    ];
    pub const RECT: &[&str] = &["type", "velocity", "spacing", "lattice", "from", "to", "="];
    pub const DISK: &[&str] = &[
        "type", "velocity", "spacing", "lattice", "center", "radius", "diameter", "=",
    ];
    pub const FIX_LANGEVIN: &[&str] = &["active", "on", "temperature", "gamma"];
    pub const FIX_HOLD: &[&str] = &["active", "on", "="];
    pub const TRANSITION: &[&str] = &["bond"];
    pub const TRANSITION_BOND: &[&str] = &["k", "within", "with"];
    pub const FIX_FREEZE: &[&str] = &["active", "on"];
    pub const SENSOR: &[&str] = &[
        "record",
        "of",
        "every",
        "frames",
        "start",
        "component",
        "reduce",
        "sample",
        "from",
        "to",
        "interactions",
        "thickness",
    ];
    pub const NETWORK: &[&str] = &["normalize", "every", "each", "layer"];
    pub const LAYER: &[&str] = &["from", "size", "activation", "window", "recurrent"];
    pub const EXPERIMENT: &[&str] = &[
        "runs",
        "train",
        "validate",
        "target",
        "normalize",
        "network",
        "population",
        "training",
        "outcome",
        // Read to say that they belong to reinforcement learning.
        "episodes",
        "evaluate",
        "baseline",
    ];
    /// An experiment with `reward`: reinforcement learning.
    pub const LEARNING: &[&str] = &[
        "network",
        "reward",
        "score",
        "episodes",
        "evaluate",
        "baseline",
        "training",
        // Read to say that they belong to a supervised experiment.
        "runs",
        "train",
        "validate",
        "target",
        "normalize",
        "population",
        "outcome",
    ];
    pub const BASELINE: &[&str] = &["action"];
    pub const RL_TRAINING: &[&str] = &[
        "method",
        "actions",
        "spread",
        "batch",
        "epochs",
        "learning_rate",
        "gamma",
        "lambda",
        "clip",
        "value",
        "entropy",
        // Read to say that they belong to supervised training.
        "optimizer",
        "momentum",
        "loss",
        "restarts",
    ];
    pub const OUTCOME: &[&str] = &["of", "region"];
    pub const REGION: &[&str] = &["x", "y", "z", "value"];
    pub const POPULATION: &[&str] = &["="];
    pub const TRAINING: &[&str] = &[
        "batch",
        "epochs",
        "learning_rate",
        "momentum",
        "optimizer",
        "loss",
        "restarts",
        // Read to say that they belong to reinforcement learning.
        "method",
        "actions",
        "spread",
        "gamma",
        "lambda",
        "clip",
        "value",
        "entropy",
    ];
}

/// The entries of one block being read.
pub(super) struct Props<'a> {
    body: &'a Body,
    used: Vec<bool>,
    known: Vec<&'static str>,
    /// The builder's count of diagnostics when this block was first read.
    errors_before: Option<usize>,
    /// What the block is, for messages (`ring`, `scene`, …).
    pub what: String,
}

impl<'a> Props<'a> {
    /// Read `body`, a block that accepts the keys `known` (see [`keys`]).
    pub fn new(body: &'a Body, what: impl Into<String>, known: &[&'static str]) -> Props<'a> {
        Props {
            body,
            used: vec![false; body.entries.len()],
            known: known.to_vec(),
            errors_before: None,
            what: what.into(),
        }
    }

    /// Stop reading without judging the entries (after an error that makes
    /// the rest meaningless, such as an unknown style).
    pub fn abandon(self) {}

    /// The property `key`, if present. A second one is an error.
    pub fn get(&mut self, b: &mut Builder, key: &'static str) -> Option<&'a Property> {
        self.errors_before.get_or_insert(b.sink.pushed());
        debug_assert!(
            self.known.contains(&key),
            "`{key}` is read but not listed for {}",
            self.what
        );
        let mut found: Option<&'a Property> = None;
        for (i, e) in self.body.entries.iter().enumerate() {
            if let Entry::Property(p) = e {
                if p.key.name == key {
                    self.used[i] = true;
                    if let Some(first) = found {
                        b.error(catalogue::duplicate_property(
                            p.key.span,
                            key,
                            &self.what,
                            first.key.span,
                        ));
                    } else {
                        found = Some(p);
                    }
                }
            }
        }
        found
    }

    /// Whether `key` is written in the block (without reading it).
    pub fn has(&self, key: &str) -> bool {
        self.body
            .entries
            .iter()
            .any(|e| matches!(e, Entry::Property(p) if p.key.name == key))
    }

    /// The property `key`, reporting it missing when absent.
    pub fn require(
        &mut self,
        b: &mut Builder,
        key: &'static str,
        example: &str,
    ) -> Option<&'a Property> {
        let p = self.get(b, key);
        if p.is_none() {
            b.error(catalogue::missing_property(
                self.head(),
                &self.what,
                key,
                example,
            ));
        }
        p
    }

    /// Where to point when something is missing: the opening of the body.
    pub fn head(&self) -> crate::syntax::Span {
        let s = self.body.span;
        crate::syntax::Span {
            end: s.start + 1.min(s.len() as u32),
            ..s
        }
    }

    /// All `name = expr` entries.
    pub fn assignments(&mut self) -> Vec<&'a Binding> {
        let mut out = vec![];
        for (i, e) in self.body.entries.iter().enumerate() {
            if let Entry::Assign(a) = e {
                self.used[i] = true;
                out.push(a);
            }
        }
        out
    }

    /// Every property `key` (a key that may be written several times).
    pub fn all(&mut self, key: &'static str) -> Vec<&'a Property> {
        debug_assert!(self.known.contains(&key));
        let mut out = vec![];
        for (i, e) in self.body.entries.iter().enumerate() {
            if let Entry::Property(p) = e {
                if p.key.name == key {
                    self.used[i] = true;
                    out.push(p);
                }
            }
        }
        out
    }

    /// All nested blocks of this kind.
    pub fn blocks(&mut self, kind: &'static str) -> Vec<&'a Block> {
        debug_assert!(self.known.contains(&kind));
        let mut out = vec![];
        for (i, e) in self.body.entries.iter().enumerate() {
            if let Entry::Block(bl) = e {
                if bl.kind.name == kind {
                    self.used[i] = true;
                    out.push(bl);
                }
            }
        }
        out
    }

    /// Report every entry the block does not accept. Entries the block
    /// accepts but that were not read (because reading stopped at an error)
    /// are not reported again.
    pub fn finish(self, b: &mut Builder) {
        let keys: Vec<&str> = self.known.iter().copied().filter(|k| *k != "=").collect();
        // A block read without an error has read every key it accepts; one
        // left over is accepted but means nothing where it stands.
        let clean = self.errors_before == Some(b.sink.pushed());
        for (i, e) in self.body.entries.iter().enumerate() {
            if self.used[i] {
                continue;
            }
            let (key, span) = match e {
                // A key the block takes, in the wrong form: a value where a
                // block is read, or a block where a value is.
                Entry::Property(p) if BLOCKS.contains(&p.key.name.as_str()) => {
                    if self.known.contains(&p.key.name.as_str()) {
                        b.error(catalogue::wrong_form(
                            &p.key.name,
                            p.key.span,
                            &self.what,
                            true,
                        ));
                    }
                    continue;
                }
                Entry::Block(bl)
                    if self.known.contains(&bl.kind.name.as_str())
                        && !BLOCKS.contains(&bl.kind.name.as_str()) =>
                {
                    b.error(catalogue::wrong_form(
                        &bl.kind.name,
                        bl.kind.span,
                        &self.what,
                        false,
                    ));
                    continue;
                }
                Entry::Property(p) if self.known.contains(&p.key.name.as_str()) => {
                    if clean {
                        b.error(catalogue::no_effect(p.key.span, &p.key.name, &self.what));
                    }
                    continue;
                }
                Entry::Block(bl) if self.known.contains(&bl.kind.name.as_str()) => continue,
                Entry::Assign(_) if self.known.contains(&"=") => continue,
                Entry::Property(p) => (&p.key.name, p.key.span),
                Entry::Block(bl) => (&bl.kind.name, bl.kind.span),
                Entry::Assign(a) => {
                    b.error(catalogue::assignment_not_accepted(
                        a.name.span,
                        &self.what,
                        &list(&keys),
                    ));
                    continue;
                }
            };
            let help = did_you_mean(key, keys.iter().copied(), || {
                format!("the {} takes {}", self.what, list(&keys))
            });
            b.error(catalogue::unknown_property(span, key, &self.what, help));
        }
    }
}

/// The keys read as nested blocks (`key [name] { … }`); every other key
/// takes values.
const BLOCKS: &[&str] = &[
    "layer",
    "baseline",
    "population",
    "training",
    "outcome",
    "region",
    "bond",
];

fn list(keys: &[&str]) -> String {
    let mut k: Vec<&str> = keys.to_vec();
    k.sort();
    k.dedup();
    if k.is_empty() {
        return "nothing".into();
    }
    k.iter()
        .map(|s| format!("`{s}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diagnostics::{Code, Sources};
    use crate::syntax::ast::Item;

    /// The body of `type t { … }` in `text`.
    fn body(text: &str) -> (Sources, crate::syntax::ast::File) {
        let mut sources = Sources::new();
        let id = sources.add("t.dmp".into(), "t.dmp".into(), text);
        let file = crate::syntax::parse(text, id).expect("parses");
        (sources, file)
    }

    #[test]
    fn an_accepted_key_a_clean_reader_leaves_unread_is_reported() {
        let (sources, file) = body("type t { mass 1 kg; radius 1 um }");
        let Item::Type(t) = &file.items[0] else {
            panic!("a type");
        };
        let read = |keys: &[&'static str]| {
            let mut b = Builder::new(&sources, Default::default());
            let mut p = Props::new(&t.body, "type", &["mass", "radius"]);
            for k in keys {
                p.get(&mut b, k);
            }
            p.finish(&mut b);
            b.sink.into_sorted()
        };
        // Both read: nothing to say.
        assert!(read(&["mass", "radius"]).is_empty());
        // `radius` accepted but never read, and no error in the block: it
        // is reported, not silently dropped.
        let d = read(&["mass"]);
        assert_eq!(d.len(), 1, "{d:?}");
        assert_eq!(d[0].code, Code::PropertyConflict);
        assert!(
            d[0].message.contains("`radius` has no effect"),
            "{}",
            d[0].message
        );
    }
}
