//! Tether, eq. 4 of Alexiadis (2019): a spring of rest length 0 to the
//! particle's start, E = ½ k |x − x0|², F = −k (x − x0); or, with
//! `anchor`, to one point for every particle of the fix (LAMMPS's
//! `fix spring tether` of a single atom).

use serde::{Deserialize, Serialize};

use super::OneBody;
use crate::potentials::vector::V3;
use crate::potentials::{Default, Param, Potential, Range, Values};
use crate::units::Dimension;

/// A spring to the particle's initial position, or to a fixed point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Tether {
    /// Stiffness, N/m (> 0).
    pub k: f64,
    /// The point every particle is pulled to, m (scene coordinates, the
    /// placing component's transform applied); `None`: each particle's
    /// own start.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub anchor: Option<V3>,
}

impl Potential for Tether {
    const NAME: &'static str = "tether";
    const FORMULA: &'static str =
        "E = ½ k |x − x0|², x0 the initial position (eq. 4), or the point `anchor`";
    const PARAMS: &'static [Param] = &[
        Param::required(
            "k",
            Dimension::STIFFNESS,
            Range::Positive,
            "0.01 N/m",
            "stiffness",
        ),
        Param::vector(
            "anchor",
            Dimension::LENGTH,
            Default::Computed("each particle's start"),
            "(0 um, 5 um)",
            "the point x0 every particle of the fix is pulled to",
        ),
    ];

    fn build(v: &Values) -> Result<Tether, String> {
        Ok(Tether {
            k: v.value("k"),
            anchor: v.given_vector("anchor"),
        })
    }

    fn values(&self) -> Vec<f64> {
        // An absent anchor as NaN, which `given_vector` reads back as none.
        let a = self.anchor.unwrap_or([f64::NAN; 3]);
        vec![self.k, a[0], a[1], a[2]]
    }

    fn examples() -> Vec<Tether> {
        vec![
            Tether {
                k: 0.01,
                anchor: None,
            },
            Tether {
                k: 0.02,
                anchor: Some([1e-6, -2e-6, 0.0]),
            },
        ]
    }
}

impl OneBody for Tether {
    #[inline(always)]
    fn force(&self, d: V3, _: V3, _: f64) -> (f64, V3) {
        let k = self.k;
        (
            0.5 * k * (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]),
            [-k * d[0], -k * d[1], -k * d[2]],
        )
    }

    fn anchored(&self) -> bool {
        true
    }

    fn anchor(&self) -> Option<V3> {
        self.anchor
    }

    fn recorded(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_anchor_round_trips_and_none_stays_none() {
        for t in Tether::examples() {
            let p = Tether::PARAMS;
            let back = Tether::build(&Values::from_flat(p, &t.values())).unwrap();
            assert_eq!(back, t);
        }
    }
}
