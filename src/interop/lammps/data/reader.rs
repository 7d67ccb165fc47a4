//! Reading a data file: the header, then the sections, each checked against
//! the counts the header declares.

use super::{Atom, AtomStyle, Coeffs, DataFile, Topo};
use crate::interop::lammps::LammpsError;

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
