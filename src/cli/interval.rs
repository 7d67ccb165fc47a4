//! A simulated time given on the command line (`--checkpoint-every 2ms`),
//! read as a number and a unit the language knows, and turned into a
//! whole number of steps.

use crate::units::{parse_unit, Dimension};

/// The steps of `text`, a time with its unit (`2ms`, `1e-3 s`, `50 ns`), at
/// timestep `dt` s: the nearest whole number, at least 1.
pub fn steps_of(text: &str, dt: f64) -> Result<u64, String> {
    let t = text.trim();
    // The longest prefix that reads as a number: `1e-3s` is 1e-3 and `s`.
    let split = (1..=t.len())
        .rev()
        .filter(|&i| t.is_char_boundary(i))
        .find(|&i| t[..i].trim().parse::<f64>().is_ok());
    let Some(i) = split else {
        return Err(format!(
            "`{text}`: expected a time with its unit, e.g. `2ms`"
        ));
    };
    let (number, unit) = (t[..i].trim(), t[i..].trim());
    let value: f64 = number
        .parse()
        .map_err(|_| format!("`{text}`: `{number}` is not a number"))?;
    if unit.is_empty() {
        return Err(format!(
            "`{text}`: a time needs its unit, e.g. `{number}ms` or `{number} s`"
        ));
    }
    let u = parse_unit(unit).map_err(|e| format!("`{text}`: {e}"))?;
    if u.dim != Dimension::TIME {
        return Err(format!(
            "`{text}`: `{unit}` is not a unit of time (it is {})",
            u.dim.base_units()
        ));
    }
    let seconds = value * u.factor;
    if !(seconds.is_finite() && seconds > 0.0) {
        return Err(format!("`{text}`: the interval must be a positive time"));
    }
    let steps = (seconds / dt).round();
    if !(1.0..=crate::limit::MAX_STEPS as f64).contains(&steps) {
        return Err(format!(
            "`{text}` is {steps} steps of {dt:e} s: it must be from 1 to {} steps",
            crate::limit::MAX_STEPS
        ));
    }
    Ok(steps as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_time_with_its_unit_is_a_whole_number_of_steps() {
        assert_eq!(steps_of("2ms", 1e-6), Ok(2000));
        assert_eq!(steps_of("1e-3 s", 1e-6), Ok(1000));
        assert_eq!(steps_of(" 50 us ", 1e-6), Ok(50));
        assert!(steps_of("2", 1e-6).unwrap_err().contains("unit"));
        assert!(steps_of("2 m", 1e-6)
            .unwrap_err()
            .contains("not a unit of time"));
        assert!(steps_of("-1 ms", 1e-6).is_err());
        assert!(steps_of("ms", 1e-6).is_err());
    }
}
