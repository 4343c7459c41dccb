//! Each plane's controller, designed once from its scene spec on the nominal plane model;
//! every run starts from a copy of the design.

use fathom_control::{Controller, Measurement, Pid, PidGains, Plant, SlidingSurface, Smc, UdeSmc};
use fathom_model::{PerPlane, Plane};
use fathom_scene::{ControllerSpec, OpenLoopSpec, PidGainsSpec, PidSpec, Scene, SurfaceSpec};
use nalgebra::RowVector3;

use crate::SimError;

/// A fin schedule as a controller.
#[derive(Debug, Clone)]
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

/// A plane's controller as designed, in its initial state.
#[derive(Debug, Clone)]
enum Design {
    UdeSmc(UdeSmc),
    Smc(Smc),
    Pid(Pid),
    OpenLoop(OpenLoop),
}

/// A plane's controller as the plan designed it, and its sliding surface if it has one.
#[derive(Debug, Clone)]
pub struct PlaneDesign {
    design: Design,
    /// The sliding surface `S` (sliding-mode controllers).
    pub surface: Option<RowVector3<f64>>,
}

impl PlaneDesign {
    /// A fresh copy of the controller, for one run.
    pub(crate) fn controller(&self) -> Box<dyn Controller> {
        match &self.design {
            Design::UdeSmc(c) => Box::new(c.clone()),
            Design::Smc(c) => Box::new(c.clone()),
            Design::Pid(c) => Box::new(c.clone()),
            Design::OpenLoop(c) => Box::new(c.clone()),
        }
    }
}

/// Every controller of every set of `scene`, designed on the nominal models at the control
/// period (s); a design that cannot be made is an error at its key.
pub(super) fn design_all(
    scene: &Scene,
    nominal: &PerPlane<Plant>,
    period: f64,
) -> Result<Vec<PerPlane<Option<PlaneDesign>>>, SimError> {
    let mut all = Vec::with_capacity(scene.controllers.len());
    for (ci, set) in scene.controllers.iter().enumerate() {
        let mut designs = PerPlane::default();
        for plane in Plane::ALL {
            if let Some(spec) = set.plane(plane) {
                let key = format!("controller[{ci}].{plane}");
                designs[plane] = Some(design(&key, spec, &nominal[plane], period)?);
            }
        }
        all.push(designs);
    }
    Ok(all)
}

/// The sliding surface of a sliding-mode spec: given, or designed by LQR.
fn surface(key: &str, spec: SurfaceSpec, nominal: &Plant) -> Result<SlidingSurface, SimError> {
    match spec {
        SurfaceSpec::Given(s) => {
            SlidingSurface::new(s, nominal).map_err(|e| ctrl_err(&format!("{key}.surface"), e))
        }
        SurfaceSpec::Lqr(q) => {
            SlidingSurface::lqr(nominal, q).map_err(|e| ctrl_err(&format!("{key}.surface_lqr"), e))
        }
    }
}

/// PID gains: given, or designed by loop shaping on the nominal model the other
/// controllers are designed on.
fn pid_gains(spec: &PidSpec, nominal: &Plant) -> PidGains {
    match spec.gains {
        PidGainsSpec::Tuned(t) => fathom_control::pid::tune(
            nominal,
            t.crossover,
            t.phase_margin_deg,
            t.integral_ratio,
            spec.derivative_filter,
        ),
        PidGainsSpec::Given { kp, ki, kd } => PidGains {
            kp,
            ki,
            kd,
            derivative_filter: spec.derivative_filter,
        },
    }
}

/// Design the controller of `spec` (scene key `key`) at the control period (s).
fn design(
    key: &str,
    spec: &ControllerSpec,
    nominal: &Plant,
    period: f64,
) -> Result<PlaneDesign, SimError> {
    let (design, surface) = match spec {
        ControllerSpec::UdeSmc(c) => {
            let s = surface(key, c.surface, nominal)?;
            let ude = UdeSmc::new(*nominal, s, c.k, c.tau, period)
                .map_err(|e| ctrl_err(key, e))?
                .with_paper_form(c.paper_form);
            (Design::UdeSmc(ude), Some(s.s))
        }
        ControllerSpec::Smc(c) => {
            let s = surface(key, c.surface, nominal)?;
            let smc = Smc::new(*nominal, s, c.k, c.rho, c.boundary_layer)
                .map_err(|e| ctrl_err(key, e))?
                .with_paper_form(c.paper_form);
            (Design::Smc(smc), Some(s.s))
        }
        ControllerSpec::Pid(c) => {
            let pid = Pid::new(pid_gains(c, nominal), period).map_err(|e| ctrl_err(key, e))?;
            (Design::Pid(pid), None)
        }
        ControllerSpec::OpenLoop(c) => (Design::OpenLoop(OpenLoop(c.clone())), None),
    };
    Ok(PlaneDesign { design, surface })
}
