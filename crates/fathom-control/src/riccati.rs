//! The continuous-time algebraic Riccati equation.

use nalgebra::{DMatrix, DVector};

use crate::ControlError;

/// The stabilizing solution P of `A^T P + P A - P B R^-1 B^T P + Q = 0`.
///
/// # Method
/// The matrix sign function of the Hamiltonian `H = [A, -B R^-1 B^T; -Q, -A^T]` by the
/// scaled Newton iteration `Z <- (c Z + (c Z)^-1)/2`, `c = |det Z|^(-1/2n)`, then P from
/// `[W12; W22 + I] P = -[W11 + I; W21]` in the least-squares sense (Roberts 1971; Gardiner
/// and Laub 1986). P is symmetrised, and the residual is checked: a solution whose relative
/// residual exceeds 1e-9 is refused.
pub fn care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<DMatrix<f64>, ControlError> {
    let n = a.nrows();
    let r_inv = r
        .clone()
        .try_inverse()
        .ok_or(ControlError::NoRiccatiSolution {
            reason: "R is singular",
        })?;
    let g = b * &r_inv * b.transpose();
    let mut h = DMatrix::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(a);
    h.view_mut((0, n), (n, n)).copy_from(&(-&g));
    h.view_mut((n, 0), (n, n)).copy_from(&(-q));
    h.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
    let z = matrix_sign(h)?;
    let p = riccati_from_sign(&z)?;
    let mut p = 0.5 * (&p + p.transpose());
    let residual = |p: &DMatrix<f64>| {
        let res = a.transpose() * p + p * a - p * &g * p + q;
        let scale = (a.transpose() * p).abs().max() + q.abs().max();
        res.abs().max() / scale.max(1e-300)
    };
    // A nearly uncontrollable pair leaves the sign iteration's P inaccurate: Newton
    // (Kleinman) steps refine it; well-conditioned solutions are left as they are.
    if residual(&p) > 1e-12 {
        p = kleinman(a, &g, q, p, &residual);
    }
    let stabilizing = (a - &g * &p)
        .complex_eigenvalues()
        .iter()
        .all(|e| e.re < 0.0);
    // Accepted at 1e-10, a decade inside the 1e-9 this solver promises: the rounding of
    // `P G P` against a caller's `P B B^T P` moves a large P's residual across the promise
    // (the property test found such a pair, kept in proptest-regressions/riccati.txt).
    if !p.iter().all(|v| v.is_finite()) || residual(&p) > 1e-10 || !stabilizing {
        return Err(ControlError::NoRiccatiSolution {
            reason: "residual too large",
        });
    }
    Ok(p)
}

/// The matrix sign function of the Hamiltonian `h` (2n x 2n) by the scaled Newton iteration
/// `Z <- (c Z + (c Z)^-1)/2`, `c = |det Z|^(-1/2n)` (Roberts 1971).
fn matrix_sign(h: DMatrix<f64>) -> Result<DMatrix<f64>, ControlError> {
    let n = h.nrows() / 2;
    let mut z = h;
    let mut converged = false;
    for _ in 0..200 {
        let det = z.determinant();
        let c = det.abs().powf(-1.0 / (2.0 * n as f64));
        if !(c.is_finite() && c > 0.0) {
            return Err(ControlError::NoRiccatiSolution {
                reason: "the Hamiltonian is singular (an eigenvalue on the imaginary axis)",
            });
        }
        let zi = (&z * c)
            .try_inverse()
            .ok_or(ControlError::NoRiccatiSolution {
                reason: "sign iteration broke down",
            })?;
        let z_new = 0.5 * (&z * c + zi);
        let change = (&z_new - &z).abs().max();
        z = z_new;
        if change <= 1e-14 * z.abs().max().max(1.0) {
            converged = true;
            break;
        }
    }
    if !converged {
        return Err(ControlError::NoRiccatiSolution {
            reason: "sign iteration did not converge",
        });
    }
    Ok(z)
}

/// P from the sign `z = [W11, W12; W21, W22]` of the Hamiltonian: the least-squares solution
/// of `[W12; W22 + I] P = -[W11 + I; W21]` (Gardiner and Laub 1986).
fn riccati_from_sign(z: &DMatrix<f64>) -> Result<DMatrix<f64>, ControlError> {
    let n = z.nrows() / 2;
    let w11 = z.view((0, 0), (n, n)).clone_owned();
    let w12 = z.view((0, n), (n, n)).clone_owned();
    let w21 = z.view((n, 0), (n, n)).clone_owned();
    let w22 = z.view((n, n), (n, n)).clone_owned();
    let eye = DMatrix::<f64>::identity(n, n);
    let mut lhs = DMatrix::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n)).copy_from(&w12);
    lhs.view_mut((n, 0), (n, n)).copy_from(&(w22 + &eye));
    let mut rhs = DMatrix::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n)).copy_from(&(-(w11 + &eye)));
    rhs.view_mut((n, 0), (n, n)).copy_from(&(-w21));
    lhs.svd(true, true)
        .solve(&rhs, 1e-14)
        .map_err(|_| ControlError::NoRiccatiSolution {
            reason: "least-squares solve failed",
        })
}

/// Newton's method on the Riccati equation (Kleinman 1968): from a stabilizing `p`, each
/// step solves the Lyapunov equation `A_k^T P + P A_k = -(Q + P_k G P_k)`,
/// `A_k = A - G P_k`, by its Kronecker form (the systems here are small). Stops when the
/// relative residual no longer falls; returns the best iterate.
fn kleinman(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    mut p: DMatrix<f64>,
    residual: &dyn Fn(&DMatrix<f64>) -> f64,
) -> DMatrix<f64> {
    let n = a.nrows();
    let eye = DMatrix::<f64>::identity(n, n);
    let mut best = residual(&p);
    for _ in 0..20 {
        let acl_t = (a - g * &p).transpose();
        let kron = eye.kronecker(&acl_t) + acl_t.kronecker(&eye);
        let rhs = -(q + &p * g * &p);
        let Some(x) = kron.lu().solve(&DVector::from_column_slice(rhs.as_slice())) else {
            break;
        };
        let next = DMatrix::from_column_slice(n, n, x.as_slice());
        let next = 0.5 * (&next + next.transpose());
        let r = residual(&next);
        if r.is_nan() || r >= best {
            break;
        }
        best = r;
        p = next;
    }
    p
}
