//! The particle state, structure of arrays, built from a model for one run.

use crate::model::{FixStyle, Model, Selection};

use crate::potentials::quantities::Particles;
use crate::potentials::vector::V3;

/// Per-particle arrays. Index `i` is the same particle everywhere and the
/// same as in the model. Saved whole in a checkpoint (the property
/// columns as bit patterns: NaN marks a value not set).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct State {
    /// Positions, m.
    pub pos: Vec<V3>,
    /// Velocities, m/s.
    pub vel: Vec<V3>,
    /// Forces accumulated in the current evaluation, N.
    pub force: Vec<V3>,
    /// Mass, kg.
    pub mass: Vec<f64>,
    /// 1 / mass for mobile particles, 0 for frozen ones, 1/kg.
    pub inv_mass: Vec<f64>,
    /// Frozen particles never move.
    pub frozen: Vec<bool>,
    /// Positions at the start of the run (tether anchors), m.
    pub pos0: Vec<V3>,
    /// Force of the active tethers on each particle, N (read by sensors).
    pub tether_force: Vec<V3>,
    /// Radius, m (contact models).
    pub radius: Vec<f64>,
    /// Angular velocity, rad/s (z only in 2-D); empty unless a contact
    /// kernel turns the particles (DEM with friction).
    pub omega: Vec<V3>,
    /// Torque accumulated in the current evaluation, N·m (as `omega`).
    pub torque: Vec<V3>,
    /// 1 / moment of inertia (a disk's ½mR² in 2-D, a sphere's ⅖mR² in
    /// 3-D), 1/(kg·m²); 0 for frozen particles (as `omega`).
    pub inv_inertia: Vec<f64>,
    /// Type index into the model's types.
    pub kind: Vec<u32>,
    /// Extra per-particle properties, one column each (model order).
    #[serde(with = "super::checkpoint::bits::columns")]
    pub props: Vec<Vec<f64>>,
    /// Rate of change of each property, SI per second, accumulated by the
    /// kernels that make it evolve; empty for a column nothing changes.
    #[serde(with = "super::checkpoint::bits::columns")]
    pub rates: Vec<Vec<f64>>,
    /// Indices of the particles that move, ascending.
    pub mobile: Vec<u32>,
}

impl State {
    /// The state at the start of a run of `model`.
    pub fn new(model: &Model) -> State {
        let n = model.particles.len();
        let mut frozen: Vec<bool> = model
            .particles
            .kind
            .iter()
            .map(|&k| model.types[k as usize].frozen)
            .collect();
        for f in &model.fixes {
            if matches!(f.style, FixStyle::Freeze)
                && model.interactions[f.interaction as usize].active
            {
                match &f.on {
                    Selection::All => frozen.iter_mut().for_each(|x| *x = true),
                    Selection::Members(m) => m.iter().for_each(|&i| frozen[i as usize] = true),
                }
            }
        }
        let mass: Vec<f64> = model
            .particles
            .kind
            .iter()
            .map(|&k| model.types[k as usize].mass)
            .collect();
        let inv_mass = mass
            .iter()
            .zip(&frozen)
            .map(|(&m, &f)| if f || m <= 0.0 { 0.0 } else { 1.0 / m })
            .collect();
        let vel = model
            .particles
            .velocity
            .iter()
            .zip(&frozen)
            .map(|(&v, &f)| if f { [0.0; 3] } else { v })
            .collect();
        let mobile = (0..n as u32).filter(|&i| !frozen[i as usize]).collect();
        State {
            mobile,
            pos: model.particles.position.clone(),
            vel,
            force: vec![[0.0; 3]; n],
            mass,
            inv_mass,
            frozen,
            pos0: model.particles.position.clone(),
            tether_force: vec![[0.0; 3]; n],
            radius: model
                .particles
                .kind
                .iter()
                .map(|&k| model.types[k as usize].radius)
                .collect(),
            kind: model.particles.kind.clone(),
            omega: Vec::new(),
            torque: Vec::new(),
            inv_inertia: Vec::new(),
            props: model
                .particles
                .properties
                .iter()
                .map(|c| c.values.clone())
                .collect(),
            rates: vec![Vec::new(); model.particles.properties.len()],
        }
    }

    /// Give the particles rotation (angular velocity, torque, inertia).
    pub fn enable_rotation(&mut self, dim: usize) {
        let n = self.len();
        self.omega = vec![[0.0; 3]; n];
        self.torque = vec![[0.0; 3]; n];
        self.inv_inertia = vec![0.0; n];
        for i in 0..n {
            self.set_inertia(i, dim);
        }
    }

    /// Recompute particle i's inverse moment of inertia (after a change of
    /// type); nothing without rotation.
    pub fn set_inertia(&mut self, i: usize, dim: usize) {
        if self.inv_inertia.is_empty() {
            return;
        }
        let factor = if dim == 2 { 0.5 } else { 0.4 };
        let inertia = factor * self.mass[i] * self.radius[i] * self.radius[i];
        self.inv_inertia[i] = if self.frozen[i] || inertia <= 0.0 {
            0.0
        } else {
            1.0 / inertia
        };
        if self.frozen[i] {
            self.omega[i] = [0.0; 3];
        }
    }

    /// Half a kick of the angular velocities, ω += ½Δt τ / I.
    pub fn spin_kick(&mut self, half: f64) {
        for ((w, t), &k) in self
            .omega
            .iter_mut()
            .zip(&self.torque)
            .zip(&self.inv_inertia)
        {
            for c in 0..3 {
                w[c] += half * t[c] * k;
            }
        }
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// What the sensor quantities read: the arrays borrowed, not copied;
    /// `period` is the length of each periodic axis of the box, m (0 on
    /// the others: [`super::geometry::Geometry::periods`]).
    #[inline]
    pub fn particles(&self, period: V3) -> Particles<'_> {
        Particles {
            pos: &self.pos,
            vel: &self.vel,
            force: &self.force,
            tether_force: &self.tether_force,
            mass: &self.mass,
            pos0: &self.pos0,
            period,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::potentials::quantities::{Quantity, Reading};

    #[test]
    fn the_sensors_view_borrows_the_state_and_reads_it() {
        let model = crate::model::load_str(
            "v.dmp",
            "scene s { dimension 2; timestep 1 us; steps 1 }\n\
             type bead { mass 2e-12 kg; radius 1 um }\n\
             particle a { at (1 um, 2 um); velocity (3 mm/s, 4 mm/s); type bead }\n\
             particle b { at (5 um, 0 um); type bead }",
        )
        .unwrap()
        .nominal()
        .unwrap();
        let mut state = State::new(&model);
        state.force[1] = [1e-9, -2e-9, 0.0];
        let p = state.particles([0.0; 3]);
        // The same memory, nothing copied.
        assert!(std::ptr::eq(p.pos, state.pos.as_slice()));
        assert!(std::ptr::eq(p.vel, state.vel.as_slice()));
        assert!(std::ptr::eq(p.force, state.force.as_slice()));
        assert!(std::ptr::eq(p.tether_force, state.tether_force.as_slice()));
        assert!(std::ptr::eq(p.mass, state.mass.as_slice()));
        assert!(std::ptr::eq(p.pos0, state.pos0.as_slice()));
        let read = |q, i| Quantity::read(q, &p, i);
        assert_eq!(
            read(Quantity::Position, 0),
            Reading::Vector([1e-6, 2e-6, 0.0])
        );
        assert_eq!(
            read(Quantity::Velocity, 0),
            Reading::Vector([3e-3, 4e-3, 0.0])
        );
        assert_eq!(
            read(Quantity::Force, 1),
            Reading::Vector([1e-9, -2e-9, 0.0])
        );
        assert_eq!(read(Quantity::TetherForce, 1), Reading::Vector([0.0; 3]));
        // ½ · 2e-12 kg · (5 mm/s)² = 2.5e-17 J.
        let ke = read(Quantity::KineticEnergy, 0).scalar();
        assert!((ke - 2.5e-17).abs() < 1e-30, "{ke:e}");
        assert_eq!(read(Quantity::KineticEnergy, 1), Reading::Scalar(0.0));
        assert_eq!(read(Quantity::Displacement, 0), Reading::Vector([0.0; 3]));
    }
}
