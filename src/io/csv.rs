//! Recorded signals as CSV: one row per frame, `time` then one column per
//! channel, values in SI.

use std::io::{self, Write};

use crate::engine::Signal;

/// Write a signal.
pub fn write_signal(w: &mut impl Write, s: &Signal) -> io::Result<()> {
    write!(w, "time")?;
    for c in &s.channels {
        write!(w, ",{c}")?;
    }
    writeln!(w)?;
    let n = s.channels.len();
    for (f, t) in s.times.iter().enumerate() {
        write!(w, "{t:e}")?;
        for v in &s.values[f * n..(f + 1) * n] {
            write!(w, ",{v:e}")?;
        }
        writeln!(w)?;
    }
    Ok(())
}
