//! The envelope solve of the coupled constraints.

use super::*;

/// A ring of 6 rods, a chain of 4 with one frozen end, a star of 3 and a
/// ring of 4, random bond vectors: the factorised solve agrees with the
/// matrix it factors, wide rows included.
#[test]
fn the_envelope_solve_inverts_the_coupled_matrix() {
    let rod = |i, j| Rod {
        i,
        j,
        d2: 1.0,
        interaction: 0,
    };
    let mut rods: Vec<Rod> = (0..6).map(|k| rod(k, (k + 1) % 6)).collect();
    rods.extend((6..10).map(|k| rod(k, k + 1)));
    rods.extend((12..15).map(|k| rod(11, k)));
    rods.extend((15..19).map(|k| rod(k, 15 + (k - 14) % 4)));
    let mut c = RigidBonds::from_rods(rods);
    assert_eq!(
        c.wide.len(),
        3,
        "two ring closures and the star's third rod"
    );
    let n = 19;
    let mut w: Vec<f64> = (0..n).map(|p| 1.0 + 0.1 * p as f64).collect();
    w[10] = 0.0;
    c.select_live(&w, &[true]);
    let mut seed = 7u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    for d in &mut c.dir {
        *d = [rnd(), rnd(), rnd()];
    }
    let m = c.rods.len();
    // The dense matrix, from its definition.
    let mut a = vec![vec![0.0; m]; m];
    for k in 0..m {
        for l in 0..m {
            let (rk, rl) = (c.rods[k], c.rods[l]);
            let mut v = 0.0;
            for (p, sk) in [(rk.i, 1.0), (rk.j, -1.0)] {
                for (q, sl) in [(rl.i, 1.0), (rl.j, -1.0)] {
                    if p == q {
                        v += 2.0 * sk * sl * w[p as usize] * dot(c.dir[k], c.dir[l]);
                    }
                }
            }
            a[k][l] = v;
        }
    }
    let b: Vec<f64> = (0..m).map(|_| rnd()).collect();
    assert!(c.factor(&w));
    c.x.copy_from_slice(&b);
    c.substitute();
    for k in 0..m {
        let ax: f64 = (0..m).map(|l| a[k][l] * c.x[l]).sum();
        assert!((ax - b[k]).abs() < 1e-12, "row {k}: {ax} vs {}", b[k]);
    }
}
