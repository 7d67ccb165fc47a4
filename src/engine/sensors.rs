//! Sensors: quantities recorded into named signals during a run.
//!
//! A per-particle quantity is read particle by particle from the state and
//! combined by the sensor's reduction; a collective one
//! ([`crate::potentials::quantities::collective`]) reads a whole
//! [`Observed`] frame, which adds to the state the energies and the virial
//! of the step's force evaluation, the box's volume and the degrees of
//! freedom of the sensor's selection. The energies are evaluated only at
//! the steps such a sensor samples ([`Recorder::evaluates_at`]): a step no
//! sensor samples computes forces alone.

use crate::limit::{MAX_SENSOR_VALUES, SENSOR_RESERVE_VALUES};
use crate::model::{Model, Operands, Reduce, Sampling, Sensor, SensorComponent, SensorQuantity};

use super::error::EngineError;
use super::geometry::Geometry;
use super::rigid::Rod;
use super::state::State;
use crate::potentials::quantities::collective::Observed;
use crate::potentials::quantities::Reading;
use crate::potentials::vector::V3;

/// What the recorders read of a step: the state and the box, and of the
/// step's force evaluation the potential energy of each interaction and
/// the virial (J; meaningful at the steps some recorder
/// [`Recorder::evaluates_at`]), the rigid bonds and which interactions act.
#[derive(Debug, Clone, Copy)]
pub struct Frame<'a> {
    /// The particles.
    pub state: &'a State,
    /// The box.
    pub geom: &'a Geometry,
    /// Space dimension, 2 or 3.
    pub dim: usize,
    /// Potential energy of each model interaction, J.
    pub energy_of: &'a [f64],
    /// Virial of the internal forces, J.
    pub virial: f64,
    /// The rigid bonds (each takes a degree of freedom while it acts).
    pub rods: &'a [Rod],
    /// Whether each model interaction acts.
    pub active: &'a [bool],
}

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

/// What a checkpoint keeps of a recorder: the frames so far and, for
/// `sample mean`, the running sum of the frame being made, as bit
/// patterns (a field may read NaN).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Saved {
    channels: usize,
    #[serde(with = "super::checkpoint::bits")]
    times: Vec<f64>,
    #[serde(with = "super::checkpoint::bits")]
    values: Vec<f64>,
    #[serde(with = "super::checkpoint::bits")]
    acc: Vec<f64>,
    count: u64,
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
    /// For a collective quantity of a selection: whether each particle is
    /// in `of` (its degrees of freedom count the rigid bonds' shares).
    /// Empty otherwise.
    member: Vec<bool>,
    /// For a quantity of the box: its volume, m³ (in 2-D the area times
    /// the sensor's thickness, or the area alone, m²).
    volume: f64,
    /// For `record FIELD`: the field's value, and the stack it is
    /// evaluated on (sized once; a cell because reading is `&self`).
    field: Option<(crate::model::LiveExpr, std::cell::RefCell<Vec<f64>>)>,
}

impl Recorder {
    /// The recording so far, for a checkpoint.
    pub fn save(&self) -> Saved {
        Saved {
            channels: self.signal.channels.len(),
            times: self.signal.times.clone(),
            values: self.signal.values.clone(),
            acc: self.acc.clone(),
            count: self.count,
        }
    }

    /// Put back a saved recording (of a sensor with as many channels).
    pub fn restore(&mut self, s: Saved) -> Result<(), super::checkpoint::CheckpointError> {
        let now = self.signal.channels.len();
        if s.channels != now || s.acc.len() != self.acc.len() {
            return Err(super::checkpoint::CheckpointError::Shape {
                what: "channels in a sensor",
                saved: s.channels,
                now,
            });
        }
        // Appended to in place: the buffers keep the capacity sized for the
        // whole run, so the time loop still does not allocate.
        self.signal.times.clear();
        self.signal.times.extend_from_slice(&s.times);
        self.signal.values.clear();
        self.signal.values.extend_from_slice(&s.values);
        self.acc.copy_from_slice(&s.acc);
        self.count = s.count;
        Ok(())
    }

    /// A recorder for a sensor of a run of `steps` steps of `dt`. It
    /// reserves room for the frames the run can record, up to
    /// [`SENSOR_RESERVE_VALUES`] values, so that recording allocates nothing
    /// when they fit; past that the buffer grows as frames arrive (amortised
    /// doubling), never sized from the duration.
    pub fn new(sensor: &Sensor, model: &Model, property_names: &[String]) -> Recorder {
        let (dim, dt, steps) = (
            model.scene.dimension,
            model.scene.timestep,
            model.scene.steps,
        );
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
        let operands = sensor.quantity.collective().map(|q| q.operands());
        let who: Vec<String> = match (sensor.reduce, operands) {
            // One channel per interaction, named by it.
            (Reduce::None, Some(Operands::Interactions)) => sensor
                .interactions
                .iter()
                .map(|&k| model.interactions[k as usize].name.clone())
                .collect(),
            // One value of many particles, named by its quantity.
            (Reduce::None, Some(_)) => vec![sensor.quantity.name().to_string()],
            (Reduce::None, None) => sensor.of.iter().map(|i| format!("p{i}")).collect(),
            (Reduce::Sum, _) => vec!["sum".into()],
            (Reduce::Mean, _) => vec!["mean".into()],
            (Reduce::Max, _) => vec!["max".into()],
            (Reduce::Min, _) => vec!["min".into()],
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
        let mut member = Vec::new();
        if operands == Some(Operands::Of) {
            member = vec![false; model.particles.len()];
            for &i in &sensor.of {
                member[i as usize] = true;
            }
        }
        let field = match &sensor.quantity {
            SensorQuantity::Field(f) => model.fields.iter().find(|x| &x.name == f).map(|f| {
                let stack = Vec::with_capacity(f.value.depth);
                (f.value.clone(), std::cell::RefCell::new(stack))
            }),
            _ => None,
        };
        let area: f64 = model.scene.axes.iter().map(|a| a.hi - a.lo).product();
        let volume = area * sensor.thickness.unwrap_or(1.0);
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
            member,
            volume,
            field,
        }
    }

    /// Whether the force evaluation of step `n` must also give the
    /// potential energies and the virial: this sensor reads them and
    /// samples step `n` (its frame, or a step of a `sample mean` interval).
    #[inline]
    pub fn evaluates_at(&self, n: u64) -> bool {
        if !self
            .sensor
            .quantity
            .collective()
            .is_some_and(|q| q.evaluates())
        {
            return false;
        }
        match self.sensor.sample {
            Sampling::Instant => self.due(n),
            Sampling::Mean => !self.complete() && n + self.sensor.every_steps > self.first,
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

    /// Observe step `n` (at `time`) of `frame`: record a frame if one is
    /// due; for `sample mean`, add the step to the current frame's interval
    /// first. Allocates nothing while the frames fit the reserve
    /// ([`Self::new`]).
    pub fn observe(&mut self, n: u64, frame: &Frame<'_>, time: f64) -> Result<(), EngineError> {
        match self.sensor.sample {
            Sampling::Instant => {
                if self.due(n) {
                    self.room(n)?;
                    self.signal.times.push(time);
                    let mut out = std::mem::take(&mut self.signal.values);
                    self.sample(frame, time, &mut out);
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
                self.sample(frame, time, &mut scratch);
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

    /// The degrees of freedom of the selection `of` in `frame`: D per
    /// particle that moves and has a mass (1/m > 0), less one per acting
    /// rigid bond, shared equally between its moving ends.
    fn dof(&self, frame: &Frame<'_>) -> f64 {
        let inv = &frame.state.inv_mass;
        let moving = |i: u32| inv[i as usize] > 0.0;
        let free = self.sensor.of.iter().filter(|&&i| moving(i)).count();
        let mut dof = (frame.dim * free) as f64;
        for r in frame.rods {
            if !frame.active[r.interaction as usize] {
                continue;
            }
            let ends = moving(r.i) as u8 + moving(r.j) as u8;
            if ends == 0 {
                continue;
            }
            let share = 1.0 / ends as f64;
            for p in [r.i, r.j] {
                if moving(p) && self.member[p as usize] {
                    dof -= share;
                }
            }
        }
        dof
    }

    /// Append one step's values (at `time`, s), channel by channel, to
    /// `out`.
    fn sample(&self, frame: &Frame<'_>, time: f64, out: &mut Vec<f64>) {
        let s = &self.sensor;
        let state = frame.state;
        let view = state.particles(frame.geom.periods());
        match s.quantity {
            SensorQuantity::Collective(q) => {
                let o = Observed {
                    particles: view,
                    dim: frame.dim,
                    energy: frame.energy_of,
                    virial: frame.virial,
                    volume: self.volume,
                    of: &s.of,
                    dof: if self.member.is_empty() {
                        0.0
                    } else {
                        self.dof(frame)
                    },
                    from: &s.from,
                    to: &s.to,
                };
                if q.operands() == Operands::Interactions {
                    self.fold(&s.interactions, |k| q.read(&o, k), frame.dim, out);
                } else {
                    // One value: a single member, which `reduce none` (the
                    // only reduction such a sensor has) writes as it is.
                    self.fold(&[0], |_| q.read(&o, 0), frame.dim, out);
                }
            }
            SensorQuantity::Builtin(q) => {
                self.fold(&s.of, |i| q.read(&view, i as usize), frame.dim, out);
            }
            SensorQuantity::Field(_) => {
                let Some((value, stack)) = &self.field else {
                    return;
                };
                let read = |i: u32| {
                    let mut stack = stack.borrow_mut();
                    Reading::Scalar(value.at(state.pos[i as usize], time, &mut stack))
                };
                self.fold(&s.of, read, frame.dim, out);
            }
            SensorQuantity::Property(_) => {
                let column = self.column.map(|c| &state.props[c]);
                let read = |i: u32| Reading::Scalar(column.map_or(f64::NAN, |c| c[i as usize]));
                self.fold(&s.of, read, frame.dim, out);
            }
        }
    }

    /// Append the values of `members` read by `read` (particles, or
    /// interactions), combined by the sensor's reduction, to `out`.
    fn fold(&self, members: &[u32], read: impl Fn(u32) -> Reading, dim: usize, out: &mut Vec<f64>) {
        let s = &self.sensor;
        let vector = |i: u32| read(i).vector();
        let scalar = |i: u32| read(i).scalar();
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
                for &i in members {
                    if is_scalar {
                        out.push(scalar(i));
                    } else {
                        comps(vector(i), out);
                    }
                }
            }
            Reduce::Sum | Reduce::Mean => {
                let div = if s.reduce == Reduce::Mean {
                    members.len() as f64
                } else {
                    1.0
                };
                if is_scalar {
                    let total: f64 = members.iter().map(|&i| scalar(i)).sum();
                    out.push(total / div);
                } else {
                    let mut acc = [0.0; 3];
                    for &i in members {
                        let v = vector(i);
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
                for (k, &i) in members.iter().enumerate() {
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
