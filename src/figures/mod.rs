//! Figures of an ensemble, drawn into `OUT/figures/` as PNG (and two GIFs),
//! each with its data as CSV beside it where it plots numbers:
//! the fingerprints of a soft and a rigid cell (paper Fig. 9), data against
//! network output over the training and validation runs (Figs. 10, 11), the
//! loss curve, the device with each cell at the gates (Fig. 12) and the
//! passage of each of the two cells as an animation.
//!
//! Everything is drawn into memory with plotters' bitmap backend and
//! written atomically; text uses the bundled DejaVu Sans
//! (`assets/fonts/`), so no system font is needed.

mod canvas;
mod colour;
mod device;
mod fingerprint;
mod fit;
mod learning;
mod loss;
mod passage;
mod paths;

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
    let quantity = format!("{} ({})", sensor.name, sensor.quantity.name());
    for r in &examples {
        let title = format!("fingerprint of run {} ({})", r.run, r.population);
        let axes = fingerprint::Axes {
            title: &title,
            quantity: &quantity,
            dimension: sensor.dimension,
            start: sensor.start,
            every: sensor.every,
        };
        put(
            &format!("fingerprint_{}.png", r.population),
            fingerprint::draw(&r.fingerprint, channels, scale, &axes)?,
        )?;
        put(
            &format!("fingerprint_{}.csv", r.population),
            fingerprint_csv(&r.fingerprint, channels, sensor).into_bytes(),
        )?;
    }
    let (tr, va) = e.runs.split_at(e.report.train);
    let target = &e.report.target;
    put(
        "fit_training.png",
        fit::draw(&e.trained, tr, "training runs", target)?,
    )?;
    put(
        "fit_training.csv",
        fit::csv(&e.trained, tr, target).into_bytes(),
    )?;
    if !va.is_empty() {
        put(
            "fit_validation.png",
            fit::draw(&e.trained, va, "validation runs", target)?,
        )?;
        put(
            "fit_validation.csv",
            fit::csv(&e.trained, va, target).into_bytes(),
        )?;
    }
    put(
        "loss.png",
        loss::draw(&e.trained.loss_history, &e.report.training_stages)?,
    )?;
    put("loss.csv", loss::csv(&e.trained.loss_history).into_bytes())?;
    // The device in closed loop: only when the network drives the physics.
    if nominal.experiments[0].outcome.is_some() {
        for r in &examples {
            let p = passage::replay(src, opts.seed, r, &e.trained)?;
            put(&format!("device_{}.png", r.population), p.snapshot()?)?;
            put(
                &format!("device_{}.csv", r.population),
                p.snapshot_csv()?.into_bytes(),
            )?;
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
        if row.tracks.is_empty() || nominal.scene.dimension != 2 {
            continue;
        }
        let title = format!("{}: the agents of run {}", ev.controller, row.run);
        let bounds = paths_bounds(&nominal, row);
        put(
            &format!("paths_{name}.png"),
            &paths::paths(row, dt, bounds, sensed_field(&nominal, l), &title)?,
        )?;
        let mut csv = String::from("agent,time_s,x_m,y_m\n");
        for (a, track) in row.tracks.iter().enumerate() {
            for (k, p) in track.chunks_exact(2).enumerate() {
                let t = row
                    .episode
                    .steps
                    .get(k)
                    .map_or(f64::NAN, |&s| s as f64 * dt);
                let _ = writeln!(csv, "{a},{t:e},{:e},{:e}", p[0], p[1]);
            }
        }
        put(&format!("paths_{name}.csv"), csv.as_bytes())?;
    }
    Ok(written)
}

/// The box a paths figure shows: the scene's, or where the agents went on
/// an open axis.
fn paths_bounds(
    m: &crate::model::Model,
    row: &crate::experiment::learning::EpisodeRow,
) -> [(f64, f64); 2] {
    let mut out = [(f64::INFINITY, f64::NEG_INFINITY); 2];
    for track in &row.tracks {
        for p in track.chunks_exact(2) {
            for c in 0..2 {
                out[c].0 = out[c].0.min(p[c]);
                out[c].1 = out[c].1.max(p[c]);
            }
        }
    }
    for (c, b) in out.iter_mut().enumerate() {
        match m.scene.axes.get(c) {
            Some(a) if a.lo.is_finite() && a.hi.is_finite() && a.hi > a.lo => *b = (a.lo, a.hi),
            _ => {
                let pad = 0.05 * (b.1 - b.0).max(1e-9);
                *b = (b.0 - pad, b.1 + pad);
            }
        }
    }
    out
}

/// The field the policy network's inputs record, if one does.
fn sensed_field<'m>(
    m: &'m crate::model::Model,
    _l: &crate::experiment::learning::Learned,
) -> Option<&'m crate::model::Field> {
    let net = &m.networks[m.learning.first()?.network as usize];
    net.layers[0]
        .from
        .iter()
        .find_map(|&k| match &m.sensors[k as usize].quantity {
            crate::model::SensorQuantity::Field(f) => m.fields.iter().find(|x| &x.name == f),
            _ => None,
        })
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

/// A fingerprint's data: one row per frame, its time and each channel's
/// value in SI.
fn fingerprint_csv(values: &[f64], channels: usize, sensor: &crate::model::Sensor) -> String {
    use std::fmt::Write as _;
    let unit = match sensor.dimension.unit().replace('/', "_per_") {
        u if u == "1" => String::new(),
        u => format!("_{u}"),
    };
    let mut csv = String::from("time_s");
    for c in 0..channels {
        let _ = write!(csv, ",channel_{c}{unit}");
    }
    csv.push('\n');
    for (f, frame) in values.chunks(channels.max(1)).enumerate() {
        let _ = write!(csv, "{:e}", sensor.start + sensor.every * f as f64);
        for v in frame {
            let _ = write!(csv, ",{v:e}");
        }
        csv.push('\n');
    }
    csv
}
