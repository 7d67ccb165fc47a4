//! An agent's track: the centroid of its particles at each control step,
//! which a policy acting through the agent's copy of an `each` network
//! records for the paths figure.

/// Where the particles are, for an agent's track.
#[derive(Debug, Clone, Copy)]
pub(super) struct Where<'a> {
    /// Positions, m.
    pub pos: &'a [[f64; 3]],
    /// Length of each periodic axis, m (0: not periodic).
    pub period: [f64; 3],
    /// Space dimension.
    pub dim: usize,
}

/// The centroid of `members`, each taken as the minimum image of the
/// first across periodic axes (an agent smaller than half the box).
pub(super) fn centroid(members: &[u32], at: Where) -> [f64; 3] {
    let first = at.pos[members[0] as usize];
    let mut sum = [0.0; 3];
    for &i in members {
        let p = at.pos[i as usize];
        for c in 0..3 {
            let mut d = p[c] - first[c];
            let l = at.period[c];
            if l > 0.0 {
                d -= l * (d / l).round();
            }
            sum[c] += d;
        }
    }
    let n = members.len() as f64;
    [
        first[0] + sum[0] / n,
        first[1] + sum[1] / n,
        first[2] + sum[2] / n,
    ]
}
