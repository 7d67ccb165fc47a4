//! Pair styles: a LAMMPS style's coefficients as a dmp block, LAMMPS's
//! mixing of the pairs left unset, and the kernels that carry the blocks
//! over the type pairs.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;

use super::scene::SceneWriter;
use super::{note, Style};
use crate::interop::lammps::units::Units;
use crate::interop::lammps::{num, LammpsError};

/// One pair potential's dmp block (the body of `pair STYLE … { … }`).
type PairBlock = (&'static str, String, f64);

/// Pair blocks and the type pairs that carry each.
type Blocks = BTreeMap<String, (&'static str, BTreeSet<(usize, usize)>)>;

/// A kernel of the scene: its style, its `between …`, its block and the
/// pairs of types it excludes (`(a, b)`, by the scene's type names).
pub(super) type Kernel = (&'static str, String, String, Vec<String>);

/// The pair block of type pair (i, j) from its LAMMPS coefficients,
/// and its cutoff (SI); `None` when the pair has no force.
fn pair_block(
    u: Units,
    style: &Style,
    args: &[String],
    at: &str,
) -> Result<Option<PairBlock>, String> {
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
    mix: &str,
    style: &str,
    a: &[String],
    b: &[String],
    global: &[String],
) -> Option<Vec<String>> {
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

impl SceneWriter {
    /// The pair kernels, and the largest cutoff (SI).
    pub(super) fn kernels(&mut self) -> Result<(Vec<Kernel>, f64), LammpsError> {
        let mut kernels = Vec::new();
        let mut max_cut = 0f64;
        if let Some(style) = self.st.pair.clone() {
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
                let blocks;
                (blocks, max_cut) = self.pair_blocks(&style)?;
                kernels = self.cover(&blocks);
                if !self.st.pair_shift && blocks.values().any(|(s, _)| *s != "soft") {
                    note(
                        &mut self.unmapped,
                        &style.cmd,
                        "`pair_modify shift no`: dmp's lj, morse, yukawa and gauss are shifted to 0 at the cutoff; the forces are the same, the energies differ by a constant per pair in range",
                    );
                }
            }
        }
        Ok((kernels, max_cut))
    }

    /// Each block and the type pairs that carry it, and the largest cutoff.
    fn pair_blocks(&mut self, style: &Style) -> Result<(Blocks, f64), LammpsError> {
        let (st, nt, per_type) = (&self.st, self.nt, &self.per_type);
        let mut max_cut = 0f64;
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
                        (Some(a), Some(b)) => mixed(&st.mix, &style.name, &a.0, &b.0, &style.args)
                            .map(|m| (m, format!("{} (mixed, {})", a.1, st.mix))),
                        _ => None,
                    },
                };
                let Some((args, at)) = args else {
                    unset.push(format!("{i}-{j}"));
                    continue;
                };
                match pair_block(self.u, style, &args, &at) {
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
        Ok((blocks, max_cut))
    }

    /// The kernels of the blocks, over sets of types.
    fn cover(&self, blocks: &Blocks) -> Vec<Kernel> {
        let (nt, per_type, names, type_frozen) =
            (self.nt, &self.per_type, &self.names, &self.type_frozen);
        let mut kernels = Vec::new();
        // Frozen–frozen pairs never interact in dmp: they may be
        // covered or not.
        let dc = |i: usize, j: usize| type_frozen[i] && type_frozen[j];
        // A pair `neigh_modify exclude type` leaves out may be covered too:
        // the kernel that covers it excludes it (`exclude types`), so one
        // kernel over a set of types stands where rows would otherwise
        // route around the pair.
        let excluded = |i: usize, j: usize| self.st.excluded.contains(&(i.min(j), i.max(j)));
        for (block, (s, pairs)) in blocks {
            let mut left: BTreeSet<(usize, usize)> =
                pairs.iter().copied().filter(|&(i, j)| !dc(i, j)).collect();
            if left.is_empty() {
                continue;
            }
            let has = |i: usize, j: usize| {
                pairs.contains(&(i.min(j), i.max(j))) || dc(i, j) || excluded(i, j)
            };
            // The largest set of types all of whose pairs carry this
            // block, greedily: one `between A` kernel.
            let mut clique: Vec<usize> = Vec::new();
            for t in 1..=nt {
                if per_type[t] > 0 && has(t, t) && clique.iter().all(|&c| has(c, t)) {
                    clique.push(t);
                }
            }
            if clique.len() >= 2 || (clique.len() == 1 && left.contains(&(clique[0], clique[0]))) {
                let sel = clique
                    .iter()
                    .map(|&t| format!("type({})", names[t]))
                    .collect::<Vec<_>>()
                    .join(" + ");
                let mut skip = Vec::new();
                for (x, &a) in clique.iter().enumerate() {
                    for &b in &clique[x..] {
                        if excluded(a, b) && !dc(a, b) {
                            skip.push(format!("({}, {})", names[a], names[b]));
                        }
                    }
                }
                kernels.push((*s, format!("between {sel}"), block.clone(), skip));
                for &a in &clique {
                    for &b in &clique {
                        left.remove(&(a.min(b), a.max(b)));
                    }
                }
            }
            // The rest row by row: `between type(i), partners`.
            for i in 1..=nt {
                let partners: Vec<usize> = (i..=nt).filter(|&j| left.contains(&(i, j))).collect();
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
                kernels.push((*s, between, block.clone(), Vec::new()));
            }
        }
        kernels
    }
}

/// The `pair` statements of the kernels, each with the exclusions of
/// every kernel (`exclude`) and its own pairs of types, last (a pair of
/// types runs to the next word).
pub(super) fn pair_lines(kernels: &[Kernel], exclude: &[&str]) -> String {
    let mut pairs = String::new();
    for (k, (s, between, block, skip)) in kernels.iter().enumerate() {
        let mut all: Vec<String> = exclude.iter().map(|x| x.to_string()).collect();
        if !skip.is_empty() {
            all.push(format!("types {}", skip.join(", ")));
        }
        let excl = if all.is_empty() {
            String::new()
        } else {
            format!("; exclude {}", all.join(", "))
        };
        let _ = writeln!(
            pairs,
            "pair {s} {s}_{} {between} {{ {block}{excl} }}",
            k + 1
        );
    }
    pairs
}
