//! The simulation box: minimum-image distances, periodic wrapping, reflecting
//! walls, and the cell grid used by the neighbour search.

use crate::model::{Boundary, Scene};

use crate::potentials::vector::V3;

/// The box of a run.
#[derive(Debug, Clone)]
pub struct Geometry {
    /// 2 or 3.
    pub dim: usize,
    /// Lower corner, m (−∞ on unbounded axes).
    pub lo: V3,
    /// Upper corner, m.
    pub hi: V3,
    /// Axis is periodic.
    pub periodic: [bool; 3],
    /// Axis has reflecting walls.
    pub reflect: [bool; 3],
    /// Half the length of each periodic axis, m; +∞ on the others.
    half: V3,
    /// The length of each periodic axis, m; 0 on the others.
    period: V3,
}

impl Geometry {
    /// The box a scene declares.
    pub fn new(scene: &Scene) -> Geometry {
        let mut g = Geometry {
            dim: scene.dimension,
            lo: [f64::NEG_INFINITY; 3],
            hi: [f64::INFINITY; 3],
            periodic: [false; 3],
            reflect: [false; 3],
            half: [f64::INFINITY; 3],
            period: [0.0; 3],
        };
        for (a, axis) in scene.axes.iter().enumerate() {
            g.lo[a] = axis.lo;
            g.hi[a] = axis.hi;
            g.periodic[a] = axis.boundary == Boundary::Periodic;
            g.reflect[a] = axis.boundary == Boundary::Reflect;
            if g.periodic[a] {
                g.period[a] = g.len(a);
                g.half[a] = 0.5 * g.len(a);
            }
        }
        g
    }

    /// The length of each periodic axis, m; 0 on the others (what the
    /// sensors' `displacement` folds by, as [`Self::delta`] does).
    pub fn periods(&self) -> V3 {
        let mut p = [0.0; 3];
        for (k, pk) in p.iter_mut().enumerate() {
            if self.periodic[k] {
                *pk = self.len(k);
            }
        }
        p
    }

    /// Length of a periodic axis.
    #[inline]
    fn len(&self, a: usize) -> f64 {
        self.hi[a] - self.lo[a]
    }

    /// a − b, with the minimum image on periodic axes. Positions are kept
    /// inside the box, so one correction by the box length suffices.
    #[inline]
    pub fn delta(&self, a: V3, b: V3) -> V3 {
        let mut d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
        for (k, dk) in d.iter_mut().enumerate() {
            if self.periodic[k] {
                let (h, l) = (self.half[k], self.period[k]);
                if *dk > h {
                    *dk -= l;
                } else if *dk < -h {
                    *dk += l;
                }
            }
        }
        d
    }

    /// Whether any axis wraps or reflects (otherwise `confine` does nothing).
    pub fn confines(&self) -> bool {
        (0..self.dim).any(|k| self.periodic[k] || self.reflect[k])
    }

    /// Bring a particle back into the box: wrap periodic axes, reflect at
    /// reflecting walls (position mirrored, normal velocity reversed).
    #[inline]
    pub fn confine(&self, p: &mut V3, v: &mut V3) {
        for k in 0..self.dim {
            if self.periodic[k] {
                wrap(&mut p[k], self.lo[k], self.hi[k], self.len(k));
            } else if self.reflect[k] {
                reflect(&mut p[k], &mut v[k], self.lo[k], self.hi[k]);
            }
        }
    }

    /// [`Self::confine`] for the particles `which`, axis by axis (each
    /// axis touches its own coordinate only, so the order does not matter):
    /// the loops hold no test of the axis kind.
    pub fn confine_all(&self, pos: &mut [V3], vel: &mut [V3], which: &[u32]) {
        for k in 0..self.dim {
            let (lo, hi) = (self.lo[k], self.hi[k]);
            if self.periodic[k] {
                let l = self.len(k);
                for &i in which {
                    wrap(&mut pos[i as usize][k], lo, hi, l);
                }
            } else if self.reflect[k] {
                for &i in which {
                    let i = i as usize;
                    reflect(&mut pos[i][k], &mut vel[i][k], lo, hi);
                }
            }
        }
    }

    /// A cell grid covering the particles with cells at least `reach` wide.
    pub fn grid(&self, pos: &[V3], reach: f64) -> Grid {
        let mut lo = [0.0; 3];
        let mut n = [1usize; 3];
        let mut size = [1.0; 3];
        let mut wrap = [false; 3];
        for k in 0..self.dim {
            let (a, b) = if self.periodic[k] {
                (self.lo[k], self.hi[k])
            } else {
                let (mut a, mut b) = (f64::INFINITY, f64::NEG_INFINITY);
                for p in pos {
                    a = a.min(p[k]);
                    b = b.max(p[k]);
                }
                if !a.is_finite() || !b.is_finite() {
                    (0.0, reach)
                } else {
                    (a, b.max(a + reach) + 1e-12 * reach.max(b.abs()))
                }
            };
            // Bounded so that a wide, sparse scene cannot ask for billions of cells.
            let cells = ((b - a) / reach).floor().clamp(1.0, 1048576.0) as usize;
            lo[k] = a;
            n[k] = cells;
            size[k] = (b - a) / cells as f64;
            wrap[k] = self.periodic[k];
        }
        // Keep the total bounded by the particle count (empty cells cost a scan).
        let total: usize = n.iter().product();
        let cap = (4 * pos.len()).max(64);
        if total > cap {
            let shrink = (total as f64 / cap as f64).powf(1.0 / self.dim as f64);
            for k in 0..self.dim {
                let m = ((n[k] as f64 / shrink).floor() as usize).max(1);
                size[k] *= n[k] as f64 / m as f64;
                n[k] = m;
            }
        }
        Grid {
            lo,
            size,
            n,
            wrap,
            dim: self.dim,
        }
    }
}

/// A coordinate back into [lo, hi) of a periodic axis of length l.
#[inline(always)]
fn wrap(p: &mut f64, lo: f64, hi: f64, l: f64) {
    if *p < lo || *p >= hi {
        *p -= l * ((*p - lo) / l).floor();
        // Rounding can land exactly on hi.
        if *p >= hi {
            *p = lo;
        }
    }
}

/// A coordinate and its velocity mirrored at the wall it crossed.
#[inline(always)]
fn reflect(p: &mut f64, v: &mut f64, lo: f64, hi: f64) {
    if *p < lo {
        *p = 2.0 * lo - *p;
        *v = -*v;
    } else if *p > hi {
        *p = 2.0 * hi - *p;
        *v = -*v;
    }
}

/// A regular grid of cells.
#[derive(Debug, Clone, Copy)]
pub struct Grid {
    lo: V3,
    size: V3,
    n: [usize; 3],
    wrap: [bool; 3],
    dim: usize,
}

impl Grid {
    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.n[0] * self.n[1] * self.n[2]
    }

    fn coord(&self, p: V3) -> [usize; 3] {
        let mut c = [0usize; 3];
        for k in 0..self.dim {
            let x = ((p[k] - self.lo[k]) / self.size[k]).floor();
            c[k] = if x.is_finite() {
                (x.max(0.0) as usize).min(self.n[k] - 1)
            } else {
                0
            };
        }
        c
    }

    /// The cell holding a point (points outside are clamped to the edge).
    #[inline]
    pub fn cell(&self, p: V3) -> usize {
        let c = self.coord(p);
        (c[2] * self.n[1] + c[1]) * self.n[0] + c[0]
    }

    /// The distinct cells adjacent to `cell` (itself included), written to
    /// `out`; returns how many. In z-major order, each axis from −1 to +1.
    pub fn neighbors(&self, cell: usize, out: &mut [usize; 27]) -> usize {
        let c = [
            cell % self.n[0],
            (cell / self.n[0]) % self.n[1],
            cell / (self.n[0] * self.n[1]),
        ];
        let (xs, nx) = self.adjacent(0, c[0]);
        let (ys, ny) = self.adjacent(1, c[1]);
        let (zs, nz) = self.adjacent(2, c[2]);
        let mut m = 0;
        for &z in &zs[..nz] {
            for &y in &ys[..ny] {
                for &x in &xs[..nx] {
                    out[m] = (z * self.n[1] + y) * self.n[0] + x;
                    m += 1;
                }
            }
        }
        m
    }

    /// The distinct coordinates next to `c` on axis `k` (itself included):
    /// distinct per axis, so the cells they make are distinct.
    fn adjacent(&self, k: usize, c: usize) -> ([usize; 3], usize) {
        if k >= self.dim {
            return ([c, 0, 0], 1);
        }
        let n = self.n[k] as i64;
        let mut out = [0usize; 3];
        let mut m = 0;
        for d in -1i64..=1 {
            let x = c as i64 + d;
            let x = if x >= 0 && x < n {
                x as usize
            } else if self.wrap[k] {
                x.rem_euclid(n) as usize
            } else {
                continue;
            };
            if !out[..m].contains(&x) {
                out[m] = x;
                m += 1;
            }
        }
        (out, m)
    }
}
