//! Heat conduction, in two forms. On a lattice, each pair closer than rc
//! carries G (T_j − T_i) from j to i, so dT_i/dt = Σ_j G (T_j − T_i) / (m_i c_i).
//! In SPH (Cleary & Monaghan 1999), with conductivity κ,
//! dT_i/dt = (2κ / ρ_i c_i) Σ_j (m_j/ρ_j) (T_i − T_j) (r_ij · ∇_i W_ij)/(r² + η²),
//! η² = 0.01 h², which tends to κ ∇²T / (ρ c). Both conserve heat pair by
//! pair.

use super::super::geometry::Geometry;
use super::super::neighbors::NeighborList;
use super::super::state::State;
use super::smoothing::Smoothing;
use super::{add_rates, rows};
use crate::potentials::vector::V3;

/// A conduction kernel ready to evaluate.
#[derive(Debug, Clone)]
pub struct ConductionTerm {
    /// Conductance of a pair, W/K.
    g: f64,
    /// Range, m.
    rc: f64,
    /// Temperature column (K).
    pub temperature: u32,
    /// Specific heat column (J/(kg·K)).
    specific_heat: u32,
    /// Rate of each particle's temperature (scratch), K/s.
    out: Vec<f64>,
}

impl ConductionTerm {
    /// Compile for `n` particles.
    pub fn new(g: f64, rc: f64, temperature: u32, specific_heat: u32, n: usize) -> ConductionTerm {
        ConductionTerm {
            g,
            rc,
            temperature,
            specific_heat,
            out: vec![0.0; n],
        }
    }

    /// Temperature rates at positions `pos`.
    pub(super) fn rates(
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

/// The SPH form, ready to evaluate.
#[derive(Debug, Clone)]
pub struct SphConductionTerm {
    /// Thermal conductivity κ, W/(m·K).
    pub conductivity: f64,
    /// Smoothing kernel.
    pub w: Smoothing,
    /// Support radius 2h, m.
    pub support: f64,
    /// Regularisation η² = 0.01 h², m².
    pub eta2: f64,
    /// 1 / slab thickness in 2-D (1 in 3-D), 1/m.
    pub inv_thickness: f64,
    /// Temperature column (K).
    pub temperature: u32,
    /// Specific heat column (J/(kg·K)).
    pub specific_heat: u32,
    /// Density column (kg/m³).
    pub density: u32,
    /// Rate of each particle's temperature (scratch), K/s.
    pub out: Vec<f64>,
}

impl SphConductionTerm {
    /// Temperature rates at positions `pos`.
    pub(super) fn rates(
        &mut self,
        bit: u16,
        pos: &[V3],
        state: &mut State,
        nl: &NeighborList,
        geom: &Geometry,
    ) {
        let State { mass, props, .. } = &*state;
        let (t, c, rho) = (
            &props[self.temperature as usize],
            &props[self.specific_heat as usize],
            &props[self.density as usize],
        );
        let (w, support2, eta2) = (&self.w, self.support * self.support, self.eta2);
        let scale = 2.0 * self.conductivity * self.inv_thickness;
        rows(&mut self.out, |i, rate| {
            *rate = 0.0;
            let mut sum = 0.0;
            for nb in nl.row(i) {
                if nb.kernels & bit == 0 {
                    continue;
                }
                let j = nb.j as usize;
                let d = geom.delta(pos[i], pos[j]);
                let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                if r2 >= support2 {
                    continue;
                }
                // (r_ij · ∇_i W_ij) = r² · grad_over_r.
                let g = w.grad_over_r(r2.sqrt()) * r2 / (r2 + eta2);
                sum += mass[j] / rho[j] * (t[i] - t[j]) * g;
            }
            if sum != 0.0 {
                *rate = scale * sum / (rho[i] * c[i]);
            }
        });
        add_rates(&mut state.rates[self.temperature as usize], &self.out);
    }
}
