//! Extended XYZ frames (read by OVITO and ASE): positions in µm, velocities
//! in m/s, the type name and the simulation time in the comment line.

use std::io::{self, Write};

use crate::engine::state::State;
use crate::model::Model;

/// Write one frame.
pub fn write_frame(
    w: &mut impl Write,
    model: &Model,
    state: &State,
    step: u64,
    time: f64,
) -> io::Result<()> {
    let n = state.len();
    writeln!(w, "{n}")?;
    let mut lattice = String::new();
    let axes = &model.scene.axes;
    if axes.len() == model.scene.dimension
        && axes.iter().all(|a| a.lo.is_finite() && a.hi.is_finite())
    {
        let l: Vec<f64> = (0..3)
            .map(|k| axes.get(k).map_or(1.0, |a| (a.hi - a.lo) * 1e6))
            .collect();
        let o: Vec<f64> = (0..3)
            .map(|k| axes.get(k).map_or(0.0, |a| a.lo * 1e6))
            .collect();
        lattice = format!(
            "Lattice=\"{} 0 0 0 {} 0 0 0 {}\" Origin=\"{} {} {}\" ",
            l[0], l[1], l[2], o[0], o[1], o[2]
        );
    }
    writeln!(
        w,
        "{lattice}Properties=species:S:1:pos:R:3:velo:R:3 Time={time:e} Step={step} units=um"
    )?;
    for i in 0..n {
        let p = state.pos[i];
        let v = state.vel[i];
        // The current type: a transition may have changed it.
        let t = &model.types[state.kind[i] as usize].name;
        writeln!(
            w,
            "{t} {:.6} {:.6} {:.6} {:e} {:e} {:e}",
            p[0] * 1e6,
            p[1] * 1e6,
            p[2] * 1e6,
            v[0],
            v[1],
            v[2]
        )?;
    }
    Ok(())
}
