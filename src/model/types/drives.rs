//! Actuators: numeric parameters of interactions set during the run from
//! the time, the neurons and the sensors
//! (`drive gate.push.force = (0 N, 5 nN * net.out)`).

use serde::{Deserialize, Serialize};

/// Functions of one argument in a live expression.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Fn1 {
    /// √x.
    Sqrt,
    /// |x|.
    Abs,
    /// sin x (x in rad).
    Sin,
    /// cos x.
    Cos,
    /// tan x.
    Tan,
    /// eˣ.
    Exp,
    /// Natural logarithm.
    Ln,
    /// Decimal logarithm.
    Log10,
    /// Largest whole number ≤ x.
    Floor,
    /// Smallest whole number ≥ x.
    Ceil,
    /// Nearest whole number.
    Round,
    /// tanh x.
    Tanh,
    /// The unit step: 1 for x ≥ 0, else 0 (an indicator: `step(R - d)` is
    /// 1 within R).
    Step,
}

impl Fn1 {
    /// The function called `name`.
    pub fn named(name: &str) -> Option<Fn1> {
        Some(match name {
            "sqrt" => Fn1::Sqrt,
            "abs" => Fn1::Abs,
            "sin" => Fn1::Sin,
            "cos" => Fn1::Cos,
            "tan" => Fn1::Tan,
            "exp" => Fn1::Exp,
            "ln" => Fn1::Ln,
            "log10" => Fn1::Log10,
            "floor" => Fn1::Floor,
            "ceil" => Fn1::Ceil,
            "round" => Fn1::Round,
            "tanh" => Fn1::Tanh,
            "step" => Fn1::Step,
            _ => return None,
        })
    }

    fn apply(self, x: f64) -> f64 {
        match self {
            Fn1::Sqrt => x.sqrt(),
            Fn1::Abs => x.abs(),
            Fn1::Sin => x.sin(),
            Fn1::Cos => x.cos(),
            Fn1::Tan => x.tan(),
            Fn1::Exp => x.exp(),
            Fn1::Ln => x.ln(),
            Fn1::Log10 => x.log10(),
            Fn1::Floor => x.floor(),
            Fn1::Ceil => x.ceil(),
            Fn1::Round => x.round(),
            Fn1::Tanh => x.tanh(),
            Fn1::Step => f64::from(x >= 0.0),
        }
    }
}

/// Functions of two arguments in a live expression.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Fn2 {
    /// The smaller.
    Min,
    /// The larger.
    Max,
    /// atan2(y, x), rad.
    Atan2,
}

impl Fn2 {
    /// The function called `name`.
    pub fn named(name: &str) -> Option<Fn2> {
        Some(match name {
            "min" => Fn2::Min,
            "max" => Fn2::Max,
            "atan2" => Fn2::Atan2,
            _ => return None,
        })
    }

    fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            Fn2::Min => a.min(b),
            Fn2::Max => a.max(b),
            Fn2::Atan2 => a.atan2(b),
        }
    }
}

/// One operation of a live expression, in postfix order.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "op", rename_all = "snake_case")]
pub enum LiveOp {
    /// A value known when the model is built (SI).
    Const {
        /// The value.
        value: f64,
    },
    /// The time of the force evaluation, s.
    Time,
    /// A coordinate of the point a field is read at, m (only in a field).
    Coordinate {
        /// 0, 1, 2: x, y, z.
        axis: u8,
    },
    /// The latest value of a neuron: network, layer, index in the layer.
    Neuron {
        /// Network index in the model.
        network: u32,
        /// Layer index.
        layer: u32,
        /// Neuron index in the layer.
        neuron: u32,
    },
    /// The latest frame of a sensor's channel (SI).
    Sensor {
        /// Sensor index in the model.
        sensor: u32,
        /// Channel in its frame.
        channel: u32,
    },
    /// −a.
    Neg,
    /// a + b.
    Add,
    /// a − b.
    Sub,
    /// a · b.
    Mul,
    /// a / b.
    Div,
    /// Raised to a power known when the model is built.
    Pow {
        /// The exponent.
        exponent: f64,
    },
    /// f(a).
    Call1 {
        /// The function.
        f: Fn1,
    },
    /// f(a, b).
    Call2 {
        /// The function.
        f: Fn2,
    },
    /// `change(a)`: a minus its value at the previous evaluation, kept in
    /// slot `slot` of the evaluation's memory (NaN at the first). Only a
    /// reward reads it, once per control step, so it is the change since
    /// the last action.
    Change {
        /// Memory slot.
        slot: u32,
    },
}

/// An expression evaluated during the run, in SI units: the parts known
/// when the model is built are folded into constants, and what remains
/// reads the time and neurons. Postfix, evaluated on a stack of at most
/// [`LiveExpr::depth`] values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LiveExpr {
    /// The operations, postfix.
    pub ops: Vec<LiveOp>,
    /// The largest stack the evaluation needs.
    pub depth: usize,
}

impl LiveExpr {
    /// A constant.
    pub fn constant(value: f64) -> LiveExpr {
        LiveExpr {
            ops: vec![LiveOp::Const { value }],
            depth: 1,
        }
    }

    /// Whether it reads a neuron.
    pub fn reads_neurons(&self) -> bool {
        self.ops.iter().any(|o| matches!(o, LiveOp::Neuron { .. }))
    }

    /// Whether it reads a sensor.
    pub fn reads_sensors(&self) -> bool {
        self.ops.iter().any(|o| matches!(o, LiveOp::Sensor { .. }))
    }

    /// Memory slots its `change(…)`s need ([`Self::eval_with`]).
    pub fn slots(&self) -> usize {
        self.ops
            .iter()
            .filter_map(|o| match o {
                LiveOp::Change { slot } => Some(*slot as usize + 1),
                _ => None,
            })
            .max()
            .unwrap_or(0)
    }

    /// Whether it is a constant.
    pub fn as_constant(&self) -> Option<f64> {
        match self.ops.as_slice() {
            [LiveOp::Const { value }] => Some(*value),
            _ => None,
        }
    }

    /// Its value at `time` (s) with neuron values from `neuron` and sensor
    /// readings from `sensor` (`None` for a neuron that has not fired or a
    /// sensor that has not recorded yet, which makes the whole value
    /// `None`), on `stack` (cleared; no allocation once it holds
    /// [`Self::depth`] values).
    pub fn eval(
        &self,
        time: f64,
        neuron: impl Fn(u32, u32, u32) -> Option<f64>,
        sensor: impl Fn(u32, u32) -> Option<f64>,
        stack: &mut Vec<f64>,
    ) -> Option<f64> {
        self.eval_with(time, neuron, sensor, stack, &mut [])
    }

    /// [`Self::eval`] with the memory of its `change(…)`s ([`Self::slots`]
    /// values, NaN before the first evaluation); a `change` without its
    /// slot makes the value `None`.
    pub fn eval_with(
        &self,
        time: f64,
        neuron: impl Fn(u32, u32, u32) -> Option<f64>,
        sensor: impl Fn(u32, u32) -> Option<f64>,
        stack: &mut Vec<f64>,
        memory: &mut [f64],
    ) -> Option<f64> {
        self.run(time, None, neuron, sensor, stack, memory)
    }

    /// A field's value at `pos` (m) and `time` (s), on `stack` (a field
    /// reads no neuron or sensor, so it always has one).
    pub fn at(&self, pos: [f64; 3], time: f64, stack: &mut Vec<f64>) -> f64 {
        self.run(time, Some(pos), |_, _, _| None, |_, _| None, stack, &mut [])
            .unwrap_or(f64::NAN)
    }

    fn run(
        &self,
        time: f64,
        pos: Option<[f64; 3]>,
        neuron: impl Fn(u32, u32, u32) -> Option<f64>,
        sensor: impl Fn(u32, u32) -> Option<f64>,
        stack: &mut Vec<f64>,
        memory: &mut [f64],
    ) -> Option<f64> {
        stack.clear();
        for op in &self.ops {
            let x = match *op {
                LiveOp::Const { value } => value,
                LiveOp::Time => time,
                LiveOp::Coordinate { axis } => pos?[axis as usize],
                LiveOp::Neuron {
                    network,
                    layer,
                    neuron: k,
                } => neuron(network, layer, k)?,
                LiveOp::Sensor { sensor: k, channel } => sensor(k, channel)?,
                LiveOp::Neg => -stack.pop()?,
                LiveOp::Pow { exponent } => stack.pop()?.powf(exponent),
                LiveOp::Call1 { f } => f.apply(stack.pop()?),
                LiveOp::Change { slot } => {
                    let now = stack.pop()?;
                    let before = memory.get_mut(slot as usize)?;
                    let d = now - *before;
                    *before = now;
                    d
                }
                LiveOp::Add | LiveOp::Sub | LiveOp::Mul | LiveOp::Div | LiveOp::Call2 { .. } => {
                    let b = stack.pop()?;
                    let a = stack.pop()?;
                    match *op {
                        LiveOp::Add => a + b,
                        LiveOp::Sub => a - b,
                        LiveOp::Mul => a * b,
                        LiveOp::Div => a / b,
                        LiveOp::Call2 { f } => f.apply(a, b),
                        _ => unreachable!("two-operand operations only"),
                    }
                }
            };
            stack.push(x);
        }
        stack.pop()
    }
}

/// A parameter of interactions bound to a live expression.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Drive {
    /// The statement as written (`gate.push.force`), for messages.
    pub text: String,
    /// The interactions driven.
    pub targets: Vec<u32>,
    /// The parameter's key.
    pub key: String,
    /// Its index among its potential's declared parameters.
    pub param: u32,
    /// The value: one expression for a scalar, three (x, y, z, already
    /// turned with the component that placed the statement) for a vector.
    pub value: Vec<LiveExpr>,
    /// `smooth TAU`: the parameter relaxes towards the value with time
    /// constant TAU (s), a first-order lag (an actuator's response time);
    /// `None`: it takes the value at once.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub smooth: Option<f64>,
}

/// `stop when CONDITION [for T]`: the run ends once the condition has held
/// for `hold_steps` steps in a row (at the first step it holds with 0).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StopRule {
    /// The statement as written, for messages and summaries.
    pub text: String,
    /// What must hold.
    pub condition: StopCondition,
    /// How long it must hold, s.
    pub hold: f64,
    /// The same in steps.
    pub hold_steps: u64,
}

/// The condition of a [`StopRule`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum StopCondition {
    /// `LHS CMP RHS`.
    Compare {
        /// Left side.
        lhs: LiveExpr,
        /// Comparison.
        compare: super::Compare,
        /// Right side, of the left side's dimension.
        rhs: LiveExpr,
    },
    /// `decided`: the latest frame of an experiment's outcome sensor lies
    /// in one of its regions (the outcome the run would have if it ended
    /// there).
    Decided {
        /// The experiment, by name.
        experiment: String,
        /// Its outcome's sensor.
        sensor: u32,
        /// Its outcome's regions.
        regions: Vec<super::Region>,
    },
}

impl StopCondition {
    /// The largest stack its expressions need.
    pub fn depth(&self) -> usize {
        match self {
            StopCondition::Compare { lhs, rhs, .. } => lhs.depth.max(rhs.depth),
            StopCondition::Decided { .. } => 0,
        }
    }
}
