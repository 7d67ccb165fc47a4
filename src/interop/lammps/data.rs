//! LAMMPS data files (`read_data` / `write_data`): the header counts and box,
//! `Masses`, `Atoms` in the common atom styles, `Velocities`, the topology
//! sections and the coefficient sections, kept as written (numbers in the
//! file's own units; [`super::units`] converts them).
//!
//! The reader follows LAMMPS's layout rules: the first line is a title; the
//! header runs to the first section keyword; `#` starts a comment, except
//! that a comment after a section keyword names its style (`Atoms # full`,
//! `Pair Coeffs # lj/cut`); every row of a section is one line. A problem is
//! a [`LammpsError`] with the file and line.

use std::fmt::Write as _;

use super::{num, LammpsError};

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

/// The section keywords LAMMPS knows (those dmp does not read are skipped
/// and listed).
const SECTIONS: &[&str] = &[
    "Atoms",
    "Velocities",
    "Masses",
    "Ellipsoids",
    "Lines",
    "Triangles",
    "Bodies",
    "Bonds",
    "Angles",
    "Dihedrals",
    "Impropers",
    "Pair Coeffs",
    "PairIJ Coeffs",
    "Bond Coeffs",
    "Angle Coeffs",
    "Dihedral Coeffs",
    "Improper Coeffs",
    "BondBond Coeffs",
    "BondAngle Coeffs",
    "MiddleBondTorsion Coeffs",
    "EndBondTorsion Coeffs",
    "AngleTorsion Coeffs",
    "AngleAngleTorsion Coeffs",
    "BondBond13 Coeffs",
    "AngleAngle Coeffs",
];

/// Split a line at its comment: (content, comment), both trimmed.
fn split_comment(line: &str) -> (&str, Option<&str>) {
    match line.find('#') {
        Some(i) => (line[..i].trim(), Some(line[i + 1..].trim())),
        None => (line.trim(), None),
    }
}

struct Reader<'a> {
    file: &'a str,
}

impl Reader<'_> {
    fn err(&self, line: usize, message: impl Into<String>) -> LammpsError {
        LammpsError::Input {
            file: self.file.to_string(),
            line,
            message: message.into(),
            help: None,
        }
    }

    fn float(&self, line: usize, word: &str, what: &str) -> Result<f64, LammpsError> {
        word.parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| self.err(line, format!("{what}: `{word}` is not a finite number")))
    }

    fn int<T: std::str::FromStr>(
        &self,
        line: usize,
        word: &str,
        what: &str,
    ) -> Result<T, LammpsError> {
        word.parse::<T>()
            .map_err(|_| self.err(line, format!("{what}: `{word}` is not a whole number")))
    }
}

/// Read a data file. `file` names it in errors; `style` is the atom style
/// the input script declares, used when the `Atoms` section does not name
/// one (without either, the style is inferred from the column count where
/// that is unambiguous).
pub fn read(file: &str, text: &str, style: Option<AtomStyle>) -> Result<DataFile, LammpsError> {
    let r = Reader { file };
    let lines: Vec<&str> = text.lines().collect();
    let mut d = DataFile {
        title: lines
            .first()
            .map_or(String::new(), |l| l.trim().to_string()),
        style: style.unwrap_or(AtomStyle::Atomic),
        atom_types: 0,
        bond_types: 0,
        angle_types: 0,
        dihedral_types: 0,
        improper_types: 0,
        bounds: [[-0.5, 0.5]; 3],
        tilt: [0.0; 3],
        tilt_line: None,
        masses: Vec::new(),
        type_names: Vec::new(),
        atoms: Vec::new(),
        velocities: Vec::new(),
        bonds: Vec::new(),
        angles: Vec::new(),
        dihedrals: Vec::new(),
        impropers: Vec::new(),
        coeffs: Vec::new(),
        skipped: Vec::new(),
    };
    let mut counts = [0usize; 5];
    let mut at = 1;
    // The header.
    while at < lines.len() {
        let (content, _) = split_comment(lines[at]);
        if content.is_empty() {
            at += 1;
            continue;
        }
        if SECTIONS.contains(&content) {
            break;
        }
        let n = at + 1;
        let w: Vec<&str> = content.split_whitespace().collect();
        let tail = |k: usize| w.get(k..).map(|x| x.join(" ")).unwrap_or_default();
        let counted = ["atoms", "bonds", "angles", "dihedrals", "impropers"];
        let typed = [
            "atom types",
            "bond types",
            "angle types",
            "dihedral types",
            "improper types",
        ];
        if w.len() == 2 && counted.contains(&w[1]) {
            let k = counted.iter().position(|x| *x == w[1]).unwrap_or(0);
            counts[k] = r.int(n, w[0], w[1])?;
        } else if w.len() == 3 && typed.contains(&tail(1).as_str()) {
            let what = tail(1);
            let t: usize = r.int(n, w[0], &what)?;
            match typed.iter().position(|x| *x == what).unwrap_or(0) {
                0 => d.atom_types = t,
                1 => d.bond_types = t,
                2 => d.angle_types = t,
                3 => d.dihedral_types = t,
                _ => d.improper_types = t,
            }
        } else if w.len() == 4 && ["xlo xhi", "ylo yhi", "zlo zhi"].contains(&tail(2).as_str()) {
            let k = (w[2].as_bytes()[0] - b'x') as usize;
            d.bounds[k] = [r.float(n, w[0], w[2])?, r.float(n, w[1], w[3])?];
        } else if w.len() == 6 && tail(3) == "xy xz yz" {
            for k in 0..3 {
                d.tilt[k] = r.float(n, w[k], w[k + 3])?;
            }
            d.tilt_line = Some(n);
        } else if content.ends_with("per atom")
            || ["ellipsoids", "lines", "triangles", "bodies", "crossterms"]
                .contains(&w[w.len() - 1])
        {
            d.skipped.push((n, content.to_string()));
        } else {
            return Err(r.err(
                n,
                format!("`{content}` is not a header line of a LAMMPS data file"),
            ));
        }
        at += 1;
    }
    d.masses = vec![None; d.atom_types];
    d.type_names = vec![None; d.atom_types];
    // The sections.
    while at < lines.len() {
        let (head, comment) = split_comment(lines[at]);
        if head.is_empty() {
            at += 1;
            continue;
        }
        let head_line = at + 1;
        if !SECTIONS.contains(&head) {
            return Err(r.err(
                head_line,
                format!("`{head}`: expected a section keyword (`Atoms`, `Bonds`, `Masses`, …)"),
            ));
        }
        // Its rows: every non-blank line up to the next keyword.
        let mut rows = Vec::new();
        at += 1;
        while at < lines.len() {
            let (content, c) = split_comment(lines[at]);
            if SECTIONS.contains(&content) {
                break;
            }
            if content.starts_with(|c: char| c.is_ascii_alphabetic()) {
                return Err(r.err(
                    at + 1,
                    format!("`{content}` is neither a row of `{head}` nor a section keyword (`Atoms`, `Velocities`, `Bonds`, `Masses`, `Pair Coeffs`, …)"),
                ));
            }
            if !content.is_empty() {
                rows.push((at + 1, content, c));
            }
            at += 1;
        }
        let words = |s: &str| s.split_whitespace().map(str::to_string).collect::<Vec<_>>();
        let expect = |n: usize, what: &str| -> Result<(), LammpsError> {
            if rows.len() != n {
                return Err(r.err(
                    head_line,
                    format!(
                        "`{head}` has {} rows, but the header declares {n} {what}",
                        rows.len()
                    ),
                ));
            }
            Ok(())
        };
        match head {
            "Masses" => {
                expect(d.atom_types, "atom types")?;
                for (n, content, c) in &rows {
                    let w = words(content);
                    if w.len() != 2 {
                        return Err(r.err(*n, "a `Masses` row is `type mass`"));
                    }
                    let t = type_index(&r, *n, &w[0], d.atom_types, "atom type")?;
                    d.masses[t - 1] = Some(r.float(*n, &w[1], "mass")?);
                    d.type_names[t - 1] = c.filter(|c| !c.is_empty()).map(str::to_string);
                }
            }
            "Atoms" => {
                expect(counts[0], "atoms")?;
                if let Some(c) = comment.and_then(|c| c.split_whitespace().next()) {
                    d.style = AtomStyle::from_name(c).ok_or_else(|| LammpsError::Input {
                        file: file.to_string(),
                        line: head_line,
                        message: format!("`Atoms # {c}`: dmp reads the atom styles atomic, charge, bond, angle, molecular and full"),
                        help: None,
                    })?;
                } else if style.is_none() {
                    let cols = rows
                        .first()
                        .map_or(5, |(_, c, _)| c.split_whitespace().count());
                    d.style = match cols {
                        5 | 8 => AtomStyle::Atomic,
                        7 | 10 => AtomStyle::Full,
                        6 | 9 if counts[1] > 0 => AtomStyle::Molecular,
                        _ => {
                            return Err(LammpsError::Input {
                                file: file.to_string(),
                                line: head_line,
                                message: format!("`Atoms` names no atom style and its {cols} columns fit more than one (atomic 5, charge or molecular 6, full 7, each with 3 image flags or not)"),
                                help: Some("give the input script with `--input` (its `atom_style`), or write the style after the keyword: `Atoms # molecular`".into()),
                            })
                        }
                    };
                }
                for (n, content, _) in &rows {
                    d.atoms
                        .push(atom_row(&r, *n, content, d.style, d.atom_types)?);
                }
            }
            "Velocities" => {
                expect(counts[0], "atoms")?;
                for (n, content, _) in &rows {
                    let w = words(content);
                    if w.len() < 4 {
                        return Err(r.err(*n, "a `Velocities` row is `atom-ID vx vy vz`"));
                    }
                    let id = r.int(*n, &w[0], "atom ID")?;
                    let v = [
                        r.float(*n, &w[1], "vx")?,
                        r.float(*n, &w[2], "vy")?,
                        r.float(*n, &w[3], "vz")?,
                    ];
                    d.velocities.push((id, v));
                }
            }
            "Bonds" => {
                expect(counts[1], "bonds")?;
                for (n, content, _) in &rows {
                    d.bonds
                        .push(topo_row(&r, *n, content, d.bond_types, "bond")?);
                }
            }
            "Angles" => {
                expect(counts[2], "angles")?;
                for (n, content, _) in &rows {
                    d.angles
                        .push(topo_row(&r, *n, content, d.angle_types, "angle")?);
                }
            }
            "Dihedrals" => {
                expect(counts[3], "dihedrals")?;
                for (n, content, _) in &rows {
                    d.dihedrals
                        .push(topo_row(&r, *n, content, d.dihedral_types, "dihedral")?);
                }
            }
            "Impropers" => {
                expect(counts[4], "impropers")?;
                for (n, content, _) in &rows {
                    d.impropers
                        .push(topo_row(&r, *n, content, d.improper_types, "improper")?);
                }
            }
            "Pair Coeffs" | "PairIJ Coeffs" | "Bond Coeffs" | "Angle Coeffs"
            | "Dihedral Coeffs" | "Improper Coeffs" => {
                let (types, what) = match head {
                    "Pair Coeffs" | "PairIJ Coeffs" => (d.atom_types, "atom type"),
                    "Bond Coeffs" => (d.bond_types, "bond type"),
                    "Angle Coeffs" => (d.angle_types, "angle type"),
                    "Dihedral Coeffs" => (d.dihedral_types, "dihedral type"),
                    _ => (d.improper_types, "improper type"),
                };
                let ij = head == "PairIJ Coeffs";
                let mut c = Coeffs {
                    section: head.to_string(),
                    style: comment
                        .and_then(|c| c.split_whitespace().next())
                        .map(str::to_string),
                    rows: Vec::new(),
                };
                for (n, content, _) in &rows {
                    let mut w = words(content);
                    let k = if ij { 2 } else { 1 };
                    if w.len() < k {
                        return Err(r.err(*n, format!("a `{head}` row starts with the type")));
                    }
                    let t = w
                        .drain(..k)
                        .map(|x| type_index(&r, *n, &x, types, what))
                        .collect::<Result<Vec<_>, _>>()?;
                    c.rows.push((*n, t, w));
                }
                d.coeffs.push(c);
            }
            _ => d.skipped.push((head_line, format!("section `{head}`"))),
        }
    }
    if d.atoms.len() != counts[0] {
        return Err(r.err(
            1,
            format!(
                "the header declares {} atoms, but there is no `Atoms` section with them",
                counts[0]
            ),
        ));
    }
    for (k, (n, what)) in [
        (counts[1], "Bonds"),
        (counts[2], "Angles"),
        (counts[3], "Dihedrals"),
        (counts[4], "Impropers"),
    ]
    .iter()
    .enumerate()
    {
        let got = [
            d.bonds.len(),
            d.angles.len(),
            d.dihedrals.len(),
            d.impropers.len(),
        ][k];
        if got != *n {
            return Err(r.err(
                1,
                format!(
                    "the header declares {n} {}, but there is no `{what}` section with them",
                    what.to_lowercase()
                ),
            ));
        }
    }
    Ok(d)
}

fn type_index(
    r: &Reader,
    line: usize,
    w: &str,
    types: usize,
    what: &str,
) -> Result<usize, LammpsError> {
    let t: usize = r.int(line, w, what)?;
    if t == 0 || t > types {
        return Err(r.err(
            line,
            format!("{what} {t} is not among the {types} the header declares"),
        ));
    }
    Ok(t)
}

fn atom_row(
    r: &Reader,
    n: usize,
    content: &str,
    style: AtomStyle,
    types: usize,
) -> Result<Atom, LammpsError> {
    let w: Vec<&str> = content.split_whitespace().collect();
    let c = style.columns();
    if w.len() != c && w.len() != c + 3 {
        return Err(LammpsError::Input {
            file: r.file.to_string(),
            line: n,
            message: format!(
                "an `Atoms` row of style {} has {c} columns (or {} with image flags), this one {}",
                style.name(),
                c + 3,
                w.len()
            ),
            help: Some(
                "name the style after the keyword (`Atoms # full`) or give `--input` with its `atom_style`".into(),
            ),
        });
    }
    let mut k = 0;
    let mut next = || {
        k += 1;
        w[k - 1]
    };
    let id = r.int(n, next(), "atom ID")?;
    let molecule = if style.has_molecule() {
        r.int(n, next(), "molecule ID")?
    } else {
        0
    };
    let kind = type_index(r, n, next(), types, "atom type")?;
    let charge = if style.has_charge() {
        r.float(n, next(), "charge")?
    } else {
        0.0
    };
    let x = [
        r.float(n, next(), "x")?,
        r.float(n, next(), "y")?,
        r.float(n, next(), "z")?,
    ];
    let mut image = [0i64; 3];
    if w.len() == c + 3 {
        for i in &mut image {
            *i = r.int(n, next(), "image flag")?;
        }
    }
    Ok(Atom {
        id,
        molecule,
        kind,
        charge,
        x,
        image,
        line: n,
    })
}

fn topo_row<const N: usize>(
    r: &Reader,
    n: usize,
    content: &str,
    types: usize,
    what: &str,
) -> Result<Topo<N>, LammpsError> {
    let w: Vec<&str> = content.split_whitespace().collect();
    if w.len() != N + 2 {
        return Err(r.err(
            n,
            format!(
                "a row of {what}s is `ID type` and {N} atom IDs; this one has {} words",
                w.len()
            ),
        ));
    }
    let mut atoms = [0u64; N];
    for (k, a) in atoms.iter_mut().enumerate() {
        *a = r.int(n, w[k + 2], "atom ID")?;
    }
    Ok(Topo {
        id: r.int(n, w[0], &format!("{what} ID"))?,
        kind: type_index(r, n, w[1], types, &format!("{what} type"))?,
        atoms,
        line: n,
    })
}

impl DataFile {
    /// The file as LAMMPS's `read_data` reads it: the header, `Masses` (with
    /// the type names as comments), `Atoms # style` (no image flags),
    /// `Velocities` and the topology sections present. Numbers are written
    /// with the shortest text that reads back to the same `f64`.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "{}\n", self.title);
        let _ = writeln!(s, "{} atoms", self.atoms.len());
        for (n, w) in [
            (self.bonds.len(), "bonds"),
            (self.angles.len(), "angles"),
            (self.dihedrals.len(), "dihedrals"),
            (self.impropers.len(), "impropers"),
        ] {
            if n > 0 {
                let _ = writeln!(s, "{n} {w}");
            }
        }
        let _ = writeln!(s, "\n{} atom types", self.atom_types);
        for (n, w) in [
            (self.bond_types, "bond"),
            (self.angle_types, "angle"),
            (self.dihedral_types, "dihedral"),
            (self.improper_types, "improper"),
        ] {
            if n > 0 {
                let _ = writeln!(s, "{n} {w} types");
            }
        }
        s.push('\n');
        for (k, a) in ["x", "y", "z"].iter().enumerate() {
            let _ = writeln!(
                s,
                "{} {} {a}lo {a}hi",
                num(self.bounds[k][0]),
                num(self.bounds[k][1])
            );
        }
        s.push_str("\nMasses\n\n");
        for (t, m) in self.masses.iter().enumerate() {
            let _ = write!(s, "{} {}", t + 1, num(m.unwrap_or(1.0)));
            match &self.type_names[t] {
                Some(c) => {
                    let _ = writeln!(s, " # {c}");
                }
                None => s.push('\n'),
            }
        }
        let _ = writeln!(s, "\nAtoms # {}\n", self.style.name());
        for a in &self.atoms {
            let _ = write!(s, "{}", a.id);
            if self.style.has_molecule() {
                let _ = write!(s, " {}", a.molecule);
            }
            let _ = write!(s, " {}", a.kind);
            if self.style.has_charge() {
                let _ = write!(s, " {}", num(a.charge));
            }
            let _ = writeln!(s, " {} {} {}", num(a.x[0]), num(a.x[1]), num(a.x[2]));
        }
        if !self.velocities.is_empty() {
            s.push_str("\nVelocities\n\n");
            for (id, v) in &self.velocities {
                let _ = writeln!(s, "{id} {} {} {}", num(v[0]), num(v[1]), num(v[2]));
            }
        }
        fn section<const N: usize>(s: &mut String, name: &str, rows: &[Topo<N>]) {
            if rows.is_empty() {
                return;
            }
            let _ = writeln!(s, "\n{name}\n");
            for t in rows {
                let _ = write!(s, "{} {}", t.id, t.kind);
                for a in t.atoms {
                    let _ = write!(s, " {a}");
                }
                s.push('\n');
            }
        }
        section(&mut s, "Bonds", &self.bonds);
        section(&mut s, "Angles", &self.angles);
        section(&mut s, "Dihedrals", &self.dihedrals);
        section(&mut s, "Impropers", &self.impropers);
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: &str = "a test\n\n 3 atoms\n 1 bonds\n\n 2 atom types\n 1 bond types\n\n 0 10 xlo xhi\n 0 10 ylo yhi\n -0.5 0.5 zlo zhi\n\nMasses\n\n1 1.5 # bead\n2 2.0\n\nBond Coeffs # harmonic\n\n1 50.0 0.75\n\nAtoms # bond\n\n1 1 1 0.0 0.0 0.0\n2 1 2 1.0 0.0 0.0 0 0 0\n3 0 1 2.0 1e-1 0.0\n\nVelocities\n\n1 0 0 0\n2 1 0 0\n3 0 0 0\n\nBonds\n\n1 1 1 2\n";

    #[test]
    fn reads_a_small_file_and_writes_it_back() {
        let d = read("t.data", SMALL, None).expect("reads");
        assert_eq!(d.style, AtomStyle::Bond);
        assert_eq!(d.atoms.len(), 3);
        assert_eq!(d.atoms[2].x, [2.0, 0.1, 0.0]);
        assert_eq!(d.masses, vec![Some(1.5), Some(2.0)]);
        assert_eq!(d.type_names[0].as_deref(), Some("bead"));
        assert_eq!(d.bonds[0].atoms, [1, 2]);
        assert_eq!(d.coeffs[0].style.as_deref(), Some("harmonic"));
        assert_eq!(d.coeffs[0].rows[0].2, vec!["50.0", "0.75"]);
        assert_eq!(d.velocities[1], (2, [1.0, 0.0, 0.0]));
        // Written and read again, the same atoms, bonds and masses.
        let again = read("w.data", &d.to_text(), None).expect("reads its own output");
        assert_eq!(
            again
                .atoms
                .iter()
                .map(|a| (a.id, a.kind, a.x))
                .collect::<Vec<_>>(),
            d.atoms
                .iter()
                .map(|a| (a.id, a.kind, a.x))
                .collect::<Vec<_>>()
        );
        assert_eq!(
            again.bonds,
            d.bonds
                .iter()
                .map(|b| Topo {
                    line: again.bonds[0].line,
                    ..b.clone()
                })
                .collect::<Vec<_>>()
        );
        assert_eq!(again.masses, d.masses);
        assert_eq!(again.velocities, d.velocities);
    }

    #[test]
    fn infers_the_style_from_the_columns_or_asks_for_it() {
        let atomic = "t\n\n2 atoms\n1 atom types\n\nAtoms\n\n1 1 0 0 0\n2 1 1 0 0\n";
        assert_eq!(read("a", atomic, None).unwrap().style, AtomStyle::Atomic);
        let six = "t\n\n1 atoms\n1 atom types\n\nAtoms\n\n1 1 1 0 0 0\n";
        let e = read("b", six, None).unwrap_err().to_string();
        assert!(e.contains("b:6") && e.contains("more than one"), "{e}");
        assert_eq!(
            read("b", six, Some(AtomStyle::Charge)).unwrap().atoms[0].charge,
            1.0
        );
    }

    #[test]
    fn problems_name_their_line() {
        let bad = SMALL.replace("2 1 2 1.0 0.0 0.0 0 0 0", "2 1 7 1.0 0.0 0.0");
        let e = read("t.data", &bad, None).unwrap_err().to_string();
        assert!(
            e.starts_with("t.data:25:") && e.contains("atom type 7"),
            "{e}"
        );
        let bad = SMALL.replace(" 1 bonds", " 2 bonds");
        let e = read("t.data", &bad, None).unwrap_err().to_string();
        assert!(
            e.contains("has 1 rows, but the header declares 2 bonds"),
            "{e}"
        );
        let bad = SMALL.replace("Velocities", "Velocity");
        let e = read("t.data", &bad, None).unwrap_err().to_string();
        assert!(
            e.starts_with("t.data:28:") && e.contains("`Velocity` is neither a row of `Atoms`"),
            "{e}"
        );
        let e = read("t.data", "t\n\n3 atomz\n", None)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("t.data:3:"), "{e}");
    }
}
