//! Thrust allocation as MSS does it (`GNC/allocPseudoinverse.m`, `LIBRARY/modeling/
//! thrConfig.m`, `LIBRARY/numericalMethods/invQR.m`; Fossen 2021, Sec. 11.2.2): the
//! weighted least-norm commands `u` that give a generalized force `tau = T K u`.

use nalgebra::{DMatrix, DVector};

/// A thruster of a surface vessel's 3-DOF configuration (MSS `thrConfig.m`), at `(l_x,
/// l_y)` (m) from the CO.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Thruster3 {
    /// A main propeller along x (MSS 'M').
    Main,
    /// A tunnel thruster along y (MSS 'T').
    Tunnel,
    /// An azimuth thruster at this angle (rad) from x.
    Azimuth(f64),
}

/// The 3 x r configuration matrix of `thrusters` at their positions `(l_x, l_y)`: columns
/// `[1, 0, -l_y]` (main), `[0, 1, l_x]` (tunnel), `[cos a, sin a, l_x sin a - l_y cos a]`
/// (azimuth a), for `tau = [X, Y, N]` (MSS `thrConfig.m`).
pub fn thruster_config(thrusters: &[(Thruster3, f64, f64)]) -> DMatrix<f64> {
    let mut t = DMatrix::zeros(3, thrusters.len());
    for (j, &(kind, l_x, l_y)) in thrusters.iter().enumerate() {
        let col = match kind {
            Thruster3::Main => [1.0, 0.0, -l_y],
            Thruster3::Tunnel => [0.0, 1.0, l_x],
            Thruster3::Azimuth(a) => [a.cos(), a.sin(), l_x * a.sin() - l_y * a.cos()],
        };
        t.set_column(j, &DVector::from_column_slice(&col));
    }
    t
}

/// Why an allocation cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AllocationError {
    /// The sizes of `k`, `t`, `w` and `tau` do not fit together.
    #[error("sizes: T is {rows} x {cols}, K has {k}, W has {w} and tau {tau} entries")]
    Sizes {
        /// Rows of T (the degrees of freedom).
        rows: usize,
        /// Columns of T (the thrusters).
        cols: usize,
        /// Entries of K's diagonal.
        k: usize,
        /// Entries of W's diagonal.
        w: usize,
        /// Entries of tau.
        tau: usize,
    },
    /// A zero gain or weight (MSS: `det(K) == 0`, `det(W) == 0`).
    #[error("the {what} of thruster {index} is 0: K and W must be invertible diagonals")]
    ZeroDiagonal {
        /// `force coefficient` or `weight`.
        what: &'static str,
        /// The thruster (1-based).
        index: usize,
    },
    /// `T W^-1 T'` is rank deficient: the thrusters cannot produce every direction of
    /// `tau` (MSS `invQR`: "near-singular").
    #[error("T W^-1 T' has rank {rank} < {n}: the thrusters cannot produce every direction of tau")]
    RankDeficient {
        /// Its numerical rank.
        rank: usize,
        /// The degrees of freedom.
        n: usize,
    },
}

/// `u = K^-1 W^-1 T' (T W^-1 T')^-1 tau`: the commands of least weighted norm `u' W u`
/// that give `tau = T K u`, for the force coefficients `k` and weights `w` of the `r`
/// thrusters (the diagonals of MSS's `K` and `W`) and the `n x r` configuration `t` (MSS
/// `allocPseudoinverse.m`). The inverse is by QR with column pivoting, as MSS's `invQR`;
/// the rank is Octave's (`sigma > max(n, r) eps sigma_max`).
pub fn pseudoinverse(
    k: &[f64],
    t: &DMatrix<f64>,
    w: &[f64],
    tau: &DVector<f64>,
) -> Result<DVector<f64>, AllocationError> {
    let (n, r) = t.shape();
    if k.len() != r || w.len() != r || tau.len() != n {
        return Err(AllocationError::Sizes {
            rows: n,
            cols: r,
            k: k.len(),
            w: w.len(),
            tau: tau.len(),
        });
    }
    for (what, d) in [("force coefficient", k), ("weight", w)] {
        if let Some(i) = d.iter().position(|v| *v == 0.0) {
            return Err(AllocationError::ZeroDiagonal { what, index: i + 1 });
        }
    }
    let w_inv = DVector::from_iterator(r, w.iter().map(|v| 1.0 / v));
    let k_inv = DVector::from_iterator(r, k.iter().map(|v| 1.0 / v));
    // T W^-1 T' (n x n).
    let t_winv = DMatrix::from_fn(n, r, |i, j| t[(i, j)] * w_inv[j]);
    let a = &t_winv * t.transpose();
    let sv = a.singular_values();
    let tol = n as f64 * f64::EPSILON * sv.max();
    let rank = sv.iter().filter(|s| **s > tol).count();
    if rank < n {
        return Err(AllocationError::RankDeficient { rank, n });
    }
    let a_inv = a
        .col_piv_qr()
        .try_inverse()
        .ok_or(AllocationError::RankDeficient { rank, n })?;
    // K^-1 W^-1 T' A^-1 tau, left to right as MSS evaluates it (the diagonals scale rows).
    let left = DMatrix::from_fn(r, n, |i, j| k_inv[i] * w_inv[i] * t[(j, i)]);
    Ok(left * a_inv * tau)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rank_deficient_configuration_is_refused() {
        // Two main propellers on the centre line: no sway, no yaw.
        let t = thruster_config(&[(Thruster3::Main, -1.0, 0.0), (Thruster3::Main, -2.0, 0.0)]);
        let tau = DVector::from_column_slice(&[1.0, 0.0, 0.0]);
        assert!(matches!(
            pseudoinverse(&[1.0, 1.0], &t, &[1.0, 1.0], &tau),
            Err(AllocationError::RankDeficient { rank: 1, n: 3 })
        ));
        assert!(matches!(
            pseudoinverse(&[1.0, 0.0], &t, &[1.0, 1.0], &tau),
            Err(AllocationError::ZeroDiagonal { index: 2, .. })
        ));
    }
}
