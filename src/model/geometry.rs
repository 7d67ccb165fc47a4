//! Point generators and placement transforms.
//!
//! Generators work in a component's own coordinates; a [`Transform`] carries
//! them into the scene. Every function here is pure: the builder reads the
//! properties, checks them, and calls these.

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};

/// An affine map p ↦ M p + t.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    /// Linear part (rotations and mirrors: orthogonal).
    pub m: Matrix3<f64>,
    /// Translation, m.
    pub t: Vector3<f64>,
}

impl Default for Transform {
    fn default() -> Self {
        Transform::identity()
    }
}

impl Transform {
    /// The identity.
    pub fn identity() -> Transform {
        Transform {
            m: Matrix3::identity(),
            t: Vector3::zeros(),
        }
    }

    /// Apply to a point.
    pub fn point(&self, p: [f64; 3]) -> [f64; 3] {
        let v = self.m * Vector3::from(p) + self.t;
        [v.x, v.y, v.z]
    }

    /// Apply the linear part to a direction, force or velocity.
    pub fn direction(&self, d: [f64; 3]) -> [f64; 3] {
        let v = self.m * Vector3::from(d);
        [v.x, v.y, v.z]
    }

    /// `self` after `first`: x ↦ self(first(x)).
    pub fn after(&self, first: &Transform) -> Transform {
        Transform {
            m: self.m * first.m,
            t: self.m * first.t + self.t,
        }
    }

    /// A translation.
    pub fn translation(t: [f64; 3]) -> Transform {
        Transform {
            m: Matrix3::identity(),
            t: Vector3::from(t),
        }
    }

    /// A rotation by `angle` (rad) about `axis` (the z axis in 2-D).
    pub fn rotation(angle: f64, axis: [f64; 3]) -> Option<Transform> {
        let axis = Unit::try_new(Vector3::from(axis), 1e-300)?;
        Some(Transform {
            m: *Rotation3::from_axis_angle(&axis, angle).matrix(),
            t: Vector3::zeros(),
        })
    }

    /// Negate one coordinate.
    pub fn mirror(axis: usize) -> Transform {
        let mut m = Matrix3::identity();
        m[(axis, axis)] = -1.0;
        Transform {
            m,
            t: Vector3::zeros(),
        }
    }
}

fn lerp(a: [f64; 3], b: [f64; 3], s: f64) -> [f64; 3] {
    [
        a[0] + (b[0] - a[0]) * s,
        a[1] + (b[1] - a[1]) * s,
        a[2] + (b[2] - a[2]) * s,
    ]
}

/// Euclidean distance.
pub fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// `count` points from `from` to `to`, both included (one point: `from`).
pub fn line_between(from: [f64; 3], to: [f64; 3], count: usize) -> Vec<[f64; 3]> {
    match count {
        0 => vec![],
        1 => vec![from],
        n => (0..n)
            .map(|i| lerp(from, to, i as f64 / (n - 1) as f64))
            .collect(),
    }
}

/// Number of points at `spacing` along a segment of `length`, both ends
/// included when the length is a whole number of spacings (within 1e-9).
pub fn count_for_spacing(length: f64, spacing: f64) -> f64 {
    (length / spacing + 1e-9).floor() + 1.0
}

/// `count` points from `from`, `spacing` apart along the unit vector `dir`.
pub fn line_along(from: [f64; 3], dir: [f64; 3], spacing: f64, count: usize) -> Vec<[f64; 3]> {
    (0..count)
        .map(|i| {
            let s = spacing * i as f64;
            [
                from[0] + dir[0] * s,
                from[1] + dir[1] * s,
                from[2] + dir[2] * s,
            ]
        })
        .collect()
}

/// Points at arc-length `spacing` along a polyline through `vertices`
/// (closed: back to the first vertex). The first vertex is always a point.
pub fn polyline(vertices: &[[f64; 3]], spacing: f64, closed: bool) -> Vec<[f64; 3]> {
    let mut pts = Vec::new();
    let mut segs: Vec<([f64; 3], [f64; 3])> = vertices.windows(2).map(|w| (w[0], w[1])).collect();
    if closed && vertices.len() > 2 {
        segs.push((vertices[vertices.len() - 1], vertices[0]));
    }
    let total: f64 = segs.iter().map(|(a, b)| distance(*a, *b)).sum();
    let n = if closed {
        (total / spacing).round().max(1.0) as usize
    } else {
        count_for_spacing(total, spacing) as usize
    };
    let mut seg = 0;
    let mut seg_start = 0.0;
    for i in 0..n {
        let s = i as f64 * spacing;
        while seg + 1 < segs.len() && s > seg_start + distance(segs[seg].0, segs[seg].1) + 1e-12 {
            seg_start += distance(segs[seg].0, segs[seg].1);
            seg += 1;
        }
        if let Some(&(a, b)) = segs.get(seg) {
            let len = distance(a, b);
            let f = if len > 0.0 {
                ((s - seg_start) / len).min(1.0)
            } else {
                0.0
            };
            pts.push(lerp(a, b, f));
        }
    }
    if segs.is_empty() {
        pts.extend(vertices.first());
    }
    pts
}

/// `count` points evenly on a circle of `radius` about `center` in the xy
/// plane, the first at angle `phase` (rad) from +x, counter-clockwise.
pub fn ring(center: [f64; 3], radius: f64, count: usize, phase: f64) -> Vec<[f64; 3]> {
    (0..count)
        .map(|i| {
            let a = phase + std::f64::consts::TAU * i as f64 / count as f64;
            [
                center[0] + radius * a.cos(),
                center[1] + radius * a.sin(),
                center[2],
            ]
        })
        .collect()
}

/// Lattice of a fill.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Lattice {
    /// Square (cubic in 3-D).
    Square,
    /// Hexagonal close packing of rows (2-D only).
    Hex,
}

/// Lattice points `spacing` apart, starting at `lo`, inside the box
/// `[lo, hi]` (per axis, within 1e-9 spacings) and accepted by `inside`.
/// `dim` is 2 or 3. Returns `None` if more than `limit` points would be made.
pub fn fill(
    lo: [f64; 3],
    hi: [f64; 3],
    spacing: f64,
    lattice: Lattice,
    dim: usize,
    limit: usize,
    inside: impl Fn([f64; 3]) -> bool,
) -> Option<Vec<[f64; 3]>> {
    let (dx, dy) = match lattice {
        Lattice::Square => (spacing, spacing),
        Lattice::Hex => (spacing, spacing * 3f64.sqrt() / 2.0),
    };
    let nx = count_for_spacing(hi[0] - lo[0], dx);
    let ny = count_for_spacing(hi[1] - lo[1], dy);
    let nz = if dim == 3 {
        count_for_spacing(hi[2] - lo[2], spacing)
    } else {
        1.0
    };
    // NaN counts (from infinite extents) are refused too.
    if (nx * ny * nz).is_nan() || nx * ny * nz > limit as f64 {
        return None;
    }
    let mut pts = Vec::new();
    for k in 0..nz as usize {
        for j in 0..ny as usize {
            let shift = if lattice == Lattice::Hex && j % 2 == 1 {
                dx / 2.0
            } else {
                0.0
            };
            for i in 0..nx as usize {
                let p = [
                    lo[0] + shift + dx * i as f64,
                    lo[1] + dy * j as f64,
                    if dim == 3 {
                        lo[2] + spacing * k as f64
                    } else {
                        lo[2]
                    },
                ];
                if p[0] <= hi[0] + 1e-9 * dx && inside(p) {
                    pts.push(p);
                }
            }
        }
    }
    Some(pts)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transforms_compose_left_to_right() {
        // mirror y, then move to (5, 50): (0, -2) ↦ (0, 2) ↦ (5, 52).
        let t = Transform::translation([5.0, 50.0, 0.0]).after(&Transform::mirror(1));
        assert_eq!(t.point([0.0, -2.0, 0.0]), [5.0, 52.0, 0.0]);
        let r = Transform::rotation(std::f64::consts::FRAC_PI_2, [0.0, 0.0, 1.0]).unwrap();
        let p = r.point([1.0, 0.0, 0.0]);
        assert!((p[0]).abs() < 1e-15 && (p[1] - 1.0).abs() < 1e-15);
    }

    #[test]
    fn lines_and_rings() {
        let l = line_between([0.0; 3], [4.0, 0.0, 0.0], 5);
        assert_eq!(l[1], [1.0, 0.0, 0.0]);
        assert_eq!(count_for_spacing(200.0, 1.0), 201.0);
        let r = ring([0.0; 3], 1.0, 4, 0.0);
        assert!((r[1][1] - 1.0).abs() < 1e-15);
        let p = polyline(&[[0.0; 3], [2.0, 0.0, 0.0], [2.0, 2.0, 0.0]], 1.0, false);
        assert_eq!(p.len(), 5);
        assert!((p[3][1] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn fills_respect_the_limit() {
        let f = fill(
            [0.0; 3],
            [2.0, 2.0, 0.0],
            1.0,
            Lattice::Square,
            2,
            100,
            |_| true,
        )
        .unwrap();
        assert_eq!(f.len(), 9);
        assert!(fill(
            [0.0; 3],
            [1e6, 1e6, 0.0],
            1.0,
            Lattice::Square,
            2,
            100,
            |_| true
        )
        .is_none());
        let h = fill([0.0; 3], [3.0, 3.0, 0.0], 1.0, Lattice::Hex, 2, 100, |_| {
            true
        })
        .unwrap();
        assert!(h.iter().any(|p| (p[0] - 0.5).abs() < 1e-12));
    }
}
