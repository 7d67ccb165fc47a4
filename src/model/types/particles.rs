//! Particle types, particles and the groups and selections over them.

use serde::{Deserialize, Serialize};

use super::*;

/// A particle type.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParticleType {
    /// Name.
    pub name: String,
    /// Mass, kg (> 0).
    pub mass: f64,
    /// Radius, m (≥ 0; used for output and contact models).
    pub radius: f64,
    /// Frozen particles never move.
    pub frozen: bool,
    /// A pure neuron: carries an activation and no position.
    pub neuron: bool,
    /// Extra per-particle properties this type carries, with defaults.
    pub properties: Vec<PropertyDecl>,
}

/// A declared per-particle property.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PropertyDecl {
    /// Name (`temperature`, `activation`, …).
    pub name: String,
    /// Dimension.
    pub dimension: Dimension,
    /// Initial value in SI.
    pub default: f64,
}

/// All particles, structure of arrays. Index `i` is the same particle in
/// every column.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct Particles {
    /// Positions, m; z is 0 in 2-D.
    pub position: Vec<[f64; 3]>,
    /// Initial velocities, m/s.
    pub velocity: Vec<[f64; 3]>,
    /// Type index into `Model::types`.
    pub kind: Vec<u32>,
    /// Extra properties (one column per property name that any type carries).
    pub properties: Vec<PropertyColumn>,
}

impl Particles {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }
}

/// One extra per-particle property.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PropertyColumn {
    /// Property name.
    pub name: String,
    /// Dimension.
    pub dimension: Dimension,
    /// Value per particle in SI; NaN where the particle's type does not carry it.
    pub values: Vec<f64>,
}

/// A named set of particles, in generation order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Group {
    /// Full path, e.g. `cilia.up[3].root`.
    pub path: String,
    /// Particle indices.
    pub members: Vec<u32>,
}
