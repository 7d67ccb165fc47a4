//! Heat conduction in the SPH form of Cleary & Monaghan (1999), selected
//! by `conductivity`: dT_i/dt = (2κ / ρ_i c_i) Σ_j (m_j/ρ_j) (T_i − T_j)
//! (r_ij · ∇_i W_ij)/(r² + 0.01 h²), which tends to κ ∇²T / (ρ c) and
//! conserves heat pair by pair. The kernel is `engine/methods/conduction.rs`.

use serde::{Deserialize, Serialize};

use super::sph::{H, KERNEL, THICKNESS};
use super::{Frozen, Meta, PairMethod, SmoothingKernel, DENSITY, SPECIFIC_HEAT, TEMPERATURE};
use crate::potentials::{Param, Potential, Range, Values};
use crate::units::Dimension;

/// The parameters of SPH conduction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SphConduction {
    /// Thermal conductivity κ, W/(m·K) (> 0).
    pub conductivity: f64,
    /// Smoothing length, m (> 0).
    pub h: f64,
    /// Smoothing kernel.
    pub kernel: SmoothingKernel,
    /// Thickness of a 2-D slab, m (1 in 3-D, unused).
    pub thickness: f64,
}

impl Potential for SphConduction {
    const NAME: &'static str = "conduction";
    const FORMULA: &'static str =
        "dTᵢ/dt = (2κ/ρᵢcᵢ) Σⱼ (mⱼ/ρⱼ)(Tᵢ − Tⱼ)(rᵢⱼ·∇ᵢWᵢⱼ)/(r² + 0.01h²)";
    const PARAMS: &'static [Param] = &[
        Param::required(
            "conductivity",
            Dimension::CONDUCTIVITY,
            Range::Positive,
            "0.6 W/m/K",
            "thermal conductivity κ",
        ),
        H,
        KERNEL,
        THICKNESS,
    ];

    fn build(v: &Values) -> Result<SphConduction, String> {
        Ok(SphConduction {
            conductivity: v.value("conductivity"),
            h: v.value("h"),
            kernel: SmoothingKernel::from_index(v.value("kernel")),
            thickness: v.value("thickness"),
        })
    }

    fn values(&self) -> Vec<f64> {
        vec![self.conductivity, self.h, self.kernel.index(), self.thickness]
    }

    fn examples() -> Vec<SphConduction> {
        vec![SphConduction {
            conductivity: 0.6,
            h: 32.5e-6,
            kernel: SmoothingKernel::Cubic,
            thickness: 25e-6,
        }]
    }
}

impl PairMethod for SphConduction {
    const META: Meta = Meta {
        selected_by: Some("conductivity"),
        form: "the SPH form",
        columns: &[TEMPERATURE, SPECIFIC_HEAT, DENSITY],
        evolves: Some("temperature"),
        radius: false,
        frozen: Frozen::Pairs,
    };

    fn cutoff(&self) -> f64 {
        self.kernel.support(self.h)
    }
}
