//! Force evaluation: every interaction reads the particles it joins and adds
//! to their force accumulators.
//!
//! Interactions are compiled once from the model into flat arrays (no names,
//! no lookups in the time loop). Each carries the index of its model
//! interaction, whose `active` flag a switch may flip during the run.

mod dihedrals;
mod pairs;

use crate::model::{BondStyle, FixStyle, Model, Selection};

use super::error::SetupError;
use super::geometry::Geometry;
use super::methods::{self, MethodKernel};
use super::neighbors::{NeighborList, PairTopology, CHUNK};
use super::state::State;
use crate::limit::MAX_PAIR_KERNELS;
use crate::potentials::angle::{Angle, Arms};
use crate::potentials::bond::Bond;
use crate::potentials::fixes::Fix;
use crate::potentials::vector::{dot, V3};
pub use dihedrals::DihedralTerm;
use pairs::PairTally;
pub use pairs::PairTerm;

/// A bond potential between two particles.
#[derive(Debug, Clone, Copy)]
pub struct BondTerm {
    /// Ends.
    pub i: u32,
    /// Ends.
    pub j: u32,
    /// The potential.
    pub potential: Bond,
    /// Model interaction index.
    pub interaction: u32,
}

/// An angle potential on a triple.
#[derive(Debug, Clone, Copy)]
pub struct AngleTerm {
    /// Outer, vertex, outer.
    pub p: [u32; 3],
    /// The potential.
    pub potential: Angle,
    /// Model interaction index.
    pub interaction: u32,
}

impl FixTerm {
    /// The one-body force, if this fix is one.
    pub fn body(&self) -> Option<&Fix> {
        match &self.style {
            FixStyle::Body(f) => Some(f),
            _ => None,
        }
    }
}

/// A one-body fix over a list of particles.
#[derive(Debug, Clone)]
pub struct FixTerm {
    /// Particles acted on.
    pub on: Vec<u32>,
    /// What it does.
    pub style: FixStyle,
    /// Model interaction index.
    pub interaction: u32,
    /// Types whose particles it follows (see `model::Fix::on_types`).
    pub types: Option<Vec<u32>>,
}

/// Potential energies by kind, J.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Energies {
    /// Kinetic energy of the mobile particles.
    pub kinetic: f64,
    /// Pair kernels.
    pub pair: f64,
    /// Harmonic bonds.
    pub bond: f64,
    /// Angle springs.
    pub angle: f64,
    /// Dihedrals.
    pub dihedral: f64,
    /// One-body fixes (tethers).
    pub tether: f64,
}

impl Energies {
    /// Sum of the potential energies.
    pub fn potential(&self) -> f64 {
        self.pair + self.bond + self.angle + self.dihedral + self.tether
    }

    /// Kinetic plus potential.
    pub fn total(&self) -> f64 {
        self.kinetic + self.potential()
    }
}

/// All interactions of a run, compiled.
#[derive(Debug, Clone)]
pub struct Forces {
    /// Pair kernels, bit k of a neighbour entry refers to `pairs[k]`.
    pub pairs: Vec<PairTerm>,
    /// Harmonic bonds.
    pub bonds: Vec<BondTerm>,
    /// Angles.
    pub angles: Vec<AngleTerm>,
    /// Dihedrals.
    pub dihedrals: Vec<DihedralTerm>,
    /// Fixes (freeze fixes are applied to the state instead).
    pub fixes: Vec<FixTerm>,
    /// The pair energies and virial of each chunk of mobile particles in
    /// the last evaluation with energies (scratch).
    pair_tally: Vec<PairTally>,
    /// Potential energy of each model interaction in the last evaluation
    /// with energies, J (0 for one that is off or has none).
    pub energy_of: Vec<f64>,
    /// The virial Σ_pairs r_ij · f_ij of the internal forces (central pair
    /// kernels, bonds, angles, dihedrals) in the last evaluation with
    /// energies, J. Not the particle methods', nor the constraint forces'
    /// of rigid bonds, nor the one-body fixes' (external forces).
    pub virial: f64,
    /// The relative stretch past which a bond with a rest length stops
    /// the run (the scene's `max_stretch`).
    max_stretch: f64,
    /// The first active bond (index in `bonds`) stretched past
    /// `max_stretch` in the last evaluation, and its stretch.
    pub stretched: Option<(usize, f64)>,
    /// Pair force on each mobile particle (scratch), N.
    mobile_force: Vec<V3>,
    /// The force of each pair on the particle of its lower index, N, one
    /// per upper entry of the neighbour list (scratch).
    upper_force: Vec<V3>,
    /// The arms of each angle, and its angle θ (rad), in the last
    /// evaluation (scratch).
    arms: Vec<Arms>,
    bend: Vec<f64>,
    /// Particles each tether acts on (to clear `tether_force`).
    tethered: Vec<u32>,
    /// Pair kernels whose force is central (bit mask), summed in one loop.
    central: u16,
    /// Whether frozen particles' forces are summed too (the reaction of
    /// the interactions on them, which only a `force` sensor reads): set
    /// once, by [`Self::enable_reaction`]. Off, a frozen particle's force
    /// is never written and stays 0.
    reaction: bool,
    /// The other pair kernels (SPH, DEM, conduction), each with its own loop.
    pub methods: Vec<MethodKernel>,
}

/// The particles of a selection of a model of `n` particles.
pub(crate) fn members(s: &Selection, n: usize) -> Vec<u32> {
    match s {
        Selection::All => (0..n as u32).collect(),
        Selection::Members(m) => m.clone(),
    }
}

/// A list written as types is kept sorted, so that particles changing type
/// can join and leave it by binary search (its order does not matter: each
/// particle is acted on alone).
pub(crate) fn sorted_if_typed(mut on: Vec<u32>, types: &Option<Vec<u32>>) -> Vec<u32> {
    if types.is_some() {
        on.sort_unstable();
    }
    on
}

impl Forces {
    /// Compile a model's interactions. Returns the forces and the pair
    /// topology the neighbour list needs.
    pub fn new(model: &Model) -> Result<(Forces, PairTopology), SetupError> {
        let n = model.particles.len();
        if model.pairs.len() > MAX_PAIR_KERNELS {
            return Err(SetupError::TooManyKernels {
                kernels: model.pairs.len(),
                max: MAX_PAIR_KERNELS,
            });
        }
        let mut sides = vec![0u32; n];
        let mut excl_bonded = 0u16;
        let mut excl_angle = 0u16;
        // The types some kernel excludes pairs of, numbered in order: the
        // matrix covers those alone (every other type has no exclusions).
        let mut type_slot = vec![u32::MAX; model.types.len()];
        let mut nt = 0usize;
        for p in &model.pairs {
            for &t in p.exclude.types.iter().flatten() {
                if type_slot[t as usize] == u32::MAX {
                    type_slot[t as usize] = nt as u32;
                    nt += 1;
                }
            }
        }
        let mut excl_types = vec![0u16; nt * nt];
        let (mut frozen_rows, mut frozen_pairs, mut central) = (0u16, 0u16, 0u16);
        let mut methods = Vec::new();
        let mut pairs = Vec::new();
        for (k, p) in model.pairs.iter().enumerate() {
            for i in members(&p.a, n) {
                sides[i as usize] |= 1 << (2 * k);
            }
            for i in members(&p.b, n) {
                sides[i as usize] |= 1 << (2 * k + 1);
            }
            if p.exclude.bonded {
                excl_bonded |= 1 << k;
            }
            if p.exclude.angles {
                excl_angle |= 1 << k;
            }
            for &[a, b] in &p.exclude.types {
                let (a, b) = (
                    type_slot[a as usize] as usize,
                    type_slot[b as usize] as usize,
                );
                excl_types[a * nt + b] |= 1 << k;
                excl_types[b * nt + a] |= 1 << k;
            }
            let (rows, both) = methods::frozen_flags(&p.style);
            if rows {
                frozen_rows |= 1 << k;
            }
            if both {
                frozen_pairs |= 1 << k;
            }
            if p.style.is_central() {
                central |= 1 << k;
            } else {
                methods.extend(MethodKernel::new(model, k, p));
            }
            pairs.push(PairTerm {
                style: p.style,
                interaction: p.interaction,
            });
        }
        let mut bonded = vec![Vec::new(); n];
        for b in &model.bonds {
            bonded[b.i as usize].push(b.j);
            bonded[b.j as usize].push(b.i);
        }
        let mut angle13 = vec![Vec::new(); n];
        for a in &model.angles {
            angle13[a.i as usize].push(a.l);
            angle13[a.l as usize].push(a.i);
        }
        for v in bonded.iter_mut().chain(angle13.iter_mut()) {
            v.sort_unstable();
            v.dedup();
        }
        let topo = PairTopology {
            sides,
            bonded,
            angle13,
            excl_bonded,
            excl_angle,
            excl_types,
            type_slot: if nt > 0 { type_slot } else { Vec::new() },
            types: nt,
            frozen_rows,
            frozen_pairs,
            central,
            kernels: pairs.len(),
            cutoffs: pairs.iter().map(|p| p.style.cutoff()).collect(),
        };
        let bonds = model
            .bonds
            .iter()
            .filter_map(|b| match b.style {
                BondStyle::Potential(potential) => Some(BondTerm {
                    i: b.i,
                    j: b.j,
                    potential,
                    interaction: b.interaction,
                }),
                BondStyle::Rigid { .. } => None,
            })
            .collect();
        let angles = model
            .angles
            .iter()
            .map(|a| AngleTerm {
                p: [a.i, a.j, a.l],
                potential: a.potential,
                interaction: a.interaction,
            })
            .collect();
        let fixes: Vec<FixTerm> = model
            .fixes
            .iter()
            .filter(|f| {
                !matches!(
                    f.style,
                    FixStyle::Freeze | FixStyle::Langevin { .. } | FixStyle::Hold { .. }
                )
            })
            .map(|f| FixTerm {
                on: sorted_if_typed(members(&f.on, n), &f.on_types),
                types: f.on_types.clone(),
                style: f.style,
                interaction: f.interaction,
            })
            .collect();
        let mut tethered: Vec<u32> = fixes
            .iter()
            .filter(|f| matches!(f.style, FixStyle::Body(b) if b.recorded()))
            .flat_map(|f| f.on.iter().copied())
            .collect();
        tethered.sort_unstable();
        tethered.dedup();
        Ok((
            Forces {
                pairs,
                bonds,
                angles,
                dihedrals: dihedrals::compile(model),
                fixes,
                pair_tally: Vec::with_capacity(n.div_ceil(CHUNK)),
                energy_of: vec![0.0; model.interactions.len()],
                virial: 0.0,
                max_stretch: model.scene.max_stretch,
                stretched: None,
                mobile_force: Vec::new(),
                upper_force: Vec::new(),
                arms: Vec::new(),
                bend: Vec::new(),
                tethered,
                central,
                reaction: false,
                methods,
            },
            topo,
        ))
    }

    /// The particles whose tether force is cleared every evaluation,
    /// ascending.
    pub fn tethered(&self) -> &[u32] {
        &self.tethered
    }

    /// Particle `p` is now under a tether too (a transition moved it into
    /// one): its tether force is cleared every evaluation.
    pub fn add_tethered(&mut self, p: u32) {
        if let Err(at) = self.tethered.binary_search(&p) {
            self.tethered.insert(at, p);
        }
    }

    /// Sum the force on every frozen particle too, from then on: the
    /// central pair kernels with its mobile partners (pairs of two frozen
    /// particles stay unevaluated: their mutual force is internal to the
    /// wall), the bonds, angles, dihedrals and one-body fixes, as a mobile
    /// particle's is summed; not the particle methods' (SPH, DEM,
    /// conduction). The mobile particles' forces are unchanged bit for bit:
    /// a frozen particle's accumulator is its own.
    pub fn enable_reaction(&mut self) {
        self.reaction = true;
    }

    /// Whether a kernel turns the particles (a DEM contact with friction).
    pub fn rotates(&self) -> bool {
        self.methods.iter().any(|m| m.rotates())
    }

    /// The largest pair cutoff, m (0 without pair kernels).
    pub fn max_cutoff(&self) -> f64 {
        self.pairs
            .iter()
            .map(|p| p.style.cutoff())
            .fold(0.0, f64::max)
    }

    /// Per-particle drag coefficient, kg/s, and the flow velocity it drags
    /// towards (γ-weighted), from the active drag fixes.
    pub fn drag(&self, n: usize, active: &[bool]) -> (Vec<f64>, Vec<V3>) {
        let mut gamma = vec![0.0; n];
        let mut flow = vec![[0.0; 3]; n];
        for f in &self.fixes {
            if let Some((g, u)) = f.body().and_then(|b| b.drag()) {
                if active[f.interaction as usize] {
                    for &i in &f.on {
                        let i = i as usize;
                        gamma[i] += g;
                        for c in 0..3 {
                            flow[i][c] += g * u[c];
                        }
                    }
                }
            }
        }
        for i in 0..n {
            if gamma[i] > 0.0 {
                for c in 0..3 {
                    flow[i][c] /= gamma[i];
                }
            }
        }
        (gamma, flow)
    }

    /// Property rates of the active kernels (cleared first), with the
    /// particles at `pos`; see [`MethodKernel::rates`].
    pub fn rates(
        &mut self,
        pos: &[V3],
        state: &mut State,
        nl: &NeighborList,
        geom: &Geometry,
        active: &[bool],
    ) {
        for r in state.rates.iter_mut() {
            r.iter_mut().for_each(|x| *x = 0.0);
        }
        for m in &mut self.methods {
            if active[m.interaction as usize] {
                m.rates(pos, state, nl, geom);
            }
        }
    }

    /// Compute every force on the mobile particles (and on the frozen ones
    /// after [`Self::enable_reaction`]). `active[k]` says whether
    /// model interaction k acts. Drag uses the velocities in `state.vel`;
    /// `with_drag` = false leaves drag out (the overdamped integrator treats
    /// it implicitly). With `energy`, also returns the potential energies
    /// (kinetic left 0) and fills [`Self::energy_of`] and [`Self::virial`];
    /// without, the pair energy is left 0, those two are left as they were,
    /// and the forces are the same.
    pub fn compute(
        &mut self,
        state: &mut State,
        nl: &NeighborList,
        geom: &Geometry,
        active: &[bool],
        with_drag: bool,
        energy: bool,
    ) -> Energies {
        let mut e = Energies::default();
        state.torque.iter_mut().for_each(|t| *t = [0.0; 3]);
        if energy {
            self.energy_of.fill(0.0);
            self.virial = 0.0;
        }

        e.pair = self.central_pairs(state, nl, geom, active, energy);

        for m in &mut self.methods {
            if active[m.interaction as usize] {
                m.apply(state, nl, geom);
            }
        }
        let State {
            pos,
            vel,
            force,
            mass,
            frozen,
            pos0,
            tether_force,
            ..
        } = state;
        let (pos, frozen) = (&*pos, &*frozen);
        let reaction = self.reaction;

        let add = |force: &mut [V3], i: usize, f: V3| {
            if reaction || !frozen[i] {
                let t = &mut force[i];
                t[0] += f[0];
                t[1] += f[1];
                t[2] += f[2];
            }
        };

        self.stretched = None;
        let grow = 1.0 + self.max_stretch;
        for (n, b) in self.bonds.iter().enumerate() {
            if !active[b.interaction as usize] {
                continue;
            }
            let (i, j) = (b.i as usize, b.j as usize);
            let d = geom.delta(pos[i], pos[j]);
            let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            // The `max_stretch` guard on the length this loop has: past a
            // bound a hair below the limit, the stretch as the guard
            // defines it decides (its rest length may be driven).
            if let Some(r0) = b.potential.rest_length() {
                let near = r0 * grow;
                if r2 > near * near * (1.0 - 1e-9) && self.stretched.is_none() {
                    let stretch = r2.sqrt() / r0 - 1.0;
                    if stretch > self.max_stretch {
                        self.stretched = Some((n, stretch));
                    }
                }
            }
            let (en, f) = b.potential.eval(r2);
            e.bond += en;
            if energy {
                self.energy_of[b.interaction as usize] += en;
                // r_ij · f_ij, the force on i being f d.
                self.virial += f * r2;
            }
            add(force, i, [f * d[0], f * d[1], f * d[2]]);
            add(force, j, [-f * d[0], -f * d[1], -f * d[2]]);
        }

        // Angles in three sweeps (arms, angles, forces): each angle's atan2
        // is a long chain of dependent operations, and in one loop per
        // angle the next angle could not start until it had finished.
        self.arms.resize(self.angles.len(), Arms::default());
        self.bend.resize(self.angles.len(), 0.0);
        for (a, arms) in self.angles.iter().zip(&mut self.arms) {
            let [i, j, l] = a.p.map(|x| x as usize);
            // The arms as minimum images, for periodic boxes.
            let b = pos[j];
            *arms = Arms::new(geom.delta(pos[i], b), geom.delta(pos[l], b));
        }
        for (arms, theta) in self.arms.iter().zip(&mut self.bend) {
            *theta = arms.angle();
        }
        for ((a, arms), &theta) in self.angles.iter().zip(&self.arms).zip(&self.bend) {
            if !active[a.interaction as usize] {
                continue;
            }
            let [i, j, l] = a.p.map(|x| x as usize);
            let (en, f) = a.potential.forces(arms, theta);
            e.angle += en;
            if energy {
                self.energy_of[a.interaction as usize] += en;
                // Σ x_a · f_a from the vertex (the forces sum to zero).
                let (u, v) = (geom.delta(pos[i], pos[j]), geom.delta(pos[l], pos[j]));
                self.virial += dot(u, f[0]) + dot(v, f[2]);
            }
            add(force, i, f[0]);
            add(force, j, f[1]);
            add(force, l, f[2]);
        }
        let tally = energy.then_some((&mut self.energy_of[..], &mut self.virial));
        let receives = dihedrals::Receives { frozen, reaction };
        e.dihedral = dihedrals::apply(&self.dihedrals, pos, force, receives, geom, active, tally);

        for &i in &self.tethered {
            tether_force[i as usize] = [0.0; 3];
        }
        for fx in &self.fixes {
            if !active[fx.interaction as usize] {
                continue;
            }
            let Some(body) = fx.body() else {
                continue;
            };
            // The overdamped integrator treats a drag as the particles'
            // mobility instead.
            if !with_drag && body.drag().is_some() {
                continue;
            }
            let (anchored, recorded) = (body.anchored(), body.recorded());
            let anchor = body.anchor();
            let mut own = 0.0;
            for &i in &fx.on {
                let i = i as usize;
                let offset = if anchored {
                    geom.delta(pos[i], anchor.unwrap_or(pos0[i]))
                } else {
                    [0.0; 3]
                };
                let (en, f) = body.force(offset, vel[i], mass[i]);
                own += en;
                if recorded {
                    let t = &mut tether_force[i];
                    t[0] += f[0];
                    t[1] += f[1];
                    t[2] += f[2];
                }
                add(force, i, f);
            }
            e.tether += own;
            if energy {
                self.energy_of[fx.interaction as usize] += own;
            }
        }
        e
    }
}
