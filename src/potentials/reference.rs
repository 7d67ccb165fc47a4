//! The language reference's tables of registered potentials (and sensor
//! quantities), written from
//! the registries so that the reference cannot drift from what the model
//! accepts. `tests/reference.rs` checks that `grammar/README.md` holds them
//! verbatim (and rewrites them with `DMP_BLESS=1`).

use super::angle::Angle;
use super::bond::{self, Bond};
use super::dihedral::Dihedral;
use super::fixes::Fix;
use super::methods::Method;
use super::pair::Pair;
use super::quantities::collective::{Collective, Operands};
use super::quantities::Quantity;
use super::{Default, Entry, Param, Range};
use crate::units::format_quantity;

/// One section of the reference: the family keyword and its tables, in
/// registration order.
pub fn tables() -> Vec<(&'static str, String)> {
    let mut bonds = style(
        "bond",
        bond::RIGID,
        bond::RIGID_FORMULA,
        bond::RIGID_PARAMS,
        "each pair's initial distance",
    );
    bonds += &family("bond", Bond::REGISTRY, "each pair's initial distance");
    vec![
        ("bond", bonds),
        (
            "angle",
            family("angle", Angle::REGISTRY, "each triple's initial angle"),
        ),
        (
            "dihedral",
            family(
                "dihedral",
                Dihedral::REGISTRY,
                "each quadruple's initial torsion",
            ),
        ),
        ("pair", family("pair", Pair::REGISTRY, "")),
        ("method", methods()),
        ("fix", family("fix", Fix::REGISTRY, "")),
        ("quantity", quantities()),
        ("collective", collectives()),
    ]
}

/// The table of sensor quantities (`record NAME`).
fn quantities() -> String {
    let mut s = String::from("| `record` | reads | unit | kind |\n|---|---|---|---|\n");
    for e in Quantity::REGISTRY {
        let kind = if e.vector {
            "vector: `component` applies"
        } else {
            "scalar"
        };
        s += &format!(
            "| `{}` | {} | {} | {kind} |\n",
            e.name,
            e.doc,
            e.dimension.unit()
        );
    }
    s + "\n"
}

/// The table of collective sensor quantities (`record NAME` of many
/// particles at once), with the keys each reads.
fn collectives() -> String {
    let mut s = String::from("| `record` | reads | unit | keys | kind |\n|---|---|---|---|---|\n");
    for e in Collective::REGISTRY {
        let keys = match e.operands {
            Operands::System => "—",
            Operands::Box => "`thickness` (2-D, optional)",
            Operands::Of => "`of`",
            Operands::FromTo => "`from`, `to`",
            Operands::Interactions => "`interactions` (optional), `reduce`",
        };
        let unit = if e.operands == Operands::Box {
            format!(
                "{} (2-D without `thickness`: {})",
                e.dimension.unit(),
                e.quantity.dimension(2, false).unit()
            )
        } else {
            e.dimension.unit()
        };
        let kind = if e.vector {
            "vector: `component` applies"
        } else {
            "scalar"
        };
        s += &format!("| `{}` | {} | {unit} | {keys} | {kind} |\n", e.name, e.doc);
    }
    s + "\n"
}

/// The particle methods (`pair sph`, …), each form of a keyword under its
/// selecting key.
fn methods() -> String {
    Method::REGISTRY
        .iter()
        .zip(Method::META)
        .map(|(e, m)| {
            let name = match m.selected_by {
                Some(k) => format!("{}` with `{k}", e.name),
                None => e.name.to_string(),
            };
            style("pair", &name, e.formula, e.params, "")
        })
        .collect()
}

fn family<T>(kind: &str, registry: &'static [Entry<T>], rest: &str) -> String {
    registry
        .iter()
        .map(|e| style(kind, e.name, e.formula, e.params, rest))
        .collect()
}

fn style(kind: &str, name: &str, formula: &str, params: &[Param], rest: &str) -> String {
    let mut s =
        format!("**`{kind} {name}`**: {formula}.\n\n| key | value | default |\n|---|---|---|\n");
    for p in params {
        let what = match p.dimension.name() {
            _ if matches!(p.range, Range::Angle | Range::Phase) => "angle".to_string(),
            _ if matches!(p.range, Range::Keyword(_)) => "keyword".to_string(),
            Some(n) => n.to_string(),
            None if p.dimension.is_none() => "number".to_string(),
            None => format!("quantity in {}", p.dimension.unit()),
        };
        let what = if p.vector {
            format!("{what} vector")
        } else {
            what
        };
        let range = match p.range {
            Range::Any => String::new(),
            Range::Positive => " > 0".into(),
            Range::NonNegative => " ≥ 0".into(),
            Range::Angle => " in [0, 180] deg".into(),
            Range::Multiplicity => ", a whole number ≥ 1".into(),
            Range::Phase => ", any (taken modulo 360 deg)".into(),
            Range::Fraction => " in (0, 1]".into(),
            Range::Keyword(words) => format!(
                ": {}",
                words
                    .iter()
                    .map(|w| format!("`{w}`"))
                    .collect::<Vec<_>>()
                    .join(" or ")
            ),
        };
        let default = match p.default {
            Default::Required => "required".to_string(),
            Default::Value(x) => match p.range {
                Range::Keyword(words) => format!("`{}`", words[x as usize]),
                _ => format_quantity(x, p.dimension),
            },
            Default::Slab => "required in 2-D; refused in 3-D".to_string(),
            Default::Rest => rest.to_string(),
            Default::Computed(how) => how.to_string(),
        };
        s += &format!(
            "| `{}` | {what}{range}: {} (e.g. `{}`) | {default} |\n",
            p.key, p.doc, p.example
        );
    }
    s + "\n"
}
