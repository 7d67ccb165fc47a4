//! Figures of an ensemble, drawn into `OUT/figures/` as PNG (and two GIFs):
//! the fingerprints of a soft and a rigid cell (paper Fig. 9), data against
//! network output over the training and validation runs (Figs. 10, 11), the
//! loss curve, the device with each cell at the gates (Fig. 12) and the
//! passage of each of the two cells as an animation.
//!
//! Everything is drawn into memory with plotters' bitmap backend and
//! written atomically; text uses the bundled DejaVu Sans
//! (`assets/fonts/`), so no system font is needed.

mod canvas;
mod device;
mod fingerprint;
mod fit;
mod learning;
mod loss;
mod passage;

use std::path::{Path, PathBuf};

use crate::experiment::{Ensemble, EnsembleError, EnsembleOptions};
use crate::model::SceneSource;

pub use canvas::Canvas;

/// Draw every figure of an ensemble; returns the files written.
pub fn draw(
    src: &SceneSource,
    opts: &EnsembleOptions,
    e: &Ensemble,
) -> Result<Vec<PathBuf>, EnsembleError> {
    let dir = folder(&opts.out);
    let mut written = Vec::new();
    let mut put = |name: &str, bytes: Vec<u8>| -> std::io::Result<()> {
        let path = dir.join(name);
        crate::io::atomic::write(&path, &bytes)?;
        written.push(path);
        Ok(())
    };
    let pops = &e.report.populations;
    // The first validation run of each population (training runs if there
    // is no validation).
    let first = |p: &str| {
        let pick =
            |rs: &[crate::experiment::RunResult]| rs.iter().find(|r| r.population == p).cloned();
        pick(&e.runs[e.report.train..]).or_else(|| pick(&e.runs))
    };
    let examples: Vec<_> = pops.iter().filter_map(|p| first(p)).collect();
    let nominal = src
        .nominal()
        .map_err(|d| EnsembleError::Setup(src.sources.render(&d, false)))?;
    let net = &nominal.networks[nominal.experiments[0].network as usize];
    let sensor = &nominal.sensors[net.layers[0].from.first().copied().unwrap_or(0) as usize];
    let channels = sensor.channels.max(1);
    let scale = examples
        .iter()
        .flat_map(|r| r.fingerprint.iter())
        .fold(0.0_f64, |a, &x| a.max(x.abs()));
    for r in &examples {
        put(
            &format!("fingerprint_{}.png", r.population),
            fingerprint::draw(&r.fingerprint, channels, scale)?,
        )?;
    }
    let (tr, va) = e.runs.split_at(e.report.train);
    put(
        "fit_training.png",
        fit::draw(&e.trained, tr, "training runs")?,
    )?;
    if !va.is_empty() {
        put(
            "fit_validation.png",
            fit::draw(&e.trained, va, "validation runs")?,
        )?;
    }
    put(
        "loss.png",
        loss::draw(&e.trained.loss_history, &e.report.training_stages)?,
    )?;
    // The device in closed loop: only when the network drives the physics.
    if nominal.experiments[0].outcome.is_some() {
        for r in &examples {
            let p = passage::replay(src, opts.seed, r, &e.trained)?;
            put(&format!("device_{}.png", r.population), p.snapshot()?)?;
            put(&format!("passage_{}.gif", r.population), p.animation()?)?;
        }
    }
    Ok(written)
}

/// Draw the figures of a reinforcement-learning experiment: the learning
/// curve, and a kymograph of the first evaluation episode of the policy
/// and of each baseline, each with its data as CSV beside it.
pub fn draw_learning(
    src: &SceneSource,
    opts: &EnsembleOptions,
    l: &crate::experiment::learning::Learned,
) -> Result<Vec<PathBuf>, EnsembleError> {
    use std::fmt::Write as _;
    let dir = folder(&opts.out);
    let mut written = Vec::new();
    let mut put = |name: &str, bytes: &[u8]| -> std::io::Result<()> {
        let path = dir.join(name);
        crate::io::atomic::write(&path, bytes)?;
        written.push(path);
        Ok(())
    };
    let nominal = src
        .nominal()
        .map_err(|d| EnsembleError::Setup(src.sources.render(&d, false)))?;
    let dimension = nominal.learning[0].reward_dimension;
    let episodes = l.report.episodes;
    let training = &l.rows[..episodes.min(l.rows.len())];
    put(
        "learning_curve.png",
        &learning::curve(&l.report, training, dimension)?,
    )?;
    let mut csv = format!(
        "episode,return_{}\n",
        dimension.unit().replace('/', "_per_")
    );
    for e in training {
        let _ = writeln!(csv, "{},{:e}", e.index, e.total_reward);
    }
    put("learning_curve.csv", csv.as_bytes())?;
    let evaluate = l.report.evaluation.first().map_or(0, |e| e.returns.len());
    let dt = nominal.scene.timestep;
    for (k, ev) in l.report.evaluation.iter().enumerate() {
        let Some(row) = l.rows.get(episodes + k * evaluate) else {
            continue;
        };
        let name = ev.controller.replace(' ', "_");
        let title = format!("{}: actions of run {}", ev.controller, row.run);
        put(
            &format!("kymograph_{name}.png"),
            &learning::kymograph(row, dt, &title)?,
        )?;
        let e = &row.episode;
        let mut csv = String::from("time_s");
        for j in 0..e.action_size {
            let _ = write!(csv, ",action_{j}");
        }
        csv.push('\n');
        for (i, &step) in e.steps.iter().enumerate() {
            let _ = write!(csv, "{:e}", step as f64 * dt);
            for a in e.action(i) {
                let _ = write!(csv, ",{a:e}");
            }
            csv.push('\n');
        }
        put(&format!("kymograph_{name}.csv"), csv.as_bytes())?;
    }
    Ok(written)
}

/// Make sure the bundled font is registered with plotters (once).
fn font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let bytes: &'static [u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
        // A font that does not parse only costs the labels.
        let _ =
            plotters::style::register_font("sans-serif", plotters::style::FontStyle::Normal, bytes);
    });
}

/// Where the figures of an ensemble go.
pub fn folder(out: &Path) -> PathBuf {
    out.join("figures")
}

fn plot_error(e: impl std::fmt::Display) -> std::io::Error {
    std::io::Error::other(format!("drawing a figure: {e}"))
}
