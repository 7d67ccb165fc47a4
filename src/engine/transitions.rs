//! Changes of model during a run: a particle whose property crosses a
//! threshold takes another type (its mass, radius and frozen flag), joins
//! the kernels and fixes written for its new type and leaves those of the
//! old one, and may form harmonic bonds with the particles of the types it
//! bonds with (by default its new one) nearby, at rest at the distance they are formed at.
//!
//! Checked after every step, in particle order, so that the result does not
//! depend on the thread count. A switch allocates (new bonds, longer fix
//! lists): it is an event, not part of the steady time loop.

use crate::model::{Model, Transition};

use super::forces::{BondTerm, Forces};
use super::geometry::Geometry;
use super::neighbors::PairTopology;
use super::state::State;
use crate::potentials::bond::{Bond, Harmonic};

/// The types a kernel side or fix was written with, if only types.
type TypeSet = Option<Vec<u32>>;

/// What a type gives a particle that takes it.
#[derive(Debug, Clone)]
struct TypeInfo {
    mass: f64,
    radius: f64,
    frozen: bool,
    /// (column, initial value) of each property the type carries.
    defaults: Vec<(usize, f64)>,
}

/// The transitions of a run, compiled.
#[derive(Debug, Clone, Default)]
pub struct Transitions {
    rules: Vec<Transition>,
    types: Vec<TypeInfo>,
    /// Per pair kernel: the types of side a and of side b, when written as types.
    sides: Vec<(TypeSet, TypeSet)>,
    /// Particle changes so far.
    pub count: u64,
    /// The changes of the last `apply`: (particle, old type, new type), for
    /// the thermostats and holds the engine keeps elsewhere.
    pub changes: Vec<(u32, u32, u32)>,
}

/// Move particle `p` from type `from` to type `to` in a list `on` written
/// as `types` (sorted; nothing changes for a list not written as types).
/// Returns whether `p` joined the list.
pub fn follow(on: &mut Vec<u32>, types: Option<&[u32]>, p: u32, from: u32, to: u32) -> bool {
    let Some(types) = types else {
        return false;
    };
    let (was, is) = (types.contains(&from), types.contains(&to));
    if was && !is {
        if let Ok(at) = on.binary_search(&p) {
            on.remove(at);
        }
    } else if is && !was {
        if let Err(at) = on.binary_search(&p) {
            on.insert(at, p);
            return true;
        }
    }
    false
}

impl Transitions {
    /// Whether some transition may freeze a particle (its type is frozen).
    pub fn freezes(&self) -> bool {
        self.rules.iter().any(|r| self.types[r.to as usize].frozen)
    }

    /// Compile the model's transitions.
    pub fn new(model: &Model) -> Transitions {
        // A `fix freeze` written as types freezes the particles that take
        // one of them, as the type's own `frozen` flag does (freezing is
        // set up once: it is not switched).
        let frozen_by_fix = |k: u32| {
            model.fixes.iter().any(|f| {
                matches!(f.style, crate::model::FixStyle::Freeze)
                    && model.interactions[f.interaction as usize].active
                    && f.on_types.as_ref().is_some_and(|t| t.contains(&k))
            })
        };
        let types = model
            .types
            .iter()
            .enumerate()
            .map(|(k, t)| TypeInfo {
                mass: t.mass,
                radius: t.radius,
                frozen: t.frozen || frozen_by_fix(k as u32),
                defaults: t
                    .properties
                    .iter()
                    .filter_map(|q| {
                        model
                            .particles
                            .properties
                            .iter()
                            .position(|c| c.name == q.name)
                            .map(|c| (c, q.default))
                    })
                    .collect(),
            })
            .collect();
        Transitions {
            rules: model.transitions.clone(),
            types,
            sides: model
                .pairs
                .iter()
                .map(|p| (p.a_types.clone(), p.b_types.clone()))
                .collect(),
            count: 0,
            changes: Vec::new(),
        }
    }

    /// Whether the model has any.
    pub fn is_empty(&self) -> bool {
        self.rules.is_empty()
    }

    /// Switch every particle whose condition holds. Returns how many
    /// switched.
    pub fn apply(
        &mut self,
        state: &mut State,
        forces: &mut Forces,
        topo: &mut PairTopology,
        geom: &Geometry,
        active: &[bool],
    ) -> usize {
        let mut changed = 0;
        self.changes.clear();
        for r in 0..self.rules.len() {
            let rule = &self.rules[r];
            let col = rule.property as usize;
            for i in 0..state.len() {
                if state.kind[i] == rule.from
                    && rule.compare.holds(state.props[col][i], rule.threshold)
                {
                    self.change(i, r, state, forces, topo, geom, active);
                    self.changes.push((i as u32, rule.from, rule.to));
                    changed += 1;
                }
            }
        }
        self.count += changed as u64;
        changed
    }

    #[allow(clippy::too_many_arguments)]
    fn change(
        &self,
        i: usize,
        r: usize,
        state: &mut State,
        forces: &mut Forces,
        topo: &mut PairTopology,
        geom: &Geometry,
        active: &[bool],
    ) {
        let rule = &self.rules[r];
        let (from, to) = (rule.from, rule.to);
        let t = &self.types[to as usize];
        state.kind[i] = to;
        state.mass[i] = t.mass;
        state.radius[i] = t.radius;
        state.frozen[i] = state.frozen[i] || t.frozen;
        state.inv_mass[i] = if state.frozen[i] || t.mass <= 0.0 {
            0.0
        } else {
            1.0 / t.mass
        };
        if state.frozen[i] {
            // A frozen particle's force is never written again: clear it.
            state.vel[i] = [0.0; 3];
            state.force[i] = [0.0; 3];
        }
        state.set_inertia(i, geom.dim);
        for &(c, v) in &t.defaults {
            if state.props[c][i].is_nan() {
                state.props[c][i] = v;
            }
        }
        // Kernel sides written as types follow the particle.
        for (k, (a, b)) in self.sides.iter().enumerate() {
            for (side, types) in [(2 * k, a), (2 * k + 1, b)] {
                if let Some(types) = types {
                    if types.contains(&to) {
                        topo.sides[i] |= 1 << side;
                    } else if types.contains(&from) {
                        topo.sides[i] &= !(1 << side);
                    }
                }
            }
        }
        let p = i as u32;
        let mut tethered = false;
        for f in &mut forces.fixes {
            if follow(&mut f.on, f.types.as_deref(), p, from, to) {
                tethered |= matches!(f.style, crate::model::FixStyle::Body(b) if b.recorded());
            }
        }
        if tethered {
            forces.add_tethered(p);
        }
        if let Some(b) = rule
            .bond
            .as_ref()
            .filter(|b| active[b.interaction as usize])
        {
            let w2 = b.within * b.within;
            for j in 0..state.len() {
                if j == i || !b.with.contains(&state.kind[j]) {
                    continue;
                }
                let d = geom.delta(state.pos[i], state.pos[j]);
                let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                if r2 < w2 {
                    forces.bonds.push(BondTerm {
                        i: p,
                        j: j as u32,
                        potential: Bond::Harmonic(Harmonic {
                            k: b.k,
                            r0: r2.sqrt(),
                        }),
                        interaction: b.interaction,
                    });
                    for (x, y) in [(i, j as u32), (j, p)] {
                        if let Err(at) = topo.bonded[x].binary_search(&y) {
                            topo.bonded[x].insert(at, y);
                        }
                    }
                }
            }
        }
    }
}
