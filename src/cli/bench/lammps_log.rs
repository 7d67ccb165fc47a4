//! What LAMMPS reports of a run's time loop, read from the screen output of
//! `lmp`: the `Loop time of T on P procs for N steps with A atoms` line,
//! the CPU use below it and the `MPI task timing breakdown` table.
//!
//! LAMMPS's loop time is the wall time of the steps alone: the set-up (reading
//! the input, creating the atoms, the first neighbour list and forces) and
//! what follows the `run` are outside it. Its breakdown splits it into
//! `Pair`, `Bond`, `Neigh`, `Comm`, `Output`, `Modify` (the fixes) and
//! `Other`.

/// One run's time loop as LAMMPS reports it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LoopReport {
    /// Wall time of the loop, s.
    pub seconds: f64,
    /// MPI ranks.
    pub procs: u32,
    /// Steps of the loop.
    pub steps: u64,
    /// Atoms at its end.
    pub atoms: u64,
    /// CPU time over wall time of the loop (LAMMPS prints a percentage);
    /// under 1 on a single thread when the core was shared.
    pub cpu_use: Option<f64>,
    /// The breakdown, in LAMMPS's order: a section's name and its average
    /// time over the ranks, s.
    pub sections: Vec<(String, f64)>,
}

/// The report of the last `run` in `screen`, LAMMPS's screen output (or
/// log), or why there is none.
pub fn parse(screen: &str) -> Result<LoopReport, String> {
    let lines: Vec<&str> = screen.lines().collect();
    let Some(at) = lines
        .iter()
        .rposition(|l| l.trim_start().starts_with("Loop time of"))
    else {
        return Err("LAMMPS's output has no `Loop time of …` line (did the run fail?)".into());
    };
    let (seconds, procs, steps, atoms) = loop_line(lines[at])?;
    let mut cpu_use = None;
    let mut sections = Vec::new();
    let mut in_table = false;
    for line in &lines[at + 1..] {
        let t = line.trim();
        if cpu_use.is_none() && t.contains("% CPU use") {
            cpu_use = t
                .split('%')
                .next()
                .and_then(|p| p.trim().parse::<f64>().ok())
                .map(|p| p / 100.0);
        } else if t.starts_with("Section |") {
            in_table = true;
        } else if in_table {
            if t.starts_with("---") {
                continue;
            }
            if t.is_empty() {
                break;
            }
            let cols: Vec<&str> = t.split('|').map(str::trim).collect();
            // Section | min | avg | max | %varavg | %total; `Other` has
            // its average alone.
            let avg = cols.get(2).and_then(|c| c.parse::<f64>().ok());
            match (cols.first(), avg) {
                (Some(name), Some(avg)) if !name.is_empty() => {
                    sections.push((name.to_string(), avg))
                }
                _ => return Err(format!("LAMMPS's timing breakdown: cannot read `{t}`")),
            }
        } else if t.starts_with("Loop time of") {
            break;
        }
    }
    Ok(LoopReport {
        seconds,
        procs,
        steps,
        atoms,
        cpu_use,
        sections,
    })
}

/// `Loop time of 1.08152 on 1 procs for 20000 steps with 1018 atoms`.
fn loop_line(line: &str) -> Result<(f64, u32, u64, u64), String> {
    let w: Vec<&str> = line.split_whitespace().collect();
    let bad = || format!("LAMMPS's loop line: cannot read `{}`", line.trim());
    if w.len() < 13 || w[4] != "on" || w[7] != "for" || w[9] != "steps" || w[10] != "with" {
        return Err(bad());
    }
    let seconds: f64 = w[3].parse().map_err(|_| bad())?;
    let procs: u32 = w[5].parse().map_err(|_| bad())?;
    let steps: u64 = w[8].parse().map_err(|_| bad())?;
    let atoms: u64 = w[11].parse().map_err(|_| bad())?;
    if !(seconds >= 0.0 && seconds.is_finite()) {
        return Err(bad());
    }
    Ok((seconds, procs, steps, atoms))
}

/// The version LAMMPS prints first, e.g. `29 Sep 2021 - Update 2`.
pub fn version(screen: &str) -> Option<String> {
    let l = screen.lines().find(|l| l.starts_with("LAMMPS ("))?;
    Some(
        l.trim_start_matches("LAMMPS (")
            .trim_end_matches(')')
            .to_string(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The end of Debian's `lmp` (29 Sep 2021) running the sorter device.
    const SORTER: &str = "LAMMPS (29 Sep 2021 - Update 2)
Setting up Verlet run ...
Step Time PotEng E_bond E_angle E_vdwl KinEng v_cx v_cy
       0 0 1.2e-16 0 0 0 0 1e-5 2e-5
Loop time of 1.08152 on 1 procs for 20000 steps with 1018 atoms

48.4% CPU use with 1 MPI tasks x 1 OpenMP threads

MPI task timing breakdown:
Section |  min time  |  avg time  |  max time  |%varavg| %total
---------------------------------------------------------------
Pair    | 0.10758    | 0.10758    | 0.10758    |   0.0 |  9.95
Bond    | 0.54932    | 0.54932    | 0.54932    |   0.0 | 50.79
Neigh   | 0.029676   | 0.029676   | 0.029676   |   0.0 |  2.74
Comm    | 0.017504   | 0.017504   | 0.017504   |   0.0 |  1.62
Output  | 0.00026809 | 0.00026809 | 0.00026809 |   0.0 |  0.02
Modify  | 0.28007    | 0.28007    | 0.28007    |   0.0 | 25.90
Other   |            | 0.0971     |            |       |  8.98

Nlocal:        1018.00 ave        1018 max        1018 min
Total wall time: 0:00:01
";

    #[test]
    fn reads_the_loop_time_cpu_use_and_breakdown() {
        let r = parse(SORTER).expect("parses");
        assert_eq!(r.seconds, 1.08152);
        assert_eq!((r.procs, r.steps, r.atoms), (1, 20000, 1018));
        assert_eq!(r.cpu_use, Some(0.484));
        let names: Vec<&str> = r.sections.iter().map(|s| s.0.as_str()).collect();
        assert_eq!(
            names,
            ["Pair", "Bond", "Neigh", "Comm", "Output", "Modify", "Other"]
        );
        assert_eq!(r.sections[1].1, 0.54932);
        assert_eq!(r.sections[6].1, 0.0971);
        // The sections add up to the loop time, to LAMMPS's rounding.
        let sum: f64 = r.sections.iter().map(|s| s.1).sum();
        assert!((sum - r.seconds).abs() < 1e-4, "{sum}");
        assert_eq!(version(SORTER).as_deref(), Some("29 Sep 2021 - Update 2"));
    }

    /// Of two runs, the last is the one reported; a run with a large
    /// atom count and a time in exponent notation reads too.
    #[test]
    fn reads_the_last_run() {
        let text = "Loop time of 0.5 on 1 procs for 10 steps with 4 atoms\n\n\
                    Loop time of 9.3e+01 on 2 procs for 1000 steps with 1000000 atoms\n\n\
                    100.0% CPU use with 2 MPI tasks x no OpenMP threads\n";
        let r = parse(text).expect("parses");
        assert_eq!(
            (r.seconds, r.procs, r.steps, r.atoms),
            (93.0, 2, 1000, 1_000_000)
        );
        assert_eq!(r.cpu_use, Some(1.0));
        assert!(r.sections.is_empty());
    }

    #[test]
    fn a_failed_run_or_a_garbled_line_is_an_error() {
        let e = parse("ERROR: Unknown command: pair_stlye soft (src/input.cpp:232)\n")
            .expect_err("no loop");
        assert!(e.contains("Loop time"), "{e}");
        let e = parse("Loop time of 1.0 on 1 procs for many steps with 4 atoms\n")
            .expect_err("garbled");
        assert!(e.contains("cannot read"), "{e}");
        let e = parse(
            "Loop time of 1 on 1 procs for 2 steps with 3 atoms\nSection |  min time  |  avg time\n\
             -----\nPair    | 0.1 | x |\n",
        )
        .expect_err("garbled row");
        assert!(e.contains("Pair"), "{e}");
    }
}
