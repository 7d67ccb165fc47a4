//! The central pair kernels and one particle's sum over its neighbours,
//! the innermost loop of the engine.

use crate::engine::geometry::Geometry;
use crate::engine::neighbors::Neighbor;
use crate::model::PairStyle;
use crate::potentials::vector::V3;

/// A pair kernel ready to evaluate.
#[derive(Debug, Clone, Copy)]
pub struct PairTerm {
    /// The kernel.
    pub style: PairStyle,
    /// Model interaction index.
    pub interaction: u32,
}

impl PairTerm {
    /// The force factor alone (N/m) of a central kernel, bit for bit the
    /// factor `eval` returns, so that evaluating the energies does not
    /// change the trajectory.
    #[inline(always)]
    pub fn force(&self, r2: f64) -> f64 {
        match &self.style {
            PairStyle::Central(p) => p.force(r2),
            // Not central: evaluated by their own modules, never here.
            _ => 0.0,
        }
    }

    /// Energy (J) and force factor (N/m) of a central kernel at squared
    /// distance r2.
    #[inline(always)]
    pub fn eval(&self, r2: f64) -> (f64, f64) {
        match &self.style {
            PairStyle::Central(p) => p.eval(r2),
            _ => (0.0, 0.0),
        }
    }
}

/// What one particle's pair sum reads.
pub(super) struct Row<'a> {
    pub pairs: &'a [PairTerm],
    /// Kernels that act now (bit k: `pairs[k]`).
    pub mask: u16,
    pub pos: &'a [V3],
    pub frozen: &'a [bool],
    pub geom: &'a Geometry,
}

impl Row<'_> {
    /// The pair force on particle i (N) from its neighbours, summed in the
    /// order of the list, and with `ENERGY` its share of the pair energy (J;
    /// the whole of a pair with a frozen partner, which has no row).
    #[inline(always)]
    pub(super) fn sum<const ENERGY: bool>(&self, i: usize, neighbors: &[Neighbor]) -> (V3, f64) {
        let xi = self.pos[i];
        let mut acc = [0.0; 3];
        let mut ei = 0.0;
        for nb in neighbors {
            let mut mask = nb.kernels & self.mask;
            if mask == 0 {
                continue;
            }
            let j = nb.j as usize;
            let d = self.geom.delta(xi, self.pos[j]);
            let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            while mask != 0 {
                let k = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                let fp = if ENERGY {
                    let (ep, fp) = self.pairs[k].eval(r2);
                    ei += if self.frozen[j] { ep } else { 0.5 * ep };
                    fp
                } else {
                    self.pairs[k].force(r2)
                };
                acc[0] += fp * d[0];
                acc[1] += fp * d[1];
                acc[2] += fp * d[2];
            }
        }
        (acc, ei)
    }
}
