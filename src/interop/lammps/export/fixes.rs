//! The fixes: dmp's fixes as LAMMPS fix commands on groups of particles
//! (the Langevin bath's damping per type, forces per mass), the groups they
//! need, their lines in the input, and the runs split at the switches.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;

use super::refusals::refuse;
use super::{id_ranges, ident, members, Exporter, FixCmd, DUMP_LAST, DUMP_STEP0, MAX_GROUPS};
use crate::interop::lammps::num;
use crate::model::FixStyle;
use crate::potentials::fixes::Fix;

/// A fix's commands before their groups are named: (ID, particles, style
/// and arguments).
type Cmds = Vec<(String, Vec<u32>, String)>;

/// The fix IDs taken.
struct FixIds(BTreeSet<String>);

impl FixIds {
    /// A new ID: `base` and `suffix`, numbered from 2 if taken.
    fn take(&mut self, base: &str, suffix: &str) -> String {
        let mut id = format!("{base}{suffix}");
        let mut k = 2;
        while self.0.contains(&id) {
            id = format!("{base}{suffix}_{k}");
            k += 1;
        }
        self.0.insert(id.clone());
        id
    }
}

/// What the fixes share: the IDs taken, the particles in a Langevin bath,
/// the next bath's seed.
struct FixState {
    ids: FixIds,
    langevin_on: BTreeSet<u32>,
    seed: u64,
}

impl Exporter<'_> {
    /// The fix commands of the active (or switched) fixes, and the notes
    /// on where LAMMPS's fixes do not follow dmp's.
    pub(super) fn fixes(&mut self) {
        let model = self.model;
        let mut state = FixState {
            ids: FixIds(
                ["nve", "enforce2d", "walls"]
                    .iter()
                    .map(|s| s.to_string())
                    .collect(),
            ),
            langevin_on: BTreeSet::new(),
            seed: 4928459,
        };
        for f in &model.fixes {
            let it = &model.interactions[f.interaction as usize];
            // The IDs are taken even for a fix that is off throughout.
            let Some(cmds) = self.fix_cmds(f, &mut state) else {
                continue;
            };
            if !it.active && !self.switched.contains(&f.interaction) {
                continue;
            }
            for (id, group, args) in cmds {
                if group.is_empty() {
                    continue;
                }
                self.fix_ids
                    .entry(f.interaction)
                    .or_default()
                    .push(self.fixes.len());
                self.fixes.push(FixCmd { id, group, args });
            }
        }
        if !state.langevin_on.is_empty() {
            self.notes.push(
                "`fix langevin`: LAMMPS's bath adds a random and a drag force each step, dmp's takes exact Ornstein–Uhlenbeck half steps (OBABO), with other random numbers: the same temperature and diffusion, not the same trajectory".into(),
            );
        }
        if !self.events.is_empty() {
            self.notes.push(
                "switches: LAMMPS turns a fix off or on between two runs, so the step of the switch kicks the second half-step with the old forces, where dmp uses the new ones (one half-step's difference)".into(),
            );
        }
        if !model.sensors.is_empty() || !model.networks.is_empty() || !model.experiments.is_empty()
        {
            self.notes.push(
                "sensors, networks and experiments are dmp's outputs and learning: not exported (the dumps hold the state)".into(),
            );
        }
    }

    /// One fix's commands on its moving particles; `None` for `fix freeze`
    /// (the integration groups hold it) and for what is refused.
    fn fix_cmds(&mut self, f: &crate::model::Fix, state: &mut FixState) -> Option<Cmds> {
        let (model, n, frozen) = (self.model, self.n, &self.frozen);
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
        let mut cmds: Cmds = Vec::new();
        match f.style {
            FixStyle::Freeze => return None,
            FixStyle::Hold { .. } => {
                self.errors.push(refuse(
                    it.span,
                    "`fix hold` holds a particle property: LAMMPS's particles carry none of dmp's",
                    "export a scene without properties",
                ));
                return None;
            }
            FixStyle::Langevin { temperature, gamma } => {
                if on.iter().any(|i| state.langevin_on.contains(i)) {
                    self.errors.push(refuse(
                        it.span,
                        "a particle in two Langevin baths",
                        "give each particle one `fix langevin`",
                    ));
                    return None;
                }
                state.langevin_on.extend(on.iter().copied());
                let args = self.langevin(&on, temperature, gamma, state.seed)?;
                state.seed += 1;
                cmds.push((state.ids.take(&base, ""), on.clone(), args));
            }
            FixStyle::Body(body) => match body {
                Fix::Tether(t) => {
                    if t.anchor.is_none()
                        && ((!it.active && self.switched.contains(&f.interaction))
                            || self
                                .events
                                .values()
                                .flatten()
                                .any(|&(x, on)| x == f.interaction && on))
                    {
                        self.errors.push(refuse(
                            it.span,
                            "a tether switched on during the run",
                            "LAMMPS's `fix spring/self` anchors at the positions where it is defined, dmp's tether at the start: switch tethers off only",
                        ));
                        return None;
                    }
                    let args = match t.anchor {
                        None => format!("spring/self {}", num(t.k)),
                        // LAMMPS's `spring tether` pulls the group's centre
                        // of mass: the same force only for one particle.
                        Some(a) if on.len() <= 1 => {
                            let z = if model.scene.dimension == 3 {
                                num(a[2])
                            } else {
                                "NULL".into()
                            };
                            format!(
                                "spring tether {} {} {} {z} 0.0",
                                num(t.k),
                                num(a[0]),
                                num(a[1])
                            )
                        }
                        Some(_) => {
                            self.errors.push(refuse(
                                it.span,
                                "a tether of several particles to one `anchor`",
                                "LAMMPS's `fix spring tether` pulls a group's centre of mass: give each particle its own `fix tether { anchor … }`",
                            ));
                            return None;
                        }
                    };
                    cmds.push((state.ids.take(&base, ""), on.clone(), args));
                }
                Fix::Force(x) => cmds.push((
                    state.ids.take(&base, ""),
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
                            state.ids.take(&base, &suffix),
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
                    let (gamma, flow) = body.drag()?;
                    cmds.push((
                        state.ids.take(&base, ""),
                        on.clone(),
                        format!("viscous {}", num(gamma)),
                    ));
                    if flow != [0.0; 3] {
                        cmds.push((
                            state.ids.take(&base, "_flow"),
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
        Some(cmds)
    }

    /// The arguments of a Langevin bath on `on`: LAMMPS's damping is a
    /// time, m/γ, per type: the first type's, scaled for the others.
    /// `None` when no particle of it moves.
    fn langevin(&self, on: &[u32], temperature: f64, gamma: f64, seed: u64) -> Option<String> {
        let (model, types, classes) = (self.model, &self.types, &self.classes);
        let mut ts: Vec<usize> = on.iter().map(|&i| types[i as usize]).collect();
        ts.sort_unstable();
        ts.dedup();
        let mass = |t: usize| model.types[classes[t - 1].kind as usize].mass;
        let (m0, damp) = match ts.first() {
            Some(&t) => (mass(t), mass(t) / gamma),
            None => return None,
        };
        let mut args = format!(
            "langevin {} {} {} {seed}",
            num(temperature),
            num(temperature),
            num(damp)
        );
        let scaled: Vec<String> = ts
            .iter()
            .filter(|&&t| mass(t) != m0)
            .map(|&t| format!("{t} {}", num(mass(t) / m0)))
            .collect();
        if !scaled.is_empty() {
            let _ = write!(args, " scale {}", scaled.join(" scale "));
        }
        Some(args)
    }

    /// The groups: the moving particles, and one per other set the fixes act
    /// on.
    pub(super) fn groups(&mut self) {
        let (n, frozen, fixes, loc) = (self.n, &self.frozen, &self.fixes, &self.loc);
        let mobile: Vec<u32> = (0..n as u32).filter(|&i| !frozen[i as usize]).collect();
        let mut groups: Vec<Vec<u32>> = Vec::new();
        for f in fixes {
            if !groups.contains(&f.group) && f.group != mobile {
                groups.push(f.group.clone());
            }
        }
        if groups.len() + 3 > MAX_GROUPS {
            self.errors.push(refuse(
                loc.scene(),
                format!(
                    "the fixes act on {} different sets of particles",
                    groups.len()
                ),
                "LAMMPS has at most 32 groups: merge fixes that act on overlapping sets",
            ));
        }
        self.mobile = mobile;
        self.groups = groups;
    }

    /// The group of the moving particles.
    fn mobile_group(&self) -> &'static str {
        if self.mobile.len() == self.n {
            "all"
        } else {
            "mobile"
        }
    }

    /// The group a fix acts on.
    fn group_of(&self, m: &[u32]) -> String {
        if m == self.mobile.as_slice() {
            self.mobile_group().to_string()
        } else {
            format!(
                "g{}",
                self.groups.iter().position(|g| g == m).map_or(0, |k| k + 1)
            )
        }
    }

    /// Whether fix command `fi` acts from the start (its interaction is
    /// active; commands of no interaction always).
    fn initially(&self, fi: usize) -> bool {
        self.fix_ids
            .iter()
            .find(|(_, v)| v.contains(&fi))
            .is_none_or(|(&i, _)| self.active(i))
    }

    /// The groups, the integrator on the moving particles, the fixes on
    /// from the start, the reflecting walls and `enforce2d`.
    pub(super) fn fix_lines(&self, s: &mut String, walls: &[String]) {
        let (n, mobile, groups, fixes) = (self.n, &self.mobile, &self.groups, &self.fixes);
        let sc = &self.model.scene;
        let mobile_group = self.mobile_group();
        let _ = writeln!(s);
        let group_lines = |s: &mut String, name: &str, members: &[u32]| {
            let r = id_ranges(members);
            for chunk in r.chunks(40) {
                let _ = writeln!(s, "group           {name} id {}", chunk.join(" "));
            }
        };
        if mobile.len() != n {
            if mobile.is_empty() {
                let _ = writeln!(s, "group           mobile empty");
            } else {
                group_lines(s, "mobile", mobile);
            }
        }
        for (k, g) in groups.iter().enumerate() {
            group_lines(s, &format!("g{}", k + 1), g);
        }
        if !mobile.is_empty() {
            let _ = writeln!(s, "fix             nve {mobile_group} nve");
        }
        for (k, f) in fixes.iter().enumerate() {
            if self.initially(k) {
                let _ = writeln!(
                    s,
                    "fix             {} {} {}",
                    f.id,
                    self.group_of(&f.group),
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
    }

    /// The runs, split at the switches (a fix `unfix`ed or defined again
    /// between two), with the dumps at step 0 and after the last step.
    pub(super) fn run_lines(&self, s: &mut String) {
        let (events, fix_ids, fixes) = (&self.events, &self.fix_ids, &self.fixes);
        let (sc, total) = (&self.model.scene, self.total);
        let _ = writeln!(s, "\nrun             0");
        dump(s, DUMP_STEP0);
        let mut done = 0u64;
        for (&step, changes) in events {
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
                            self.group_of(&f.group),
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
        dump(s, DUMP_LAST);
    }
}

/// A `write_dump` of everything `read_dump` reads, at full precision.
fn dump(s: &mut String, file: &str) {
    let _ = writeln!(
        s,
        "write_dump      all custom {file} id x y z vx vy vz fx fy fz modify sort id format float %.17g"
    );
}
