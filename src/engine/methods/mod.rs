//! The kernels of the particle methods (`potentials::methods`): SPH, DEM
//! contacts and heat conduction, one file each and one line in `kernels!`.
//! Each reads velocities and properties of the pairs the neighbour list
//! gives it (entries carrying its bit) and adds to the force and
//! property-rate accumulators.
//!
//! Every particle sums its own row into a scratch slot, in fixed chunks
//! (in parallel for large systems); the slots are then added in index
//! order, so the result does not depend on the thread count.

mod conduction;
mod dem;
pub mod smoothing;
mod sph;
mod sph_conduction;

use rayon::prelude::*;

use crate::model::{BoundMethod, Model, PairKernel, PairStyle};
use crate::potentials::methods::{Frozen, Method};

use super::geometry::Geometry;
use super::neighbors::{parallel, NeighborList, CHUNK};
use super::state::State;
use crate::potentials::vector::V3;

/// What a kernel is compiled for.
pub(crate) struct Context<'m> {
    /// Number of particles.
    pub n: usize,
    /// Space dimension, 2 or 3.
    pub dimension: usize,
    /// The model's pair kernel it evaluates (its sides).
    pub kernel: &'m PairKernel,
}

/// The evaluation of a particle method of `potentials::methods`: its
/// forces (and torques), its property rates, and what it does after the
/// properties advance. Each reads the neighbour entries carrying its `bit`.
pub(crate) trait Kernel: Sized {
    /// The declaration it evaluates.
    type Decl;
    /// Compile, with its bound columns and reach.
    fn new(decl: Self::Decl, bound: &BoundMethod, cx: &Context) -> Self;
    /// Add its forces (N) and torques (N·m).
    fn apply(&mut self, _bit: u16, _state: &mut State, _nl: &NeighborList, _geom: &Geometry) {}
    /// Add its property rates, with the particles at `pos`.
    fn rates(
        &mut self,
        _bit: u16,
        _pos: &[V3],
        _state: &mut State,
        _nl: &NeighborList,
        _geom: &Geometry,
    ) {
    }
    /// After the properties advanced.
    fn after_update(&self, _state: &mut State) {}
}

/// The kernels, one line each: `Variant(file::Type)` with the variant of
/// [`Method`] it evaluates. Generates the statically dispatched `Kind`.
macro_rules! kernels {
    ($($Var:ident($file:ident::$Ty:ident)),* $(,)?) => {
        #[derive(Debug, Clone)]
        enum Kind {
            $($Var($file::$Ty)),*
        }

        impl Kind {
            fn new(bound: &BoundMethod, cx: &Context) -> Kind {
                match bound.method {
                    $(Method::$Var(d) => Kind::$Var(<$file::$Ty as Kernel>::new(d, bound, cx))),*
                }
            }

            fn apply(&mut self, bit: u16, state: &mut State, nl: &NeighborList, geom: &Geometry) {
                match self {
                    $(Kind::$Var(t) => t.apply(bit, state, nl, geom)),*
                }
            }

            fn rates(
                &mut self,
                bit: u16,
                pos: &[V3],
                state: &mut State,
                nl: &NeighborList,
                geom: &Geometry,
            ) {
                match self {
                    $(Kind::$Var(t) => t.rates(bit, pos, state, nl, geom)),*
                }
            }

            fn after_update(&self, state: &mut State) {
                match self {
                    $(Kind::$Var(t) => t.after_update(state)),*
                }
            }
        }
    };
}

kernels! {
    Sph(sph::SphTerm),
    Dem(dem::DemTerm),
    Conduction(conduction::ConductionTerm),
    SphConduction(sph_conduction::SphConductionTerm),
}

/// A compiled particle method.
#[derive(Debug, Clone)]
pub struct MethodKernel {
    /// Model interaction index (its on/off switch).
    pub interaction: u32,
    /// Bit of this kernel in neighbour entries.
    pub bit: u16,
    /// The property column it makes evolve.
    evolves: Option<u32>,
    /// Whether it turns the particles it touches.
    rotates: bool,
    kind: Kind,
}

impl MethodKernel {
    /// Compile kernel `k` of the model; `None` for a central kernel, which
    /// the pair loop evaluates instead.
    pub fn new(model: &Model, k: usize, p: &PairKernel) -> Option<MethodKernel> {
        let PairStyle::Method(bound) = &p.style else {
            return None;
        };
        let cx = Context {
            n: model.particles.len(),
            dimension: model.scene.dimension,
            kernel: p,
        };
        Some(MethodKernel {
            interaction: p.interaction,
            bit: 1 << k,
            evolves: bound.method.meta().evolves.map(|name| bound.column(name)),
            rotates: bound.method.rotates(),
            kind: Kind::new(bound, &cx),
        })
    }

    /// Add this kernel's forces.
    pub fn apply(&mut self, state: &mut State, nl: &NeighborList, geom: &Geometry) {
        self.kind.apply(self.bit, state, nl, geom);
    }

    /// Add this kernel's property rates, with the particles at `pos` (the
    /// start of the step, where the neighbour list is valid) and the
    /// state's velocities (the half step under Verlet).
    pub fn rates(&mut self, pos: &[V3], state: &mut State, nl: &NeighborList, geom: &Geometry) {
        self.kind.rates(self.bit, pos, state, nl, geom);
    }

    /// Whether it turns the particles it touches.
    pub fn rotates(&self) -> bool {
        self.rotates
    }

    /// Property columns this kernel makes evolve.
    pub fn evolves(&self) -> Option<u32> {
        self.evolves
    }

    /// Called after the properties advanced (SPH keeps boundary densities
    /// from falling below the reference).
    pub fn after_update(&self, state: &mut State) {
        self.kind.after_update(state);
    }
}

/// Which frozen particles the kernel of `style` sees, as the neighbour
/// list's (rows, pairs) flags.
pub fn frozen_flags(style: &PairStyle) -> (bool, bool) {
    match style {
        PairStyle::Central(_) => (false, false),
        PairStyle::Method(m) => match m.method.meta().frozen {
            Frozen::Skipped => (false, false),
            Frozen::Rows => (true, false),
            Frozen::Pairs => (true, true),
        },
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
    if !parallel(out.len()) {
        out.chunks_mut(CHUNK).enumerate().for_each(chunk);
    } else {
        out.par_chunks_mut(CHUNK).enumerate().for_each(chunk);
    }
}
