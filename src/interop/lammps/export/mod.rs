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
//! | `bond harmonic` / `fene` | `harmonic` (K = k/2) / `fene` |
//! | `angle harmonic` / `cosine` at θ0 = 180° | `harmonic` (K = k/2, θ0 in degrees) / `cosine` |
//! | `dihedral cosine` with φ0 0° or 180° | `charmm` K n d 0.0 |
//! | `fix tether` / `drag`, `stokes` / `force` / `accel` | `spring/self` / `viscous` (+ `addforce` γu for a flow) / `addforce` / `addforce` m·a |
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
//! Here [`export`], its stages in order; the refusals in `refusals.rs`,
//! the coefficient writers in `coeffs.rs`, the dumps read back in
//! `dump.rs`, the unit tests in `tests.rs`.

mod coeffs;
mod dump;
mod refusals;
#[cfg(test)]
mod tests;

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::fmt::Write as _;

use super::data::{Atom, AtomStyle, DataFile, Topo};
use super::num;
use crate::diagnostics::Diagnostic;
use crate::model::{
    BondStyle, Boundary, FixStyle, Integrator, InteractionKind, Model, PairStyle, SceneSource,
    Selection, SwitchTrigger,
};
use crate::potentials::angle::Angle;
use crate::potentials::dihedral::Dihedral;
use crate::potentials::fixes::Fix;
use coeffs::{bond_coeffs, pair_coeffs, whole_degrees, zero_coeffs};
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

/// Export `model` (built from `src`) for `steps` steps (default: the
/// scene's). Every construct LAMMPS cannot run as dmp does is a
/// diagnostic at its statement.
pub fn export(
    src: &SceneSource,
    model: &Model,
    steps: Option<u64>,
) -> Result<Export, Vec<Diagnostic>> {
    let loc = Located::of(src);
    let mut errors = Vec::new();
    let mut notes = Vec::new();
    let n = model.particles.len();
    let sc = &model.scene;
    let span_of = |i: u32| model.interactions[i as usize].span;
    let active = |i: u32| model.interactions[i as usize].active;
    let total = steps.unwrap_or(sc.steps);

    if sc.integrator == Integrator::Overdamped {
        errors.push(refuse(
            loc.integrator.unwrap_or(loc.scene()),
            "`integrator overdamped` has no LAMMPS integrator",
            "LAMMPS integrates with velocity Verlet (`fix nve`); write `integrator verlet`",
        ));
    }
    for t in &model.types {
        if t.neuron
            && model
                .particles
                .kind
                .iter()
                .any(|&k| model.types[k as usize].name == t.name)
        {
            errors.push(refuse(
                loc.types.get(&t.name).copied().unwrap_or(loc.scene()),
                format!("type `{}` is a neuron: LAMMPS has no neurons", t.name),
                "export a scene of particles only",
            ));
        }
    }
    for s in &loc.when_switches {
        errors.push(refuse(
            *s,
            "a switch driven by a network output: LAMMPS has no network in its time loop",
            "a switch at a time (`switch … at t`) of a fix can be exported",
        ));
    }
    for s in &loc.drives {
        errors.push(refuse(
            *s,
            "a drive sets a parameter during the run: not exported",
            "LAMMPS's `fix adapt` changes some parameters in time, but not as dmp's drives do; export the scene without it",
        ));
    }
    for s in &loc.stops {
        errors.push(refuse(
            *s,
            "a `stop when` ends the run on a condition: not exported",
            "LAMMPS's `fix halt` stops on some thermodynamic conditions, not on dmp's sensors; export the scene without it",
        ));
    }
    for s in &loc.transitions {
        errors.push(refuse(
            *s,
            "a transition changes particles' types during the run: LAMMPS cannot",
            "export the scene without it",
        ));
    }

    // Scheduled switches: only of fixes; the run is split at their steps.
    let mut events: BTreeMap<u64, Vec<(u32, bool)>> = BTreeMap::new();
    let mut switched: BTreeSet<u32> = BTreeSet::new();
    for w in &model.switches {
        if let SwitchTrigger::At { step, .. } = w.trigger {
            for &t in &w.targets {
                let it = &model.interactions[t as usize];
                switched.insert(t);
                if it.kind != InteractionKind::Fix {
                    errors.push(refuse(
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

    // Frozen particles.
    let mut frozen: Vec<bool> = model
        .particles
        .kind
        .iter()
        .map(|&k| model.types[k as usize].frozen)
        .collect();
    for f in &model.fixes {
        if matches!(f.style, FixStyle::Freeze) {
            if switched.contains(&f.interaction) {
                errors.push(refuse(
                    span_of(f.interaction),
                    "a `fix freeze` switched during the run",
                    "LAMMPS's integration groups are fixed for a run; freeze from the start or not at all",
                ));
            }
            if active(f.interaction) {
                for i in members(&f.on, n) {
                    frozen[i as usize] = true;
                }
            }
        }
    }

    // Pair kernels: central ones only, and one exclusion for all.
    let mut kernels = Vec::new();
    for p in &model.pairs {
        let pot = match p.style {
            PairStyle::Central(c) => c,
            PairStyle::Method(m) => {
                errors.push(refuse(
                    span_of(p.interaction),
                    format!(
                        "`pair {}` is a particle method of dmp's own",
                        m.method.entry().name
                    ),
                    "LAMMPS's SPH, granular and heat packages are other schemes; export scenes of central pair potentials",
                ));
                continue;
            }
        };
        if !active(p.interaction) {
            continue;
        }
        kernels.push((p, pot));
    }
    if kernels.len() > 16 {
        errors.push(refuse(
            loc.scene(),
            "more than 16 pair kernels",
            "merge kernels of the same potential",
        ));
    }
    let exclusion = kernels.first().map(|(p, _)| p.exclude).unwrap_or_default();
    for (p, _) in &kernels {
        if p.exclude != exclusion {
            errors.push(refuse(
                span_of(p.interaction),
                "this kernel excludes other pairs than the first kernel does",
                "LAMMPS's `special_bonds` apply to every pair style: give every kernel the same `exclude`",
            ));
        }
    }

    // Classes → LAMMPS types.
    let mut sides = vec![0u32; n];
    for (k, (p, _)) in kernels.iter().enumerate() {
        for i in members(&p.a, n) {
            sides[i as usize] |= 1 << (2 * k);
        }
        for i in members(&p.b, n) {
            sides[i as usize] |= 1 << (2 * k + 1);
        }
    }
    let mut classes: Vec<Class> = Vec::new();
    let mut class_of: HashMap<Class, usize> = HashMap::new();
    let mut types = Vec::with_capacity(n);
    for i in 0..n {
        let c = Class {
            kind: model.particles.kind[i],
            frozen: frozen[i],
            sides: sides[i],
        };
        let t = *class_of.entry(c).or_insert_with(|| {
            classes.push(c);
            classes.len()
        });
        types.push(t);
    }
    let nt = classes.len();

    // Bonds, angles, dihedrals as LAMMPS types.
    let mut bond_types: Vec<(&str, String)> = Vec::new();
    let mut bonds: Vec<Topo<2>> = Vec::new();
    for b in &model.bonds {
        match b.style {
            BondStyle::Rigid { .. } => errors.push(refuse(
                span_of(b.interaction),
                "a rigid bond (SHAKE/RATTLE to 1e-12)",
                "LAMMPS's `fix rattle` holds bonds to its own tolerance and algorithm, not dmp's; use `bond harmonic` with a stiff k to export",
            )),
            BondStyle::Potential(p) => {
                if !active(b.interaction) {
                    continue;
                }
                let c = bond_coeffs(&p);
                let t = match bond_types.iter().position(|x| *x == c) {
                    Some(t) => t,
                    None => {
                        bond_types.push(c);
                        bond_types.len() - 1
                    }
                };
                bonds.push(Topo {
                    id: bonds.len() as u64 + 1,
                    kind: t + 1,
                    atoms: [b.i as u64 + 1, b.j as u64 + 1],
                    line: 0,
                });
            }
        }
    }
    let mut angle_types: Vec<(&str, String)> = Vec::new();
    let mut angles: Vec<Topo<3>> = Vec::new();
    let (mut unfloored, mut other_floor) = (0usize, 0usize);
    for a in &model.angles {
        if !active(a.interaction) {
            continue;
        }
        let c = match a.potential {
            Angle::Harmonic(h) => {
                if h.sin_floor == 0.0 {
                    unfloored += 1;
                } else if h.sin_floor != 1e-3 {
                    other_floor += 1;
                }
                (
                    "harmonic",
                    format!("{} {}", num(0.5 * h.k), num(h.theta0.to_degrees())),
                )
            }
            Angle::Cosine(c) => {
                if (c.theta0 - std::f64::consts::PI).abs() > 1e-12 {
                    errors.push(refuse(
                        span_of(a.interaction),
                        "`angle cosine` with θ0 other than 180°",
                        "LAMMPS's `angle_style cosine` is K (1 + cos θ), θ0 = 180°; `cosine/shift` is in the EXTRA-MOLECULE package, which Debian's LAMMPS lacks",
                    ));
                    continue;
                }
                ("cosine", num(c.k))
            }
        };
        let t = match angle_types.iter().position(|x| *x == c) {
            Some(t) => t,
            None => {
                angle_types.push(c);
                angle_types.len() - 1
            }
        };
        angles.push(Topo {
            id: angles.len() as u64 + 1,
            kind: t + 1,
            atoms: [a.i as u64 + 1, a.j as u64 + 1, a.l as u64 + 1],
            line: 0,
        });
    }
    if unfloored > 0 {
        notes.push(format!(
            "{unfloored} harmonic angle(s) without `sin_floor 1e-3`: LAMMPS replaces sin θ by 1e-3 where smaller, so their forces differ from dmp's wherever a joint is within 0.06° of straight (or folded); write `sin_floor 1e-3` to follow LAMMPS exactly"
        ));
    }
    if other_floor > 0 {
        notes.push(format!(
            "{other_floor} harmonic angle(s) with a `sin_floor` other than LAMMPS's 1e-3: their forces differ where sin θ is below the larger floor"
        ));
    }
    let mut dihedral_types: Vec<(&str, String)> = Vec::new();
    let mut dihedrals: Vec<Topo<4>> = Vec::new();
    for d in &model.dihedrals {
        if !active(d.interaction) {
            continue;
        }
        let c = match d.potential {
            Dihedral::Cosine(c) => match whole_degrees(c.phi0) {
                Some(deg) if deg == 0 || deg.abs() == 180 => (
                    "charmm",
                    format!("{} {} {} 0.0", num(c.k), c.n as i64, deg.abs()),
                ),
                _ => {
                    errors.push(refuse(
                        span_of(d.interaction),
                        "`dihedral cosine` with a phase other than 0° or 180°",
                        "LAMMPS's `dihedral_style charmm` takes a whole number of degrees and measures the torsion with its own sign; dmp exports φ0 = 0° and 180° only",
                    ));
                    continue;
                }
            },
            Dihedral::Harmonic(_) => {
                errors.push(refuse(
                    span_of(d.interaction),
                    "`dihedral harmonic`, ½ k (φ − φ0)²",
                    "LAMMPS's `dihedral_style quadratic` is in the EXTRA-MOLECULE package, which Debian's LAMMPS lacks",
                ));
                continue;
            }
        };
        let t = match dihedral_types.iter().position(|x| *x == c) {
            Some(t) => t,
            None => {
                dihedral_types.push(c);
                dihedral_types.len() - 1
            }
        };
        dihedrals.push(Topo {
            id: dihedrals.len() as u64 + 1,
            kind: t + 1,
            atoms: [
                d.i as u64 + 1,
                d.j as u64 + 1,
                d.k as u64 + 1,
                d.l as u64 + 1,
            ],
            line: 0,
        });
    }

    // Exclusions: LAMMPS's special neighbours come from the bonds; dmp's
    // `angles` are the outer pairs of the angles. They must agree.
    if exclusion.angles && !kernels.is_empty() {
        let mut nb: Vec<BTreeSet<u64>> = vec![BTreeSet::new(); n + 1];
        for b in &bonds {
            nb[b.atoms[0] as usize].insert(b.atoms[1]);
            nb[b.atoms[1] as usize].insert(b.atoms[0]);
        }
        let mut from_bonds = BTreeSet::new();
        for (j, set) in nb.iter().enumerate() {
            for &i in set {
                for &l in set {
                    if i < l && !nb[i as usize].contains(&l) && i != l {
                        from_bonds.insert((i, l));
                    }
                }
            }
            let _ = j;
        }
        let from_angles: BTreeSet<(u64, u64)> = angles
            .iter()
            .map(|a| (a.atoms[0].min(a.atoms[2]), a.atoms[0].max(a.atoms[2])))
            .filter(|(i, l)| !nb[*i as usize].contains(l))
            .collect();
        if from_bonds != from_angles {
            errors.push(refuse(
                span_of(kernels[0].0.interaction),
                "`exclude angles`: the angles' outer pairs are not the bonds' 1–3 neighbours",
                "LAMMPS's `special_bonds` finds 1–3 pairs from the bonds; export when every two-bond path carries an angle and every angle runs along two bonds",
            ));
        }
    }

    // Fixes.
    let mut fixes: Vec<FixCmd> = Vec::new();
    let mut fix_ids: HashMap<u32, Vec<usize>> = HashMap::new();
    let mut used_ids: BTreeSet<String> = ["nve", "enforce2d", "walls"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let mut langevin_on: BTreeSet<u32> = BTreeSet::new();
    let mut seed = 4928459u64;
    for f in &model.fixes {
        let it = &model.interactions[f.interaction as usize];
        let on: Vec<u32> = members(&f.on, n)
            .into_iter()
            .filter(|&i| !frozen[i as usize])
            .collect();
        let base = {
            let b = ident(&it.name);
            if b.is_empty() || b.starts_with(|c: char| c.is_ascii_digit()) {
                format!("f_{b}")
            } else {
                b
            }
        };
        let mut id_for = |suffix: &str| {
            let mut id = format!("{base}{suffix}");
            let mut k = 2;
            while used_ids.contains(&id) {
                id = format!("{base}{suffix}_{k}");
                k += 1;
            }
            used_ids.insert(id.clone());
            id
        };
        let mut cmds: Vec<(String, Vec<u32>, String)> = Vec::new();
        match f.style {
            FixStyle::Freeze => continue,
            FixStyle::Hold { .. } => {
                errors.push(refuse(
                    it.span,
                    "`fix hold` holds a particle property: LAMMPS's particles carry none of dmp's",
                    "export a scene without properties",
                ));
                continue;
            }
            FixStyle::Langevin { temperature, gamma } => {
                if on.iter().any(|i| langevin_on.contains(i)) {
                    errors.push(refuse(
                        it.span,
                        "a particle in two Langevin baths",
                        "give each particle one `fix langevin`",
                    ));
                    continue;
                }
                langevin_on.extend(on.iter().copied());
                // LAMMPS's damping is a time, m/γ, per type: the first type's,
                // scaled for the others.
                let mut ts: Vec<usize> = on.iter().map(|&i| types[i as usize]).collect();
                ts.sort_unstable();
                ts.dedup();
                let mass = |t: usize| model.types[classes[t - 1].kind as usize].mass;
                let (m0, damp) = match ts.first() {
                    Some(&t) => (mass(t), mass(t) / gamma),
                    None => continue,
                };
                let mut args = format!(
                    "langevin {} {} {} {seed}",
                    num(temperature),
                    num(temperature),
                    num(damp)
                );
                seed += 1;
                let scaled: Vec<String> = ts
                    .iter()
                    .filter(|&&t| mass(t) != m0)
                    .map(|&t| format!("{t} {}", num(mass(t) / m0)))
                    .collect();
                if !scaled.is_empty() {
                    let _ = write!(args, " scale {}", scaled.join(" scale "));
                }
                cmds.push((id_for(""), on.clone(), args));
            }
            FixStyle::Body(body) => match body {
                Fix::Tether(t) => {
                    if (!it.active && switched.contains(&f.interaction))
                        || events
                            .values()
                            .flatten()
                            .any(|&(x, on)| x == f.interaction && on)
                    {
                        errors.push(refuse(
                            it.span,
                            "a tether switched on during the run",
                            "LAMMPS's `fix spring/self` anchors at the positions where it is defined, dmp's tether at the start: switch tethers off only",
                        ));
                        continue;
                    }
                    cmds.push((id_for(""), on.clone(), format!("spring/self {}", num(t.k))));
                }
                Fix::Force(x) => cmds.push((
                    id_for(""),
                    on.clone(),
                    format!(
                        "addforce {} {} {}",
                        num(x.force[0]),
                        num(x.force[1]),
                        num(x.force[2])
                    ),
                )),
                Fix::Accel(a) => {
                    // m · a per mass, as dmp computes it.
                    let mut by_mass: BTreeMap<u64, Vec<u32>> = BTreeMap::new();
                    for &i in &on {
                        let m = model.types[model.particles.kind[i as usize] as usize].mass;
                        by_mass.entry(m.to_bits()).or_default().push(i);
                    }
                    let many = by_mass.len() > 1;
                    for (k, (m, group)) in by_mass.into_iter().enumerate() {
                        let m = f64::from_bits(m);
                        let suffix = if many {
                            format!("_m{}", k + 1)
                        } else {
                            String::new()
                        };
                        cmds.push((
                            id_for(&suffix),
                            group,
                            format!(
                                "addforce {} {} {}",
                                num(m * a.accel[0]),
                                num(m * a.accel[1]),
                                num(m * a.accel[2])
                            ),
                        ));
                    }
                }
                Fix::Drag(_) | Fix::Stokes(_) => {
                    let Some((gamma, flow)) = body.drag() else {
                        continue;
                    };
                    cmds.push((id_for(""), on.clone(), format!("viscous {}", num(gamma))));
                    if flow != [0.0; 3] {
                        cmds.push((
                            id_for("_flow"),
                            on.clone(),
                            format!(
                                "addforce {} {} {}",
                                num(gamma * flow[0]),
                                num(gamma * flow[1]),
                                num(gamma * flow[2])
                            ),
                        ));
                    }
                }
            },
        }
        if !it.active && !switched.contains(&f.interaction) {
            continue;
        }
        for (id, group, args) in cmds {
            if group.is_empty() {
                continue;
            }
            fix_ids.entry(f.interaction).or_default().push(fixes.len());
            fixes.push(FixCmd { id, group, args });
        }
    }
    if !langevin_on.is_empty() {
        notes.push(
            "`fix langevin`: LAMMPS's bath adds a random and a drag force each step, dmp's takes exact Ornstein–Uhlenbeck half steps (OBABO), with other random numbers: the same temperature and diffusion, not the same trajectory".into(),
        );
    }
    if !events.is_empty() {
        notes.push(
            "switches: LAMMPS turns a fix off or on between two runs, so the step of the switch kicks the second half-step with the old forces, where dmp uses the new ones (one half-step's difference)".into(),
        );
    }
    if !model.sensors.is_empty() || !model.networks.is_empty() || !model.experiments.is_empty() {
        notes.push(
            "sensors, networks and experiments are dmp's outputs and learning: not exported (the dumps hold the state)".into(),
        );
    }

    // Groups: the mobile particles, and one per distinct fix membership.
    let mobile: Vec<u32> = (0..n as u32).filter(|&i| !frozen[i as usize]).collect();
    let mut groups: Vec<Vec<u32>> = Vec::new();
    for f in &fixes {
        if !groups.contains(&f.group) && f.group != mobile {
            groups.push(f.group.clone());
        }
    }
    if groups.len() + 3 > MAX_GROUPS {
        errors.push(refuse(
            loc.scene(),
            format!(
                "the fixes act on {} different sets of particles",
                groups.len()
            ),
            "LAMMPS has at most 32 groups: merge fixes that act on overlapping sets",
        ));
    }

    if !errors.is_empty() {
        // One report per statement (a statement placed many times, or
        // joining many tuples, is one problem).
        let mut seen = BTreeSet::new();
        errors
            .retain(|d| seen.insert((d.span.file.0, d.span.start, d.span.end, d.message.clone())));
        return Err(errors);
    }

    // The box.
    let geom = crate::engine::geometry::Geometry::new(sc);
    let mut pos = model.particles.position.clone();
    let mut vel: Vec<[f64; 3]> = model.particles.velocity.clone();
    for i in 0..n {
        if geom.confines() {
            geom.confine(&mut pos[i], &mut vel[i]);
        }
        if frozen[i] {
            vel[i] = [0.0; 3];
        }
    }
    let cutoff = kernels.iter().map(|(_, p)| p.cutoff()).fold(0.0, f64::max);
    let skin = if sc.skin > 0.0 { sc.skin } else { 0.3 * cutoff };
    let mut span_bonded = 0f64;
    let dist = |a: u64, b: u64| {
        let d = geom.delta(pos[a as usize - 1], pos[b as usize - 1]);
        (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
    };
    for b in &bonds {
        span_bonded = span_bonded.max(dist(b.atoms[0], b.atoms[1]));
    }
    for a in &angles {
        span_bonded = span_bonded.max(dist(a.atoms[0], a.atoms[2]));
    }
    for d in &dihedrals {
        for (x, y) in [(0, 3), (0, 2), (1, 3)] {
            span_bonded = span_bonded.max(dist(d.atoms[x], d.atoms[y]));
        }
    }
    let mut extent = [[f64::INFINITY, f64::NEG_INFINITY]; 3];
    for p in &pos {
        for k in 0..3 {
            extent[k][0] = extent[k][0].min(p[k]);
            extent[k][1] = extent[k][1].max(p[k]);
        }
    }
    let scale = (0..sc.dimension)
        .map(|k| extent[k][1] - extent[k][0])
        .fold(cutoff.max(span_bonded), f64::max)
        .max(1e-12);
    let mut bounds = [[-0.5 * scale, 0.5 * scale]; 3];
    let mut boundary = ["p"; 3];
    let mut walls = Vec::new();
    for k in 0..sc.dimension {
        let a = sc.axes[k];
        let axis = ["x", "y", "z"][k];
        let pad = 0.05 * scale + skin;
        match a.boundary {
            Boundary::Periodic => bounds[k] = [a.lo, a.hi],
            Boundary::Reflect => {
                boundary[k] = "f";
                bounds[k] = [a.lo, a.hi];
                walls.push(format!("{axis}lo EDGE {axis}hi EDGE"));
            }
            Boundary::Open => {
                boundary[k] = "m";
                let lo = if a.lo.is_finite() {
                    a.lo.min(extent[k][0])
                } else {
                    extent[k][0] - pad
                };
                let hi = if a.hi.is_finite() {
                    a.hi.max(extent[k][1])
                } else {
                    extent[k][1] + pad
                };
                bounds[k] = if lo.is_finite() && hi.is_finite() {
                    [lo, hi]
                } else {
                    [-pad, pad]
                };
            }
        }
    }
    if sc.dimension == 2 {
        bounds[2] = [-0.5 * scale, 0.5 * scale];
    }

    // The data file.
    let style = if bonds.is_empty() && angles.is_empty() && dihedrals.is_empty() {
        AtomStyle::Atomic
    } else {
        AtomStyle::Molecular
    };
    let data = DataFile {
        title: format!(
            "LAMMPS data file of dmp scene `{}` (units si), written by dmp export lammps",
            sc.name
        ),
        style,
        atom_types: nt,
        bond_types: bond_types.len(),
        angle_types: angle_types.len(),
        dihedral_types: dihedral_types.len(),
        improper_types: 0,
        bounds,
        tilt: [0.0; 3],
        tilt_line: None,
        masses: classes
            .iter()
            .map(|c| Some(model.types[c.kind as usize].mass))
            .collect(),
        type_names: classes
            .iter()
            .map(|c| {
                let t = &model.types[c.kind as usize];
                Some(format!(
                    "dmp type `{}`{}{}",
                    t.name,
                    if c.frozen { ", frozen" } else { "" },
                    if c.sides != 0 {
                        format!(", kernel sides {:#b}", c.sides)
                    } else {
                        String::new()
                    }
                ))
            })
            .collect(),
        atoms: (0..n)
            .map(|i| Atom {
                id: i as u64 + 1,
                molecule: 0,
                kind: types[i],
                charge: 0.0,
                x: pos[i],
                image: [0; 3],
                line: 0,
            })
            .collect(),
        velocities: if vel.iter().any(|v| *v != [0.0; 3]) {
            (0..n).map(|i| (i as u64 + 1, vel[i])).collect()
        } else {
            Vec::new()
        },
        bonds,
        angles,
        dihedrals,
        impropers: Vec::new(),
        coeffs: Vec::new(),
        skipped: Vec::new(),
    };

    // The input script.
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# LAMMPS input of dmp scene `{}` (source hash {}), written by dmp export lammps.",
        sc.name, sc.hash
    );
    let _ = writeln!(
        s,
        "# lmp -in in.lammps writes {DUMP_STEP0} (the state and forces at step 0) and {DUMP_LAST} (after step {total}):"
    );
    let _ = writeln!(
        s,
        "# id x y z vx vy vz fx fy fz, SI, sorted by id; atom i + 1 is dmp's particle i."
    );
    for note in &notes {
        let _ = writeln!(s, "# note: {note}");
    }
    for (t, c) in classes.iter().enumerate() {
        let ty = &model.types[c.kind as usize];
        let _ = writeln!(
            s,
            "# type {}: dmp type `{}`{}",
            t + 1,
            ty.name,
            if c.frozen { " (frozen)" } else { "" }
        );
    }
    let _ = writeln!(s, "\nunits           si");
    let _ = writeln!(s, "dimension       {}", sc.dimension);
    let _ = writeln!(
        s,
        "boundary        {} {} {}",
        boundary[0], boundary[1], boundary[2]
    );
    let _ = writeln!(s, "atom_style      {}", style.name());
    let _ = writeln!(s, "atom_modify     map array");
    let _ = writeln!(s, "read_data       data.lammps");

    // Pairs.
    let mut excluded_types: BTreeSet<(usize, usize)> = BTreeSet::new();
    if !kernels.is_empty() {
        let joins = |k: usize, i: usize, j: usize| {
            let (a, b) = (1u32 << (2 * k), 1u32 << (2 * k + 1));
            let (ci, cj) = (classes[i].sides, classes[j].sides);
            (ci & a != 0 && cj & b != 0) || (ci & b != 0 && cj & a != 0)
        };
        let mut per_pair: BTreeMap<(usize, usize), Vec<usize>> = BTreeMap::new();
        let mut overlap = false;
        for i in 0..nt {
            for j in i..nt {
                let ks: Vec<usize> = (0..kernels.len()).filter(|&k| joins(k, i, j)).collect();
                overlap |= ks.len() > 1;
                if (classes[i].frozen && classes[j].frozen) || ks.is_empty() {
                    excluded_types.insert((i + 1, j + 1));
                }
                per_pair.insert((i, j), ks);
            }
        }
        let styles: Vec<(&str, String, String, bool)> =
            kernels.iter().map(|(_, p)| pair_coeffs(p)).collect();
        let one_style = styles.iter().all(|x| x.0 == styles[0].0)
            && (styles[0].0 != "yukawa" || styles.iter().all(|x| x.1 == styles[0].1));
        let shift = styles.iter().any(|x| x.3);
        if one_style && !overlap {
            let global = styles
                .iter()
                .map(|x| x.1.clone())
                .max_by(|a, b| {
                    let last = |s: &str| {
                        s.split(' ')
                            .next_back()
                            .and_then(|w| w.parse::<f64>().ok())
                            .unwrap_or(0.0)
                    };
                    last(a).total_cmp(&last(b))
                })
                .unwrap_or_default();
            let _ = writeln!(s, "\npair_style      {} {global}", styles[0].0);
            for ((i, j), ks) in &per_pair {
                let coeffs = match ks.first() {
                    Some(&k) => styles[k].2.clone(),
                    None => zero_coeffs(&kernels[0].1),
                };
                let _ = writeln!(s, "pair_coeff      {} {} {coeffs}", i + 1, j + 1);
            }
        } else {
            let mut count: HashMap<&str, usize> = HashMap::new();
            for x in &styles {
                *count.entry(x.0).or_default() += 1;
            }
            let mut seen: HashMap<&str, usize> = HashMap::new();
            let mut names = Vec::new();
            for x in &styles {
                let k = seen.entry(x.0).or_default();
                *k += 1;
                names.push(if count[x.0] > 1 {
                    format!("{} {}", x.0, k)
                } else {
                    x.0.to_string()
                });
            }
            let _ = writeln!(
                s,
                "\npair_style      hybrid/overlay {}",
                styles
                    .iter()
                    .map(|x| format!("{} {}", x.0, x.1))
                    .collect::<Vec<_>>()
                    .join(" ")
            );
            for ((i, j), ks) in &per_pair {
                if ks.is_empty() {
                    let _ = writeln!(s, "pair_coeff      {} {} none", i + 1, j + 1);
                }
                for &k in ks {
                    let _ = writeln!(
                        s,
                        "pair_coeff      {} {} {} {}",
                        i + 1,
                        j + 1,
                        names[k],
                        styles[k].2
                    );
                }
            }
        }
        if shift {
            let _ = writeln!(s, "pair_modify     shift yes");
        }
    }
    if !data.bonds.is_empty() || !kernels.is_empty() {
        let w = |x: bool| if x { "0.0" } else { "1.0" };
        let _ = writeln!(
            s,
            "special_bonds   lj {} {} 1.0",
            w(exclusion.bonded && !kernels.is_empty()),
            w(exclusion.angles && !kernels.is_empty())
        );
    }
    let styled = |s: &mut String, what: &str, types: &[(&str, String)]| {
        if types.is_empty() {
            return;
        }
        let hybrid = types.iter().any(|t| t.0 != types[0].0);
        let mut all: Vec<&str> = types.iter().map(|t| t.0).collect();
        all.sort_unstable();
        all.dedup();
        if hybrid {
            let _ = writeln!(
                s,
                "{what}_style{} hybrid {}",
                " ".repeat(10 - what.len()),
                all.join(" ")
            );
        } else {
            let _ = writeln!(
                s,
                "{what}_style{} {}",
                " ".repeat(10 - what.len()),
                types[0].0
            );
        }
        for (k, (st, c)) in types.iter().enumerate() {
            let _ = writeln!(
                s,
                "{what}_coeff{} {} {}{c}",
                " ".repeat(10 - what.len()),
                k + 1,
                if hybrid {
                    format!("{st} ")
                } else {
                    String::new()
                }
            );
        }
    };
    styled(&mut s, "bond", &bond_types);
    styled(&mut s, "angle", &angle_types);
    styled(&mut s, "dihedral", &dihedral_types);

    let comm = (cutoff + skin).max(1.5 * span_bonded + skin);
    let nskin = if skin > 0.0 {
        skin
    } else {
        (0.1 * scale).max(1e-12)
    };
    let _ = writeln!(s, "\nneighbor        {} bin", num(nskin));
    let _ = writeln!(s, "neigh_modify    every 1 delay 0 check yes");
    for (i, j) in &excluded_types {
        let _ = writeln!(s, "neigh_modify    exclude type {i} {j}");
    }
    if span_bonded > 0.0 {
        let _ = writeln!(s, "comm_modify     cutoff {}", num(comm));
    }

    // Groups and fixes.
    let _ = writeln!(s);
    let group_lines = |s: &mut String, name: &str, members: &[u32]| {
        let r = id_ranges(members);
        for chunk in r.chunks(40) {
            let _ = writeln!(s, "group           {name} id {}", chunk.join(" "));
        }
    };
    let mobile_group = if mobile.len() == n {
        "all".to_string()
    } else {
        if mobile.is_empty() {
            let _ = writeln!(s, "group           mobile empty");
        } else {
            group_lines(&mut s, "mobile", &mobile);
        }
        "mobile".into()
    };
    for (k, g) in groups.iter().enumerate() {
        group_lines(&mut s, &format!("g{}", k + 1), g);
    }
    let group_of = |m: &Vec<u32>| {
        if *m == mobile {
            mobile_group.clone()
        } else {
            format!(
                "g{}",
                groups.iter().position(|g| g == m).map_or(0, |k| k + 1)
            )
        }
    };
    if !mobile.is_empty() {
        let _ = writeln!(s, "fix             nve {mobile_group} nve");
    }
    let initially = |fi: usize| {
        fix_ids
            .iter()
            .find(|(_, v)| v.contains(&fi))
            .is_none_or(|(&i, _)| active(i))
    };
    for (k, f) in fixes.iter().enumerate() {
        if initially(k) {
            let _ = writeln!(
                s,
                "fix             {} {} {}",
                f.id,
                group_of(&f.group),
                f.args
            );
        }
    }
    if !walls.is_empty() && !mobile.is_empty() {
        let _ = writeln!(
            s,
            "fix             walls {mobile_group} wall/reflect {}",
            walls.join(" ")
        );
    }
    if sc.dimension == 2 {
        let _ = writeln!(s, "fix             enforce2d all enforce2d");
    }
    let _ = writeln!(s, "\ntimestep        {}", num(sc.timestep));
    let _ = writeln!(s, "thermo_style    custom step time pe ke etotal");
    let _ = writeln!(s, "thermo_modify   norm no format float %.17g");
    let _ = writeln!(s, "thermo          {}", total.clamp(1, 10000));
    let dump = |s: &mut String, file: &str| {
        let _ = writeln!(
            s,
            "write_dump      all custom {file} id x y z vx vy vz fx fy fz modify sort id format float %.17g"
        );
    };
    let _ = writeln!(s, "\nrun             0");
    dump(&mut s, DUMP_STEP0);
    let mut done = 0u64;
    for (&step, changes) in &events {
        let _ = writeln!(s, "run             {}", step - done);
        done = step;
        for &(i, on) in changes {
            for &k in fix_ids.get(&i).map(Vec::as_slice).unwrap_or(&[]) {
                let f = &fixes[k];
                if on {
                    let _ = writeln!(
                        s,
                        "fix             {} {} {}",
                        f.id,
                        group_of(&f.group),
                        f.args
                    );
                } else {
                    let _ = writeln!(s, "unfix           {}", f.id);
                }
            }
        }
        if sc.dimension == 2 && changes.iter().any(|c| c.1) {
            // enforce2d acts after every other force fix.
            let _ = writeln!(s, "unfix           enforce2d");
            let _ = writeln!(s, "fix             enforce2d all enforce2d");
        }
    }
    if total > done {
        let _ = writeln!(s, "run             {}", total - done);
    }
    dump(&mut s, DUMP_LAST);

    Ok(Export {
        data: data.to_text(),
        input: s,
        notes,
        types,
    })
}
