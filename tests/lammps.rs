//! LAMMPS in and out, checked against LAMMPS itself (Debian's `lammps`,
//! the `lmp` binary) where it is installed.
//!
//! Without `lmp` (or the `lammps-examples` package for the import of
//! LAMMPS's own examples), the tests that need it print a note and pass;
//! with `DMP_REQUIRE_LAMMPS=1` (CI sets it) they fail instead.
//!
//! Measures, printed with `--nocapture`:
//! - forces at step 0: the largest difference of a mobile particle's force
//!   vector over the largest mobile force, max |F_dmp − F_lmp| / max |F_lmp|;
//! - positions after N steps: the largest difference of a mobile particle's
//!   position (minimum image on periodic axes) over the size of the system
//!   (the box on bounded axes, the particles' extent elsewhere), and over
//!   the largest distance a particle moved.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use dmp::engine::Simulation;
use dmp::interop::lammps::export::{self, DumpRow};
use dmp::interop::lammps::import::{self, Imported, Options};
use dmp::interop::lammps::units::LjScale;
use dmp::model::{self, Model, SceneSource};

fn required() -> bool {
    std::env::var_os("DMP_REQUIRE_LAMMPS").is_some_and(|v| v == "1")
}

/// Whether `lmp` runs; without it a test notes why it is skipped (and
/// fails when LAMMPS is required).
fn lammps() -> bool {
    let ok = Command::new("lmp")
        .arg("-h")
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        assert!(
            !required(),
            "DMP_REQUIRE_LAMMPS=1 but `lmp` does not run (apt-get install lammps)"
        );
        println!("note: LAMMPS (`lmp`) is not installed: skipped");
    }
    ok
}

fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

fn scratch(name: &str) -> PathBuf {
    let d = repo("target/lammps-tests").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch folder");
    d
}

fn run_lmp(dir: &Path, input: &str, vars: &[(&str, &str)]) {
    let mut c = Command::new("lmp");
    c.current_dir(dir).args([
        "-nocite", "-log", "none", "-screen", "lmp.out", "-in", input,
    ]);
    for (k, v) in vars {
        c.args(["-var", k, v]);
    }
    let out = c.output().expect("lmp runs");
    let screen = std::fs::read_to_string(dir.join("lmp.out")).unwrap_or_default();
    assert!(
        out.status.success() && !screen.contains("ERROR"),
        "lmp failed in {}:\n{}\n{}",
        dir.display(),
        screen,
        String::from_utf8_lossy(&out.stderr)
    );
}

fn dump(dir: &Path, file: &str) -> Vec<DumpRow> {
    let text = std::fs::read_to_string(dir.join(file)).expect("the dump was written");
    export::read_dump(file, &text).expect("a dump of its columns")
}

fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// What a cross-check measured.
#[derive(Debug)]
struct Check {
    force: f64,
    position: f64,
    moved: f64,
    fmax: f64,
    steps: u64,
    /// LAMMPS against LAMMPS with one atom moved, over the size.
    sensitivity: Option<f64>,
}

/// Export `m` for `steps` steps, run LAMMPS, run dmp, compare; with
/// `perturb`, run LAMMPS again with the first mobile atom moved by that
/// much along x (m) and measure how far its own run departs.
fn cross_check(
    name: &str,
    src: &SceneSource,
    m: &Model,
    steps: u64,
    perturb: Option<f64>,
) -> Check {
    let dir = scratch(name);
    let e = export::export(src, m, Some(steps)).unwrap_or_else(|d| {
        panic!(
            "{name} does not export: {}",
            d.iter()
                .map(|d| d.message.clone())
                .collect::<Vec<_>>()
                .join("; ")
        )
    });
    std::fs::write(dir.join("data.lammps"), &e.data).expect("write");
    std::fs::write(dir.join("in.lammps"), &e.input).expect("write");
    run_lmp(&dir, "in.lammps", &[]);
    let step0 = dump(&dir, export::DUMP_STEP0);
    let last = dump(&dir, export::DUMP_LAST);

    let mut sim = Simulation::new(m).expect("dmp sets up");
    let n = sim.state.len();
    assert_eq!(step0.len(), n);
    let mobile: Vec<usize> = (0..n).filter(|&i| !sim.state.frozen[i]).collect();
    let fmax = mobile.iter().map(|&i| norm(step0[i].f)).fold(0.0, f64::max);
    let mut df = 0f64;
    for &i in &mobile {
        assert_eq!(step0[i].id as usize, i + 1);
        let f = sim.state.force[i];
        let d = [0, 1, 2].map(|c| f[c] - step0[i].f[c]);
        df = df.max(norm(d));
    }
    let start = sim.state.pos.clone();
    while sim.step_index() < steps {
        sim.step().expect("dmp runs");
    }
    let geom = &sim.geom;
    let mut dx = 0f64;
    let mut moved = 0f64;
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for &i in &mobile {
        let p = sim.state.pos[i];
        dx = dx.max(norm(geom.delta(p, last[i].x)));
        moved = moved.max(norm(geom.delta(p, start[i])));
        for c in 0..3 {
            lo[c] = lo[c].min(p[c]);
            hi[c] = hi[c].max(p[c]);
        }
    }
    let sensitivity = perturb.map(|d| {
        let pdir = scratch(&format!("{name}_perturbed"));
        let first = mobile[0] + 1;
        let input = e.input.replacen(
            "read_data       data.lammps\n",
            &format!("read_data       data.lammps\ngroup           perturbed id {first}\ndisplace_atoms  perturbed move {d:e} 0 0 units box\n"),
            1,
        );
        std::fs::write(pdir.join("data.lammps"), &e.data).expect("write");
        std::fs::write(pdir.join("in.lammps"), input).expect("write");
        run_lmp(&pdir, "in.lammps", &[]);
        let other = dump(&pdir, export::DUMP_LAST);
        mobile
            .iter()
            .map(|&i| norm(geom.delta(other[i].x, last[i].x)))
            .fold(0.0, f64::max)
    });
    let size = (0..m.scene.dimension)
        .map(|k| {
            let a = m.scene.axes[k];
            if a.lo.is_finite() && a.hi.is_finite() {
                a.hi - a.lo
            } else {
                hi[k] - lo[k]
            }
        })
        .fold(0.0, f64::max);
    let c = Check {
        force: if fmax > 0.0 { df / fmax } else { df },
        position: dx / size,
        moved: if moved > 0.0 { dx / moved } else { dx },
        fmax,
        steps,
        sensitivity: sensitivity.map(|s| s / size),
    };
    println!(
        "{name}: {} particles ({} mobile), step-0 forces {:.2e} of the largest ({:.3e} N); after {} steps positions {:.2e} of the size, {:.2e} of the largest move{}",
        n,
        mobile.len(),
        c.force,
        c.fmax,
        c.steps,
        c.position,
        c.moved,
        match (c.sensitivity, perturb) {
            (Some(s), Some(d)) => format!("; LAMMPS with one atom moved by {d:e} m: {s:.2e} of the size"),
            _ => String::new(),
        }
    );
    c
}

fn load(path: &Path) -> (SceneSource, Model) {
    let src = model::load(path).unwrap_or_else(|_| panic!("{} loads", path.display()));
    let m = src.nominal().expect("valid");
    (src, m)
}

fn load_text(name: &str, text: &str) -> (SceneSource, Model) {
    let src = model::load_str(name, text).unwrap_or_else(|e| panic!("{name}: {:?}", e.1));
    let m = src.nominal().unwrap_or_else(|d| panic!("{name}: {d:?}"));
    (src, m)
}

/// Every shipped scene either exports or is refused for a stated reason,
/// and the ones that export run in LAMMPS as in dmp.
#[test]
fn shipped_scenes_cross_check_with_lammps() {
    // The scenes LAMMPS can run, and why each other one is refused.
    let exported = ["soft_disks", "tether_switch", "polymer", "brownian"];
    let refused = [
        ("chain_3d", "a rigid bond"),
        ("cilium_in_flow", "a rigid bond"),
        ("dam_break", "particle method"),
        ("dem_collision", "particle method"),
        ("freezing_droplet", "particle method"),
        ("granular_collapse", "particle method"),
        ("heat_rod", "particle method"),
        ("poiseuille", "particle method"),
        ("taylor_green", "particle method"),
        ("sorter_case1", "a rigid bond"),
        ("sorter_case2", "a rigid bond"),
        ("sorter_case3", "a rigid bond"),
        ("peristalsis", "a rigid bond"),
        ("chemotaxis", "has no LAMMPS integrator"),
        ("xor", "neuron"),
    ];
    let mut names: Vec<String> = std::fs::read_dir(repo("scenes"))
        .expect("scenes/")
        .filter_map(|e| {
            let p = e.ok()?.path();
            let stem = p.file_stem()?.to_string_lossy().to_string();
            (p.extension()? == "dmp").then_some(stem)
        })
        .collect();
    names.sort();
    for name in &names {
        let (src, m) = load(&repo(&format!("scenes/{name}.dmp")));
        let result = export::export(&src, &m, Some(10));
        if exported.contains(&name.as_str()) {
            assert!(result.is_ok(), "{name} should export: {:?}", result.err());
        } else {
            let why = refused
                .iter()
                .find(|(n, _)| n == name)
                .unwrap_or_else(|| panic!("{name}: a new scene: say whether it exports"))
                .1;
            let d = result.expect_err("refused");
            assert!(
                d.iter().any(|d| d.message.contains(why)),
                "{name}: expected a refusal for {why}: {:?}",
                d.iter().map(|d| &d.message).collect::<Vec<_>>()
            );
        }
    }
    if !lammps() {
        return;
    }
    // Deterministic scenes: forces at step 0 and positions after 1000 steps.
    let (src, m) = load(&repo("scenes/soft_disks.dmp"));
    let c = cross_check("soft_disks", &src, &m, 1000, None);
    assert!(c.force < 1e-10 && c.position < 1e-8, "{c:?}");
    let (src, m) = load(&repo("scenes/tether_switch.dmp"));
    let c = cross_check("tether_switch", &src, &m, 1000, None);
    assert!(c.force < 1e-10 && c.position < 1e-8, "{c:?}");
    // Past its switch (step 40,000 of 100,000): LAMMPS unfixes the spring
    // between two runs, so the step of the switch takes its second half
    // kick with the spring's force, which dmp has already dropped.
    let c = cross_check("tether_switch_whole", &src, &m, m.scene.steps, None);
    assert!(c.force < 1e-10 && c.moved < 1e-3, "{c:?}");
    // The polymer's Langevin bath draws other random numbers in LAMMPS:
    // its potentials (FENE, WCA, cosine angles, the CHARMM dihedral) are
    // checked on the chain without its bath.
    let text = std::fs::read_to_string(repo("scenes/polymer.dmp")).expect("polymer");
    let cold: String = text
        .lines()
        .filter(|l| !l.trim_start().starts_with("fix langevin"))
        .collect::<Vec<_>>()
        .join("\n");
    assert_ne!(cold.len(), text.len(), "the polymer has its bath");
    let (src, m) = load_text("polymer_without_bath.dmp", &cold);
    let c = cross_check("polymer_without_bath", &src, &m, 600, None);
    assert!(c.force < 1e-10 && c.position < 1e-8, "{c:?}");
    // From there on the chain is chaotic: after 1000 steps dmp's run
    // departs from LAMMPS's as LAMMPS's own does when one atom is moved by
    // 1e-20 m (a few units in the last place of its coordinates).
    let c = cross_check("polymer_without_bath", &src, &m, 1000, Some(1e-20));
    let own = c.sensitivity.expect("measured");
    assert!(c.force < 1e-10 && c.position < 10.0 * own, "{c:?}");
}

/// Scenes that use the other mappings: the pair styles together
/// (`hybrid/overlay`, with pairs of types excluded from some kernels and,
/// (b, b), from all: `neigh_modify exclude type`), per-type masses, reflecting walls, a frozen type,
/// gravity, a Stokes drag with a flow; a 3-D helix with harmonic bonds at
/// their initial lengths, floored harmonic angles, a CHARMM dihedral,
/// `exclude bonded, angles`, a tether and a drag; tethers to an `anchor`
/// (LAMMPS's `fix spring tether` of one atom) in both.
#[test]
fn every_mapping_cross_checks_with_lammps() {
    let gas = "scene mix {
      dimension 2
      x 0 um .. 40 um, periodic
      y 0 um .. 30 um, reflect
      timestep 0.2 us
      steps 1000
      skin 0.3 um
    }
    type a { mass 1e-11 kg }
    type b { mass 2e-11 kg }
    type w { mass 1e-11 kg; frozen }
    rect ga { from (1 um, 2 um); to (19 um, 14 um); spacing 1.5 um; type a; velocity (2 mm/s * sin(x / 3 um), 2 mm/s * cos(y / 2 um)) }
    rect gb { from (21 um, 16 um); to (39 um, 29.6 um); spacing 1.6 um; type b; velocity (-1 mm/s, 5 mm/s) }
    line floor { from (0 um, 0 um); to (39 um, 0 um); spacing 1 um; type w }
    pair lj between type(a) { epsilon 1e-20 J; sigma 1.2 um; rc 3 um }
    pair morse between type(b), type(a) + type(b) { D0 1e-20 J; alpha 2 um^-1; r0 1.5 um; rc 3 um; exclude types (b, b) }
    pair gauss between all { A 5e-21 J; sigma 0.8 um; rc 2.4 um; exclude types (a, w), (b, b) }
    pair yukawa between type(w), type(a) + type(b) { A 1e-26 J*m; kappa 1 um^-1; rc 3 um }
    fix accel g on ga + gb { accel (0 m/s^2, -50 m/s^2) }
    fix stokes s on gb { mu 1 mPa*s; diameter 20 um; flow (0.5 mm/s, 0 mm/s) }
    fix force push on ga[0] { force (1 pN, 0 pN) }
    fix tether pin on gb[0] { k 1e-4 N/m; anchor (25 um, 20 um) }";
    let helix = "scene helix {
      dimension 3
      x -20 um .. 20 um, periodic
      y -20 um .. 20 um, periodic
      z -20 um .. 30 um, open
      timestep 0.5 us
      steps 1000
    }
    type bead { mass 1e-12 kg }
    component mono(t = 0) { particle p { at (3 um * cos(t), 3 um * sin(t), 0.8 um * t); type bead } }
    for i in 0..30 { place mono(t = 0.7 * i) as c[i] }
    bond harmonic along c[*].p { k 0.05 N/m }
    angle harmonic along c[*].p { k 1e-18 J; theta0 150 deg; sin_floor 1e-3 }
    dihedral cosine along c[*].p { k 1e-19 J; n 2; phi0 180 deg }
    pair soft between all { A 1e-17 J; rc 2.5 um; exclude bonded, angles }
    fix drag on all { gamma 1e-9 kg/s }
    fix tether on c[0].p { k 0.01 N/m }
    fix tether pin on c[29].p { k 1e-6 N/m; anchor (0 um, 0 um, 16 um) }";
    for (name, text) in [("mix", gas), ("helix", helix)] {
        let (src, m) = load_text(&format!("{name}.dmp"), text);
        let e = export::export(&src, &m, Some(10)).expect("exports");
        if name == "mix" {
            assert!(
                e.input.contains("pair_style      hybrid/overlay lj/cut")
                    && e.input.contains("neigh_modify    exclude type 2 2"),
                "{}",
                e.input
            );
        }
        if !lammps() {
            return;
        }
        let c = cross_check(name, &src, &m, 1000, Some(1e-20));
        assert!(c.force < 1e-10 && c.position < 1e-8, "{c:?}");
    }
}

/// The LAMMPS examples of Debian's `lammps-examples` package.
fn examples() -> Option<PathBuf> {
    let p = PathBuf::from("/usr/share/lammps/examples");
    if p.join("micelle/data.micelle").is_file() {
        return Some(p);
    }
    assert!(
        !required(),
        "DMP_REQUIRE_LAMMPS=1 but the LAMMPS examples are not installed (apt-get install lammps-examples)"
    );
    println!("note: LAMMPS's examples (/usr/share/lammps/examples) are not installed: skipped");
    None
}

fn lj() -> Option<LjScale> {
    Some(LjScale {
        sigma: 1e-9,
        epsilon: 4e-21,
        mass: 1e-25,
    })
}

fn import(opts: &Options) -> (Imported, SceneSource, Model) {
    let im = import::import(opts).unwrap_or_else(|e| panic!("{}: {e}", opts.data.display()));
    let (src, m) = load_text("imported.dmp", &im.scene);
    (im, src, m)
}

/// Data files no one here wrote: LAMMPS's own examples, each with its
/// input script. The scene builds, with every atom, and the bonds, angles
/// and dihedrals of the styles dmp maps; what is not mapped is listed.
#[test]
fn lammps_examples_import() {
    let Some(ex) = examples() else { return };
    struct Case {
        data: &'static str,
        input: &'static str,
        vars: &'static [(&'static str, &'static str)],
        counts: [usize; 4],
        unmapped: &'static [&'static str],
    }
    let cases = [
        // 2-D surfactants: atom style bond without a style comment, lj units,
        // a soft push-off run before the Lennard-Jones run.
        Case {
            data: "micelle/data.micelle",
            input: "micelle/in.micelle",
            vars: &[],
            counts: [1200, 300, 0, 0],
            unmapped: &[
                "velocity all create",
                "temp/rescale",
                "run 1000",
                "shift no",
            ],
        },
        // A solvated peptide: atom style full, real units, CHARMM styles,
        // SHAKE and PPPM (not mapped); the 64 dihedrals of zero force
        // (of 207) are left out.
        Case {
            data: "peptide/data.peptide",
            input: "peptide/in.peptide",
            vars: &[],
            counts: [2004, 1365, 786, 143],
            unmapped: &[
                "kspace_style pppm",
                "shake",
                "impropers",
                "charges",
                "Urey",
                "nvt",
            ],
        },
        // 32,000 Kremer–Grest beads: FENE, WCA, a Langevin bath, atoms wrapped
        // with image flags, a variable given on the command line.
        Case {
            data: "COUPLE/multiple/data.chain",
            input: "COUPLE/multiple/in.chain",
            vars: &[("t", "1.0")],
            counts: [32000, 31680, 0, 0],
            unmapped: &["langevin"],
        },
        // Rigid bodies: atomic style, `Pair Coeffs` in the data file,
        // groups by `id <>`.
        Case {
            data: "rigid/data.rigid",
            input: "rigid/in.rigid",
            vars: &[],
            counts: [81, 0, 0, 0],
            unmapped: &["fix rigid", "velocity all create"],
        },
    ];
    for c in &cases {
        let opts = Options {
            data: ex.join(c.data),
            input: Some(ex.join(c.input)),
            vars: c
                .vars
                .iter()
                .map(|(k, v)| (k.to_string(), vec![v.to_string()]))
                .collect(),
            lj: lj(),
            ..Options::default()
        };
        let (im, _, m) = import(&opts);
        assert_eq!(im.counts, c.counts, "{}", c.data);
        assert_eq!(m.particles.len(), c.counts[0], "{}", c.data);
        assert_eq!(m.bonds.len(), c.counts[1], "{}", c.data);
        assert_eq!(m.angles.len(), c.counts[2], "{}", c.data);
        assert_eq!(m.dihedrals.len(), c.counts[3], "{}", c.data);
        for want in c.unmapped {
            assert!(
                im.unmapped
                    .iter()
                    .any(|u| u.text.contains(want) || u.why.contains(want)),
                "{}: `{want}` should be listed as not mapped: {:#?}",
                c.data,
                im.unmapped
            );
        }
        // Listed in the scene too, with the line.
        for u in &im.unmapped {
            assert!(im.scene.contains(&format!("//   {}: ", u.at)), "{}", u.at);
        }
        println!(
            "{}: {} atoms, {} bonds, {} angles, {} dihedrals imported; {} commands not mapped, {} ignored",
            c.data,
            c.counts[0],
            c.counts[1],
            c.counts[2],
            c.counts[3],
            im.unmapped.len(),
            im.ignored.len()
        );
    }
    // The micelle's kernels are LAMMPS's pair coefficients: seven sets of
    // (ε, σ, rc) over the ten type pairs, in SI.
    let opts = Options {
        data: ex.join("micelle/data.micelle"),
        input: Some(ex.join("micelle/in.micelle")),
        lj: lj(),
        ..Options::default()
    };
    let (_, _, m) = import(&opts);
    let mut seen: Vec<(f64, f64)> = m
        .pairs
        .iter()
        .map(|p| match p.style {
            dmp::model::PairStyle::Central(dmp::potentials::pair::Pair::Lj(l)) => {
                (l.sigma / 1e-9, l.rc / 1e-9)
            }
            _ => panic!("lj only"),
        })
        .collect();
    seen.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let want = [
        (0.5, 2.5),
        (0.67, 2.5),
        (0.75, 1.12246),
        (0.75, 2.5),
        (0.88, 1.12246),
        (1.0, 1.12246),
        (1.0, 2.5),
    ];
    for (g, w) in seen.iter().zip(want) {
        assert!(
            (g.0 - w.0).abs() < 1e-12 && (g.1 - w.1).abs() < 1e-12,
            "{seen:?}"
        );
    }
    assert_eq!(seen.len(), want.len());
}

/// One frame of a `dump custom` text file: the step and the columns of
/// each atom by ID.
/// A dump's frame: the step, each atom's row by ID, the column names.
type Frame = (u64, HashMap<u64, Vec<f64>>, Vec<String>);

fn dump_frames(text: &str) -> Vec<Frame> {
    let mut frames = Vec::new();
    let mut lines = text.lines();
    while let Some(l) = lines.next() {
        if l.starts_with("ITEM: TIMESTEP") {
            let step: u64 = lines
                .next()
                .and_then(|s| s.trim().parse().ok())
                .expect("a step");
            lines.next();
            let n: usize = lines
                .next()
                .and_then(|s| s.trim().parse().ok())
                .expect("a count");
            // The box's header and three lines, and the columns' header.
            for _ in 0..5 {
                lines.next();
            }
            let cols: Vec<String> = text
                .lines()
                .find(|l| l.starts_with("ITEM: ATOMS"))
                .expect("columns")
                .split_whitespace()
                .skip(2)
                .map(str::to_string)
                .collect();
            let mut rows = HashMap::new();
            for _ in 0..n {
                let w: Vec<f64> = lines
                    .next()
                    .expect("a row")
                    .split_whitespace()
                    .map(|x| x.parse().expect("a number"))
                    .collect();
                rows.insert(w[0] as u64, w);
            }
            frames.push((step, rows, cols));
        }
    }
    frames
}

fn sorter_files(dir: &Path) {
    for f in ["device.data", "params.lmp"] {
        std::fs::copy(
            repo(&format!("tests/interop/lammps-sorter/{f}")),
            dir.join(f),
        )
        .expect("copy");
    }
    // Full precision in the dumps (the model's own input writes 12 digits).
    let input =
        std::fs::read_to_string(repo("tests/interop/lammps-sorter/in.device")).expect("in.device");
    std::fs::write(dir.join("in.device"), input.replace("%.12g", "%.17g")).expect("write");
}

/// The sorter device as a LAMMPS model (tests/interop/lammps-sorter, from
/// ../shared/bench): imported, it has LAMMPS's particles, bonds, angles and
/// coefficients, and its run follows LAMMPS's own run of `in.device` as
/// closely as LAMMPS follows itself when one cell atom is moved by 1e-15 m.
#[test]
fn sorter_device_import_matches_lammps() {
    let dir = repo("tests/interop/lammps-sorter");
    let opts = |pert: Option<&str>| Options {
        data: dir.join("device.data"),
        input: Some(dir.join("in.device")),
        vars: pert
            .map(|p| vec![("pert".to_string(), vec![p.to_string()])])
            .unwrap_or_default(),
        ..Options::default()
    };
    let (im, _, m) = import(&opts(None));
    assert!(im.unmapped.is_empty(), "{:#?}", im.unmapped);
    // Counts and coefficients, as in.device, params.lmp and device.data
    // give them (LAMMPS's K = k/2).
    assert_eq!(m.particles.len(), 1018);
    assert_eq!(m.bonds.len(), 198);
    assert_eq!(m.angles.len(), 198);
    assert_eq!(m.scene.timestep, 1e-6);
    assert_eq!(m.scene.steps, 260_000);
    assert_eq!(m.scene.skin, 5e-7);
    for b in &m.bonds {
        match b.style {
            dmp::model::BondStyle::Potential(dmp::potentials::bond::Bond::Harmonic(h)) => {
                assert_eq!((h.k, h.r0), (0.2, 2e-6))
            }
            s => panic!("{s:?}"),
        }
    }
    let (mut cilia, mut cell) = (0, 0);
    for a in &m.angles {
        let dmp::potentials::angle::Angle::Harmonic(h) = a.potential else {
            panic!("harmonic angles")
        };
        assert_eq!(h.sin_floor, 1e-3);
        if h.k == 2.5e-14 && h.theta0 == std::f64::consts::PI {
            cilia += 1;
        } else if h.k == 1e-14 && h.theta0 == 172.0 / 180.0 * std::f64::consts::PI {
            cell += 1;
        } else {
            panic!("{h:?}");
        }
    }
    assert_eq!((cilia, cell), (154, 44));
    let names: Vec<&str> = m.types.iter().map(|t| t.name.as_str()).collect();
    assert_eq!(names, ["wall", "roots", "cilia", "cell", "gates"]);
    let frozen: Vec<bool> = m.types.iter().map(|t| t.frozen).collect();
    assert_eq!(frozen, [true, false, false, false, true]);
    // Soft pairs, A = 5e-15 J, rc = 2 µm, bonded pairs excluded, between
    // every pair of types except wall–wall, wall–root, wall–gate, gate–gate.
    let kind = &m.particles.kind;
    let mut joined = std::collections::BTreeSet::new();
    for p in &m.pairs {
        let dmp::model::PairStyle::Central(dmp::potentials::pair::Pair::Soft(s)) = p.style else {
            panic!("soft pairs")
        };
        assert_eq!((s.a, s.rc), (5e-15, 2e-6));
        assert!(p.exclude.bonded && !p.exclude.angles);
        let types = |sel: &dmp::model::Selection| -> std::collections::BTreeSet<u32> {
            match sel {
                dmp::model::Selection::All => (0..5).collect(),
                dmp::model::Selection::Members(v) => v.iter().map(|&i| kind[i as usize]).collect(),
            }
        };
        for &a in &types(&p.a) {
            for &b in &types(&p.b) {
                if !p.exclude.excludes_types(a, b) {
                    joined.insert((a.min(b), a.max(b)));
                }
            }
        }
    }
    // Pairs of two frozen types never interact in dmp, joined or not.
    joined.retain(|&(a, b)| !(frozen[a as usize] && frozen[b as usize]));
    let mut want = std::collections::BTreeSet::new();
    for a in 0..5u32 {
        for b in a..5 {
            if !(frozen[a as usize] && frozen[b as usize]) && (a, b) != (0, 1) {
                want.insert((a, b));
            }
        }
    }
    assert_eq!(joined, want);
    let on = |style: &str| -> Vec<usize> {
        m.fixes
            .iter()
            .filter(|f| f.style.name() == style)
            .map(|f| match &f.on {
                dmp::model::Selection::Members(v) => v.len(),
                dmp::model::Selection::All => 1018,
            })
            .collect()
    };
    assert_eq!(on("tether"), [11]);
    assert_eq!(on("force"), [44]);
    assert_eq!(on("drag"), [44]);
    if !lammps() {
        return;
    }

    // LAMMPS's run and its run with cell atom 955 moved by 1e-15 m: the
    // first 20,000 steps (DMP_SORTER_STEPS=260000 runs the whole pass, about
    // 12 s of LAMMPS and 6 s of dmp per run here).
    let steps: u64 = std::env::var("DMP_SORTER_STEPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(20_000);
    let n = steps.to_string();
    let base = scratch("sorter");
    sorter_files(&base);
    run_lmp(&base, "in.device", &[("nsteps", &n)]);
    let pert = scratch("sorter_perturbed");
    sorter_files(&pert);
    run_lmp(&pert, "in.device", &[("nsteps", &n), ("pert", "1e-15")]);
    let frames = |d: &Path| {
        dump_frames(&std::fs::read_to_string(d.join("run.mobile.dump")).expect("the mobile dump"))
    };
    let (lmp, lmp_pert) = (frames(&base), frames(&pert));
    // dmp's runs of the imported scene, and of it imported with the same
    // perturbation.
    let run = |m: &Model| {
        let mut sim = Simulation::new(m).expect("sets up");
        let mut out = Vec::new();
        while sim.step_index() < steps {
            sim.step().expect("runs");
            if sim.step_index().is_multiple_of(2000) {
                out.push((sim.step_index(), sim.state.pos.clone()));
            }
        }
        (out, sim.geom.clone())
    };
    let (dmp_run, geom) = run(&m);
    let (_, _, m_pert) = import(&opts(Some("1e-15")));
    let (dmp_pert, _) = run(&m_pert);
    // And with dmp's exact angle gradient instead of LAMMPS's floor.
    let (_, _, m_exact) = import(&Options {
        exact_angles: true,
        ..opts(None)
    });
    let (dmp_exact, _) = run(&m_exact);
    let mobile: Vec<u64> = lmp[0].1.keys().copied().collect();
    // Atom ID → dmp particle: each atom is `particle a<ID>`, a group.
    let index: HashMap<u64, usize> = m
        .groups
        .iter()
        .filter_map(|g| {
            Some((
                g.path.strip_prefix('a')?.parse().ok()?,
                g.members[0] as usize,
            ))
        })
        .collect();
    assert_eq!(index.len(), 1018);
    let at = |id: u64| index[&id];
    let worst = |a: &HashMap<u64, Vec<f64>>, b: &dyn Fn(u64) -> [f64; 3]| {
        mobile
            .iter()
            .map(|&id| {
                let x = [a[&id][3], a[&id][4], 0.0];
                norm(geom.delta(x, b(id)))
            })
            .fold(0.0, f64::max)
    };
    println!("sorter (1018 atoms, 209 mobile), largest position difference of a mobile atom, m:");
    println!("  step   dmp–LAMMPS  LAMMPS–LAMMPS(1e-15 m)  dmp–dmp(1e-15 m)  dmp without sin_floor–LAMMPS");
    let mut ok = true;
    for (k, (step, pos)) in dmp_run.iter().enumerate() {
        let f = lmp
            .iter()
            .find(|f| f.0 == *step)
            .expect("a frame at this step");
        let fp = lmp_pert
            .iter()
            .find(|f| f.0 == *step)
            .expect("a frame at this step");
        let d_dl = worst(&f.1, &|id| pos[at(id)]);
        let d_ll = worst(&f.1, &|id| [fp.1[&id][3], fp.1[&id][4], 0.0]);
        let p2 = &dmp_pert[k].1;
        let d_dd = mobile
            .iter()
            .map(|&id| norm(geom.delta(pos[at(id)], p2[at(id)])))
            .fold(0.0, f64::max);
        let d_exact = worst(&f.1, &|id| dmp_exact[k].1[at(id)]);
        println!(
            "  {step:>6}  {d_dl:.3e}   {d_ll:.3e}               {d_dd:.3e}         {d_exact:.3e}"
        );
        // Over the first 20,000 steps dmp stays within LAMMPS's own
        // sensitivity. Beyond, the device is chaotic (the cell meets the
        // cilia): every run departs from every other at the same rate, and
        // dmp's distance to LAMMPS stays of the size of LAMMPS's to itself
        // and dmp's to itself (up to 1.5 times over 260,000 steps).
        ok &= if *step <= 20_000 {
            d_dl <= d_ll
        } else {
            d_dl <= 3.0 * d_ll.max(d_dd)
        };
    }
    assert!(
        ok,
        "dmp departs from LAMMPS by more than LAMMPS's own sensitivity"
    );
}

/// `dmp import lammps` reads what `dmp export lammps` writes: the same
/// particles (positions and velocities bit for bit), bonds, angles,
/// dihedrals and forces at step 0. Needs no LAMMPS.
#[test]
fn export_then_import_gives_the_scene_back() {
    let helix = "scene helix { dimension 3; x -20 um .. 20 um, periodic; y -20 um .. 20 um, periodic; z -20 um .. 30 um, open; timestep 0.5 us; steps 100 }
    type bead { mass 1e-12 kg }
    type wall { mass 1e-12 kg; frozen }
    component mono(t = 0) { particle p { at (3 um * cos(t), 3 um * sin(t), 0.8 um * t); type bead; velocity (1 mm/s * cos(t), 0 mm/s, 0 mm/s) } }
    for i in 0..30 { place mono(t = 0.7 * i) as c[i] }
    line floor { from (-10 um, -10 um, -5 um); to (10 um, -10 um, -5 um); spacing 1 um; type wall }
    bond harmonic along c[*].p { k 0.05 N/m }
    angle harmonic along c[*].p { k 1e-18 J; theta0 150 deg; sin_floor 1e-3 }
    dihedral cosine along c[*].p { k 1e-19 J; n 2; phi0 180 deg }
    pair soft between all { A 1e-17 J; rc 2.5 um; exclude bonded, angles }
    fix drag on all { gamma 1e-9 kg/s }
    fix tether on c[0].p { k 0.01 N/m }
    fix tether pin on c[29].p { k 1e-6 N/m; anchor (0 um, 0 um, 16 um) }
    fix force on c[5].p { force (1 pN, 0 pN, 0 pN) }";
    let polymer = std::fs::read_to_string(repo("scenes/polymer.dmp")).expect("polymer");
    for (name, text) in [("helix", helix.to_string()), ("polymer", polymer)] {
        let (src, m) = load_text(&format!("{name}.dmp"), &text);
        let e = export::export(&src, &m, Some(100)).expect("exports");
        let dir = scratch(&format!("round_trip_{name}"));
        std::fs::write(dir.join("data.lammps"), &e.data).expect("write");
        std::fs::write(dir.join("in.lammps"), &e.input).expect("write");
        let (im, _, back) = import(&Options {
            data: dir.join("data.lammps"),
            input: Some(dir.join("in.lammps")),
            ..Options::default()
        });
        let index: HashMap<u64, usize> = back
            .groups
            .iter()
            .filter_map(|g| {
                Some((
                    g.path.strip_prefix('a')?.parse().ok()?,
                    g.members[0] as usize,
                ))
            })
            .collect();
        let n = m.particles.len();
        assert_eq!(back.particles.len(), n, "{name}");
        for i in 0..n {
            let j = index[&(i as u64 + 1)];
            assert_eq!(
                m.particles.position[i], back.particles.position[j],
                "{name}: particle {i}"
            );
            let frozen = m.types[m.particles.kind[i] as usize].frozen;
            if !frozen {
                assert_eq!(
                    m.particles.velocity[i], back.particles.velocity[j],
                    "{name}: particle {i}"
                );
            }
            assert_eq!(
                m.types[m.particles.kind[i] as usize].mass,
                back.types[back.particles.kind[j] as usize].mass
            );
        }
        assert_eq!(
            (m.bonds.len(), m.angles.len(), m.dihedrals.len()),
            (back.bonds.len(), back.angles.len(), back.dihedrals.len()),
            "{name}"
        );
        assert_eq!(back.scene.timestep, m.scene.timestep);
        assert_eq!(back.scene.steps, 100);
        let a = Simulation::new(&m).expect("sets up");
        let b = Simulation::new(&back).expect("sets up");
        let fmax = (0..n).map(|i| norm(a.state.force[i])).fold(0.0, f64::max);
        let worst = (0..n)
            .map(|i| {
                let (f, g) = (a.state.force[i], b.state.force[index[&(i as u64 + 1)]]);
                norm([f[0] - g[0], f[1] - g[1], f[2] - g[2]])
            })
            .fold(0.0, f64::max);
        println!(
            "{name}: exported and imported, step-0 forces {:.1e} of the largest; {} not mapped: {:?}",
            worst / fmax,
            im.unmapped.len(),
            im.unmapped.iter().map(|u| &u.why).collect::<Vec<_>>()
        );
        assert!(worst <= 1e-12 * fmax, "{name}: {worst:e} of {fmax:e}");
    }
}

/// The two commands as a user meets them: files written, exit codes, what
/// is refused or not mapped on standard error.
#[test]
fn the_commands_write_their_files_and_say_what_they_refuse() {
    let dmp = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_dmp"))
            .args(args)
            .current_dir(repo(""))
            .output()
            .expect("dmp runs")
    };
    let dir = scratch("cli");
    let out = dir.join("soft");
    let o = dmp(&[
        "export",
        "lammps",
        "scenes/soft_disks.dmp",
        "--out",
        out.to_str().unwrap(),
        "--steps",
        "10",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.join("data.lammps").is_file() && out.join("in.lammps").is_file());
    assert!(std::fs::read_to_string(out.join("in.lammps"))
        .unwrap()
        .contains("run             10"));
    // Refused, at the statement, exit 1.
    let o = dmp(&[
        "export",
        "lammps",
        "scenes/chain_3d.dmp",
        "--out",
        dir.join("chain").to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("dmp::export::unsupported") && err.contains("chain_3d.dmp:28"),
        "{err}"
    );
    assert!(!dir.join("chain/in.lammps").exists());
    // Import: the scene written, what is not mapped on stderr.
    let scene = dir.join("device.dmp");
    let o = dmp(&[
        "import",
        "lammps",
        "tests/interop/lammps-sorter/device.data",
        "--input",
        "tests/interop/lammps-sorter/in.device",
        "--out",
        scene.to_str().unwrap(),
        "--var",
        "gcil",
        "2e-9",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    // With a drag on the cilia (`-var gcil 2e-9`), its `if` defines a group and a fix.
    let text = std::fs::read_to_string(&scene).expect("written");
    assert!(
        text.contains("fix drag dragc on type(roots) + type(cilia) { gamma 2e-9 kg/s }"),
        "{text}"
    );
    let o = dmp(&["check", "-q", scene.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // A line that cannot be read: exit 2, with its file and line.
    std::fs::write(
        dir.join("in.bad"),
        "units si\nread_data device.data\npair_style soft ${rc}\n",
    )
    .unwrap();
    std::fs::copy(
        repo("tests/interop/lammps-sorter/device.data"),
        dir.join("device.data"),
    )
    .unwrap();
    let o = dmp(&[
        "import",
        "lammps",
        dir.join("device.data").to_str().unwrap(),
        "--input",
        dir.join("in.bad").to_str().unwrap(),
        "--out",
        dir.join("bad.dmp").to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("in.bad:3") && err.contains("variable `rc`"),
        "{err}"
    );
    // lj units without their scales: a usage error that says what to give.
    let o = dmp(&[
        "import",
        "lammps",
        dir.join("device.data").to_str().unwrap(),
        "--out",
        dir.join("lj.dmp").to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("--lj-sigma"), "{err}");
}
