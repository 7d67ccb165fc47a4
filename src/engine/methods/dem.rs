//! DEM contacts: a linear spring and dashpot along the line of centres and
//! a regularised Coulomb friction across it, between spheres (disks in 2-D)
//! of the particles' radii. Friction acts at the contact point: it reads
//! the surfaces' relative velocity, v_ij − (R_i ω_i + R_j ω_j) × n, and
//! turns both particles, τ = −R n × F_t each.

use super::super::geometry::Geometry;
use super::super::neighbors::NeighborList;
use super::super::state::State;
use super::{rows, Context, Kernel};
use crate::model::BoundMethod;
use crate::potentials::methods::Dem;
use crate::potentials::vector::V3;

/// A DEM contact kernel ready to evaluate.
#[derive(Debug, Clone)]
pub struct DemTerm {
    /// Normal stiffness, N/m.
    kn: f64,
    /// γ_n / √(m* k_n) = 2 (−ln e) / √(π² + ln² e), dimensionless.
    damping: f64,
    /// Coulomb coefficient.
    friction: f64,
    /// Rolling resistance μ_r.
    rolling: f64,
    /// Force and torque on each particle (scratch), N and N·m.
    out: Vec<(V3, V3)>,
}

/// The dashpot factor that gives restitution `e` to a linear contact:
/// the damped oscillator x'' + 2ζω x' + ω² x = 0 leaves after half a period
/// with speed ratio exp(−πζ/√(1 − ζ²)) = e.
pub fn damping_for(e: f64) -> f64 {
    let l = -e.ln();
    2.0 * l / (std::f64::consts::PI.powi(2) + l * l).sqrt()
}

impl Kernel for DemTerm {
    type Decl = Dem;

    fn new(d: Dem, _: &BoundMethod, cx: &Context) -> DemTerm {
        DemTerm {
            kn: d.kn,
            damping: damping_for(d.restitution),
            friction: d.friction,
            rolling: d.rolling,
            out: vec![([0.0; 3], [0.0; 3]); cx.n],
        }
    }

    fn apply(&mut self, bit: u16, state: &mut State, nl: &NeighborList, geom: &Geometry) {
        let State {
            pos,
            vel,
            mass,
            frozen,
            radius,
            omega,
            ..
        } = &*state;
        let (kn, damping, mu, mu_r) = (self.kn, self.damping, self.friction, self.rolling);
        let spin = |i: usize| omega.get(i).copied().unwrap_or([0.0; 3]);
        rows(&mut self.out, |i, (f, tq)| {
            *f = [0.0; 3];
            *tq = [0.0; 3];
            if frozen[i] {
                return;
            }
            let (xi, vi, ri, mi, wi) = (pos[i], vel[i], radius[i], mass[i], spin(i));
            for nb in nl.row(i) {
                if nb.kernels & bit == 0 {
                    continue;
                }
                let j = nb.j as usize;
                let d = geom.delta(xi, pos[j]);
                let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                let reach = ri + radius[j];
                if r2 >= reach * reach || r2 == 0.0 {
                    continue;
                }
                let r = r2.sqrt();
                let n = [d[0] / r, d[1] / r, d[2] / r];
                let vj = vel[j];
                let v = [vi[0] - vj[0], vi[1] - vj[1], vi[2] - vj[2]];
                let vn = v[0] * n[0] + v[1] * n[1] + v[2] * n[2];
                // A wall (frozen) partner is infinitely heavy.
                let m = if frozen[j] {
                    mi
                } else {
                    mi * mass[j] / (mi + mass[j])
                };
                let gamma = damping * (m * kn).sqrt();
                let fnorm = kn * (reach - r) - gamma * vn;
                let mut fc = [fnorm * n[0], fnorm * n[1], fnorm * n[2]];
                if mu > 0.0 {
                    // Relative velocity of the two surfaces at the contact.
                    let wj = spin(j);
                    let w = [
                        ri * wi[0] + radius[j] * wj[0],
                        ri * wi[1] + radius[j] * wj[1],
                        ri * wi[2] + radius[j] * wj[2],
                    ];
                    let wxn = cross(w, n);
                    let vt = [
                        v[0] - vn * n[0] - wxn[0],
                        v[1] - vn * n[1] - wxn[1],
                        v[2] - vn * n[2] - wxn[2],
                    ];
                    let s = (vt[0] * vt[0] + vt[1] * vt[1] + vt[2] * vt[2]).sqrt();
                    if s > 0.0 {
                        let ft = (gamma * s).min(mu * fnorm.abs());
                        let t = [-ft * vt[0] / s, -ft * vt[1] / s, -ft * vt[2] / s];
                        let nxt = cross(n, t);
                        for c in 0..3 {
                            fc[c] += t[c];
                            tq[c] -= ri * nxt[c];
                        }
                    }
                }
                if mu_r > 0.0 {
                    // Against the relative rotation, at most μ_r R* |F_n|;
                    // below that, viscous, so that it stops a rotation
                    // without reversing it.
                    let wj = spin(j);
                    let w = [wi[0] - wj[0], wi[1] - wj[1], wi[2] - wj[2]];
                    let s = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
                    if s > 0.0 {
                        let r_eff = ri * radius[j] / (ri + radius[j]);
                        let m_r = (gamma * r_eff * r_eff * s).min(mu_r * r_eff * fnorm.abs());
                        for c in 0..3 {
                            tq[c] -= m_r * w[c] / s;
                        }
                    }
                }
                for c in 0..3 {
                    f[c] += fc[c];
                }
            }
        });
        let State { force, torque, .. } = state;
        for (i, (f, t)) in self.out.iter().enumerate() {
            for c in 0..3 {
                force[i][c] += f[c];
            }
            if let Some(tq) = torque.get_mut(i) {
                for c in 0..3 {
                    tq[c] += t[c];
                }
            }
        }
    }
}

#[inline]
fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[cfg(test)]
mod tests {
    use super::damping_for;

    /// The analytic restitution of a linear spring–dashpot, by integrating
    /// the oscillator finely.
    #[test]
    fn damping_gives_the_restitution() {
        for e in [0.3, 0.6, 0.9, 0.99] {
            let z = damping_for(e) / 2.0; // damping ratio ζ (ω = 1)
            let (mut x, mut v) = (0.0f64, -1.0f64); // overlap is −x
            let dt = 1e-6;
            loop {
                let a = -x - 2.0 * z * v;
                v += dt * a;
                x += dt * v;
                if x >= 0.0 {
                    break;
                }
            }
            assert!((v - e).abs() < 1e-4, "e {e}: rebound {v}");
        }
    }
}
