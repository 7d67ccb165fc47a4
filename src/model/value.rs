//! Values of evaluated expressions and their arithmetic with dimensions.

use crate::units::Dimension;

/// The value of an expression: a quantity, a vector of quantities of one
/// dimension, a boolean or a string. Quantities are in SI.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A scalar quantity.
    Scalar(f64, Dimension),
    /// A 2- or 3-vector whose components share a dimension.
    Vector(Vec<f64>, Dimension),
    /// `true` or `false`.
    Bool(bool),
    /// A string.
    Str(String),
}

impl Value {
    /// A dimensionless scalar.
    pub fn number(v: f64) -> Value {
        Value::Scalar(v, Dimension::NONE)
    }

    /// What kind of value this is, for messages.
    pub fn describe(&self) -> String {
        match self {
            Value::Scalar(_, d) if d.is_none() => "a number".into(),
            Value::Scalar(_, d) => format!("a quantity of {d}"),
            Value::Vector(v, d) if d.is_none() => format!("a {}-vector", v.len()),
            Value::Vector(v, d) => format!("a {}-vector of {d}", v.len()),
            Value::Bool(_) => "a boolean".into(),
            Value::Str(_) => "a string".into(),
        }
    }

    /// The dimension of a scalar or vector.
    pub fn dimension(&self) -> Option<Dimension> {
        match self {
            Value::Scalar(_, d) | Value::Vector(_, d) => Some(*d),
            _ => None,
        }
    }

    /// Whether every number in the value is finite.
    pub fn is_finite(&self) -> bool {
        match self {
            Value::Scalar(v, _) => v.is_finite(),
            Value::Vector(v, _) => v.iter().all(|x| x.is_finite()),
            _ => true,
        }
    }

    /// The numbers of a scalar or vector.
    pub fn numbers(&self) -> Vec<f64> {
        match self {
            Value::Scalar(v, _) => vec![*v],
            Value::Vector(v, _) => v.clone(),
            _ => vec![],
        }
    }
}

/// Why an operation on values failed.
#[derive(Debug, Clone, PartialEq)]
pub enum OpError {
    /// Operands of different dimensions where they must agree.
    Dimensions(Dimension, Dimension),
    /// Operands of kinds that do not combine.
    Kinds(String),
    /// A dimension exponent overflowed or a root was not exact.
    Power(String),
    /// The exponent of `^` has a dimension.
    Exponent(String),
}

/// `a + b` (`sign` = 1) or `a − b` (`sign` = −1).
pub fn add(a: &Value, b: &Value, sign: f64) -> Result<Value, OpError> {
    match (a, b) {
        (Value::Scalar(x, dx), Value::Scalar(y, dy)) => {
            same(*dx, *dy)?;
            Ok(Value::Scalar(x + sign * y, *dx))
        }
        (Value::Vector(x, dx), Value::Vector(y, dy)) if x.len() == y.len() => {
            same(*dx, *dy)?;
            Ok(Value::Vector(
                x.iter().zip(y).map(|(a, b)| a + sign * b).collect(),
                *dx,
            ))
        }
        (Value::Vector(x, _), Value::Vector(y, _)) => Err(OpError::Kinds(format!(
            "cannot combine a {}-vector with a {}-vector",
            x.len(),
            y.len()
        ))),
        _ => Err(OpError::Kinds(format!(
            "cannot {} {} and {}",
            if sign > 0.0 { "add" } else { "subtract" },
            a.describe(),
            b.describe()
        ))),
    }
}

fn same(a: Dimension, b: Dimension) -> Result<(), OpError> {
    if a == b {
        Ok(())
    } else {
        Err(OpError::Dimensions(a, b))
    }
}

/// `a * b` (`divide` = false) or `a / b`.
pub fn mul(a: &Value, b: &Value, divide: bool) -> Result<Value, OpError> {
    let dim = |x: Dimension, y: Dimension| {
        if divide { x.per(y) } else { x.times(y) }
            .ok_or_else(|| OpError::Power("a dimension exponent is too large".into()))
    };
    let op = |x: f64, y: f64| if divide { x / y } else { x * y };
    match (a, b) {
        (Value::Scalar(x, dx), Value::Scalar(y, dy)) => {
            Ok(Value::Scalar(op(*x, *y), dim(*dx, *dy)?))
        }
        (Value::Vector(v, dv), Value::Scalar(y, dy)) => Ok(Value::Vector(
            v.iter().map(|x| op(*x, *y)).collect(),
            dim(*dv, *dy)?,
        )),
        (Value::Scalar(x, dx), Value::Vector(v, dv)) if !divide => Ok(Value::Vector(
            v.iter().map(|y| x * y).collect(),
            dim(*dx, *dv)?,
        )),
        _ => Err(OpError::Kinds(format!(
            "cannot {} {} by {}",
            if divide { "divide" } else { "multiply" },
            a.describe(),
            b.describe()
        ))),
    }
}

/// `a ^ b`: b must be a dimensionless scalar, and an integer when a has a
/// dimension.
pub fn pow(a: &Value, b: &Value) -> Result<Value, OpError> {
    let (x, dx) = match a {
        Value::Scalar(x, d) => (*x, *d),
        _ => {
            return Err(OpError::Kinds(format!(
                "cannot raise {} to a power",
                a.describe()
            )))
        }
    };
    let e = match b {
        Value::Scalar(e, d) if d.is_none() => *e,
        Value::Scalar(_, d) => {
            return Err(OpError::Exponent(format!(
                "an exponent must be dimensionless, but this one is {d}"
            )))
        }
        _ => {
            return Err(OpError::Kinds(format!(
                "{} cannot be an exponent",
                b.describe()
            )))
        }
    };
    if dx.is_none() {
        return Ok(Value::number(x.powf(e)));
    }
    if e.fract() != 0.0 {
        return Err(OpError::Power(format!(
            "a quantity of {dx} can only be raised to a whole power, not {e}"
        )));
    }
    if e.abs() > 64.0 {
        return Err(OpError::Power(format!(
            "a quantity of {dx} can be raised to powers up to 64, not {e}"
        )));
    }
    let d = dx
        .powi(e as i32)
        .ok_or_else(|| OpError::Power("a dimension exponent is too large".into()))?;
    Ok(Value::Scalar(x.powi(e as i32), d))
}

/// `-a`.
pub fn neg(a: &Value) -> Result<Value, OpError> {
    match a {
        Value::Scalar(x, d) => Ok(Value::Scalar(-x, *d)),
        Value::Vector(v, d) => Ok(Value::Vector(v.iter().map(|x| -x).collect(), *d)),
        _ => Err(OpError::Kinds(format!("cannot negate {}", a.describe()))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dimensions_propagate() {
        let l = Value::Scalar(2e-6, Dimension::LENGTH);
        let t = Value::Scalar(1e-3, Dimension::TIME);
        let v = mul(&l, &t, true).unwrap();
        assert_eq!(v.dimension(), Some(Dimension::VELOCITY));
        assert!(matches!(add(&l, &t, 1.0), Err(OpError::Dimensions(_, _))));
        let a = pow(&l, &Value::number(2.0)).unwrap();
        assert_eq!(a.dimension(), Some(Dimension::AREA));
        assert!(pow(&l, &Value::number(0.5)).is_err());
    }

    #[test]
    fn vectors_scale_but_do_not_multiply() {
        let v = Value::Vector(vec![1.0, 2.0], Dimension::LENGTH);
        let s = Value::number(3.0);
        assert_eq!(
            mul(&s, &v, false).unwrap(),
            Value::Vector(vec![3.0, 6.0], Dimension::LENGTH)
        );
        assert!(mul(&v, &v, false).is_err());
        assert!(mul(&s, &v, true).is_err());
    }
}
