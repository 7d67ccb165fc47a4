//! The pair kernels: the central ones that act, with the one exclusion
//! LAMMPS's `special_bonds` can give them all (a kernel's pairs of types
//! excluded are pairs it writes no coefficients for, `neigh_modify exclude
//! type` when no kernel joins them); the LAMMPS atom types
//! (classes of particles the kernels treat alike); the `pair_style` and
//! `pair_coeff`s between the types.

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::fmt::Write as _;

use super::coeffs::{pair_coeffs, zero_coeffs};
use super::refusals::refuse;
use super::{members, Class, Exporter};
use crate::model::{Exclusion, PairKernel, PairStyle};

impl Exporter<'_> {
    /// The central kernels that act, and their exclusion (the first's; the
    /// others must agree).
    pub(super) fn kernels(&mut self) {
        let (model, loc) = (self.model, &self.loc);
        let mut kernels = Vec::new();
        for p in &model.pairs {
            let pot = match p.style {
                PairStyle::Central(c) => c,
                PairStyle::Method(m) => {
                    self.errors.push(refuse(
                        self.span_of(p.interaction),
                        format!(
                            "`pair {}` is a particle method of dmp's own",
                            m.method.entry().name
                        ),
                        "LAMMPS's SPH, granular and heat packages are other schemes; export scenes of central pair potentials",
                    ));
                    continue;
                }
            };
            if !self.active(p.interaction) {
                continue;
            }
            kernels.push((p, pot));
        }
        if kernels.len() > 16 {
            self.errors.push(refuse(
                loc.scene(),
                "more than 16 pair kernels",
                "merge kernels of the same potential",
            ));
        }
        // What `special_bonds` can say; the pairs of types a kernel
        // excludes are pairs of LAMMPS types it has no `pair_coeff` for.
        let special = |p: &PairKernel| Exclusion {
            bonded: p.exclude.bonded,
            angles: p.exclude.angles,
            types: Vec::new(),
        };
        let exclusion = kernels.first().map(|(p, _)| special(p)).unwrap_or_default();
        for (p, _) in &kernels {
            if special(p) != exclusion {
                self.errors.push(refuse(
                    self.span_of(p.interaction),
                    "this kernel excludes other pairs than the first kernel does",
                    "LAMMPS's `special_bonds` apply to every pair style: give every kernel the same `exclude`",
                ));
            }
        }
        self.kernels = kernels;
        self.exclusion = exclusion;
    }

    /// The LAMMPS types: particles of one dmp type, frozen or not, on the
    /// same sides of every kernel.
    pub(super) fn classes(&mut self) {
        let (model, n, kernels, frozen) = (self.model, self.n, &self.kernels, &self.frozen);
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
        self.classes = classes;
        self.types = types;
    }

    /// The pair style and coefficients of every pair of types (`hybrid/overlay`
    /// when kernels overlap or differ in style), and the type pairs no
    /// kernel joins or that are both frozen, to be excluded.
    pub(super) fn pair_lines(&self, s: &mut String) -> BTreeSet<(usize, usize)> {
        let (kernels, classes, nt) = (&self.kernels, &self.classes, self.classes.len());
        let mut excluded_types: BTreeSet<(usize, usize)> = BTreeSet::new();
        if !kernels.is_empty() {
            // A class is of one dmp type, so a kernel's excluded pairs of
            // types are pairs of classes it does not join.
            let joins = |k: usize, i: usize, j: usize| {
                let (a, b) = (1u32 << (2 * k), 1u32 << (2 * k + 1));
                let (ci, cj) = (classes[i].sides, classes[j].sides);
                ((ci & a != 0 && cj & b != 0) || (ci & b != 0 && cj & a != 0))
                    && !kernels[k]
                        .0
                        .exclude
                        .excludes_types(classes[i].kind, classes[j].kind)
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
        excluded_types
    }
}
