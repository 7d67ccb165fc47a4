//! LAMMPS unit systems (`units STYLE`) and their factors to SI.
//!
//! Every quantity a LAMMPS input gives is a number in the style's units; a
//! [`Units`] holds the SI value of one unit of each kind dmp reads (mass,
//! length, time, energy, charge, temperature), and derives the others as
//! LAMMPS defines them (force = energy/length, velocity = length/time, a
//! damping = force/velocity, a spring constant = force/length). Angles are
//! in degrees in every style. The factors are CODATA 2018 exact values
//! where LAMMPS's own are (k_B, e, N_A).

/// Avogadro's constant, 1/mol.
const N_A: f64 = 6.02214076e23;
/// The elementary charge, C.
const E: f64 = 1.602176634e-19;
/// Boltzmann's constant, J/K.
pub const K_B: f64 = 1.380649e-23;
/// The atomic mass unit (g/mol per particle), kg.
const AMU: f64 = 1e-3 / N_A;

/// The SI value of one unit of each kind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Units {
    /// The style's name (`si`, `real`, `lj`, …).
    pub name: &'static str,
    /// Mass, kg.
    pub mass: f64,
    /// Length, m.
    pub length: f64,
    /// Time, s.
    pub time: f64,
    /// Energy, J.
    pub energy: f64,
    /// Charge, C.
    pub charge: f64,
    /// Temperature, K (1 except in `lj`, where T* = k_B T / ε).
    pub temperature: f64,
    /// LAMMPS's default `timestep` in this style, in its time unit.
    pub default_timestep: f64,
    /// LAMMPS's default neighbour skin in this style, in its length unit.
    pub default_skin: f64,
}

/// The scales of `units lj`: σ (m), ε (J) and the mass m (kg); τ = σ √(m/ε).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LjScale {
    /// Length σ, m.
    pub sigma: f64,
    /// Energy ε, J.
    pub epsilon: f64,
    /// Mass, kg.
    pub mass: f64,
}

impl Units {
    /// The unit style `name`; `lj` needs its scales. `None` for a style dmp
    /// does not know (or `lj` without scales: the caller says why).
    pub fn of(name: &str, lj: Option<LjScale>) -> Option<Units> {
        let u = |name, mass, length, time, energy, charge, dt, skin| Units {
            name,
            mass,
            length,
            time,
            energy,
            charge,
            temperature: 1.0,
            default_timestep: dt,
            default_skin: skin,
        };
        Some(match name {
            "si" => u("si", 1.0, 1.0, 1.0, 1.0, 1.0, 1e-8, 0.001),
            "cgs" => u("cgs", 1e-3, 1e-2, 1.0, 1e-7, 3.33564e-10, 1e-8, 0.1),
            "real" => u("real", AMU, 1e-10, 1e-15, 4184.0 / N_A, E, 1.0, 2.0),
            "metal" => u("metal", AMU, 1e-10, 1e-12, E, E, 0.001, 2.0),
            "electron" => u(
                "electron",
                AMU,
                5.29177210903e-11,
                1e-15,
                4.3597447222071e-18,
                E,
                0.001,
                2.0,
            ),
            "micro" => u("micro", 1e-15, 1e-6, 1e-6, 1e-15, 1e-12, 2.0, 0.1),
            "nano" => u("nano", 1e-21, 1e-9, 1e-9, 1e-21, E, 0.00045, 0.1),
            "lj" => {
                let s = lj?;
                Units {
                    name: "lj",
                    mass: s.mass,
                    length: s.sigma,
                    time: s.sigma * (s.mass / s.epsilon).sqrt(),
                    energy: s.epsilon,
                    // q* = q / √(4π ε0 σ ε)
                    charge: (4.0 * std::f64::consts::PI * 8.8541878128e-12 * s.sigma * s.epsilon)
                        .sqrt(),
                    temperature: s.epsilon / K_B,
                    default_timestep: 0.005,
                    default_skin: 0.3,
                }
            }
            _ => return None,
        })
    }

    /// A length `x` in this style's unit, in m: divided by the exact
    /// power of ten when the unit is one (Å = 1/1e10 m), so that `3.5` Å is
    /// the `f64` nearest 3.5e-10 m.
    pub fn len(&self, x: f64) -> f64 {
        to_si(x, self.length)
    }

    /// A time `x` in this style's unit, in s (as [`Self::len`]).
    pub fn dur(&self, x: f64) -> f64 {
        to_si(x, self.time)
    }

    /// Velocity, m/s.
    pub fn velocity(&self) -> f64 {
        self.length / self.time
    }

    /// Force, N (energy per length).
    pub fn force(&self) -> f64 {
        self.energy / self.length
    }

    /// A spring constant, N/m (force per length).
    pub fn stiffness(&self) -> f64 {
        self.force() / self.length
    }

    /// A damping coefficient, kg/s (force per velocity).
    pub fn damping(&self) -> f64 {
        self.force() / self.velocity()
    }

    /// An inverse length, 1/m.
    pub fn inverse_length(&self) -> f64 {
        1.0 / self.length
    }
}

/// `x` units of `factor` SI each: `x / 10^n` when `factor` is 10^−n (exact
/// in binary up to 10^22, so the quotient is correctly rounded), else
/// `x · factor`.
fn to_si(x: f64, factor: f64) -> f64 {
    let inv = 1.0 / factor;
    if factor < 1.0 && inv == inv.round() && inv <= 1e22 && inv.log10().fract() == 0.0 {
        x / inv
    } else {
        x * factor
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lengths_in_angstrom_are_correctly_rounded() {
        let real = Units::of("real", None).unwrap();
        assert_eq!(real.len(3.5), 3.5e-10);
        assert_eq!(real.len(1.12246), 1.12246e-10);
        assert_eq!(real.dur(2.0), 2e-15);
        assert_eq!(Units::of("si", None).unwrap().len(2e-6), 2e-6);
    }

    #[test]
    fn real_and_metal_give_the_textbook_factors() {
        let real = Units::of("real", None).unwrap();
        // 1 kcal/mol = 6.9477e-21 J; 1 kcal/mol/Å = 69.477 pN.
        assert!((real.energy - 6.947695e-21).abs() < 1e-26);
        assert!((real.force() - 6.947695e-11).abs() < 1e-16);
        let metal = Units::of("metal", None).unwrap();
        // 1 eV/Å² = 16.02 N/m; 1 Å/ps = 100 m/s.
        assert!((metal.stiffness() - 16.02176634).abs() < 1e-8);
        assert!((metal.velocity() - 100.0).abs() < 1e-12);
        let micro = Units::of("micro", None).unwrap();
        // picogram µm/µs² = 1 nN.
        assert!((micro.force() - 1e-9).abs() < 1e-24);
        assert!(Units::of("lj", None).is_none());
        let lj = Units::of(
            "lj",
            Some(LjScale {
                sigma: 1e-6,
                epsilon: 4e-21,
                mass: 1e-15,
            }),
        )
        .unwrap();
        assert!((lj.time - 1e-6 * (1e-15f64 / 4e-21).sqrt()).abs() < 1e-18);
        assert!((lj.temperature * 1.0 - 4e-21 / K_B).abs() < 1e-9);
    }
}
