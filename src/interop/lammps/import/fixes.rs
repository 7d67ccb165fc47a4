//! The fixes other than the integrators and what holds atoms still:
//! `spring/self`, `spring tether` (of one atom), `viscous`, `addforce`, `gravity`, `langevin` and
//! `wall/reflect` as dmp's fixes and reflecting axes.

use std::collections::BTreeSet;
use std::fmt::Write as _;

use super::scene::SceneWriter;
use super::{atom_name, dmp_name, note, Fix, INTEGRATORS};
use crate::interop::lammps::num;

/// A fix as the scene writes it.
struct Named<'a> {
    f: &'a Fix,
    /// Its name in the scene.
    name: String,
    /// What it is `on`.
    on: String,
    /// Its group's atoms.
    ids: BTreeSet<u64>,
    /// Those of them that move.
    mobile: BTreeSet<u64>,
}

impl Named<'_> {
    /// The words after the style.
    fn args(&self) -> &[String] {
        &self.f.cmd.words[4..]
    }

    /// Word `k` after the style as a number.
    fn v(&self, k: usize) -> Option<f64> {
        self.args().get(k).and_then(|x| x.parse::<f64>().ok())
    }
}

impl SceneWriter {
    /// The `fix` statements, and the axes whose walls reflect.
    pub(super) fn fixes(&mut self) -> (String, [bool; 3]) {
        let mut fixes = String::new();
        let mut reflect = [false; 3];
        let mut fix_names: BTreeSet<String> = BTreeSet::new();
        for f in &self.st.fixes.clone() {
            let style = f.cmd.words[3].as_str();
            let ids = self.st.groups[&f.group].clone();
            let mobile: BTreeSet<u64> = ids.iter().copied().filter(|&i| !self.frozen(i)).collect();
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
            while fix_names.contains(&fname) || self.taken.contains(&fname) {
                fname.push('_');
            }
            fix_names.insert(fname.clone());
            let on = self.on(&f.group, &ids);
            let fx = Named {
                f,
                name: fname,
                on,
                ids,
                mobile,
            };
            match style {
                "spring/self" => self.spring_self(&mut fixes, &fx),
                "spring" => self.spring(&mut fixes, &fx),
                "viscous" => self.viscous(&mut fixes, &fx),
                "addforce" => self.addforce(&mut fixes, &fx),
                "gravity" => self.gravity(&mut fixes, &fx),
                "langevin" => self.langevin(&mut fixes, &fx),
                "wall/reflect" => self.wall_reflect(&fx, &mut reflect),
                _ => note(
                    &mut self.unmapped,
                    &f.cmd,
                    format!("fix style `{style}`: not mapped"),
                ),
            }
        }
        (fixes, reflect)
    }

    /// What a fix on the atoms of group `g` is on: whole types, or a group
    /// of the scene named after `g`.
    fn on(&mut self, g: &str, ids: &BTreeSet<u64>) -> String {
        let (sel, types) = self.selection(ids);
        if types.is_some() {
            return sel;
        }
        let mut name = dmp_name(g).unwrap_or_else(|| "group".into());
        if self.taken.contains(&name) || atom_name(&name) {
            name = format!("g_{name}");
        }
        self.groups_used.insert(name.clone(), ids.clone());
        name
    }

    /// A vector of the scene's dimension.
    fn vec3(&self, x: [f64; 3], unit: &str) -> String {
        let n = if self.dim == 2 { 2 } else { 3 };
        format!(
            "({})",
            x[..n]
                .iter()
                .map(|v| format!("{} {unit}", num(*v)))
                .collect::<Vec<_>>()
                .join(", ")
        )
    }

    fn spring_self(&mut self, fixes: &mut String, fx: &Named) {
        let (u, dim, fname, on) = (self.u, self.dim, &fx.name, &fx.on);
        match (fx.v(0), fx.args().get(1).map_or("xyz", String::as_str)) {
            (Some(k), axes) if axes == "xyz" || (dim == 2 && axes == "xy") => {
                let _ = writeln!(
                    fixes,
                    "fix tether {fname} on {on} {{ k {} N/m }}",
                    num(k * u.stiffness())
                );
            }
            _ => note(
                &mut self.unmapped,
                &fx.f.cmd,
                "a spring/self on some axes only: dmp's tether pulls on every axis",
            ),
        }
    }

    /// `fix spring tether K x y z 0` on one moving atom: a tether to the
    /// point (LAMMPS pulls the group's centre of mass, which for one atom
    /// is the atom).
    fn spring(&mut self, fixes: &mut String, fx: &Named) {
        let (u, dim, fname, on, args) = (self.u, self.dim, &fx.name, &fx.on, fx.args());
        let word = |k: usize| args.get(k).map(String::as_str);
        let coord = |k: usize| word(k).and_then(|x| x.parse::<f64>().ok());
        let z_free = dim == 2 && word(4) == Some("NULL");
        let why = if word(0) != Some("tether") {
            Some("`fix spring couple`: dmp has no spring between two groups' centres")
        } else if fx.mobile.len() != 1 || fx.ids.len() != 1 {
            Some("a spring tether of a group's centre of mass: dmp's `anchor` pulls each particle, the same only for one atom")
        } else if coord(5) != Some(0.0) {
            Some("a spring tether of rest length R0 > 0: dmp's tether has rest length 0")
        } else if coord(2).is_none() || coord(3).is_none() || !(z_free || coord(4).is_some()) {
            Some("a spring tether on some axes only (NULL): dmp's tether pulls on every axis")
        } else {
            None
        };
        let (Some(k), None) = (fx.v(1), why) else {
            let why = why.unwrap_or("its spring constant is not a number");
            note(&mut self.unmapped, &fx.f.cmd, why);
            return;
        };
        let at = [coord(2), coord(3), coord(4)].map(|x| u.len(x.unwrap_or(0.0)));
        let _ = writeln!(
            fixes,
            "fix tether {fname} on {on} {{ k {} N/m; anchor {} }}",
            num(k * u.stiffness()),
            self.vec3(at, "m")
        );
    }

    /// A drag, split by type where `scale` scales it.
    fn viscous(&mut self, fixes: &mut String, fx: &Named) {
        let (u, nt, f, fname, on, args) = (self.u, self.nt, fx.f, &fx.name, &fx.on, fx.args());
        let v = |k: usize| fx.v(k);
        let Some(g) = v(0) else {
            note(&mut self.unmapped, &f.cmd, "its damping is not a number");
            return;
        };
        let mut scale = vec![1.0; nt + 1];
        let mut k = 1;
        while k + 2 < args.len() + 1 && args.get(k).map(String::as_str) == Some("scale") {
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
                let sub: BTreeSet<u64> = self
                    .d
                    .atoms
                    .iter()
                    .filter(|a| a.kind == t && fx.ids.contains(&a.id))
                    .map(|a| a.id)
                    .collect();
                if !sub.is_empty() {
                    let g_t = format!("{}_{}", f.group, self.names[t]);
                    let on = self.on(&g_t, &sub);
                    let _ = writeln!(
                        fixes,
                        "fix drag {fname}_{} on {on} {{ gamma {} kg/s }}",
                        self.names[t],
                        num(g * scale[t] * u.damping())
                    );
                }
            }
        }
    }

    fn addforce(&mut self, fixes: &mut String, fx: &Named) {
        let (u, fname, on) = (self.u, &fx.name, &fx.on);
        match (fx.v(0), fx.v(1), fx.v(2)) {
            (Some(x), Some(y), Some(z)) if fx.args().len() == 3 => {
                let _ = writeln!(
                    fixes,
                    "fix force {fname} on {on} {{ force {} }}",
                    self.vec3([x * u.force(), y * u.force(), z * u.force()], "N")
                );
            }
            _ => note(
                &mut self.unmapped,
                &fx.f.cmd,
                "an addforce with variables or keywords: dmp's force is constant",
            ),
        }
    }

    fn gravity(&mut self, fixes: &mut String, fx: &Named) {
        let (u, fname, on) = (self.u, &fx.name, &fx.on);
        let v = |k: usize| fx.v(k);
        match (v(0), fx.args().get(1).map(String::as_str), v(2), v(3), v(4)) {
            (Some(m), Some("vector"), Some(x), Some(y), Some(z))
                if (x * x + y * y + z * z) > 0.0 =>
            {
                let n = (x * x + y * y + z * z).sqrt();
                let a = m * u.force() / u.mass;
                let _ = writeln!(
                    fixes,
                    "fix accel {fname} on {on} {{ accel {} }}",
                    self.vec3([a * x / n, a * y / n, a * z / n], "m/s^2")
                );
            }
            _ => note(
                &mut self.unmapped,
                &fx.f.cmd,
                "gravity other than `vector`: not mapped",
            ),
        }
    }

    /// A bath per type of the moving atoms: LAMMPS's damping is a time,
    /// dmp's γ = m / damp (scaled per type by `scale`).
    fn langevin(&mut self, fixes: &mut String, fx: &Named) {
        let (u, nt, f, fname, args) = (self.u, self.nt, fx.f, &fx.name, fx.args());
        let v = |k: usize| fx.v(k);
        let (Some(t0), Some(t1), Some(damp)) = (v(0), v(1), v(2)) else {
            note(
                &mut self.unmapped,
                &f.cmd,
                "its temperature is not a number",
            );
            return;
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
            let sub: BTreeSet<u64> = self
                .d
                .atoms
                .iter()
                .filter(|a| a.kind == t && fx.mobile.contains(&a.id))
                .map(|a| a.id)
                .collect();
            let Some(m) = self.d.masses[t - 1] else {
                continue;
            };
            if sub.is_empty() {
                continue;
            }
            let g_t = format!("{}_{}", f.group, self.names[t]);
            let on = self.on(&g_t, &sub);
            let gamma = m * u.mass / (damp * u.time * scale[t]);
            let _ = writeln!(
                fixes,
                "fix langevin {fname}_{} on {on} {{ temperature {} K; gamma {} kg/s }}",
                self.names[t],
                num(t0 * u.temperature),
                num(gamma)
            );
        }
    }

    /// Reflecting walls: dmp's `reflect` axes when they are at both bounds
    /// of an axis, for every moving atom.
    fn wall_reflect(&mut self, fx: &Named, reflect: &mut [bool; 3]) {
        let (d, args) = (&self.d, fx.args());
        let mut ok = fx.mobile.len()
            == (0..d.atoms.len())
                .filter(|&k| !self.frozen(d.atoms[k].id))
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
            note(&mut self.unmapped, &fx.f.cmd, "reflecting walls on one side, inside the box or on some particles only: dmp reflects at both bounds of an axis, for every particle");
        }
    }
}
