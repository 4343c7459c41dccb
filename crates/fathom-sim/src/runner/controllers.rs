//! A plane's controller, designed from its scene spec on the nominal plane model.

use fathom_control::{Controller, Measurement, Pid, PidGains, Plant, SlidingSurface, Smc, UdeSmc};
use fathom_scene::{ControllerSpec, OpenLoopSpec, PidSpec};
use nalgebra::RowVector3;

use crate::SimError;

/// A fin schedule as a controller.
struct OpenLoop(OpenLoopSpec);

impl Controller for OpenLoop {
    fn command(&mut self, m: &Measurement) -> f64 {
        self.0.schedule(m.t)
    }
    fn applied(&mut self, _m: &Measurement, _u: f64) {}
}

fn ctrl_err(key: &str, e: fathom_control::ControlError) -> SimError {
    SimError::Control {
        key: key.to_owned(),
        source: e,
    }
}

/// A controller and its sliding surface, if it has one.
pub(crate) type Built = (Box<dyn Controller>, Option<RowVector3<f64>>);

/// The sliding surface of a sliding-mode spec: given, or designed by LQR (the scene
/// guarantees one of the two).
fn surface(
    key: &str,
    given: Option<[f64; 3]>,
    lqr: Option<[f64; 3]>,
    nominal: &Plant,
) -> Result<SlidingSurface, SimError> {
    match (given, lqr) {
        (Some(s), _) => {
            SlidingSurface::new(s, nominal).map_err(|e| ctrl_err(&format!("{key}.surface"), e))
        }
        (None, Some(q)) => {
            SlidingSurface::lqr(nominal, q).map_err(|e| ctrl_err(&format!("{key}.surface_lqr"), e))
        }
        (None, None) => Err(SimError::Scene {
            key: format!("{key}.kind"),
            message: "needs surface or surface_lqr".into(),
        }),
    }
}

/// PID gains: given, or designed by loop shaping on the nominal model the other
/// controllers are designed on.
fn pid_gains(spec: &PidSpec, nominal: &Plant) -> PidGains {
    match spec.tune {
        Some(t) => fathom_control::pid::tune(
            nominal,
            t.crossover,
            t.phase_margin_deg,
            t.integral_ratio,
            spec.derivative_filter,
        ),
        None => PidGains {
            kp: spec.kp.unwrap_or(0.0),
            ki: spec.ki.unwrap_or(0.0),
            kd: spec.kd.unwrap_or(0.0),
            derivative_filter: spec.derivative_filter,
        },
    }
}

/// Build the controller of `spec` (scene key `key`) at the control period (s).
pub(crate) fn build(
    key: &str,
    spec: &ControllerSpec,
    nominal: &Plant,
    period: f64,
) -> Result<Built, SimError> {
    Ok(match spec {
        ControllerSpec::UdeSmc(c) => {
            let s = surface(key, c.surface, c.surface_lqr, nominal)?;
            let ude = UdeSmc::new(*nominal, s, c.k, c.tau, period)
                .map_err(|e| ctrl_err(key, e))?
                .with_paper_form(c.paper_form);
            (Box::new(ude), Some(s.s))
        }
        ControllerSpec::Smc(c) => {
            let s = surface(key, c.surface, c.surface_lqr, nominal)?;
            let smc = Smc::new(*nominal, s, c.k, c.rho, c.boundary_layer)
                .map_err(|e| ctrl_err(key, e))?
                .with_paper_form(c.paper_form);
            (Box::new(smc), Some(s.s))
        }
        ControllerSpec::Pid(c) => {
            let pid = Pid::new(pid_gains(c, nominal), period).map_err(|e| ctrl_err(key, e))?;
            (Box::new(pid), None)
        }
        ControllerSpec::OpenLoop(c) => (Box::new(OpenLoop(c.clone())), None),
    })
}
