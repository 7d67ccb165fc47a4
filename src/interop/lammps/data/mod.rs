//! LAMMPS data files (`read_data` / `write_data`): the header counts and box,
//! `Masses`, `Atoms` in the common atom styles, `Velocities`, the topology
//! sections and the coefficient sections, kept as written (numbers in the
//! file's own units; [`super::units`] converts them).
//!
//! The reader follows LAMMPS's layout rules: the first line is a title; the
//! header runs to the first section keyword; `#` starts a comment, except
//! that a comment after a section keyword names its style (`Atoms # full`,
//! `Pair Coeffs # lj/cut`); every row of a section is one line. A problem is
//! a [`LammpsError`](super::LammpsError) with the file and line.
//!
//! The reader is `reader.rs`, the writer ([`DataFile::to_text`]) `writer.rs`,
//! their unit tests `tests.rs`.

mod reader;
mod writer;

pub use reader::read;

/// The atom styles whose `Atoms` rows dmp reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AtomStyle {
    /// `atom-ID atom-type x y z`.
    Atomic,
    /// `atom-ID atom-type q x y z`.
    Charge,
    /// `atom-ID molecule-ID atom-type x y z`.
    Bond,
    /// The same columns as `bond`.
    Angle,
    /// The same columns as `bond`.
    Molecular,
    /// `atom-ID molecule-ID atom-type q x y z`.
    Full,
}

impl AtomStyle {
    /// The style called `name` (`atom_style NAME`), if dmp reads it.
    pub fn from_name(name: &str) -> Option<AtomStyle> {
        Some(match name {
            "atomic" => AtomStyle::Atomic,
            "charge" => AtomStyle::Charge,
            "bond" => AtomStyle::Bond,
            "angle" => AtomStyle::Angle,
            "molecular" => AtomStyle::Molecular,
            "full" => AtomStyle::Full,
            _ => return None,
        })
    }

    /// Its name in LAMMPS.
    pub fn name(self) -> &'static str {
        match self {
            AtomStyle::Atomic => "atomic",
            AtomStyle::Charge => "charge",
            AtomStyle::Bond => "bond",
            AtomStyle::Angle => "angle",
            AtomStyle::Molecular => "molecular",
            AtomStyle::Full => "full",
        }
    }

    /// Columns before the optional image flags.
    pub fn columns(self) -> usize {
        match self {
            AtomStyle::Atomic => 5,
            AtomStyle::Charge | AtomStyle::Bond | AtomStyle::Angle | AtomStyle::Molecular => 6,
            AtomStyle::Full => 7,
        }
    }

    /// Whether a row carries a molecule ID.
    fn has_molecule(self) -> bool {
        matches!(
            self,
            AtomStyle::Bond | AtomStyle::Angle | AtomStyle::Molecular | AtomStyle::Full
        )
    }

    /// Whether a row carries a charge.
    fn has_charge(self) -> bool {
        matches!(self, AtomStyle::Charge | AtomStyle::Full)
    }
}

/// One row of `Atoms`.
#[derive(Debug, Clone, PartialEq)]
pub struct Atom {
    /// Atom ID (≥ 1).
    pub id: u64,
    /// Molecule ID (0 when the style has none).
    pub molecule: u64,
    /// Atom type, 1-based.
    pub kind: usize,
    /// Charge, in the file's charge unit (0 when the style has none).
    pub charge: f64,
    /// Position, in the file's length unit.
    pub x: [f64; 3],
    /// Image flags (0 when not written).
    pub image: [i64; 3],
    /// Line in the file.
    pub line: usize,
}

/// One row of `Bonds`, `Angles`, `Dihedrals` or `Impropers`: `N` atom IDs.
#[derive(Debug, Clone, PartialEq)]
pub struct Topo<const N: usize> {
    /// Its ID.
    pub id: u64,
    /// Its type, 1-based.
    pub kind: usize,
    /// The atom IDs, in the section's order.
    pub atoms: [u64; N],
    /// Line in the file.
    pub line: usize,
}

/// A coefficient section (`Pair Coeffs`, `Bond Coeffs`, …) as written.
#[derive(Debug, Clone, PartialEq)]
pub struct Coeffs {
    /// The section keyword (`Bond Coeffs`).
    pub section: String,
    /// The style named in its comment (`# harmonic`), if any.
    pub style: Option<String>,
    /// Rows: line, the type (or the two types of `PairIJ Coeffs`), and the
    /// remaining words.
    pub rows: Vec<(usize, Vec<usize>, Vec<String>)>,
}

/// A data file.
#[derive(Debug, Clone, PartialEq)]
pub struct DataFile {
    /// The first line.
    pub title: String,
    /// The atom style: from the `Atoms # style` comment, or as the caller
    /// decided ([`read`]'s `style`).
    pub style: AtomStyle,
    /// `N atom types`, `N bond types`, …
    pub atom_types: usize,
    /// Bond types.
    pub bond_types: usize,
    /// Angle types.
    pub angle_types: usize,
    /// Dihedral types.
    pub dihedral_types: usize,
    /// Improper types.
    pub improper_types: usize,
    /// `xlo xhi`, `ylo yhi`, `zlo zhi`, in the file's length unit.
    pub bounds: [[f64; 2]; 3],
    /// `xy xz yz` (0 when absent).
    pub tilt: [f64; 3],
    /// Line of the tilt factors, if given.
    pub tilt_line: Option<usize>,
    /// Mass of each type (index type − 1), in the file's mass unit.
    pub masses: Vec<Option<f64>>,
    /// The comment after each mass (often the type's name).
    pub type_names: Vec<Option<String>>,
    /// `Atoms`, in file order.
    pub atoms: Vec<Atom>,
    /// `Velocities`: atom ID and velocity, in the file's velocity unit.
    pub velocities: Vec<(u64, [f64; 3])>,
    /// `Bonds`.
    pub bonds: Vec<Topo<2>>,
    /// `Angles`.
    pub angles: Vec<Topo<3>>,
    /// `Dihedrals`.
    pub dihedrals: Vec<Topo<4>>,
    /// `Impropers`.
    pub impropers: Vec<Topo<4>>,
    /// Coefficient sections.
    pub coeffs: Vec<Coeffs>,
    /// Header lines and sections dmp does not read: (line, text).
    pub skipped: Vec<(usize, String)>,
}

#[cfg(test)]
mod tests;
