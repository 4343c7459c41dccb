//! Station keeping (dynamic positioning): a PID per degree of freedom on the position and
//! heading error, the body wrench it gives turned into thruster commands by the vehicle's
//! allocation.

use crate::plan::Station;

use crate::metrics::StationAccumulator;
use crate::recorder::VehicleSample;

/// The station-keeping loop of a controller set.
pub(crate) struct StationLoop {
    spec: Station,
    period: f64,
    integral: [f64; 6],
    pub acc: StationAccumulator,
    /// The wrench commanded at the last control instant and what the allocation could not
    /// give of it.
    pub latest: crate::recorder::AllocationSample,
}

/// `a` wrapped into `(-pi, pi]`.
fn wrap(a: f64) -> f64 {
    let w = a.rem_euclid(std::f64::consts::TAU);
    if w > std::f64::consts::PI {
        w - std::f64::consts::TAU
    } else {
        w
    }
}

impl StationLoop {
    pub fn new(spec: &Station, period: f64, settle: f64) -> Self {
        Self {
            spec: spec.clone(),
            period,
            integral: [0.0; 6],
            acc: StationAccumulator::new(settle),
            latest: crate::recorder::AllocationSample::default(),
        }
    }

    /// The allocation's answer to the wrench `tau` of this control instant: `unmet`, the
    /// part it could not give.
    pub fn allocated(&mut self, tau: [f64; 6], unmet: [f64; 6]) {
        self.acc.add_unmet(&tau, &unmet, self.period);
        self.latest = crate::recorder::AllocationSample { wrench: tau, unmet };
    }

    /// The body wrench `[X Y Z K M N]` at the control instant `t` for the vehicle `v`.
    ///
    /// # Model
    /// Errors in the body axes: `[e_x e_y] = R(psi)^T ([x y] - [x_d y_d])`,
    /// `e_z = z - z_d`, `e_phi = phi`, `e_theta = theta` (level), `e_psi = wrap(psi - psi_d)`;
    /// per DOF `tau_i = -(k_p e_i + k_i int e_i + k_d nu_i)`, `nu = [u v w p q r]`
    /// (\[Fossen2021\] Sec. 15.3, PID dynamic positioning; the attitude held level because
    /// a small BG cannot hold it against the Munk moments of a fast station recovery).
    pub fn wrench(&mut self, t: f64, v: &VehicleSample) -> [f64; 6] {
        let [x_d, y_d, z_d] = self.spec.position;
        let (dx, dy) = (v.eta[0] - x_d, v.eta[1] - y_d);
        let (s, c) = v.eta[5].sin_cos();
        let e = [
            c * dx + s * dy,
            -s * dx + c * dy,
            v.eta[2] - z_d,
            wrap(v.eta[3]),
            v.eta[4],
            wrap(v.eta[5] - self.spec.heading),
        ];
        self.acc.add(t, dx.hypot(dy), e[2], e[5]);
        let mut tau = [0.0; 6];
        for i in 0..6 {
            self.integral[i] += e[i] * self.period;
            tau[i] = -(self.spec.kp[i] * e[i]
                + self.spec.ki[i] * self.integral[i]
                + self.spec.kd[i] * v.nu[i]);
        }
        tau
    }
}
