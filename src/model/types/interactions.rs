//! Interactions: bonds, angles, dihedrals, pair kernels and fixes, as the
//! model holds them.

use serde::{Deserialize, Serialize};

/// What kind of statement an interaction came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InteractionKind {
    /// `bond`.
    Bond,
    /// `angle`.
    Angle,
    /// `dihedral`.
    Dihedral,
    /// `pair`.
    Pair,
    /// `fix`.
    Fix,
}

/// One instance of an interaction statement: the unit a switch turns on or off.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Interaction {
    /// Full path of its name (`gates.upper.hinge`), or a generated one
    /// (`cilia.up[0].bond@12`) for an unnamed statement.
    pub name: String,
    /// Statement kind.
    pub kind: InteractionKind,
    /// Style (`rigid`, `harmonic`, `soft`, `tether`, …).
    pub style: String,
    /// Whether it acts from the start.
    pub active: bool,
    /// The statement it comes from (not serialised: the model's JSON is
    /// unchanged), for tools that point at it (`dmp export`).
    #[serde(skip)]
    pub span: crate::source::Span,
}

/// A bond between particles `i` and `j`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Bond {
    /// First particle.
    pub i: u32,
    /// Second particle.
    pub j: u32,
    /// Index into `Model::interactions`.
    pub interaction: u32,
    /// Potential or constraint.
    pub style: BondStyle,
}

/// Bond styles.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "style", rename_all = "snake_case")]
pub enum BondStyle {
    /// A potential of the bond registry ([`crate::potentials::bond`]).
    Potential(crate::potentials::bond::Bond),
    /// A constraint |r| = r0, m (> 0).
    Rigid {
        /// Length, m.
        r0: f64,
    },
}

impl BondStyle {
    /// The keyword it was written with (`rigid`, `harmonic`, …).
    pub fn name(&self) -> &'static str {
        match self {
            BondStyle::Potential(p) => p.name(),
            BondStyle::Rigid { .. } => crate::potentials::bond::RIGID,
        }
    }
}

/// An angle potential at the middle particle `j` of `i–j–l`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Angle {
    /// First outer particle.
    pub i: u32,
    /// Vertex.
    pub j: u32,
    /// Second outer particle.
    pub l: u32,
    /// Index into `Model::interactions`.
    pub interaction: u32,
    /// The potential ([`crate::potentials::angle`]).
    pub potential: crate::potentials::angle::Angle,
}

/// A dihedral potential on the torsion of the chain `i–j–k–l` (the angle
/// between the planes (i, j, k) and (j, k, l), IUPAC sign; 3-D only).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Dihedral {
    /// First particle.
    pub i: u32,
    /// Second particle (first of the central bond).
    pub j: u32,
    /// Third particle (second of the central bond).
    pub k: u32,
    /// Fourth particle.
    pub l: u32,
    /// Index into `Model::interactions`.
    pub interaction: u32,
    /// The potential ([`crate::potentials::dihedral`]).
    pub potential: crate::potentials::dihedral::Dihedral,
}

/// A set of particles: everyone, or listed members.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Selection {
    /// Every particle.
    All,
    /// These particles, in this order.
    Members(Vec<u32>),
}

impl Selection {
    /// Number of particles selected, out of `total`.
    pub fn len(&self, total: usize) -> usize {
        match self {
            Selection::All => total,
            Selection::Members(m) => m.len(),
        }
    }
}

/// A pair kernel between two selections.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PairKernel {
    /// Index into `Model::interactions`.
    pub interaction: u32,
    /// One side.
    pub a: Selection,
    /// Other side (pairs with one particle in each, in either order).
    pub b: Selection,
    /// The potential.
    pub style: PairStyle,
    /// Pairs skipped.
    pub exclude: Exclusion,
    /// When side `a` was written as types only (`type(water) + type(ice)`,
    /// `all`): those types. A particle that changes type then leaves or
    /// joins the side with its type.
    #[serde(default)]
    pub a_types: Option<Vec<u32>>,
    /// The same for side `b`.
    #[serde(default)]
    pub b_types: Option<Vec<u32>>,
}

/// Pair kernels: a central potential of the registry, or a particle
/// method that reads velocities and properties.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "style", rename_all = "snake_case")]
pub enum PairStyle {
    /// A central potential E(r) ([`crate::potentials::pair`]).
    Central(crate::potentials::pair::Pair),
    /// A particle method ([`crate::potentials::methods`]) bound to the
    /// particles it acts on.
    Method(BoundMethod),
}

/// A particle method with what it reads from the particles.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BoundMethod {
    /// The method and its parameters.
    pub method: crate::potentials::methods::Method,
    /// The property columns of its [`crate::potentials::methods::Meta`]'s
    /// `columns`, in that order (unused slots 0).
    pub columns: [u32; MAX_COLUMNS],
    /// For a method that reads radii: the largest contact distance
    /// R_i + R_j over its pairs, m; 0 otherwise.
    pub reach: f64,
}

/// The most property columns a particle method reads.
pub const MAX_COLUMNS: usize = 4;

impl BoundMethod {
    /// The column of property `name`, one of its method's columns.
    pub fn column(&self, name: &str) -> u32 {
        let meta = self.method.meta();
        let k = meta.columns.iter().position(|c| c.name == name);
        debug_assert!(k.is_some(), "`{name}` is not read by this method");
        self.columns[k.unwrap_or(0)]
    }
}

impl PairStyle {
    /// Interaction range, m.
    pub fn cutoff(&self) -> f64 {
        match self {
            PairStyle::Central(p) => p.cutoff(),
            PairStyle::Method(m) => m.method.cutoff().max(m.reach),
        }
    }

    /// Whether the force is central and depends on the distance only; the
    /// others read velocities and properties.
    pub fn is_central(&self) -> bool {
        matches!(self, PairStyle::Central(_))
    }
}

/// Which pairs a kernel skips.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, Default)]
pub struct Exclusion {
    /// Particles joined by a bond.
    pub bonded: bool,
    /// Outer particles of an angle (1–3 neighbours).
    pub angles: bool,
    /// Pairs of particle types (indices into `Model::types`), unordered:
    /// each written `[low, high]`, the list sorted and without repeats. A
    /// particle's type is read when the neighbour list is built, so a
    /// particle that changes type follows its new type's exclusions.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub types: Vec<[u32; 2]>,
}

impl Exclusion {
    /// Whether the pair of types `a`, `b` (either order) is excluded.
    pub fn excludes_types(&self, a: u32, b: u32) -> bool {
        self.types.binary_search(&[a.min(b), a.max(b)]).is_ok()
    }
}

/// A one-body fix on a selection.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Fix {
    /// Index into `Model::interactions`.
    pub interaction: u32,
    /// Particles it acts on.
    pub on: Selection,
    /// What it does.
    pub style: FixStyle,
    /// When `on` was written as types only: those types (see
    /// [`PairKernel::a_types`]).
    #[serde(default)]
    pub on_types: Option<Vec<u32>>,
}

/// Fix styles.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "style", rename_all = "snake_case")]
pub enum FixStyle {
    /// A one-body force of the fix registry ([`crate::potentials::fixes`]).
    Body(crate::potentials::fixes::Fix),
    /// The particles never move.
    Freeze,
    /// Langevin thermostat at temperature T (K) with friction γ (kg/s):
    /// under velocity Verlet an exact Ornstein–Uhlenbeck update of the
    /// velocities for half a step before and after each step (OBABO);
    /// under the overdamped integrator a drag γ and the Brownian
    /// displacement that goes with it.
    Langevin {
        /// Temperature, K (> 0).
        temperature: f64,
        /// Friction per particle, kg/s (> 0).
        gamma: f64,
    },
    /// Holds a property of the particles at a value (a heat bath holding a
    /// temperature): property column `property` is reset to `value` (SI)
    /// after every step, and its rate ignored.
    Hold {
        /// Property column.
        property: u32,
        /// Value held, SI.
        value: f64,
    },
}

impl FixStyle {
    /// The keyword it was written with (`tether`, `freeze`, …).
    pub fn name(&self) -> &'static str {
        match self {
            FixStyle::Body(f) => f.name(),
            FixStyle::Freeze => "freeze",
            FixStyle::Langevin { .. } => "langevin",
            FixStyle::Hold { .. } => "hold",
        }
    }
}
