//! Collective sensor quantities: what a `sensor` can `record` of many
//! particles at once (the system, the box, a selection as one body, two
//! selections, the interactions), one file per quantity, registered in one
//! line.
//!
//! A per-particle quantity ([`super::PerParticle`]) reads one particle and
//! the sensor's reductions combine the particles; these read a whole
//! [`Observed`] frame and give one value (one per interaction for
//! [`Operands::Interactions`]), so a temperature can subtract the degrees
//! of freedom the constraints take and a pressure can add the virial.
//! What each reads is declared by its [`Operands`], which fixes the keys
//! its sensor takes (`of`, `from`/`to`, `interactions`, `thickness`).
//!
//! The list in [`collective!`] below is the registry: from it come the
//! keywords the model accepts (after the per-particle ones), the `dmp check`
//! summary, the reference's table (`<!-- registry:collective -->`) and the
//! generic tests. Adding one: write `collective/NAME.rs` with a unit struct
//! implementing [`CollectiveQuantity`] and add one line to the list; if it
//! reads something [`Observed`] lacks, add that field and fill it in the
//! engine's recorder (`engine/sensors.rs`).

use serde::{Deserialize, Serialize};

use super::{Particles, Reading, Value};
use crate::units::Dimension;

/// What a collective quantity reads, and so the keys its sensor takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Operands {
    /// Every particle and interaction: no selection.
    System,
    /// The box and every particle in it: the box must be bounded on every
    /// axis (`periodic` or `reflect`); in 2-D the sensor may give a
    /// `thickness` (the value is then per volume of that slab; without it,
    /// per area).
    Box,
    /// One selection, `of`, as one body.
    Of,
    /// Two selections, `from` and `to`.
    FromTo,
    /// Interactions, `interactions` (default: every interaction that has a
    /// potential energy): one value each, combined by the sensor's
    /// `reduce`.
    Interactions,
}

/// One step of a run as the collective quantities read it, SI, borrowed
/// from the engine (nothing copied). The energies and the virial are those
/// of the step's force evaluation: the engine computes them at the steps a
/// sensor that reads them samples ([`CollectiveQuantity::EVALUATES`]), and
/// they are 0 otherwise.
#[derive(Debug, Clone, Copy)]
pub struct Observed<'a> {
    /// The particles.
    pub particles: Particles<'a>,
    /// Space dimension, 2 or 3.
    pub dim: usize,
    /// Potential energy of each model interaction (0 for one that is off or
    /// has no potential energy), J.
    pub energy: &'a [f64],
    /// The virial W = Σ_pairs r_ij · f_ij of the internal forces (pair
    /// kernels, bonds, angles, dihedrals; r_ij the minimum image), J.
    pub virial: f64,
    /// The box's volume (3-D), or its area times the sensor's `thickness`
    /// (2-D), or its area alone (2-D without a thickness), m^d.
    pub volume: f64,
    /// The selection `of`.
    pub of: &'a [u32],
    /// The degrees of freedom of `of`: D per particle that moves and has a
    /// mass, less those the acting rigid bonds take (one per bond, shared
    /// equally between its moving ends).
    pub dof: f64,
    /// The selection `from`.
    pub from: &'a [u32],
    /// The selection `to`.
    pub to: &'a [u32],
}

impl Observed<'_> {
    /// Σ ½ m v² over `members`, J.
    #[inline]
    pub fn kinetic(&self, members: &[u32]) -> f64 {
        let p = &self.particles;
        members
            .iter()
            .map(|&i| {
                let (v, m) = (p.vel[i as usize], p.mass[i as usize]);
                0.5 * m * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
            })
            .sum()
    }

    /// Σ ½ m v² over every particle, J (frozen ones have v = 0).
    #[inline]
    pub fn kinetic_all(&self) -> f64 {
        let p = &self.particles;
        p.vel
            .iter()
            .zip(p.mass)
            .map(|(v, &m)| 0.5 * m * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]))
            .sum()
    }
}

/// A quantity a sensor records of many particles as one.
pub trait CollectiveQuantity {
    /// Keyword after `record`.
    const NAME: &'static str;
    /// Dimension of the value (of each component of a vector), in 3-D. A
    /// [`Operands::Box`] quantity in 2-D without a `thickness` is per area
    /// instead of per volume: this times a length.
    const DIMENSION: Dimension;
    /// One line for the reference: what is read.
    const DOC: &'static str;
    /// What it reads: its sensor's keys.
    const OPERANDS: Operands;
    /// Whether it reads the potential energies or the virial, which the
    /// engine then evaluates at the steps it samples.
    const EVALUATES: bool;
    /// Whether it reads the velocities as thermal motion (refused under the
    /// overdamped integrator, whose velocities are F/γ).
    const THERMAL: bool;
    /// [`super::V3`] for a vector quantity, `f64` for a scalar one.
    type Value: Value;
    /// The value of `o`, SI; `member` is the interaction read for
    /// [`Operands::Interactions`] (0 otherwise).
    fn read(o: &Observed<'_>, member: u32) -> Self::Value;
}

/// One registered collective quantity.
#[derive(Debug, Clone, Copy)]
pub struct Entry {
    /// Its keyword.
    pub name: &'static str,
    /// Its dimension (see [`CollectiveQuantity::DIMENSION`]).
    pub dimension: Dimension,
    /// Whether it is a vector (components apply).
    pub vector: bool,
    /// Its doc line.
    pub doc: &'static str,
    /// What it reads.
    pub operands: Operands,
    /// Whether it needs the energies and the virial.
    pub evaluates: bool,
    /// Whether it reads velocities as thermal motion.
    pub thermal: bool,
    /// The quantity itself.
    pub quantity: Collective,
}

/// Generate [`Collective`], its registry and its statically dispatched
/// read from one list of `Variant(file::Type)` lines; each line also
/// declares the module `file`.
macro_rules! collective {
    ($($Var:ident($file:ident::$Ty:ident)),* $(,)?) => {
        $(pub mod $file;)*
        $(pub use $file::$Ty;)*

        /// The registry of collective sensor quantities: `record NAME`.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
        #[serde(rename_all = "snake_case")]
        pub enum Collective {
            $(
                #[doc = concat!("`", stringify!($file), "`: see [`", stringify!($Ty), "`].")]
                $Var
            ),*
        }

        impl Collective {
            /// Every registered quantity, in registration order.
            pub const REGISTRY: &'static [Entry] = &[$(
                Entry {
                    name: <$Ty as CollectiveQuantity>::NAME,
                    dimension: <$Ty as CollectiveQuantity>::DIMENSION,
                    vector: <<$Ty as CollectiveQuantity>::Value as Value>::VECTOR,
                    doc: <$Ty as CollectiveQuantity>::DOC,
                    operands: <$Ty as CollectiveQuantity>::OPERANDS,
                    evaluates: <$Ty as CollectiveQuantity>::EVALUATES,
                    thermal: <$Ty as CollectiveQuantity>::THERMAL,
                    quantity: Collective::$Var,
                }
            ),*];

            /// The value of `o`, SI (`member`: see
            /// [`CollectiveQuantity::read`]).
            #[inline]
            pub fn read(self, o: &Observed<'_>, member: u32) -> Reading {
                match self {
                    $(Collective::$Var => <$Ty as CollectiveQuantity>::read(o, member).reading()),*
                }
            }
        }
    };
}

collective! {
    PotentialEnergy(potential_energy::PotentialEnergy),
    TotalEnergy(total_energy::TotalEnergy),
    KineticTemperature(kinetic_temperature::KineticTemperature),
    Pressure(pressure::Pressure),
    Distance(distance::Distance),
}

impl Collective {
    /// The quantity called `name`.
    pub fn find(name: &str) -> Option<Collective> {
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

    /// Its dimension in a scene of `dim` dimensions, with or without a
    /// `thickness` (see [`CollectiveQuantity::DIMENSION`]).
    pub fn dimension(self, dim: usize, thickness: bool) -> Dimension {
        let e = self.entry();
        if e.operands == Operands::Box && dim == 2 && !thickness {
            e.dimension.times(Dimension::LENGTH).unwrap_or(e.dimension)
        } else {
            e.dimension
        }
    }

    /// Whether it is a vector.
    #[inline]
    pub fn vector(self) -> bool {
        self.entry().vector
    }

    /// What it reads.
    #[inline]
    pub fn operands(self) -> Operands {
        self.entry().operands
    }

    /// Whether it needs the step's energies and virial.
    #[inline]
    pub fn evaluates(self) -> bool {
        self.entry().evaluates
    }
}

/// The centroid of `members` (not empty), m: the mean of their positions
/// unwrapped along the selection, each member taken on a periodic axis as
/// the minimum image of the member before it. So a selection that
/// straddles the boundary has its centroid where it is (not in the middle
/// of the box), and a chain in its order is unwrapped however long it is,
/// while consecutive members are less than half the box apart (any
/// selection less than half the box across is). The result may lie
/// outside the box.
pub fn centroid(p: &Particles<'_>, members: &[u32]) -> super::V3 {
    let Some(&first) = members.first() else {
        return [f64::NAN; 3];
    };
    let x0 = p.pos[first as usize];
    // `at`: the unwrapped offset of the previous member from x0.
    let (mut acc, mut at, mut prev) = ([0.0; 3], [0.0; 3], x0);
    for &i in members {
        let x = p.pos[i as usize];
        let step = fold(sub3(x, prev), p.period);
        for c in 0..3 {
            at[c] += step[c];
            acc[c] += at[c];
        }
        prev = x;
    }
    let n = members.len() as f64;
    [x0[0] + acc[0] / n, x0[1] + acc[1] / n, x0[2] + acc[2] / n]
}

fn sub3(a: super::V3, b: super::V3) -> super::V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// `d` as the minimum image on each periodic axis (period > 0), by
/// rounding: correct however many periods `d` spans.
pub fn fold(mut d: super::V3, period: super::V3) -> super::V3 {
    for (dk, &l) in d.iter_mut().zip(&period) {
        if l > 0.0 {
            *dk -= l * (*dk / l).round();
        }
    }
    d
}

#[cfg(test)]
mod tests {
    //! Every registered collective quantity, tested by being registered,
    //! and each against a frame computed by hand.
    use super::*;
    use crate::potentials::vector::V3;

    struct Arrays {
        pos: Vec<V3>,
        vel: Vec<V3>,
        zero: Vec<V3>,
        mass: Vec<f64>,
        energy: Vec<f64>,
        period: V3,
    }

    impl Arrays {
        fn new() -> Arrays {
            Arrays {
                pos: vec![[1e-6, -2e-6, 0.0], [9e-6, 0.0, 0.0], [-9e-6, 4e-6, 0.0]],
                vel: vec![[3e-3, 4e-3, 0.0], [0.0, -1e-3, 0.0], [2e-3, -2e-3, 0.0]],
                zero: vec![[0.0; 3]; 3],
                mass: vec![2e-12, 1e-12, 4e-12],
                energy: vec![1e-18, 0.0, -3e-19],
                period: [20e-6, 0.0, 0.0],
            }
        }

        fn observed<'a>(&'a self, of: &'a [u32], from: &'a [u32], to: &'a [u32]) -> Observed<'a> {
            Observed {
                particles: Particles {
                    pos: &self.pos,
                    vel: &self.vel,
                    force: &self.zero,
                    tether_force: &self.zero,
                    mass: &self.mass,
                    pos0: &self.pos,
                    period: self.period,
                },
                dim: 2,
                energy: &self.energy,
                virial: -2e-18,
                volume: 400e-12,
                of,
                dof: 5.0,
                from,
                to,
            }
        }
    }

    #[test]
    fn the_registry_is_consistent_with_the_enum() {
        for (k, e) in Collective::REGISTRY.iter().enumerate() {
            assert_eq!(e.quantity as usize, k, "{}: registry order", e.name);
            assert_eq!(Collective::find(e.name), Some(e.quantity));
            assert_eq!(e.quantity.name(), e.name);
            assert_eq!(e.quantity.vector(), e.vector);
            assert!(!e.doc.is_empty() && !e.doc.ends_with('.'), "{}", e.name);
            assert!(
                super::super::Quantity::find(e.name).is_none(),
                "{} is also a per-particle quantity",
                e.name
            );
            let json = serde_json::to_string(&e.quantity).expect("serialises");
            assert_eq!(json, format!("\"{}\"", e.name));
            let back: Collective = serde_json::from_str(&json).expect("deserialises");
            assert_eq!(back, e.quantity);
            let [.., amount] = e.dimension.0;
            assert_eq!(amount, 0, "{}", e.name);
        }
    }

    #[test]
    fn each_reads_what_it_says() {
        let a = Arrays::new();
        let (all, first, last) = ([0, 1, 2], [0], [2]);
        let o = a.observed(&all, &first, &last);
        // ½ m v²: 2.5e-17, 5e-19, 1.6e-17 J.
        let ke = 2.5e-17 + 5e-19 + 1.6e-17;
        let read = |q: Collective, k: u32| q.read(&o, k);
        assert_eq!(
            read(Collective::PotentialEnergy, 2),
            Reading::Scalar(-3e-19)
        );
        let total = read(Collective::TotalEnergy, 0).scalar();
        assert!((total - (ke + 1e-18 - 3e-19)).abs() < 1e-30, "{total:e}");
        // 2 K / (dof k_B), dof 5.
        let t = read(Collective::KineticTemperature, 0).scalar();
        let want = 2.0 * ke / (5.0 * crate::units::BOLTZMANN);
        assert!((t - want).abs() < 1e-12 * want, "{t}");
        // (2 K + W) / (d V).
        let p = read(Collective::Pressure, 0).scalar();
        let want = (2.0 * ke - 2e-18) / (2.0 * 400e-12);
        assert!((p - want).abs() < 1e-12 * want.abs(), "{p:e}");
        // From particle 0 at x = 1 um to particle 2 at −9 um: −10 um in a
        // 20 um periodic box is either way; the image is +10 um … exactly
        // half: the rounding picks one; y does not wrap.
        let d = read(Collective::Distance, 0).vector();
        assert!((d[0].abs() - 10e-6).abs() < 1e-18, "{d:?}");
        assert!((d[1] - 6e-6).abs() < 1e-18, "{d:?}");
    }

    #[test]
    fn a_centroid_straddling_a_periodic_boundary_stays_where_it_is() {
        let mut a = Arrays::new();
        // Two particles at x = 9 um and x = −9 um in a 20 um box (−10 to
        // 10 um): 2 um apart across the boundary, centroid at ±10 um.
        a.pos[0] = [9e-6, 0.0, 0.0];
        a.pos[2] = [-9e-6, 0.0, 0.0];
        let o = a.observed(&[], &[], &[]);
        let c = centroid(&o.particles, &[0, 2]);
        assert!((c[0] - 10e-6).abs() < 1e-18, "{c:?}");
        // A chain longer than half the box, in its order: 0, 6, 12, 18 um
        // wrapped into −10 .. 10 um; its centroid is at 9 um.
        a.pos = vec![
            [0.0; 3],
            [6e-6, 0.0, 0.0],
            [-8e-6, 0.0, 0.0],
            [-2e-6, 0.0, 0.0],
        ];
        a.vel = vec![[0.0; 3]; 4];
        a.mass = vec![1.0; 4];
        a.zero = vec![[0.0; 3]; 4];
        let o = a.observed(&[], &[], &[]);
        let c = centroid(&o.particles, &[0, 1, 2, 3]);
        assert!((c[0] - 9e-6).abs() < 1e-18, "{c:?}");
        // A vector folded to within half a box, however many periods off.
        let d = fold([25e-6, 3e-6, 0.0], a.period);
        assert!((d[0] - 5e-6).abs() < 1e-18 && d[1] == 3e-6, "{d:?}");
    }
}
