//! The dumps `in.lammps` writes, read back.

use crate::interop::lammps::LammpsError;

/// One row of a dump written by `in.lammps`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DumpRow {
    /// Atom ID (dmp's particle index + 1).
    pub id: u64,
    /// Position, m.
    pub x: [f64; 3],
    /// Velocity, m/s.
    pub v: [f64; 3],
    /// Force, N.
    pub f: [f64; 3],
}

/// Read a dump of [`DUMP_STEP0`](super::DUMP_STEP0)'s or
/// [`DUMP_LAST`](super::DUMP_LAST)'s columns.
pub fn read_dump(file: &str, text: &str) -> Result<Vec<DumpRow>, LammpsError> {
    let err = |line: usize, message: String| LammpsError::Input {
        file: file.to_string(),
        line,
        message,
        help: None,
    };
    let mut rows = Vec::new();
    let mut in_atoms = false;
    for (k, line) in text.lines().enumerate() {
        if line.starts_with("ITEM: ATOMS") {
            if line.split_whitespace().skip(2).collect::<Vec<_>>()
                != ["id", "x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz"]
            {
                return Err(err(
                    k + 1,
                    format!("expected the columns id x y z vx vy vz fx fy fz: `{line}`"),
                ));
            }
            in_atoms = true;
            continue;
        }
        if line.starts_with("ITEM:") {
            in_atoms = false;
            continue;
        }
        if !in_atoms {
            continue;
        }
        let w: Vec<&str> = line.split_whitespace().collect();
        if w.len() != 10 {
            return Err(err(k + 1, format!("expected 10 columns: `{line}`")));
        }
        let f = |i: usize| {
            w[i].parse::<f64>()
                .map_err(|_| err(k + 1, format!("`{}` is not a number", w[i])))
        };
        rows.push(DumpRow {
            id: w[0]
                .parse()
                .map_err(|_| err(k + 1, format!("`{}` is not an atom ID", w[0])))?,
            x: [f(1)?, f(2)?, f(3)?],
            v: [f(4)?, f(5)?, f(6)?],
            f: [f(7)?, f(8)?, f(9)?],
        });
    }
    Ok(rows)
}
