//! The coefficient writers: a dmp potential as a LAMMPS style and its
//! coefficients.

use crate::interop::lammps::num;
use crate::potentials::angle::Angle;
use crate::potentials::bond::Bond;
use crate::potentials::dihedral::Dihedral;
use crate::potentials::pair::Pair;

/// A pair potential as a LAMMPS pair style: (style, its global arguments,
/// the coefficients of a `pair_coeff`, whether its energy needs
/// `pair_modify shift yes` to be dmp's).
pub(super) fn pair_coeffs(p: &Pair) -> (&'static str, String, String, bool) {
    let rc = p.cutoff();
    match p {
        Pair::Soft(s) => ("soft", num(rc), format!("{} {}", num(s.a), num(rc)), false),
        Pair::Lj(l) => (
            "lj/cut",
            num(rc),
            format!("{} {} {}", num(l.epsilon), num(l.sigma), num(rc)),
            true,
        ),
        Pair::Wca(w) => (
            "lj/cut",
            num(rc),
            format!("{} {} {}", num(w.epsilon), num(w.sigma), num(rc)),
            true,
        ),
        Pair::Morse(m) => (
            "morse",
            num(rc),
            format!("{} {} {} {}", num(m.d0), num(m.alpha), num(m.r0), num(rc)),
            true,
        ),
        Pair::Yukawa(y) => (
            "yukawa",
            format!("{} {}", num(y.kappa), num(rc)),
            format!("{} {}", num(y.a), num(rc)),
            true,
        ),
        Pair::Gauss(g) => (
            "gauss",
            num(rc),
            format!(
                "{} {} {}",
                num(-g.a),
                num(1.0 / (2.0 * g.sigma * g.sigma)),
                num(rc)
            ),
            true,
        ),
    }
}

/// A zero-strength `pair_coeff` of a plain style, for a type pair no
/// kernel joins (LAMMPS wants every pair set; the pair is also excluded).
pub(super) fn zero_coeffs(p: &Pair) -> String {
    let rc = num(p.cutoff());
    match p {
        Pair::Soft(_) | Pair::Yukawa(_) => format!("0 {rc}"),
        Pair::Lj(l) => format!("0 {} {rc}", num(l.sigma)),
        Pair::Wca(w) => format!("0 {} {rc}", num(w.sigma)),
        Pair::Morse(m) => format!("0 {} {} {rc}", num(m.alpha), num(m.r0)),
        Pair::Gauss(g) => format!("0 {} {rc}", num(1.0 / (2.0 * g.sigma * g.sigma))),
    }
}

/// A bond potential as a LAMMPS bond style and coefficients.
pub(super) fn bond_coeffs(b: &Bond) -> (&'static str, String) {
    match b {
        Bond::Harmonic(h) => ("harmonic", format!("{} {}", num(0.5 * h.k), num(h.r0))),
        Bond::Fene(f) => (
            "fene",
            format!(
                "{} {} {} {}",
                num(f.k),
                num(f.r0),
                num(f.epsilon),
                num(f.sigma)
            ),
        ),
    }
}

/// The whole number of degrees `x` rad is, if it is one (to 1e-9 deg).
fn whole_degrees(x: f64) -> Option<i64> {
    let d = x.to_degrees();
    let r = d.round();
    ((d - r).abs() < 1e-9).then_some(r as i64)
}

/// Why LAMMPS cannot run a potential: the refusal's message and help.
pub(super) type Unsupported = (&'static str, &'static str);

/// An angle potential as a LAMMPS angle style and coefficients (K = k/2,
/// θ0 in degrees).
pub(super) fn angle_coeffs(a: &Angle) -> Result<(&'static str, String), Unsupported> {
    match a {
        Angle::Harmonic(h) => Ok((
            "harmonic",
            format!("{} {}", num(0.5 * h.k), num(h.theta0.to_degrees())),
        )),
        Angle::Cosine(c) => {
            if (c.theta0 - std::f64::consts::PI).abs() > 1e-12 {
                return Err((
                    "`angle cosine` with θ0 other than 180°",
                    "LAMMPS's `angle_style cosine` is K (1 + cos θ), θ0 = 180°; `cosine/shift` is in the EXTRA-MOLECULE package, which Debian's LAMMPS lacks",
                ));
            }
            Ok(("cosine", num(c.k)))
        }
    }
}

/// A dihedral potential as a LAMMPS dihedral style and coefficients.
pub(super) fn dihedral_coeffs(d: &Dihedral) -> Result<(&'static str, String), Unsupported> {
    match d {
        Dihedral::Cosine(c) => match whole_degrees(c.phi0) {
            Some(deg) if deg == 0 || deg.abs() == 180 => Ok((
                "charmm",
                format!("{} {} {} 0.0", num(c.k), c.n as i64, deg.abs()),
            )),
            _ => Err((
                "`dihedral cosine` with a phase other than 0° or 180°",
                "LAMMPS's `dihedral_style charmm` takes a whole number of degrees and measures the torsion with its own sign; dmp exports φ0 = 0° and 180° only",
            )),
        },
        Dihedral::Harmonic(_) => Err((
            "`dihedral harmonic`, ½ k (φ − φ0)²",
            "LAMMPS's `dihedral_style quadratic` is in the EXTRA-MOLECULE package, which Debian's LAMMPS lacks",
        )),
    }
}
