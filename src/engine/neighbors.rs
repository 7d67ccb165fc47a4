//! Neighbour search: cell lists with a Verlet skin.
//!
//! The list is a full list (each particle with a row holds all its
//! neighbours, sorted), indexed as a half list too: the entries of row i
//! with j > i are its upper half ([`NeighborList::upper`]), each pair's
//! upper entry is in the row of its lower index, and every lower entry
//! knows the slot of its mirror ([`NeighborList::slot`]). The central pair
//! kernels evaluate each pair once, on its upper entry, and every particle
//! then sums its pairs' forces over its full row in the order of the row:
//! the same numbers, in the same order, on any number of threads, as if
//! each particle had evaluated its own row. The particle methods read the
//! full rows. Pairs of two frozen particles never enter, except for kernels
//! that carry a property frozen particles hold too (an SPH boundary's
//! density, a wall's temperature). A frozen particle has a row of its
//! mobile partners for the central kernels ([`PairTopology::central`]), so
//! that a pair of a frozen particle and a later mobile one has its upper
//! entry; for the other kernels, only where they need it.
//! Each entry carries the bit mask of the pair kernels that apply to it, with
//! excluded (bonded, 1–3, type-pair) pairs already removed per kernel: the
//! exclusions cost the build, not the force loops, and every kernel (the
//! particle methods too) reads them the same way.
//!
//! The list is rebuilt only when some particle has moved more than half the
//! skin since the last build, so every pair within the cutoff is in it. A
//! kernel is kept on an entry only while the pair is within that kernel's
//! own cutoff plus the skin: a wall particle meets a cilium through a 2 µm
//! contact, not through the 3.5 µm reach of the widest kernel, and such a
//! pair could not come within its cutoff before the next build anyway.

use rayon::prelude::*;

use super::geometry::Geometry;
use crate::potentials::vector::V3;

/// One neighbour of a particle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Neighbor {
    /// The other particle.
    pub j: u32,
    /// Bit k set: pair kernel k acts on this pair.
    pub kernels: u16,
}

/// What the list needs to know about the particles, fixed for a run.
#[derive(Debug, Clone)]
pub struct PairTopology {
    /// Per particle: bit 2k = in side A of kernel k, bit 2k+1 = in side B.
    pub sides: Vec<u32>,
    /// Per particle, sorted: partners it must skip for kernels excluding
    /// bonded pairs.
    pub bonded: Vec<Vec<u32>>,
    /// Per particle, sorted: 1–3 partners (outer particles of an angle).
    pub angle13: Vec<Vec<u32>>,
    /// Kernels that skip bonded pairs (bit mask).
    pub excl_bonded: u16,
    /// Kernels that skip 1–3 pairs (bit mask).
    pub excl_angle: u16,
    /// Kernels that skip each pair of the types some kernel excludes pairs
    /// of: entry `a * types + b` (symmetric) for the slots a and b of two
    /// such types; empty when no kernel excludes types.
    pub excl_types: Vec<u16>,
    /// Per particle type: its slot in `excl_types`, `u32::MAX` for a type
    /// no exclusion names; empty when no kernel excludes types.
    pub type_slot: Vec<u32>,
    /// Number of slots (the side of `excl_types`).
    pub types: usize,
    /// Kernels for which frozen particles get rows too (they carry a
    /// property that evolves: SPH boundary density, temperature).
    pub frozen_rows: u16,
    /// Kernels that act between two frozen particles (conduction).
    pub frozen_pairs: u16,
    /// Kernels for which frozen particles get rows with their mobile
    /// partners: the central kernels, whose pairs are evaluated on the
    /// entry in the row of the lower index. Pairs of two frozen particles
    /// still never enter for them.
    pub central: u16,
    /// Number of kernels (≤ 16).
    pub kernels: usize,
    /// Cutoff of each kernel, m.
    pub cutoffs: Vec<f64>,
}

impl PairTopology {
    /// Kernels acting between i and j, before exclusions.
    #[inline]
    fn mask(&self, i: usize, j: usize) -> u16 {
        let (a, b) = (self.sides[i], self.sides[j]);
        let mut m = 0u16;
        for k in 0..self.kernels {
            let (sa, sb) = (1u32 << (2 * k), 1u32 << (2 * k + 1));
            if (a & sa != 0 && b & sb != 0) || (a & sb != 0 && b & sa != 0) {
                m |= 1 << k;
            }
        }
        m
    }

    /// Kernels particle i takes part in (either side).
    #[inline]
    fn member_of(&self, i: usize) -> u16 {
        let s = self.sides[i];
        let mut m = 0u16;
        for k in 0..self.kernels {
            if (s >> (2 * k)) & 3 != 0 {
                m |= 1 << k;
            }
        }
        m
    }

    fn exclusions(&self, i: usize, j: u32, kind: &[u32]) -> u16 {
        let mut drop = 0;
        if !self.excl_types.is_empty() {
            let (a, b) = (
                self.type_slot[kind[i] as usize],
                self.type_slot[kind[j as usize] as usize],
            );
            if a != u32::MAX && b != u32::MAX {
                drop |= self.excl_types[a as usize * self.types + b as usize];
            }
        }
        if self.excl_bonded != 0 && self.bonded[i].binary_search(&j).is_ok() {
            drop |= self.excl_bonded;
        }
        if self.excl_angle != 0 && self.angle13[i].binary_search(&j).is_ok() {
            drop |= self.excl_angle;
        }
        drop
    }
}

/// A Verlet neighbour list built from cell lists.
#[derive(Debug, Clone)]
pub struct NeighborList {
    /// Largest kernel cutoff, m.
    pub cutoff: f64,
    /// Verlet skin, m.
    pub skin: f64,
    /// Row offsets: neighbours of i are `entries[start[i]..start[i+1]]`.
    pub start: Vec<usize>,
    /// All rows, concatenated.
    pub entries: Vec<Neighbor>,
    /// Positions at the last build.
    reference: Vec<V3>,
    /// Number of builds so far.
    pub builds: u64,
    // Scratch kept between builds, so a rebuild allocates nothing once warm.
    cell_of: Vec<u32>,
    cell_start: Vec<u32>,
    cell_fill: Vec<u32>,
    cell_items: Vec<u32>,
    rows: Vec<Vec<Neighbor>>,
    counts: Vec<usize>,
    /// Per row: the offset in the row of its first entry with j > i.
    split: Vec<u32>,
    /// Per row: the index of its first upper entry among all upper entries
    /// (length n + 1).
    upper_start: Vec<usize>,
    /// Per entry: the index among the upper entries of its own (j > i) or
    /// of its mirror's (j < i; `u32::MAX` if j has no row holding i, which
    /// only happens for entries without central kernels).
    slot: Vec<u32>,
    /// The rows with a non-empty upper half, ascending.
    busy: Vec<u32>,
    /// Per chunk of `CHUNK` rows: the index in `busy` of its first row
    /// (length chunks + 1).
    busy_start: Vec<usize>,
}

/// Particles per chunk of parallel work; fixed so that results never depend
/// on the thread count.
pub const CHUNK: usize = 512;

/// Below this many particles the chunks run on the calling thread: waking
/// the pool costs more than the work. The chunks, and so the results, are
/// the same either way.
pub const PAR_MIN: usize = 4096;

/// Whether work over `n` particles goes to the rayon pool: at least
/// [`PAR_MIN`] of them, and more than one thread to share them (with one,
/// the pool's hand-offs cost and bring nothing). The chunks, and so the
/// results, are the same either way.
#[inline]
pub fn parallel(n: usize) -> bool {
    n >= PAR_MIN && rayon::current_num_threads() > 1
}

impl NeighborList {
    /// An empty list for `n` particles.
    pub fn new(n: usize, cutoff: f64, skin: f64) -> NeighborList {
        NeighborList {
            cutoff,
            skin,
            start: vec![0; n + 1],
            entries: Vec::new(),
            reference: vec![[f64::INFINITY; 3]; n],
            builds: 0,
            cell_of: vec![0; n],
            cell_start: Vec::new(),
            cell_fill: Vec::new(),
            cell_items: vec![0; n],
            rows: Vec::new(),
            counts: vec![0; n],
            split: vec![0; n],
            upper_start: vec![0; n + 1],
            slot: Vec::new(),
            busy: Vec::new(),
            busy_start: Vec::new(),
        }
    }

    /// Whether some particle moved more than half the skin since the build.
    pub fn stale(&self, pos: &[V3], mobile: &[u32], geom: &Geometry) -> bool {
        let limit = 0.25 * self.skin * self.skin;
        if self.builds == 0 {
            return true;
        }
        // Frozen particles never move; in small systems look at the others only.
        if !parallel(pos.len()) {
            return mobile.iter().any(|&i| {
                let d = geom.delta(pos[i as usize], self.reference[i as usize]);
                !(d[0] * d[0] + d[1] * d[1] + d[2] * d[2] <= limit)
            });
        }
        let moved = |(p, r): (&[V3], &[V3])| {
            p.iter().zip(r).any(|(a, b)| {
                let d = geom.delta(*a, *b);
                !(d[0] * d[0] + d[1] * d[1] + d[2] * d[2] <= limit)
            })
        };
        pos.par_chunks(CHUNK)
            .zip(self.reference.par_chunks(CHUNK))
            .any(moved)
    }

    /// Rebuild from positions. A frozen particle gets a row only for the
    /// kernels in `frozen_rows` and `reaction` (with mobile partners, and
    /// frozen ones for `frozen_pairs`); otherwise pairs of two frozen particles are skipped.
    /// `kind` is each particle's type, for the kernels that exclude pairs
    /// of types.
    pub fn build(
        &mut self,
        pos: &[V3],
        frozen: &[bool],
        kind: &[u32],
        topo: &PairTopology,
        geom: &Geometry,
    ) {
        let n = pos.len();
        self.builds += 1;
        let first = self.builds == 1;
        self.reference.copy_from_slice(pos);
        if topo.kernels == 0 || n == 0 {
            self.start.iter_mut().for_each(|s| *s = 0);
            self.entries.clear();
            self.index();
            return;
        }
        let reach = self.cutoff + self.skin;
        let grid = geom.grid(pos, reach);
        // Counting sort of particles into cells, in index order.
        let ncells = grid.cells();
        self.cell_start.clear();
        self.cell_start.resize(ncells + 1, 0);
        for (i, p) in pos.iter().enumerate() {
            let c = grid.cell(*p);
            self.cell_of[i] = c as u32;
            self.cell_start[c + 1] += 1;
        }
        for c in 0..ncells {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.cell_fill.clear();
        self.cell_fill.extend_from_slice(&self.cell_start);
        for i in 0..n {
            let c = self.cell_of[i] as usize;
            self.cell_items[self.cell_fill[c] as usize] = i as u32;
            self.cell_fill[c] += 1;
        }

        let chunks = n.div_ceil(CHUNK);
        if self.rows.len() < chunks {
            self.rows.resize_with(chunks, Vec::new);
        }
        let reach2 = reach * reach;
        let mut kernel_reach2 = [0.0f64; 16];
        for (r2, rc) in kernel_reach2.iter_mut().zip(&topo.cutoffs) {
            *r2 = (rc + self.skin) * (rc + self.skin);
        }
        let (cell_start, cell_items, cell_of) = (&self.cell_start, &self.cell_items, &self.cell_of);
        let fill = |(chunk, (row, counts)): (usize, (&mut Vec<Neighbor>, &mut [usize]))| {
            row.clear();
            let mut near = [0usize; 27];
            for (k, count) in counts.iter_mut().enumerate() {
                let i = chunk * CHUNK + k;
                let before = row.len();
                let has_row = if frozen[i] {
                    topo.member_of(i) & (topo.frozen_rows | topo.central) != 0
                } else {
                    topo.sides[i] != 0
                };
                // A frozen particle meets frozen ones only through the
                // kernels acting between two of them.
                let frozen_partners = !frozen[i] || topo.member_of(i) & topo.frozen_pairs != 0;
                if has_row {
                    let m = grid.neighbors(cell_of[i] as usize, &mut near);
                    for &c in &near[..m] {
                        for &j in &cell_items[cell_start[c] as usize..cell_start[c + 1] as usize] {
                            let ju = j as usize;
                            if ju == i || topo.sides[ju] == 0 || !frozen_partners && frozen[ju] {
                                continue;
                            }
                            let d = geom.delta(pos[i], pos[ju]);
                            let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                            if r2 >= reach2 {
                                continue;
                            }
                            let mut mask = topo.mask(i, ju) & !topo.exclusions(i, j, kind);
                            if frozen[i] {
                                mask &= topo.frozen_rows | topo.central;
                                if frozen[ju] {
                                    mask &= topo.frozen_pairs;
                                }
                            }
                            let mut each = mask;
                            while each != 0 {
                                let k = each.trailing_zeros() as usize;
                                each &= each - 1;
                                if r2 >= kernel_reach2[k] {
                                    mask &= !(1 << k);
                                }
                            }
                            if mask != 0 {
                                row.push(Neighbor { j, kernels: mask });
                            }
                        }
                    }
                    // Cells are visited in a fixed order, but sort so that
                    // a row does not depend on the grid at all.
                    row[before..].sort_unstable_by_key(|e| e.j);
                }
                *count = row.len() - before;
            }
            // The first build leaves room for each row to double, and for
            // eight entries per particle, so that contacts made later in the
            // run (a cell meeting the cilia) do not make rebuilds allocate.
            if first {
                let room = (2 * row.len()).max(8 * counts.len());
                row.reserve(room - row.len());
            }
        };
        if !parallel(n) {
            self.rows[..chunks]
                .iter_mut()
                .zip(self.counts.chunks_mut(CHUNK))
                .enumerate()
                .for_each(fill);
        } else {
            self.rows[..chunks]
                .par_iter_mut()
                .zip(self.counts.par_chunks_mut(CHUNK))
                .enumerate()
                .for_each(fill);
        }
        self.start[0] = 0;
        for i in 0..n {
            self.start[i + 1] = self.start[i] + self.counts[i];
        }
        self.entries.clear();
        if first {
            let room: usize = self.rows[..chunks].iter().map(|r| r.capacity()).sum();
            self.entries.reserve(room);
        }
        for row in &self.rows[..chunks] {
            self.entries.extend_from_slice(row);
        }
        self.index();
    }

    /// The half-list index of the rows: `split`, `upper_start`, `slot`.
    fn index(&mut self) {
        let n = self.start.len() - 1;
        let (start, entries) = (&self.start, &self.entries);
        self.upper_start[0] = 0;
        for i in 0..n {
            let row = &entries[start[i]..start[i + 1]];
            let k = row.partition_point(|e| (e.j as usize) < i);
            self.split[i] = k as u32;
            self.upper_start[i + 1] = self.upper_start[i] + row.len() - k;
        }
        let chunks = n.div_ceil(CHUNK);
        // Sized once for the most there can be, so rebuilds do not allocate.
        self.busy.clear();
        self.busy_start.clear();
        self.busy.reserve_exact(n);
        self.busy_start.reserve_exact(chunks + 1);
        self.slot
            .reserve_exact(entries.capacity().saturating_sub(self.slot.len()));
        for i in 0..n {
            if i % CHUNK == 0 {
                self.busy_start.push(self.busy.len());
            }
            if self.upper_start[i + 1] > self.upper_start[i] {
                self.busy.push(i as u32);
            }
        }
        self.busy_start.push(self.busy.len());
        debug_assert_eq!(self.busy_start.len(), chunks + 1);
        self.slot.resize(entries.len(), 0);
        let (split, upper_start) = (&self.split, &self.upper_start);
        let mut each = vec![(); chunks];
        let at = |c: usize| start[(c * CHUNK).min(n)];
        super::spans::for_each_span(
            &mut self.slot,
            &mut each,
            &at,
            parallel(n),
            &|c, slots, _| {
                let first = start[c * CHUNK];
                for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
                    let (lo, hi) = (start[i], start[i + 1]);
                    let k = split[i] as usize;
                    for e in lo..hi {
                        let s = &mut slots[e - first];
                        if e >= lo + k {
                            *s = (upper_start[i] + (e - lo - k)) as u32;
                        } else {
                            // The mirror is in the upper half of row j.
                            let j = entries[e].j as usize;
                            let up = &entries[start[j] + split[j] as usize..start[j + 1]];
                            *s = match up.binary_search_by_key(&(i as u32), |m| m.j) {
                                Ok(p) => (upper_start[j] + p) as u32,
                                Err(_) => u32::MAX,
                            };
                        }
                    }
                }
            },
        );
    }

    /// How many entries the list has room for without allocating.
    pub fn capacity(&self) -> usize {
        self.entries.capacity()
    }

    /// Number of upper entries (pairs held once), all rows.
    pub fn upper_len(&self) -> usize {
        self.upper_start[self.upper_start.len() - 1]
    }

    /// Row i's upper half (its entries with j > i) and the index of its
    /// first entry among the upper entries.
    #[inline]
    pub fn upper(&self, i: usize) -> (&[Neighbor], usize) {
        let lo = self.start[i] + self.split[i] as usize;
        (&self.entries[lo..self.start[i + 1]], self.upper_start[i])
    }

    /// The rows of chunk `c` (rows `c * CHUNK ..`) whose upper half is not
    /// empty, ascending.
    #[inline]
    pub fn busy(&self, c: usize) -> &[u32] {
        &self.busy[self.busy_start[c]..self.busy_start[c + 1]]
    }

    /// The index among the upper entries of the first upper entry of each
    /// row from `i` on (`i ≤ n`).
    #[inline]
    pub fn upper_start(&self, i: usize) -> usize {
        self.upper_start[i]
    }

    /// Number of entries of row i with j < i.
    #[inline]
    pub fn lower_len(&self, i: usize) -> usize {
        self.split[i] as usize
    }

    /// Row i, and each entry's slot among the upper entries: its own (for
    /// j > i) or its mirror's (for j < i).
    #[inline]
    pub fn row_slots(&self, i: usize) -> (&[Neighbor], &[u32]) {
        let r = self.start[i]..self.start[i + 1];
        (&self.entries[r.clone()], &self.slot[r])
    }

    /// Neighbours of particle i.
    #[inline]
    pub fn row(&self, i: usize) -> &[Neighbor] {
        &self.entries[self.start[i]..self.start[i + 1]]
    }
}

/// What a checkpoint keeps of the list: the list itself and the positions
/// it was built at, so that a restarted run rebuilds it at the same steps
/// as an uninterrupted one and sums the pair forces in the same order.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Saved {
    start: Vec<usize>,
    entries: Vec<Neighbor>,
    reference: Vec<V3>,
    builds: u64,
    /// Whether frozen particles have their rows for the central kernels
    /// (false in a checkpoint of a dmp before the half-list index, whose
    /// list is then rebuilt at the next step).
    #[serde(default)]
    frozen_rows: bool,
}

impl Saved {
    /// Particles the list has rows for.
    pub fn rows(&self) -> usize {
        self.reference.len()
    }
}

impl NeighborList {
    /// The list and its reference positions.
    pub fn save(&self) -> Saved {
        Saved {
            start: self.start.clone(),
            entries: self.entries.clone(),
            reference: self.reference.clone(),
            builds: self.builds,
            frozen_rows: true,
        }
    }

    /// Put back a saved list (of as many particles, checked by the caller).
    pub fn restore(&mut self, s: Saved) {
        self.start = s.start;
        self.entries = s.entries;
        self.reference = s.reference;
        self.builds = s.builds;
        if !s.frozen_rows {
            // Stale everywhere: rebuilt before the next force evaluation.
            self.reference.fill([f64::INFINITY; 3]);
        }
        self.index();
    }
}
