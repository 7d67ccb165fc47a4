//! Drives in the time loop: before each force evaluation, every `drive`
//! reads the time, the latest neuron values and the sensors' latest frames, and a parameter whose value
//! changed is written into each potential it names, rebuilt through its
//! registry entry (so that what a potential derives from its parameters,
//! a shift or a factor, follows). A drive that reads a neuron leaves the
//! parameter as the scene wrote it until the network first fires.

use crate::model::{Drive, InteractionKind, LiveExpr, Model, PairStyle};
use crate::potentials::{Param, Values};

use super::error::{EngineError, SetupError};
use super::forces::Forces;
use super::network::WiredNetwork;
use super::sensors::Recorder;

/// A term of the compiled forces a drive writes.
#[derive(Debug, Clone, Copy)]
enum Term {
    Pair(usize),
    Bond(usize),
    Angle(usize),
    Dihedral(usize),
    Fix(usize),
}

/// One term and its current parameter values.
#[derive(Debug, Clone)]
struct Slot {
    term: Term,
    values: Values<'static>,
}

/// One drive, compiled.
#[derive(Debug, Clone)]
struct Compiled {
    text: String,
    key: String,
    param: usize,
    declared: Param,
    value: Vec<LiveExpr>,
    slots: Vec<Slot>,
    /// The value last written (NaN before the first).
    last: [f64; 3],
    /// `smooth`: the fraction of the way to the value the parameter goes
    /// each step, 1 − e^(−Δt/τ); `None`: all of it.
    follow: Option<f64>,
    /// Under `smooth`, the parameter now (NaN until the drive is first
    /// ready: then it starts from the value the interaction's block gave).
    now: [f64; 3],
}

/// What a checkpoint keeps of the drives, per drive: the value last
/// written and the smoothed one, as bit patterns (NaN before the first).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Saved {
    last: Vec<[u64; 3]>,
    now: Vec<[u64; 3]>,
}

/// The scene's drives.
#[derive(Debug, Clone, Default)]
pub struct Drives {
    list: Vec<Compiled>,
    /// The evaluation stack, sized for the deepest expression.
    stack: Vec<f64>,
    /// The neighbour list's reach: a driven pair potential may not exceed it.
    cutoff: f64,
}

impl Drives {
    /// Compile the model's drives onto the terms of `forces`. Under the
    /// overdamped integrator (`drag_as_force` false) a drag's parameters
    /// are the particles' mobility, fixed when the run is set up, and
    /// cannot be driven.
    pub fn new(model: &Model, forces: &Forces, drag_as_force: bool) -> Result<Drives, EngineError> {
        let mut list = Vec::with_capacity(model.drives.len());
        let mut depth = 0;
        for d in &model.drives {
            list.push(compile(model, d, forces, drag_as_force)?);
            depth = depth.max(d.value.iter().map(|e| e.depth).max().unwrap_or(0));
        }
        Ok(Drives {
            list,
            stack: Vec::with_capacity(depth),
            cutoff: forces.max_cutoff(),
        })
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// What a checkpoint keeps: each drive's value last written and, under
    /// `smooth`, where its parameter is (NaN before the first).
    pub fn save(&self) -> Saved {
        Saved {
            last: self.list.iter().map(|d| d.last.map(f64::to_bits)).collect(),
            now: self.list.iter().map(|d| d.now.map(f64::to_bits)).collect(),
        }
    }

    /// Put back saved values and write each into its terms again, so that
    /// the forces are those the drives had set at the snapshot's step.
    pub fn restore(
        &mut self,
        s: Saved,
        step: u64,
        forces: &mut Forces,
    ) -> Result<(), super::checkpoint::CheckpointError> {
        for l in [s.last.len(), s.now.len()] {
            if l != self.list.len() {
                return Err(super::checkpoint::CheckpointError::Shape {
                    what: "drives",
                    saved: l,
                    now: self.list.len(),
                });
            }
        }
        for ((d, last), now) in self.list.iter_mut().zip(s.last).zip(s.now) {
            d.now = now.map(f64::from_bits);
            let last = last.map(f64::from_bits);
            if last.iter().all(|v| v.is_nan()) {
                continue;
            }
            write(d, last, self.cutoff, step, forces)?;
        }
        Ok(())
    }

    /// Write every drive's value at `time` (s) into its terms.
    pub fn apply(
        &mut self,
        time: f64,
        step: u64,
        networks: &[WiredNetwork],
        recorders: &[Recorder],
        forces: &mut Forces,
    ) -> Result<(), EngineError> {
        let neuron = |net: u32, layer: u32, k: u32| {
            networks
                .iter()
                .find(|w| w.index == net as usize)
                .and_then(|w| w.neuron(layer as usize, k as usize))
        };
        let sensor = |s: u32, c: u32| recorders[s as usize].latest(c as usize);
        for d in &mut self.list {
            let mut x = [0.0; 3];
            let mut ready = true;
            for (c, e) in d.value.iter().enumerate() {
                match e.eval(time, neuron, sensor, &mut self.stack) {
                    Some(v) => x[c] = v,
                    None => ready = false,
                }
            }
            if !ready {
                continue;
            }
            if let Some(f) = d.follow {
                if d.now[0].is_nan() {
                    let v = &d.slots[0].values;
                    d.now = if d.declared.vector {
                        v.vector(&d.key)
                    } else {
                        [v.value(&d.key), 0.0, 0.0]
                    };
                }
                for c in 0..3 {
                    let gap = x[c] - d.now[c];
                    // Within rounding of the value: there (so that a
                    // settled parameter is not rebuilt at every step).
                    d.now[c] = if gap.abs() <= 1e-9 * x[c].abs().max(d.now[c].abs()) {
                        x[c]
                    } else {
                        d.now[c] + f * gap
                    };
                }
                x = d.now;
            }
            if x.iter()
                .zip(&d.last)
                .all(|(a, b)| a.to_bits() == b.to_bits())
            {
                continue;
            }
            if !d.declared.vector {
                if let Some(must) = d.declared.check(x[0]) {
                    return Err(EngineError::DriveRange {
                        step,
                        drive: d.text.clone(),
                        key: d.key.clone(),
                        value: x[0],
                        must: must.to_string(),
                    });
                }
            }
            write(d, x, self.cutoff, step, forces)?;
        }
        Ok(())
    }
}

/// The terms of `forces` that belong to the drive's interactions, with
/// their current values.
fn compile(
    model: &Model,
    d: &Drive,
    forces: &Forces,
    drag_as_force: bool,
) -> Result<Compiled, EngineError> {
    let mut slots = Vec::new();
    let mut declared = None;
    let refuse = |why: &str| -> EngineError {
        SetupError::Drive {
            drive: d.text.clone(),
            why: why.to_string(),
        }
        .into()
    };
    for &id in &d.targets {
        let kind = model.interactions[id as usize].kind;
        let mut add = |term: Term, params: &'static [Param], flat: Vec<f64>| {
            declared = Some(params[d.param as usize]);
            slots.push(Slot {
                term,
                values: Values::from_flat(params, &flat),
            });
        };
        match kind {
            InteractionKind::Pair => {
                for (k, p) in forces.pairs.iter().enumerate() {
                    if p.interaction == id {
                        if let PairStyle::Central(pot) = p.style {
                            add(Term::Pair(k), pot.entry().params, pot.values());
                        }
                    }
                }
            }
            InteractionKind::Bond => {
                for (k, b) in forces
                    .bonds
                    .iter()
                    .enumerate()
                    .filter(|(_, b)| b.interaction == id)
                {
                    add(
                        Term::Bond(k),
                        b.potential.entry().params,
                        b.potential.values(),
                    );
                }
            }
            InteractionKind::Angle => {
                for (k, a) in forces
                    .angles
                    .iter()
                    .enumerate()
                    .filter(|(_, a)| a.interaction == id)
                {
                    add(
                        Term::Angle(k),
                        a.potential.entry().params,
                        a.potential.values(),
                    );
                }
            }
            InteractionKind::Dihedral => {
                for (k, a) in forces
                    .dihedrals
                    .iter()
                    .enumerate()
                    .filter(|(_, a)| a.interaction == id)
                {
                    add(
                        Term::Dihedral(k),
                        a.potential.entry().params,
                        a.potential.values(),
                    );
                }
            }
            InteractionKind::Fix => {
                for (k, f) in forces
                    .fixes
                    .iter()
                    .enumerate()
                    .filter(|(_, f)| f.interaction == id)
                {
                    if let Some(body) = f.body() {
                        if body.drag().is_some() && !drag_as_force {
                            return Err(refuse(
                                "under the overdamped integrator a drag is the particles' mobility, set when the run starts",
                            ));
                        }
                        add(Term::Fix(k), body.entry().params, body.values());
                    }
                }
            }
        }
    }
    let Some(declared) = declared else {
        return Err(refuse(
            "it names no term the engine evaluates (every instance is empty)",
        ));
    };
    Ok(Compiled {
        text: d.text.clone(),
        key: d.key.clone(),
        param: d.param as usize,
        declared,
        value: d.value.clone(),
        follow: d
            .smooth
            .map(|tau| 1.0 - (-model.scene.timestep / tau).exp()),
        now: [f64::NAN; 3],
        slots,
        last: [f64::NAN; 3],
    })
}

/// Write `x` into every term of drive `d` (rebuilding their potentials
/// through their registry entries); a driven pair potential may not reach
/// beyond `cutoff`, the neighbour list's reach, m.
fn write(
    d: &mut Compiled,
    x: [f64; 3],
    cutoff: f64,
    step: u64,
    forces: &mut Forces,
) -> Result<(), EngineError> {
    d.last = x;
    for s in &mut d.slots {
        s.values.set(d.param, x);
        let refused = |why: String| EngineError::DriveRange {
            step,
            drive: d.text.clone(),
            key: d.key.clone(),
            value: x[0],
            must: format!("accepted by the potential ({why})"),
        };
        match s.term {
            Term::Pair(k) => {
                let PairStyle::Central(p) = forces.pairs[k].style else {
                    continue;
                };
                let p = (p.entry().build)(&s.values).map_err(refused)?;
                if p.cutoff() > cutoff {
                    return Err(EngineError::DriveRange {
                            step,
                            drive: d.text.clone(),
                            key: d.key.clone(),
                            value: x[0],
                            must: format!(
                                "such that the cutoff stays within the {:e} m the neighbour list was built for",
                                cutoff
                            ),
                        });
                }
                forces.pairs[k].style = PairStyle::Central(p);
            }
            Term::Bond(k) => {
                let b = &mut forces.bonds[k];
                b.potential = (b.potential.entry().build)(&s.values).map_err(refused)?;
            }
            Term::Angle(k) => {
                let a = &mut forces.angles[k];
                a.potential = (a.potential.entry().build)(&s.values).map_err(refused)?;
            }
            Term::Dihedral(k) => {
                let a = &mut forces.dihedrals[k];
                a.potential = (a.potential.entry().build)(&s.values).map_err(refused)?;
            }
            Term::Fix(k) => {
                let f = &mut forces.fixes[k];
                let n = f.on.len();
                if let crate::model::FixStyle::Body(body) = &mut f.style {
                    s.values.set_members(n);
                    *body = (body.entry().build)(&s.values).map_err(refused)?;
                }
            }
        }
    }
    Ok(())
}
