//! Sensor quantities: what a `sensor` can `record` of each particle, one
//! file per quantity, registered in one line.
//!
//! Each quantity is a unit struct implementing [`PerParticle`]: its keyword,
//! its dimension, whether it is a vector (the sensor's `component` x, y, z,
//! `magnitude`, `all` apply) or a scalar, a doc line for the reference, and
//! how it reads particle `i` of a [`Particles`] view (slices borrowed from
//! the engine's state, nothing copied). The list in [`quantities!`] below is
//! the registry: from it come the keywords the model accepts, its
//! did-you-mean lists, the `dmp check` summary, the reference's table
//! (`<!-- registry:quantity -->`) and the generic tests. The recorder
//! matches on the generated [`Quantity`] enum, so dispatch is static.
//!
//! A declared per-particle property (`record temperature`) is not a
//! registered quantity: the model reads it as its own case. Quantities of
//! many particles at once (a temperature, a pressure, an energy, a
//! distance between selections) are the second registry, [`collective`].
//!
//! Adding a quantity: write `quantities/NAME.rs` with a unit struct
//! implementing [`PerParticle`], and add one line `Name(name::Name),` to
//! the list below (plus, if it reads an array the view lacks, that field in
//! [`Particles`] and in the engine's `State::particles`).

use serde::{Deserialize, Serialize};

pub mod collective;

use super::vector::V3;
use crate::units::Dimension;

/// The per-particle arrays a quantity reads, SI, borrowed from the engine's
/// state: index `i` is the same particle in every slice.
#[derive(Debug, Clone, Copy)]
pub struct Particles<'a> {
    /// Positions, m.
    pub pos: &'a [V3],
    /// Velocities, m/s.
    pub vel: &'a [V3],
    /// Total forces of the last evaluation, N.
    pub force: &'a [V3],
    /// Forces of the active tether fixes, N.
    pub tether_force: &'a [V3],
    /// Masses, kg.
    pub mass: &'a [f64],
    /// Positions at the start of the run (the tethers' anchors), m.
    pub pos0: &'a [V3],
    /// Length of each periodic axis, m; 0 on an axis that does not wrap.
    pub period: [f64; 3],
}

/// One particle's value of a quantity, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Reading {
    /// A vector (its unused components 0 in 2-D).
    Vector(V3),
    /// A scalar.
    Scalar(f64),
}

impl Reading {
    /// The vector read; a scalar `x` as `[x, 0, 0]`.
    #[inline(always)]
    pub fn vector(self) -> V3 {
        match self {
            Reading::Vector(v) => v,
            Reading::Scalar(x) => [x, 0.0, 0.0],
        }
    }

    /// The scalar read; a vector's x component.
    #[inline(always)]
    pub fn scalar(self) -> f64 {
        match self {
            Reading::Vector(v) => v[0],
            Reading::Scalar(x) => x,
        }
    }
}

/// What a quantity's read returns: a vector ([`V3`]) or a scalar (`f64`).
pub trait Value: Copy {
    /// Whether it is a vector.
    const VECTOR: bool;
    /// As a [`Reading`].
    fn reading(self) -> Reading;
}

impl Value for V3 {
    const VECTOR: bool = true;
    #[inline(always)]
    fn reading(self) -> Reading {
        Reading::Vector(self)
    }
}

impl Value for f64 {
    const VECTOR: bool = false;
    #[inline(always)]
    fn reading(self) -> Reading {
        Reading::Scalar(self)
    }
}

/// A quantity a sensor records of each particle.
pub trait PerParticle {
    /// Keyword after `record` (`position`, `tether_force`).
    const NAME: &'static str;
    /// Dimension of the value read (of each component of a vector).
    const DIMENSION: Dimension;
    /// One line for the reference: what is read.
    const DOC: &'static str;
    /// [`V3`] for a vector quantity, `f64` for a scalar one.
    type Value: Value;
    /// The value at particle `i` of `p`, SI.
    fn read(p: &Particles<'_>, i: usize) -> Self::Value;
}

/// One registered quantity.
#[derive(Debug, Clone, Copy)]
pub struct Entry {
    /// Its keyword.
    pub name: &'static str,
    /// Its dimension.
    pub dimension: Dimension,
    /// Whether it is a vector (components apply).
    pub vector: bool,
    /// Its doc line.
    pub doc: &'static str,
    /// The quantity itself.
    pub quantity: Quantity,
}

/// Generate [`Quantity`], its registry and its statically dispatched read
/// from one list of `Variant(file::Type)` lines; each line also declares
/// the module `file`.
macro_rules! quantities {
    ($($Var:ident($file:ident::$Ty:ident)),* $(,)?) => {
        $(pub mod $file;)*
        $(pub use $file::$Ty;)*

        /// The registry of built-in sensor quantities: `record NAME`.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
        #[serde(rename_all = "snake_case")]
        pub enum Quantity {
            $(
                #[doc = concat!("`", stringify!($file), "`: see [`", stringify!($Ty), "`].")]
                $Var
            ),*
        }

        impl Quantity {
            /// Every registered quantity, in registration order.
            pub const REGISTRY: &'static [Entry] = &[$(
                Entry {
                    name: <$Ty as PerParticle>::NAME,
                    dimension: <$Ty as PerParticle>::DIMENSION,
                    vector: <<$Ty as PerParticle>::Value as Value>::VECTOR,
                    doc: <$Ty as PerParticle>::DOC,
                    quantity: Quantity::$Var,
                }
            ),*];

            /// The value at particle `i` of `p`, SI.
            #[inline(always)]
            pub fn read(self, p: &Particles<'_>, i: usize) -> Reading {
                match self {
                    $(Quantity::$Var => <$Ty as PerParticle>::read(p, i).reading()),*
                }
            }
        }
    };
}

quantities! {
    Position(position::Position),
    Velocity(velocity::Velocity),
    Force(force::Force),
    TetherForce(tether_force::TetherForce),
    KineticEnergy(kinetic_energy::KineticEnergy),
    Displacement(displacement::Displacement),
}

impl Quantity {
    /// The quantity called `name`.
    pub fn find(name: &str) -> Option<Quantity> {
        Self::REGISTRY
            .iter()
            .find(|e| e.name == name)
            .map(|e| e.quantity)
    }

    /// Every keyword, in registration order.
    pub fn names() -> impl Iterator<Item = &'static str> {
        Self::REGISTRY.iter().map(|e| e.name)
    }

    /// Its registry entry (variants are numbered in registration order).
    #[inline]
    pub fn entry(self) -> &'static Entry {
        &Self::REGISTRY[self as usize]
    }

    /// Its keyword.
    #[inline]
    pub fn name(self) -> &'static str {
        self.entry().name
    }

    /// Its dimension.
    #[inline]
    pub fn dimension(self) -> Dimension {
        self.entry().dimension
    }

    /// Whether it is a vector.
    #[inline]
    pub fn vector(self) -> bool {
        self.entry().vector
    }
}

#[cfg(test)]
mod tests {
    //! Every registered quantity, tested by being registered.
    use super::*;

    /// A hand-made state of three particles, every array distinct, SI.
    struct Arrays {
        pos: Vec<V3>,
        vel: Vec<V3>,
        force: Vec<V3>,
        tether_force: Vec<V3>,
        mass: Vec<f64>,
        pos0: Vec<V3>,
        period: [f64; 3],
    }

    impl Arrays {
        fn new() -> Arrays {
            Arrays {
                pos: vec![[1e-6, -2e-6, 3e-6], [0.0; 3], [-5e-6, 4e-6, 0.0]],
                vel: vec![[3e-3, 4e-3, 0.0], [0.0, 0.0, -1e-3], [2e-3, -2e-3, 1e-3]],
                force: vec![[1e-9, 0.0, 2e-9], [-3e-9, 1e-9, 0.0], [0.0; 3]],
                tether_force: vec![[0.0; 3], [5e-10, -5e-10, 0.0], [1e-10, 0.0, 0.0]],
                mass: vec![2e-12, 1e-12, 4e-12],
                pos0: vec![[0.0; 3], [1e-6, 1e-6, 1e-6], [5e-6, -4e-6, 0.0]],
                period: [30e-6, 0.0, 0.0],
            }
        }

        fn view(&self) -> Particles<'_> {
            Particles {
                pos: &self.pos,
                vel: &self.vel,
                force: &self.force,
                tether_force: &self.tether_force,
                mass: &self.mass,
                pos0: &self.pos0,
                period: self.period,
            }
        }

        /// The same state in units scaled by `l` (length), `m` (mass)
        /// and `t` (time): each array's SI values times its dimension's
        /// scale.
        fn scaled(&self, l: f64, m: f64, t: f64) -> Arrays {
            let v3 = |a: &[V3], k: f64| a.iter().map(|x| x.map(|c| c * k)).collect();
            Arrays {
                pos: v3(&self.pos, l),
                vel: v3(&self.vel, l / t),
                force: v3(&self.force, m * l / (t * t)),
                tether_force: v3(&self.tether_force, m * l / (t * t)),
                mass: self.mass.iter().map(|x| x * m).collect(),
                pos0: v3(&self.pos0, l),
                period: self.period.map(|x| x * l),
            }
        }
    }

    #[test]
    fn the_registry_is_consistent_with_the_enum() {
        for (k, e) in Quantity::REGISTRY.iter().enumerate() {
            assert_eq!(e.quantity as usize, k, "{}: registry order", e.name);
            assert_eq!(Quantity::find(e.name), Some(e.quantity));
            assert_eq!(e.quantity.name(), e.name);
            assert_eq!(e.quantity.dimension(), e.dimension);
            assert_eq!(e.quantity.vector(), e.vector);
            assert!(
                !e.doc.is_empty() && !e.doc.ends_with('.'),
                "{}: doc",
                e.name
            );
            // The model's JSON names a quantity by its keyword.
            let json = serde_json::to_string(&e.quantity).expect("serialises");
            assert_eq!(json, format!("\"{}\"", e.name));
            let back: Quantity = serde_json::from_str(&json).expect("deserialises");
            assert_eq!(back, e.quantity);
            let same = Quantity::names().filter(|n| *n == e.name).count();
            assert_eq!(same, 1, "{} registered twice", e.name);
        }
        assert_eq!(Quantity::find("tether_forc"), None);
    }

    #[test]
    fn every_quantity_reads_a_value_of_its_declared_kind_and_dimension() {
        // Dimensional analysis: measuring the same state with metres, kg
        // and seconds replaced by units l, m, t times larger multiplies a
        // quantity of dimension L^a M^b T^c by l^a m^b t^c.
        let (l, m, t) = (3.0, 7.0, 0.5);
        let a = Arrays::new();
        let b = a.scaled(l, m, t);
        for e in Quantity::REGISTRY {
            let [la, ma, ta, rest @ ..] = e.dimension.0;
            assert_eq!(rest, [0; 3], "{}: only L, M, T", e.name);
            let scale = l.powi(la.into()) * m.powi(ma.into()) * t.powi(ta.into());
            let mut nonzero = false;
            for i in 0..a.pos.len() {
                let (x, y) = (e.quantity.read(&a.view(), i), e.quantity.read(&b.view(), i));
                let (x, y): (Vec<f64>, Vec<f64>) = match (x, y) {
                    (Reading::Vector(x), Reading::Vector(y)) if e.vector => (x.into(), y.into()),
                    (Reading::Scalar(x), Reading::Scalar(y)) if !e.vector => (vec![x], vec![y]),
                    _ => panic!("{}: reads another kind than it declares", e.name),
                };
                for (x, y) in x.iter().zip(&y) {
                    nonzero |= *x != 0.0;
                    let want = x * scale;
                    assert!(
                        (y - want).abs() <= 1e-12 * want.abs(),
                        "{} at {i}: {y:e} in scaled units, {want:e} expected",
                        e.name
                    );
                }
            }
            assert!(nonzero, "{}: reads nothing on a moving state", e.name);
        }
    }

    #[test]
    fn each_quantity_reads_its_array_of_the_view() {
        let a = Arrays::new();
        let p = a.view();
        for i in 0..a.pos.len() {
            let read = |q: Quantity| q.read(&p, i);
            assert_eq!(read(Quantity::Position), Reading::Vector(a.pos[i]));
            assert_eq!(read(Quantity::Velocity), Reading::Vector(a.vel[i]));
            assert_eq!(read(Quantity::Force), Reading::Vector(a.force[i]));
            assert_eq!(
                read(Quantity::TetherForce),
                Reading::Vector(a.tether_force[i])
            );
            let v = a.vel[i];
            let ke = 0.5 * a.mass[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
            assert_eq!(read(Quantity::KineticEnergy), Reading::Scalar(ke));
            let d = |k: usize| a.pos[i][k] - a.pos0[i][k];
            if i != 2 {
                let want = [d(0), d(1), d(2)];
                assert_eq!(read(Quantity::Displacement), Reading::Vector(want));
            }
        }
        // Particle 2 moved −10 um along x, less than half the periodic x
        // axis (30 um): kept. Past half, it is the image the other way.
        assert_eq!(
            Quantity::Displacement.read(&p, 2),
            Reading::Vector([-10e-6, 8e-6, 0.0])
        );
        let mut b = Arrays::new();
        b.pos[2][0] = -11e-6;
        let x = Quantity::Displacement.read(&b.view(), 2).vector()[0];
        assert!(
            (x - 14e-6).abs() < 1e-20,
            "{x:e}: −16 um is +14 um in a 30 um box"
        );
        // Along y, which does not wrap, nothing is folded.
        b.pos[2][1] = 40e-6;
        let y = Quantity::Displacement.read(&b.view(), 2).vector()[1];
        assert_eq!(y, 40e-6 - -4e-6);
        // ½ m v² by hand: 2e-12 kg at 5 mm/s.
        let ke = Quantity::KineticEnergy.read(&p, 0).scalar();
        assert!((ke - 2.5e-17).abs() < 1e-30, "{ke:e}");
    }
}
