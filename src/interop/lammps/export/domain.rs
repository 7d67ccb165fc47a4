//! The box LAMMPS gets: periodic and reflecting axes as the scene's, open
//! ones shrink-wrapped around the particles (and the scene's finite
//! bounds), with the particles' positions confined and the frozen ones at
//! rest.

use super::Exporter;
use crate::model::Boundary;

/// The box and the state in it.
pub(super) struct Domain {
    /// Positions, confined to the box.
    pub(super) pos: Vec<[f64; 3]>,
    /// Velocities, 0 for frozen particles.
    pub(super) vel: Vec<[f64; 3]>,
    /// The largest cutoff, and the neighbour skin.
    pub(super) cutoff: f64,
    pub(super) skin: f64,
    /// The longest distance across a bond, angle or dihedral.
    pub(super) span_bonded: f64,
    /// The particles' extent, at least the cutoff and the bonded span.
    pub(super) scale: f64,
    pub(super) bounds: [[f64; 2]; 3],
    /// `boundary` per axis.
    pub(super) boundary: [&'static str; 3],
    /// The faces of `fix wall/reflect`.
    pub(super) walls: Vec<String>,
}

impl Exporter<'_> {
    /// The box, and the positions and velocities in it.
    pub(super) fn domain(&self) -> Domain {
        let (model, n, frozen, kernels) = (self.model, self.n, &self.frozen, &self.kernels);
        let (bonds, angles, dihedrals) = (&self.bonds, &self.angles, &self.dihedrals);
        let sc = &model.scene;
        let geom = crate::engine::geometry::Geometry::new(sc);
        let mut pos = model.particles.position.clone();
        let mut vel: Vec<[f64; 3]> = model.particles.velocity.clone();
        for i in 0..n {
            if geom.confines() {
                geom.confine(&mut pos[i], &mut vel[i]);
            }
            if frozen[i] {
                vel[i] = [0.0; 3];
            }
        }
        let cutoff = kernels.iter().map(|(_, p)| p.cutoff()).fold(0.0, f64::max);
        let skin = if sc.skin > 0.0 { sc.skin } else { 0.3 * cutoff };
        let mut span_bonded = 0f64;
        let dist = |a: u64, b: u64| {
            let d = geom.delta(pos[a as usize - 1], pos[b as usize - 1]);
            (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
        };
        for b in bonds {
            span_bonded = span_bonded.max(dist(b.atoms[0], b.atoms[1]));
        }
        for a in angles {
            span_bonded = span_bonded.max(dist(a.atoms[0], a.atoms[2]));
        }
        for d in dihedrals {
            for (x, y) in [(0, 3), (0, 2), (1, 3)] {
                span_bonded = span_bonded.max(dist(d.atoms[x], d.atoms[y]));
            }
        }
        let mut extent = [[f64::INFINITY, f64::NEG_INFINITY]; 3];
        for p in &pos {
            for k in 0..3 {
                extent[k][0] = extent[k][0].min(p[k]);
                extent[k][1] = extent[k][1].max(p[k]);
            }
        }
        let scale = (0..sc.dimension)
            .map(|k| extent[k][1] - extent[k][0])
            .fold(cutoff.max(span_bonded), f64::max)
            .max(1e-12);
        let mut bounds = [[-0.5 * scale, 0.5 * scale]; 3];
        let mut boundary = ["p"; 3];
        let mut walls = Vec::new();
        for k in 0..sc.dimension {
            let a = sc.axes[k];
            let axis = ["x", "y", "z"][k];
            let pad = 0.05 * scale + skin;
            match a.boundary {
                Boundary::Periodic => bounds[k] = [a.lo, a.hi],
                Boundary::Reflect => {
                    boundary[k] = "f";
                    bounds[k] = [a.lo, a.hi];
                    walls.push(format!("{axis}lo EDGE {axis}hi EDGE"));
                }
                Boundary::Open => {
                    boundary[k] = "m";
                    let lo = if a.lo.is_finite() {
                        a.lo.min(extent[k][0])
                    } else {
                        extent[k][0] - pad
                    };
                    let hi = if a.hi.is_finite() {
                        a.hi.max(extent[k][1])
                    } else {
                        extent[k][1] + pad
                    };
                    bounds[k] = if lo.is_finite() && hi.is_finite() {
                        [lo, hi]
                    } else {
                        [-pad, pad]
                    };
                }
            }
        }
        if sc.dimension == 2 {
            bounds[2] = [-0.5 * scale, 0.5 * scale];
        }
        Domain {
            pos,
            vel,
            cutoff,
            skin,
            span_bonded,
            scale,
            bounds,
            boundary,
            walls,
        }
    }
}
