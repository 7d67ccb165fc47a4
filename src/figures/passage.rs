//! One cell's whole passage, replayed in closed loop with the trained
//! network: frames every few milliseconds, a snapshot at the moment the
//! outcome's point first enters a region (the cell at the gates: paper
//! Fig. 12), and the whole passage as an animated GIF.

use super::device;
use crate::experiment::{self, EnsembleError, RunResult};
use crate::model::Model;
use crate::neural::Trained;

/// Frames of the animation, about.
const FRAMES: u64 = 60;

/// A replayed run.
pub struct Passage {
    model: Model,
    population: String,
    run: u64,
    /// (time s, positions m, whether the outcome's point is in a region).
    frames: Vec<(f64, Vec<[f64; 3]>, bool)>,
    region: Option<String>,
}

/// Replay run `r` in closed loop (the same run as in the ensemble: it is
/// built from the same seed, index and population).
pub fn replay(
    src: &crate::model::SceneSource,
    seed: Option<u64>,
    r: &RunResult,
    t: &Trained,
) -> Result<Passage, EnsembleError> {
    let hash = experiment::network_hash(t);
    let mut frames = Vec::new();
    let mut model = None;
    let result = experiment::simulate(
        src,
        seed,
        r.run,
        &r.population,
        Some((t, &hash)),
        |m, sim| {
            let every = (m.scene.steps / FRAMES).max(1);
            if sim.step_index() % every != 0 {
                return;
            }
            let inside = m.experiments[0].outcome.as_ref().is_some_and(|o| {
                sim.signals().nth(o.sensor as usize).is_some_and(|s| {
                    let c = s.channels.len();
                    s.frames() > 0 && o.classify(&s.values[s.values.len() - c..]).is_some()
                })
            });
            frames.push((sim.time(), sim.state.pos.clone(), inside));
            if model.is_none() {
                model = Some(m.clone());
            }
        },
    )?;
    let Some(model) = model else {
        return Err(EnsembleError::Setup("the replay recorded no frame".into()));
    };
    Ok(Passage {
        model,
        population: r.population.clone(),
        run: r.run,
        frames,
        region: result.closed_loop.and_then(|c| c.region),
    })
}

impl Passage {
    fn caption(&self, time: f64) -> String {
        format!(
            "run {} ({}), t = {:.3} s; ends in: {}",
            self.run,
            self.population,
            time,
            self.region.as_deref().unwrap_or("no region")
        )
    }

    /// The frame the snapshot shows: when the outcome point first enters
    /// a region, else the last.
    fn shown(&self) -> std::io::Result<&(f64, Vec<[f64; 3]>, bool)> {
        self.frames
            .iter()
            .find(|f| f.2)
            .or(self.frames.last())
            .ok_or_else(|| std::io::Error::other("no frame to draw"))
    }

    /// The device when the run's point reaches a region (else at the end),
    /// PNG.
    pub fn snapshot(&self) -> std::io::Result<Vec<u8>> {
        let f = self.shown()?;
        device::draw(&self.model, &f.1, &self.caption(f.0))?.png()
    }

    /// The snapshot's data: the time it shows (s), and each particle's
    /// index, type and position (m).
    pub fn snapshot_csv(&self) -> std::io::Result<String> {
        use std::fmt::Write as _;
        let f = self.shown()?;
        let mut s = String::from("time_s,particle,type,x_m,y_m,z_m\n");
        for (i, p) in f.1.iter().enumerate() {
            let t = &self.model.types[self.model.particles.kind[i] as usize].name;
            let _ = writeln!(s, "{:e},{i},{t},{:e},{:e},{:e}", f.0, p[0], p[1], p[2]);
        }
        Ok(s)
    }

    /// The whole passage as an animated GIF (0.1 s per frame, looping).
    pub fn animation(&self) -> std::io::Result<Vec<u8>> {
        let mut out = Vec::new();
        let palette = cube();
        let first = device::draw(&self.model, &self.frames[0].1, &self.caption(0.0))?;
        let (w, h) = (first.width as u16, first.height as u16);
        {
            let mut enc =
                gif::Encoder::new(&mut out, w, h, &palette).map_err(std::io::Error::other)?;
            enc.set_repeat(gif::Repeat::Infinite)
                .map_err(std::io::Error::other)?;
            for (time, pos, _) in &self.frames {
                let c = device::draw(&self.model, pos, &self.caption(*time))?;
                let idx: Vec<u8> = c.rgb.chunks(3).map(|p| nearest(p[0], p[1], p[2])).collect();
                let mut frame = gif::Frame::from_indexed_pixels(w, h, idx, None);
                frame.delay = 10;
                enc.write_frame(&frame).map_err(std::io::Error::other)?;
            }
        }
        Ok(out)
    }
}

/// A 6 × 6 × 6 colour cube: the palette of the animation.
fn cube() -> Vec<u8> {
    let mut p = Vec::with_capacity(216 * 3);
    for r in 0..6u8 {
        for g in 0..6u8 {
            for b in 0..6u8 {
                p.extend([r * 51, g * 51, b * 51]);
            }
        }
    }
    p
}

fn nearest(r: u8, g: u8, b: u8) -> u8 {
    let q = |v: u8| (u16::from(v) + 25) / 51;
    (q(r) * 36 + q(g) * 6 + q(b)) as u8
}
