//! `record distance`: from one selection's centroid to another's.

use super::{centroid, fold, CollectiveQuantity, Observed, Operands};
use crate::potentials::vector::V3;
use crate::units::Dimension;

/// The vector from the centroid of `from` to the centroid of `to`, m (its
/// magnitude by default: the distance; a chain's end-to-end distance with
/// `from` and `to` its two ends). On a periodic axis each centroid is taken
/// with its members unwrapped along the selection ([`super::centroid`]),
/// and the vector between the centroids as the minimum image: right while
/// the two centroids lie less than half the box apart along it.
#[derive(Debug, Clone, Copy)]
pub struct Distance;

impl CollectiveQuantity for Distance {
    const NAME: &'static str = "distance";
    const DIMENSION: Dimension = Dimension::LENGTH;
    const DOC: &'static str = "vector from the centroid of `from` to the centroid of `to` (minimum image on periodic axes)";
    const OPERANDS: Operands = Operands::FromTo;
    const EVALUATES: bool = false;
    const THERMAL: bool = false;
    type Value = V3;
    #[inline]
    fn read(o: &Observed<'_>, _: u32) -> V3 {
        let p = &o.particles;
        let (a, b) = (centroid(p, o.from), centroid(p, o.to));
        fold([b[0] - a[0], b[1] - a[1], b[2] - a[2]], p.period)
    }
}
