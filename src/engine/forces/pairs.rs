//! The central pair kernels, evaluated once per pair on the upper half of
//! the neighbour list, and each particle's sum over its full row: the
//! innermost loops of the engine.

use crate::engine::geometry::Geometry;
use crate::engine::neighbors::Neighbor;
use crate::limit::MAX_PAIR_KERNELS;
use crate::model::PairStyle;
use crate::potentials::vector::V3;

/// What an evaluation with energies sums over a chunk of rows: the pair
/// energy of each kernel (J) and the pair virial Σ r_ij · f_ij (J), each
/// pair counted once, on its upper entry.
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

/// What the evaluation of the pairs reads.
pub(super) struct Kernels<'a> {
    pub pairs: &'a [PairTerm],
    /// Kernels that act now (bit k: `pairs[k]`).
    pub mask: u16,
    pub pos: &'a [V3],
    pub geom: &'a Geometry,
}

impl Kernels<'_> {
    /// The force on particle i (N) from each partner of its row's upper
    /// half (`upper`, all j > i) into `out`, the sum of the acting kernels
    /// in kernel order; with `ENERGY` each pair's energy per kernel and its
    /// virial r_ij · f_ij are added to `tally`, whole (each pair has one
    /// upper entry). The forces are the same either way, bit for bit. An
    /// entry no acting kernel is on gets 0, which no one reads.
    #[inline(always)]
    pub(super) fn upper<const ENERGY: bool>(
        &self,
        i: usize,
        upper: &[Neighbor],
        out: &mut [V3],
        tally: &mut PairTally,
    ) {
        let xi = self.pos[i];
        for (nb, f) in upper.iter().zip(out) {
            let mut mask = nb.kernels & self.mask;
            if mask == 0 {
                *f = [0.0; 3];
                continue;
            }
            let d = self.geom.delta(xi, self.pos[nb.j as usize]);
            let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            // The first kernel's force as it stands, the others added in
            // kernel order.
            let mut sum = [0.0; 3];
            let mut first = true;
            while mask != 0 {
                let k = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                let fk = if ENERGY {
                    let (ep, fk) = self.pairs[k].eval(r2);
                    tally.energy[k] += ep;
                    // r_ij · f_ij with f_ij = fk d, d = x_i − x_j.
                    tally.virial += fk * r2;
                    fk
                } else {
                    self.pairs[k].force(r2)
                };
                if first {
                    sum = [fk * d[0], fk * d[1], fk * d[2]];
                    first = false;
                } else {
                    sum[0] += fk * d[0];
                    sum[1] += fk * d[1];
                    sum[2] += fk * d[2];
                }
            }
            *f = sum;
        }
    }
}

/// The pair force on particle i (N): the forces of its row's entries, each
/// read from the slot of the pair's upper entry in `upper` (negated for a
/// partner j < i, whose upper entry holds the force on j), summed in the
/// order of the row. `split` is the number of entries with j < i.
#[inline(always)]
pub(super) fn gather(row: &[Neighbor], slots: &[u32], split: usize, mask: u16, upper: &[V3]) -> V3 {
    let mut acc = [0.0; 3];
    let (lo, hi) = row.split_at(split);
    let (slo, shi) = slots.split_at(split);
    for (nb, &s) in lo.iter().zip(slo) {
        if nb.kernels & mask != 0 {
            let f = upper[s as usize];
            acc[0] -= f[0];
            acc[1] -= f[1];
            acc[2] -= f[2];
        }
    }
    for (nb, &s) in hi.iter().zip(shi) {
        if nb.kernels & mask != 0 {
            let f = upper[s as usize];
            acc[0] += f[0];
            acc[1] += f[1];
            acc[2] += f[2];
        }
    }
    acc
}
