//! Recorded signals as CSV: one row per frame, `time` (s) then one column
//! per channel, values in SI, each written so that it reads back to the
//! same `f64`. A channel of one particle is named by the particle's group
//! path and index, then its component: `cell.membrane[3].x`
//! ([`super::names`]); a reduced channel by its reduction, `mean.x`.

use std::io::{self, Write};

use crate::engine::Signal;

use super::names::channel_name;
use super::text::num;

/// Write a signal, its particles named by `names` (from
/// [`super::names::particle_names`]; with none, by index, `p17.x`).
pub fn write_signal(w: &mut impl Write, s: &Signal, names: &[String]) -> io::Result<()> {
    write!(w, "time")?;
    for c in &s.channels {
        write!(w, ",{}", channel_name(c, names))?;
    }
    writeln!(w)?;
    let n = s.channels.len();
    for (f, t) in s.times.iter().enumerate() {
        num(w, *t)?;
        for v in &s.values[f * n..(f + 1) * n] {
            w.write_all(b",")?;
            num(w, *v)?;
        }
        writeln!(w)?;
    }
    Ok(())
}
