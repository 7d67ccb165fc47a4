//! The data file reader's and writer's unit tests.

use super::*;

const SMALL: &str = "a test\n\n 3 atoms\n 1 bonds\n\n 2 atom types\n 1 bond types\n\n 0 10 xlo xhi\n 0 10 ylo yhi\n -0.5 0.5 zlo zhi\n\nMasses\n\n1 1.5 # bead\n2 2.0\n\nBond Coeffs # harmonic\n\n1 50.0 0.75\n\nAtoms # bond\n\n1 1 1 0.0 0.0 0.0\n2 1 2 1.0 0.0 0.0 0 0 0\n3 0 1 2.0 1e-1 0.0\n\nVelocities\n\n1 0 0 0\n2 1 0 0\n3 0 0 0\n\nBonds\n\n1 1 1 2\n";

#[test]
fn reads_a_small_file_and_writes_it_back() {
    let d = read("t.data", SMALL, None).expect("reads");
    assert_eq!(d.style, AtomStyle::Bond);
    assert_eq!(d.atoms.len(), 3);
    assert_eq!(d.atoms[2].x, [2.0, 0.1, 0.0]);
    assert_eq!(d.masses, vec![Some(1.5), Some(2.0)]);
    assert_eq!(d.type_names[0].as_deref(), Some("bead"));
    assert_eq!(d.bonds[0].atoms, [1, 2]);
    assert_eq!(d.coeffs[0].style.as_deref(), Some("harmonic"));
    assert_eq!(d.coeffs[0].rows[0].2, vec!["50.0", "0.75"]);
    assert_eq!(d.velocities[1], (2, [1.0, 0.0, 0.0]));
    // Written and read again, the same atoms, bonds and masses.
    let again = read("w.data", &d.to_text(), None).expect("reads its own output");
    assert_eq!(
        again
            .atoms
            .iter()
            .map(|a| (a.id, a.kind, a.x))
            .collect::<Vec<_>>(),
        d.atoms
            .iter()
            .map(|a| (a.id, a.kind, a.x))
            .collect::<Vec<_>>()
    );
    assert_eq!(
        again.bonds,
        d.bonds
            .iter()
            .map(|b| Topo {
                line: again.bonds[0].line,
                ..b.clone()
            })
            .collect::<Vec<_>>()
    );
    assert_eq!(again.masses, d.masses);
    assert_eq!(again.velocities, d.velocities);
}

#[test]
fn infers_the_style_from_the_columns_or_asks_for_it() {
    let atomic = "t\n\n2 atoms\n1 atom types\n\nAtoms\n\n1 1 0 0 0\n2 1 1 0 0\n";
    assert_eq!(read("a", atomic, None).unwrap().style, AtomStyle::Atomic);
    let six = "t\n\n1 atoms\n1 atom types\n\nAtoms\n\n1 1 1 0 0 0\n";
    let e = read("b", six, None).unwrap_err().to_string();
    assert!(e.contains("b:6") && e.contains("more than one"), "{e}");
    assert_eq!(
        read("b", six, Some(AtomStyle::Charge)).unwrap().atoms[0].charge,
        1.0
    );
}

#[test]
fn problems_name_their_line() {
    let bad = SMALL.replace("2 1 2 1.0 0.0 0.0 0 0 0", "2 1 7 1.0 0.0 0.0");
    let e = read("t.data", &bad, None).unwrap_err().to_string();
    assert!(
        e.starts_with("t.data:25:") && e.contains("atom type 7"),
        "{e}"
    );
    let bad = SMALL.replace(" 1 bonds", " 2 bonds");
    let e = read("t.data", &bad, None).unwrap_err().to_string();
    assert!(
        e.contains("has 1 rows, but the header declares 2 bonds"),
        "{e}"
    );
    let bad = SMALL.replace("Velocities", "Velocity");
    let e = read("t.data", &bad, None).unwrap_err().to_string();
    assert!(
        e.starts_with("t.data:28:") && e.contains("`Velocity` is neither a row of `Atoms`"),
        "{e}"
    );
    let e = read("t.data", "t\n\n3 atomz\n", None)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("t.data:3:"), "{e}");
}
