//! Particle methods: pair kernels that are not central forces. SPH, DEM
//! contacts and heat conduction read velocities, radii and particle
//! properties, and add forces, torques and property rates.
//!
//! A method is declared here like any potential (its keyword, formula and
//! parameters, one file each, one line in the list below) and evaluated by
//! its kernel in `engine/methods/`, which needs the neighbour list and the
//! state. Its [`Meta`] says what the model binds for it: the properties
//! every particle it acts on must carry, whether it reads radii, and how it
//! treats frozen particles. A keyword may have several forms (the lattice
//! and SPH forms of `conduction`); a key of the form selects it.

use serde::{Deserialize, Serialize};

use super::{family, Potential};
use crate::units::Dimension;

/// A property a method reads from every particle it acts on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Column {
    /// Property name (`density`).
    pub name: &'static str,
    /// Its dimension.
    pub dimension: Dimension,
    /// A value with its unit, for the "declare `density = …`" hint.
    pub example: &'static str,
}

/// The density, kg/m³.
pub const DENSITY: Column = Column {
    name: "density",
    dimension: Dimension::DENSITY,
    example: "1000 kg/m^3",
};
/// The temperature, K.
pub const TEMPERATURE: Column = Column {
    name: "temperature",
    dimension: Dimension::TEMPERATURE,
    example: "300 K",
};
/// The specific heat, J/(kg·K).
pub const SPECIFIC_HEAT: Column = Column {
    name: "specific_heat",
    dimension: Dimension::SPECIFIC_HEAT,
    example: "4186 J/kg/K",
};

/// Which frozen particles a method sees.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Frozen {
    /// Only as the partners of mobile particles: a frozen particle's own
    /// row is not evaluated (a DEM wall pushes grains but feels nothing).
    Skipped,
    /// Their rows (a frozen particle with its mobile partners): SPH
    /// boundary particles evolve their density.
    Rows,
    /// Their rows and the pairs of two frozen particles: heat flows in a
    /// frozen solid too.
    Pairs,
}

/// What the model binds for a method, beyond its parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Meta {
    /// The key whose presence selects this form of a keyword that has
    /// several (`conductivity` for the SPH form of `conduction`); `None`
    /// for the keyword's default form.
    pub selected_by: Option<&'static str>,
    /// The form's name, in diagnostics (`the SPH form`).
    pub form: &'static str,
    /// Properties read, in the order their columns reach the kernel.
    pub columns: &'static [Column],
    /// The property it makes evolve (by its rates), a name in `columns`.
    pub evolves: Option<&'static str>,
    /// Whether it reads the particles' radii (its reach is the largest
    /// R_i + R_j of its pairs).
    pub radius: bool,
    /// Which frozen particles it sees.
    pub frozen: Frozen,
}

/// A particle method.
pub trait PairMethod: Potential {
    /// What the model binds for it.
    const META: Meta;
    /// Range from its parameters, m; 0 for a method whose reach comes from
    /// the radii ([`Meta::radius`]).
    fn cutoff(&self) -> f64;
    /// Whether it turns the particles it touches (a torque).
    fn rotates(&self) -> bool {
        false
    }
}

/// The smoothing kernels of SPH, as the `kernel` key names them.
pub const SMOOTHING: &[&str] = &["wendland", "cubic"];

/// Smoothing kernels of SPH. Both have compact support 2h.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SmoothingKernel {
    /// Wendland C2 (quintic).
    Wendland,
    /// Cubic B-spline (M4).
    Cubic,
}

impl SmoothingKernel {
    /// The kernel of index `k` in [`SMOOTHING`] (a `Range::Keyword` value).
    pub fn from_index(k: f64) -> SmoothingKernel {
        if k == 1.0 {
            SmoothingKernel::Cubic
        } else {
            SmoothingKernel::Wendland
        }
    }

    /// Its index in [`SMOOTHING`].
    pub fn index(&self) -> f64 {
        match self {
            SmoothingKernel::Wendland => 0.0,
            SmoothingKernel::Cubic => 1.0,
        }
    }

    /// Support radius for smoothing length `h`, m.
    pub fn support(&self, h: f64) -> f64 {
        2.0 * h
    }
}

/// Generate the family with [`family!`] and, beside its registry, the
/// table of each entry's [`Meta`], in the same order.
macro_rules! methods {
    ($(#[$meta:meta])* pub enum $Enum:ident: $Trait:ident
        { $($Var:ident($file:ident::$Ty:ident)),* $(,)? }
        forward $forward:tt
    ) => {
        family! {
            $(#[$meta])*
            pub enum $Enum: $Trait { $($Var($file::$Ty)),* }
            forward $forward
        }
        impl $Enum {
            /// Each registry entry's [`Meta`], in registry order.
            pub const META: &'static [Meta] = &[$(<$Ty as PairMethod>::META),*];

            /// What the model binds for the method held.
            pub fn meta(&self) -> &'static Meta {
                let variant = match self {
                    $($Enum::$Var(_) => stringify!($Var)),*
                };
                let k = Self::REGISTRY
                    .iter()
                    .position(|e| e.variant == variant)
                    .expect("every variant is registered");
                &Self::META[k]
            }
        }
    };
}

methods! {
    /// The registry of particle methods: `pair NAME` for a non-central
    /// kernel.
    pub enum Method: PairMethod {
        Sph(sph::Sph),
        Dem(dem::Dem),
        Conduction(conduction::Conduction),
        SphConduction(sph_conduction::SphConduction),
    }
    forward {
        fn cutoff(&self) -> f64;
        fn rotates(&self) -> bool;
    }
}

impl Method {
    /// The entries of keyword `name`, with their metas, in registry order.
    pub fn forms(
        name: &str,
    ) -> impl Iterator<Item = (&'static super::Entry<Method>, &'static Meta)> + '_ {
        Method::REGISTRY
            .iter()
            .zip(Method::META)
            .filter(move |(e, _)| e.name == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::potentials::Values;

    #[test]
    fn every_method_builds_from_its_own_values_and_has_a_range() {
        for (e, meta) in Method::REGISTRY.iter().zip(Method::META) {
            let examples = (e.examples)();
            assert!(!examples.is_empty(), "{} has no example", e.name);
            for m in examples {
                let values = m.values();
                let v = Values::from_flat(e.params, &values);
                let built = (e.build)(&v).expect("builds from its own values");
                assert_eq!(built, m, "{}", e.name);
                assert!(
                    m.cutoff() > 0.0 || meta.radius,
                    "{}: a range or radii",
                    e.name
                );
                if let Some(p) = meta.evolves {
                    assert!(meta.columns.iter().any(|c| c.name == p), "{}", e.name);
                }
            }
        }
    }

    #[test]
    fn forms_of_one_keyword_are_told_apart_by_one_key_each() {
        for (e, _) in Method::REGISTRY.iter().zip(Method::META) {
            let forms: Vec<_> = Method::forms(e.name).collect();
            let defaults = forms
                .iter()
                .filter(|(_, m)| m.selected_by.is_none())
                .count();
            assert_eq!(defaults, 1, "`{}` has one default form", e.name);
            for (f, m) in &forms {
                if let Some(k) = m.selected_by {
                    assert!(f.params.iter().any(|p| p.key == k), "{}: {k}", f.name);
                }
            }
        }
    }
}
