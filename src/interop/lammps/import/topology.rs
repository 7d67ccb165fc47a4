//! The topology: which bonded pairs the kernels leave out (from
//! `special_bonds`), the bond, angle and dihedral styles as dmp blocks,
//! and the rows of each mapped type as `along` chains.

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::fmt::Write as _;

use super::pairs::Kernel;
use super::scene::SceneWriter;
use super::{atom_list, note, Coeff, Style, Unmapped};
use crate::interop::lammps::data::Topo;
use crate::interop::lammps::units::Units;
use crate::interop::lammps::{num, LammpsError};

/// One family's dmp blocks by LAMMPS type: (style, block).
pub(super) type TopoBlocks = BTreeMap<usize, (String, String)>;

/// What a bond, angle or dihedral type's coefficients are in dmp.
enum Mapped {
    /// A dmp block: its style and body.
    Block(&'static str, String),
    /// No force (K = 0): left out.
    NoForce,
    /// A style dmp does not map.
    Not,
}

/// A bond style's coefficients as a dmp block (LAMMPS's harmonic K is
/// k/2).
fn bond(u: Units, style: &str, args: &[String]) -> Mapped {
    let v = |k: usize| args.get(k).and_then(|x| x.parse::<f64>().ok());
    if style == "harmonic" && v(0) == Some(0.0) {
        return Mapped::NoForce;
    }
    match (style, v(0), v(1), v(2), v(3)) {
        ("harmonic", Some(k), Some(r0), _, _) => Mapped::Block(
            "harmonic",
            format!(
                "k {} N/m; length {} m",
                num(2.0 * k * u.stiffness()),
                num(u.len(r0))
            ),
        ),
        ("fene", Some(k), Some(r0), Some(e), Some(s)) => Mapped::Block(
            "fene",
            if e > 0.0 {
                format!(
                    "K {} N/m; R0 {} m; epsilon {} J; sigma {} m",
                    num(k * u.stiffness()),
                    num(u.len(r0)),
                    num(e * u.energy),
                    num(u.len(s))
                )
            } else {
                format!("K {} N/m; R0 {} m", num(k * u.stiffness()), num(u.len(r0)))
            },
        ),
        _ => Mapped::Not,
    }
}

/// An angle style's coefficients as a dmp block (LAMMPS's harmonic K is
/// k/2), `floor` LAMMPS's `sin θ` floor or nothing; what is left out goes
/// to `caveats`.
fn angle(
    u: Units,
    floor: &str,
    style: &str,
    args: &[String],
    caveats: &mut Vec<&'static str>,
) -> Mapped {
    let v = |k: usize| args.get(k).and_then(|x| x.parse::<f64>().ok());
    // θ0 as LAMMPS converts it: degrees / 180 · π.
    let rad = |deg: f64| deg / 180.0 * std::f64::consts::PI;
    if v(0) == Some(0.0) {
        return Mapped::NoForce;
    }
    match (style, v(0), v(1)) {
        ("harmonic", Some(k), Some(th)) => Mapped::Block(
            "harmonic",
            format!(
                "k {} J; theta0 {} rad{floor}",
                num(2.0 * k * u.energy),
                num(rad(th))
            ),
        ),
        ("charmm", Some(k), Some(th)) => {
            if v(2).unwrap_or(0.0) != 0.0 {
                caveats.push("its Urey–Bradley term (a harmonic spring between the outer atoms): not mapped (the angle spring is)");
            }
            Mapped::Block(
                "harmonic",
                format!(
                    "k {} J; theta0 {} rad{floor}",
                    num(2.0 * k * u.energy),
                    num(rad(th))
                ),
            )
        }
        ("cosine", Some(k), _) => Mapped::Block(
            "cosine",
            format!("k {} J; theta0 180 deg", num(k * u.energy)),
        ),
        _ => Mapped::Not,
    }
}

/// A dihedral style's coefficients as a dmp `dihedral cosine` block; what
/// is left out goes to `caveats`.
fn dihedral(u: Units, style: &str, args: &[String], caveats: &mut Vec<&'static str>) -> Mapped {
    let v = |k: usize| args.get(k).and_then(|x| x.parse::<f64>().ok());
    if v(0) == Some(0.0) {
        return Mapped::NoForce;
    }
    let block = match (style, v(0), v(1), v(2)) {
        ("charmm" | "charmmfsw", Some(k), Some(n), Some(deg)) if n >= 1.0 => {
            // K < 0 is |K| with the phase turned by 180° (and a
            // constant −2|K|).
            let (k, deg) = if k < 0.0 {
                (-k, (deg + 180.0) % 360.0)
            } else {
                (k, deg)
            };
            if v(3).unwrap_or(0.0) != 0.0 {
                caveats
                    .push("its 1–4 pair weight: dmp has no 1–4 pair terms (the torsion is mapped)");
            }
            if deg != 0.0 && deg != 180.0 {
                caveats.push("a phase other than 0 or 180: LAMMPS's torsion sign may be the opposite of dmp's (IUPAC)");
            }
            format!(
                "k {} J; n {}; phi0 {} deg",
                num(k * u.energy),
                n as i64,
                num(deg)
            )
        }
        ("harmonic", Some(k), Some(sign), Some(n)) if sign.abs() == 1.0 && n >= 1.0 => format!(
            "k {} J; n {}; phi0 {} deg",
            num(k * u.energy),
            n as i64,
            if sign > 0.0 { 0 } else { 180 }
        ),
        _ => return Mapped::Not,
    };
    Mapped::Block("cosine", block)
}

/// One family of the topology as the script and the data file give it.
struct Family {
    /// `bond`, `angle` or `dihedral`.
    name: &'static str,
    style: Option<Style>,
    coeffs: Vec<Coeff>,
    /// Its types in the data file.
    types: usize,
    /// Its rows in the data file.
    rows: usize,
    /// The styles dmp maps, said of the others.
    maps: &'static str,
}

impl SceneWriter {
    /// The pair kinds the kernels leave out: LAMMPS's `special_bonds`
    /// weights of 0 as dmp's `exclude bonded` and `exclude angles`; the
    /// weights that do not map are noted.
    pub(super) fn exclusions(&mut self, kernels: &[Kernel]) -> Vec<&'static str> {
        let (st, d, file) = (&self.st, &self.d, &self.file);
        let w = st.special;
        let mut exclude = Vec::new();
        let mut bonded_pairs: BTreeSet<(u64, u64)> = BTreeSet::new();
        let mut nb: HashMap<u64, BTreeSet<u64>> = HashMap::new();
        for b in &d.bonds {
            let (x, y) = (b.atoms[0], b.atoms[1]);
            bonded_pairs.insert((x.min(y), x.max(y)));
            nb.entry(x).or_default().insert(y);
            nb.entry(y).or_default().insert(x);
        }
        let special_at = st.special_cmd.clone();
        let weight_note = |what: &str, unmapped: &mut Vec<Unmapped>| {
            unmapped.push(Unmapped {
                at: special_at
                    .as_ref()
                    .map_or(format!("{file} (LAMMPS's default special_bonds)"), |c| {
                        c.at()
                    }),
                text: format!("special_bonds lj {} {} {}", w[0], w[1], w[2]),
                why: what.to_string(),
            });
        };
        if !kernels.is_empty() && !d.bonds.is_empty() {
            if w[0] == 0.0 {
                exclude.push("bonded");
            } else if w[0] != 1.0 {
                weight_note("a 1–2 weight other than 0 or 1: dmp's kernels take bonded pairs fully or not at all (taken fully)", &mut self.unmapped);
            }
            let mut one_three: BTreeSet<(u64, u64)> = BTreeSet::new();
            if st.special_angle {
                for a in &d.angles {
                    let (x, y) = (a.atoms[0], a.atoms[2]);
                    one_three.insert((x.min(y), x.max(y)));
                }
            } else {
                for set in nb.values() {
                    for &x in set {
                        for &y in set {
                            if x < y {
                                one_three.insert((x, y));
                            }
                        }
                    }
                }
            }
            one_three.retain(|p| !bonded_pairs.contains(p));
            let from_angles: BTreeSet<(u64, u64)> = d
                .angles
                .iter()
                .map(|a| (a.atoms[0].min(a.atoms[2]), a.atoms[0].max(a.atoms[2])))
                .filter(|p| !bonded_pairs.contains(p))
                .collect();
            if w[1] == 0.0 && !one_three.is_empty() {
                if one_three.is_subset(&from_angles) {
                    exclude.push("angles");
                    if !from_angles.is_subset(&one_three) {
                        weight_note("dmp's `exclude angles` also leaves out the outer pairs of angles that are not 1–3 neighbours by bonds", &mut self.unmapped);
                    }
                } else {
                    weight_note("LAMMPS leaves out the 1–3 pairs of the bonds; dmp can leave out the outer pairs of angles only, and some 1–3 pairs carry no angle: they interact in the scene", &mut self.unmapped);
                }
            } else if w[1] != 0.0 && w[1] != 1.0 {
                weight_note(
                    "a 1–3 weight other than 0 or 1: taken fully",
                    &mut self.unmapped,
                );
            }
            if w[2] != 1.0 {
                // Any 1–4 pairs?
                let any = d.bonds.iter().any(|b| {
                    let (x, y) = (b.atoms[0], b.atoms[1]);
                    nb[&x]
                        .iter()
                        .any(|&p| p != y && nb.get(&p).is_some_and(|s| s.len() > 1))
                        && nb[&y].len() > 1
                });
                if any {
                    weight_note("LAMMPS weights the 1–4 pairs (three bonds apart); dmp has no 1–4 exclusion: they interact fully", &mut self.unmapped);
                }
            }
        }
        exclude
    }

    /// The bond types' blocks.
    pub(super) fn bond_blocks(&mut self) -> TopoBlocks {
        let u = self.u;
        let family = Family {
            name: "bond",
            style: self.st.bond.clone(),
            coeffs: self.st.bond_coeffs.clone(),
            types: self.d.bond_types,
            rows: self.d.bonds.len(),
            maps: "dmp maps bond styles harmonic and fene",
        };
        self.family(family, |s, a, _| bond(u, s, a))
    }

    /// The angle types' blocks, with LAMMPS's `sin θ` floor unless the
    /// options ask for dmp's exact gradient.
    pub(super) fn angle_blocks(&mut self) -> TopoBlocks {
        let u = self.u;
        let floor = if self.opts.exact_angles {
            ""
        } else {
            "; sin_floor 1e-3"
        };
        let family = Family {
            name: "angle",
            style: self.st.angle.clone(),
            coeffs: self.st.angle_coeffs.clone(),
            types: self.d.angle_types,
            rows: self.d.angles.len(),
            maps: "dmp maps angle styles harmonic, cosine and charmm",
        };
        self.family(family, |s, a, c| angle(u, floor, s, a, c))
    }

    /// The dihedral types' blocks (none in 2-D).
    pub(super) fn dihedral_blocks(&mut self) -> TopoBlocks {
        let u = self.u;
        if let (Some(s), 2) = (&self.st.dihedral, self.dim) {
            if self.d.dihedral_types > 0 {
                note(
                    &mut self.unmapped,
                    &s.cmd,
                    "dihedrals in a 2-D model: dmp has none in 2-D",
                );
            }
            return BTreeMap::new();
        }
        let family = Family {
            name: "dihedral",
            style: self.st.dihedral.clone(),
            coeffs: self.st.dihedral_coeffs.clone(),
            types: self.d.dihedral_types,
            rows: self.d.dihedrals.len(),
            maps: "dmp maps dihedral styles charmm and harmonic (as `dihedral cosine`)",
        };
        self.family(family, |s, a, c| dihedral(u, s, a, c))
    }

    /// A family's blocks: each type's coefficients (the last given that
    /// cover it; under `hybrid`, the first word names the style) through
    /// `map`. What does not map is noted, a family without a style too.
    fn family(
        &mut self,
        f: Family,
        map: impl Fn(&str, &[String], &mut Vec<&'static str>) -> Mapped,
    ) -> TopoBlocks {
        let mut blocks = BTreeMap::new();
        if let Some(s) = &f.style {
            for t in 1..=f.types {
                let Some(c) = f
                    .coeffs
                    .iter()
                    .rev()
                    .find(|c| c.types[0].0 <= t && t <= c.types[0].1)
                else {
                    note(
                        &mut self.unmapped,
                        &s.cmd,
                        format!("{} type {t} has no coefficients", f.name),
                    );
                    continue;
                };
                let (style, args) = if s.name == "hybrid" {
                    (
                        c.args.first().cloned().unwrap_or_default(),
                        c.args[1.min(c.args.len())..].to_vec(),
                    )
                } else {
                    (s.name.clone(), c.args.clone())
                };
                let mut caveats = Vec::new();
                let mapped = map(&style, &args, &mut caveats);
                let row = |why: &str| Unmapped {
                    at: c.at.clone(),
                    text: format!("{} type {t}: {style} {}", f.name, args.join(" ")),
                    why: why.into(),
                };
                for why in caveats {
                    self.unmapped.push(row(why));
                }
                match mapped {
                    Mapped::Block(s, b) => {
                        blocks.insert(t, (s.to_string(), b));
                    }
                    Mapped::NoForce => self.ignored.push(row("no force (K = 0)")),
                    Mapped::Not => self.unmapped.push(row(f.maps)),
                }
            }
        }
        if f.style.is_none() && f.rows > 0 {
            self.unmapped.push(Unmapped {
                at: self.file.clone(),
                text: format!("{} {}s", f.rows, f.name),
                why: format!("no {}_style: not mapped", f.name),
            });
        }
        blocks
    }

    /// The `along` statements of the mapped bonds, angles and dihedrals (and
    /// their counts).
    pub(super) fn topology(
        &mut self,
        bonds: &TopoBlocks,
        angles: &TopoBlocks,
        dihedrals: &TopoBlocks,
    ) -> Result<String, LammpsError> {
        let d = &self.d;
        let ids: BTreeSet<u64> = d.atoms.iter().map(|a| a.id).collect();
        let mut topo = String::new();
        self.counts[1] += along(&mut topo, "bond", &d.bonds, bonds, &ids, &self.file)?;
        self.counts[2] += along(&mut topo, "angle", &d.angles, angles, &ids, &self.file)?;
        self.counts[3] += along(
            &mut topo,
            "dihedral",
            &d.dihedrals,
            dihedrals,
            &ids,
            &self.file,
        )?;
        Ok(topo)
    }
}

/// A family's rows of each mapped type as `along` chains, after a comment
/// with their number; the number of rows. Every atom must be in `Atoms`.
fn along<const N: usize>(
    out: &mut String,
    family: &str,
    rows: &[Topo<N>],
    blocks: &TopoBlocks,
    ids: &BTreeSet<u64>,
    file: &str,
) -> Result<usize, LammpsError> {
    let mut count = 0;
    for (t, (style, block)) in blocks {
        let tuples: Vec<[u64; N]> = rows
            .iter()
            .filter(|b| b.kind == *t)
            .map(|b| b.atoms)
            .collect();
        for b in rows.iter().filter(|b| b.kind == *t) {
            if let Some(a) = b.atoms.iter().find(|a| !ids.contains(a)) {
                return Err(LammpsError::Input {
                    file: file.to_string(),
                    line: b.line,
                    message: format!("atom {a} is not in `Atoms`"),
                    help: None,
                });
            }
        }
        count += tuples.len();
        let _ = writeln!(out, "// {family} type {t}: {} {family}s", tuples.len());
        for ch in chains(&tuples) {
            let _ = writeln!(
                out,
                "{family} {style} along {} {{ {block} }}",
                atom_list(&ch)
            );
        }
    }
    Ok(count)
}

/// Chains of tuples that overlap by N − 1 (a tuple may be read reversed):
/// each chain as the sequence of its atoms.
pub(super) fn chains<const N: usize>(tuples: &[[u64; N]]) -> Vec<Vec<u64>> {
    let key = |s: &[u64]| s.to_vec();
    // Tuples by their first N − 1 atoms, read either way.
    let mut starts: HashMap<Vec<u64>, Vec<(usize, bool)>> = HashMap::new();
    for (k, t) in tuples.iter().enumerate() {
        starts.entry(key(&t[..N - 1])).or_default().push((k, false));
        let mut r = *t;
        r.reverse();
        starts.entry(key(&r[..N - 1])).or_default().push((k, true));
    }
    let mut used = vec![false; tuples.len()];
    let oriented = |k: usize, rev: bool| {
        let mut t = tuples[k];
        if rev {
            t.reverse();
        }
        t
    };
    let mut out = Vec::new();
    for k in 0..tuples.len() {
        if used[k] {
            continue;
        }
        used[k] = true;
        let mut seq: Vec<u64> = tuples[k].to_vec();
        // Forward, then backward (the reversed sequence, forward).
        for pass in 0..2 {
            loop {
                let tail = key(&seq[seq.len() - (N - 1)..]);
                let next = starts
                    .get(&tail)
                    .and_then(|v| v.iter().find(|(j, _)| !used[*j]).copied());
                match next {
                    Some((j, rev)) => {
                        used[j] = true;
                        seq.push(oriented(j, rev)[N - 1]);
                    }
                    None => break,
                }
            }
            if pass == 0 {
                seq.reverse();
            }
        }
        out.push(seq);
    }
    out
}
