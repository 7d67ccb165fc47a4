//! Pair kernels that are not central forces: SPH, DEM contacts and heat
//! conduction. Each reads velocities and properties of the pairs the
//! neighbour list gives it (entries carrying its bit) and adds to the force
//! and property-rate accumulators.
//!
//! Every particle sums its own row into a scratch slot, in fixed chunks
//! (in parallel for large systems); the slots are then added in index
//! order, so the result does not depend on the thread count.

pub mod conduction;
pub mod dem;
pub mod smoothing;
pub mod sph;

use rayon::prelude::*;

use crate::model::{Model, PairKernel, PairStyle, Selection};

use super::geometry::Geometry;
use super::neighbors::{NeighborList, CHUNK, PAR_MIN};
use super::state::State;
use crate::potentials::vector::V3;

/// A compiled non-central pair kernel.
#[derive(Debug, Clone)]
pub struct Method {
    /// Model interaction index (its on/off switch).
    pub interaction: u32,
    /// Bit of this kernel in neighbour entries.
    pub bit: u16,
    kind: Kind,
}

#[derive(Debug, Clone)]
enum Kind {
    Sph(sph::SphTerm),
    Dem(dem::DemTerm),
    Conduction(conduction::ConductionTerm),
    SphConduction(conduction::SphConductionTerm),
}

impl Method {
    /// Compile kernel `k` of the model; `None` for a central kernel, which
    /// the pair loop evaluates instead.
    pub fn new(model: &Model, k: usize, p: &PairKernel) -> Option<Method> {
        let n = model.particles.len();
        let kind = match p.style {
            PairStyle::Sph(s) => {
                let mut member = vec![false; n];
                for x in [&p.a, &p.b] {
                    match x {
                        Selection::All => member.iter_mut().for_each(|m| *m = true),
                        Selection::Members(v) => v.iter().for_each(|&i| member[i as usize] = true),
                    }
                }
                Kind::Sph(sph::SphTerm::new(s, model.scene.dimension, member))
            }
            PairStyle::Dem {
                kn,
                restitution,
                friction,
                rolling,
                ..
            } => Kind::Dem(dem::DemTerm::new(kn, restitution, friction, rolling, n)),
            PairStyle::Conduction {
                conductance,
                rc,
                temperature,
                specific_heat,
            } => Kind::Conduction(conduction::ConductionTerm::new(
                conductance,
                rc,
                temperature,
                specific_heat,
                n,
            )),
            PairStyle::SphConduction {
                conductivity,
                h,
                kernel,
                thickness,
                temperature,
                specific_heat,
                density,
            } => Kind::SphConduction(conduction::SphConductionTerm {
                conductivity,
                w: smoothing::Smoothing::new(kernel, h, model.scene.dimension),
                support: kernel.support(h),
                eta2: 0.01 * h * h,
                inv_thickness: 1.0 / thickness,
                temperature,
                specific_heat,
                density,
                out: vec![0.0; n],
            }),
            PairStyle::Central(_) => return None,
        };
        Some(Method {
            interaction: p.interaction,
            bit: 1 << k,
            kind,
        })
    }

    /// Add this kernel's forces.
    pub fn apply(&mut self, state: &mut State, nl: &NeighborList, geom: &Geometry) {
        match &mut self.kind {
            Kind::Sph(t) => t.apply(self.bit, state, nl, geom),
            Kind::Dem(t) => t.apply(self.bit, state, nl, geom),
            Kind::Conduction(_) | Kind::SphConduction(_) => {}
        }
    }

    /// Add this kernel's property rates, with the particles at `pos` (the
    /// start of the step, where the neighbour list is valid) and the
    /// state's velocities (the half step under Verlet).
    pub fn rates(&mut self, pos: &[V3], state: &mut State, nl: &NeighborList, geom: &Geometry) {
        match &mut self.kind {
            Kind::Sph(t) => t.rates(self.bit, pos, state, nl, geom),
            Kind::Conduction(t) => t.rates(self.bit, pos, state, nl, geom),
            Kind::SphConduction(t) => t.rates(self.bit, pos, state, nl, geom),
            Kind::Dem(_) => {}
        }
    }

    /// Whether it turns the particles it touches.
    pub fn rotates(&self) -> bool {
        matches!(&self.kind, Kind::Dem(t) if t.friction > 0.0 || t.rolling > 0.0)
    }

    /// Property columns this kernel makes evolve.
    pub fn evolves(&self) -> Option<u32> {
        match &self.kind {
            Kind::Sph(t) => Some(t.p.density),
            Kind::Conduction(t) => Some(t.temperature),
            Kind::SphConduction(t) => Some(t.temperature),
            Kind::Dem(_) => None,
        }
    }

    /// Called after the properties advanced (SPH keeps boundary densities
    /// from falling below the reference).
    pub fn after_update(&self, state: &mut State) {
        if let Kind::Sph(t) = &self.kind {
            t.clamp_boundary(state);
        }
    }
}

/// Add one kernel's per-particle rates into a property's rate column.
fn add_rates(rates: &mut [f64], out: &[f64]) {
    for (r, x) in rates.iter_mut().zip(out) {
        *r += x;
    }
}

/// Evaluate `row(i)` into `out[i]` for every particle, in fixed chunks.
pub(crate) fn rows<T, F>(out: &mut [T], row: F)
where
    T: Send,
    F: Fn(usize, &mut T) + Sync,
{
    let chunk = |(c, slots): (usize, &mut [T])| {
        for (k, slot) in slots.iter_mut().enumerate() {
            row(c * CHUNK + k, slot);
        }
    };
    if out.len() < PAR_MIN {
        out.chunks_mut(CHUNK).enumerate().for_each(chunk);
    } else {
        out.par_chunks_mut(CHUNK).enumerate().for_each(chunk);
    }
}
