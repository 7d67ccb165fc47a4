//! Heat conduction on a lattice: each pair closer than rc carries
//! G (T_j − T_i) from j to i, so dT_i/dt = Σ_j G (T_j − T_i) / (m_i c_i),
//! which conserves heat pair by pair. Declared in
//! `potentials/methods/conduction.rs`.

use super::super::geometry::Geometry;
use super::super::neighbors::NeighborList;
use super::super::state::State;
use super::{add_rates, rows, Context, Kernel};
use crate::model::BoundMethod;
use crate::potentials::methods::Conduction;
use crate::potentials::vector::V3;

/// A conduction kernel ready to evaluate.
#[derive(Debug, Clone)]
pub struct ConductionTerm {
    /// Conductance of a pair, W/K.
    g: f64,
    /// Range, m.
    rc: f64,
    /// Temperature column (K).
    temperature: u32,
    /// Specific heat column (J/(kg·K)).
    specific_heat: u32,
    /// Rate of each particle's temperature (scratch), K/s.
    out: Vec<f64>,
}

impl Kernel for ConductionTerm {
    type Decl = Conduction;

    fn new(c: Conduction, bound: &BoundMethod, cx: &Context) -> ConductionTerm {
        ConductionTerm {
            g: c.conductance,
            rc: c.rc,
            temperature: bound.column("temperature"),
            specific_heat: bound.column("specific_heat"),
            out: vec![0.0; cx.n],
        }
    }

    /// Temperature rates at positions `pos`.
    fn rates(
        &mut self,
        bit: u16,
        pos: &[V3],
        state: &mut State,
        nl: &NeighborList,
        geom: &Geometry,
    ) {
        let State { mass, props, .. } = &*state;
        let (t, c) = (
            &props[self.temperature as usize],
            &props[self.specific_heat as usize],
        );
        let (g, rc2) = (self.g, self.rc * self.rc);
        rows(&mut self.out, |i, rate| {
            *rate = 0.0;
            let mut q = 0.0;
            for nb in nl.row(i) {
                if nb.kernels & bit == 0 {
                    continue;
                }
                let j = nb.j as usize;
                let d = geom.delta(pos[i], pos[j]);
                if d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < rc2 {
                    q += g * (t[j] - t[i]);
                }
            }
            if q != 0.0 {
                *rate = q / (mass[i] * c[i]);
            }
        });
        add_rates(&mut state.rates[self.temperature as usize], &self.out);
    }
}
