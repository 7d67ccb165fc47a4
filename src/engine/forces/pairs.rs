//! The central pair kernels, evaluated once per pair on the upper half of
//! the neighbour list, and each particle's sum over its full row: the
//! innermost loops of the engine.

use rayon::prelude::*;

use super::Forces;
use crate::engine::geometry::Geometry;
use crate::engine::neighbors::{parallel, Neighbor, NeighborList, CHUNK};
use crate::engine::spans;
use crate::engine::state::State;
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

impl Forces {
    /// The central pair kernels' forces on the mobile particles (and the
    /// frozen ones with `reaction`), written to `state.force`, in two
    /// passes over the neighbour list; with `energy`, their energies and
    /// virial added to `energy_of` and `virial`. Returns the pair energy
    /// (J; 0 without `energy`).
    pub(super) fn central_pairs(
        &mut self,
        state: &mut State,
        nl: &NeighborList,
        geom: &Geometry,
        active: &[bool],
        energy: bool,
    ) -> f64 {
        let mut pair = 0.0;
        // Pairs, in two passes: each pair's force evaluated once, on its
        // upper entry (in the row of its lower index, frozen or not); then
        // each mobile particle sums its pairs in the order of its row, into
        // a buffer over the mobile particles. Frozen particles need no
        // force to move: theirs is never written and stays 0, unless a
        // sensor reads it (`reaction`).
        let pairs = &self.pairs;
        let mut pair_mask = 0u16;
        let State {
            pos,
            force,
            frozen,
            mobile,
            ..
        } = &mut *state;
        let (pos, frozen, mobile) = (&*pos, &*frozen, &*mobile);
        for (k, p) in pairs.iter().enumerate() {
            if active[p.interaction as usize] && self.central & (1 << k) != 0 {
                pair_mask |= 1 << k;
            }
        }
        let n = pos.len();
        self.mobile_force.resize(mobile.len(), [0.0; 3]);
        self.pair_tally
            .resize(n.div_ceil(CHUNK), PairTally::default());
        if pair_mask == 0 {
            // No central kernel acts: nothing to look up in the rows.
            self.mobile_force.iter_mut().for_each(|f| *f = [0.0; 3]);
            self.pair_tally.fill(PairTally::default());
        } else {
            let kernels = Kernels {
                pairs,
                mask: pair_mask,
                pos,
                geom,
            };
            // Room for as many as the list has room for: a rebuild that
            // finds more pairs does not allocate here.
            let room = nl.capacity().saturating_sub(self.upper_force.len());
            self.upper_force.reserve_exact(room);
            self.upper_force.resize(nl.upper_len(), [0.0; 3]);
            let at = |c: usize| nl.upper_start((c * CHUNK).min(n));
            let evaluate = |c: usize, out: &mut [V3], tally: &mut PairTally| {
                let base = at(c);
                *tally = PairTally::default();
                for &i in nl.busy(c) {
                    let i = i as usize;
                    let (up, first) = nl.upper(i);
                    let out = &mut out[first - base..first - base + up.len()];
                    if energy {
                        kernels.upper::<true>(i, up, out, tally);
                    } else {
                        kernels.upper::<false>(i, up, out, tally);
                    }
                }
            };
            spans::for_each_span(
                &mut self.upper_force,
                &mut self.pair_tally,
                &at,
                parallel(n),
                &evaluate,
            );
            let upper = &self.upper_force;
            let sum = |i: usize| {
                let (row, slots) = nl.row_slots(i);
                gather(row, slots, nl.lower_len(i), pair_mask, upper)
            };
            let rows = |(mc, fc): (&[u32], &mut [V3])| {
                for (&i, f) in mc.iter().zip(fc) {
                    *f = sum(i as usize);
                }
            };
            if !parallel(mobile.len()) {
                mobile
                    .chunks(CHUNK)
                    .zip(self.mobile_force.chunks_mut(CHUNK))
                    .for_each(rows);
            } else {
                mobile
                    .par_chunks(CHUNK)
                    .zip(self.mobile_force.par_chunks_mut(CHUNK))
                    .for_each(rows);
            }
            if self.reaction {
                // Each frozen particle sums its row (its mobile partners)
                // as a mobile one does: each pair's force on it is the
                // exact opposite of the one its partner sums.
                for (i, f) in force.iter_mut().enumerate() {
                    if frozen[i] {
                        *f = sum(i);
                    }
                }
            }
        }
        for (&i, f) in mobile.iter().zip(&self.mobile_force) {
            force[i as usize] = *f;
        }
        if self.reaction && pair_mask == 0 {
            for (f, &fz) in force.iter_mut().zip(frozen) {
                if fz {
                    *f = [0.0; 3];
                }
            }
        }
        if energy {
            // Fixed-order sums, chunk by chunk: the same on any number of
            // threads.
            for t in &self.pair_tally {
                for (p, &en) in pairs.iter().zip(&t.energy) {
                    pair += en;
                    self.energy_of[p.interaction as usize] += en;
                }
                self.virial += t.virial;
            }
        }
        pair
    }
}
