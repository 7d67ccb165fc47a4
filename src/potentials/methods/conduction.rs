//! Heat conduction on a lattice: each pair closer than rc carries
//! G (T_j − T_i) from j to i, so dT_i/dt = Σ_j G (T_j − T_i) / (m_i c_i);
//! heat is conserved pair by pair. On a lattice of spacing dx with
//! nearest neighbours only this is the heat equation with diffusivity
//! α = G dx² / (m c). The kernel is `engine/methods/conduction.rs`.

use serde::{Deserialize, Serialize};

use super::{Frozen, Meta, PairMethod, SPECIFIC_HEAT, TEMPERATURE};
use crate::potentials::{Param, Potential, Range, Values};
use crate::units::Dimension;

/// The parameters of lattice conduction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Conduction {
    /// Conductance of one pair, W/K (> 0).
    pub conductance: f64,
    /// Range, m (> 0).
    pub rc: f64,
}

impl Potential for Conduction {
    const NAME: &'static str = "conduction";
    const FORMULA: &'static str = "dTᵢ/dt = Σⱼ G (Tⱼ − Tᵢ) / (mᵢ cᵢ) over the pairs closer than rc";
    const PARAMS: &'static [Param] = &[
        Param::required(
            "conductance",
            Dimension::CONDUCTANCE,
            Range::Positive,
            "1e-3 W/K",
            "conductance G of one pair",
        ),
        Param::required("rc", Dimension::LENGTH, Range::Positive, "1.5 mm", "range"),
    ];

    fn build(v: &Values) -> Result<Conduction, String> {
        Ok(Conduction {
            conductance: v.value("conductance"),
            rc: v.value("rc"),
        })
    }

    fn values(&self) -> Vec<f64> {
        vec![self.conductance, self.rc]
    }

    fn examples() -> Vec<Conduction> {
        vec![Conduction {
            conductance: 0.05,
            rc: 1.5e-3,
        }]
    }
}

impl PairMethod for Conduction {
    const META: Meta = Meta {
        selected_by: None,
        form: "the lattice form",
        columns: &[TEMPERATURE, SPECIFIC_HEAT],
        evolves: Some("temperature"),
        radius: false,
        frozen: Frozen::Pairs,
    };

    fn cutoff(&self) -> f64 {
        self.rc
    }
}
