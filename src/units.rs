//! Physical dimensions and units.
//!
//! Every quantity in a scene is stored as an `f64` in SI base units together
//! with its [`Dimension`]: the exponents of metre, kilogram, second, ampere,
//! kelvin and mole. Angles are dimensionless (radians); `deg` is π/180.
//! Amount of substance is a dimension of its own: `kcal/mol` is a molar
//! energy (J/mol), which Avogadro's constant `N_A` (1/mol) turns into the
//! energy of one particle, `1 kcal/mol / N_A`. The Celsius scale is an
//! offset, not a factor, so it is refused ([`offset_scale`]).

use std::fmt;

use serde::{Deserialize, Serialize};

/// Exponents of the SI base units `[m, kg, s, A, K, mol]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub struct Dimension(pub [i8; 6]);

const SYMBOLS: [&str; 6] = ["m", "kg", "s", "A", "K", "mol"];

#[allow(missing_docs)]
impl Dimension {
    pub const NONE: Dimension = Dimension([0, 0, 0, 0, 0, 0]);
    pub const LENGTH: Dimension = Dimension([1, 0, 0, 0, 0, 0]);
    pub const MASS: Dimension = Dimension([0, 1, 0, 0, 0, 0]);
    pub const TIME: Dimension = Dimension([0, 0, 1, 0, 0, 0]);
    pub const CURRENT: Dimension = Dimension([0, 0, 0, 1, 0, 0]);
    pub const TEMPERATURE: Dimension = Dimension([0, 0, 0, 0, 1, 0]);
    pub const AMOUNT: Dimension = Dimension([0, 0, 0, 0, 0, 1]);
    pub const FREQUENCY: Dimension = Dimension([0, 0, -1, 0, 0, 0]);
    pub const VELOCITY: Dimension = Dimension([1, 0, -1, 0, 0, 0]);
    pub const ACCELERATION: Dimension = Dimension([1, 0, -2, 0, 0, 0]);
    pub const FORCE: Dimension = Dimension([1, 1, -2, 0, 0, 0]);
    pub const ENERGY: Dimension = Dimension([2, 1, -2, 0, 0, 0]);
    pub const POWER: Dimension = Dimension([2, 1, -3, 0, 0, 0]);
    pub const PRESSURE: Dimension = Dimension([-1, 1, -2, 0, 0, 0]);
    pub const VISCOSITY: Dimension = Dimension([-1, 1, -1, 0, 0, 0]);
    pub const STIFFNESS: Dimension = Dimension([0, 1, -2, 0, 0, 0]);
    pub const DAMPING: Dimension = Dimension([0, 1, -1, 0, 0, 0]);
    pub const DENSITY: Dimension = Dimension([-3, 1, 0, 0, 0, 0]);
    /// J·m: the strength of a Coulomb-like potential A/r.
    pub const ENERGY_LENGTH: Dimension = Dimension([3, 1, -2, 0, 0, 0]);
    /// 1/m.
    pub const INVERSE_LENGTH: Dimension = Dimension([-1, 0, 0, 0, 0, 0]);
    pub const AREA: Dimension = Dimension([2, 0, 0, 0, 0, 0]);
    pub const VOLUME: Dimension = Dimension([3, 0, 0, 0, 0, 0]);
    pub const HEAT_CAPACITY: Dimension = Dimension([2, 1, -2, 0, -1, 0]);
    pub const SPECIFIC_HEAT: Dimension = Dimension([2, 0, -2, 0, -1, 0]);
    pub const CONDUCTIVITY: Dimension = Dimension([1, 1, -3, 0, -1, 0]);
    pub const CONDUCTANCE: Dimension = Dimension([2, 1, -3, 0, -1, 0]);
    pub const DIFFUSIVITY: Dimension = Dimension([2, 0, -1, 0, 0, 0]);
    pub const KINEMATIC_VISCOSITY: Dimension = Dimension([2, 0, -1, 0, 0, 0]);
    pub const CHARGE: Dimension = Dimension([0, 0, 1, 1, 0, 0]);
    pub const VOLTAGE: Dimension = Dimension([2, 1, -3, -1, 0, 0]);
    /// J/mol: `kcal/mol`.
    pub const MOLAR_ENERGY: Dimension = Dimension([2, 1, -2, 0, 0, -1]);
    /// kg/mol: `g/mol`.
    pub const MOLAR_MASS: Dimension = Dimension([0, 1, 0, 0, 0, -1]);
    /// 1/mol: Avogadro's constant.
    pub const PER_AMOUNT: Dimension = Dimension([0, 0, 0, 0, 0, -1]);
}

impl Dimension {
    /// Product of two dimensions; `None` when an exponent overflows.
    pub fn times(self, o: Dimension) -> Option<Dimension> {
        let mut r = [0i8; 6];
        for (i, v) in r.iter_mut().enumerate() {
            *v = self.0[i].checked_add(o.0[i])?;
        }
        Some(Dimension(r))
    }

    /// Quotient of two dimensions; `None` when an exponent overflows.
    pub fn per(self, o: Dimension) -> Option<Dimension> {
        self.times(o.powi(-1)?)
    }

    /// Integer power; `None` when an exponent overflows.
    pub fn powi(self, n: i32) -> Option<Dimension> {
        let mut r = [0i8; 6];
        for (i, v) in r.iter_mut().enumerate() {
            let e = (self.0[i] as i32).checked_mul(n)?;
            *v = i8::try_from(e).ok()?;
        }
        Some(Dimension(r))
    }

    /// `n`-th root, when every exponent divides by `n`.
    pub fn root(self, n: i8) -> Option<Dimension> {
        let mut r = [0i8; 6];
        for (i, v) in r.iter_mut().enumerate() {
            if self.0[i] % n != 0 {
                return None;
            }
            *v = self.0[i] / n;
        }
        Some(Dimension(r))
    }

    /// Whether all exponents are zero.
    pub fn is_none(self) -> bool {
        self == Dimension::NONE
    }

    /// The conventional name of this dimension, if it has one.
    pub fn name(self) -> Option<&'static str> {
        NAMED
            .iter()
            .find(|(d, _, _)| *d == self)
            .map(|(_, n, _)| *n)
    }

    /// The SI unit this dimension is usually written in (`J`, `N/m`, …).
    pub fn unit(self) -> String {
        if let Some((_, _, u)) = NAMED.iter().find(|(d, _, _)| *d == self) {
            return (*u).to_string();
        }
        self.base_units()
    }

    /// The dimension in base units, e.g. `kg*m^2/s^2`.
    pub fn base_units(self) -> String {
        let mut num = Vec::new();
        let mut den = Vec::new();
        // kg first reads more naturally (kg*m/s^2).
        for &i in &[1usize, 0, 2, 3, 4, 5] {
            let e = self.0[i];
            let s = SYMBOLS[i];
            match e {
                0 => {}
                1 => num.push(s.to_string()),
                -1 => den.push(s.to_string()),
                e if e > 0 => num.push(format!("{s}^{e}")),
                e => den.push(format!("{s}^{}", -e)),
            }
        }
        match (num.is_empty(), den.is_empty()) {
            (true, true) => "1".to_string(),
            (false, true) => num.join("*"),
            (true, false) => format!("1/{}", den.join("/")),
            (false, false) => format!("{}/{}", num.join("*"), den.join("/")),
        }
    }
}

const NAMED: &[(Dimension, &str, &str)] = &[
    (Dimension::NONE, "dimensionless", "1"),
    (Dimension::LENGTH, "length", "m"),
    (Dimension::AREA, "area", "m^2"),
    (Dimension::VOLUME, "volume", "m^3"),
    (Dimension::MASS, "mass", "kg"),
    (Dimension::TIME, "time", "s"),
    (Dimension::CURRENT, "current", "A"),
    (Dimension::TEMPERATURE, "temperature", "K"),
    (Dimension::AMOUNT, "amount of substance", "mol"),
    (Dimension::FREQUENCY, "frequency", "Hz"),
    (Dimension::VELOCITY, "velocity", "m/s"),
    (Dimension::ACCELERATION, "acceleration", "m/s^2"),
    (Dimension::FORCE, "force", "N"),
    (Dimension::ENERGY, "energy", "J"),
    (Dimension::POWER, "power", "W"),
    (Dimension::PRESSURE, "pressure", "Pa"),
    (Dimension::VISCOSITY, "dynamic viscosity", "Pa*s"),
    (Dimension::STIFFNESS, "stiffness", "N/m"),
    (Dimension::DAMPING, "damping coefficient", "kg/s"),
    (Dimension::DENSITY, "density", "kg/m^3"),
    (Dimension::HEAT_CAPACITY, "heat capacity", "J/K"),
    (Dimension::SPECIFIC_HEAT, "specific heat", "J/(kg*K)"),
    (Dimension::CONDUCTIVITY, "thermal conductivity", "W/(m*K)"),
    (Dimension::CONDUCTANCE, "thermal conductance", "W/K"),
    (Dimension::DIFFUSIVITY, "diffusivity", "m^2/s"),
    (Dimension::CHARGE, "charge", "C"),
    (Dimension::VOLTAGE, "voltage", "V"),
    (Dimension::INVERSE_LENGTH, "inverse length", "1/m"),
    (Dimension::ENERGY_LENGTH, "energy times length", "J*m"),
    (Dimension::MOLAR_ENERGY, "molar energy", "J/mol"),
    (Dimension::MOLAR_MASS, "molar mass", "kg/mol"),
    (Dimension::PER_AMOUNT, "per amount of substance", "1/mol"),
];

impl fmt::Display for Dimension {
    /// `energy (J)`, or the base units for a dimension without a name.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.name() {
            Some("dimensionless") => f.write_str("dimensionless"),
            Some(n) => write!(f, "{n} ({})", self.unit()),
            None => f.write_str(&self.base_units()),
        }
    }
}

/// Six significant digits, without trailing zeros.
fn significant(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let s = format!("{:.5e}", x);
    let (mantissa, exp) = s.split_once('e').unwrap_or((&s, "0"));
    let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
    let exp: i32 = exp.parse().unwrap_or(0);
    if (-3..6).contains(&exp) {
        let v: f64 = format!("{mantissa}e{exp}").parse().unwrap_or(x);
        let t = format!("{v:.*}", (5 - exp).max(0) as usize);
        if t.contains('.') {
            t.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            t
        }
    } else {
        format!("{mantissa}e{exp}")
    }
}

/// A quantity in SI written for people: `30 um`, `2 fJ`, `0.01 N/m`.
/// Units with a symbol get an engineering prefix; others are plain SI.
pub fn format_quantity(x: f64, dim: Dimension) -> String {
    let unit = dim.unit();
    let prefixable = matches!(
        unit.as_str(),
        "m" | "s" | "J" | "N" | "W" | "Pa" | "Hz" | "K"
    );
    let (x, unit) = if dim == Dimension::MASS {
        (x * 1e3, "g".to_string())
    } else {
        (x, unit)
    };
    if unit == "1" {
        return significant(x);
    }
    if (prefixable || unit == "g") && x != 0.0 && x.is_finite() {
        let e = (x.abs().log10() / 3.0).floor() as i32 * 3;
        let e = e.clamp(-24, 24);
        let prefix = match e {
            24 => "Y",
            21 => "Z",
            18 => "E",
            15 => "P",
            12 => "T",
            9 => "G",
            6 => "M",
            3 => "k",
            0 => "",
            -3 => "m",
            -6 => "u",
            -9 => "n",
            -12 => "p",
            -15 => "f",
            -18 => "a",
            -21 => "z",
            _ => "y",
        };
        // Seconds and kelvin read better unprefixed upwards.
        if e > 0 && matches!(unit.as_str(), "s" | "K") {
            return format!("{} {unit}", significant(x));
        }
        return format!("{} {prefix}{unit}", significant(x / 10f64.powi(e)));
    }
    format!("{} {unit}", significant(x))
}

/// A unit: a factor to SI and a dimension.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    /// Value of one of this unit in SI base units.
    pub factor: f64,
    /// Its dimension.
    pub dim: Dimension,
}

const PREFIXES: &[(&str, f64)] = &[
    ("da", 1e1),
    ("Y", 1e24),
    ("Z", 1e21),
    ("E", 1e18),
    ("P", 1e15),
    ("T", 1e12),
    ("G", 1e9),
    ("M", 1e6),
    ("k", 1e3),
    ("h", 1e2),
    ("d", 1e-1),
    ("c", 1e-2),
    ("m", 1e-3),
    ("u", 1e-6),
    ("µ", 1e-6),
    ("μ", 1e-6),
    ("n", 1e-9),
    ("p", 1e-12),
    ("f", 1e-15),
    ("a", 1e-18),
    ("z", 1e-21),
    ("y", 1e-24),
];

/// The unified atomic mass unit (dalton), kg (CODATA 2018).
pub const DALTON: f64 = 1.660_539_066_60e-27;
/// The thermochemical calorie, J.
pub const CALORIE: f64 = 4.184;
/// The standard atmosphere, Pa.
pub const ATMOSPHERE: f64 = 101_325.0;
/// Boltzmann's constant, J/K (exact in the SI since 2019).
pub const BOLTZMANN: f64 = 1.380_649e-23;
/// Avogadro's constant, 1/mol (exact in the SI since 2019).
pub const AVOGADRO: f64 = 6.022_140_76e23;
/// 0 °C in kelvin: the offset of the Celsius scale.
pub const CELSIUS_ZERO: f64 = 273.15;

/// Units that take SI prefixes. Kept in step with `si_unit` in the grammar.
const SI_UNITS: &[(&str, f64, Dimension)] = &[
    ("mol", 1.0, Dimension::AMOUNT),
    ("Hz", 1.0, Dimension::FREQUENCY),
    ("Pa", 1.0, Dimension::PRESSURE),
    ("eV", 1.602_176_634e-19, Dimension::ENERGY),
    ("Da", DALTON, Dimension::MASS),
    ("bar", 1e5, Dimension::PRESSURE),
    ("cal", CALORIE, Dimension::ENERGY),
    ("g", 1e-3, Dimension::MASS),
    ("m", 1.0, Dimension::LENGTH),
    ("s", 1.0, Dimension::TIME),
    ("K", 1.0, Dimension::TEMPERATURE),
    ("N", 1.0, Dimension::FORCE),
    ("J", 1.0, Dimension::ENERGY),
    ("W", 1.0, Dimension::POWER),
    ("A", 1.0, Dimension::CURRENT),
    ("V", 1.0, Dimension::VOLTAGE),
    ("C", 1.0, Dimension::CHARGE),
    ("L", 1e-3, Dimension::VOLUME),
    // The poise, 0.1 Pa·s, for `cP` (1 mPa·s, water at 20 °C).
    ("P", 0.1, Dimension::VISCOSITY),
];

/// Units without prefixes. Kept in step with `plain_unit` in the grammar.
const PLAIN_UNITS: &[(&str, f64, Dimension)] = &[
    ("deg", std::f64::consts::PI / 180.0, Dimension::NONE),
    ("°", std::f64::consts::PI / 180.0, Dimension::NONE),
    ("rad", 1.0, Dimension::NONE),
    ("min", 60.0, Dimension::TIME),
    ("h", 3600.0, Dimension::TIME),
    ("%", 0.01, Dimension::NONE),
    ("u", DALTON, Dimension::MASS),
    ("atm", ATMOSPHERE, Dimension::PRESSURE),
    // The ångström, as the letter (U+00C5) and as the sign (U+212B).
    ("\u{c5}", 1e-10, Dimension::LENGTH),
    ("\u{212b}", 1e-10, Dimension::LENGTH),
];

/// The spellings of the Celsius scale, which the grammar reads so that it
/// can be refused with a reason.
const CELSIUS: &[&str] = &["degC", "°C", "℃"];

/// The Celsius spelling among the factors of `unit`, if any. The Celsius
/// scale is an offset (T/K = t/°C + 273.15), not a factor: `20 degC` (an
/// absolute temperature, 293.15 K) and a difference of 20 °C (20 K) would
/// need different factors, and a product such as `J/degC` has no offset at
/// all, so no factor can stand for it. Scenes write kelvin.
pub fn offset_scale(unit: &str) -> Option<&'static str> {
    unit.split(['*', '/', '·'])
        .map(|f| f.split_once('^').map_or(f, |(n, _)| n))
        .find_map(|name| CELSIUS.iter().find(|c| **c == name).copied())
}

fn atom(text: &str) -> Option<Unit> {
    let find = |table: &[(&str, f64, Dimension)], s: &str| {
        table
            .iter()
            .find(|(n, _, _)| *n == s)
            .map(|&(_, f, d)| Unit { factor: f, dim: d })
    };
    // Same order as the grammar: prefixed SI unit, bare SI unit, plain unit.
    for &(p, pf) in PREFIXES {
        if let Some(rest) = text.strip_prefix(p) {
            if let Some(u) = find(SI_UNITS, rest) {
                return Some(Unit {
                    factor: pf * u.factor,
                    dim: u.dim,
                });
            }
        }
    }
    find(SI_UNITS, text).or_else(|| find(PLAIN_UNITS, text))
}

/// Parse a unit as the grammar's `unit` rule admits it: factors joined by
/// `*`, `/` or `·`, each an atom with an optional integer exponent.
/// Division binds left to right: `J/kg/K` is J·kg⁻¹·K⁻¹.
pub fn parse_unit(text: &str) -> Result<Unit, String> {
    let mut factor = 1.0;
    let mut dim = Dimension::NONE;
    let mut divide = false;
    let mut rest = text;
    loop {
        let end = rest
            .char_indices()
            .find(|&(_, c)| c == '*' || c == '/' || c == '·')
            .map_or(rest.len(), |(i, _)| i);
        let (piece, tail) = rest.split_at(end);
        let (name, exp) = match piece.split_once('^') {
            Some((n, e)) => (
                n,
                e.parse::<i32>()
                    .map_err(|_| format!("bad exponent in `{piece}`"))?,
            ),
            None => (piece, 1),
        };
        if CELSIUS.contains(&name) {
            return Err(format!(
                "`{name}` is an offset scale, not a unit: write the temperature in K"
            ));
        }
        let u = atom(name).ok_or_else(|| format!("unknown unit `{name}`"))?;
        let exp = if divide { -exp } else { exp };
        let overflow = || format!("the exponent in `{piece}` is too large");
        factor *= u.factor.powi(exp);
        dim = dim
            .times(u.dim.powi(exp).ok_or_else(overflow)?)
            .ok_or_else(overflow)?;
        let mut chars = tail.chars();
        match chars.next() {
            None => break,
            Some(op) => {
                divide = op == '/';
                rest = chars.as_str();
            }
        }
    }
    Ok(Unit { factor, dim })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * a.abs().max(b.abs())
    }

    #[test]
    fn prefixes_and_compounds() {
        let u = parse_unit("um").unwrap();
        assert!(close(u.factor, 1e-6) && u.dim == Dimension::LENGTH);
        let u = parse_unit("µm").unwrap();
        assert!(close(u.factor, 1e-6));
        let u = parse_unit("N/m").unwrap();
        assert_eq!(u.dim, Dimension::STIFFNESS);
        let u = parse_unit("mPa*s").unwrap();
        assert!(close(u.factor, 1e-3) && u.dim == Dimension::VISCOSITY);
        let u = parse_unit("m/s^2").unwrap();
        assert_eq!(u.dim, Dimension::ACCELERATION);
        let u = parse_unit("kg*m^2/s^2").unwrap();
        assert_eq!(u.dim, Dimension::ENERGY);
        let u = parse_unit("ng").unwrap();
        assert!(close(u.factor, 1e-12) && u.dim == Dimension::MASS);
        let u = parse_unit("fJ").unwrap();
        assert!(close(u.factor, 1e-15) && u.dim == Dimension::ENERGY);
        let u = parse_unit("J/kg/K").unwrap();
        assert_eq!(u.dim, Dimension::SPECIFIC_HEAT);
    }

    #[test]
    fn ambiguous_atoms_read_as_the_grammar_reads_them() {
        // `min` is minutes, not milli-inch; `Pa` is pascal, not peta-annum;
        // `h` is an hour; `mm` is a millimetre.
        assert!(close(parse_unit("min").unwrap().factor, 60.0));
        assert_eq!(parse_unit("Pa").unwrap().dim, Dimension::PRESSURE);
        assert!(close(parse_unit("h").unwrap().factor, 3600.0));
        assert!(close(parse_unit("mm").unwrap().factor, 1e-3));
        assert!(close(parse_unit("ms").unwrap().factor, 1e-3));
        assert!(close(
            parse_unit("deg").unwrap().factor,
            std::f64::consts::PI / 180.0
        ));
        assert!(close(parse_unit("%").unwrap().factor, 0.01));
    }

    #[test]
    fn the_units_of_chemistry_and_of_other_codes() {
        let is = |text: &str, factor: f64, dim: Dimension| {
            let u = parse_unit(text).unwrap_or_else(|e| panic!("{text}: {e}"));
            assert!(close(u.factor, factor), "{text}: {:e}", u.factor);
            assert_eq!(u.dim, dim, "{text}");
        };
        is("u", 1.660_539_066_60e-27, Dimension::MASS);
        is("Da", 1.660_539_066_60e-27, Dimension::MASS);
        is("kDa", 1.660_539_066_60e-24, Dimension::MASS);
        is("\u{c5}", 1e-10, Dimension::LENGTH);
        is("\u{212b}", 1e-10, Dimension::LENGTH);
        is("\u{c5}/fs", 1e5, Dimension::VELOCITY);
        is("A", 1.0, Dimension::CURRENT);
        is("bar", 1e5, Dimension::PRESSURE);
        is("mbar", 100.0, Dimension::PRESSURE);
        is("atm", 101_325.0, Dimension::PRESSURE);
        is("cal", 4.184, Dimension::ENERGY);
        is("kcal", 4184.0, Dimension::ENERGY);
        is("kcal/mol", 4184.0, Dimension::MOLAR_ENERGY);
        is("g/mol", 1e-3, Dimension::MOLAR_MASS);
        is("mol", 1.0, Dimension::AMOUNT);
        is("cP", 1e-3, Dimension::VISCOSITY);
        is("P", 0.1, Dimension::VISCOSITY);
        // Still themselves: pascal, micrometre, hour, hectopascal, minute.
        is("Pa", 1.0, Dimension::PRESSURE);
        is("um", 1e-6, Dimension::LENGTH);
        is("h", 3600.0, Dimension::TIME);
        is("hPa", 100.0, Dimension::PRESSURE);
        is("min", 60.0, Dimension::TIME);
        // 1 kcal/mol per particle: 4184 J / 6.02214076e23 = 6.9477e-21 J.
        let per = parse_unit("kcal/mol").unwrap().factor / AVOGADRO;
        assert!((per - 6.947_695_457_055_374e-21).abs() < 1e-33, "{per:e}");
        assert_eq!(Dimension::MOLAR_ENERGY.to_string(), "molar energy (J/mol)");
    }

    #[test]
    fn celsius_is_an_offset_and_refused() {
        for text in ["degC", "°C", "℃", "J/degC", "degC^2"] {
            assert!(offset_scale(text).is_some(), "{text}");
            let e = parse_unit(text).expect_err(text);
            assert!(e.contains("offset scale"), "{text}: {e}");
        }
        assert_eq!(offset_scale("J/K"), None);
        assert_eq!(offset_scale("deg"), None);
    }

    #[test]
    fn display_names_the_dimension() {
        assert_eq!(Dimension::ENERGY.to_string(), "energy (J)");
        assert_eq!(Dimension::LENGTH.to_string(), "length (m)");
        let odd = Dimension([1, 1, 0, 0, 0, 0]);
        assert_eq!(odd.to_string(), "kg*m");
        assert_eq!(Dimension::NONE.to_string(), "dimensionless");
    }

    #[test]
    fn quantities_format_for_people() {
        assert_eq!(format_quantity(3e-5, Dimension::LENGTH), "30 um");
        assert_eq!(
            format_quantity(2.2000000000000002e-15, Dimension::ENERGY),
            "2.2 fJ"
        );
        assert_eq!(format_quantity(1e-11, Dimension::MASS), "10 ng");
        assert_eq!(format_quantity(0.01, Dimension::STIFFNESS), "0.01 N/m");
        assert_eq!(format_quantity(350.0, Dimension::TIME), "350 s");
        assert_eq!(format_quantity(0.5, Dimension::NONE), "0.5");
    }

    #[test]
    fn roots_need_even_exponents() {
        assert_eq!(Dimension::AREA.root(2), Some(Dimension::LENGTH));
        assert_eq!(Dimension::LENGTH.root(2), None);
    }
}
