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
    /// Weakly compressible SPH (density by the continuity equation).
    Sph(Sph),
    /// A DEM contact between spheres (disks in 2-D) of the types' radii:
    /// a linear spring and dashpot along the line of centres,
    /// F_n = k_n δ − γ_n v_n with the overlap δ = R_i + R_j − r, and a
    /// tangential force −min(γ_n |v_t|, μ |F_n|) v̂_t. γ_n is set per pair
    /// from the restitution e and the reduced mass m*:
    /// γ_n = 2 √(m* k_n) (−ln e) / √(π² + ln² e).
    Dem {
        /// Normal stiffness, N/m (> 0).
        kn: f64,
        /// Normal coefficient of restitution, in (0, 1].
        restitution: f64,
        /// Coulomb friction coefficient, dimensionless (≥ 0).
        friction: f64,
        /// Rolling resistance μ_r, dimensionless (≥ 0): a torque
        /// μ_r R* |F_n| against the relative rotation, R* = R_i R_j/(R_i + R_j).
        #[serde(default)]
        rolling: f64,
        /// Largest contact distance R_i + R_j over the kernel's pairs, m.
        reach: f64,
    },
    /// Heat carried between particles closer than rc: particle i gains
    /// G (T_j − T_i) (W) from each, so dT_i/dt = Σ G (T_j − T_i) / (m_i c_i).
    Conduction {
        /// Conductance of one pair, W/K (> 0).
        conductance: f64,
        /// Range, m (> 0).
        rc: f64,
        /// Index of the `temperature` property column (K).
        temperature: u32,
        /// Index of the `specific_heat` property column (J/(kg·K)).
        specific_heat: u32,
    },
    /// Heat conduction in the SPH form of Cleary & Monaghan (1999):
    /// dT_i/dt = (2κ / ρ_i c_i) Σ_j (m_j/ρ_j) (T_i − T_j)
    /// (r_ij · ∇_i W_ij)/(r² + 0.01 h²), which tends to κ ∇²T / (ρ c) and
    /// conserves heat pair by pair.
    SphConduction {
        /// Thermal conductivity κ, W/(m·K) (> 0).
        conductivity: f64,
        /// Smoothing length, m (> 0).
        h: f64,
        /// Smoothing kernel.
        kernel: SmoothingKernel,
        /// Thickness of a 2-D slab, m (1 in 3-D, unused).
        thickness: f64,
        /// Index of the `temperature` property column (K).
        temperature: u32,
        /// Index of the `specific_heat` property column (J/(kg·K)).
        specific_heat: u32,
        /// Index of the `density` property column (kg/m³).
        density: u32,
    },
}

impl PairStyle {
    /// Interaction range, m.
    pub fn cutoff(&self) -> f64 {
        match *self {
            PairStyle::Central(p) => p.cutoff(),
            PairStyle::Dem { reach: rc, .. } | PairStyle::Conduction { rc, .. } => rc,
            PairStyle::Sph(s) => s.kernel.support(s.h),
            PairStyle::SphConduction { kernel, h, .. } => kernel.support(h),
        }
    }

    /// Whether the force is central and depends on the distance only; the
    /// others read velocities and properties.
    pub fn is_central(&self) -> bool {
        matches!(self, PairStyle::Central(_))
    }
}

/// Smoothing kernels of SPH. Both have compact support 2h.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SmoothingKernel {
    /// Wendland C2 (quintic).
    Wendland,
    /// Cubic B-spline (M4).
    Cubic,
}

impl SmoothingKernel {
    /// Support radius for smoothing length `h`, m.
    pub fn support(&self, h: f64) -> f64 {
        2.0 * h
    }
}

/// Weakly compressible SPH between the particles of one set. Mobile
/// particles are fluid; frozen ones are boundary particles whose density
/// evolves like the fluid's and whose pressure pushes it back (dynamic
/// boundary particles). Every particle carries a `density` property.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sph {
    /// Smoothing length, m (> 0).
    pub h: f64,
    /// Smoothing kernel.
    pub kernel: SmoothingKernel,
    /// Reference density, kg/m³ (> 0).
    pub rho0: f64,
    /// Speed of sound, m/s (> 0).
    pub c0: f64,
    /// Exponent γ of the Tait equation p = B((ρ/ρ0)^γ − 1) + p_b,
    /// B = ρ0 c0² / γ; 1 gives the linear equation p = c0² (ρ − ρ0) + p_b.
    pub exponent: f64,
    /// Background pressure p_b, Pa (≥ 0).
    pub background: f64,
    /// Dynamic viscosity of the laminar (Morris) term, Pa·s (≥ 0).
    pub mu: f64,
    /// Artificial (Monaghan) viscosity α, dimensionless (≥ 0).
    pub alpha: f64,
    /// δ of the density diffusion of Molteni & Colagrossi (δ-SPH),
    /// dimensionless (≥ 0; 0.1 is usual): a diffusivity δ h c0 on the
    /// continuity equation between fluid particles.
    #[serde(default)]
    pub delta: f64,
    /// Thickness of a 2-D slab, m: a particle's mass is spread over it,
    /// so that densities stay in kg/m³. 1 in 3-D (unused).
    pub thickness: f64,
    /// Index of the `density` property column.
    pub density: u32,
}

/// Which pairs a kernel skips.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub struct Exclusion {
    /// Particles joined by a bond.
    pub bonded: bool,
    /// Outer particles of an angle (1–3 neighbours).
    pub angles: bool,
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
