//! The central pair kernels and one particle's sum over its neighbours,
//! the innermost loop of the engine.

use crate::engine::geometry::Geometry;
use crate::engine::neighbors::Neighbor;
use crate::limit::MAX_PAIR_KERNELS;
use crate::model::PairStyle;
use crate::potentials::vector::V3;

/// What an evaluation with energies sums over a chunk of rows: the pair
/// energy of each kernel (J) and the pair virial Σ r_ij · f_ij (J), each
/// pair counted once (half from each row, or whole from the row of a
/// partner of a frozen particle, which has no row).
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct PairTally {
    pub energy: [f64; MAX_PAIR_KERNELS],
    pub virial: f64,
}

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
    /// order of the list; with `ENERGY` its share of each kernel's pair
    /// energy and of the virial is added to `tally` (the whole of a pair
    /// with a frozen partner, which has no row). The force is the same
    /// either way, bit for bit.
    #[inline(always)]
    pub(super) fn sum<const ENERGY: bool>(
        &self,
        i: usize,
        neighbors: &[Neighbor],
        tally: &mut PairTally,
    ) -> V3 {
        let xi = self.pos[i];
        let mut acc = [0.0; 3];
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
                    let share = if self.frozen[j] { 1.0 } else { 0.5 };
                    tally.energy[k] += share * ep;
                    // r_ij · f_ij with f_ij = fp d, d = x_i − x_j.
                    tally.virial += share * fp * r2;
                    fp
                } else {
                    self.pairs[k].force(r2)
                };
                acc[0] += fp * d[0];
                acc[1] += fp * d[1];
                acc[2] += fp * d[2];
            }
        }
        acc
    }
}
