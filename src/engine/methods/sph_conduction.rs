//! Heat conduction in the SPH form of Cleary & Monaghan (1999), with
//! conductivity κ: dT_i/dt = (2κ / ρ_i c_i) Σ_j (m_j/ρ_j) (T_i − T_j)
//! (r_ij · ∇_i W_ij)/(r² + η²), η² = 0.01 h², which tends to κ ∇²T / (ρ c)
//! and conserves heat pair by pair. Declared in
//! `potentials/methods/sph_conduction.rs`.

use super::super::geometry::Geometry;
use super::super::neighbors::NeighborList;
use super::super::state::State;
use super::smoothing::Smoothing;
use super::{add_rates, rows, Context, Kernel};
use crate::model::BoundMethod;
use crate::potentials::methods::SphConduction;
use crate::potentials::vector::V3;

/// The SPH form, ready to evaluate.
#[derive(Debug, Clone)]
pub struct SphConductionTerm {
    /// Thermal conductivity κ, W/(m·K).
    conductivity: f64,
    /// Smoothing kernel.
    w: Smoothing,
    /// Support radius 2h, m.
    support: f64,
    /// Regularisation η² = 0.01 h², m².
    eta2: f64,
    /// 1 / slab thickness in 2-D (1 in 3-D), 1/m.
    inv_thickness: f64,
    /// Temperature column (K).
    temperature: u32,
    /// Specific heat column (J/(kg·K)).
    specific_heat: u32,
    /// Density column (kg/m³).
    density: u32,
    /// Rate of each particle's temperature (scratch), K/s.
    out: Vec<f64>,
}

impl Kernel for SphConductionTerm {
    type Decl = SphConduction;

    fn new(s: SphConduction, bound: &BoundMethod, cx: &Context) -> SphConductionTerm {
        SphConductionTerm {
            conductivity: s.conductivity,
            w: Smoothing::new(s.kernel, s.h, cx.dimension),
            support: s.kernel.support(s.h),
            eta2: 0.01 * s.h * s.h,
            inv_thickness: 1.0 / s.thickness,
            temperature: bound.column("temperature"),
            specific_heat: bound.column("specific_heat"),
            density: bound.column("density"),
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
