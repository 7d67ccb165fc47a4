//! The engine: runs any particle graph a model describes.
//!
//! One mechanism for every particle method: each step, interactions (pair
//! kernels found by neighbour search, bonds, angles, tethers, fixes) read the
//! particles they join and add to their force accumulators; an integrator
//! then advances the state; rigid bonds are held by SHAKE/RATTLE; sensors
//! record; switches turn named interactions on or off. Nothing here knows
//! what a scene is for.
//!
//! Determinism: the same model gives the same numbers on any number of
//! threads. Pair forces are summed per particle over a sorted full
//! neighbour list, every other sum runs in a fixed order, and parallel work
//! is split in fixed chunks.

pub mod checkpoint;
mod constraints;
pub mod drives;
pub mod error;
pub mod forces;
pub mod geometry;
pub mod guard;
pub mod integrators;
pub mod langevin;
pub mod methods;
pub mod neighbors;
pub mod network;
mod track;
pub use network::network_switches;
pub mod noise;
mod policy;
pub mod properties;
pub mod rigid;
pub mod sensors;
mod spans;
pub mod state;
pub mod stops;
pub mod transitions;

use rayon::prelude::*;

use crate::model::{Model, SensorQuantity, SwitchTrigger};
use crate::potentials::quantities::Quantity;

pub use error::{EngineError, SetupError};
pub use forces::Energies;
pub use network::WiredNetwork;
pub use sensors::Signal;

use crate::potentials::vector::V3;
use forces::Forces;
use geometry::Geometry;
use integrators::{Integrator, Phase};
use langevin::Langevin;
use neighbors::{NeighborList, PairTopology, CHUNK};
use properties::Properties;
use rigid::RigidBonds;
use sensors::Recorder;
use state::State;
use transitions::Transitions;

/// Counters a run reports.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Stats {
    /// Neighbour-list builds.
    pub neighbor_builds: u64,
    /// Most SHAKE iterations in one step.
    pub max_constraint_iterations: usize,
    /// SHAKE iterations in all (their mean per step is this over the steps).
    pub constraint_iterations: u64,
    /// Switches applied.
    pub switches_applied: usize,
    /// Particles that changed type.
    pub transitions: u64,
}

/// A scheduled switch, compiled.
#[derive(Debug, Clone)]
struct Scheduled {
    step: u64,
    targets: Vec<u32>,
    on: bool,
}

/// One run of a model.
pub struct Simulation {
    /// Particle state.
    pub state: State,
    /// The box.
    pub geom: Geometry,
    forces: Forces,
    topo: PairTopology,
    nl: NeighborList,
    rigid: RigidBonds,
    /// Whether each model interaction acts now.
    pub active: Vec<bool>,
    schedule: Vec<Scheduled>,
    next_switch: usize,
    integrator: Integrator,
    recorders: Vec<Recorder>,
    step: u64,
    dt: f64,
    total_steps: u64,
    max_stretch: f64,
    potential: Energies,
    /// Whether `potential` holds the pair energy of the current state.
    energy_fresh: bool,
    old: Vec<V3>,
    /// Interaction names, for errors.
    names: Vec<String>,
    /// Innermost group of each particle, for errors.
    particle_paths: Vec<String>,
    dim: usize,
    /// Counters.
    pub stats: Stats,
    /// Trained networks driving switches.
    pub networks: Vec<WiredNetwork>,
    /// Langevin fixes.
    baths: Vec<Langevin>,
    /// Properties that evolve, and holds.
    properties: Properties,
    /// Changes of type.
    transitions: Transitions,
    /// The neighbour list must be rebuilt (a particle changed type).
    rebuild: bool,
    /// Stops a particle that jumps too far in one step.
    step_guard: Option<guard::StepGuard>,
    /// Parameters set during the run.
    drives: drives::Drives,
    /// Conditions that end the run.
    stops: stops::Stops,
    /// Bonds the model compiles to; transitions append theirs after.
    model_bonds: usize,
}

impl Simulation {
    /// Prepare a run: compile interactions, build the neighbour list, apply
    /// switches due at time 0 and evaluate the initial forces.
    pub fn new(model: &Model) -> Result<Simulation, EngineError> {
        let n = model.particles.len();
        let mut state = State::new(model);
        let geom = Geometry::new(&model.scene);
        let (forces, topo) = Forces::new(model)?;
        let cutoff = forces.max_cutoff();
        let skin = if model.scene.skin > 0.0 {
            model.scene.skin
        } else {
            0.3 * cutoff
        };
        for k in 0..geom.dim {
            if geom.periodic[k] && geom.hi[k] - geom.lo[k] < 2.0 * (cutoff + skin) {
                return Err(SetupError::PeriodicBoxTooShort {
                    axis: ["x", "y", "z"][k],
                    length: geom.hi[k] - geom.lo[k],
                    needed: 2.0 * (cutoff + skin),
                }
                .into());
            }
        }
        let nl = NeighborList::new(n, cutoff, skin);
        let rigid = RigidBonds::new(model);
        let active: Vec<bool> = model.interactions.iter().map(|i| i.active).collect();
        let mut schedule: Vec<Scheduled> = model
            .switches
            .iter()
            .filter_map(|s| match s.trigger {
                SwitchTrigger::At { step, .. } => Some(Scheduled {
                    step,
                    targets: s.targets.clone(),
                    on: s.on,
                }),
                SwitchTrigger::When { .. } => None,
            })
            .collect();
        // Stable: switches at the same step apply in the order written.
        schedule.sort_by_key(|s| s.step);
        let baths = Langevin::compile(model);
        if forces.rotates() && model.scene.integrator == crate::model::Integrator::Verlet {
            state.enable_rotation(model.scene.dimension);
        }
        let properties = Properties::new(model, &forces.methods);
        properties.prepare(&mut state, &active);
        let integrator = Integrator::new(model, &state, &forces, &baths, &active)?;
        let drives = drives::Drives::new(model, &forces, integrator.drag_as_force())?;
        let property_names: Vec<String> = model
            .particles
            .properties
            .iter()
            .map(|c| c.name.clone())
            .collect();
        let recorders = model
            .sensors
            .iter()
            .map(|s| Recorder::new(s, model, &property_names))
            .collect();
        // The innermost (longest) group path of each particle.
        let mut particle_paths = vec![String::new(); n];
        for g in &model.groups {
            for &m in &g.members {
                if g.path.len() > particle_paths[m as usize].len() {
                    particle_paths[m as usize] = g.path.clone();
                }
            }
        }
        let mut sim = Simulation {
            state,
            geom,
            forces,
            topo,
            nl,
            rigid,
            active,
            schedule,
            next_switch: 0,
            integrator,
            recorders,
            step: 0,
            dt: model.scene.timestep,
            total_steps: model.scene.steps,
            max_stretch: model.scene.max_stretch,
            potential: Energies::default(),
            energy_fresh: false,
            old: vec![[0.0; 3]; n],
            names: model.interactions.iter().map(|i| i.name.clone()).collect(),
            particle_paths,
            dim: model.scene.dimension,
            stats: Stats::default(),
            networks: Vec::new(),
            baths,
            properties,
            transitions: Transitions::new(model),
            rebuild: false,
            step_guard: guard::StepGuard::new(cutoff),
            drives,
            stops: stops::Stops::new(model),
            model_bonds: 0,
        };
        sim.model_bonds = sim.forces.bonds.len();
        // Positions outside a periodic or reflecting box are brought in
        // first: the minimum image assumes every particle is inside.
        if sim.geom.confines() {
            let State { pos, vel, pos0, .. } = &mut sim.state;
            for i in 0..pos.len() {
                sim.geom.confine(&mut pos[i], &mut vel[i]);
                pos0[i] = pos[i];
            }
        }
        // The reaction on frozen particles costs rows and a loop of their
        // own: summed only when a `force` sensor reads a particle that is
        // frozen, or may become so by a transition.
        let freezes = sim.transitions.freezes();
        let reads_frozen = model.sensors.iter().any(|s| {
            matches!(s.quantity, SensorQuantity::Builtin(Quantity::Force))
                && (freezes || s.of.iter().any(|&i| sim.state.frozen[i as usize]))
        });
        if reads_frozen {
            sim.forces.enable_reaction();
        }
        sim.old.copy_from_slice(&sim.state.pos);
        sim.apply_switches(0)?;
        sim.apply_drives()?;
        sim.nl.build(
            &sim.state.pos,
            &sim.state.frozen,
            &sim.state.kind,
            &sim.topo,
            &sim.geom,
        );
        sim.compute_forces(sim.energy_due(0));
        sim.record()?;
        Ok(sim)
    }

    /// Steps taken.
    pub fn step_index(&self) -> u64 {
        self.step
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.step as f64 * self.dt
    }

    /// Steps the scene asks for.
    pub fn total_steps(&self) -> u64 {
        self.total_steps
    }

    /// Energies of the current state, J. The pair energy is evaluated on
    /// demand (the time loop computes forces only); the forces it recomputes
    /// on the way are the same.
    pub fn energies(&mut self) -> Energies {
        if !self.energy_fresh {
            self.compute_forces(true);
        }
        let s = &self.state;
        let kinetic: f64 = s
            .vel
            .par_chunks(CHUNK)
            .zip(s.mass.par_chunks(CHUNK))
            .zip(s.frozen.par_chunks(CHUNK))
            .map(|((v, m), f)| {
                v.iter()
                    .zip(m)
                    .zip(f)
                    .filter(|(_, &f)| !f)
                    .map(|((v, &m), _)| 0.5 * m * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]))
                    .sum::<f64>()
            })
            .collect::<Vec<f64>>()
            .iter()
            .sum();
        Energies {
            kinetic,
            ..self.potential
        }
    }

    /// The signals recorded so far.
    pub fn signals(&self) -> impl Iterator<Item = &Signal> {
        self.recorders.iter().map(|r| &r.signal)
    }

    fn apply_switches(&mut self, step: u64) -> Result<(), EngineError> {
        let mut changed = false;
        while let Some(s) = self.schedule.get(self.next_switch) {
            if s.step > step {
                break;
            }
            for &t in &s.targets {
                self.active[t as usize] = s.on;
            }
            self.next_switch += 1;
            self.stats.switches_applied += 1;
            changed = true;
        }
        if changed {
            self.switched()?;
        }
        Ok(())
    }

    /// Write the drives' values at the time of the next force evaluation.
    fn apply_drives(&mut self) -> Result<(), EngineError> {
        if self.drives.is_empty() {
            return Ok(());
        }
        let time = self.time();
        self.drives.apply(
            time,
            self.step,
            &self.networks,
            &self.recorders,
            &mut self.forces,
        )
    }

    /// Whether the force evaluation of step `n` must give the energies
    /// and the virial: a sensor that reads them samples that step.
    #[inline]
    fn energy_due(&self, n: u64) -> bool {
        self.recorders.iter().any(|r| r.evaluates_at(n))
    }

    /// Evaluate the forces; with `energy`, also the potential energies.
    fn compute_forces(&mut self, energy: bool) {
        let with_drag = self.integrator.drag_as_force();
        self.potential = self.forces.compute(
            &mut self.state,
            &self.nl,
            &self.geom,
            &self.active,
            with_drag,
            energy,
        );
        self.energy_fresh = energy;
    }

    fn record(&mut self) -> Result<(), EngineError> {
        let t = self.time();
        let frame = sensors::Frame {
            state: &self.state,
            geom: &self.geom,
            dim: self.dim,
            energy_of: &self.forces.energy_of,
            virial: self.forces.virial,
            rods: &self.rigid.rods,
            active: &self.active,
        };
        for r in &mut self.recorders {
            r.observe(self.step, &frame, t)?;
        }
        // A policy is rewarded for its last action before it acts again
        // (before its first, the reward's `change`s take their start).
        for k in 0..self.networks.len() {
            let w = &self.networks[k];
            if w.acting.is_some()
                && w.due(self.step, &self.recorders)
                && self.step < self.total_steps
            {
                self.reward(k);
            }
        }
        // Networks due fire; the switches whose condition holds act.
        let mut changed = false;
        let last = self.step >= self.total_steps;
        let at = track::Where {
            pos: &self.state.pos,
            period: self.geom.periods(),
            dim: self.dim,
        };
        for b in &mut self.networks {
            // A policy does not act at the last step: nothing would follow.
            if !b.due(self.step, &self.recorders) || (last && b.acting.is_some()) {
                continue;
            }
            b.fire_on(&self.recorders, self.step, t, at);
            for (targets, on) in b.held() {
                for &t in targets {
                    changed |= self.active[t as usize] != on;
                    self.active[t as usize] = on;
                }
                self.stats.switches_applied += 1;
            }
        }
        if changed {
            self.switched()?;
        }
        let t = self.time();
        self.stops
            .check(t, self.step, &self.networks, &self.recorders);
        Ok(())
    }

    /// Why the run ended before its last step, once a `stop when` held.
    pub fn stopped(&self) -> Option<&stops::Stopped> {
        self.stops.stopped.as_ref()
    }

    /// What a change of the acting interactions invalidates.
    fn switched(&mut self) -> Result<(), EngineError> {
        self.rigid.invalidate();
        self.integrator.switched(
            &self.state,
            &self.forces,
            &self.baths,
            &self.active,
            self.step,
        )
    }

    /// What particles changing type invalidates: the mobile list, the
    /// constraint weights, the neighbour list's kernel masks.
    fn retyped(&mut self) -> Result<(), EngineError> {
        // Langevin fixes and holds written as types follow the particles
        // too (the kernels and other fixes did so in `Transitions::apply`).
        for &(p, from, to) in &self.transitions.changes {
            for t in &mut self.baths {
                transitions::follow(&mut t.on, t.types.as_deref(), p, from, to);
            }
            self.properties
                .retype(p, from, to, &mut self.state, &self.active);
        }
        let s = &mut self.state;
        s.mobile.clear();
        s.mobile
            .extend((0..s.len() as u32).filter(|&i| !s.frozen[i as usize]));
        self.integrator.retyped(&self.state);
        self.rebuild = true;
        self.stats.transitions = self.transitions.count;
        self.switched()
    }

    /// Attach a trained network: it fires in the time loop when its sensor
    /// is complete and drives the switches wired to its outputs.
    pub fn attach(
        &mut self,
        model: &Model,
        trained: crate::neural::Trained,
    ) -> Result<(), EngineError> {
        let copies: Vec<usize> = network::copies(model, &trained.name).collect();
        if copies.is_empty() {
            return Err(error::SetupError::NetworkUnknown {
                name: trained.name.clone(),
            }
            .into());
        }
        // Every copy of an `each` network with the same weights.
        for n in copies {
            let policy = trained.policy.clone();
            let mut w = WiredNetwork::wire(model, n, trained.clone())?;
            // A learnt policy acts with its distribution's mode.
            if let Some(dist) = policy {
                w.act(network::Acting::new(dist, 0, false, None), self.total_steps)?;
            }
            self.networks.push(w);
        }
        Ok(())
    }

    /// Advance one step: a fixed list of phases.
    pub fn step(&mut self) -> Result<(), EngineError> {
        let next = self.step + 1;
        // Frozen particles never move: their old positions stay those of
        // the start.
        if neighbors::parallel(self.old.len()) {
            // Every particle: a frozen one's position is the one it has.
            self.old
                .par_chunks_mut(CHUNK)
                .zip(self.state.pos.par_chunks(CHUNK))
                .for_each(|(o, p)| o.copy_from_slice(p));
        } else {
            for &i in &self.state.mobile {
                self.old[i as usize] = self.state.pos[i as usize];
            }
        }
        // 1. Move the particles from the last forces.
        let phase = Phase {
            baths: &self.baths,
            active: &self.active,
            dt: self.dt,
            step: self.step,
            dim: self.dim,
        };
        self.integrator.advance(&mut self.state, &phase);
        // 2. Properties that kernels make evolve, and holds.
        if self.properties.any() {
            self.forces.rates(
                &self.old,
                &mut self.state,
                &self.nl,
                &self.geom,
                &self.active,
            );
            self.properties
                .advance(&mut self.state, self.dt, &self.active, &self.forces.methods);
        }
        // 3. Changes of model.
        if !self.transitions.is_empty()
            && self.transitions.apply(
                &mut self.state,
                &mut self.forces,
                &mut self.topo,
                &self.geom,
                &self.active,
            ) > 0
        {
            self.retyped()?;
        }
        // 4. Rigid bonds (SHAKE) and the box's walls.
        self.shake(next)?;
        if self.geom.confines() {
            let State {
                pos, vel, mobile, ..
            } = &mut self.state;
            if neighbors::parallel(pos.len()) {
                // Every particle: a frozen one was confined at the start
                // and has not moved, so confining it does nothing.
                let geom = &self.geom;
                pos.par_chunks_mut(CHUNK)
                    .zip(vel.par_chunks_mut(CHUNK))
                    .for_each(|(p, v)| {
                        for (p, v) in p.iter_mut().zip(v) {
                            geom.confine(p, v);
                        }
                    });
            } else {
                self.geom.confine_all(pos, vel, mobile);
            }
        }
        // 5. Switches due, neighbours, new forces.
        self.step = next;
        self.apply_switches(next)?;
        self.apply_drives()?;
        if std::mem::take(&mut self.rebuild)
            || self
                .nl
                .stale(&self.state.pos, &self.state.mobile, &self.geom)
        {
            self.nl.build(
                &self.state.pos,
                &self.state.frozen,
                &self.state.kind,
                &self.topo,
                &self.geom,
            );
        }
        self.compute_forces(self.energy_due(next));
        // 6. Finish the step: the second half kick and RATTLE. The baths'
        // noise of this half counts the step reached.
        let phase = Phase {
            baths: &self.baths,
            active: &self.active,
            dt: self.dt,
            step: self.step,
            dim: self.dim,
        };
        self.integrator.complete(&mut self.state, &phase);
        self.rattle(next)?;
        self.stats.neighbor_builds = self.nl.builds;
        // 7. Guards, sensors, networks and the switches they drive.
        self.guard()?;
        self.record()?;
        Ok(())
    }

    /// Run until the scene's step count, calling `each` after every step.
    pub fn run(&mut self, mut each: impl FnMut(&mut Simulation)) -> Result<(), EngineError> {
        while self.step < self.total_steps && self.stopped().is_none() {
            self.step()?;
            each(self);
        }
        Ok(())
    }

    /// Largest one-step move of a particle so far, as a fraction of the
    /// interaction range (`None` without pair interactions).
    pub fn max_step_fraction(&self) -> Option<f64> {
        self.step_guard.as_ref().map(|g| g.worst)
    }
}
