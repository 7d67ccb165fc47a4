//! Weakly compressible SPH between the particles of one set.
//!
//! Density by the continuity equation, dρ_i/dt = Σ_j m_j v_ij · ∇_i W_ij;
//! pressure by the Tait equation p = B((ρ/ρ0)^γ − 1) + p_b, B = ρ0 c0²/γ;
//! momentum with Monaghan's artificial viscosity and Morris's laminar term
//! (Monaghan 2005; Morris, Fox & Zhu 1997). Mobile particles are fluid;
//! frozen ones are boundary particles whose density evolves like the
//! fluid's and whose pressure pushes it back (Adami, Hu & Adams 2012). The
//! kernel is `engine/methods/sph.rs`.

use serde::{Deserialize, Serialize};

use super::{Frozen, Meta, PairMethod, SmoothingKernel, DENSITY, SMOOTHING};
use crate::potentials::{Default, Param, Potential, Range, Values};
use crate::units::Dimension;

/// The parameters of an SPH fluid.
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
    /// Exponent γ of the Tait equation; 1 gives the linear equation
    /// p = c0² (ρ − ρ0) + p_b.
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
    pub delta: f64,
    /// Thickness of a 2-D slab, m: a particle's mass is spread over it,
    /// so that densities stay in kg/m³. 1 in 3-D (unused).
    pub thickness: f64,
}

/// The `h` of SPH kernels.
pub(super) const H: Param = Param::required(
    "h",
    Dimension::LENGTH,
    Range::Positive,
    "1.3 mm",
    "smoothing length; the kernel reaches 2h",
);
/// The `kernel` of SPH kernels.
pub(super) const KERNEL: Param = Param::optional(
    "kernel",
    Dimension::NONE,
    Default::Value(0.0),
    Range::Keyword(SMOOTHING),
    "cubic",
    "Wendland C2 or the cubic B-spline",
);
/// The slab `thickness` of 2-D SPH kernels.
pub(super) const THICKNESS: Param = Param::optional(
    "thickness",
    Dimension::LENGTH,
    Default::Slab,
    Range::Positive,
    "1 mm",
    "the slab a 2-D particle's mass spreads over (m = ρ0 dx² · thickness)",
);

impl Potential for Sph {
    const NAME: &'static str = "sph";
    const FORMULA: &'static str = "dρᵢ/dt = Σⱼ mⱼ vᵢⱼ·∇ᵢWᵢⱼ; dvᵢ/dt = −Σⱼ mⱼ (pᵢ/ρᵢ² + pⱼ/ρⱼ² + Πᵢⱼ) ∇ᵢWᵢⱼ + Σⱼ mⱼ (2μ/ρᵢρⱼ) (rᵢⱼ·∇ᵢWᵢⱼ)/(r² + 0.01h²) vᵢⱼ; p = ρ0c0²/γ ((ρ/ρ0)^γ − 1) + p_b";
    const PARAMS: &'static [Param] = &[
        H,
        Param::required(
            "rho0",
            Dimension::DENSITY,
            Range::Positive,
            "1000 kg/m^3",
            "reference density",
        ),
        Param::required(
            "c0",
            Dimension::VELOCITY,
            Range::Positive,
            "20 m/s",
            "speed of sound (take ≥ 10× the fastest flow)",
        ),
        Param::optional(
            "exponent",
            Dimension::NONE,
            Default::Value(7.0),
            Range::Positive,
            "1",
            "γ of Tait's equation; 1 is the linear p = c0²(ρ − ρ0) + p_b",
        ),
        Param::optional(
            "background",
            Dimension::PRESSURE,
            Default::Value(0.0),
            Range::NonNegative,
            "100 Pa",
            "background pressure p_b",
        ),
        Param::optional(
            "mu",
            Dimension::VISCOSITY,
            Default::Value(0.0),
            Range::NonNegative,
            "1 mPa*s",
            "dynamic viscosity (laminar term)",
        ),
        Param::optional(
            "alpha",
            Dimension::NONE,
            Default::Value(0.0),
            Range::NonNegative,
            "0.1",
            "artificial viscosity α",
        ),
        Param::optional(
            "delta",
            Dimension::NONE,
            Default::Value(0.0),
            Range::NonNegative,
            "0.1",
            "δ of the density diffusion of Molteni & Colagrossi (δ-SPH): 2δhc0 Σⱼ (mⱼ/ρⱼ)(ρᵢ − ρⱼ)(rᵢⱼ·∇ᵢWᵢⱼ)/r² between fluid particles, which tends to δhc0 ∇²ρ",
        ),
        KERNEL,
        THICKNESS,
    ];

    fn build(v: &Values) -> Result<Sph, String> {
        Ok(Sph {
            h: v.value("h"),
            kernel: SmoothingKernel::from_index(v.value("kernel")),
            rho0: v.value("rho0"),
            c0: v.value("c0"),
            exponent: v.value("exponent"),
            background: v.value("background"),
            mu: v.value("mu"),
            alpha: v.value("alpha"),
            delta: v.value("delta"),
            thickness: v.value("thickness"),
        })
    }

    fn values(&self) -> Vec<f64> {
        vec![
            self.h,
            self.rho0,
            self.c0,
            self.exponent,
            self.background,
            self.mu,
            self.alpha,
            self.delta,
            self.kernel.index(),
            self.thickness,
        ]
    }

    fn examples() -> Vec<Sph> {
        vec![Sph {
            h: 75e-6,
            kernel: SmoothingKernel::Wendland,
            rho0: 1000.0,
            c0: 0.01,
            exponent: 1.0,
            background: 0.0,
            mu: 1e-3,
            alpha: 0.0,
            delta: 0.1,
            thickness: 50e-6,
        }]
    }
}

impl PairMethod for Sph {
    const META: Meta = Meta {
        selected_by: None,
        form: "the SPH fluid",
        columns: &[DENSITY],
        evolves: Some("density"),
        radius: false,
        frozen: Frozen::Rows,
    };

    fn cutoff(&self) -> f64 {
        self.kernel.support(self.h)
    }
}
