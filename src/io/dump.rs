//! LAMMPS text dump frames (`dump custom`), as OVITO, ASE
//! (`format="lammps-dump-text"`, `units="si"`) and LAMMPS's own tools read
//! them, in SI (LAMMPS's `units si`: m, s, kg, m/s, N).
//!
//! The first frame starts `ITEM: UNITS` / `si`; every frame then holds
//! `ITEM: TIME` (s), `ITEM: TIMESTEP`, `ITEM: NUMBER OF ATOMS`,
//! `ITEM: BOX BOUNDS` and `ITEM: ATOMS id type radius x y z ix iy iz vx vy vz
//! fx fy fz` followed by `d_NAME` for each declared property (LAMMPS's name
//! for a custom per-atom real, in SI).
//!
//! * `id` is the particle's index + 1; `type` the type's index + 1 in the
//!   order the scene declares its types (`dmp model` lists them), the
//!   current type (a transition may change it); `radius` m.
//! * `x y z` are inside the box on a periodic axis, `ix iy iz` the image
//!   flags ([`super::images`]): the unwrapped position is `x + ix * Lx`.
//! * The box bounds of an axis: `pp` periodic, `ff` bounded (reflecting or
//!   open with bounds), `ss` (shrink-wrapped) unbounded, with the extent of
//!   that frame's particles; the third axis of a 2-D scene is `ff` around
//!   z = 0. An extent narrower than 1e-3 of the widest is widened to that,
//!   around its middle, so that no box is flat.

use std::io::{self, Write};

use crate::model::{Boundary, Model};

use super::frame::Frame;
use super::text::num;
use super::xyz::column_name;

/// How an axis of the dump's box is bounded.
#[derive(Debug, Clone, Copy)]
enum Bound {
    /// Bounds of the box, with its flag.
    Box(f64, f64, &'static str),
    /// Shrink-wrapped to the particles.
    Shrink,
    /// The third axis of a 2-D scene.
    Flat,
}

/// The dump writer of one run.
#[derive(Debug, Clone)]
pub struct Dump {
    bounds: [Bound; 3],
    /// `ITEM: BOX BOUNDS …` with its flags.
    bounds_line: String,
    /// `ITEM: ATOMS …` with the column names.
    atoms_line: String,
    /// Whether the units line has been written.
    started: bool,
}

impl Dump {
    /// Continue a file that already has its first frame (a run restarted
    /// from a checkpoint): the units line is not written again.
    pub fn continued(&mut self) {
        self.started = true;
    }

    /// The writer for runs of `model`.
    pub fn new(model: &Model) -> Dump {
        let scene = &model.scene;
        let bounds: [Bound; 3] = std::array::from_fn(|k| {
            if k >= scene.dimension {
                return Bound::Flat;
            }
            match scene.axes.get(k) {
                Some(a) if a.lo.is_finite() && a.hi.is_finite() => Bound::Box(
                    a.lo,
                    a.hi,
                    if a.boundary == Boundary::Periodic {
                        "pp"
                    } else {
                        "ff"
                    },
                ),
                _ => Bound::Shrink,
            }
        });
        let flags: Vec<&str> = bounds
            .iter()
            .map(|b| match b {
                Bound::Box(_, _, f) => *f,
                Bound::Shrink => "ss",
                Bound::Flat => "ff",
            })
            .collect();
        let reserved = [
            "id", "type", "radius", "x", "y", "z", "ix", "iy", "iz", "vx", "vy", "vz", "fx", "fy",
            "fz",
        ];
        let mut atoms_line =
            String::from("ITEM: ATOMS id type radius x y z ix iy iz vx vy vz fx fy fz");
        for c in &model.particles.properties {
            atoms_line.push_str(&format!(" d_{}", column_name(&c.name, &reserved)));
        }
        atoms_line.push('\n');
        Dump {
            bounds,
            bounds_line: format!("ITEM: BOX BOUNDS {}\n", flags.join(" ")),
            atoms_line,
            started: false,
        }
    }

    /// The box of a frame: lower and upper bound per axis, m.
    fn frame_box(&self, state: &Frame) -> [(f64, f64); 3] {
        let mut out = [(0.0, 0.0); 3];
        for (k, b) in self.bounds.iter().enumerate() {
            out[k] = match *b {
                Bound::Box(lo, hi, _) => (lo, hi),
                Bound::Flat => (0.0, 0.0),
                Bound::Shrink => {
                    let (lo, hi) = state
                        .pos
                        .iter()
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                            (lo.min(p[k]), hi.max(p[k]))
                        });
                    if lo <= hi {
                        (lo, hi)
                    } else {
                        (0.0, 0.0)
                    }
                }
            };
        }
        let widest = out.iter().map(|(lo, hi)| hi - lo).fold(0.0, f64::max);
        let least = if widest > 0.0 { 1e-3 * widest } else { 1e-6 };
        for (lo, hi) in &mut out {
            if *hi - *lo < least {
                let mid = 0.5 * (*lo + *hi);
                *lo = mid - 0.5 * least;
                *hi = mid + 0.5 * least;
            }
        }
        out
    }

    /// Write `frame`. Allocates nothing.
    pub fn write_frame(&mut self, w: &mut impl Write, frame: &Frame) -> io::Result<()> {
        let (state, step, time) = (frame, frame.step, frame.time);
        if !self.started {
            w.write_all(b"ITEM: UNITS\nsi\n")?;
            self.started = true;
        }
        w.write_all(b"ITEM: TIME\n")?;
        num(w, time)?;
        let n = state.len();
        write!(w, "\nITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{n}\n")?;
        w.write_all(self.bounds_line.as_bytes())?;
        for (lo, hi) in self.frame_box(state) {
            num(w, lo)?;
            w.write_all(b" ")?;
            num(w, hi)?;
            w.write_all(b"\n")?;
        }
        w.write_all(self.atoms_line.as_bytes())?;
        let flags = &frame.image;
        for i in 0..n {
            let t = state.kind[i] as usize;
            write!(w, "{} {} ", i + 1, t + 1)?;
            num(w, state.radius[i])?;
            for x in state.pos[i] {
                w.write_all(b" ")?;
                num(w, x)?;
            }
            let im = flags.get(i).copied().unwrap_or([0; 3]);
            write!(w, " {} {} {}", im[0], im[1], im[2])?;
            for x in state.vel[i].iter().chain(&state.force[i]) {
                w.write_all(b" ")?;
                num(w, *x)?;
            }
            for c in &state.props {
                w.write_all(b" ")?;
                num(w, c.get(i).copied().unwrap_or(f64::NAN))?;
            }
            w.write_all(b"\n")?;
        }
        Ok(())
    }
}
