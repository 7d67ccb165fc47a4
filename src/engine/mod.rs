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

pub mod brain;
pub mod constraints;
pub mod error;
pub mod forces;
pub mod geometry;
pub mod guard;
pub mod kernels;
pub mod methods;
pub mod neighbors;
pub mod noise;
pub mod properties;
pub mod sensors;
pub mod state;
pub mod thermostat;
pub mod transitions;

use rayon::prelude::*;

use crate::model::{BondStyle, Integrator, Model, SwitchTrigger};

pub use brain::Brain;
pub use error::EngineError;
pub use forces::Energies;
pub use sensors::Signal;

use constraints::Constraints;
use forces::Forces;
use geometry::Geometry;
use kernels::V3;
use neighbors::{NeighborList, PairTopology, CHUNK, PAR_MIN};
use properties::Properties;
use sensors::Recorder;
use state::State;
use thermostat::Thermostat;
use transitions::Transitions;

/// One chunk of positions, velocities, forces and inverse masses.
type KickDriftChunk<'a> = (((&'a mut [V3], &'a mut [V3]), &'a [V3]), &'a [f64]);

/// Counters a run reports.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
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
    rods: Constraints,
    /// Whether each model interaction acts now.
    pub active: Vec<bool>,
    schedule: Vec<Scheduled>,
    next_switch: usize,
    integrator: Integrator,
    /// Drag coefficient per particle (overdamped integrator), kg/s.
    gamma: Vec<f64>,
    /// Flow velocity per particle (overdamped integrator), m/s.
    flow: Vec<V3>,
    /// Constraint weights: 1/m (Verlet) or 1/γ (overdamped).
    weight: Vec<f64>,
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
    pub brains: Vec<Brain>,
    /// Langevin fixes.
    thermostats: Vec<Thermostat>,
    /// Properties that evolve, and holds.
    properties: Properties,
    /// Changes of type.
    transitions: Transitions,
    /// The neighbour list must be rebuilt (a particle changed type).
    rebuild: bool,
    /// Stops a particle that jumps too far in one step.
    step_guard: Option<guard::StepGuard>,
}

impl Simulation {
    /// Prepare a run: compile interactions, build the neighbour list, apply
    /// switches due at time 0 and evaluate the initial forces.
    pub fn new(model: &Model) -> Result<Simulation, EngineError> {
        let n = model.particles.len();
        let mut state = State::new(model);
        let geom = Geometry::new(&model.scene);
        let (forces, topo) = Forces::new(model).map_err(EngineError::Setup)?;
        let cutoff = forces.max_cutoff();
        let skin = if model.scene.skin > 0.0 {
            model.scene.skin
        } else {
            0.3 * cutoff
        };
        for k in 0..geom.dim {
            if geom.periodic[k] && geom.hi[k] - geom.lo[k] < 2.0 * (cutoff + skin) {
                return Err(EngineError::Setup(format!(
                    "the periodic {} axis is shorter than twice the interaction range plus skin ({:e} m)",
                    ["x", "y", "z"][k],
                    2.0 * (cutoff + skin)
                )));
            }
        }
        let nl = NeighborList::new(n, cutoff, skin);
        let rods = Constraints::new(model);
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
        let thermostats = Thermostat::compile(model);
        if forces.rotates() && model.scene.integrator == Integrator::Verlet {
            state.enable_rotation(model.scene.dimension);
        }
        let properties = Properties::new(model, &forces.methods);
        properties.prepare(&mut state, &active);
        let (gamma, flow) = mobility(&forces, &thermostats, n, &active);
        let integrator = model.scene.integrator;
        let weight = match integrator {
            Integrator::Verlet => state.inv_mass.clone(),
            Integrator::Overdamped => {
                if let Some(i) = (0..n).find(|&i| !state.frozen[i] && gamma[i] <= 0.0) {
                    return Err(EngineError::Setup(format!(
                        "the overdamped integrator moves particles at v = F/γ, but particle {i} has no drag; give every mobile particle a `fix drag`"
                    )));
                }
                gamma
                    .iter()
                    .zip(&state.frozen)
                    .map(|(&g, &f)| if f { 0.0 } else { 1.0 / g })
                    .collect()
            }
        };
        let property_names: Vec<String> = model
            .particles
            .properties
            .iter()
            .map(|c| c.name.clone())
            .collect();
        let recorders = model
            .sensors
            .iter()
            .map(|s| {
                Recorder::new(
                    s,
                    model.scene.dimension,
                    model.scene.timestep,
                    model.scene.steps,
                    &property_names,
                )
            })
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
            rods,
            active,
            schedule,
            next_switch: 0,
            integrator,
            gamma,
            flow,
            weight,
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
            brains: Vec::new(),
            thermostats,
            properties,
            transitions: Transitions::new(model),
            rebuild: false,
            step_guard: guard::StepGuard::new(cutoff),
        };
        // Positions outside a periodic or reflecting box are brought in
        // first: the minimum image assumes every particle is inside.
        if sim.geom.confines() {
            let State { pos, vel, pos0, .. } = &mut sim.state;
            for i in 0..pos.len() {
                sim.geom.confine(&mut pos[i], &mut vel[i]);
                pos0[i] = pos[i];
            }
        }
        sim.old.copy_from_slice(&sim.state.pos);
        sim.apply_switches(0)?;
        sim.nl
            .build(&sim.state.pos, &sim.state.frozen, &sim.topo, &sim.geom);
        sim.compute_forces(false);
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

    /// Evaluate the forces; with `energy`, also the potential energies.
    fn compute_forces(&mut self, energy: bool) {
        let with_drag = self.integrator == Integrator::Verlet;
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
        for r in &mut self.recorders {
            r.observe(self.step, &self.state, t, self.dim)?;
        }
        // A network fires once, as soon as its sensor is complete.
        let mut fired = Vec::new();
        for b in &mut self.brains {
            let rec = &self.recorders[b.sensor];
            if b.fired_at.is_none() && rec.complete() {
                fired.extend(b.fire(&rec.signal.values, self.step));
            }
        }
        for (targets, on) in fired {
            for t in targets {
                self.active[t as usize] = on;
            }
            self.stats.switches_applied += 1;
            self.switched()?;
        }
        Ok(())
    }

    /// What a change of the acting interactions invalidates.
    fn switched(&mut self) -> Result<(), EngineError> {
        self.rods.invalidate();
        if self.integrator == Integrator::Overdamped {
            // A drag switched off or on changes the mobility, and the
            // constraint weights 1/γ with it.
            let (g, f) = mobility(
                &self.forces,
                &self.thermostats,
                self.state.len(),
                &self.active,
            );
            if let Some(&i) = self.state.mobile.iter().find(|&&i| g[i as usize] <= 0.0) {
                return Err(EngineError::Setup(format!(
                    "at step {}, a switch left particle {i} without drag, which the overdamped integrator needs",
                    self.step
                )));
            }
            for &i in &self.state.mobile {
                self.weight[i as usize] = 1.0 / g[i as usize];
            }
            self.gamma = g;
            self.flow = f;
        }
        Ok(())
    }

    /// What particles changing type invalidates: the mobile list, the
    /// constraint weights, the neighbour list's kernel masks.
    fn retyped(&mut self) -> Result<(), EngineError> {
        // Langevin fixes and holds written as types follow the particles
        // too (the kernels and other fixes did so in `Transitions::apply`).
        for &(p, from, to) in &self.transitions.changes {
            for t in &mut self.thermostats {
                transitions::follow(&mut t.on, t.types.as_deref(), p, from, to);
            }
            self.properties
                .retype(p, from, to, &mut self.state, &self.active);
        }
        let s = &mut self.state;
        s.mobile.clear();
        s.mobile
            .extend((0..s.len() as u32).filter(|&i| !s.frozen[i as usize]));
        if self.integrator == Integrator::Verlet {
            self.weight.copy_from_slice(&self.state.inv_mass);
        }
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
        self.brains.push(Brain::new(model, trained)?);
        Ok(())
    }

    /// Advance one step.
    pub fn step(&mut self) -> Result<(), EngineError> {
        let dt = self.dt;
        let next = self.step + 1;
        // Frozen particles never move: their old positions stay those of
        // the start.
        for &i in &self.state.mobile {
            self.old[i as usize] = self.state.pos[i as usize];
        }
        match self.integrator {
            Integrator::Verlet => {
                self.thermostat_half(0);
                self.state.spin_kick(0.5 * dt);
                // Half kick and drift.
                let State {
                    pos,
                    vel,
                    force,
                    inv_mass,
                    mobile,
                    ..
                } = &mut self.state;
                if pos.len() < PAR_MIN {
                    for &i in mobile.iter() {
                        let i = i as usize;
                        kick_drift(&mut pos[i], &mut vel[i], force[i], inv_mass[i], dt);
                    }
                } else {
                    pos.par_chunks_mut(CHUNK)
                        .zip(vel.par_chunks_mut(CHUNK))
                        .zip(force.par_chunks(CHUNK))
                        .zip(inv_mass.par_chunks(CHUNK))
                        .for_each(|(((p, v), f), w): KickDriftChunk| {
                            for k in 0..p.len() {
                                kick_drift(&mut p[k], &mut v[k], f[k], w[k], dt);
                            }
                        });
                }
            }
            Integrator::Overdamped => {
                let State {
                    pos,
                    vel,
                    force,
                    mobile,
                    ..
                } = &mut self.state;
                let (gamma, flow) = (&self.gamma, &self.flow);
                for &i in mobile.iter() {
                    let i = i as usize;
                    for c in 0..3 {
                        vel[i][c] = force[i][c] / gamma[i] + flow[i][c];
                        pos[i][c] += dt * vel[i][c];
                    }
                }
                for t in &self.thermostats {
                    if self.active[t.interaction as usize] {
                        t.kick_overdamped(&mut self.state, &self.gamma, dt, self.step, self.dim);
                    }
                }
            }
        }
        if self.properties.any() {
            self.forces.rates(
                &self.old,
                &mut self.state,
                &self.nl,
                &self.geom,
                &self.active,
            );
            self.properties
                .advance(&mut self.state, dt, &self.active, &self.forces.methods);
        }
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
        if !self.rods.is_empty() {
            let State { pos, vel, .. } = &mut self.state;
            self.rods
                .shake(
                    pos,
                    &self.old,
                    vel,
                    &self.weight,
                    dt,
                    &self.geom,
                    &self.active,
                )
                .map_err(|e| self.constraint_error(next, e))?;
            self.stats.max_constraint_iterations = self
                .stats
                .max_constraint_iterations
                .max(self.rods.last_iterations);
            self.stats.constraint_iterations += self.rods.last_iterations as u64;
        }
        if self.geom.confines() {
            let State {
                pos, vel, mobile, ..
            } = &mut self.state;
            for &i in mobile.iter() {
                let i = i as usize;
                self.geom.confine(&mut pos[i], &mut vel[i]);
            }
        }
        self.step = next;
        self.apply_switches(next)?;
        if std::mem::take(&mut self.rebuild)
            || self
                .nl
                .stale(&self.state.pos, &self.state.mobile, &self.geom)
        {
            self.nl
                .build(&self.state.pos, &self.state.frozen, &self.topo, &self.geom);
        }
        self.compute_forces(false);
        if self.integrator == Integrator::Verlet {
            let State {
                vel,
                force,
                inv_mass,
                mobile,
                ..
            } = &mut self.state;
            let kick = |((v, f), w): ((&mut [V3], &[V3]), &[f64])| {
                for k in 0..v.len() {
                    half_kick(&mut v[k], f[k], w[k], dt);
                }
            };
            if vel.len() < PAR_MIN {
                for &i in mobile.iter() {
                    let i = i as usize;
                    half_kick(&mut vel[i], force[i], inv_mass[i], dt);
                }
            } else {
                vel.par_chunks_mut(CHUNK)
                    .zip(force.par_chunks(CHUNK))
                    .zip(inv_mass.par_chunks(CHUNK))
                    .for_each(kick);
            }
            self.state.spin_kick(0.5 * dt);
            self.thermostat_half(1);
            if !self.rods.is_empty() {
                let State { pos, vel, .. } = &mut self.state;
                self.rods
                    .rattle(pos, vel, &self.weight, dt, &self.geom, &self.active)
                    .map_err(|e| self.constraint_error(next, e))?;
            }
        }
        self.stats.neighbor_builds = self.nl.builds;
        self.guard()?;
        self.record()?;
        Ok(())
    }

    /// Half a step of every active Langevin fix (Verlet).
    fn thermostat_half(&mut self, phase: u64) {
        for t in &self.thermostats {
            if self.active[t.interaction as usize] {
                t.half_step(&mut self.state, 0.5 * self.dt, self.step, phase, self.dim);
            }
        }
    }

    /// Run until the scene's step count, calling `each` after every step.
    pub fn run(&mut self, mut each: impl FnMut(&mut Simulation)) -> Result<(), EngineError> {
        while self.step < self.total_steps {
            self.step()?;
            each(self);
        }
        Ok(())
    }

    fn constraint_error(&self, step: u64, e: constraints::NoConvergence) -> EngineError {
        EngineError::Constraint {
            step,
            i: e.rod.i as usize,
            j: e.rod.j as usize,
            interaction: self.names[e.rod.interaction as usize].clone(),
            error: e.error,
        }
    }

    /// Largest one-step move of a particle so far, as a fraction of the
    /// interaction range (`None` without pair interactions).
    pub fn max_step_fraction(&self) -> Option<f64> {
        self.step_guard.as_ref().map(|g| g.worst)
    }

    /// Stop on a non-finite state, an over-stretched bond or a particle
    /// that jumped too far in one step ([`guard`]).
    fn guard(&mut self) -> Result<(), EngineError> {
        if let Some(g) = &mut self.step_guard {
            let s = &self.state;
            if let Some(j) = g.check(&self.old, &s.pos, &s.mobile, &self.geom) {
                return Err(EngineError::Jump {
                    step: self.step,
                    particle: j.particle,
                    path: self.particle_paths[j.particle].clone(),
                    moved: j.moved,
                    limit: g.limit,
                });
            }
        }
        let s = &self.state;
        let bad = s.mobile.iter().map(|&i| i as usize).find(|&i| {
            s.pos[i].iter().any(|x| !x.is_finite()) || s.vel[i].iter().any(|x| !x.is_finite())
        });
        if let Some(i) = bad {
            let what = if s.pos[i].iter().all(|x| x.is_finite()) {
                "velocity"
            } else {
                "position"
            };
            return Err(EngineError::NonFinite {
                step: self.step,
                particle: i,
                path: self.particle_paths[i].clone(),
                what,
            });
        }
        for b in &self.forces.bonds {
            if !self.active[b.interaction as usize] {
                continue;
            }
            let d = self.geom.delta(s.pos[b.i as usize], s.pos[b.j as usize]);
            let r = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            let stretch = r / b.r0 - 1.0;
            if stretch > self.max_stretch {
                return Err(EngineError::Stretch {
                    step: self.step,
                    i: b.i as usize,
                    j: b.j as usize,
                    interaction: self.names[b.interaction as usize].clone(),
                    stretch: 100.0 * stretch,
                    limit: 100.0 * self.max_stretch,
                });
            }
        }
        Ok(())
    }

    /// Whether the model's rigid bonds hold (largest relative length error).
    pub fn max_rod_error(&self) -> f64 {
        self.rods
            .rods
            .iter()
            .map(|r| {
                let d = self
                    .geom
                    .delta(self.state.pos[r.i as usize], self.state.pos[r.j as usize]);
                ((d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() / r.d2.sqrt() - 1.0).abs()
            })
            .fold(0.0, f64::max)
    }
}

/// Per-particle drag coefficient, kg/s, and the flow it drags towards, from
/// the active drag and Langevin fixes (the overdamped integrator's mobility).
fn mobility(
    forces: &Forces,
    thermostats: &[Thermostat],
    n: usize,
    active: &[bool],
) -> (Vec<f64>, Vec<V3>) {
    let (mut gamma, mut flow) = forces.drag(n, active);
    for t in thermostats {
        if active[t.interaction as usize] {
            for &i in &t.on {
                let i = i as usize;
                // The bath is at rest: the γ-weighted mean flow shrinks.
                let g = gamma[i] + t.gamma;
                for c in 0..3 {
                    flow[i][c] *= gamma[i] / g;
                }
                gamma[i] = g;
            }
        }
    }
    (gamma, flow)
}

/// Half kick of velocity Verlet: v += ½ dt F w, with w = 1/m (m/s).
#[inline]
fn half_kick(v: &mut V3, f: V3, w: f64, dt: f64) {
    for c in 0..3 {
        v[c] += 0.5 * dt * f[c] * w;
    }
}

/// Half kick and drift: v += ½ dt F w, then x += dt v. A particle with
/// w = 0 (frozen, or without mass) is left alone.
#[inline]
fn kick_drift(p: &mut V3, v: &mut V3, f: V3, w: f64, dt: f64) {
    if w == 0.0 {
        return;
    }
    half_kick(v, f, w, dt);
    for c in 0..3 {
        p[c] += dt * v[c];
    }
}

/// Whether a model has switches that wait for a network.
pub fn network_switches(model: &Model) -> usize {
    model
        .switches
        .iter()
        .filter(|s| matches!(s.trigger, SwitchTrigger::When { .. }))
        .count()
}

/// Whether any bond of the model is rigid.
pub fn has_rigid_bonds(model: &Model) -> bool {
    model
        .bonds
        .iter()
        .any(|b| matches!(b.style, BondStyle::Rigid { .. }))
}
