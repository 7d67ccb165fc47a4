//! The side-by-side results of `dmp bench --vs-lammps`: the samples of
//! each engine on each case, their medians, the ratios, the issue's
//! targets met or not, and the table and CSV they are printed as. Pure:
//! nothing here runs an engine.

use serde::Serialize;

/// The work a row times.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Work {
    /// The sorter device as LAMMPS's model of it (cost per step).
    Sorter,
    /// The soft-disk gas (cost per particle-step).
    SoftDisks,
}

/// The cores a row's runs had.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Cores {
    /// Both engines pinned to one CPU, dmp on one thread.
    One,
    /// Neither pinned: dmp on as many threads as cores, LAMMPS as Debian's
    /// serial `lmp` runs, on one.
    All,
}

/// What one engine measured in the repeats of one row.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Samples {
    /// The loop time of each repeat, s: the steps alone, without set-up and
    /// output (LAMMPS's `Loop time`; dmp's own, timed around its steps).
    pub loop_seconds: Vec<f64>,
    /// The peak resident set of each repeat's process, bytes.
    pub max_rss_bytes: Vec<u64>,
    /// CPU time over loop time of each repeat (under 1 on one thread when
    /// the core was shared); LAMMPS's rounded to its 0.1 %.
    pub cpu_use: Vec<f64>,
    /// LAMMPS's breakdown of each repeat's loop: (section, s); empty for
    /// dmp.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub breakdown: Vec<Vec<(String, f64)>>,
}

impl Samples {
    /// The median loop time, s.
    pub fn seconds(&self) -> Option<f64> {
        median(&self.loop_seconds)
    }

    /// The median CPU time of the loop, s: on one pinned thread, the time
    /// the engine worked, without the waits a busy machine adds.
    pub fn cpu_seconds(&self) -> Option<f64> {
        let v: Vec<f64> = self
            .loop_seconds
            .iter()
            .zip(&self.cpu_use)
            .map(|(s, c)| s * c)
            .filter(|x| x.is_finite())
            .collect();
        median(&v)
    }

    /// The median peak resident set, bytes.
    pub fn rss(&self) -> Option<f64> {
        median(
            &self
                .max_rss_bytes
                .iter()
                .map(|&b| b as f64)
                .collect::<Vec<_>>(),
        )
    }
}

/// The median of `xs` (the mean of the two middle values for an even
/// count), or none of an empty slice.
pub fn median(xs: &[f64]) -> Option<f64> {
    let mut v: Vec<f64> = xs.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    match n {
        0 => None,
        _ if n % 2 == 1 => Some(v[n / 2]),
        _ => Some(0.5 * (v[n / 2 - 1] + v[n / 2])),
    }
}

/// One case on one setting of the cores: LAMMPS's runs (none without
/// `lmp`) and dmp's, interleaved.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    /// What is timed.
    pub work: Work,
    /// Its name in the table.
    pub case: String,
    /// Particles (atoms), both engines.
    pub particles: u64,
    /// Steps of each timed loop, both engines.
    pub steps: u64,
    /// The cores the runs had.
    pub cores: Cores,
    /// dmp's threads.
    pub dmp_threads: usize,
    /// LAMMPS's samples.
    pub lammps: Option<Samples>,
    /// dmp's samples.
    pub dmp: Samples,
}

impl Row {
    /// The cost a loop time of `seconds` stands for, in [`Row::unit`]s:
    /// µs per step for the sorter, ns per particle-step for the gas.
    pub fn cost(&self, seconds: f64) -> f64 {
        match self.work {
            Work::Sorter => seconds / self.steps as f64 * 1e6,
            Work::SoftDisks => seconds / (self.steps as f64 * self.particles as f64) * 1e9,
        }
    }

    /// The unit of the costs.
    pub fn unit(&self) -> &'static str {
        match self.work {
            Work::Sorter => "µs/step",
            Work::SoftDisks => "ns/particle-step",
        }
    }

    /// LAMMPS's median cost.
    pub fn lammps_cost(&self) -> Option<f64> {
        Some(self.cost(self.lammps.as_ref()?.seconds()?))
    }

    /// dmp's median cost.
    pub fn dmp_cost(&self) -> Option<f64> {
        Some(self.cost(self.dmp.seconds()?))
    }

    /// How many times faster dmp is: LAMMPS's median over dmp's.
    pub fn speedup(&self) -> Option<f64> {
        Some(self.lammps_cost()? / self.dmp_cost()?)
    }

    /// The same on CPU times (meaningful on one pinned thread).
    pub fn cpu_speedup(&self) -> Option<f64> {
        Some(self.lammps.as_ref()?.cpu_seconds()? / self.dmp.cpu_seconds()?)
    }

    /// An engine's median peak resident set per particle, bytes.
    pub fn per_particle(s: Option<&Samples>, particles: u64) -> Option<f64> {
        Some(s?.rss()? / particles as f64)
    }
}

/// One of the targets, and whether this run meets it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Target {
    /// The target, in words.
    pub what: String,
    /// What was measured.
    pub measured: String,
    /// Met or not; none when it could not be measured (no `lmp`, one core,
    /// a size not run) or is a report without a bound.
    pub met: Option<bool>,
}

/// The targets over `rows`: dmp ≥ 5× LAMMPS per step on the sorter and ≥
/// 2× per particle-step on every gas, one core; dmp on two threads ≥ 1.8×
/// one thread on every gas from 1e5 particles; dmp's cost per
/// particle-step within 15 % over the sizes; memory per particle beside
/// LAMMPS's.
pub fn targets(rows: &[Row]) -> Vec<Target> {
    let mut out = Vec::new();
    let one = |r: &&Row| r.cores == Cores::One;
    for r in rows.iter().filter(one) {
        let (bound, per) = match r.work {
            Work::Sorter => (5.0, "per step"),
            Work::SoftDisks => (2.0, "per particle-step"),
        };
        let what = format!("{}: dmp ≥ {bound}× LAMMPS {per}, one core", r.case);
        out.push(match r.speedup() {
            Some(s) => Target {
                what,
                measured: format!(
                    "{s:.2}× (on CPU time {})",
                    r.cpu_speedup()
                        .map_or_else(|| "—".to_string(), |c| format!("{c:.2}×"))
                ),
                met: Some(s >= bound),
            },
            None => Target {
                what,
                measured: "LAMMPS not run".into(),
                met: None,
            },
        });
    }
    let gas: Vec<&Row> = rows
        .iter()
        .filter(|r| r.work == Work::SoftDisks && r.cores == Cores::One)
        .collect();
    for r in gas.iter().filter(|r| r.particles >= 100_000) {
        let all = rows
            .iter()
            .find(|a| a.work == r.work && a.particles == r.particles && a.cores == Cores::All);
        let threads = all.map_or(1, |a| a.dmp_threads);
        let what = format!(
            "{}: dmp on 2 threads ≥ 1.8× one thread{}",
            r.case,
            if threads == 2 || threads == 1 {
                String::new()
            } else {
                format!(" (measured on {threads})")
            }
        );
        out.push(
            match (all, r.dmp.seconds(), all.and_then(|a| a.dmp.seconds())) {
                (Some(_), Some(t1), Some(tn)) if threads > 1 => Target {
                    what,
                    measured: format!("{:.2}×", t1 / tn),
                    met: Some(t1 / tn >= 1.8),
                },
                _ => Target {
                    what,
                    measured: "one core only: not measured".into(),
                    met: None,
                },
            },
        );
    }
    let costs: Vec<(u64, f64)> = gas
        .iter()
        .filter_map(|r| Some((r.particles, r.dmp_cost()?)))
        .collect();
    if costs.len() >= 2 {
        let lo = costs.iter().map(|c| c.1).fold(f64::INFINITY, f64::min);
        let hi = costs.iter().map(|c| c.1).fold(0.0, f64::max);
        let spread = hi / lo - 1.0;
        let (first, last) = (costs[0], costs[costs.len() - 1]);
        // On CPU time too: a busy machine stretches one size's wall time
        // and not another's.
        let cpu: Vec<f64> = gas
            .iter()
            .filter_map(|r| Some(r.cost(r.dmp.cpu_seconds()?)))
            .collect();
        let cpu_spread = (cpu.len() == costs.len()).then(|| {
            let lo = cpu.iter().copied().fold(f64::INFINITY, f64::min);
            cpu.iter().copied().fold(0.0, f64::max) / lo - 1.0
        });
        out.push(Target {
            what: format!(
                "soft disks: dmp's cost per particle-step flat within 15 % from {} to {}, one core",
                sci(first.0),
                sci(last.0)
            ),
            measured: format!(
                "{:.0} % (largest over smallest: {} → {} ns); on CPU time {}",
                spread * 100.0,
                sig3(lo),
                sig3(hi),
                cpu_spread.map_or_else(|| "—".to_string(), |c| format!("{:.0} %", c * 100.0))
            ),
            met: Some(spread <= 0.15),
        });
    }
    if let Some(big) = gas.iter().max_by_key(|r| r.particles) {
        let per = |s: Option<&Samples>| Row::per_particle(s, big.particles);
        let marginal = |s: fn(&Row) -> Option<&Samples>| -> Option<f64> {
            let small = gas.iter().min_by_key(|r| r.particles)?;
            if small.particles == big.particles {
                return None;
            }
            Some((s(big)?.rss()? - s(small)?.rss()?) / (big.particles - small.particles) as f64)
        };
        let show = |x: Option<f64>| x.map_or("—".to_string(), |b| format!("{b:.0} B"));
        let mut measured = format!(
            "peak resident set / particles: dmp {}, LAMMPS {}",
            show(per(Some(&big.dmp))),
            show(per(big.lammps.as_ref())),
        );
        let (dm, lm) = (marginal(|r| Some(&r.dmp)), marginal(|r| r.lammps.as_ref()));
        if dm.is_some() || lm.is_some() {
            measured.push_str(&format!(
                "; per particle added from the smallest gas: dmp {}, LAMMPS {}",
                show(dm),
                show(lm)
            ));
        }
        out.push(Target {
            what: format!("memory per particle beside LAMMPS's ({})", big.case),
            measured,
            met: None,
        });
    }
    out
}

/// `n` as the table names sizes: 10000 → `1e4`, 100489 → `1.005e5`.
pub fn sci(n: u64) -> String {
    if n < 1000 {
        return n.to_string();
    }
    let e = (n as f64).log10().floor() as i32;
    let m = n as f64 / 10f64.powi(e);
    let digits = format!("{m:.3}");
    let digits = digits.trim_end_matches('0').trim_end_matches('.');
    format!("{digits}e{e}")
}

/// Three significant digits (at least the units).
pub fn sig3(x: f64) -> String {
    if x >= 100.0 {
        format!("{x:.0}")
    } else if x >= 10.0 {
        format!("{x:.1}")
    } else {
        format!("{x:.2}")
    }
}

/// The table's header line.
pub fn header() -> String {
    format!(
        "{:<22} {:>9} {:>6} {:<9} {:>8} {:>8} {:<17} {:>8} {:>9} {:>9} {:>10} {:>10}",
        "case",
        "particles",
        "steps",
        "cores",
        "LAMMPS",
        "dmp",
        "unit",
        "speed-up",
        "LAMMPS MB",
        "dmp MB",
        "LAMMPS B/p",
        "dmp B/p"
    )
}

/// LAMMPS's breakdown of a row's loop, each section's share of the loop
/// time averaged over the repeats: `Pair 9.9 %, Bond 50.8 %, …`.
pub fn breakdown(r: &Row) -> Option<String> {
    let l = r.lammps.as_ref()?;
    let first = l.breakdown.first()?;
    let shares: Vec<String> = first
        .iter()
        .map(|(name, _)| {
            let v: Vec<f64> = l
                .breakdown
                .iter()
                .zip(&l.loop_seconds)
                .filter_map(|(b, &t)| Some(b.iter().find(|s| &s.0 == name)?.1 / t))
                .collect();
            format!(
                "{name} {:.1} %",
                100.0 * v.iter().sum::<f64>() / v.len().max(1) as f64
            )
        })
        .collect();
    Some(shares.join(", "))
}

/// A row of the table.
pub fn line(r: &Row) -> String {
    let dash = || "—".to_string();
    let cores = match r.cores {
        Cores::One => "1 pinned".to_string(),
        Cores::All => format!("all: {}", r.dmp_threads),
    };
    let mb = |s: Option<&Samples>| {
        s.and_then(Samples::rss)
            .map_or_else(dash, |b| format!("{:.1}", b / 1e6))
    };
    let bpp = |s: Option<&Samples>| {
        Row::per_particle(s, r.particles).map_or_else(dash, |b| format!("{b:.0}"))
    };
    format!(
        "{:<22} {:>9} {:>6} {:<9} {:>8} {:>8} {:<17} {:>8} {:>9} {:>9} {:>10} {:>10}",
        r.case,
        r.particles,
        r.steps,
        cores,
        r.lammps_cost().map_or_else(dash, sig3),
        r.dmp_cost().map_or_else(dash, sig3),
        r.unit(),
        r.speedup().map_or_else(dash, |s| format!("{s:.2}×")),
        mb(r.lammps.as_ref()),
        mb(Some(&r.dmp)),
        bpp(r.lammps.as_ref()),
        bpp(Some(&r.dmp)),
    )
}

/// A target's line: `[met]`, `[NOT met]` or `[—]`, the target, the measure.
pub fn target_line(t: &Target) -> String {
    let mark = match t.met {
        Some(true) => "met",
        Some(false) => "NOT met",
        None => "—",
    };
    format!("[{mark}] {}: {}", t.what, t.measured)
}

/// The rows as CSV, one line each after a header; costs in the row's unit.
pub fn csv(rows: &[Row]) -> String {
    let mut s = String::from(
        "case,work,particles,steps,cores,dmp_threads,unit,lammps_cost,dmp_cost,speedup,\
         cpu_time_speedup,lammps_max_rss_bytes,dmp_max_rss_bytes,repeats\n",
    );
    let opt = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v}"));
    for r in rows {
        s.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
            r.case,
            match r.work {
                Work::Sorter => "sorter",
                Work::SoftDisks => "soft_disks",
            },
            r.particles,
            r.steps,
            match r.cores {
                Cores::One => "one",
                Cores::All => "all",
            },
            r.dmp_threads,
            r.unit(),
            opt(r.lammps_cost()),
            opt(r.dmp_cost()),
            opt(r.speedup()),
            opt(r.cpu_speedup()),
            opt(r.lammps.as_ref().and_then(Samples::rss)),
            opt(r.dmp.rss()),
            r.dmp.loop_seconds.len(),
        ));
    }
    s
}

#[cfg(test)]
mod tests;
