//! Min–max normalisation: f* = (f − f_min) / (f_max − f_min), per feature
//! (eq. 5 for the fingerprint, eq. 6 for the stiffness), fitted on the
//! training set and stored with the network.

use serde::{Deserialize, Serialize};

/// Per-feature minima and maxima.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MinMax {
    /// Minimum of each feature over the fitting set.
    pub min: Vec<f64>,
    /// Maximum of each feature over the fitting set.
    pub max: Vec<f64>,
}

impl MinMax {
    /// Fit to rows of equal length. A constant feature maps to 0.
    pub fn fit(rows: &[&[f64]]) -> MinMax {
        let n = rows.first().map_or(0, |r| r.len());
        let mut min = vec![f64::INFINITY; n];
        let mut max = vec![f64::NEG_INFINITY; n];
        for r in rows {
            for (k, &x) in r.iter().enumerate() {
                min[k] = min[k].min(x);
                max[k] = max[k].max(x);
            }
        }
        MinMax { min, max }
    }

    /// The identity for `n` features.
    pub fn identity(n: usize) -> MinMax {
        MinMax {
            min: vec![0.0; n],
            max: vec![1.0; n],
        }
    }

    /// x ↦ (x − min) / (max − min).
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        let mut out = Vec::with_capacity(x.len());
        self.apply_into(x, &mut out);
        out
    }

    /// [`Self::apply`] into `out` (cleared; no allocation once it has the
    /// capacity).
    pub fn apply_into(&self, x: &[f64], out: &mut Vec<f64>) {
        out.clear();
        out.extend(
            x.iter()
                .zip(self.min.iter().zip(&self.max))
                .map(|(&x, (&lo, &hi))| if hi > lo { (x - lo) / (hi - lo) } else { 0.0 }),
        );
    }

    /// y ↦ min + y (max − min).
    pub fn invert(&self, y: &[f64]) -> Vec<f64> {
        y.iter()
            .zip(self.min.iter().zip(&self.max))
            .map(|(&y, (&lo, &hi))| lo + y * (hi - lo))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalisation_round_trips() {
        let rows = [
            vec![1.0, -2.0, 5.0],
            vec![3.0, 2.0, 5.0],
            vec![2.0, 0.0, 5.0],
        ];
        let r: Vec<&[f64]> = rows.iter().map(|v| v.as_slice()).collect();
        let n = MinMax::fit(&r);
        assert_eq!(n.apply(&rows[0]), vec![0.0, 0.0, 0.0]);
        assert_eq!(n.apply(&rows[1]), vec![1.0, 1.0, 0.0]);
        assert_eq!(n.apply(&rows[2]), vec![0.5, 0.5, 0.0]);
        let back = n.invert(&n.apply(&rows[2]));
        assert!((back[0] - 2.0).abs() < 1e-15 && (back[1]).abs() < 1e-15);
    }
}
