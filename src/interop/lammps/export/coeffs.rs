//! The coefficient writers: a dmp potential as a LAMMPS style and its
//! coefficients.

use crate::interop::lammps::num;
use crate::potentials::bond::Bond;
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
pub(super) fn whole_degrees(x: f64) -> Option<i64> {
    let d = x.to_degrees();
    let r = d.round();
    ((d - r).abs() < 1e-9).then_some(r as i64)
}
