//! The thrust allocation against MSS (`tests/reference/alloc_pseudoinverse_latest.csv`: 50
//! random configurations, 3 and 6 DOF, 3 to 8 thrusters, weighted and not): the commands
//! agree within the conditioning of `T W^-1 T'`, and `thrConfig`'s matrices are exact.

use fathom_model::allocation::{Thruster3, pseudoinverse, thruster_config};
use nalgebra::{DMatrix, DVector};

use crate::Table;

#[test]
fn the_pseudoinverse_allocation_equals_mss() {
    let t = Table::read("alloc_pseudoinverse_latest.csv");
    let mut worst: f64 = 0.0;
    for row in &t.rows {
        let v = |name: &str| row[t.col(name)];
        let (n, r) = (v("n") as usize, v("r") as usize);
        let config = DMatrix::from_fn(n, r, |i, j| v(&format!("T_{}_{}", i + 1, j + 1)));
        let k: Vec<f64> = (1..=r).map(|j| v(&format!("k_{j}"))).collect();
        let w: Vec<f64> = (1..=r).map(|j| v(&format!("w_{j}"))).collect();
        let tau = DVector::from_fn(n, |i, _| v(&format!("tau_{}", i + 1)));
        let u = pseudoinverse(&k, &config, &w, &tau).expect("an allocation");
        let want = DVector::from_fn(r, |j, _| v(&format!("u_{}", j + 1)));
        // A different solver agrees within about cond 1e-16 (the shared README).
        let scale = want.amax();
        let err = (&u - &want).amax() / scale;
        let allowed = 10.0 * v("cond_TWT") * f64::EPSILON;
        assert!(err <= allowed, "case {}: {err:e} > {allowed:e}", v("case"));
        worst = worst.max(err / (v("cond_TWT") * f64::EPSILON));
        // thrConfig: the 3-DOF cases' matrices, bit for bit.
        if n == 3 && v("type_1") > 0.0 {
            let thrusters: Vec<_> = (1..=r)
                .map(|j| {
                    let kind = match v(&format!("type_{j}")) as u8 {
                        1 => Thruster3::Main,
                        2 => Thruster3::Tunnel,
                        _ => Thruster3::Azimuth(v(&format!("alpha_{j}"))),
                    };
                    (kind, v(&format!("lx_{j}")), v(&format!("ly_{j}")))
                })
                .collect();
            let mine = thruster_config(&thrusters);
            assert!(
                mine.iter()
                    .zip(config.iter())
                    .all(|(a, b)| a.to_bits() == b.to_bits()),
                "case {}: thrConfig {mine} vs {config}",
                v("case")
            );
        }
    }
    assert!(worst <= 10.0, "worst error {worst} x cond eps");
}
