//! One trajectory frame, copied out of the state: what every trajectory
//! writer reads. The time loop copies the state into a [`Frame`] and
//! carries on; the writers format it (on the writer thread of
//! [`super::trajectory`]).

use crate::engine::state::State;
use crate::potentials::vector::V3;

use super::images::Images;

/// The particles at one step, in SI units, with their image flags.
/// Invariant: every column has one entry per particle (`props` one
/// column per declared property, each of that length).
#[derive(Debug, Clone, Default)]
pub struct Frame {
    /// The step.
    pub step: u64,
    /// The time, s.
    pub time: f64,
    /// Positions, m.
    pub pos: Vec<V3>,
    /// Velocities, m/s.
    pub vel: Vec<V3>,
    /// Total forces of the step, N.
    pub force: Vec<V3>,
    /// Masses, kg.
    pub mass: Vec<f64>,
    /// Radii, m.
    pub radius: Vec<f64>,
    /// Type indices into the model's types (a transition changes them).
    pub kind: Vec<u32>,
    /// The declared properties, one column each (model order), SI.
    pub props: Vec<Vec<f64>>,
    /// Periodic image flags ([`Images`]).
    pub image: Vec<[i32; 3]>,
}

impl Frame {
    /// The frame of `state` at `step` (`time` s) with the flags of `images`.
    pub fn of(state: &State, images: &Images, step: u64, time: f64) -> Frame {
        let mut f = Frame::default();
        f.copy(state, images, step, time);
        f
    }

    /// Overwrite this frame with `state`'s at `step` (`time` s): the
    /// columns keep their capacity, so a frame of as many particles as the
    /// last allocates nothing.
    pub fn copy(&mut self, state: &State, images: &Images, step: u64, time: f64) {
        self.step = step;
        self.time = time;
        self.pos.clone_from(&state.pos);
        self.vel.clone_from(&state.vel);
        self.force.clone_from(&state.force);
        self.mass.clone_from(&state.mass);
        self.radius.clone_from(&state.radius);
        self.kind.clone_from(&state.kind);
        self.props.truncate(state.props.len());
        for (k, c) in state.props.iter().enumerate() {
            match self.props.get_mut(k) {
                Some(mine) => mine.clone_from(c),
                None => self.props.push(c.clone()),
            }
        }
        self.image.clear();
        self.image.extend_from_slice(images.flags());
    }

    /// The number of particles.
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// Whether it has no particles.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }
}
