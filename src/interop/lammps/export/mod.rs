//! `dmp export lammps`: a model as a LAMMPS data file and input script.
//!
//! Everything is written in `units si`, numbers with the shortest text that
//! reads back to the same `f64`, particle i as atom i + 1. LAMMPS atom types
//! are the classes of particles that dmp treats alike: the same dmp type,
//! frozen or not, and on the same sides of every pair kernel (so a kernel
//! between selections becomes `pair_coeff`s between the types of its sides).
//!
//! | dmp | LAMMPS |
//! |---|---|
//! | `pair soft` / `lj` / `wca` / `morse` / `yukawa` / `gauss` | `soft` / `lj/cut` / `lj/cut` at 2^(1/6) σ / `morse` / `yukawa` / `gauss` (A → −A, B = 1/2σ²), `pair_modify shift yes`; `hybrid/overlay` when kernels overlap or differ in style |
//! | `exclude bonded`, `exclude angles` | `special_bonds lj 0/1 0/1 1` (the same on every kernel; the angles' outer pairs must be the bonds' 1–3 pairs) |
//! | `exclude types (A, B)` | no `pair_coeff` of that kernel between their LAMMPS types; `neigh_modify exclude type I J` when no kernel joins them |
//! | `bond harmonic` / `fene` | `harmonic` (K = k/2) / `fene` |
//! | `angle harmonic` / `cosine` at θ0 = 180° | `harmonic` (K = k/2, θ0 in degrees) / `cosine` |
//! | `dihedral cosine` with φ0 0° or 180° | `charmm` K n d 0.0 |
//! | `fix tether` / `drag`, `stokes` / `force` / `accel` | `spring/self` (with `anchor`, on one particle: `spring tether K x y z 0`) / `viscous` (+ `addforce` γu for a flow) / `addforce` / `addforce` m·a |
//! | `fix freeze`, `frozen` types | left out of `fix nve` (and frozen pairs excluded) |
//! | `fix langevin` | `langevin` (another noise and splitting: the same statistics, not the same trajectory) |
//! | `periodic` / `reflect` / `open` | `p` / `f` with `fix wall/reflect` / `m` |
//! | `switch … at` on fixes | the run split there, `unfix` / the fix again |
//!
//! Refused, each with its location (`dmp::export::unsupported`): rigid
//! bonds, the particle methods, `fix hold`, transitions, drives, switches
//! driven by networks or of anything but fixes, `integrator overdamped`,
//! neuron types, `dihedral harmonic` and `angle cosine` away from 180°
//! (their LAMMPS styles, `quadratic` and `cosine/shift`, are in the
//! EXTRA-MOLECULE package, which Debian's build lacks), and kernels that
//! disagree on their exclusions.
//!
//! [`export`] runs the stages on an `Exporter`, in order, each adding
//! what it refuses and notes: the constructs of the scene as a whole
//! (`refusals.rs`), the switches and the frozen particles (here), the pair
//! kernels and the LAMMPS types (`pairs.rs`), the bonds, angles and
//! dihedrals (`topology.rs`), the fixes and their groups (`fixes.rs`).
//! Then the box (`domain.rs`), the data file and the input script
//! (`script.rs`, with the sections of `pairs.rs`, `topology.rs` and
//! `fixes.rs`). The coefficient writers are in `coeffs.rs`, the dumps read
//! back in `dump.rs`, the unit tests in `tests.rs`.

mod coeffs;
mod domain;
mod dump;
mod fixes;
mod pairs;
mod refusals;
mod script;
#[cfg(test)]
mod tests;
mod topology;

use std::collections::{BTreeMap, BTreeSet, HashMap};

use super::data::Topo;
use crate::diagnostics::Diagnostic;
use crate::model::{
    Exclusion, FixStyle, InteractionKind, Model, PairKernel, SceneSource, Selection, SwitchTrigger,
};
use crate::potentials::pair::Pair;
use crate::source::Span;
use refusals::{refuse, Located};

pub use dump::{read_dump, DumpRow};

/// The files of an export and what the user should know about them.
#[derive(Debug, Clone)]
pub struct Export {
    /// `data.lammps`.
    pub data: String,
    /// `in.lammps`.
    pub input: String,
    /// Where LAMMPS will not follow dmp exactly (also written at the top of
    /// `in.lammps`).
    pub notes: Vec<String>,
    /// The LAMMPS type of each particle (1-based).
    pub types: Vec<usize>,
}

/// The dump files `in.lammps` writes: the forces of step 0, and the state
/// after the last step (`id x y z vx vy vz fx fy fz`, sorted by id, full
/// precision).
pub const DUMP_STEP0: &str = "step0.dump";
/// See [`DUMP_STEP0`].
pub const DUMP_LAST: &str = "last.dump";

/// LAMMPS allows 32 groups, `all` included.
const MAX_GROUPS: usize = 32;

/// A LAMMPS atom type: particles dmp treats alike.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
struct Class {
    kind: u32,
    frozen: bool,
    /// Bits 2k and 2k + 1: on side a and b of central kernel k.
    sides: u32,
}

/// A fix command waiting for its group: the style and its arguments.
struct FixCmd {
    id: String,
    group: Vec<u32>,
    args: String,
}

/// LAMMPS identifiers: letters, digits and underscores.
fn ident(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    s.trim_matches('_').to_string()
}

/// Sorted particle indices as LAMMPS atom-ID ranges (`1:40 45 47:50`).
fn id_ranges(members: &[u32]) -> Vec<String> {
    let mut out = Vec::new();
    let mut k = 0;
    while k < members.len() {
        let start = members[k];
        let mut end = start;
        while k + 1 < members.len() && members[k + 1] == end + 1 {
            k += 1;
            end = members[k];
        }
        out.push(if end == start {
            format!("{}", start + 1)
        } else {
            format!("{}:{}", start + 1, end + 1)
        });
        k += 1;
    }
    out
}

/// The particles of a selection, sorted, without repeats.
fn members(s: &Selection, n: usize) -> Vec<u32> {
    let mut v = match s {
        Selection::All => (0..n as u32).collect(),
        Selection::Members(m) => m.clone(),
    };
    v.sort_unstable();
    v.dedup();
    v
}
/// What the export has decided so far, stage by stage, and what LAMMPS
/// cannot run.
struct Exporter<'a> {
    model: &'a Model,
    loc: Located,
    /// Particles.
    n: usize,
    /// Steps to run.
    total: u64,
    /// The refusals, and where LAMMPS will not follow dmp exactly.
    errors: Vec<Diagnostic>,
    notes: Vec<String>,
    /// The scheduled switches of fixes by step: (interaction, on).
    events: BTreeMap<u64, Vec<(u32, bool)>>,
    /// The interactions a scheduled switch turns.
    switched: BTreeSet<u32>,
    /// Whether each particle is held still.
    frozen: Vec<bool>,
    /// The central kernels that act, and the exclusion they share.
    kernels: Vec<(&'a PairKernel, Pair)>,
    exclusion: Exclusion,
    /// The LAMMPS atom types, and each particle's (1-based).
    classes: Vec<Class>,
    types: Vec<usize>,
    /// The bond, angle and dihedral types (style, coefficients) and rows.
    bond_types: Vec<(&'static str, String)>,
    bonds: Vec<Topo<2>>,
    angle_types: Vec<(&'static str, String)>,
    angles: Vec<Topo<3>>,
    dihedral_types: Vec<(&'static str, String)>,
    dihedrals: Vec<Topo<4>>,
    /// The fix commands, and those each interaction gives.
    fixes: Vec<FixCmd>,
    fix_ids: HashMap<u32, Vec<usize>>,
    /// The moving particles, and the other sets the fixes act on.
    mobile: Vec<u32>,
    groups: Vec<Vec<u32>>,
}

/// Export `model` (built from `src`) for `steps` steps (default: the
/// scene's). Every construct LAMMPS cannot run as dmp does is a
/// diagnostic at its statement.
pub fn export(
    src: &SceneSource,
    model: &Model,
    steps: Option<u64>,
) -> Result<Export, Vec<Diagnostic>> {
    let mut ex = Exporter::new(src, model, steps);
    // In this order: each stage reads what the earlier ones decided, and
    // the refusals and notes are reported in the order of the stages.
    ex.refusals();
    ex.switches();
    ex.frozen_particles();
    ex.kernels();
    ex.classes();
    ex.topology();
    ex.exclusions();
    ex.fixes();
    ex.groups();
    if !ex.errors.is_empty() {
        let mut errors = ex.errors;
        // One report per statement (a statement placed many times, or
        // joining many tuples, is one problem).
        let mut seen = BTreeSet::new();
        errors
            .retain(|d| seen.insert((d.span.file.0, d.span.start, d.span.end, d.message.clone())));
        return Err(errors);
    }
    let dom = ex.domain();
    let data = ex.data_file(&dom);
    let input = ex.input(&dom, &data);
    Ok(Export {
        data: data.to_text(),
        input,
        notes: ex.notes,
        types: ex.types,
    })
}

impl<'a> Exporter<'a> {
    fn new(src: &SceneSource, model: &'a Model, steps: Option<u64>) -> Exporter<'a> {
        Exporter {
            model,
            loc: Located::of(src),
            n: model.particles.len(),
            total: steps.unwrap_or(model.scene.steps),
            errors: Vec::new(),
            notes: Vec::new(),
            events: BTreeMap::new(),
            switched: BTreeSet::new(),
            frozen: Vec::new(),
            kernels: Vec::new(),
            exclusion: Exclusion::default(),
            classes: Vec::new(),
            types: Vec::new(),
            bond_types: Vec::new(),
            bonds: Vec::new(),
            angle_types: Vec::new(),
            angles: Vec::new(),
            dihedral_types: Vec::new(),
            dihedrals: Vec::new(),
            fixes: Vec::new(),
            fix_ids: HashMap::new(),
            mobile: Vec::new(),
            groups: Vec::new(),
        }
    }

    /// Where interaction `i` is written.
    fn span_of(&self, i: u32) -> Span {
        self.model.interactions[i as usize].span
    }

    /// Whether interaction `i` acts from the start.
    fn active(&self, i: u32) -> bool {
        self.model.interactions[i as usize].active
    }

    /// The scheduled switches: only of fixes; the run is split at their
    /// steps.
    fn switches(&mut self) {
        let (model, total) = (self.model, self.total);
        let mut events: BTreeMap<u64, Vec<(u32, bool)>> = BTreeMap::new();
        let mut switched: BTreeSet<u32> = BTreeSet::new();
        for w in &model.switches {
            if let SwitchTrigger::At { step, .. } = w.trigger {
                for &t in &w.targets {
                    let it = &model.interactions[t as usize];
                    switched.insert(t);
                    if it.kind != InteractionKind::Fix {
                        self.errors.push(refuse(
                            it.span,
                            format!("`{}` is switched during the run: only fixes can be", it.name),
                            "LAMMPS turns fixes on and off between runs (`unfix`); bonds, angles and pair kernels it cannot",
                        ));
                    } else if step > 0 && step <= total {
                        events.entry(step).or_default().push((t, w.on));
                    }
                }
            }
        }
        self.events = events;
        self.switched = switched;
    }

    /// The particles held still: of frozen types, or under an active `fix
    /// freeze`.
    fn frozen_particles(&mut self) {
        let (model, n, switched) = (self.model, self.n, &self.switched);
        let mut frozen: Vec<bool> = model
            .particles
            .kind
            .iter()
            .map(|&k| model.types[k as usize].frozen)
            .collect();
        for f in &model.fixes {
            if matches!(f.style, FixStyle::Freeze) {
                if switched.contains(&f.interaction) {
                    self.errors.push(refuse(
                        self.span_of(f.interaction),
                        "a `fix freeze` switched during the run",
                        "LAMMPS's integration groups are fixed for a run; freeze from the start or not at all",
                    ));
                }
                if self.active(f.interaction) {
                    for i in members(&f.on, n) {
                        frozen[i as usize] = true;
                    }
                }
            }
        }
        self.frozen = frozen;
    }
}
