//! Tests of fathom-control: the Riccati solver on known solutions and on its residual, the
//! LQR sliding surface, the UDE against eq. 39, saturation, and the paper's gain sets on
//! the NPS AUV II linear models at 1.2 m/s.

#![allow(missing_docs, reason = "tests")]

mod controllers;
mod guidance;
mod riccati;

use fathom_control::Plant;
use nalgebra::{Matrix3, Vector3};

/// The Jacobian steering model of the NPS AUV II at 1.2 m/s (`fathom linearize`).
pub fn steering() -> Plant {
    Plant {
        a: Matrix3::new(
            -0.178994, -0.413134, 0.0, -0.0368364, -0.381428, 0.0, 0.0, 1.0, 0.0,
        ),
        b: Vector3::new(0.0549337, -0.0671753, 0.0),
        c: Vector3::new(0.0, 0.0, 1.0),
    }
}

/// The seed paper's eq. 19 diving model at 1.2 m/s.
pub fn diving() -> Plant {
    Plant {
        a: Matrix3::new(-0.659666, -0.065119, 0.0, 1.0, 0.0, 0.0, 0.0, -1.2, 0.0),
        b: Vector3::new(-0.0900543, 0.0, 0.0),
        c: Vector3::new(0.0, 0.0, 1.0),
    }
}
