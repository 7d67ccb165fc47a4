//! The exporter's unit tests.

use super::*;
use crate::interop::lammps::data::AtomStyle;

fn export_text(text: &str) -> Result<Export, Vec<String>> {
    let src = crate::model::load_str("t.dmp", text)
        .map_err(|e| e.1.iter().map(|d| d.message.clone()).collect::<Vec<_>>())?;
    let m = src
        .nominal()
        .map_err(|d| d.iter().map(|d| d.message.clone()).collect::<Vec<_>>())?;
    export(&src, &m, Some(10)).map_err(|d| {
        d.iter()
            .map(|d| {
                let (l, _) = src.sources.line_col(d.span.file, d.span.start);
                format!("{l}: {}", d.message)
            })
            .collect()
    })
}

#[test]
fn ranges_of_ids() {
    assert_eq!(id_ranges(&[0, 1, 2, 4, 6, 7]), vec!["1:3", "5", "7:8"]);
    assert_eq!(ident("cilia.up[3].bond@12"), "cilia_up_3__bond_12");
}

#[test]
fn a_soft_gas_with_a_tether_and_drag() {
    let e = export_text(
            "scene s { dimension 2; x 0 um .. 20 um, periodic; y 0 um .. 20 um, reflect; timestep 1 us; steps 10 }
             type bead { mass 1e-11 kg }
             type wall { mass 1e-11 kg; frozen }
             rect gas { from (1 um, 1 um); to (9 um, 9 um); spacing 2 um; type bead; velocity (1 mm/s, 0 mm/s) }
             line floor { from (0 um, 0 um); to (18 um, 0 um); spacing 2 um; type wall }
             pair soft between all { A 5e-15 J; rc 2.2 um }
             fix tether hold on gas[0] { k 0.01 N/m }
             fix drag on gas { gamma 2e-8 kg/s; flow (1 mm/s, 0 mm/s) }
             fix accel g on gas { accel (0 m/s^2, -9.81 m/s^2) }",
        )
        .expect("exports");
    let i = &e.input;
    assert!(i.contains("boundary        p f p"), "{i}");
    assert!(i.contains("pair_style      soft 2.2e-6"), "{i}");
    assert!(
        i.contains("fix             hold g1 spring/self 0.01"),
        "{i}"
    );
    assert!(i.contains("viscous 2e-8"), "{i}");
    assert!(
        i.contains("_flow mobile addforce 2.0000000000000002e-11 0 0"),
        "{i}"
    );
    assert!(i.contains("wall/reflect ylo EDGE yhi EDGE"), "{i}");
    assert!(i.contains("neigh_modify    exclude type 2 2"), "{i}");
    let d = super::super::data::read("data.lammps", &e.data, None).expect("reads back");
    assert_eq!(d.atoms.len(), 25 + 10);
    assert_eq!(d.style, AtomStyle::Atomic);
    assert_eq!(d.velocities.len(), 35);
    assert_eq!(d.velocities[0].1, [1e-3, 0.0, 0.0]);
    assert_eq!(d.velocities[30].1, [0.0; 3], "frozen particles do not move");
}

#[test]
fn excluded_pairs_of_types_have_no_coefficients_or_are_neighbour_exclusions() {
    // Types a, b: the soft kernel skips (a, b), the gauss kernel joins
    // every pair but (b, b). So (a, b) has gauss alone, (b, b) soft alone,
    // and a kernel that skipped both would leave them to `neigh_modify`.
    let e = export_text(
        "scene s { dimension 2; timestep 1 us; steps 10 }
             type a { mass 1e-11 kg }
             type b { mass 1e-11 kg }
             line la { from (0 um, 0 um); to (8 um, 0 um); count 5; type a }
             line lb { from (0 um, 2 um); to (8 um, 2 um); count 5; type b }
             pair soft between all { A 5e-15 J; rc 2.2 um; exclude types (b, a) }
             pair gauss between all { A 1e-20 J; sigma 1 um; rc 2 um; exclude types (b, b) }",
    )
    .expect("exports");
    let i = &e.input;
    assert!(i.contains("pair_style      hybrid/overlay soft"), "{i}");
    let coeffs: Vec<&str> = i.lines().filter(|l| l.starts_with("pair_coeff")).collect();
    assert_eq!(coeffs.len(), 4, "{coeffs:#?}");
    assert!(
        coeffs[0].starts_with("pair_coeff      1 1 soft")
            && coeffs[1].starts_with("pair_coeff      1 1 gauss")
    );
    assert!(
        coeffs[2].starts_with("pair_coeff      1 2 gauss"),
        "{coeffs:#?}"
    );
    assert!(
        coeffs[3].starts_with("pair_coeff      2 2 soft"),
        "{coeffs:#?}"
    );
    assert!(!i.contains("exclude type"), "{i}");
    // Both kernels skipping (a, b): LAMMPS leaves the pair out of its lists.
    let e = export_text(
        "scene s { dimension 2; timestep 1 us; steps 10 }
             type a { mass 1e-11 kg }
             type b { mass 1e-11 kg }
             line la { from (0 um, 0 um); to (8 um, 0 um); count 5; type a }
             line lb { from (0 um, 2 um); to (8 um, 2 um); count 5; type b }
             pair soft between all { A 5e-15 J; rc 2.2 um; exclude types (a, b) }",
    )
    .expect("exports");
    assert!(
        e.input.contains("neigh_modify    exclude type 1 2"),
        "{}",
        e.input
    );
}

#[test]
fn bonds_angles_and_their_coefficients() {
    let e = export_text(
        "scene s { dimension 2; timestep 1 us; steps 10 }
             type bead { mass 1e-11 kg }
             line l { from (0 um, 0 um); to (8 um, 0 um); count 5; type bead }
             bond harmonic along l { k 0.2 N/m; length 2 um }
             angle harmonic along l { k 2.5e-14 J; theta0 180 deg; sin_floor 1e-3 }
             pair soft between all { A 5e-15 J; rc 2 um; exclude bonded, angles }",
    )
    .expect("exports");
    assert!(
        e.input.contains("bond_coeff       1 0.1 2e-6"),
        "{}",
        e.input
    );
    assert!(
        e.input.contains("angle_coeff      1 1.25e-14 180"),
        "{}",
        e.input
    );
    assert!(
        e.input.contains("special_bonds   lj 0.0 0.0 1.0"),
        "{}",
        e.input
    );
    assert!(
        e.notes.iter().all(|n| !n.contains("sin_floor")),
        "{:?}",
        e.notes
    );
    assert!(e.input.contains("boundary        m m p"), "{}", e.input);
}

#[test]
fn what_lammps_cannot_run_is_refused_where_it_is_written() {
    let e = export_text(
        "scene s { dimension 2; timestep 1 us; steps 10; integrator overdamped }
             type bead { mass 1e-11 kg }
             line l { from (0 um, 0 um); to (8 um, 0 um); count 5; type bead }
             bond rigid along l
             fix drag on l { gamma 1e-8 kg/s }
             angle cosine bend along l { k 1e-19 J; theta0 120 deg }",
    )
    .expect_err("refused");
    assert!(
        e.iter()
            .any(|m| m.starts_with("1: `integrator overdamped`")),
        "{e:?}"
    );
    assert!(e.iter().any(|m| m.starts_with("4: a rigid bond")), "{e:?}");
    assert!(
        e.iter().any(|m| m.starts_with("6: `angle cosine`")),
        "{e:?}"
    );
}
