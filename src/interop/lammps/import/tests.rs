//! The importer's unit tests.

use super::commands::type_range;
use super::topology::chains;
use super::*;
use crate::interop::lammps::num;
use crate::interop::lammps::units::LjScale;

#[test]
fn chains_follow_shared_atoms_either_way() {
    let bonds = [[1, 2], [3, 2], [3, 4], [7, 8]];
    let c = chains(&bonds);
    assert_eq!(c.len(), 2);
    assert!(
        c[0] == vec![1, 2, 3, 4] || c[0] == vec![4, 3, 2, 1],
        "{c:?}"
    );
    // A ring of angles closes on itself.
    let angles = [[4, 1, 2], [1, 2, 3], [2, 3, 4], [3, 4, 1]];
    let c = chains(&angles);
    assert_eq!(c.len(), 1, "{c:?}");
    assert_eq!(c[0].len(), 6, "{c:?}");
    let mut got: Vec<[u64; 3]> = c[0].windows(3).map(|w| [w[0], w[1], w[2]]).collect();
    got.iter_mut().for_each(|t| {
        if t[0] > t[2] {
            t.reverse()
        }
    });
    got.sort();
    let mut want: Vec<[u64; 3]> = angles.to_vec();
    want.iter_mut().for_each(|t| {
        if t[0] > t[2] {
            t.reverse()
        }
    });
    want.sort();
    assert_eq!(got, want);
}

/// Write `files` into a fresh folder and import its `d.data` with `in.x`.
fn import_files(
    name: &str,
    files: &[(&str, &str)],
    lj: Option<LjScale>,
) -> Result<Imported, LammpsError> {
    let dir = std::env::temp_dir().join(format!("dmp-import-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp folder");
    for (f, text) in files {
        std::fs::write(dir.join(f), text).expect("write");
    }
    let r = import(&Options {
        data: dir.join("d.data"),
        input: files
            .iter()
            .any(|f| f.0 == "in.x")
            .then(|| dir.join("in.x")),
        lj,
        ..Options::default()
    });
    let _ = std::fs::remove_dir_all(&dir);
    r
}

const DATA: &str = "t\n\n4 atoms\n3 bonds\n2 angles\n\n3 atom types\n1 bond types\n1 angle types\n\n0 40 xlo xhi\n0 40 ylo yhi\n-1 1 zlo zhi\n\nMasses\n\n1 12.0 # carbon\n2 1.0\n3 1.0\n\nAtoms # molecular\n\n1 1 1 1 1 0\n2 1 1 2.5 1 0\n3 1 2 4 1 0\n4 1 3 39.5 1 0 -1 0 0\n\nBonds\n\n1 1 1 2\n2 1 2 3\n3 1 3 4\n\nAngles\n\n1 1 1 2 3\n2 1 2 3 4\n";

#[test]
fn units_styles_and_exclusions_come_in() {
    let input = "units real\ndimension 2\natom_style molecular\nread_data d.data\n\
            pair_style lj/cut 10.0\npair_coeff * * 0.1 3.0\npair_coeff 1 3 0.2 3.5 8.0\n\
            neigh_modify exclude type 2 2\nbond_style harmonic\nbond_coeff 1 100.0 1.5\n\
            angle_style harmonic\nangle_coeff 1 50.0 120.0\nspecial_bonds lj 0 0 1\n\
            group heavy type 1\nfix 1 all nve\nfix 2 heavy spring/self 5.0\ntimestep 2.0\nrun 100\n";
    let im = import_files("units", &[("d.data", DATA), ("in.x", input)], None).expect("imports");
    let s = &im.scene;
    // kcal/mol → J, Å → m: 0.1 kcal/mol = 6.947695e-22 J.
    let kcal = 4184.0 / 6.02214076e23;
    assert!(
        s.contains(&format!("epsilon {} J; sigma 3e-10 m", num(0.1 * kcal))),
        "{s}"
    );
    assert!(
        s.contains(&format!(
            "epsilon {} J; sigma 3.5e-10 m; rc 8e-10 m",
            num(0.2 * kcal)
        )),
        "{s}"
    );
    // K = k/2 for bonds and angles; the spring/self's K is k.
    let stiff = kcal / 1e-10 / 1e-10;
    assert!(
        s.contains(&format!(
            "k {} N/m; length 1.5e-10 m",
            num(2.0 * 100.0 * stiff)
        )),
        "{s}"
    );
    assert!(
        s.contains(&format!(
            "k {} J; theta0 {} rad; sin_floor 1e-3",
            num(100.0 * kcal),
            num(120.0 / 180.0 * std::f64::consts::PI)
        )),
        "{s}"
    );
    assert!(
        s.contains(&format!(
            "fix tether f2 on type(heavy) {{ k {} N/m }}",
            num(5.0 * stiff)
        )),
        "{s}"
    );
    assert!(s.contains("exclude bonded, angles"), "{s}");
    assert!(
        s.contains("timestep 2e-15 s") && s.contains("steps 100"),
        "{s}"
    );
    // 2-2 excluded: the kernel over types 1 and 2 leaves it out, rather
    // than rows that route around it.
    let pairs: Vec<&str> = s.lines().filter(|l| l.starts_with("pair ")).collect();
    assert!(
        pairs[1].starts_with("pair lj lj_2 between type(heavy) + type(t2) {")
            && pairs[1].ends_with("; exclude bonded, angles, types (t2, t2) }"),
        "{pairs:#?}"
    );
    assert!(!s.contains("between type(t2), type(t2)"), "{s}");
    // Atom 4 is unwrapped by its image flag (x = 39.5 − 40 Å): its bond
    // to atom 3 is then 4.5 Å, not 35.5 Å.
    assert!(s.contains("particle a4 { at (-5e-11 m, 1e-10 m)"), "{s}");
    // Only LAMMPS's unshifted energies differ.
    assert_eq!(im.unmapped.len(), 1, "{:#?}", im.unmapped);
    assert!(im.unmapped[0].why.contains("shift no"));
    // The scene builds.
    let src = crate::model::load_str("i.dmp", s).expect("parses");
    let m = src.nominal().expect("builds");
    assert_eq!(
        (m.particles.len(), m.bonds.len(), m.angles.len()),
        (4, 3, 2)
    );
}

#[test]
fn what_cannot_be_read_or_mapped_is_said_with_its_line() {
    // lj units without scales.
    let e = import_files(
        "lj",
        &[
            ("d.data", DATA),
            ("in.x", "atom_style molecular\nread_data d.data\n"),
        ],
        None,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("`units lj` is reduced units"), "{e}");
    let scale = Some(LjScale {
        sigma: 1e-9,
        epsilon: 1e-21,
        mass: 1e-26,
    });
    // An unknown variable, at its line.
    let e = import_files(
        "var",
        &[
            ("d.data", DATA),
            (
                "in.x",
                "units si\natom_style molecular\nread_data d.data\npair_style soft ${rc}\n",
            ),
        ],
        scale,
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("in.x:4:") && e.contains("`rc` is not defined"),
        "{e}"
    );
    // A triclinic box.
    let tilted = DATA.replace("-1 1 zlo zhi\n", "-1 1 zlo zhi\n1 0 0 xy xz yz\n");
    let e = import_files("tilt", &[("d.data", &tilted)], scale)
        .unwrap_err()
        .to_string();
    assert!(e.contains("d.data:14:") && e.contains("triclinic"), "{e}");
    // Commands that are not mapped are listed with their line.
    let im = import_files(
            "unmapped",
            &[("d.data", DATA), ("in.x", "units lj\natom_style molecular\nread_data d.data\nvelocity all create 1.0 1234\nfix 1 all nvt temp 1 1 1\nfix 2 all momentum 1 linear 1 1 1\nkspace_style ewald 1e-4\ndump 1 all atom 10 x.dump\nrun 10\n")],
            scale,
        )
        .expect("imports");
    let lines: Vec<&str> = im
        .unmapped
        .iter()
        .map(|u| u.at.rsplit(':').next().unwrap_or(""))
        .collect();
    for l in ["4", "5", "6", "7"] {
        assert!(lines.contains(&l), "line {l}: {:#?}", im.unmapped);
    }
    assert!(
        im.scene.contains("in.x:8: dump 1 all atom 10 x.dump"),
        "{}",
        im.scene
    );
    // Without bond and angle styles, the topology is listed too.
    assert!(
        im.unmapped.iter().any(|u| u.text == "3 bonds"),
        "{:#?}",
        im.unmapped
    );
}

#[test]
fn type_ranges() {
    assert_eq!(type_range("*", 5), Some((1, 5)));
    assert_eq!(type_range("2*", 5), Some((2, 5)));
    assert_eq!(type_range("*3", 5), Some((1, 3)));
    assert_eq!(type_range("4", 5), Some((4, 4)));
    assert_eq!(type_range("6", 5), None);
}
