//! The scene written from the setup of the last `run`.

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::fmt::Write as _;

use super::{
    atom_list, atom_name, dmp_name, note, Coeff, Imported, Importer, Options, Style, Unmapped,
    INTEGRATORS,
};
use crate::interop::lammps::data::DataFile;
use crate::interop::lammps::{num, LammpsError};

/// Pair blocks and the type pairs that carry each.
type Blocks = BTreeMap<String, (&'static str, BTreeSet<(usize, usize)>)>;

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

/// One pair potential's dmp block (the body of `pair STYLE … { … }`).
type PairBlock = (&'static str, String, f64);

impl Importer {
    /// The pair block of type pair (i, j) from its LAMMPS coefficients,
    /// and its cutoff (SI); `None` when the pair has no force.
    fn pair_block(
        &self,
        style: &Style,
        args: &[String],
        at: &str,
    ) -> Result<Option<PairBlock>, String> {
        let u = self.units();
        let f = |k: usize, what: &str| -> Result<f64, String> {
            args.get(k)
                .ok_or(format!("{at}: `pair_coeff` lacks {what}"))?
                .parse::<f64>()
                .map_err(|_| format!("{at}: {what} `{}` is not a number", args[k]))
        };
        let g = |k: usize| -> Result<f64, String> {
            style
                .args
                .get(k)
                .ok_or(format!(
                    "{}: the pair style lacks its global cutoff",
                    style.cmd.at()
                ))?
                .parse::<f64>()
                .map_err(|_| format!("{}: `{}` is not a number", style.cmd.at(), style.args[k]))
        };
        let cut = |k: usize, global: usize| -> Result<f64, String> {
            match args.get(k) {
                Some(_) => f(k, "the cutoff"),
                None => g(global),
            }
        };
        Ok(match style.name.as_str() {
            "soft" => {
                let (a, rc) = (f(0, "A")? * u.energy, u.len(cut(1, 0)?));
                (a > 0.0).then(|| ("soft", format!("A {} J; rc {} m", num(a), num(rc)), rc))
            }
            "lj/cut" => {
                let (e, s, rc) = (
                    f(0, "epsilon")? * u.energy,
                    u.len(f(1, "sigma")?),
                    u.len(cut(2, 0)?),
                );
                (e > 0.0).then(|| {
                    (
                        "lj",
                        format!("epsilon {} J; sigma {} m; rc {} m", num(e), num(s), num(rc)),
                        rc,
                    )
                })
            }
            "morse" => {
                let (d0, al, r0, rc) = (
                    f(0, "D0")? * u.energy,
                    f(1, "alpha")? / u.length,
                    u.len(f(2, "r0")?),
                    u.len(cut(3, 0)?),
                );
                (d0 > 0.0).then(|| {
                    (
                        "morse",
                        format!(
                            "D0 {} J; alpha {} m^-1; r0 {} m; rc {} m",
                            num(d0),
                            num(al),
                            num(r0),
                            num(rc)
                        ),
                        rc,
                    )
                })
            }
            "yukawa" => {
                let kappa = g(0)? / u.length;
                let (a, rc) = (f(0, "A")? * u.energy * u.length, u.len(cut(1, 1)?));
                (a != 0.0).then(|| {
                    (
                        "yukawa",
                        format!(
                            "A {} J*m; kappa {} m^-1; rc {} m",
                            num(a),
                            num(kappa),
                            num(rc)
                        ),
                        rc,
                    )
                })
            }
            "gauss" => {
                let (a, b, rc) = (
                    f(0, "A")? * u.energy,
                    f(1, "B")? / (u.length * u.length),
                    u.len(cut(2, 0)?),
                );
                (a != 0.0 && b > 0.0).then(|| {
                    let sigma = (0.5 / b).sqrt();
                    (
                        "gauss",
                        format!("A {} J; sigma {} m; rc {} m", num(-a), num(sigma), num(rc)),
                        rc,
                    )
                })
            }
            _ => None,
        })
    }

    /// LAMMPS's mixing of an unset pair (i, j) from (i, i) and (j, j).
    fn mixed(
        &self,
        style: &str,
        a: &[String],
        b: &[String],
        global: &[String],
    ) -> Option<Vec<String>> {
        let mix = self.state.mix.as_str();
        let v = |s: &[String], k: usize| s.get(k).and_then(|x| x.parse::<f64>().ok());
        let distance = |x: f64, y: f64| match mix {
            "arithmetic" => 0.5 * (x + y),
            "sixthpower" => (0.5 * (x.powi(6) + y.powi(6))).powf(1.0 / 6.0),
            _ => (x * y).sqrt(),
        };
        let gcut = |k: usize| global.get(k).and_then(|x| x.parse::<f64>().ok());
        match style {
            "soft" => {
                let (ca, cb) = (v(a, 1).or(gcut(0))?, v(b, 1).or(gcut(0))?);
                Some(vec![
                    num((v(a, 0)? * v(b, 0)?).sqrt()),
                    num(distance(ca, cb)),
                ])
            }
            "yukawa" => {
                let (ca, cb) = (v(a, 1).or(gcut(1))?, v(b, 1).or(gcut(1))?);
                Some(vec![
                    num((v(a, 0)? * v(b, 0)?).sqrt()),
                    num(distance(ca, cb)),
                ])
            }
            "lj/cut" => {
                let (ea, sa, eb, sb) = (v(a, 0)?, v(a, 1)?, v(b, 0)?, v(b, 1)?);
                let (ca, cb) = (v(a, 2).or(gcut(0))?, v(b, 2).or(gcut(0))?);
                let e = if mix == "sixthpower" {
                    2.0 * (ea * eb).sqrt() * sa.powi(3) * sb.powi(3) / (sa.powi(6) + sb.powi(6))
                } else {
                    (ea * eb).sqrt()
                };
                Some(vec![num(e), num(distance(sa, sb)), num(distance(ca, cb))])
            }
            _ => None,
        }
    }

    pub(super) fn scene(mut self) -> Result<Imported, LammpsError> {
        let u = self.units();
        let st = self.state.clone();
        let mut d = st.data.clone().ok_or_else(|| LammpsError::Usage {
            message: "no data file was read".into(),
            help: None,
        })?;
        let dim = st.dimension;
        let nt = d.atom_types;
        let file = self.data_path.display().to_string();
        unwrap(&mut d, &st.boundary, dim);

        // Which atoms move: the integrating fixes' groups.
        let mut integrated: BTreeSet<u64> = BTreeSet::new();
        let mut any_integrator = false;
        let vel0: HashMap<u64, [f64; 3]> = d.velocities.iter().copied().collect();
        let velocity = |id: u64| {
            st.velocity
                .get(&id)
                .copied()
                .or_else(|| vel0.get(&id).copied())
                .unwrap_or([0.0; 3])
        };
        let mut still: BTreeSet<u64> = BTreeSet::new();
        for f in &st.fixes {
            let style = f.cmd.words[3].as_str();
            let g = &st.groups[&f.group];
            if INTEGRATORS.contains(&style) {
                any_integrator = true;
                integrated.extend(g.iter().copied());
                if style != "nve" {
                    note(
                        &mut self.unmapped,
                        &f.cmd,
                        format!("`fix {style}`: integrated as velocity Verlet (`fix nve`); its thermostat, barostat or rigid bodies are not mapped"),
                    );
                }
            }
            if style == "freeze" {
                still.extend(g.iter().copied());
            }
            if style == "setforce" {
                let w = &f.cmd.words[4..];
                let zero = w.len() >= 3
                    && w[..3].iter().enumerate().all(|(k, x)| {
                        x == "0"
                            || x == "0.0"
                            || x.parse::<f64>() == Ok(0.0)
                            || (x == "NULL" && k == 2 && dim == 2)
                    });
                if zero && g.iter().all(|&id| velocity(id) == [0.0; 3]) && w.len() == 3 {
                    still.extend(g.iter().copied());
                } else {
                    note(
                        &mut self.unmapped,
                        &f.cmd,
                        "`fix setforce` other than 0 0 0 on atoms at rest: not mapped",
                    );
                }
            }
        }
        if !any_integrator {
            if let Some((c, _)) = &st.run {
                note(&mut self.unmapped, c, "no `fix nve` (or other integrator): LAMMPS would move no atom; the scene moves them all");
            }
            integrated = st.groups["all"].clone();
        }
        let frozen = |id: u64| !integrated.contains(&id) || still.contains(&id);
        // Types: named after a group that is exactly that type, else the
        // Masses comment, else t<N>.
        let mut per_type = vec![0usize; nt + 1];
        let mut frozen_count = vec![0usize; nt + 1];
        for a in &d.atoms {
            per_type[a.kind] += 1;
            if frozen(a.id) {
                frozen_count[a.kind] += 1;
            }
        }
        let mut names: Vec<String> = Vec::with_capacity(nt + 1);
        names.push(String::new());
        let mut taken: BTreeSet<String> = BTreeSet::new();
        for t in 1..=nt {
            let whole = |g: &str| {
                st.groups.get(g).is_some_and(|s| {
                    s.len() == per_type[t]
                        && d.atoms
                            .iter()
                            .filter(|a| a.kind == t)
                            .all(|a| s.contains(&a.id))
                })
            };
            let candidates = st
                .type_groups
                .iter()
                .filter(|(g, k)| *k == t && whole(g))
                .map(|(g, _)| g.clone())
                .chain(d.type_names[t - 1].iter().map(|c| {
                    // A name in backquotes (as `dmp export` writes them), else
                    // the comment's first word.
                    match c.split('`').nth(1) {
                        Some(n) if c.matches('`').count() >= 2 => n.to_string(),
                        _ => c.split_whitespace().next().unwrap_or("").to_string(),
                    }
                }));
            let mut name = format!("t{t}");
            for c in candidates {
                if let Some(n) = dmp_name(&c) {
                    if !taken.contains(&n) && !atom_name(&n) {
                        name = n;
                        break;
                    }
                }
            }
            while taken.contains(&name) {
                name.push('_');
            }
            taken.insert(name.clone());
            names.push(name);
        }
        let type_frozen: Vec<bool> = (0..=nt)
            .map(|t| t > 0 && per_type[t] > 0 && frozen_count[t] == per_type[t])
            .collect();

        // A selection of a LAMMPS group: all, whole types, or atoms.
        let selection = |ids: &BTreeSet<u64>| -> (String, Option<Vec<usize>>) {
            if ids.len() == d.atoms.len() {
                return ("all".into(), Some((1..=nt).collect()));
            }
            let mut ts: Vec<usize> = Vec::new();
            let mut whole = true;
            for t in 1..=nt {
                let n = d
                    .atoms
                    .iter()
                    .filter(|a| a.kind == t && ids.contains(&a.id))
                    .count();
                if n == per_type[t] && n > 0 {
                    ts.push(t);
                } else if n > 0 {
                    whole = false;
                }
            }
            if whole && !ts.is_empty() {
                let s = ts
                    .iter()
                    .map(|&t| format!("type({})", names[t]))
                    .collect::<Vec<_>>()
                    .join(" + ");
                return (s, Some(ts));
            }
            let v: Vec<u64> = ids.iter().copied().collect();
            (atom_list(&v), None)
        };

        let mut out = String::new();
        let mut body = String::new();
        let mut counts = [d.atoms.len(), 0, 0, 0];

        // Pairs.
        let mut kernels = Vec::new();
        let mut max_cut = 0f64;
        if let Some(style) = &st.pair {
            let known = ["soft", "lj/cut", "morse", "yukawa", "gauss"];
            if ["none", "zero"].contains(&style.name.as_str()) {
            } else if !known.contains(&style.name.as_str()) {
                note(
                    &mut self.unmapped,
                    &style.cmd,
                    format!(
                        "pair style `{}`: dmp maps soft, lj/cut, morse, yukawa and gauss",
                        style.name
                    ),
                );
            } else {
                // The coefficients of each pair, the last given winning.
                let mut coeff: BTreeMap<(usize, usize), (Vec<String>, String)> = BTreeMap::new();
                for c in &st.pair_coeffs {
                    let (ri, rj) = (c.types[0], c.types.get(1).copied().unwrap_or(c.types[0]));
                    for i in ri.0..=ri.1 {
                        for j in rj.0..=rj.1 {
                            coeff.insert((i.min(j), i.max(j)), (c.args.clone(), c.at.clone()));
                        }
                    }
                }
                let mut blocks: Blocks = BTreeMap::new();
                let mut unset = Vec::new();
                for i in 1..=nt {
                    for j in i..=nt {
                        if per_type[i] == 0 || per_type[j] == 0 || st.excluded.contains(&(i, j)) {
                            continue;
                        }
                        let args = match coeff.get(&(i, j)) {
                            Some((a, at)) => Some((a.clone(), at.clone())),
                            None => match (coeff.get(&(i, i)), coeff.get(&(j, j))) {
                                (Some(a), Some(b)) => self
                                    .mixed(&style.name, &a.0, &b.0, &style.args)
                                    .map(|m| (m, format!("{} (mixed, {})", a.1, self.state.mix))),
                                _ => None,
                            },
                        };
                        let Some((args, at)) = args else {
                            unset.push(format!("{i}-{j}"));
                            continue;
                        };
                        match self.pair_block(style, &args, &at) {
                            Ok(Some((s, b, rc))) => {
                                max_cut = max_cut.max(rc);
                                blocks
                                    .entry(b)
                                    .or_insert((s, BTreeSet::new()))
                                    .1
                                    .insert((i, j));
                            }
                            Ok(None) => {}
                            Err(m) => return Err(style.cmd.error(m)),
                        }
                    }
                }
                if !unset.is_empty() {
                    note(
                        &mut self.unmapped,
                        &style.cmd,
                        format!("type pairs {} have no coefficients (LAMMPS would stop: all pair coeffs are not set)", unset.join(", ")),
                    );
                }
                // Frozen–frozen pairs never interact in dmp: they may be
                // covered or not.
                let dc = |i: usize, j: usize| type_frozen[i] && type_frozen[j];
                for (block, (s, pairs)) in &blocks {
                    let mut left: BTreeSet<(usize, usize)> =
                        pairs.iter().copied().filter(|&(i, j)| !dc(i, j)).collect();
                    if left.is_empty() {
                        continue;
                    }
                    let has =
                        |i: usize, j: usize| pairs.contains(&(i.min(j), i.max(j))) || dc(i, j);
                    // The largest set of types all of whose pairs carry this
                    // block, greedily: one `between A` kernel.
                    let mut clique: Vec<usize> = Vec::new();
                    for t in 1..=nt {
                        if per_type[t] > 0 && has(t, t) && clique.iter().all(|&c| has(c, t)) {
                            clique.push(t);
                        }
                    }
                    if clique.len() >= 2
                        || (clique.len() == 1 && left.contains(&(clique[0], clique[0])))
                    {
                        let sel = clique
                            .iter()
                            .map(|&t| format!("type({})", names[t]))
                            .collect::<Vec<_>>()
                            .join(" + ");
                        kernels.push((*s, format!("between {sel}"), block.clone()));
                        for &a in &clique {
                            for &b in &clique {
                                left.remove(&(a.min(b), a.max(b)));
                            }
                        }
                    }
                    // The rest row by row: `between type(i), partners`.
                    for i in 1..=nt {
                        let partners: Vec<usize> =
                            (i..=nt).filter(|&j| left.contains(&(i, j))).collect();
                        if partners.is_empty() {
                            continue;
                        }
                        for &j in &partners {
                            left.remove(&(i, j));
                        }
                        let sel = partners
                            .iter()
                            .map(|&t| format!("type({})", names[t]))
                            .collect::<Vec<_>>()
                            .join(" + ");
                        let between = if partners == [i] {
                            format!("between type({})", names[i])
                        } else {
                            format!("between type({}), {sel}", names[i])
                        };
                        kernels.push((*s, between, block.clone()));
                    }
                }
                if !st.pair_shift && blocks.values().any(|(s, _)| *s != "soft") {
                    note(
                        &mut self.unmapped,
                        &style.cmd,
                        "`pair_modify shift no`: dmp's lj, morse, yukawa and gauss are shifted to 0 at the cutoff; the forces are the same, the energies differ by a constant per pair in range",
                    );
                }
            }
        }

        // Exclusions from special_bonds.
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

        // Bonds, angles, dihedrals.
        let topo_style = |style: &Option<Style>, what: &str| -> Option<Style> {
            style.clone().or_else(|| {
                let _ = what;
                None
            })
        };
        let bond_style = topo_style(&st.bond, "bond");
        let mut bond_blocks: BTreeMap<usize, (String, String)> = BTreeMap::new();
        let coeffs_of = |list: &[Coeff], t: usize| {
            list.iter()
                .rev()
                .find(|c| c.types[0].0 <= t && t <= c.types[0].1)
                .cloned()
        };
        for t in 1..=d.bond_types {
            let Some(s) = &bond_style else { break };
            let Some(c) = coeffs_of(&st.bond_coeffs, t) else {
                note(
                    &mut self.unmapped,
                    &s.cmd,
                    format!("bond type {t} has no coefficients"),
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
            let v = |k: usize| args.get(k).and_then(|x| x.parse::<f64>().ok());
            if style == "harmonic" && v(0) == Some(0.0) {
                self.ignored.push(Unmapped {
                    at: c.at.clone(),
                    text: format!("bond type {t}: {style} {}", args.join(" ")),
                    why: "no force (K = 0)".into(),
                });
                continue;
            }
            let block = match (style.as_str(), v(0), v(1), v(2), v(3)) {
                ("harmonic", Some(k), Some(r0), _, _) => Some((
                    "harmonic",
                    format!(
                        "k {} N/m; length {} m",
                        num(2.0 * k * u.stiffness()),
                        num(u.len(r0))
                    ),
                )),
                ("fene", Some(k), Some(r0), Some(e), Some(s)) => Some((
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
                )),
                _ => None,
            };
            match block {
                Some((s, b)) => {
                    bond_blocks.insert(t, (s.to_string(), b));
                }
                None => self.unmapped.push(Unmapped {
                    at: c.at.clone(),
                    text: format!("bond type {t}: {style} {}", args.join(" ")),
                    why: "dmp maps bond styles harmonic and fene".into(),
                }),
            }
        }
        if bond_style.is_none() && !d.bonds.is_empty() {
            self.unmapped.push(Unmapped {
                at: file.clone(),
                text: format!("{} bonds", d.bonds.len()),
                why: "no bond_style: not mapped".into(),
            });
        }
        let mut angle_blocks: BTreeMap<usize, (String, String)> = BTreeMap::new();
        let floor = if self.opts.exact_angles {
            ""
        } else {
            "; sin_floor 1e-3"
        };
        for t in 1..=d.angle_types {
            let Some(s) = &st.angle else { break };
            let Some(c) = coeffs_of(&st.angle_coeffs, t) else {
                note(
                    &mut self.unmapped,
                    &s.cmd,
                    format!("angle type {t} has no coefficients"),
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
            let v = |k: usize| args.get(k).and_then(|x| x.parse::<f64>().ok());
            // θ0 as LAMMPS converts it: degrees / 180 · π.
            let rad = |deg: f64| deg / 180.0 * std::f64::consts::PI;
            if v(0) == Some(0.0) {
                self.ignored.push(Unmapped {
                    at: c.at.clone(),
                    text: format!("angle type {t}: {style} {}", args.join(" ")),
                    why: "no force (K = 0)".into(),
                });
                continue;
            }
            let block = match (style.as_str(), v(0), v(1)) {
                ("harmonic", Some(k), Some(th)) => Some((
                    "harmonic",
                    format!(
                        "k {} J; theta0 {} rad{floor}",
                        num(2.0 * k * u.energy),
                        num(rad(th))
                    ),
                )),
                ("charmm", Some(k), Some(th)) => {
                    if v(2).unwrap_or(0.0) != 0.0 {
                        self.unmapped.push(Unmapped {
                            at: c.at.clone(),
                            text: format!("angle type {t}: {style} {}", args.join(" ")),
                            why: "its Urey–Bradley term (a harmonic spring between the outer atoms): not mapped (the angle spring is)".into(),
                        });
                    }
                    Some((
                        "harmonic",
                        format!(
                            "k {} J; theta0 {} rad{floor}",
                            num(2.0 * k * u.energy),
                            num(rad(th))
                        ),
                    ))
                }
                ("cosine", Some(k), _) => Some((
                    "cosine",
                    format!("k {} J; theta0 180 deg", num(k * u.energy)),
                )),
                _ => None,
            };
            match block {
                Some((s, b)) => {
                    angle_blocks.insert(t, (s.to_string(), b));
                }
                None => self.unmapped.push(Unmapped {
                    at: c.at.clone(),
                    text: format!("angle type {t}: {style} {}", args.join(" ")),
                    why: "dmp maps angle styles harmonic, cosine and charmm".into(),
                }),
            }
        }
        if st.angle.is_none() && !d.angles.is_empty() {
            self.unmapped.push(Unmapped {
                at: file.clone(),
                text: format!("{} angles", d.angles.len()),
                why: "no angle_style: not mapped".into(),
            });
        }
        let mut dihedral_blocks: BTreeMap<usize, (String, String)> = BTreeMap::new();
        for t in 1..=d.dihedral_types {
            let Some(s) = &st.dihedral else { break };
            if dim == 2 {
                note(
                    &mut self.unmapped,
                    &s.cmd,
                    "dihedrals in a 2-D model: dmp has none in 2-D",
                );
                break;
            }
            let Some(c) = coeffs_of(&st.dihedral_coeffs, t) else {
                note(
                    &mut self.unmapped,
                    &s.cmd,
                    format!("dihedral type {t} has no coefficients"),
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
            let v = |k: usize| args.get(k).and_then(|x| x.parse::<f64>().ok());
            if v(0) == Some(0.0) {
                self.ignored.push(Unmapped {
                    at: c.at.clone(),
                    text: format!("dihedral type {t}: {style} {}", args.join(" ")),
                    why: "no force (K = 0)".into(),
                });
                continue;
            }
            let block = match (style.as_str(), v(0), v(1), v(2)) {
                ("charmm" | "charmmfsw", Some(k), Some(n), Some(deg)) if n >= 1.0 => {
                    // K < 0 is |K| with the phase turned by 180° (and a
                    // constant −2|K|).
                    let (k, deg) = if k < 0.0 {
                        (-k, (deg + 180.0) % 360.0)
                    } else {
                        (k, deg)
                    };
                    if v(3).unwrap_or(0.0) != 0.0 {
                        self.unmapped.push(Unmapped { at: c.at.clone(), text: format!("dihedral type {t}: {style} {}", args.join(" ")), why: "its 1–4 pair weight: dmp has no 1–4 pair terms (the torsion is mapped)".into() });
                    }
                    if deg != 0.0 && deg != 180.0 {
                        self.unmapped.push(Unmapped { at: c.at.clone(), text: format!("dihedral type {t}: {style} {}", args.join(" ")), why: "a phase other than 0 or 180: LAMMPS's torsion sign may be the opposite of dmp's (IUPAC)".into() });
                    }
                    Some(format!(
                        "k {} J; n {}; phi0 {} deg",
                        num(k * u.energy),
                        n as i64,
                        num(deg)
                    ))
                }
                ("harmonic", Some(k), Some(sign), Some(n)) if sign.abs() == 1.0 && n >= 1.0 => {
                    Some(format!(
                        "k {} J; n {}; phi0 {} deg",
                        num(k * u.energy),
                        n as i64,
                        if sign > 0.0 { 0 } else { 180 }
                    ))
                }
                _ => None,
            };
            match block {
                Some(b) => {
                    dihedral_blocks.insert(t, ("cosine".into(), b));
                }
                None => self.unmapped.push(Unmapped {
                    at: c.at.clone(),
                    text: format!("dihedral type {t}: {style} {}", args.join(" ")),
                    why: "dmp maps dihedral styles charmm and harmonic (as `dihedral cosine`)"
                        .into(),
                }),
            }
        }
        if st.dihedral.is_none() && !d.dihedrals.is_empty() {
            self.unmapped.push(Unmapped {
                at: file.clone(),
                text: format!("{} dihedrals", d.dihedrals.len()),
                why: "no dihedral_style: not mapped".into(),
            });
        }
        let ids: BTreeSet<u64> = d.atoms.iter().map(|a| a.id).collect();
        let check = |atoms: &[u64], line: usize| -> Result<(), LammpsError> {
            match atoms.iter().find(|a| !ids.contains(a)) {
                Some(a) => Err(LammpsError::Input {
                    file: file.clone(),
                    line,
                    message: format!("atom {a} is not in `Atoms`"),
                    help: None,
                }),
                None => Ok(()),
            }
        };
        let mut topo = String::new();
        for (t, (style, block)) in &bond_blocks {
            let tuples: Vec<[u64; 2]> = d
                .bonds
                .iter()
                .filter(|b| b.kind == *t)
                .map(|b| b.atoms)
                .collect();
            for b in d.bonds.iter().filter(|b| b.kind == *t) {
                check(&b.atoms, b.line)?;
            }
            counts[1] += tuples.len();
            let _ = writeln!(topo, "// bond type {t}: {} bonds", tuples.len());
            for ch in chains(&tuples) {
                let _ = writeln!(topo, "bond {style} along {} {{ {block} }}", atom_list(&ch));
            }
        }
        for (t, (style, block)) in &angle_blocks {
            let tuples: Vec<[u64; 3]> = d
                .angles
                .iter()
                .filter(|a| a.kind == *t)
                .map(|a| a.atoms)
                .collect();
            for a in d.angles.iter().filter(|a| a.kind == *t) {
                check(&a.atoms, a.line)?;
            }
            counts[2] += tuples.len();
            let _ = writeln!(topo, "// angle type {t}: {} angles", tuples.len());
            for ch in chains(&tuples) {
                let _ = writeln!(topo, "angle {style} along {} {{ {block} }}", atom_list(&ch));
            }
        }
        for (t, (style, block)) in &dihedral_blocks {
            let tuples: Vec<[u64; 4]> = d
                .dihedrals
                .iter()
                .filter(|a| a.kind == *t)
                .map(|a| a.atoms)
                .collect();
            for a in d.dihedrals.iter().filter(|a| a.kind == *t) {
                check(&a.atoms, a.line)?;
            }
            counts[3] += tuples.len();
            let _ = writeln!(topo, "// dihedral type {t}: {} dihedrals", tuples.len());
            for ch in chains(&tuples) {
                let _ = writeln!(
                    topo,
                    "dihedral {style} along {} {{ {block} }}",
                    atom_list(&ch)
                );
            }
        }

        // Fixes.
        let mut fixes = String::new();
        let mut groups_used: BTreeMap<String, BTreeSet<u64>> = BTreeMap::new();
        let mut reflect = [false; 3];
        let mut fix_names: BTreeSet<String> = BTreeSet::new();
        let on_of = |g: &str,
                     ids: &BTreeSet<u64>,
                     groups_used: &mut BTreeMap<String, BTreeSet<u64>>|
         -> String {
            let (sel, types) = selection(ids);
            if types.is_some() {
                return sel;
            }
            let mut name = dmp_name(g).unwrap_or_else(|| "group".into());
            if taken.contains(&name) || atom_name(&name) {
                name = format!("g_{name}");
            }
            groups_used.insert(name.clone(), ids.clone());
            name
        };
        for f in &st.fixes {
            let w = &f.cmd.words;
            let style = w[3].as_str();
            let ids = &st.groups[&f.group];
            let mobile: BTreeSet<u64> = ids.iter().copied().filter(|&i| !frozen(i)).collect();
            if INTEGRATORS.contains(&style) || ["setforce", "freeze", "enforce2d"].contains(&style)
            {
                continue;
            }
            let mut fname = dmp_name(&f.id)
                .map(|n| {
                    if f.id.starts_with(|c: char| c.is_ascii_digit()) {
                        format!("f{}", f.id)
                    } else {
                        n
                    }
                })
                .filter(|n| dmp_name(n).as_deref() == Some(n.as_str()))
                .unwrap_or_else(|| "fix".into());
            while fix_names.contains(&fname) || taken.contains(&fname) {
                fname.push('_');
            }
            fix_names.insert(fname.clone());
            let args = &w[4..];
            let v = |k: usize| args.get(k).and_then(|x| x.parse::<f64>().ok());
            let on = on_of(&f.group, ids, &mut groups_used);
            let vec3 = |x: [f64; 3], unit: &str| -> String {
                let n = if dim == 2 { 2 } else { 3 };
                format!(
                    "({})",
                    x[..n]
                        .iter()
                        .map(|v| format!("{} {unit}", num(*v)))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            };
            match style {
                "spring/self" => match (v(0), args.get(1).map_or("xyz", String::as_str)) {
                    (Some(k), axes) if axes == "xyz" || (dim == 2 && axes == "xy") => {
                        let _ = writeln!(
                            fixes,
                            "fix tether {fname} on {on} {{ k {} N/m }}",
                            num(k * u.stiffness())
                        );
                    }
                    _ => note(
                        &mut self.unmapped,
                        &f.cmd,
                        "a spring/self on some axes only: dmp's tether pulls on every axis",
                    ),
                },
                "viscous" => {
                    let Some(g) = v(0) else {
                        note(&mut self.unmapped, &f.cmd, "its damping is not a number");
                        continue;
                    };
                    let mut scale = vec![1.0; nt + 1];
                    let mut k = 1;
                    while k + 2 < args.len() + 1 && args.get(k).map(String::as_str) == Some("scale")
                    {
                        if let (Some(t), Some(r)) = (
                            args.get(k + 1).and_then(|x| x.parse::<usize>().ok()),
                            v(k + 2),
                        ) {
                            if t <= nt {
                                scale[t] = r;
                            }
                        }
                        k += 3;
                    }
                    if scale.iter().all(|&s| s == 1.0) {
                        let _ = writeln!(
                            fixes,
                            "fix drag {fname} on {on} {{ gamma {} kg/s }}",
                            num(g * u.damping())
                        );
                    } else {
                        for t in 1..=nt {
                            let sub: BTreeSet<u64> = d
                                .atoms
                                .iter()
                                .filter(|a| a.kind == t && ids.contains(&a.id))
                                .map(|a| a.id)
                                .collect();
                            if !sub.is_empty() {
                                let on = on_of(
                                    &format!("{}_{}", f.group, names[t]),
                                    &sub,
                                    &mut groups_used,
                                );
                                let _ = writeln!(
                                    fixes,
                                    "fix drag {fname}_{} on {on} {{ gamma {} kg/s }}",
                                    names[t],
                                    num(g * scale[t] * u.damping())
                                );
                            }
                        }
                    }
                }
                "addforce" => match (v(0), v(1), v(2)) {
                    (Some(x), Some(y), Some(z)) if args.len() == 3 => {
                        let _ = writeln!(
                            fixes,
                            "fix force {fname} on {on} {{ force {} }}",
                            vec3([x * u.force(), y * u.force(), z * u.force()], "N")
                        );
                    }
                    _ => note(
                        &mut self.unmapped,
                        &f.cmd,
                        "an addforce with variables or keywords: dmp's force is constant",
                    ),
                },
                "gravity" => match (v(0), args.get(1).map(String::as_str), v(2), v(3), v(4)) {
                    (Some(m), Some("vector"), Some(x), Some(y), Some(z))
                        if (x * x + y * y + z * z) > 0.0 =>
                    {
                        let n = (x * x + y * y + z * z).sqrt();
                        let a = m * u.force() / u.mass;
                        let _ = writeln!(
                            fixes,
                            "fix accel {fname} on {on} {{ accel {} }}",
                            vec3([a * x / n, a * y / n, a * z / n], "m/s^2")
                        );
                    }
                    _ => note(
                        &mut self.unmapped,
                        &f.cmd,
                        "gravity other than `vector`: not mapped",
                    ),
                },
                "langevin" => {
                    let (Some(t0), Some(t1), Some(damp)) = (v(0), v(1), v(2)) else {
                        note(
                            &mut self.unmapped,
                            &f.cmd,
                            "its temperature is not a number",
                        );
                        continue;
                    };
                    if t0 != t1 {
                        note(
                            &mut self.unmapped,
                            &f.cmd,
                            "a temperature ramp: dmp's bath holds Tstart",
                        );
                    }
                    let mut scale = vec![1.0; nt + 1];
                    let mut k = 4;
                    while k < args.len() {
                        match args[k].as_str() {
                            "scale" => {
                                if let (Some(t), Some(r)) = (
                                    args.get(k + 1).and_then(|x| x.parse::<usize>().ok()),
                                    v(k + 2),
                                ) {
                                    if t <= nt {
                                        scale[t] = r;
                                    }
                                }
                                k += 3;
                            }
                            "zero" | "tally" | "gjf" | "omega" | "angmom" => {
                                if args.get(k + 1).is_some_and(|x| x != "no") {
                                    note(
                                        &mut self.unmapped,
                                        &f.cmd,
                                        format!("`{}`: not mapped", args[k]),
                                    );
                                }
                                k += 2;
                            }
                            _ => k += 1,
                        }
                    }
                    note(&mut self.unmapped, &f.cmd, "mapped to dmp's Langevin bath (exact OBABO half steps, other random numbers): the same statistics, not the same trajectory");
                    for t in 1..=nt {
                        let sub: BTreeSet<u64> = d
                            .atoms
                            .iter()
                            .filter(|a| a.kind == t && mobile.contains(&a.id))
                            .map(|a| a.id)
                            .collect();
                        let Some(m) = d.masses[t - 1] else { continue };
                        if sub.is_empty() {
                            continue;
                        }
                        let on =
                            on_of(&format!("{}_{}", f.group, names[t]), &sub, &mut groups_used);
                        let gamma = m * u.mass / (damp * u.time * scale[t]);
                        let _ = writeln!(
                            fixes,
                            "fix langevin {fname}_{} on {on} {{ temperature {} K; gamma {} kg/s }}",
                            names[t],
                            num(t0 * u.temperature),
                            num(gamma)
                        );
                    }
                }
                "wall/reflect" => {
                    let mut ok = mobile.len()
                        == (0..d.atoms.len())
                            .filter(|&k| !frozen(d.atoms[k].id))
                            .count();
                    let mut sides = [[false; 2]; 3];
                    let mut k = 0;
                    while k + 1 < args.len() {
                        let face = args[k].as_str();
                        let axis = match face.as_bytes().first() {
                            Some(b'x') => 0,
                            Some(b'y') => 1,
                            Some(b'z') => 2,
                            _ => {
                                ok = false;
                                break;
                            }
                        };
                        let at = &args[k + 1];
                        let edge = if face.ends_with("lo") {
                            d.bounds[axis][0]
                        } else {
                            d.bounds[axis][1]
                        };
                        if at == "EDGE" || at.parse::<f64>() == Ok(edge) {
                            sides[axis][usize::from(face.ends_with("hi"))] = true;
                        } else {
                            ok = false;
                        }
                        k += 2;
                    }
                    if ok && sides.iter().all(|s| s[0] == s[1]) {
                        for a in 0..3 {
                            reflect[a] |= sides[a][0];
                        }
                    } else {
                        note(&mut self.unmapped, &f.cmd, "reflecting walls on one side, inside the box or on some particles only: dmp reflects at both bounds of an axis, for every particle");
                    }
                }
                _ => note(
                    &mut self.unmapped,
                    &f.cmd,
                    format!("fix style `{style}`: not mapped"),
                ),
            }
        }

        // The scene block.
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
                note_boundary(&mut self.ignored, &file, axis, b);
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

        // Types.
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
        // Particles, grouped by type.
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
                let v = velocity(a.id);
                let vel = if v != [0.0; 3] && !frozen(a.id) {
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
                if frozen(a.id) && !type_frozen[t] {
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
        if !freeze.is_empty() {
            let _ = writeln!(fixes, "fix freeze still on {}", atom_list(&freeze));
        }
        let mut groups = String::new();
        for (g, ids) in &groups_used {
            let v: Vec<u64> = ids.iter().copied().collect();
            let _ = writeln!(groups, "group {g} = {}", atom_list(&v).replace(", ", " + "));
        }
        // Other groups of the script, for the user (and sensors).
        for (g, ids) in &st.groups {
            if g == "all"
                || groups_used.contains_key(g)
                || ids.is_empty()
                || selection(ids).1.is_some()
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
        let mut pairs = String::new();
        let excl = if exclude.is_empty() {
            String::new()
        } else {
            format!("; exclude {}", exclude.join(", "))
        };
        for (k, (s, between, block)) in kernels.iter().enumerate() {
            let _ = writeln!(
                pairs,
                "pair {s} {s}_{} {between} {{ {block}{excl} }}",
                k + 1
            );
        }

        // Assemble: header, unmapped, ignored.
        let _ = writeln!(
            out,
            "// Imported by `dmp import lammps` from {}{} ({}: {} atoms, {} bonds, {} angles, {} dihedrals); units {} converted to SI.",
            file,
            opts_input(&self.opts),
            d.title,
            counts[0],
            counts[1],
            counts[2],
            counts[3],
            u.name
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
        let _ = writeln!(out, "\n{scene}\n{types}");
        if !pairs.is_empty() {
            let _ = writeln!(out, "{pairs}");
        }
        if !fixes.is_empty() {
            let _ = writeln!(out, "{fixes}");
        }
        if !groups.is_empty() {
            let _ = writeln!(out, "{groups}");
        }
        if !topo.is_empty() {
            let _ = writeln!(out, "{topo}");
        }
        let _ = writeln!(
            out,
            "// The atoms: the language has no table of positions, so one `particle` per atom."
        );
        body.push_str(&parts);
        out.push_str(&body);
        Ok(Imported {
            scene: out,
            unmapped: self.unmapped,
            ignored: self.ignored,
            counts,
            units: u.name,
        })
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
