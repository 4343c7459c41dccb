//! The smallest signed angle, as MSS computes it (`LIBRARY/kinematics/ssa.m`), on Octave's
//! `mod`, whose rule a port must follow to agree at odd multiples of pi.

use std::f64::consts::PI;

/// Octave's `mod(x, y)` (liboctave `octave::math::mod`): `x - y floor(x / y)`, except that
/// a quotient within one machine epsilon (relative) of a whole number gives exactly 0 when
/// `y` is not itself whole, and the result takes the sign of `y`. `mod(x, 0) = x`.
#[allow(clippy::float_cmp, reason = "Octave's rule compares exactly")]
pub fn octave_mod(x: f64, y: f64) -> f64 {
    if y == 0.0 {
        return x;
    }
    // Octave's x_nint rounds half up: floor(q + 0.5).
    let nint = |v: f64| (v + 0.5).floor();
    let q = x / y;
    let r = if nint(y) != y && ((q - nint(q)) / nint(q)).abs() < f64::EPSILON {
        0.0
    } else {
        x - y * q.floor()
    };
    if x != y { r.copysign(y) } else { r }
}

/// The smallest signed angle of `a` (rad), in `[-pi, pi)`: `mod(a + pi, 2 pi) - pi` (MSS
/// `ssa.m`).
pub fn ssa(a: f64) -> f64 {
    octave_mod(a + PI, 2.0 * PI) - PI
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ssa_maps_into_minus_pi_to_pi() {
        for (a, want) in [
            (0.0, 0.0),
            (1.0, 1.0),
            (-1.0, -1.0),
            (3.0 * PI / 2.0, -PI / 2.0),
            (-3.0 * PI / 2.0, PI / 2.0),
            (7.0, 7.0 - 2.0 * PI),
        ] {
            assert!((ssa(a) - want).abs() < 1e-12, "ssa({a}) = {}", ssa(a));
        }
    }

    /// At an odd multiple of pi Octave's rule gives -pi (the quotient is whole to within
    /// an epsilon), where the naive `x - y floor(x / y)` can give +pi.
    #[test]
    fn an_odd_multiple_of_pi_is_minus_pi_as_octave_gives_it() {
        for k in [-5.0, -3.0, -1.0, 1.0, 3.0, 5.0] {
            let a = k * PI;
            assert_eq!(ssa(a).to_bits(), (-PI).to_bits(), "ssa({k} pi)");
        }
        // The remainder takes the divisor's sign, and mod(x, 0) is x.
        assert_eq!(octave_mod(-1.0, 3.0).to_bits(), 2f64.to_bits());
        assert_eq!(octave_mod(1.0, -3.0).to_bits(), (-2f64).to_bits());
        assert_eq!(octave_mod(5.0, 0.0).to_bits(), 5f64.to_bits());
    }
}
