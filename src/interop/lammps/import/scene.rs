//! The scene written from the setup of the last `run`: [`SceneWriter`]
//! holds what its stages share, and runs them in the order of the lists of
//! what is not mapped. Here the scene block, the types, the particles, the
//! groups and the assembly; the other stages are in `types.rs` (which atoms
//! move, the types' names), `pairs.rs`, `topology.rs` and `fixes.rs`.

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::fmt::Write as _;
use std::path::PathBuf;

use super::pairs::pair_lines;
use super::{atom_list, atom_name, dmp_name, Imported, Importer, Options, State, Unmapped};
use crate::interop::lammps::data::DataFile;
use crate::interop::lammps::units::Units;
use crate::interop::lammps::{num, LammpsError};

/// What the stages of writing the scene share: the setup of the last run,
/// and what the earlier stages found.
pub(super) struct SceneWriter {
    /// The script's units.
    pub(super) u: Units,
    /// The state the commands left.
    pub(super) st: State,
    /// Its data file, molecules made whole.
    pub(super) d: DataFile,
    pub(super) dim: usize,
    /// The number of LAMMPS atom types.
    pub(super) nt: usize,
    /// The data file's path, for messages.
    pub(super) file: String,
    pub(super) opts: Options,
    data_path: PathBuf,
    /// What the scene does not follow, and what has no effect on it.
    pub(super) unmapped: Vec<Unmapped>,
    pub(super) ignored: Vec<Unmapped>,
    /// The data file's velocities by atom ID.
    pub(super) vel0: HashMap<u64, [f64; 3]>,
    /// The atoms of an integrating fix, and those held still.
    pub(super) integrated: BTreeSet<u64>,
    pub(super) still: BTreeSet<u64>,
    /// Atoms per type, the types' names (index 0 unused), the names
    /// taken, and whether each type is frozen.
    pub(super) per_type: Vec<usize>,
    pub(super) names: Vec<String>,
    pub(super) taken: BTreeSet<String>,
    pub(super) type_frozen: Vec<bool>,
    /// The groups the fixes act on, by their name in the scene.
    pub(super) groups_used: BTreeMap<String, BTreeSet<u64>>,
    /// Atoms, bonds, angles, dihedrals written.
    pub(super) counts: [usize; 4],
}

/// The parts of the scene, in the order they are written.
struct Sections {
    scene: String,
    types: String,
    pairs: String,
    fixes: String,
    groups: String,
    topo: String,
    parts: String,
}

impl Importer {
    /// The scene of the last run's setup.
    pub(super) fn scene(self) -> Result<Imported, LammpsError> {
        let mut w = SceneWriter::new(self)?;
        // In this order: each stage reads what the earlier ones found, and
        // the lists of what is not mapped are in the order of the stages.
        w.moving();
        w.type_names();
        let (kernels, max_cut) = w.kernels()?;
        let exclude = w.exclusions(&kernels);
        let bonds = w.bond_blocks();
        let angles = w.angle_blocks();
        let dihedrals = w.dihedral_blocks();
        let topo = w.topology(&bonds, &angles, &dihedrals)?;
        let (mut fixes, reflect) = w.fixes();
        let scene = w.scene_block(reflect, max_cut);
        let types = w.types()?;
        let (parts, freeze) = w.particles();
        if !freeze.is_empty() {
            let _ = writeln!(fixes, "fix freeze still on {}", atom_list(&freeze));
        }
        let groups = w.groups();
        let pairs = pair_lines(&kernels, &exclude);
        Ok(w.assemble(Sections {
            scene,
            types,
            pairs,
            fixes,
            groups,
            topo,
            parts,
        }))
    }
}

impl SceneWriter {
    fn new(im: Importer) -> Result<SceneWriter, LammpsError> {
        let u = im.units();
        let mut st = im.state;
        let mut d = st.data.take().ok_or_else(|| LammpsError::Usage {
            message: "no data file was read".into(),
            help: None,
        })?;
        let dim = st.dimension;
        unwrap(&mut d, &st.boundary, dim);
        Ok(SceneWriter {
            u,
            dim,
            nt: d.atom_types,
            file: im.data_path.display().to_string(),
            counts: [d.atoms.len(), 0, 0, 0],
            st,
            d,
            opts: im.opts,
            data_path: im.data_path,
            unmapped: im.unmapped,
            ignored: im.ignored,
            vel0: HashMap::new(),
            integrated: BTreeSet::new(),
            still: BTreeSet::new(),
            per_type: Vec::new(),
            names: Vec::new(),
            taken: BTreeSet::new(),
            type_frozen: Vec::new(),
            groups_used: BTreeMap::new(),
        })
    }

    /// The `scene` block: named after the data file, its axes (`reflect`
    /// where the walls are), timestep, steps and skin.
    fn scene_block(&mut self, reflect: [bool; 3], max_cut: f64) -> String {
        let (u, st, d, dim, file) = (self.u, &self.st, &self.d, self.dim, &self.file);
        // `data.NAME` (LAMMPS's examples) or `NAME.data`.
        let stem = self.opts.name.clone().or_else(|| {
            let f = self.data_path.file_name()?.to_string_lossy().to_string();
            Some(match f.strip_prefix("data.") {
                Some(rest) if !rest.is_empty() => rest.to_string(),
                _ => self.data_path.file_stem()?.to_string_lossy().to_string(),
            })
        });
        let name = stem
            .as_deref()
            .and_then(dmp_name)
            .unwrap_or_else(|| "imported".into());
        let mut scene = String::new();
        let _ = writeln!(scene, "scene {name} {{\n  dimension {dim}");
        for k in 0..dim {
            let axis = ["x", "y", "z"][k];
            let b = st.boundary[k].as_str();
            let kind = if reflect[k] {
                "reflect"
            } else if b.starts_with('p') {
                "periodic"
            } else {
                "open"
            };
            if b.len() > 1 && !b.starts_with('p') && !reflect[k] {
                note_boundary(&mut self.ignored, file, axis, b);
            }
            let (lo, hi) = (u.len(d.bounds[k][0]), u.len(d.bounds[k][1]));
            if kind == "periodic"
                && max_cut > 0.0
                && hi - lo < 2.0 * (max_cut + st.skin.unwrap_or(0.3 * max_cut))
            {
                self.unmapped.push(Unmapped {
                    at: file.clone(),
                    text: format!("{axis} {} {}", d.bounds[k][0], d.bounds[k][1]),
                    why: "a periodic axis shorter than twice the cutoff and skin: dmp's minimum image needs it longer (the run will refuse it)".into(),
                });
            }
            let _ = writeln!(scene, "  {axis} {} m .. {} m, {kind}", num(lo), num(hi));
        }
        let dt = u.dur(st.timestep.unwrap_or(u.default_timestep));
        let steps = st.run.as_ref().map_or(0, |r| r.1);
        let _ = writeln!(scene, "  timestep {} s\n  steps {steps}", num(dt));
        if let Some(s) = st.skin {
            if s > 0.0 {
                let _ = writeln!(scene, "  skin {} m", num(s));
            }
        }
        let _ = writeln!(scene, "  output \"out/{name}\"\n}}");
        scene
    }

    /// The `type` statements of the types that have atoms.
    fn types(&self) -> Result<String, LammpsError> {
        let (u, d, nt, file) = (self.u, &self.d, self.nt, &self.file);
        let (per_type, names, type_frozen) = (&self.per_type, &self.names, &self.type_frozen);
        let mut types = String::new();
        for t in 1..=nt {
            if per_type[t] == 0 {
                continue;
            }
            let m = d.masses[t - 1].ok_or_else(|| LammpsError::Input {
                file: file.clone(),
                line: 1,
                message: format!(
                    "atom type {t} has no mass (no `Masses` row and no `mass` command)"
                ),
                help: None,
            })?;
            let _ = writeln!(
                types,
                "type {} {{ mass {} kg{} }}   // LAMMPS type {t}",
                names[t],
                num(m * u.mass),
                if type_frozen[t] { "; frozen" } else { "" }
            );
        }
        Ok(types)
    }

    /// One `particle` per atom, grouped by type; and the moving types'
    /// atoms that are held still.
    fn particles(&mut self) -> (String, Vec<u64>) {
        let (u, d, nt, dim, file) = (self.u, &self.d, self.nt, self.dim, &self.file);
        let (per_type, names, type_frozen) = (&self.per_type, &self.names, &self.type_frozen);
        let mut parts = String::new();
        let mut freeze: Vec<u64> = Vec::new();
        for t in 1..=nt {
            if per_type[t] == 0 {
                continue;
            }
            let _ = writeln!(
                parts,
                "// {}: LAMMPS type {t}, {} atoms",
                names[t], per_type[t]
            );
            for a in d.atoms.iter().filter(|a| a.kind == t) {
                let n = if dim == 2 { 2 } else { 3 };
                let at = a.x[..n]
                    .iter()
                    .map(|x| format!("{} m", num(u.len(*x))))
                    .collect::<Vec<_>>()
                    .join(", ");
                let v = self.velocity(a.id);
                let vel = if v != [0.0; 3] && !self.frozen(a.id) {
                    format!(
                        "; velocity ({})",
                        v[..n]
                            .iter()
                            .map(|x| format!("{} m/s", num(x * u.velocity())))
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                } else {
                    String::new()
                };
                let _ = writeln!(
                    parts,
                    "particle a{} {{ at ({at}); type {}{vel} }}",
                    a.id, names[t]
                );
                if self.frozen(a.id) && !type_frozen[t] {
                    freeze.push(a.id);
                }
            }
        }
        if dim == 2 && d.atoms.iter().any(|a| a.x[2] != d.atoms[0].x[2]) {
            self.unmapped.push(Unmapped {
                at: file.clone(),
                text: "z coordinates".into(),
                why: "a 2-D model whose atoms differ in z: dmp's 2-D scenes have no z".into(),
            });
        }
        (parts, freeze)
    }

    /// The groups the fixes act on, and the script's other groups that are
    /// not whole types.
    fn groups(&self) -> String {
        let (st, taken, groups_used) = (&self.st, &self.taken, &self.groups_used);
        let mut groups = String::new();
        for (g, ids) in groups_used {
            let v: Vec<u64> = ids.iter().copied().collect();
            let _ = writeln!(groups, "group {g} = {}", atom_list(&v).replace(", ", " + "));
        }
        // Other groups of the script, for the user (and sensors).
        for (g, ids) in &st.groups {
            if g == "all"
                || groups_used.contains_key(g)
                || ids.is_empty()
                || self.selection(ids).1.is_some()
            {
                continue;
            }
            if let Some(n) = dmp_name(g) {
                if !taken.contains(&n) && !groups_used.contains_key(&n) && !atom_name(&n) {
                    let v: Vec<u64> = ids.iter().copied().collect();
                    let _ = writeln!(
                        groups,
                        "group {n} = {}   // LAMMPS group {g}",
                        atom_list(&v).replace(", ", " + ")
                    );
                }
            }
        }
        groups
    }

    /// The scene: the header with what is not mapped, then the sections.
    fn assemble(self, s: Sections) -> Imported {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "// Imported by `dmp import lammps` from {}{} ({}: {} atoms, {} bonds, {} angles, {} dihedrals); units {} converted to SI.",
            self.file,
            opts_input(&self.opts),
            self.d.title,
            self.counts[0],
            self.counts[1],
            self.counts[2],
            self.counts[3],
            self.u.name
        );
        if self.unmapped.is_empty() {
            let _ = writeln!(
                out,
                "// Every command that acts on the trajectory is mapped."
            );
        } else {
            let _ = writeln!(out, "// Not mapped: the scene does not do what these ask.");
            for x in &self.unmapped {
                let _ = writeln!(out, "//   {}: {} — {}", x.at, x.text, x.why);
            }
        }
        if !self.ignored.is_empty() {
            let _ = writeln!(
                out,
                "// Ignored (outputs and performance settings: no effect on the trajectory):"
            );
            for x in &self.ignored {
                let _ = writeln!(out, "//   {}: {}", x.at, x.text);
            }
        }
        let _ = writeln!(out, "\n{}\n{}", s.scene, s.types);
        if !s.pairs.is_empty() {
            let _ = writeln!(out, "{}", s.pairs);
        }
        if !s.fixes.is_empty() {
            let _ = writeln!(out, "{}", s.fixes);
        }
        if !s.groups.is_empty() {
            let _ = writeln!(out, "{}", s.groups);
        }
        if !s.topo.is_empty() {
            let _ = writeln!(out, "{}", s.topo);
        }
        let _ = writeln!(
            out,
            "// The atoms: the language has no table of positions, so one `particle` per atom."
        );
        out.push_str(&s.parts);
        Imported {
            scene: out,
            unmapped: self.unmapped,
            ignored: self.ignored,
            counts: self.counts,
            units: self.u.name,
        }
    }
}

/// Whole molecules: positions unwrapped by their image flags on periodic
/// axes, then each bond made its minimum image (walking the bonds), so that
/// the distances the scene's builder measures are the bonds' own. Atoms in
/// place (flags 0, bonds shorter than half the box) keep their coordinates
/// bit for bit.
fn unwrap(d: &mut DataFile, boundary: &[String; 3], dim: usize) {
    let periodic: Vec<bool> = (0..3)
        .map(|k| k < dim && boundary[k].starts_with('p'))
        .collect();
    let len: Vec<f64> = (0..3).map(|k| d.bounds[k][1] - d.bounds[k][0]).collect();
    for a in &mut d.atoms {
        for k in 0..3 {
            if periodic[k] && a.image[k] != 0 {
                a.x[k] += a.image[k] as f64 * len[k];
            }
        }
    }
    if d.bonds.is_empty() || !periodic.iter().any(|&p| p) {
        return;
    }
    let index: HashMap<u64, usize> = d.atoms.iter().enumerate().map(|(k, a)| (a.id, k)).collect();
    let mut nb: Vec<Vec<usize>> = vec![Vec::new(); d.atoms.len()];
    for b in &d.bonds {
        if let (Some(&i), Some(&j)) = (index.get(&b.atoms[0]), index.get(&b.atoms[1])) {
            nb[i].push(j);
            nb[j].push(i);
        }
    }
    let mut seen = vec![false; d.atoms.len()];
    for start in 0..d.atoms.len() {
        if seen[start] {
            continue;
        }
        seen[start] = true;
        let mut stack = vec![start];
        while let Some(i) = stack.pop() {
            for &j in &nb[i] {
                if seen[j] {
                    continue;
                }
                seen[j] = true;
                for k in 0..3 {
                    if periodic[k] {
                        let m = ((d.atoms[j].x[k] - d.atoms[i].x[k]) / len[k]).round();
                        if m != 0.0 {
                            d.atoms[j].x[k] -= m * len[k];
                        }
                    }
                }
                stack.push(j);
            }
        }
    }
}

fn note_boundary(list: &mut Vec<Unmapped>, file: &str, axis: &str, b: &str) {
    list.push(Unmapped {
        at: file.to_string(),
        text: format!("boundary {b} on {axis}"),
        why: "a mixed boundary: taken as open".into(),
    });
}

fn opts_input(o: &Options) -> String {
    match &o.input {
        Some(p) => format!(" and {}", p.display()),
        None => String::new(),
    }
}
