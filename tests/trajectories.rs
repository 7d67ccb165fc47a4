//! The trajectory and signal files of `dmp run`: their headers, units and
//! columns, image flags that unwrap a periodic path, the formats a scene or
//! the command line chooses, and (where a Python environment with ASE,
//! meshio and numpy is at hand) every shipped scene's files read by those
//! tools (`tests/interop/read_trajectories.py`).

use std::path::{Path, PathBuf};
use std::process::Command;

fn dmp(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_dmp"))
        .args(args)
        .env("CI", "1")
        .output()
        .expect("dmp runs")
}

fn tmp(name: &str) -> PathBuf {
    let p = std::env::temp_dir().join(format!("dmp-traj-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&p);
    std::fs::create_dir_all(&p).unwrap();
    p
}

fn run_ok(args: &[&str]) {
    let out = dmp(args);
    assert!(
        out.status.success(),
        "dmp {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn text(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The frames of an extended XYZ file: (comment line, rows of fields).
fn xyz_frames(text: &str) -> Vec<(String, Vec<Vec<String>>)> {
    let mut lines = text.lines();
    let mut frames = vec![];
    while let Some(n) = lines.next() {
        let n: usize = n.trim().parse().expect("a particle count");
        let comment = lines.next().expect("a comment line").to_string();
        let rows = (0..n)
            .map(|_| {
                lines
                    .next()
                    .expect("a particle line")
                    .split_whitespace()
                    .map(str::to_string)
                    .collect()
            })
            .collect();
        frames.push((comment, rows));
    }
    frames
}

/// The value of `key=` in an extended XYZ comment line (quotes removed).
fn key<'a>(comment: &'a str, key: &str) -> &'a str {
    let at = comment
        .find(&format!("{key}="))
        .unwrap_or_else(|| panic!("no {key} in {comment}"));
    let rest = &comment[at + key.len() + 1..];
    match rest.strip_prefix('"') {
        Some(q) => &q[..q.find('"').unwrap()],
        None => rest.split_whitespace().next().unwrap(),
    }
}

/// Two beads crossing a periodic x axis (10 um long) in opposite
/// directions many times, without interactions; y reflects.
const CROSSING: &str = r#"
scene crossing {
  dimension 2
  x 0 um .. 10 um, periodic
  y 0 um .. 10 um, reflect
  timestep 1 us
  steps 200
  trajectory 10 us
}
type Ar { mass 1e-15 kg }
type bead { mass 2e-15 kg; temperature = 300 K }
particle fast { at (9 um, 5 um); type Ar; velocity (0.9 m/s, 0 m/s) }
particle back { at (1 um, 2 um); type bead; velocity (-0.7 m/s, 0 m/s) }
sensor where { record position; of all; component all; every 10 us }
"#;

#[test]
fn image_flags_unwrap_a_path_across_a_periodic_box_in_xyz_and_dump() {
    let dir = tmp("crossing");
    let scene = dir.join("crossing.dmp");
    std::fs::write(&scene, CROSSING).unwrap();
    let out = dir.join("out");
    run_ok(&[
        "run",
        scene.to_str().unwrap(),
        "--format",
        "xyz,dump",
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    let frames = xyz_frames(&text(&out.join("trajectory.xyz")));
    assert_eq!(frames.len(), 21);
    let start = [9e-6, 1e-6];
    let speed = [0.9, -0.7];
    let l_angstrom = 10e-6 / 1e-10;
    let mut crossed = [0, 0];
    for (f, (comment, rows)) in frames.iter().enumerate() {
        let t = f as f64 * 10e-6;
        assert_eq!(key(comment, "Step"), (10 * f).to_string());
        assert_eq!(key(comment, "pbc"), "T F F");
        for (i, row) in rows.iter().enumerate() {
            // species pos(3) dmp_type masses momenta(3) velo(3) forces(3) image(3) temperature
            assert_eq!(row.len(), 19, "{row:?}");
            let x: f64 = row[1].parse().unwrap();
            let image: i32 = row[15].parse().unwrap();
            assert!((0.0..l_angstrom).contains(&x), "wrapped into the box: {x}");
            let unwrapped = x + f64::from(image) * l_angstrom;
            let want = (start[i] + speed[i] * t) / 1e-10;
            assert!(
                (unwrapped - want).abs() < 1e-6 * l_angstrom,
                "frame {f} particle {i}: {unwrapped} vs {want}"
            );
            assert_eq!(row[16], "0", "no image on a reflecting axis");
            crossed[i] = image;
        }
        // velo in Å/fs; momenta / masses the same in ASE's units.
        let row = &rows[0];
        let velo: f64 = row[9].parse().unwrap();
        assert!((velo - 0.9e-5).abs() < 1e-18, "{velo}");
        let mass: f64 = row[5].parse().unwrap();
        let momentum: f64 = row[6].parse().unwrap();
        let ase_fs = 1e-15 / (1e-10 * (1.660_539_040e-27_f64 / 1.602_176_620_8e-19).sqrt());
        assert!((momentum / mass * ase_fs - velo).abs() < 1e-12 * velo);
        assert!((mass - 1e-15 / 1.660_539_040e-27).abs() < 1e-3);
    }
    // 0.9 m/s for 200 us from 9 um: 189 um, 18 wraps; back: 1 - 140 um, -14.
    assert_eq!(crossed, [18, -14]);
    // The dump carries the same flags, in SI.
    let dump = text(&out.join("trajectory.lammpstrj"));
    assert!(dump.starts_with("ITEM: UNITS\nsi\nITEM: TIME\n0\nITEM: TIMESTEP\n0\n"));
    assert_eq!(dump.matches("ITEM: TIMESTEP").count(), 21);
    assert_eq!(dump.matches("ITEM: UNITS").count(), 1);
    assert!(
        dump.contains("ITEM: BOX BOUNDS pp ff ff\n0 "),
        "{dump:.300}"
    );
    assert!(dump
        .contains("ITEM: ATOMS id type radius x y z ix iy iz vx vy vz fx fy fz d_temperature\n"));
    let last = dump.rsplit("ITEM: ATOMS").next().unwrap();
    let rows: Vec<Vec<&str>> = last
        .lines()
        .skip(1)
        .map(|l| l.split_whitespace().collect())
        .collect();
    assert_eq!(rows[0][..2], ["1", "1"]);
    assert_eq!(rows[1][..2], ["2", "2"]);
    assert_eq!(rows[0][6], "18");
    assert_eq!(rows[1][6], "-14");
    // A property the first type lacks is NaN there; the second carries it.
    assert_eq!(rows[0][15], "NaN");
    assert_eq!(rows[1][15], "300");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_xyz_header_states_the_box_the_units_and_the_columns() {
    let dir = tmp("header");
    let scene = dir.join("crossing.dmp");
    std::fs::write(&scene, CROSSING).unwrap();
    let out = dir.join("out");
    run_ok(&[
        "run",
        scene.to_str().unwrap(),
        "--steps",
        "0",
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    let frames = xyz_frames(&text(&out.join("trajectory.xyz")));
    let (comment, rows) = &frames[0];
    // 10 um in Å; a 2-D scene has no third cell vector.
    let lattice: Vec<f64> = key(comment, "Lattice")
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(lattice.len(), 9);
    for (k, v) in lattice.iter().enumerate() {
        let want = if k == 0 || k == 4 { 1e5 } else { 0.0 };
        assert!((v - want).abs() < 1e-9, "Lattice {lattice:?}");
    }
    assert_eq!(key(comment, "Origin"), "0 0 0");
    assert_eq!(
        key(comment, "Properties"),
        "species:S:1:pos:R:3:dmp_type:S:1:masses:R:1:momenta:R:3:velo:R:3:forces:R:3:image:I:3:temperature:R:1"
    );
    for (k, v) in [
        ("length_unit", "Angstrom"),
        ("time_unit", "fs"),
        ("velo_unit", "Angstrom/fs"),
        ("forces_unit", "eV/Angstrom"),
        ("masses_unit", "amu"),
        ("scene", "crossing"),
        ("Time", "0"),
    ] {
        assert_eq!(key(comment, k), v, "{comment}");
    }
    // A type named by an element symbol is that element; others are X.
    assert_eq!(rows[0][0], "Ar");
    assert_eq!(rows[0][4], "Ar");
    assert_eq!(rows[1][0], "X");
    assert_eq!(rows[1][4], "bead");
    // Full precision: the position reads back to the same f64 in metres.
    let x: f64 = rows[0][1].parse().unwrap();
    assert_eq!(x, 9e-6 / 1e-10);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn signals_are_csv_named_by_group_path_and_npy_with_the_same_numbers() {
    let dir = tmp("signals");
    let scene = dir.join("crossing.dmp");
    std::fs::write(&scene, CROSSING).unwrap();
    let out = dir.join("out");
    run_ok(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    let csv = text(&out.join("signals/where.csv"));
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time,fast[0].x,fast[0].y,back[0].x,back[0].y"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 21);
    let npy = std::fs::read(out.join("signals/where.npy")).unwrap();
    assert_eq!(&npy[..8], b"\x93NUMPY\x01\x00");
    let len = u16::from_le_bytes([npy[8], npy[9]]) as usize;
    let header = std::str::from_utf8(&npy[10..10 + len]).unwrap();
    assert!(header.contains("'descr': '<f8'") && header.contains("'shape': (21, 5)"));
    let values: Vec<f64> = npy[10 + len..]
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
        .collect();
    assert_eq!(
        values,
        rows.concat(),
        "the .npy holds the CSV's numbers, bit for bit"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

fn names_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = walk(dir)
        .into_iter()
        .map(|p| p.strip_prefix(dir).unwrap().display().to_string())
        .filter(|n| n != "summary.json")
        .collect();
    names.sort();
    names
}

fn walk(dir: &Path) -> Vec<PathBuf> {
    let mut out = vec![];
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            out.extend(walk(&p));
        } else {
            out.push(p);
        }
    }
    out
}

#[test]
fn the_scene_and_the_command_line_choose_the_formats() {
    let dir = tmp("formats");
    let scene = dir.join("f.dmp");
    let body = "type bead { mass 1e-15 kg }\nparticle a { at (1 um, 1 um); type bead }\nsensor s { record position; of a; every 1 us }\n";
    std::fs::write(
        &scene,
        format!("scene f {{ dimension 2; timestep 1 us; steps 4; trajectory 2 us; trajectory_format dump, vtu; signal_format npy }}\n{body}"),
    )
    .unwrap();
    let s = scene.to_str().unwrap();
    let run_in = |name: &str, extra: &[&str]| {
        let out = dir.join(name);
        let mut args = vec!["run", s, "--out", out.to_str().unwrap(), "-q"];
        args.extend_from_slice(extra);
        run_ok(&args);
        names_in(&out)
    };
    assert_eq!(
        run_in("scene", &[]),
        [
            "signals/s.npy",
            "trajectory.lammpstrj",
            "trajectory.pvd",
            "vtu/f_0.vtu",
            "vtu/f_2.vtu",
            "vtu/f_4.vtu"
        ]
    );
    let pvd = text(&dir.join("scene/trajectory.pvd"));
    assert!(
        pvd.contains("<DataSet timestep=\"2e-6\" part=\"0\" file=\"vtu/f_2.vtu\"/>"),
        "{pvd}"
    );
    let vtu = text(&dir.join("scene/vtu/f_2.vtu"));
    assert!(
        vtu.contains("header_type=\"UInt64\"")
            && vtu.contains("Name=\"velocity\" NumberOfComponents=\"3\"")
    );
    // The command line replaces each kind it names, and only that kind.
    assert_eq!(
        run_in("xyz", &["--format", "xyz"]),
        ["signals/s.npy", "trajectory.xyz"]
    );
    assert_eq!(
        run_in("csv", &["--format", "csv,npy", "--no-trajectory"]),
        ["signals/s.csv", "signals/s.npy"]
    );
    // --trajectory-every replaces the interval.
    run_in("every", &["--format", "xyz", "--trajectory-every", "1"]);
    assert_eq!(
        xyz_frames(&text(&dir.join("every/trajectory.xyz"))).len(),
        5
    );
    // A scene without `trajectory`: nothing by default, the first and last
    // frames when a format is asked for.
    std::fs::write(
        &scene,
        format!("scene f {{ dimension 2; timestep 1 us; steps 4 }}\n{body}"),
    )
    .unwrap();
    assert_eq!(run_in("plain", &[]), ["signals/s.csv", "signals/s.npy"]);
    run_in("asked", &["--format", "xyz"]);
    let frames = xyz_frames(&text(&dir.join("asked/trajectory.xyz")));
    let steps: Vec<&str> = frames.iter().map(|(c, _)| key(c, "Step")).collect();
    assert_eq!(steps, ["0", "4"]);
    // An unknown format is a located error with the choices.
    std::fs::write(
        &scene,
        format!(
            "scene f {{ dimension 2; timestep 1 us; steps 4; trajectory_format xyz, pdb }}\n{body}"
        ),
    )
    .unwrap();
    let out = dmp(&["check", s]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("pdb") && err.contains("`vtu`"), "{err}");
    assert_eq!(dmp(&["run", s, "--format", "pdb"]).status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The Python interpreter of an environment with ASE, meshio and numpy:
/// `DMP_INTEROP_PYTHON`, else `target/interop-venv/bin/python` if present.
fn interop_python() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("DMP_INTEROP_PYTHON") {
        return Some(PathBuf::from(p));
    }
    let p = Path::new("target/interop-venv/bin/python");
    p.is_file().then(|| p.to_path_buf())
}

#[test]
fn every_shipped_scene_is_read_by_ase_meshio_and_numpy() {
    let required = std::env::var_os("DMP_INTEROP_REQUIRED").is_some_and(|v| v != "0");
    let Some(python) = interop_python().filter(|p| p.is_file()) else {
        assert!(
            !required,
            "DMP_INTEROP_REQUIRED is set but no Python with ASE, meshio and numpy was found (DMP_INTEROP_PYTHON)"
        );
        println!(
            "note: skipped: no Python environment with ASE, meshio and numpy (set DMP_INTEROP_PYTHON, or run .ci/run, which makes target/interop-venv)"
        );
        return;
    };
    let out = Command::new(&python)
        .arg("tests/interop/read_trajectories.py")
        .arg(env!("CARGO_BIN_EXE_dmp"))
        .arg("scenes")
        .env("CI", "1")
        .output()
        .expect("python runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    println!("{stdout}");
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("interop: all "), "{stdout}");
}

/// The writer thread's errors reach the run: a `.vtu` frame that cannot be
/// written (its folder replaced by a file under the run) is an error naming the file,
/// not a panic, and the trajectory with lost frames is not put in place.
#[test]
fn a_frame_that_cannot_be_written_fails_the_run_with_the_path() {
    use dmp::engine::Simulation;
    use dmp::io::trajectory::Trajectory;
    use dmp::model::{self, Realization, TrajectoryFormat};
    let text = r#"
scene s { dimension 2; x 0 um .. 20 um, periodic; y 0 um .. 20 um, reflect; timestep 1 us; steps 200 }
type bead { mass 1e-11 kg }
rect gas { from (1 um, 1 um); to (19 um, 19 um); spacing 3 um; type bead; velocity (1 m/s, -0.5 m/s) }
"#;
    let src = model::load_str("w.dmp", text).unwrap_or_else(|e| panic!("{:?}", e.1));
    let m = src
        .build(&Realization::default())
        .unwrap_or_else(|d| panic!("{}", src.sources.render(&d, false)));
    let out = tmp("writer_error");
    let mut sim = Simulation::new(&m).unwrap();
    let formats = [TrajectoryFormat::Xyz, TrajectoryFormat::Vtu];
    let mut t = Trajectory::create(&m, &sim.state, &out, &formats, 200, 201).unwrap();
    t.frame(&sim.state, 0, 0.0).unwrap();
    // Every frame handed over so far is on disk once the trajectory is marked.
    t.mark().unwrap();
    assert!(out.join("vtu/s_000.vtu").exists());
    std::fs::remove_dir_all(out.join("vtu")).unwrap();
    std::fs::write(out.join("vtu"), b"not a folder").unwrap();
    let mut error = None;
    while sim.step_index() < 200 && error.is_none() {
        sim.step().unwrap();
        t.step(&sim.state);
        error = t.frame(&sim.state, sim.step_index(), sim.time()).err();
    }
    let e = error.map_or_else(|| t.finish().unwrap_err(), |e| e);
    assert!(e.to_string().contains("vtu"), "{e}");
    assert!(
        !out.join("trajectory.xyz").exists(),
        "a trajectory with lost frames is not put in place"
    );
}
