//! `dmp bench --vs-lammps`: dmp and LAMMPS (`lmp`) on the same work in one
//! invocation, each as a child process, interleaved (LAMMPS, dmp, LAMMPS,
//! dmp …), first both pinned to one core, then on all cores; the medians,
//! their ratios and the targets.
//!
//! The work: the sorter device as LAMMPS's model of it
//! (`benches/lammps/sorter`, run by `lmp` as it is and imported for dmp with
//! `dmp import lammps`), and the soft-disk gas of `dmp bench` at each size
//! (`benches/lammps/soft-disks/in.soft` for LAMMPS, the bench's generator
//! with LAMMPS's skin for dmp). Both engines run the same number of steps
//! and report the wall time of those steps alone: LAMMPS its `Loop time`,
//! dmp the hidden `dmp bench --worker` ([`super::worker`]).

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use super::child;
use super::lammps_log;
use super::report::{self, Cores, Row, Samples, Work};
use super::worker::Measured;
use crate::interop::lammps::import;

/// The inputs, built in so that the comparison runs from any folder: (file
/// name in the scratch folder, text).
const INPUTS: [(&str, &str); 4] = [
    (
        "device.data",
        include_str!("../../../benches/lammps/sorter/device.data"),
    ),
    (
        "params.lmp",
        include_str!("../../../benches/lammps/sorter/params.lmp"),
    ),
    (
        "in.device",
        include_str!("../../../benches/lammps/sorter/in.device"),
    ),
    (
        "in.soft",
        include_str!("../../../benches/lammps/soft-disks/in.soft"),
    ),
];

/// `in.device`'s recording intervals set past any run, so that its dumps
/// and averages write at step 0 alone, in LAMMPS's set-up and outside its
/// loop time, as dmp writes nothing.
const NO_RECORDING: &str = "100000000";

/// The atoms of the sorter device.
const SORTER_ATOMS: u64 = 1018;

/// What `--vs-lammps` runs.
#[derive(Debug, Clone)]
pub struct Options {
    /// Soft-disk sizes, particles (each rounded up to a square lattice).
    pub sizes: Vec<usize>,
    /// Steps of every gas; none: [`default_steps`] of each size.
    pub steps: Option<u64>,
    /// Steps of the sorter.
    pub sorter_steps: u64,
    /// Repeats of each case on each setting of the cores.
    pub repeats: usize,
    /// `lmp`; none: found on the PATH.
    pub lmp: Option<PathBuf>,
    /// The CPU of the one-core runs; none: the last this process may use.
    pub cpu: Option<usize>,
    /// dmp's threads in the all-core runs.
    pub threads: usize,
    /// Write the rows (with every sample) and targets as JSON here.
    pub json: Option<PathBuf>,
    /// Write the rows as CSV here.
    pub csv: Option<PathBuf>,
}

/// The steps of a gas of `n` particles: about 3e7 particle-steps, rounded
/// to hundreds, within 100..=1000 (1e4: 1000, 1.005e5: 300, 1e6: 100),
/// which with 3 repeats keeps the default comparison to a few minutes;
/// every size rebuilds its neighbour list a few times at least (about every
/// 60 steps).
pub fn default_steps(n: u64) -> u64 {
    ((3e7 / n as f64 / 100.0).round() as u64 * 100).clamp(100, 1000)
}

/// One case: the same work for both engines.
struct Case {
    work: Work,
    name: String,
    particles: u64,
    steps: u64,
    lammps_args: Vec<String>,
    scene: PathBuf,
}

/// An executable file named `name` in a folder of the PATH.
fn on_path(name: &str) -> Option<PathBuf> {
    use std::os::unix::fs::PermissionsExt;
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join(name))
        .find(|p| {
            std::fs::metadata(p).is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
        })
}

/// A scratch folder removed when dropped.
struct Scratch(PathBuf);

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Write the inputs into `dir`, import the sorter for dmp, write the gases;
/// the cases in the order they run.
fn prepare(dir: &Path, o: &Options) -> Result<Vec<Case>, String> {
    for (name, text) in INPUTS {
        std::fs::write(dir.join(name), text)
            .map_err(|e| format!("cannot write {}: {e}", dir.join(name).display()))?;
    }
    let n = o.sorter_steps.to_string();
    let vars = [
        ("nsteps", n.as_str()),
        ("rec", NO_RECORDING),
        ("snap", NO_RECORDING),
    ];
    let imported = import::import(&import::Options {
        data: dir.join("device.data"),
        input: Some(dir.join("in.device")),
        vars: vars
            .iter()
            .map(|(k, v)| (k.to_string(), vec![v.to_string()]))
            .collect(),
        ..import::Options::default()
    })
    .map_err(|e| format!("importing the sorter's LAMMPS model: {e}"))?;
    if let Some(u) = imported.unmapped.first() {
        return Err(format!(
            "importing the sorter's LAMMPS model: `{}` is not mapped ({}), so dmp would not run the same model",
            u.text, u.why
        ));
    }
    let sorter = dir.join("sorter.dmp");
    std::fs::write(&sorter, &imported.scene)
        .map_err(|e| format!("cannot write {}: {e}", sorter.display()))?;
    let lammps = |args: &[&str]| -> Vec<String> {
        ["-nocite", "-log", "none"]
            .iter()
            .chain(args)
            .map(|s| s.to_string())
            .collect()
    };
    let mut cases = vec![Case {
        work: Work::Sorter,
        name: "sorter (LAMMPS model)".into(),
        particles: SORTER_ATOMS,
        steps: o.sorter_steps,
        lammps_args: lammps(&[
            "-in",
            "in.device",
            "-var",
            "nsteps",
            &n,
            "-var",
            "rec",
            NO_RECORDING,
            "-var",
            "snap",
            NO_RECORDING,
        ]),
        scene: sorter,
    }];
    for &size in o.sizes.iter().filter(|&&n| n > 0) {
        let side = (size as f64).sqrt().ceil() as u64;
        let particles = side * side;
        let steps = o.steps.unwrap_or_else(|| default_steps(particles));
        let scene = dir.join(format!("soft-disks-{side}.dmp"));
        std::fs::write(
            &scene,
            super::soft_disks(particles as usize, Some("0.3 um")),
        )
        .map_err(|e| format!("cannot write {}: {e}", scene.display()))?;
        cases.push(Case {
            work: Work::SoftDisks,
            name: format!("soft disks {}", report::sci(particles)),
            particles,
            steps,
            lammps_args: lammps(&[
                "-in",
                "in.soft",
                "-var",
                "side",
                &side.to_string(),
                "-var",
                "nsteps",
                &steps.to_string(),
            ]),
            scene,
        });
    }
    Ok(cases)
}

/// The last lines of a child's output, for a message.
fn tail(f: &child::Finished) -> String {
    let text = format!("{}{}", f.stdout, f.stderr);
    let lines: Vec<&str> = text.lines().collect();
    lines[lines.len().saturating_sub(8)..]
        .iter()
        .map(|l| format!("  | {l}\n"))
        .collect()
}

/// One LAMMPS run of `case`: its loop time, peak memory and CPU use, and
/// its version line.
fn lammps_once(
    lmp: &Path,
    dir: &Path,
    case: &Case,
    pin: Option<usize>,
) -> Result<(lammps_log::LoopReport, u64, Option<String>), String> {
    let mut cmd = Command::new(lmp);
    cmd.current_dir(dir).args(&case.lammps_args);
    let f = child::run(cmd, pin).map_err(|e| format!("cannot run {}: {e}", lmp.display()))?;
    let what = format!("LAMMPS on {} ({})", case.name, f.status);
    if !f.ok {
        return Err(format!("{what} failed:\n{}", tail(&f)));
    }
    let r = lammps_log::parse(&f.stdout).map_err(|e| format!("{what}: {e}\n{}", tail(&f)))?;
    if r.steps != case.steps || r.atoms != case.particles {
        return Err(format!(
            "{what} ran {} steps with {} atoms, not {} with {}",
            r.steps, r.atoms, case.steps, case.particles
        ));
    }
    Ok((r, f.max_rss_bytes, lammps_log::version(&f.stdout)))
}

/// One dmp run of `case` in a worker process on `threads` threads.
fn dmp_once(case: &Case, pin: Option<usize>, threads: usize) -> Result<(f64, u64, f64), String> {
    let exe =
        std::env::current_exe().map_err(|e| format!("cannot find dmp's own executable: {e}"))?;
    let mut cmd = Command::new(&exe);
    cmd.arg("bench")
        .arg("--worker")
        .arg(&case.scene)
        .args(["--worker-steps", &case.steps.to_string()])
        .args(["--worker-threads", &threads.to_string()]);
    let f = child::run(cmd, pin).map_err(|e| format!("cannot run {}: {e}", exe.display()))?;
    let what = format!("dmp on {} ({})", case.name, f.status);
    if !f.ok {
        return Err(format!("{what} failed:\n{}", tail(&f)));
    }
    let m: Measured = serde_json::from_str(f.stdout.trim())
        .map_err(|e| format!("{what}: cannot read the worker's report: {e}\n{}", tail(&f)))?;
    if m.steps != case.steps || m.particles != case.particles {
        return Err(format!(
            "{what} ran {} steps with {} particles, not {} with {}",
            m.steps, m.particles, case.steps, case.particles
        ));
    }
    Ok((
        m.loop_seconds,
        f.max_rss_bytes,
        m.loop_cpu_seconds / m.loop_seconds,
    ))
}

/// Run the comparison; print the table on standard output as its rows
/// complete, then the targets.
pub fn run(o: Options) -> ExitCode {
    let lmp = match &o.lmp {
        Some(p) if p.is_file() => Some(p.clone()),
        Some(p) => {
            eprintln!(
                "error: --lmp {}: no such file\n  help: name LAMMPS's executable, or leave --lmp out to use `lmp` on the PATH",
                p.display()
            );
            return ExitCode::from(2);
        }
        None => on_path("lmp"),
    };
    if lmp.is_none() {
        eprintln!(
            "note: LAMMPS (`lmp`) is not on the PATH, so only dmp's side is timed.\n  help: install it (Debian, Ubuntu: `apt-get install lammps`) or name it with `--lmp PATH`"
        );
    }
    let allowed = child::allowed_cpus();
    let cpu = match o.cpu {
        Some(c) if allowed.contains(&c) => c,
        Some(c) => {
            eprintln!("error: --cpu {c}: this process may run on CPUs {allowed:?} only");
            return ExitCode::from(2);
        }
        None => allowed.last().copied().unwrap_or(0),
    };
    let dir = std::env::temp_dir().join(format!("dmp-vs-lammps-{}", std::process::id()));
    if let Err(e) = std::fs::create_dir_all(&dir) {
        eprintln!(
            "error: cannot make the scratch folder {}: {e}",
            dir.display()
        );
        return ExitCode::from(2);
    }
    let scratch = Scratch(dir);
    let cases = match prepare(&scratch.0, &o) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let settings: Vec<(Cores, Option<usize>, usize)> = if o.threads > 1 {
        vec![(Cores::One, Some(cpu), 1), (Cores::All, None, o.threads)]
    } else {
        vec![(Cores::One, Some(cpu), 1)]
    };
    let engines = if lmp.is_some() { 2 } else { 1 };
    let total = (cases.len() * settings.len() * o.repeats * engines) as u64;
    eprintln!(
        "{} cases × {} core settings × {} repeats, {}; one core is CPU {cpu}, all cores {} dmp threads",
        cases.len(),
        settings.len(),
        o.repeats,
        if lmp.is_some() { "LAMMPS and dmp interleaved" } else { "dmp alone" },
        o.threads
    );
    let bar = progress(total);
    let say = |s: String| match &bar {
        Some(b) => b.suspend(|| println!("{s}")),
        None => println!("{s}"),
    };
    say(report::header());
    let mut rows = Vec::new();
    let mut version = None;
    for case in &cases {
        for &(cores, pin, threads) in &settings {
            let mut l = lmp.as_ref().map(|_| Samples::default());
            let mut d = Samples::default();
            for r in 0..o.repeats {
                let at = format!(
                    "{}, {}, repeat {}/{}",
                    case.name,
                    if cores == Cores::One {
                        "one core"
                    } else {
                        "all cores"
                    },
                    r + 1,
                    o.repeats
                );
                if let (Some(lmp), Some(l)) = (&lmp, l.as_mut()) {
                    if let Some(b) = &bar {
                        b.set_message(format!("LAMMPS: {at}"));
                    }
                    match lammps_once(lmp, &scratch.0, case, pin) {
                        Ok((report, rss, v)) => {
                            l.loop_seconds.push(report.seconds);
                            l.max_rss_bytes.push(rss);
                            l.cpu_use.push(report.cpu_use.unwrap_or(f64::NAN));
                            l.breakdown.push(report.sections);
                            version = version.or(v);
                        }
                        Err(e) => return fail(&bar, &e),
                    }
                    if let Some(b) = &bar {
                        b.inc(1);
                    }
                }
                if let Some(b) = &bar {
                    b.set_message(format!("dmp: {at}"));
                }
                match dmp_once(case, pin, threads) {
                    Ok((s, rss, cpu)) => {
                        d.loop_seconds.push(s);
                        d.max_rss_bytes.push(rss);
                        d.cpu_use.push(cpu);
                    }
                    Err(e) => return fail(&bar, &e),
                }
                if let Some(b) = &bar {
                    b.inc(1);
                }
            }
            let row = Row {
                work: case.work,
                case: case.name.clone(),
                particles: case.particles,
                steps: case.steps,
                cores,
                dmp_threads: threads,
                lammps: l,
                dmp: d,
            };
            say(report::line(&row));
            rows.push(row);
        }
    }
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let targets = report::targets(&rows);
    println!();
    for r in rows.iter().filter(|r| r.cores == Cores::One) {
        if let Some(b) = report::breakdown(r) {
            println!("LAMMPS's loop, {}, one core: {b}", r.case);
        }
    }
    println!();
    for t in &targets {
        println!("{}", report::target_line(t));
    }
    println!("{}", legend(version.as_deref(), cpu, o.threads));
    // A one-core run that had under 90 % of its core waited for another
    // process: its time is not the engine's alone.
    let shared = rows
        .iter()
        .filter(|r| r.cores == Cores::One)
        .flat_map(|r| r.lammps.iter().chain([&r.dmp]))
        .flat_map(|s| s.cpu_use.iter())
        .fold(f64::INFINITY, |a, &b| a.min(b));
    if shared < 0.9 {
        println!(
            "note: a one-core run had {:.0} % of its CPU: the machine was busy, and the times include waiting",
            shared * 100.0
        );
    }
    let mut code = ExitCode::SUCCESS;
    if let Some(p) = &o.json {
        let doc = serde_json::json!({
            "lammps": lmp.as_ref().map(|p| serde_json::json!({
                "executable": p.display().to_string(),
                "version": version,
            })),
            "pinned_cpu": cpu,
            "threads_all_cores": o.threads,
            "repeats": o.repeats,
            "rows": rows,
            "targets": targets,
        });
        code = write(p, serde_json::to_vec_pretty(&doc).unwrap_or_default()).unwrap_or(code);
    }
    if let Some(p) = &o.csv {
        code = write(p, report::csv(&rows).into_bytes()).unwrap_or(code);
    }
    code
}

/// What the columns mean.
fn legend(version: Option<&str>, cpu: usize, threads: usize) -> String {
    format!(
        "\nLAMMPS, dmp: the median over the repeats of the cost of the time loop alone, in the unit of its row \
         (LAMMPS{}: its `Loop time`; dmp: its steps timed in a worker process; neither includes set-up or output).\n\
         speed-up: LAMMPS's median over dmp's (above 1: dmp is faster).\n\
         cores: `1 pinned`: both engines on CPU {cpu} alone, dmp on one thread; `all: {threads}`: neither pinned, \
         dmp on {threads} threads, LAMMPS on one (Debian's `lmp` is one process of one thread).\n\
         MB, B/p: the median peak resident set of the engine's process (executable, libraries, input, model and state), \
         and that over the particles.",
        version.map_or(String::new(), |v| format!(" {v}"))
    )
}

/// A progress bar on a terminal, none otherwise.
fn progress(total: u64) -> Option<indicatif::ProgressBar> {
    use std::io::IsTerminal;
    let show = std::io::stderr().is_terminal() && std::env::var_os("CI").is_none();
    show.then(|| {
        let b = indicatif::ProgressBar::new(total);
        b.set_style(
            indicatif::ProgressStyle::with_template("{spinner} {wide_bar} {pos}/{len} runs  {msg}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        // A run at 1e6 particles takes half a minute: the spinner shows it is alive.
        b.enable_steady_tick(std::time::Duration::from_millis(250));
        b
    })
}

fn fail(bar: &Option<indicatif::ProgressBar>, why: &str) -> ExitCode {
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    eprintln!("error: {why}");
    ExitCode::from(1)
}

fn write(p: &Path, bytes: Vec<u8>) -> Option<ExitCode> {
    match crate::io::atomic::write(p, &bytes) {
        Ok(()) => None,
        Err(e) => {
            eprintln!("error: cannot write {}: {e}", p.display());
            Some(ExitCode::from(2))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_steps_keep_a_few_rebuilds_and_minutes() {
        assert_eq!(default_steps(10_000), 1000);
        assert_eq!(default_steps(100_489), 300);
        assert_eq!(default_steps(1_000_000), 100);
        assert_eq!(default_steps(10_000_000), 100);
        assert_eq!(default_steps(100), 1000);
    }

    /// The inputs built in are the repository's, and the sorter imports
    /// with nothing left unmapped, as many atoms as LAMMPS has.
    #[test]
    fn the_inputs_import_and_the_gas_matches_lammps_lattice() {
        let dir = std::env::temp_dir().join(format!("dmp-vs-lammps-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("scratch");
        let scratch = Scratch(dir);
        let o = Options {
            sizes: vec![10_000, 100_000],
            steps: None,
            sorter_steps: 2000,
            repeats: 1,
            lmp: None,
            cpu: None,
            threads: 1,
            json: None,
            csv: None,
        };
        let cases = prepare(&scratch.0, &o).expect("prepares");
        assert_eq!(cases.len(), 3);
        assert_eq!(cases[2].particles, 317 * 317);
        assert_eq!(cases[2].steps, 300);
        assert!(cases[2]
            .lammps_args
            .windows(2)
            .any(|w| w == ["side", "317"]));
        for c in &cases {
            let src = crate::model::load(&c.scene).unwrap_or_else(|e| panic!("{e:?}"));
            let m = src
                .build(&crate::model::Realization::default())
                .unwrap_or_else(|d| panic!("{}", src.sources.render(&d, false)));
            assert_eq!(m.particles.len() as u64, c.particles, "{}", c.name);
            if c.work == Work::SoftDisks {
                assert_eq!(m.scene.skin, 0.3e-6, "LAMMPS's skin");
            }
        }
        assert!(!scratch.0.join("run.final.dump").exists());
    }
}
