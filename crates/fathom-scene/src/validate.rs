//! Range and consistency checks; each failure names its key path.

use crate::{
    ControllerSet, ControllerSpec, CurrentSpec, CurrentVariation, ObstacleShape, OpenLoopSpec,
    PidSpec, Plane, PlantKind, Reference, Scene, Schedule, TableReference, WaypointsReference,
    WorldSpec,
};

type Check = Result<(), (String, String)>;

/// The most integration steps a run may take (a 24 h mission at 0.01 s is 8.6e6).
const MAX_STEPS: f64 = 1e9;
/// The smallest tolerances of `dopri5` (relative, absolute).
const MIN_RTOL: f64 = 1e-13;
const MIN_ATOL: f64 = 1e-15;

fn positive(path: &str, v: f64, what: &str) -> Check {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err((
            path.to_owned(),
            format!("{what} must be a finite number > 0, got {v}"),
        ))
    }
}

pub(crate) fn validate(s: &Scene) -> Check {
    simulation(s)?;
    plant(s)?;
    controller_sets(s)?;
    references(s)?;
    environment(s)?;
    if let Some(w) = &s.world {
        if s.plant.kind == PlantKind::Linear {
            return Err((
                "world".into(),
                "a world needs the nonlinear plant (a linear plane model has no pose)".into(),
            ));
        }
        world(w)?;
    }
    positive(
        "output.log_rate",
        s.output.log_rate,
        "the logging rate (Hz)",
    )?;
    if !(s.output.settle.is_finite() && s.output.settle >= 0.0) {
        return Err(("output.settle".into(), "must be >= 0 s".into()));
    }
    Ok(())
}

/// Duration, step, control period and tolerances.
fn simulation(s: &Scene) -> Check {
    let sim = &s.simulation;
    positive("simulation.duration", sim.duration, "the duration (s)")?;
    positive("simulation.step", sim.step, "the step (s)")?;
    let steps = sim.duration / sim.step;
    if steps > MAX_STEPS {
        return Err((
            "simulation.step".into(),
            format!(
                "the run would take {steps:.3e} steps of {:e} s, more than {MAX_STEPS:e}",
                sim.step
            ),
        ));
    }
    if sim.step > sim.duration {
        return Err((
            "simulation.step".into(),
            format!(
                "the step ({} s) is longer than the duration ({} s): the run would take no step",
                sim.step, sim.duration
            ),
        ));
    }
    if let Some(cp) = sim.control_period {
        positive("simulation.control_period", cp, "the control period (s)")?;
        if cp < sim.step * (1.0 - 1e-9) {
            return Err((
                "simulation.control_period".into(),
                format!(
                    "the control period ({cp} s) is shorter than the step ({} s)",
                    sim.step
                ),
            ));
        }
        let ratio = cp / sim.step;
        if (ratio - ratio.round()).abs() > 1e-6 {
            return Err((
                "simulation.control_period".into(),
                format!(
                    "the control period ({cp} s) must be a whole multiple of the step ({} s)",
                    sim.step
                ),
            ));
        }
    }
    for (key, v, least) in [
        ("simulation.rtol", sim.rtol, MIN_RTOL),
        ("simulation.atol", sim.atol, MIN_ATOL),
    ] {
        if !(v.is_finite() && (least..1.0).contains(&v)) {
            return Err((
                key.into(),
                format!(
                    "must be in [{least:e}, 1): a smaller tolerance is below round-off and the step would never be accepted, got {v:e}"
                ),
            ));
        }
    }
    Ok(())
}

/// The plant: speed, propeller, plane.
fn plant(s: &Scene) -> Check {
    if let Some(speed) = s.plant.speed {
        positive("plant.speed", speed, "the trim speed (m/s)")?;
    }
    if let Some(n) = s.plant.propeller_rpm
        && !n.is_finite()
    {
        return Err((
            "plant.propeller_rpm".into(),
            "must be a finite number (rpm)".into(),
        ));
    }
    if s.plant.kind == PlantKind::Linear && s.plant.plane.is_none() {
        return Err((
            "plant.kind".into(),
            "a linear plant needs `plane = \"steering\"` or `\"diving\"`".into(),
        ));
    }
    Ok(())
}

/// Every controller set: names, schedules, one controller per plane it may have.
/// Station keeping: the nonlinear plant, alone in its set, gains >= 0.
fn station(s: &Scene, c: &ControllerSet, base: &str) -> Check {
    let Some(st) = &c.station else {
        return Ok(());
    };
    let key = format!("{base}.station");
    if s.plant.kind == PlantKind::Linear {
        return Err((key, "station keeping needs the nonlinear plant".into()));
    }
    if c.steering.is_some() || c.diving.is_some() {
        return Err((
            key,
            "station keeping drives every thruster: a set with it has no steering or diving controller".into(),
        ));
    }
    for (name, gains) in [("kp", st.kp), ("ki", st.ki), ("kd", st.kd)] {
        if gains.iter().any(|g| !(g.is_finite() && *g >= 0.0)) {
            return Err((
                format!("{key}.{name}"),
                "gains must be finite and >= 0 (on the error measured - wanted, the wrench opposes it)".into(),
            ));
        }
    }
    Ok(())
}

/// Every `[[controller]]` set: a unique name, its station keeping, its schedules and a
/// controller for each plane the plant and the references call for.
fn controller_sets(s: &Scene) -> Check {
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
        station(s, c, &base)?;
        for (name, sched) in &c.schedule {
            schedule(s, &format!("{base}.schedule.{name}"), sched)?;
        }
        for (plane, spec) in [(Plane::Steering, &c.steering), (Plane::Diving, &c.diving)] {
            plane_controller(s, &base, plane, spec.as_ref())?;
        }
    }
    Ok(())
}

/// A command schedule at `key`: a nonlinear plant, one finite value per valid time.
fn schedule(s: &Scene, key: &str, sched: &Schedule) -> Check {
    if s.plant.kind == PlantKind::Linear {
        return Err((
            key.to_owned(),
            "a linear plant has no command channels to schedule".into(),
        ));
    }
    if sched.values.is_empty() || sched.times.len() != sched.values.len() {
        return Err((
            format!("{key}.times"),
            format!(
                "{} times for {} values (one time per value, at least one)",
                sched.times.len(),
                sched.values.len()
            ),
        ));
    }
    times(&format!("{key}.times"), &sched.times)?;
    if sched.values.iter().any(|v| !v.is_finite()) {
        return Err((format!("{key}.values"), "values must be finite".into()));
    }
    Ok(())
}

/// The controller of `plane` in the set at `base`: present where a linear plant in that
/// plane needs it, absent where a linear plant is in the other plane, valid, and with a
/// reference to follow when it closes the loop.
fn plane_controller(s: &Scene, base: &str, plane: Plane, spec: Option<&ControllerSpec>) -> Check {
    let pname = plane.name();
    let linear_in = |p: Plane| s.plant.kind == PlantKind::Linear && s.plant.plane == Some(p);
    let Some(spec) = spec else {
        if linear_in(plane) {
            return Err((
                base.to_owned(),
                format!("the linear {pname} plant needs a {pname} controller here"),
            ));
        }
        return Ok(());
    };
    let path = format!("{base}.{pname}");
    if s.plant.kind == PlantKind::Linear && !linear_in(plane) {
        return Err((
            path,
            format!("the plant is linear in the other plane; remove this {pname} controller"),
        ));
    }
    controller(&path, spec)?;
    let reference = match plane {
        Plane::Steering => &s.reference.steering,
        Plane::Diving => &s.reference.diving,
    };
    if !spec.is_open_loop() && reference.is_none() {
        return Err((
            path,
            format!("a closed-loop {pname} controller needs [reference.{pname}]"),
        ));
    }
    Ok(())
}

/// The references: their keys, and the planes and plants each kind is for.
fn references(s: &Scene) -> Check {
    for (name, r) in [
        ("steering", &s.reference.steering),
        ("diving", &s.reference.diving),
    ] {
        if let Some(r) = r {
            let key = format!("reference.{name}");
            reference(&key, r)?;
            let (needs, plane) = match r {
                Reference::Waypoints(_) => ("a waypoint path", "steering"),
                Reference::Altitude(_) => ("an altitude reference", "diving"),
                _ => continue,
            };
            if name != plane {
                return Err((
                    format!("{key}.kind"),
                    format!("{needs} is for {plane} only"),
                ));
            }
            if s.plant.kind == PlantKind::Linear {
                return Err((
                    format!("{key}.kind"),
                    format!("{needs} needs the nonlinear plant (a position and a seabed)"),
                ));
            }
            if let Reference::Altitude(r) = r {
                let altimeters: Vec<&str> = s
                    .world
                    .iter()
                    .flat_map(|w| &w.sensors)
                    .filter(|c| c.is_altimeter())
                    .map(|c| c.name.as_str())
                    .collect();
                let found = match &r.sensor {
                    Some(n) => altimeters.contains(&n.as_str()),
                    None => !altimeters.is_empty(),
                };
                if !found {
                    return Err((
                        format!("{key}.sensor"),
                        match &r.sensor {
                            Some(n) => format!("no altimeter named `{n}` in [[world.sensor]]"),
                            None => {
                                "terrain following needs an altimeter in [[world.sensor]]".into()
                            }
                        },
                    ));
                }
            }
        }
    }
    Ok(())
}

/// Disturbance, uncertainty and current.
fn environment(s: &Scene) -> Check {
    let env = &s.environment;
    if let Some(d) = env.disturbance
        && !(d.amplitude.is_finite() && d.omega.is_finite())
    {
        return Err((
            "environment.disturbance".into(),
            "amplitude and omega must be finite".into(),
        ));
    }
    if let Some(u) = env.uncertainty
        && !(u.percent.is_finite() && (0.0..100.0).contains(&u.percent))
    {
        return Err((
            "environment.uncertainty.percent".into(),
            format!("must be in [0, 100), got {}", u.percent),
        ));
    }
    if let Some(c) = env.current {
        current(&c)?;
    }
    Ok(())
}

fn fins(path: &str, c: &ControllerSpec) -> Check {
    let f = c.fins();
    if f.input_max.is_some() && f.fin_max_deg.is_some() {
        return Err((
            format!("{path}.input_max"),
            "give input_max or fin_max_deg, not both".into(),
        ));
    }
    positive(
        &format!("{path}.input_max"),
        c.fin_max(),
        "the fin limit (saturation)",
    )?;
    if let Some(r) = f.fin_rate_deg {
        positive(
            &format!("{path}.fin_rate_deg"),
            r,
            "the fin rate limit (deg/s)",
        )?;
    }
    Ok(())
}

/// A sliding-mode controller's surface: given (finite) or by LQR (positive weights).
fn surface(path: &str, given: Option<[f64; 3]>, lqr: Option<[f64; 3]>) -> Check {
    match (given, lqr) {
        (Some(_), Some(_)) => Err((
            format!("{path}.surface_lqr"),
            "give surface or surface_lqr, not both".into(),
        )),
        (None, None) => Err((
            format!("{path}.kind"),
            "a sliding-mode controller needs `surface = [..]` or `surface_lqr = [q1, q2, q3]`"
                .into(),
        )),
        (Some(s), None) if s.iter().any(|v| !v.is_finite()) => {
            Err((format!("{path}.surface"), "entries must be finite".into()))
        }
        (None, Some(q)) if q.iter().any(|v| !(v.is_finite() && *v > 0.0)) => Err((
            format!("{path}.surface_lqr"),
            "LQR weights must be finite and > 0".into(),
        )),
        _ => Ok(()),
    }
}

fn pid(path: &str, c: &PidSpec) -> Check {
    if let Some(t) = c.tune {
        if c.kp.is_some() || c.ki.is_some() || c.kd.is_some() {
            return Err((
                format!("{path}.tune"),
                "give the gains `kp`, `ki`, `kd` or `tune`, not both".into(),
            ));
        }
        positive(
            &format!("{path}.tune.crossover"),
            t.crossover,
            "the crossover (rad/s)",
        )?;
        positive(
            &format!("{path}.tune.integral_ratio"),
            t.integral_ratio,
            "the integral ratio",
        )?;
        if !(t.phase_margin_deg > 0.0 && t.phase_margin_deg < 90.0) {
            return Err((
                format!("{path}.tune.phase_margin_deg"),
                format!("must be in (0, 90) deg, got {}", t.phase_margin_deg),
            ));
        }
    } else {
        for (name, v) in [("kp", c.kp), ("ki", c.ki), ("kd", c.kd)] {
            match v {
                Some(v) if v.is_finite() => {}
                Some(v) => {
                    return Err((format!("{path}.{name}"), format!("must be finite, got {v}")));
                }
                None => {
                    return Err((
                        format!("{path}.kind"),
                        format!("PID needs `{name}` (or `tune` to design the gains)"),
                    ));
                }
            }
        }
    }
    positive(
        &format!("{path}.derivative_filter"),
        c.derivative_filter,
        "the derivative filter time constant (s)",
    )
}

fn open_loop(path: &str, c: &OpenLoopSpec) -> Check {
    let n = c.values.len().max(c.values_deg.len());
    if n == 0 || (!c.values.is_empty() && !c.values_deg.is_empty()) {
        return Err((
            format!("{path}.values"),
            "an open-loop schedule needs `values` (rad) or `values_deg`, not both".into(),
        ));
    }
    if c.times.len() != n {
        return Err((
            format!("{path}.times"),
            format!("{} times for {n} values", c.times.len()),
        ));
    }
    times(&format!("{path}.times"), &c.times)
}

fn controller(path: &str, c: &ControllerSpec) -> Check {
    fins(path, c)?;
    let k = |k: f64| positive(&format!("{path}.k"), k, "the reaching gain K (1/s)");
    match c {
        ControllerSpec::UdeSmc(u) => {
            surface(path, u.surface, u.surface_lqr)?;
            k(u.k)?;
            positive(
                &format!("{path}.tau"),
                u.tau,
                "the UDE filter time constant tau (s)",
            )
        }
        ControllerSpec::Smc(m) => {
            surface(path, m.surface, m.surface_lqr)?;
            k(m.k)?;
            if !(m.rho.is_finite() && m.rho >= 0.0) {
                return Err((
                    format!("{path}.rho"),
                    format!("must be >= 0, got {}", m.rho),
                ));
            }
            match m.boundary_layer {
                Some(b) => positive(&format!("{path}.boundary_layer"), b, "the boundary layer"),
                None => Ok(()),
            }
        }
        ControllerSpec::Pid(p) => pid(path, p),
        ControllerSpec::OpenLoop(o) => open_loop(path, o),
    }
}

fn current(c: &CurrentSpec) -> Check {
    let key = "environment.current";
    if !(c.speed.is_finite()
        && c.speed >= 0.0
        && c.direction_deg.is_finite()
        && c.vertical.is_finite())
    {
        return Err((
            key.into(),
            "speed >= 0 and finite direction_deg, vertical are needed".into(),
        ));
    }
    match c.variation {
        CurrentVariation::Constant {} => {}
        CurrentVariation::Sinusoidal { amplitude, period } => {
            if !(amplitude.is_finite() && amplitude >= 0.0) {
                return Err((
                    format!("{key}.amplitude"),
                    format!("must be >= 0 m/s, got {amplitude}"),
                ));
            }
            positive(&format!("{key}.period"), period, "the period (s)")?;
        }
        CurrentVariation::GaussMarkov {
            sigma,
            time_constant,
            ..
        } => {
            if !(sigma.is_finite() && sigma >= 0.0) {
                return Err((
                    format!("{key}.sigma"),
                    format!("must be >= 0 m/s, got {sigma}"),
                ));
            }
            positive(
                &format!("{key}.time_constant"),
                time_constant,
                "the correlation time (s)",
            )?;
        }
    }
    Ok(())
}

/// The largest size of a world object (m): beyond it parry's geometry is not reliable.
const MAX_EXTENT: f64 = 1e5;
/// The largest coordinate in the world (m).
const MAX_COORDINATE: f64 = 1e6;
/// The most seabed grid cells after subdivision.
const MAX_CELLS: usize = 4_000_000;

/// A size: finite, > 0 and at most [`MAX_EXTENT`].
fn extent(path: &str, v: f64, what: &str) -> Check {
    positive(path, v, what)?;
    if v > MAX_EXTENT {
        return Err((
            path.to_owned(),
            format!("{what} must be at most {MAX_EXTENT:e} m, got {v:e}"),
        ));
    }
    Ok(())
}

/// A coordinate: finite and within [`MAX_COORDINATE`] of the origin.
fn coordinate(path: &str, v: f64) -> Check {
    if !(v.is_finite() && v.abs() <= MAX_COORDINATE) {
        return Err((
            path.to_owned(),
            format!("must be a finite coordinate within {MAX_COORDINATE:e} m, got {v:e}"),
        ));
    }
    Ok(())
}

fn world(w: &WorldSpec) -> Check {
    contact("world.contact", &w.contact)?;
    if let Some(b) = &w.seabed {
        contact("world.seabed.contact", &b.contact)?;
    }
    for (i, o) in w.obstacles.iter().enumerate() {
        contact(&format!("world.obstacle[{i}].contact"), &o.contact)?;
    }
    seabed(w)?;
    obstacles(w)?;
    sensors(w)
}

/// The largest contact stiffness per point (N/m).
const MAX_STIFFNESS: f64 = 1e9;

/// A contact law's keys in range.
fn contact(key: &str, c: &crate::ContactSpec) -> Check {
    let within = |name: &str, v: Option<f64>, lo: f64, hi: f64, what: &str| -> Check {
        match v {
            Some(v) if !(v.is_finite() && (lo..=hi).contains(&v)) => Err((
                format!("{key}.{name}"),
                match hi >= 1e5 {
                    true => format!("{what} must be in [{lo}, {hi:e}], got {v}"),
                    false => format!("{what} must be in [{lo}, {hi}], got {v}"),
                },
            )),
            _ => Ok(()),
        }
    };
    if let Some(k) = c.stiffness {
        positive(&format!("{key}.stiffness"), k, "the stiffness (N/m)")?;
    }
    within(
        "stiffness",
        c.stiffness,
        0.0,
        MAX_STIFFNESS,
        "the stiffness (N/m)",
    )?;
    within("restitution", c.restitution, 0.01, 1.0, "the restitution")?;
    within(
        "friction",
        c.friction,
        0.0,
        10.0,
        "the friction coefficient",
    )?;
    within(
        "slip_speed",
        c.slip_speed,
        1e-6,
        10.0,
        "the slip speed (m/s)",
    )?;
    Ok(())
}

/// The seabed: one of flat, inline grid or CSV grid, in range.
fn seabed(w: &WorldSpec) -> Check {
    if let Some(b) = &w.seabed {
        let key = "world.seabed";
        let given = [b.depth.is_some(), !b.depths.is_empty(), b.csv.is_some()];
        if given.iter().filter(|g| **g).count() != 1 {
            return Err((
                key.into(),
                "give one of `depth` (flat), `depths` (a grid) or `csv` (a grid file)".into(),
            ));
        }
        if let Some(d) = b.depth {
            coordinate(&format!("{key}.depth"), d)?;
        }
        if b.depth.is_none() {
            for (name, v) in [("dx", b.dx), ("dy", b.dy)] {
                match v {
                    Some(v) => extent(&format!("{key}.{name}"), v, "the grid spacing")?,
                    None => {
                        return Err((
                            key.into(),
                            format!("a depth grid needs its spacing `{name}` (m)"),
                        ));
                    }
                }
            }
            coordinate(&format!("{key}.x0"), b.x0)?;
            coordinate(&format!("{key}.y0"), b.y0)?;
            if !(1..=64).contains(&b.subdivide) {
                return Err((
                    format!("{key}.subdivide"),
                    format!("must be in 1..=64, got {}", b.subdivide),
                ));
            }
            if !b.depths.is_empty() {
                grid(&format!("{key}.depths"), &b.depths)?;
                let cells = (b.depths.len() - 1) * (b.depths[0].len() - 1) * b.subdivide.pow(2);
                if cells > MAX_CELLS {
                    return Err((
                        format!("{key}.subdivide"),
                        format!("the grid would have {cells} cells, more than {MAX_CELLS}"),
                    ));
                }
            }
        }
    }
    Ok(())
}

/// Every obstacle: a unique name, its pose and its shape in range.
fn obstacles(w: &WorldSpec) -> Check {
    let mut names = std::collections::BTreeSet::new();
    for (i, o) in w.obstacles.iter().enumerate() {
        let key = format!("world.obstacle[{i}]");
        if !names.insert(o.name.as_str()) {
            return Err((format!("{key}.name"), format!("`{}` is used twice", o.name)));
        }
        if !(o
            .position
            .iter()
            .chain(&o.attitude_deg)
            .all(|v| v.is_finite()))
        {
            return Err((format!("{key}.position"), "must be finite".into()));
        }
        for (k, v) in o.position.iter().enumerate() {
            coordinate(&format!("{key}.position[{k}]"), *v)?;
        }
        let size = |name: &str, v: f64| extent(&format!("{key}.{name}"), v, name);
        match o.shape {
            ObstacleShape::Box { half_extents } => {
                for v in half_extents {
                    extent(&format!("{key}.half_extents"), v, "each half extent")?;
                }
            }
            ObstacleShape::Sphere { radius } => size("radius", radius)?,
            ObstacleShape::Cylinder {
                radius,
                half_height,
            }
            | ObstacleShape::Capsule {
                radius,
                half_height,
            } => {
                size("radius", radius)?;
                size("half_height", half_height)?;
            }
        }
    }
    Ok(())
}

/// Every sensor: a unique name, range, rate, noise and mounting.
fn sensors(w: &WorldSpec) -> Check {
    let mut names = std::collections::BTreeSet::new();
    for (i, c) in w.sensors.iter().enumerate() {
        let key = format!("world.sensor[{i}]");
        if !names.insert(c.name.as_str()) {
            return Err((format!("{key}.name"), format!("`{}` is used twice", c.name)));
        }
        extent(
            &format!("{key}.max_range"),
            c.max_range,
            "the maximum range",
        )?;
        positive(&format!("{key}.rate"), c.rate, "the update rate (Hz)")?;
        if !(c.noise_std.is_finite() && c.noise_std >= 0.0) {
            return Err((
                format!("{key}.noise_std"),
                format!("must be >= 0 m, got {}", c.noise_std),
            ));
        }
        if let crate::SensorKind::Sonar { beams, fov_deg } = c.kind {
            if !(1..=64).contains(&beams) {
                return Err((
                    format!("{key}.beams"),
                    format!("must be in 1..=64, got {beams}"),
                ));
            }
            if !(fov_deg > 0.0 && fov_deg <= 360.0) {
                return Err((
                    format!("{key}.fov_deg"),
                    format!("must be in (0, 360], got {fov_deg}"),
                ));
            }
        }
        if !c
            .position
            .iter()
            .chain(c.attitude_deg.iter().flatten())
            .all(|v| v.is_finite())
        {
            return Err((format!("{key}.position"), "must be finite".into()));
        }
    }
    Ok(())
}

/// A rectangular grid of finite numbers, at least 2 x 2.
fn grid(key: &str, g: &[Vec<f64>]) -> Check {
    let cols = g.first().map_or(0, Vec::len);
    if g.len() < 2 || cols < 2 {
        return Err((
            key.into(),
            format!("needs at least 2 x 2 depths, got {} x {cols}", g.len()),
        ));
    }
    if let Some(i) = g.iter().position(|row| row.len() != cols) {
        return Err((
            key.into(),
            format!(
                "row {} has {} depths, the first has {cols}",
                i + 1,
                g[i].len()
            ),
        ));
    }
    if g.iter()
        .flatten()
        .any(|v| !(v.is_finite() && v.abs() <= MAX_COORDINATE))
    {
        return Err((
            key.into(),
            format!("every depth must be finite and within {MAX_COORDINATE:e} m"),
        ));
    }
    Ok(())
}

fn times(path: &str, t: &[f64]) -> Check {
    if t.iter().any(|v| !v.is_finite()) || t.windows(2).any(|w| w[1] <= w[0]) {
        return Err((
            path.to_owned(),
            "times must be finite and increasing".into(),
        ));
    }
    Ok(())
}

/// `values` or `values_deg` (not both), one time per value, increasing.
fn table(path: &str, r: &TableReference, what: &str) -> Check {
    let n = r.values.len().max(r.values_deg.len());
    if n == 0 || (!r.values.is_empty() && !r.values_deg.is_empty()) {
        return Err((
            format!("{path}.values"),
            format!("{what} need `values` or `values_deg`, not both"),
        ));
    }
    if r.times.len() != n {
        return Err((
            format!("{path}.times"),
            format!("{} times for {n} values", r.times.len()),
        ));
    }
    times(&format!("{path}.times"), &r.times)
}

fn waypoints(path: &str, r: &WaypointsReference) -> Check {
    if r.waypoints.len() < 2 {
        return Err((
            format!("{path}.waypoints"),
            format!(
                "a path needs at least 2 waypoints, got {}",
                r.waypoints.len()
            ),
        ));
    }
    if r.waypoints.iter().flatten().any(|v| !v.is_finite()) {
        return Err((
            format!("{path}.waypoints"),
            "every waypoint must be finite".into(),
        ));
    }
    if let Some(i) = r
        .waypoints
        .windows(2)
        .position(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]) <= 0.0)
    {
        return Err((
            format!("{path}.waypoints"),
            format!("waypoints {} and {} are the same point", i + 1, i + 2),
        ));
    }
    for (k, v) in [("lookahead", r.lookahead), ("acceptance", r.acceptance)] {
        if let Some(v) = v {
            positive(&format!("{path}.{k}"), v, k)?;
        }
    }
    Ok(())
}

fn reference(path: &str, r: &Reference) -> Check {
    if let Some(w) = r.prefilter_omega() {
        positive(
            &format!("{path}.prefilter_omega"),
            w,
            "the prefilter bandwidth (rad/s)",
        )?;
    }
    match r {
        Reference::Constant(c) => {
            if c.value.is_some() == c.value_deg.is_some() {
                return Err((
                    format!("{path}.kind"),
                    "a constant reference needs `value` or `value_deg`".into(),
                ));
            }
            Ok(())
        }
        Reference::Steps(t) => table(path, t, "steps"),
        Reference::Piecewise(t) => table(path, t, "a piecewise reference"),
        Reference::Waypoints(w) => waypoints(path, w),
        Reference::Altitude(a) => positive(&format!("{path}.value"), a.value, "the altitude (m)"),
        Reference::Sine(sine) => {
            if sine.amplitude.is_some() == sine.amplitude_deg.is_some() {
                return Err((
                    format!("{path}.kind"),
                    "a sine needs `amplitude` or `amplitude_deg`".into(),
                ));
            }
            positive(&format!("{path}.period"), sine.period, "the period (s)")
        }
    }
}
