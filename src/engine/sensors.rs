//! Sensors: quantities recorded into named signals during a run.

use crate::limit::{MAX_SENSOR_VALUES, SENSOR_RESERVE_VALUES};
use crate::model::{Reduce, Sampling, Sensor, SensorComponent, SensorQuantity};

use super::error::EngineError;
use super::geometry::Geometry;
use super::state::State;
use crate::potentials::quantities::Reading;
use crate::potentials::vector::V3;

/// The frames a sensor has recorded.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Signal {
    /// Sensor name.
    pub name: String,
    /// Column labels, one per channel.
    pub channels: Vec<String>,
    /// Frame times, s.
    pub times: Vec<f64>,
    /// Values, frame-major: frame f, channel c at `f * channels + c`.
    pub values: Vec<f64>,
}

impl Signal {
    /// Number of frames recorded.
    pub fn frames(&self) -> usize {
        self.times.len()
    }
}

/// A sensor and its recording.
#[derive(Debug, Clone)]
pub struct Recorder {
    /// The sensor.
    pub sensor: Sensor,
    /// First step recorded.
    pub first: u64,
    /// Index of the property column for `record PROPERTY`.
    pub column: Option<usize>,
    /// The recording.
    pub signal: Signal,
    /// For `sample mean`: the running sum of the current frame's interval.
    acc: Vec<f64>,
    /// Steps summed into `acc`.
    count: u64,
    /// One step's values, before they are summed (capacity: the channels).
    scratch: Vec<f64>,
}

impl Recorder {
    /// A recorder for a sensor of a run of `steps` steps of `dt`. It
    /// reserves room for the frames the run can record, up to
    /// [`SENSOR_RESERVE_VALUES`] values, so that recording allocates nothing
    /// when they fit; past that the buffer grows as frames arrive (amortised
    /// doubling), never sized from the duration.
    pub fn new(
        sensor: &Sensor,
        dim: usize,
        dt: f64,
        steps: u64,
        property_names: &[String],
    ) -> Recorder {
        let first = (sensor.start / dt).round() as u64;
        let possible = if steps >= first {
            (steps - first) / sensor.every_steps + 1
        } else {
            0
        };
        let frames = sensor.frames.map_or(possible, |f| f.min(possible));
        let width = sensor.channels.max(1);
        // One frame more than reserved: `reduce max|min` folds a second
        // particle's values in past the end before truncating.
        let frames = frames.min(((SENSOR_RESERVE_VALUES / width).max(2) - 1) as u64) as usize;
        let axes = ["x", "y", "z"];
        let mut channels = Vec::with_capacity(sensor.channels);
        let comps: Vec<&str> = match sensor.component {
            SensorComponent::All => axes[..dim].to_vec(),
            SensorComponent::X => vec!["x"],
            SensorComponent::Y => vec!["y"],
            SensorComponent::Z => vec!["z"],
            SensorComponent::Magnitude => vec!["norm"],
        };
        let scalar = !sensor.quantity.vector();
        let who: Vec<String> = match sensor.reduce {
            Reduce::None => sensor.of.iter().map(|i| format!("p{i}")).collect(),
            Reduce::Sum => vec!["sum".into()],
            Reduce::Mean => vec!["mean".into()],
            Reduce::Max => vec!["max".into()],
            Reduce::Min => vec!["min".into()],
        };
        for w in &who {
            if scalar {
                channels.push(w.clone());
            } else {
                for c in &comps {
                    channels.push(format!("{w}.{c}"));
                }
            }
        }
        let column = match &sensor.quantity {
            SensorQuantity::Property(p) => property_names.iter().position(|n| n == p),
            _ => None,
        };
        Recorder {
            sensor: sensor.clone(),
            first,
            column,
            signal: Signal {
                name: sensor.name.clone(),
                channels,
                times: Vec::with_capacity(frames),
                values: Vec::with_capacity((frames + 1) * sensor.channels),
            },
            acc: vec![0.0; sensor.channels],
            count: 0,
            scratch: Vec::with_capacity(2 * sensor.channels),
        }
    }

    /// Whether step `n` is a frame of this sensor.
    #[inline]
    pub fn due(&self, n: u64) -> bool {
        n >= self.first
            && (n - self.first).is_multiple_of(self.sensor.every_steps)
            && !self.complete()
    }

    /// The latest recorded value of `channel` (SI), if any frame is.
    pub fn latest(&self, channel: usize) -> Option<f64> {
        let ch = self.signal.channels.len();
        let f = self.signal.frames().checked_sub(1)?;
        self.signal.values.get(f * ch + channel).copied()
    }

    /// Whether every frame has been recorded.
    pub fn complete(&self) -> bool {
        self.sensor
            .frames
            .is_some_and(|f| self.signal.times.len() as u64 >= f)
    }

    /// Room for one more frame (and the scratch frame of a max/min fold):
    /// nothing to do while the reserve lasts, amortised growth past it, and
    /// an error, not an abort, when the memory or [`MAX_SENSOR_VALUES`]
    /// runs out.
    fn room(&mut self, n: u64) -> Result<(), EngineError> {
        let width = self.sensor.channels;
        let values = &self.signal.values;
        if values.capacity() - values.len() >= 2 * width
            && self.signal.times.capacity() > self.signal.times.len()
        {
            return Ok(());
        }
        let full = |r: &Recorder, why: String| EngineError::SensorFull {
            step: n,
            sensor: r.sensor.name.clone(),
            frames: r.signal.times.len(),
            why,
        };
        if self.signal.values.len() + 2 * width > MAX_SENSOR_VALUES {
            let why = format!("a sensor holds at most {MAX_SENSOR_VALUES} values");
            return Err(full(self, why));
        }
        let grown = self
            .signal
            .values
            .try_reserve(2 * width)
            .and_then(|()| self.signal.times.try_reserve(1));
        grown.map_err(|e| full(self, e.to_string()))
    }

    /// Observe step `n` (at `time`) of `state` in the box `geom`: record a
    /// frame if one is due; for
    /// `sample mean`, add the step to the current frame's interval first.
    /// Allocates nothing while the frames fit the reserve ([`Self::new`]).
    pub fn observe(
        &mut self,
        n: u64,
        state: &State,
        geom: &Geometry,
        time: f64,
        dim: usize,
    ) -> Result<(), EngineError> {
        match self.sensor.sample {
            Sampling::Instant => {
                if self.due(n) {
                    self.room(n)?;
                    self.signal.times.push(time);
                    let mut out = std::mem::take(&mut self.signal.values);
                    self.sample(state, geom, dim, &mut out);
                    self.signal.values = out;
                }
            }
            Sampling::Mean => {
                // The interval of the frame at step m is (m − every, m].
                if self.complete() || n + self.sensor.every_steps <= self.first {
                    return Ok(());
                }
                let mut scratch = std::mem::take(&mut self.scratch);
                scratch.clear();
                self.sample(state, geom, dim, &mut scratch);
                for (a, v) in self.acc.iter_mut().zip(&scratch) {
                    *a += v;
                }
                self.scratch = scratch;
                self.count += 1;
                if self.due(n) {
                    self.room(n)?;
                    self.signal.times.push(time);
                    let c = self.count as f64;
                    self.signal.values.extend(self.acc.iter().map(|a| a / c));
                    self.acc.fill(0.0);
                    self.count = 0;
                }
            }
        }
        Ok(())
    }

    /// Append one step's values, channel by channel, to `out`.
    fn sample(&self, state: &State, geom: &Geometry, dim: usize, out: &mut Vec<f64>) {
        let s = &self.sensor;
        let view = state.particles(geom.periods());
        let read = |i: usize| -> Reading {
            match s.quantity {
                SensorQuantity::Builtin(q) => q.read(&view, i),
                SensorQuantity::Property(_) => {
                    Reading::Scalar(self.column.map_or(f64::NAN, |c| state.props[c][i]))
                }
            }
        };
        let vector = |i: usize| read(i).vector();
        let scalar = |i: usize| read(i).scalar();
        let is_scalar = !s.quantity.vector();
        let comps = |v: V3, out: &mut Vec<f64>| match s.component {
            SensorComponent::All => out.extend_from_slice(&v[..dim]),
            SensorComponent::X => out.push(v[0]),
            SensorComponent::Y => out.push(v[1]),
            SensorComponent::Z => out.push(v[2]),
            SensorComponent::Magnitude => {
                out.push((v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt())
            }
        };
        match s.reduce {
            Reduce::None => {
                for &i in &s.of {
                    let i = i as usize;
                    if is_scalar {
                        out.push(scalar(i));
                    } else {
                        comps(vector(i), out);
                    }
                }
            }
            Reduce::Sum | Reduce::Mean => {
                let div = if s.reduce == Reduce::Mean {
                    s.of.len() as f64
                } else {
                    1.0
                };
                if is_scalar {
                    let total: f64 = s.of.iter().map(|&i| scalar(i as usize)).sum();
                    out.push(total / div);
                } else {
                    let mut acc = [0.0; 3];
                    for &i in &s.of {
                        let v = vector(i as usize);
                        for c in 0..3 {
                            acc[c] += v[c];
                        }
                    }
                    comps([acc[0] / div, acc[1] / div, acc[2] / div], out);
                }
            }
            Reduce::Max | Reduce::Min => {
                // Each channel folds over the particles on its own: the
                // first particle's values, then the others pushed and folded
                // in place (no allocation).
                let start = out.len();
                let pick = |a: f64, b: f64| {
                    if s.reduce == Reduce::Max {
                        a.max(b)
                    } else {
                        a.min(b)
                    }
                };
                for (k, &i) in s.of.iter().enumerate() {
                    let i = i as usize;
                    let at = out.len();
                    if is_scalar {
                        out.push(scalar(i));
                    } else {
                        comps(vector(i), out);
                    }
                    if k > 0 {
                        let width = out.len() - at;
                        for c in 0..width {
                            out[start + c] = pick(out[start + c], out[at + c]);
                        }
                        out.truncate(at);
                    }
                }
            }
        }
    }
}
