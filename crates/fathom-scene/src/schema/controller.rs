//! `[[controller]]`: the controller sets, each with a controller per plane, command
//! schedules or station keeping.

use super::*;

/// One controller set: a controller per plane, simulated together.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSet {
    /// Name, the entity path segment in the recording.
    pub name: String,
    /// Steering controller.
    pub steering: Option<ControllerSpec>,
    /// Diving controller.
    pub diving: Option<ControllerSpec>,
    /// Open-loop schedules of the vehicle's other command channels, by channel name (as in
    /// `fathom eval`'s command columns, such as `n_com_rpm` or `n_rpm`), in the channel's
    /// unit (rpm, rad); a channel a plane controller drives cannot be scheduled.
    #[serde(default)]
    pub schedule: BTreeMap<String, Schedule>,
    /// Station keeping: a PID per degree of freedom on the position and heading, giving a
    /// body wrench that the vehicle's thrust allocation turns into thruster commands.
    #[serde(default, deserialize_with = "crate::table::opt")]
    pub station: Option<StationSpec>,
    /// The law this set follows the scene's waypoints with, in place of the reference's.
    #[serde(default, deserialize_with = "crate::table::opt")]
    pub guidance: Option<GuidanceSpec>,
}

/// Hold a position, level attitude and heading (dynamic positioning): per DOF
/// `x y z phi theta psi`, a PID on the error in the body axes (the NED position error
/// turned by the heading), its output the body force X, Y, Z or moment K, M, N, through the
/// vehicle's allocation.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StationSpec {
    /// The NED position to hold (m).
    #[serde(deserialize_with = "fathom_model::exact::array")]
    pub position: [f64; 3],
    /// The heading to hold (deg).
    #[serde(default)]
    pub heading_deg: f64,
    /// Proportional gains `[x y z phi theta psi]` (N/m, N m/rad), >= 0.
    #[serde(deserialize_with = "fathom_model::exact::array")]
    pub kp: [f64; 6],
    /// Integral gains (N/(m s), N m/(rad s)), >= 0.
    #[serde(default, deserialize_with = "fathom_model::exact::array")]
    pub ki: [f64; 6],
    /// Derivative gains on the body velocities `u v w p q r` (N s/m, N m s/rad), >= 0.
    #[serde(default, deserialize_with = "fathom_model::exact::array")]
    pub kd: [f64; 6],
}

impl ControllerSet {
    /// The controller of `plane`, if the set has one.
    pub fn plane(&self, plane: Plane) -> Option<&ControllerSpec> {
        match plane {
            Plane::Steering => self.steering.as_ref(),
            Plane::Diving => self.diving.as_ref(),
        }
    }
}

/// A command held piecewise constant: `values[i]` from `times[i]` on (and `values[0]`
/// before `times[0]`), sampled at each step's start time (zero-order hold, as MSS-style RK4
/// loops do).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Schedule {
    /// Switching times (s), increasing.
    pub times: Vec<f64>,
    /// The command from each time on, in the channel's unit.
    pub values: Vec<f64>,
}

impl Schedule {
    /// The command at time `t`.
    pub fn at(&self, t: f64) -> f64 {
        let i = self.times.partition_point(|&ti| ti <= t).max(1) - 1;
        self.values.get(i).copied().unwrap_or(f64::NAN)
    }
}

impl StationSpec {
    /// Station keeping: the nonlinear plant, alone in its set, gains >= 0.
    fn check(&self, s: &Scene, set: &ControllerSet, key: &str) -> Check {
        if s.plant.kind.is_linear() {
            return Err((
                key.into(),
                "station keeping needs the nonlinear plant".into(),
            ));
        }
        if set.steering.is_some() || set.diving.is_some() {
            return Err((
                key.into(),
                "station keeping drives every thruster: a set with it has no steering or diving controller".into(),
            ));
        }
        for (name, gains) in [("kp", self.kp), ("ki", self.ki), ("kd", self.kd)] {
            if gains.iter().any(|g| !(g.is_finite() && *g >= 0.0)) {
                return Err((
                    format!("{key}.{name}"),
                    "gains must be finite and >= 0 (on the error measured - wanted, the wrench opposes it)".into(),
                ));
            }
        }
        Ok(())
    }
}

impl Schedule {
    /// A command schedule at `key`: a nonlinear plant, one finite value per valid time.
    fn check(&self, s: &Scene, key: &str) -> Check {
        if s.plant.kind.is_linear() {
            return Err((
                key.to_owned(),
                "a linear plant has no command channels to schedule".into(),
            ));
        }
        if self.values.is_empty() || self.times.len() != self.values.len() {
            return Err((
                format!("{key}.times"),
                format!(
                    "{} times for {} values (one time per value, at least one)",
                    self.times.len(),
                    self.values.len()
                ),
            ));
        }
        times(&format!("{key}.times"), &self.times)?;
        if self.values.iter().any(|v| !v.is_finite()) {
            return Err((format!("{key}.values"), "values must be finite".into()));
        }
        Ok(())
    }
}

/// Every `[[controller]]` set: a unique name, its station keeping, its schedules and a
/// controller for each plane the plant and the references call for.
pub(super) fn controller_sets(s: &Scene) -> Check {
    if s.controllers.is_empty() {
        return Err(("name".into(), "the scene has no [[controller]]".into()));
    }
    for (i, c) in s.controllers.iter().enumerate() {
        let base = format!("controller[{i}]");
        if c.name.is_empty() || c.name.contains(['/', ' ']) {
            return Err((
                format!("{base}.name"),
                "a name without spaces or `/` is needed".into(),
            ));
        }
        if s.controllers[..i].iter().any(|o| o.name == c.name) {
            return Err((
                format!("{base}.name"),
                format!("the name `{}` is used twice", c.name),
            ));
        }
        if let Some(st) = &c.station {
            st.check(s, c, &format!("{base}.station"))?;
        }
        if let Some(g) = &c.guidance {
            guidance(s, c, g, &format!("{base}.guidance"))?;
        }
        for (name, sched) in &c.schedule {
            sched.check(s, &format!("{base}.schedule.{name}"))?;
        }
        for plane in [Plane::Steering, Plane::Diving] {
            plane_controller(s, &base, plane, c.plane(plane))?;
        }
    }
    Ok(())
}

/// A set's own guidance law: for the scene's waypoints, with a steering controller to
/// follow them, its gain in range.
fn guidance(s: &Scene, set: &ControllerSet, g: &GuidanceSpec, path: &str) -> Check {
    if !matches!(s.reference.steering, Some(Reference::Waypoints(_))) {
        return Err((
            path.to_owned(),
            "a set's guidance law follows the scene's waypoints: give [reference.steering] \
             kind = \"waypoints\""
                .into(),
        ));
    }
    if set
        .steering
        .as_ref()
        .is_none_or(ControllerSpec::is_open_loop)
    {
        return Err((
            path.to_owned(),
            "a guidance law needs a closed-loop steering controller in the set to follow it".into(),
        ));
    }
    g.law.check(path)
}

/// The controller of `plane` in the set at `base`: present where a linear plant in that
/// plane needs it, absent where a linear plant is in the other plane, valid, and with a
/// reference to follow when it closes the loop.
fn plane_controller(s: &Scene, base: &str, plane: Plane, spec: Option<&ControllerSpec>) -> Check {
    let pname = plane.name();
    let linear = s.plant.kind.linear_plane();
    let Some(spec) = spec else {
        if linear == Some(plane) {
            return Err((
                base.to_owned(),
                format!("the linear {pname} plant needs a {pname} controller here"),
            ));
        }
        return Ok(());
    };
    let path = format!("{base}.{pname}");
    if linear.is_some_and(|p| p != plane) {
        return Err((
            path,
            format!("the plant is linear in the other plane; remove this {pname} controller"),
        ));
    }
    spec.check(&path)?;
    if !spec.is_open_loop() && s.reference.plane(plane).is_none() {
        return Err((
            path,
            format!("a closed-loop {pname} controller needs [reference.{pname}]"),
        ));
    }
    Ok(())
}
