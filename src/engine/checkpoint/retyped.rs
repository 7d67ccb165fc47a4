//! What transitions change besides the particle state, for a checkpoint:
//! a `transition` moves a particle into the kernels, fixes, baths and holds
//! written as its new type, and may bond it to its neighbours
//! (`Transitions::change`). Those edits are saved as their results and
//! written over the freshly compiled run.

use serde::{Deserialize, Serialize};

use super::super::forces::BondTerm;
use super::super::Simulation;
use super::{same, CheckpointError};
use crate::potentials::bond::{Bond, Harmonic};

/// A bond a transition made: always harmonic, its rest length the distance
/// when it was made.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct MadeBond {
    i: u32,
    j: u32,
    /// N/m.
    k: f64,
    /// m.
    r0: f64,
    interaction: u32,
}

/// The compiled interactions' members after the transitions so far.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Retyped {
    /// Particles that changed type.
    count: u64,
    /// Kernel sides of each particle (`PairTopology::sides`).
    sides: Vec<u32>,
    /// Bonded partners of each particle (`PairTopology::bonded`).
    bonded: Vec<Vec<u32>>,
    /// Members of each fix.
    fixes: Vec<Vec<u32>>,
    /// Particles whose tether force is cleared each evaluation.
    tethered: Vec<u32>,
    /// The bonds transitions made, in the order made.
    bonds: Vec<MadeBond>,
    /// Members of each Langevin bath.
    baths: Vec<Vec<u32>>,
    /// Members of each hold.
    holds: Vec<Vec<u32>>,
}

impl Simulation {
    /// What the transitions so far changed in the compiled interactions.
    pub(super) fn save_retyped(&self) -> Retyped {
        let made = self
            .forces
            .bonds
            .get(self.model_bonds..)
            .unwrap_or_default();
        Retyped {
            count: self.transitions.count,
            sides: self.topo.sides.clone(),
            bonded: self.topo.bonded.clone(),
            fixes: self.forces.fixes.iter().map(|f| f.on.clone()).collect(),
            tethered: self.forces.tethered().to_vec(),
            bonds: made
                .iter()
                .filter_map(|b| match b.potential {
                    Bond::Harmonic(h) => Some(MadeBond {
                        i: b.i,
                        j: b.j,
                        k: h.k,
                        r0: h.r0,
                        interaction: b.interaction,
                    }),
                    // Transitions make harmonic bonds only.
                    _ => None,
                })
                .collect(),
            baths: self.baths.iter().map(|b| b.on.clone()).collect(),
            holds: self.properties.hold_members(),
        }
    }

    /// Write saved transition results over a run just compiled.
    pub(super) fn restore_retyped(&mut self, r: Retyped) -> Result<(), CheckpointError> {
        let n = self.state.len();
        same("kernel sides", r.sides.len(), n)?;
        same("bonded lists", r.bonded.len(), n)?;
        same("fixes", r.fixes.len(), self.forces.fixes.len())?;
        same("Langevin baths", r.baths.len(), self.baths.len())?;
        self.properties.set_hold_members(r.holds)?;
        let out_of_range = r
            .bonds
            .iter()
            .any(|b| b.i as usize >= n || b.j as usize >= n)
            || r.fixes
                .iter()
                .chain(&r.baths)
                .chain(&r.bonded)
                .flatten()
                .any(|&p| p as usize >= n)
            || r.tethered.iter().any(|&p| p as usize >= n);
        if out_of_range {
            return Err(CheckpointError::Shape {
                what: "particles (at least, as its members name them)",
                saved: n + 1,
                now: n,
            });
        }
        self.transitions.count = r.count;
        self.topo.sides = r.sides;
        self.topo.bonded = r.bonded;
        for (f, on) in self.forces.fixes.iter_mut().zip(r.fixes) {
            f.on = on;
        }
        for p in r.tethered {
            self.forces.add_tethered(p);
        }
        self.forces.bonds.truncate(self.model_bonds);
        self.forces
            .bonds
            .extend(r.bonds.into_iter().map(|b| BondTerm {
                i: b.i,
                j: b.j,
                potential: Bond::Harmonic(Harmonic { k: b.k, r0: b.r0 }),
                interaction: b.interaction,
            }));
        for (b, on) in self.baths.iter_mut().zip(r.baths) {
            b.on = on;
        }
        Ok(())
    }
}
