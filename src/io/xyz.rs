//! Extended XYZ frames that ASE (`ase.io.read(path, index=":")`) and OVITO
//! read, in ASE's units.
//!
//! Every frame: the particle count, then a comment line of `key=value`
//! pairs, then one line per particle. The comment line holds
//! * `Lattice="ax ay az bx by bz cx cy cz"` and `Origin="x y z"` (Å) when
//!   any axis of the box is bounded: the box length along each bounded axis,
//!   a zero vector along an unbounded one and along the third axis of a 2-D
//!   scene (ASE reads a zero vector as "no cell along this axis"; OVITO then
//!   shows the particles' bounding box); ASE's cell starts at 0, the box at
//!   `Origin`;
//! * `pbc="T T F"`: `T` for a periodic axis, `F` otherwise (the third of a
//!   2-D scene is `F`);
//! * `Properties=species:S:1:pos:R:3:dmp_type:S:1:masses:R:1:momenta:R:3:velo:R:3:forces:R:3:image:I:3`
//!   and one real column per declared particle property;
//! * `Time` (fs), `Step`, and the units: `length_unit=Angstrom`,
//!   `time_unit=fs`, `velo_unit=Angstrom/fs`, `forces_unit=eV/Angstrom`,
//!   `masses_unit=amu`, `momenta_unit=amu*Angstrom/ASE_time`,
//!   `properties_unit=SI`, and `scene=NAME`.
//!
//! The columns: `species` is the type's name when that is an element
//! symbol (`Ar`), else `X` (ASE's "no element"); `pos`, the position in Å
//! (inside the box on a periodic axis); `dmp_type`, the scene's type name;
//! `masses` (amu) and `momenta` (amu·Å per ASE time unit Å·√(amu/eV) ≈
//! 10.18 fs), ASE's own columns, so that `atoms.get_masses()` and
//! `atoms.get_velocities()` are right in ASE's units (a neuron's mass is
//! 0, so ASE gives it no velocity); `velo`, the velocity in Å/fs (OVITO's
//! Velocity); `forces`, the total force in eV/Å (ASE's
//! `atoms.get_forces()`, OVITO's Force); `image`, the periodic image flags
//! (the unwrapped position is `pos + image * L`, [`super::images`]);
//! then the declared properties in SI, each named as declared (prefixed
//! `dmp_` where the name is one of these columns' or ASE's own).
//! Every number is written so that it reads back to the same `f64`.
//! ASE's units take CODATA 2014, as ASE does.

use std::io::{self, Write};

use crate::model::{Boundary, Model};

use super::frame::Frame;
use super::text::num;

/// Metres per ångström.
pub const ANGSTROM: f64 = 1e-10;
/// Seconds per femtosecond.
pub const FS: f64 = 1e-15;
/// The elementary charge (CODATA 2014, as ASE), C: joules per eV.
pub const EV: f64 = 1.602_176_620_8e-19;
/// The atomic mass unit (CODATA 2014, as ASE), kg.
pub const AMU: f64 = 1.660_539_040e-27;

/// ASE's unit of time, Å·√(amu/eV), s (≈ 10.18 fs).
pub fn ase_time() -> f64 {
    ANGSTROM * (AMU / EV).sqrt()
}

/// The element symbols, by atomic number from 1.
const ELEMENTS: [&str; 118] = [
    "H", "He", "Li", "Be", "B", "C", "N", "O", "F", "Ne", "Na", "Mg", "Al", "Si", "P", "S", "Cl",
    "Ar", "K", "Ca", "Sc", "Ti", "V", "Cr", "Mn", "Fe", "Co", "Ni", "Cu", "Zn", "Ga", "Ge", "As",
    "Se", "Br", "Kr", "Rb", "Sr", "Y", "Zr", "Nb", "Mo", "Tc", "Ru", "Rh", "Pd", "Ag", "Cd", "In",
    "Sn", "Sb", "Te", "I", "Xe", "Cs", "Ba", "La", "Ce", "Pr", "Nd", "Pm", "Sm", "Eu", "Gd", "Tb",
    "Dy", "Ho", "Er", "Tm", "Yb", "Lu", "Hf", "Ta", "W", "Re", "Os", "Ir", "Pt", "Au", "Hg", "Tl",
    "Pb", "Bi", "Po", "At", "Rn", "Fr", "Ra", "Ac", "Th", "Pa", "U", "Np", "Pu", "Am", "Cm", "Bk",
    "Cf", "Es", "Fm", "Md", "No", "Lr", "Rf", "Db", "Sg", "Bh", "Hs", "Mt", "Ds", "Rg", "Cn", "Nh",
    "Fl", "Mc", "Lv", "Ts", "Og",
];

/// The species column of a type: its name if that is an element symbol
/// (exactly, `Ar` but not `ar`), else `X`.
pub fn species(type_name: &str) -> &'static str {
    ELEMENTS
        .iter()
        .find(|e| **e == type_name)
        .copied()
        .unwrap_or("X")
}

/// Column names the xyz writes itself or that ASE reads in a way of its own.
const RESERVED: &[&str] = &[
    "species",
    "pos",
    "dmp_type",
    "masses",
    "momenta",
    "velo",
    "forces",
    "image",
    "Z",
    "charge",
    "charges",
    "numbers",
    "positions",
    "symbols",
    "move_mask",
    "energies",
    "magmoms",
    "id",
    "type",
    "element",
    "mass",
    "radius",
    "vel",
];

/// A property's column name: as declared, or `dmp_NAME` where it is one of
/// `reserved`.
pub fn column_name(name: &str, reserved: &[&str]) -> String {
    if reserved.iter().any(|r| r.eq_ignore_ascii_case(name)) {
        format!("dmp_{name}")
    } else {
        name.to_string()
    }
}

/// The extended XYZ writer of one run: what every frame shares, made once.
#[derive(Debug, Clone)]
pub struct Xyz {
    /// The comment line up to `Time=`.
    head: String,
    /// The comment line after the step number.
    tail: String,
    /// Species per type.
    species: Vec<&'static str>,
    /// Type names.
    types: Vec<String>,
    /// Box length per periodic axis, Å (0 elsewhere).
    period: [f64; 3],
}

impl Xyz {
    /// The writer for runs of `model`.
    pub fn new(model: &Model) -> Xyz {
        let scene = &model.scene;
        let axes = &scene.axes;
        let finite = |k: usize| {
            axes.get(k)
                .filter(|a| k < scene.dimension && a.lo.is_finite() && a.hi.is_finite())
        };
        let mut head = String::new();
        if (0..3).any(|k| finite(k).is_some()) {
            let mut l = [0.0; 3];
            let mut o = [0.0; 3];
            for k in 0..3 {
                if let Some(a) = finite(k) {
                    l[k] = (a.hi - a.lo) / ANGSTROM;
                    o[k] = a.lo / ANGSTROM;
                }
            }
            let mut lattice = Vec::new();
            for k in 0..3 {
                for j in 0..3 {
                    if k + j > 0 {
                        lattice.push(b' ');
                    }
                    let _ = num(&mut lattice, if j == k { l[k] } else { 0.0 });
                }
            }
            let mut origin = Vec::new();
            for (k, x) in o.iter().enumerate() {
                if k > 0 {
                    origin.push(b' ');
                }
                let _ = num(&mut origin, *x);
            }
            head.push_str(&format!(
                "Lattice=\"{}\" Origin=\"{}\" ",
                String::from_utf8_lossy(&lattice),
                String::from_utf8_lossy(&origin)
            ));
        }
        let mut period = [0.0; 3];
        let pbc: Vec<&str> = (0..3)
            .map(|k| match axes.get(k) {
                Some(a) if k < scene.dimension && a.boundary == Boundary::Periodic => {
                    period[k] = (a.hi - a.lo) / ANGSTROM;
                    "T"
                }
                _ => "F",
            })
            .collect();
        head.push_str(&format!("pbc=\"{}\" ", pbc.join(" ")));
        head.push_str(
            "Properties=species:S:1:pos:R:3:dmp_type:S:1:masses:R:1:momenta:R:3:velo:R:3:forces:R:3:image:I:3",
        );
        for c in &model.particles.properties {
            head.push_str(&format!(":{}:R:1", column_name(&c.name, RESERVED)));
        }
        head.push_str(" Time=");
        let tail = format!(
            " time_unit=fs length_unit=Angstrom velo_unit=Angstrom/fs forces_unit=eV/Angstrom masses_unit=amu momenta_unit=amu*Angstrom/ASE_time properties_unit=SI scene={}",
            scene.name
        );
        Xyz {
            head,
            tail,
            species: model.types.iter().map(|t| species(&t.name)).collect(),
            types: model.types.iter().map(|t| t.name.clone()).collect(),
            period,
        }
    }

    /// The box length of each periodic axis, Å (0 elsewhere).
    pub fn period(&self) -> [f64; 3] {
        self.period
    }

    /// Write `frame`. Allocates nothing.
    pub fn write_frame(&self, w: &mut impl Write, frame: &Frame) -> io::Result<()> {
        let (state, step, time) = (frame, frame.step, frame.time);
        let n = state.len();
        writeln!(w, "{n}")?;
        w.write_all(self.head.as_bytes())?;
        num(w, time / FS)?;
        write!(w, " Step={step}")?;
        w.write_all(self.tail.as_bytes())?;
        w.write_all(b"\n")?;
        // Velocity in Å per ASE time unit, and per fs.
        let v_ase = ase_time() / ANGSTROM;
        let v_fs = FS / ANGSTROM;
        let f_unit = ANGSTROM / EV;
        let flags = &frame.image;
        for i in 0..n {
            // The current type: a transition may have changed it.
            let t = state.kind[i] as usize;
            w.write_all(self.species[t].as_bytes())?;
            for x in state.pos[i] {
                w.write_all(b" ")?;
                num(w, x / ANGSTROM)?;
            }
            w.write_all(b" ")?;
            w.write_all(self.types[t].as_bytes())?;
            let m = state.mass[i] / AMU;
            w.write_all(b" ")?;
            num(w, m)?;
            for v in state.vel[i] {
                w.write_all(b" ")?;
                num(w, m * v * v_ase)?;
            }
            for v in state.vel[i] {
                w.write_all(b" ")?;
                num(w, v * v_fs)?;
            }
            for f in state.force[i] {
                w.write_all(b" ")?;
                num(w, f * f_unit)?;
            }
            let im = flags.get(i).copied().unwrap_or([0; 3]);
            write!(w, " {} {} {}", im[0], im[1], im[2])?;
            for c in &state.props {
                w.write_all(b" ")?;
                num(w, c.get(i).copied().unwrap_or(f64::NAN))?;
            }
            w.write_all(b"\n")?;
        }
        Ok(())
    }
}
