//! Trim the NPS AUV II at 1.2 m/s, linearize it, and compare the steering model from the
//! numerical Jacobian with the same model derived analytically from the coefficients, and
//! with the seed paper's eq. 14 (which simplifies some terms away).
//!
//! Run: `cargo run --release --example linearize`

use fathom::model::NpsAuv2;
use fathom::model::linearize::{linearize, trim};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let auv = NpsAuv2::default();
    let t = trim(&auv, 1.2, 10.0)?;
    println!(
        "trim at {} m/s: n = {:.4} rpm, theta = {:.2e} rad",
        t.speed, t.n_rpm, t.theta
    );

    let lin = linearize(&auv, &t)?;
    let jacobian = lin.steering();
    let analytic = auv.analytic_linearization(t.speed, t.n_rpm).steering();
    let paper = auv.paper_steering(t.speed, t.n_rpm);
    println!("steering A (Jacobian):\n{}", jacobian.a);
    println!("steering A (seed eq. 14):\n{}", paper.a);
    // The Jacobian and the analytic derivation agree to the finite-difference error.
    let worst = (&jacobian.a - &analytic.a).abs().max();
    println!("Jacobian vs analytic: largest difference {worst:.2e}");
    assert!(
        worst < 1e-6,
        "Jacobian and analytic model differ by {worst}"
    );
    // The paper's simplifications move the entries by about 2e-2 (docs/LINEARIZATION.md).
    let paper_gap = (&jacobian.a - &paper.a).abs().max();
    println!("Jacobian vs seed eq. 14: largest difference {paper_gap:.2e}");
    // Sway and yaw modes are stable; heading is a pure integrator.
    for (re, im) in jacobian.eigenvalues() {
        println!("eigenvalue {re:+.4} {im:+.4}i");
        assert!(re < 1e-9);
    }
    assert!(jacobian.is_controllable());
    Ok(())
}
