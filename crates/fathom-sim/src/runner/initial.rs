//! The plant at t = 0: the linear plane state, or the nonlinear vehicle at its trimmed
//! operating point with the scene's initial values, moving through the water.

use fathom_model::Actuated;
use fathom_model::current::CurrentFrame;
use fathom_model::kinematics::EulerTrig;
use fathom_model::vehicles::VehicleVisitor;
use fathom_model::{BuiltIn, PerPlane, Plane, StateVector};
use nalgebra::Vector3;

use super::plant::{Disturbance, LinearSim, NonlinearSim, PlantSim};
use crate::environment::CurrentProcess;
use crate::plan::{Initial, Plan, Stepper};

/// The plant of a plan, at its initial state.
pub(crate) fn plant(plan: &Plan) -> Box<dyn PlantSim> {
    let stepper = plan.stepper;
    let disturbance = Disturbance(plan.disturbance);
    if let (Some(truth), Some(plane)) = (plan.truth, plan.linear) {
        return Box::new(LinearSim {
            plane,
            truth,
            x: linear_initial(&plan.initial, plane),
            disturbance,
            stepper,
            input_override: None,
        });
    }
    struct Nonlinear<'a>(&'a Plan, Stepper, Disturbance);
    impl VehicleVisitor for Nonlinear<'_> {
        type Output = Box<dyn PlantSim>;
        fn visit<V: BuiltIn>(self, v: &V) -> Self::Output {
            nonlinear(self.0, v.clone(), self.1, self.2)
        }
    }
    plan.vehicle.visit(Nonlinear(plan, stepper, disturbance))
}

/// The plane state `[v r psi]` or `[q theta z]` from the scene's initial values.
fn linear_initial(init: &Initial, plane: Plane) -> Vector3<f64> {
    match plane {
        Plane::Steering => Vector3::new(
            init.v.unwrap_or(0.0),
            init.r.unwrap_or(0.0),
            init.psi.unwrap_or(0.0),
        ),
        Plane::Diving => Vector3::new(
            init.q.unwrap_or(0.0),
            init.theta.unwrap_or(0.0),
            init.z.unwrap_or(0.0),
        ),
    }
}

fn nonlinear<V: BuiltIn>(
    plan: &Plan,
    vehicle: V,
    stepper: Stepper,
    disturbance: Disturbance,
) -> Box<dyn PlantSim> {
    let (x, u) = initial_state(&vehicle, plan);
    let currents = CurrentProcess::new(plan.current);
    let x = moving_with_current(x, &plan.initial, &currents);
    // M is positive definite for every vehicle the registry builds (its own checks).
    let m_inv = vehicle
        .mass_matrix()
        .try_inverse()
        .unwrap_or_else(nalgebra::Matrix6::zeros);
    Box::new(NonlinearSim {
        m_inv,
        vehicle,
        x,
        base: u,
        current: currents.at(0.0),
        currents,
        disturbance,
        stepper,
        overrides: Vec::new(),
        held: (PerPlane::default(), 0.0),
        waves: plan
            .waves
            .as_ref()
            .map(|w| super::waves::WaveLoads::new(w, plan.clock.h)),
    })
}

/// The operating point at the initial speed and depth, the propeller at the plant's
/// command, then every initial value the scene sets, by state name.
fn initial_state<V: Actuated>(vehicle: &V, plan: &Plan) -> (V::State, V::Command) {
    let init = &plan.initial;
    let n = plan.propeller_rpm;
    let (mut x, mut u) = vehicle.operating_point(
        init.u.unwrap_or(plan.speed),
        init.z.unwrap_or(0.0),
        plan.n_trim_rpm,
    );
    vehicle.set_thrust(&mut x, &mut u, n);
    if let Some(n0) = init.n_rpm {
        // The propeller state starts at n0; its command stays the plant's.
        let mut scratch = u;
        vehicle.set_thrust(&mut x, &mut scratch, n0);
    }
    let named = [
        ("v", init.v),
        ("w", init.w),
        ("p", init.p),
        ("q", init.q),
        ("r", init.r),
        ("x", init.x),
        ("y", init.y),
        ("z", init.z),
        ("phi", init.phi),
        ("theta", init.theta),
        ("psi", init.psi),
    ];
    for (name, value) in named {
        if let (Some(v), Some(i)) = (value, V::STATE_NAMES.iter().position(|n| *n == name)) {
            x.as_mut_slice()[i] = v;
        }
    }
    for (fin, value) in [
        (V::input_of(Plane::Steering), init.delta_r),
        (V::input_of(Plane::Diving), init.delta_s),
    ] {
        if let (Some(fin), Some(d)) = (fin, value) {
            // The fin state starts deflected; its command stays the operating point's.
            let mut scratch = u;
            vehicle.set_input(&mut x, &mut scratch, fin, d);
        }
    }
    (x, u)
}

/// The vehicle starts in its trimmed motion through the water: the velocity components the
/// scene does not set are the trim's plus the current's (MSS body form,
/// `fathom_model::Current::body`); those it sets are over the ground, as the state is.
fn moving_with_current<S: StateVector>(mut x: S, init: &Initial, currents: &CurrentProcess) -> S {
    let s = x.as_mut_slice();
    let trig = EulerTrig::new(s[9], s[10], s[11]);
    let (nu_c, _) = currents
        .at(0.0)
        .body(CurrentFrame::Mss, &trig, s[11], &Vector3::zeros());
    for (i, set) in [init.u, init.v, init.w].into_iter().enumerate() {
        if set.is_none() {
            s[i] += nu_c[i];
        }
    }
    x
}
