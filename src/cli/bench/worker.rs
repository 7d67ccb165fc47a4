//! `dmp bench --worker SCENE` (hidden): the child process in which
//! `--vs-lammps` times dmp, so that its peak memory is its own, as LAMMPS's
//! is. It builds the scene, times `--worker-steps` steps alone, as LAMMPS's
//! `Loop time` does (no set-up, no output: the worker writes nothing but
//! one line of JSON at the end), and prints what it measured.

use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

use crate::engine::Simulation;
use crate::model::{self, Realization};

/// What the worker prints, one JSON line on standard output.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Measured {
    /// Particles of the scene.
    pub particles: u64,
    /// Steps timed.
    pub steps: u64,
    /// Threads of the pool the steps ran on.
    pub threads: usize,
    /// Loading and building the scene and setting up the simulation
    /// (neighbour list and first forces), s.
    pub setup_seconds: f64,
    /// The wall time of the steps, s.
    pub loop_seconds: f64,
    /// The CPU time of the whole process during the steps, s.
    pub loop_cpu_seconds: f64,
}

/// The CPU time of this process so far, s.
fn cpu_seconds() -> f64 {
    // SAFETY: `t` is plain data that clock_gettime fills.
    unsafe {
        let mut t: libc::timespec = std::mem::zeroed();
        if libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut t) != 0 {
            return f64::NAN;
        }
        t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9
    }
}

/// Build `scene`, time `steps` steps on `threads` threads, print a
/// [`Measured`].
pub fn run(scene: &Path, steps: u64, threads: usize) -> ExitCode {
    match measure(scene, steps, threads) {
        Ok(m) => match serde_json::to_string(&m) {
            Ok(s) => {
                println!("{s}");
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(2)
            }
        },
        Err((code, why)) => {
            eprintln!("{why}");
            ExitCode::from(code)
        }
    }
}

fn measure(scene: &Path, steps: u64, threads: usize) -> Result<Measured, (u8, String)> {
    let clock = Instant::now();
    let src = match model::load(scene) {
        Ok(s) => s,
        Err(model::LoadError::Io(p, e)) => {
            return Err((2, format!("error: cannot read {}: {e}", p.display())))
        }
        Err(model::LoadError::Invalid(src, d)) => return Err((1, src.sources.render(&d, false))),
    };
    let model = src
        .build(&Realization {
            seed: None,
            run_index: Some(0),
            population: None,
        })
        .map_err(|d| (1, src.sources.render(&d, false)))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| (2, format!("error: cannot start {threads} threads: {e}")))?;
    pool.install(|| {
        let mut sim = Simulation::new(&model).map_err(|e| (1, format!("error: {e}")))?;
        let setup_seconds = clock.elapsed().as_secs_f64();
        let cpu = cpu_seconds();
        let t = Instant::now();
        for _ in 0..steps {
            sim.step().map_err(|e| (1, format!("error: {e}")))?;
        }
        let loop_seconds = t.elapsed().as_secs_f64();
        Ok(Measured {
            particles: model.particles.len() as u64,
            steps,
            threads,
            setup_seconds,
            loop_seconds,
            loop_cpu_seconds: cpu_seconds() - cpu,
        })
    })
}
