//! Tests of the pure part of `--vs-lammps`: medians, costs, ratios, targets, the table.
use super::*;

fn samples(secs: &[f64], rss: &[u64]) -> Samples {
    Samples {
        loop_seconds: secs.to_vec(),
        max_rss_bytes: rss.to_vec(),
        cpu_use: vec![1.0; secs.len()],
        breakdown: Vec::new(),
    }
}

fn row(work: Work, particles: u64, steps: u64, cores: Cores, l: Option<f64>, d: f64) -> Row {
    Row {
        work,
        case: match work {
            Work::Sorter => "sorter".into(),
            Work::SoftDisks => format!("soft disks {}", sci(particles)),
        },
        particles,
        steps,
        cores,
        dmp_threads: if cores == Cores::One { 1 } else { 2 },
        lammps: l.map(|l| samples(&[l * 1.1, l, l * 0.9], &[40 << 20, 40 << 20, 41 << 20])),
        dmp: samples(&[d, d * 1.2, d * 0.95], &[20 << 20; 3]),
    }
}

#[test]
fn medians() {
    assert_eq!(median(&[]), None);
    assert_eq!(median(&[3.0, 1.0, 2.0]), Some(2.0));
    assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]), Some(2.5));
    assert_eq!(median(&[5.0]), Some(5.0));
}

#[test]
fn costs_and_ratios_in_the_rows_units() {
    // The sorter: 20,000 steps in 0.428 s is 21.4 µs/step.
    let s = row(Work::Sorter, 1018, 20_000, Cores::One, Some(0.428), 0.204);
    assert!((s.lammps_cost().unwrap() - 21.4).abs() < 1e-9);
    assert!((s.dmp_cost().unwrap() - 10.2).abs() < 1e-9);
    assert!((s.speedup().unwrap() - 21.4 / 10.2).abs() < 1e-9);
    // Half the core to LAMMPS, all of it to dmp: on CPU time dmp's lead
    // halves.
    let mut busy = s.clone();
    if let Some(l) = busy.lammps.as_mut() {
        l.cpu_use = vec![0.5; 3];
    }
    assert!((busy.cpu_speedup().unwrap() - 0.5 * 21.4 / 10.2).abs() < 1e-9);
    // 1e4 disks, 1000 steps in 0.67 s: 67 ns per particle-step.
    let g = row(Work::SoftDisks, 10_000, 1000, Cores::One, Some(0.67), 0.8);
    assert!((g.lammps_cost().unwrap() - 67.0).abs() < 1e-9);
    assert!((g.dmp_cost().unwrap() - 80.0).abs() < 1e-9);
    assert!((Row::per_particle(Some(&g.dmp), g.particles).unwrap() - 2097.152).abs() < 1e-9);
    let none = row(Work::SoftDisks, 10_000, 1000, Cores::One, None, 0.8);
    assert_eq!(none.speedup(), None);
    assert!(line(&none).contains('—'));
}

#[test]
fn lammps_breakdown_as_shares_of_the_loop() {
    let mut r = row(Work::Sorter, 1018, 20_000, Cores::One, Some(1.0), 0.5);
    assert_eq!(breakdown(&r), None);
    if let Some(l) = r.lammps.as_mut() {
        l.loop_seconds = vec![1.0, 2.0];
        l.breakdown = vec![
            vec![("Pair".into(), 0.25), ("Bond".into(), 0.75)],
            vec![("Pair".into(), 0.5), ("Bond".into(), 1.5)],
        ];
    }
    assert_eq!(breakdown(&r).as_deref(), Some("Pair 25.0 %, Bond 75.0 %"));
}

#[test]
fn targets_met_and_not() {
    let rows = vec![
        row(Work::Sorter, 1018, 20_000, Cores::One, Some(0.428), 0.204),
        row(Work::SoftDisks, 10_000, 1000, Cores::One, Some(0.67), 0.30),
        row(Work::SoftDisks, 10_000, 1000, Cores::All, Some(0.67), 0.16),
        row(Work::SoftDisks, 1_000_000, 100, Cores::One, Some(9.3), 3.2),
        row(Work::SoftDisks, 1_000_000, 100, Cores::All, Some(9.3), 1.6),
    ];
    let t = targets(&rows);
    let find = |s: &str| {
        t.iter()
            .find(|x| x.what.starts_with(s))
            .unwrap_or_else(|| panic!("{s}: {t:#?}"))
    };
    // 2.10× on the sorter: below 5×.
    assert_eq!(find("sorter: dmp ≥ 5×").met, Some(false));
    assert_eq!(
        find("sorter: dmp ≥ 5×").measured,
        "2.10× (on CPU time 2.10×)"
    );
    // 67/30 and 93/32: above 2×.
    assert_eq!(find("soft disks 1e4: dmp ≥ 2×").met, Some(true));
    assert_eq!(find("soft disks 1e6: dmp ≥ 2×").met, Some(true));
    // Two threads: 2.0× at 1e6; 1e4 is below the size the target is for.
    assert_eq!(find("soft disks 1e6: dmp on 2 threads").met, Some(true));
    assert!(!t
        .iter()
        .any(|x| x.what.starts_with("soft disks 1e4: dmp on 2")));
    // 30 → 32 ns: 7 %, flat.
    let flat = find("soft disks: dmp's cost per particle-step flat");
    assert_eq!(flat.met, Some(true), "{flat:?}");
    assert!(flat.what.contains("from 1e4 to 1e6"), "{}", flat.what);
    // 20 MiB at both sizes: nothing per added particle; LAMMPS's 40 MiB.
    let mem = find("memory per particle");
    assert_eq!(mem.met, None);
    assert!(
        mem.measured.contains("dmp 21 B, LAMMPS 42 B"),
        "{}",
        mem.measured
    );
    assert!(
        mem.measured.contains("dmp 0 B, LAMMPS 0 B"),
        "{}",
        mem.measured
    );
    // Without LAMMPS the comparisons are not measured, the rest is.
    let alone: Vec<Row> = rows
        .iter()
        .cloned()
        .map(|mut r| {
            r.lammps = None;
            r
        })
        .collect();
    let t = targets(&alone);
    assert_eq!(
        t.iter().filter(|x| x.measured == "LAMMPS not run").count(),
        3
    );
    assert_eq!(t.iter().filter(|x| x.met == Some(true)).count(), 2);
    // A spread over 15 % is not flat; one thread alone does not measure
    // the speed-up on two.
    let steep = vec![
        row(Work::SoftDisks, 10_000, 1000, Cores::One, None, 0.30),
        row(
            Work::SoftDisks,
            100_489,
            300,
            Cores::One,
            None,
            0.30 * 0.3 * 10.0489 * 1.2,
        ),
    ];
    let t = targets(&steep);
    let flat = t.iter().find(|x| x.what.contains("flat")).expect("flat");
    assert_eq!(flat.met, Some(false), "{flat:?}");
    assert_eq!(
        flat.measured,
        "20 % (largest over smallest: 30.0 → 36.0 ns); on CPU time 20 %"
    );
    let two = t
        .iter()
        .find(|x| x.what.contains("2 threads"))
        .expect("2 threads");
    assert_eq!(two.met, None);
}

#[test]
fn names_numbers_and_csv() {
    assert_eq!(sci(10_000), "1e4");
    assert_eq!(sci(100_489), "1.005e5");
    assert_eq!(sci(1_000_000), "1e6");
    assert_eq!(sci(1018), "1.018e3");
    assert_eq!(sig3(21.4), "21.4");
    assert_eq!(sig3(123.4), "123");
    assert_eq!(sig3(9.876), "9.88");
    let rows = vec![row(
        Work::Sorter,
        1018,
        20_000,
        Cores::One,
        Some(0.428),
        0.204,
    )];
    let c = csv(&rows);
    let lines: Vec<&str> = c.lines().collect();
    assert_eq!(lines.len(), 2);
    assert_eq!(
        lines[0].split(',').count(),
        lines[1].split(',').count(),
        "{c}"
    );
    assert!(
        lines[1].starts_with("sorter,sorter,1018,20000,one,1,µs/step,"),
        "{c}"
    );
    let h = header();
    let l = line(&rows[0]);
    assert_eq!(h.chars().count(), l.chars().count(), "\n{h}\n{l}");
    assert!(
        l.contains("21.4") && l.contains("10.2") && l.contains("2.10×"),
        "{l}"
    );
}
