//! The plant side of a run: a linear plane model or the nonlinear vehicle, integrated over
//! each step with the scene's integrator and the commands held (zero-order hold).

use fathom_control::Plant;
use fathom_model::BuiltIn;
use fathom_model::vehicles::MAX_ACTUATORS;
use fathom_model::{Current, ModelError, PerPlane, Plane, StateVector};
use nalgebra::Vector3;

use crate::environment::CurrentProcess;
use crate::plan::Stepper;
use crate::recorder::VehicleSample;

/// The matched disturbance `d(t) = a sin(omega t)` added to every fin input (seed eq. 56,
/// Assumption 1); zero when the scene has none.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Disturbance(pub Option<(f64, f64)>);

impl Disturbance {
    fn at(&self, t: f64) -> f64 {
        self.0.map_or(0.0, |(a, w)| a * (w * t).sin())
    }
}

/// A wrench that depends on the state, added to `tau` (the contact response).
pub(crate) trait Push {
    /// The body wrench `[X Y Z K M N]` at the state `x`.
    fn wrench(&self, x: &[f64]) -> [f64; 6];
    /// After each (sub)step, the new state: what the wrench remembers between steps.
    fn settle(&mut self, x: &[f64]);
}

impl Push for crate::contact::ContactResponse {
    fn wrench(&self, x: &[f64]) -> [f64; 6] {
        crate::contact::ContactResponse::wrench(self, x)
    }
    fn settle(&mut self, x: &[f64]) {
        crate::contact::ContactResponse::settle(self, x);
    }
}

/// What the runner needs of a plant.
pub(crate) trait PlantSim: Send {
    /// The plane state `[v r psi]` or `[q theta z]`.
    fn plane_state(&self, plane: Plane) -> Vector3<f64>;
    /// The true plane state derivative for the fin inputs (rad) at `t`.
    fn plane_rate(
        &self,
        plane: Plane,
        inputs: PerPlane<Option<f64>>,
        t: f64,
    ) -> Result<Vector3<f64>, ModelError>;
    /// Advance by `h` with the plane inputs (and any overridden command channels) held.
    fn step(&mut self, t: f64, h: f64, inputs: PerPlane<Option<f64>>) -> Result<(), ModelError>;
    /// As [`PlantSim::step`], in `substeps` equal steps, with the body wrench
    /// `push.wrench(x)` added to `tau` in every stage and `push.settle(x)` told the state
    /// after each substep: the contact response. A plant without a vehicle has no contacts.
    fn step_pushed(
        &mut self,
        t: f64,
        h: f64,
        inputs: PerPlane<Option<f64>>,
        substeps: u32,
        push: &mut dyn Push,
    ) -> Result<(), ModelError> {
        let _ = (substeps, push);
        self.step(t, h, inputs)
    }
    /// Hold the plane inputs `inputs` from time `t` on (what the next step applies, and the
    /// actuators a sample shows).
    fn hold(&mut self, inputs: PerPlane<Option<f64>>, t: f64) {
        let _ = (inputs, t);
    }
    /// The vehicle pose and its actuators under the held inputs, if there is a vehicle.
    fn vehicle(&self) -> Option<VehicleSample>;
    /// The sea at the vehicle and its loads over the step, when the scene has waves.
    fn waves(&self) -> Option<crate::recorder::WaveSample> {
        None
    }
    /// `Err((reason, state))` when the state left sane bounds.
    fn check(&self) -> Result<(), (String, String)>;
    /// The whole plant state.
    fn state(&self) -> &[f64];
    /// Names of the state components.
    fn state_names(&self) -> &'static [&'static str];
    /// Names of the command channels a caller can override.
    fn command_names(&self) -> &'static [&'static str];
    /// Hold `value` on the command channel `index` over the next step only.
    fn override_command(&mut self, index: usize, value: f64);
    /// Set the command channel `index` from the scene's schedule, from this step on (an
    /// override of the step still wins).
    fn schedule_command(&mut self, index: usize, value: f64);
    /// Hold the commands that give the body wrench `tau` (through the vehicle's thrust
    /// allocation) from this step on, and say what part of `tau` they cannot give; none
    /// when the plant has no allocation.
    fn hold_wrench(&mut self, tau: [f64; 6]) -> Option<[f64; 6]> {
        let _ = tau;
        None
    }
}

/// A linear plane model `x_dot = A x + b (u + d)` (seed eq. 14 or 19).
pub(crate) struct LinearSim {
    pub plane: Plane,
    pub truth: Plant,
    pub x: Vector3<f64>,
    pub disturbance: Disturbance,
    pub stepper: Stepper,
    /// A fin command set from outside for the next step.
    pub input_override: Option<f64>,
}

impl PlantSim for LinearSim {
    fn plane_state(&self, _plane: Plane) -> Vector3<f64> {
        self.x
    }
    fn plane_rate(
        &self,
        _plane: Plane,
        inputs: PerPlane<Option<f64>>,
        t: f64,
    ) -> Result<Vector3<f64>, ModelError> {
        let u = inputs[self.plane].unwrap_or(0.0);
        Ok(self.truth.xdot(&self.x, u + self.disturbance.at(t)))
    }
    fn step(&mut self, t: f64, h: f64, inputs: PerPlane<Option<f64>>) -> Result<(), ModelError> {
        let u = self
            .input_override
            .take()
            .unwrap_or(inputs[self.plane].unwrap_or(0.0));
        let (truth, d) = (&self.truth, self.disturbance);
        let f = |t: f64, x: &Vector3<f64>| Ok(truth.xdot(x, u + d.at(t)));
        self.x = self.stepper.advance(f, t, &self.x, h)?;
        Ok(())
    }
    fn vehicle(&self) -> Option<VehicleSample> {
        None
    }
    fn check(&self) -> Result<(), (String, String)> {
        if self.x.iter().all(|v| v.is_finite() && v.abs() < 1e6) {
            Ok(())
        } else {
            Err((
                "the linear plant state left |x| < 1e6".into(),
                format!("x = [{}, {}, {}]", self.x[0], self.x[1], self.x[2]),
            ))
        }
    }
    fn state(&self) -> &[f64] {
        self.x.as_slice()
    }
    fn state_names(&self) -> &'static [&'static str] {
        match self.plane {
            Plane::Steering => &["v", "r", "psi"],
            Plane::Diving => &["q", "theta", "z"],
        }
    }
    fn command_names(&self) -> &'static [&'static str] {
        match self.plane {
            Plane::Steering => &["delta_r"],
            Plane::Diving => &["delta_s"],
        }
    }
    fn override_command(&mut self, _index: usize, value: f64) {
        self.input_override = Some(value);
    }
    fn schedule_command(&mut self, _index: usize, _value: f64) {
        // A linear plant has no scheduled channels (the scene refuses them).
    }
}

/// The nonlinear 6-DOF vehicle in a current.
pub(crate) struct NonlinearSim<V: BuiltIn> {
    pub vehicle: V,
    pub x: V::State,
    /// The commands of the channels no plane controls (the propeller).
    pub base: V::Command,
    /// The current over the step being taken (from `currents`).
    pub current: Current,
    pub currents: CurrentProcess,
    pub disturbance: Disturbance,
    pub stepper: Stepper,
    /// Command channels set from outside for the next step.
    pub overrides: Vec<(usize, f64)>,
    /// The plane inputs held since `held.1` (s).
    pub held: (PerPlane<Option<f64>>, f64),
    /// `M^-1` (constant for every vehicle here), for a wrench added to `tau`.
    pub m_inv: nalgebra::Matrix6<f64>,
    /// The sea's loads, when the scene has waves.
    pub waves: Option<super::waves::WaveLoads>,
}

impl<V: BuiltIn> NonlinearSim<V> {
    /// The command vector: the base, the driven planes' inputs (plus the matched
    /// disturbance) and overrides.
    fn command(&self, inputs: PerPlane<Option<f64>>, t: f64) -> V::Command {
        let d = self.disturbance.at(t);
        let mut u = self.base;
        for plane in Plane::ALL {
            if let (Some(input), Some(f)) = (V::input_of(plane), inputs[plane]) {
                self.vehicle.set_input_command(&mut u, input, f + d);
            }
        }
        for &(i, v) in &self.overrides {
            u.as_mut_slice()[i] = v;
        }
        u
    }

    /// The command held over the step from `t`, which takes the step's overrides.
    fn begin_step(&mut self, inputs: PerPlane<Option<f64>>, t: f64) -> V::Command {
        let u = self.command(inputs, t);
        self.held = (inputs, t);
        self.overrides.clear();
        if let Some(w) = &mut self.waves {
            w.update(t, self.x.as_slice(), &self.m_inv);
        }
        u
    }

    /// The state derivative of `vehicle` in `current` with the held wave loads' `nu_dot`
    /// (`waves`) added.
    fn xdot(
        vehicle: &V,
        current: &Current,
        waves: Option<&nalgebra::Vector6<f64>>,
        x: &V::State,
        u: &V::Command,
    ) -> Result<V::State, ModelError> {
        let mut xd = vehicle.xdot(x, u, current)?;
        if let Some(a) = waves {
            for (d, a) in xd.as_mut_slice()[..6].iter_mut().zip(a.iter()) {
                *d += a;
            }
        }
        Ok(xd)
    }

    /// After the step `[t, t + h)`: the current at its end.
    fn end_step(&mut self, t: f64, h: f64) {
        if self.currents.varies() {
            self.currents.advance(h);
            self.current = self.currents.at(t + h);
        }
    }

    fn state_text(&self) -> String {
        V::STATE_NAMES
            .iter()
            .zip(self.x.as_slice())
            .map(|(n, v)| format!("{n} = {v:.6}"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

impl<V: BuiltIn> PlantSim for NonlinearSim<V> {
    fn plane_state(&self, plane: Plane) -> Vector3<f64> {
        plane.of(&self.x)
    }
    fn plane_rate(
        &self,
        plane: Plane,
        inputs: PerPlane<Option<f64>>,
        t: f64,
    ) -> Result<Vector3<f64>, ModelError> {
        let xd = self
            .vehicle
            .xdot(&self.x, &self.command(inputs, t), &self.current)?;
        Ok(plane.of(&xd))
    }
    fn hold(&mut self, inputs: PerPlane<Option<f64>>, t: f64) {
        self.held = (inputs, t);
    }
    fn step(&mut self, t: f64, h: f64, inputs: PerPlane<Option<f64>>) -> Result<(), ModelError> {
        let u = self.begin_step(inputs, t);
        let (vehicle, current) = (&self.vehicle, self.current);
        let waves = self.waves.as_ref().map(super::waves::WaveLoads::accel);
        let f = |_t: f64, x: &V::State| Self::xdot(vehicle, &current, waves.as_ref(), x, &u);
        self.x = self.stepper.advance(f, t, &self.x, h)?;
        self.end_step(t, h);
        Ok(())
    }
    fn step_pushed(
        &mut self,
        t: f64,
        h: f64,
        inputs: PerPlane<Option<f64>>,
        substeps: u32,
        push: &mut dyn Push,
    ) -> Result<(), ModelError> {
        let u = self.begin_step(inputs, t);
        let (current, m_inv) = (self.current, self.m_inv);
        let waves = self.waves.as_ref().map(super::waves::WaveLoads::accel);
        let n = substeps.max(1);
        let hs = h / f64::from(n);
        for k in 0..n {
            let (vehicle, wrench) = (&self.vehicle, &*push);
            // M nu_dot = tau + tau_contact + ...: nu_dot gains M^-1 tau_contact (Fossen
            // 2021, Eq. 6.1 with the contact as an external force).
            let f = |_t: f64, x: &V::State| {
                let mut xd = Self::xdot(vehicle, &current, waves.as_ref(), x, &u)?;
                let a = m_inv * nalgebra::Vector6::from(wrench.wrench(x.as_slice()));
                for (d, a) in xd.as_mut_slice()[..6].iter_mut().zip(a.iter()) {
                    *d += a;
                }
                Ok(xd)
            };
            self.x = self
                .stepper
                .advance(f, t + f64::from(k) * hs, &self.x, hs)?;
            push.settle(self.x.as_slice());
        }
        self.end_step(t, h);
        Ok(())
    }
    fn waves(&self) -> Option<crate::recorder::WaveSample> {
        self.waves.as_ref().map(super::waves::WaveLoads::sample)
    }
    fn vehicle(&self) -> Option<VehicleSample> {
        let s = self.x.as_slice();
        let mut actuators = [0.0; MAX_ACTUATORS];
        let u = self.command(self.held.0, self.held.1);
        self.vehicle.actuators(&self.x, &u, &mut actuators);
        Some(VehicleSample {
            eta: [s[6], s[7], s[8], s[9], s[10], s[11]],
            nu: [s[0], s[1], s[2], s[3], s[4], s[5]],
            actuators,
            current: [
                self.current.speed * self.current.direction.cos(),
                self.current.speed * self.current.direction.sin(),
                self.current.vertical,
            ],
        })
    }
    fn check(&self) -> Result<(), (String, String)> {
        let eta = V::eta(&self.x);
        let nu = V::nu(&self.x);
        if !self.x.is_finite() {
            return Err(("the state is not finite".into(), self.state_text()));
        }
        let limit = 80f64.to_radians();
        if eta.theta().abs() > limit || eta.phi().abs() > limit {
            return Err((
                "roll or pitch beyond 80 deg (the Euler form is singular at 90)".into(),
                self.state_text(),
            ));
        }
        let speed = nu.linear().norm();
        if speed > 20.0 {
            return Err((
                format!("speed {speed:.2} m/s beyond 20 m/s"),
                self.state_text(),
            ));
        }
        Ok(())
    }
    fn state(&self) -> &[f64] {
        self.x.as_slice()
    }
    fn state_names(&self) -> &'static [&'static str] {
        V::STATE_NAMES
    }
    fn command_names(&self) -> &'static [&'static str] {
        V::COMMAND_NAMES
    }
    fn override_command(&mut self, index: usize, value: f64) {
        self.overrides.push((index, value));
    }
    fn schedule_command(&mut self, index: usize, value: f64) {
        self.base.as_mut_slice()[index] = value;
    }
    fn hold_wrench(&mut self, tau: [f64; 6]) -> Option<[f64; 6]> {
        let (u, unmet) = self
            .vehicle
            .allocate_wrench(&nalgebra::Vector6::from(tau))?;
        self.base = u;
        Some(unmet.into())
    }
}
