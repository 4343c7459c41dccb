//! The file vehicle in the registry: its plane inputs are body wrench components through
//! the allocation (steering: the yaw moment N, diving: the heave force Z; the trim's
//! "propeller" is the surge force X), so the plane controllers and the trim apply as to
//! the AUVs.

use nalgebra::Vector6;

use super::{FileCommand, FileState, FileVehicle, VehicleFile};
use crate::Actuated;
use crate::hull::{Hull, HullBox};
use crate::{BuiltIn, ModelError, Physics};

/// The shipped vehicle file, the default of `[vehicle] model = "file"`.
pub const BLUEROV2_HEAVY: &str = include_str!("../../../../../vehicles/bluerov2_heavy.toml");

impl Default for VehicleFile {
    fn default() -> Self {
        match toml::from_str(BLUEROV2_HEAVY) {
            Ok(spec) => spec,
            Err(e) => unreachable!("vehicles/bluerov2_heavy.toml parses (a test checks): {e}"),
        }
    }
}

/// The wrench component of each trim input: X (propeller), N (0), Z (1).
const SURGE: usize = 0;
const INPUT_AXES: [usize; 2] = [5, 2];

impl FileVehicle {
    /// The commands with wrench component `axis` set to `value`, the others kept.
    fn with_component(&self, u: &FileCommand, axis: usize, value: f64) -> FileCommand {
        let mut tau = self.wrench(u.as_slice());
        tau[axis] = value;
        self.commands_for(&tau)
    }

    /// The largest wrench component along `axis` the thrusters give within their limits.
    pub fn max_along(&self, axis: usize) -> f64 {
        let mut unit = Vector6::zeros();
        unit[axis] = 1.0;
        let t = self.allocate(&unit);
        let mut scale = f64::INFINITY;
        for (i, th) in self.thrusters.iter().enumerate() {
            let room = if t[i] > 0.0 {
                th.curve.thrust(th.limits[1]) / t[i]
            } else if t[i] < 0.0 {
                th.curve.thrust(th.limits[0]) / t[i]
            } else {
                continue;
            };
            scale = scale.min(room);
        }
        if scale.is_finite() { scale } else { 0.0 }
    }

    fn settle_states(&self, x: &mut FileState, u: &FileCommand) {
        for i in 0..self.thrusters.len() {
            x[12 + i] = u[i];
        }
    }
}

impl Actuated for FileVehicle {
    const INPUT_NAMES: &'static [&'static str] = &["N", "Z"];
    const INPUT_UNIT: &'static str = "N, N m";
    /// The surge force X: what the allocation turns into thruster commands.
    const THRUST_UNIT: &'static str = "N";

    fn input_channel(_fin: usize) -> Option<usize> {
        None
    }
    fn input_limit(&self, fin: usize) -> Option<f64> {
        Some(self.max_along(INPUT_AXES[fin]))
    }
    /// The largest surge force (N) the thrusters can make.
    fn thrust_max(&self) -> f64 {
        self.max_along(SURGE)
    }
    fn operating_point(&self, u0: f64, depth: f64, x_force: f64) -> (FileState, FileCommand) {
        let mut x = FileState::zeros();
        x[0] = u0;
        x[8] = depth;
        let mut tau = Vector6::zeros();
        tau[SURGE] = x_force;
        let u = self.commands_for(&tau);
        self.settle_states(&mut x, &u);
        (x, u)
    }
    fn set_thrust(&self, x: &mut FileState, u: &mut FileCommand, x_force: f64) {
        *u = self.with_component(u, SURGE, x_force);
        self.settle_states(x, u);
    }
    fn set_input(&self, x: &mut FileState, u: &mut FileCommand, fin: usize, value: f64) {
        *u = self.with_component(u, INPUT_AXES[fin], value);
        self.settle_states(x, u);
    }
    fn set_input_command(&self, u: &mut FileCommand, fin: usize, value: f64) {
        *u = self.with_component(u, INPUT_AXES[fin], value);
    }
    fn input(&self, _x: &FileState, u: &FileCommand, fin: usize) -> f64 {
        self.wrench(u.as_slice())[INPUT_AXES[fin]]
    }
    fn thrust(&self, _x: &FileState, u: &FileCommand) -> f64 {
        self.wrench(u.as_slice())[SURGE]
    }
}

/// The actuator slots as recorders name them: thrust (N) of each thruster, then each fin's
/// deflection (rad).
const SLOT_NAMES: [&str; super::MAX_THRUSTERS] = [
    "actuator_1",
    "actuator_2",
    "actuator_3",
    "actuator_4",
    "actuator_5",
    "actuator_6",
    "actuator_7",
    "actuator_8",
    "actuator_9",
    "actuator_10",
    "actuator_11",
    "actuator_12",
];

impl BuiltIn for FileVehicle {
    type Params = VehicleFile;
    const DESCRIPTION: &'static str =
        "a vehicle described in a TOML file (vehicle.file; default vehicles/bluerov2_heavy.toml)";
    const CORRECTIONS: &'static [&'static str] = &[];
    const MASS_PARAMETERS: &'static [&'static str] = &[];
    const INERTIA_PARAMETERS: &'static [&'static str] = &[];
    const ACTUATOR_NAMES: &'static [&'static str] = &SLOT_NAMES;

    /// The thrust of each thruster (N), then each fin's deflection (rad), as they act.
    fn actuators(&self, x: &FileState, u: &FileCommand, out: &mut [f64]) {
        let a = self.acting(x, u);
        for (i, o) in out.iter_mut().enumerate().take(self.thrusters.len()) {
            *o = self.thrust(i, a[i]);
        }
        let n = self.thrusters.len();
        for (j, f) in self.fins.iter().enumerate() {
            out[n + j] = crate::actuator::sat(a[n + j], f.limit);
        }
    }
    fn allocate_wrench(&self, tau: &Vector6<f64>) -> Option<(FileCommand, Vector6<f64>)> {
        let a = self.allocation_for(tau);
        Some((a.commands, a.unmet))
    }
    fn base_params(definition: Option<&VehicleFile>) -> VehicleFile {
        definition.cloned().unwrap_or_default()
    }
    fn build(params: VehicleFile, physics: &Physics) -> Result<Self, ModelError> {
        physics.check::<Self>()?;
        Self::new(params)
    }
    fn params(&self) -> &VehicleFile {
        &self.spec
    }
    fn hull(&self) -> Hull {
        let b = self.spec.hull;
        Hull::Box(HullBox {
            length: b.length,
            width: b.width,
            height: b.height,
        })
    }
    fn mass_properties(&self) -> crate::MassProperties {
        crate::MassProperties {
            rho: self.spec.rho,
            g: self.spec.g,
            mass: self.spec.rigid_body.mass,
            buoyancy: self.buoyancy,
            inertia: [self.i_g[(0, 0)], self.i_g[(1, 1)], self.i_g[(2, 2)]],
            waterline: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_bluerov2_heavy_file_parses_and_builds() {
        let v = FileVehicle::new(VehicleFile::default()).expect("builds");
        assert_eq!(v.thruster_count(), 8);
        assert_eq!(<FileVehicle as crate::Vehicle>::NAME, "file");
    }
}
