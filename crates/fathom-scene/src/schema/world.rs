//! `[world]`: the seabed, obstacles and range sensors, and how contacts push back.

use super::*;

/// What a collision does to the run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CollisionAction {
    /// The default: the contact pushes back (a spring-damper with friction at each contact
    /// point of the hull, in the equations of motion; docs/WORLD.md), and is recorded.
    #[default]
    Respond,
    /// Recorded as an event; the vehicle passes through and the run goes on.
    Record,
    /// Recorded, and the run stops there (a failed run, exit code 1).
    Stop,
}

/// How a contact pushes back (`on_collision = "respond"`), world-wide in `[world.contact]`
/// or per object (`contact = { ... }` on the seabed or an obstacle, over the world's).
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactSpec {
    /// Normal stiffness of each contact point of the hull (N/m); default: the vehicle's
    /// weight over 1 cm (`m g / 0.01`).
    pub stiffness: Option<f64>,
    /// Coefficient of restitution of an impact, in [0.01, 1]; default 0.5.
    pub restitution: Option<f64>,
    /// Coulomb friction coefficient mu >= 0; default 0.5.
    pub friction: Option<f64>,
    /// Sliding speed over which friction reaches mu F_n (m/s, the regularisation of
    /// Coulomb's law: mu F_n tanh(v / slip_speed)); default 0.01.
    pub slip_speed: Option<f64>,
}

impl ContactSpec {
    /// `self` with the keys it leaves unset taken from `base`.
    pub fn over(&self, base: &ContactSpec) -> ContactSpec {
        ContactSpec {
            stiffness: self.stiffness.or(base.stiffness),
            restitution: self.restitution.or(base.restitution),
            friction: self.friction.or(base.friction),
            slip_speed: self.slip_speed.or(base.slip_speed),
        }
    }
}

/// The default coefficient of restitution.
pub const DEFAULT_RESTITUTION: f64 = 0.5;
/// The default friction coefficient.
pub const DEFAULT_FRICTION: f64 = 0.5;
/// The default slip speed (m/s).
pub const DEFAULT_SLIP_SPEED: f64 = 0.01;
/// The default stiffness: the vehicle's weight over this penetration (m).
pub const DEFAULT_PENETRATION_SCALE: f64 = 0.01;

/// The world around the vehicle: everything in NED (x north, y east, z down, m).
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorldSpec {
    /// `respond` (default: the contact pushes back), `record` or `stop`.
    #[serde(default)]
    pub on_collision: CollisionAction,
    /// How contacts push back (for `respond`): stiffness, restitution, friction.
    #[serde(default, deserialize_with = "crate::table::one")]
    pub contact: ContactSpec,
    /// The seabed: flat, or a depth grid.
    #[serde(default, deserialize_with = "crate::table::opt")]
    pub seabed: Option<SeabedSpec>,
    /// Obstacles.
    #[serde(default, rename = "obstacle")]
    pub obstacles: Vec<ObstacleSpec>,
    /// Range sensors on the vehicle.
    #[serde(default, rename = "sensor", deserialize_with = "crate::table::many")]
    pub sensors: Vec<SensorSpec>,
}

/// The seabed: its shape, and how it pushes back.
#[derive(Debug, Clone, PartialEq)]
pub struct SeabedSpec {
    /// Flat, or a grid of depths.
    pub shape: SeabedShape,
    /// The seabed's contact, over `[world.contact]`.
    pub contact: ContactSpec,
}

/// The seabed's shape: `depth` for a flat one, `depths` or `csv` for a grid.
#[derive(Debug, Clone, PartialEq)]
pub enum SeabedShape {
    /// Flat at `depth` (m, down positive).
    Flat {
        /// The depth (m).
        depth: f64,
    },
    /// A grid of depths, given inline or read from a CSV file.
    Grid(DepthGrid),
}

/// A depth grid (m): `depths[i][j]` at north `x0 + i dx`, east `y0 + j dy`.
#[derive(Debug, Clone, PartialEq)]
pub struct DepthGrid {
    /// The depths (m, down positive), rows north, columns east.
    pub depths: Vec<Vec<f64>>,
    /// The CSV file the depths are read from (rows north, columns east, no header),
    /// relative to the scene file; `None` for depths given inline.
    pub csv: Option<PathBuf>,
    /// North of the grid's first row (m).
    pub x0: f64,
    /// East of the grid's first column (m).
    pub y0: f64,
    /// Row spacing, north (m).
    pub dx: f64,
    /// Column spacing, east (m).
    pub dy: f64,
    /// Each grid cell split into `subdivide` x `subdivide` cells by bilinear interpolation
    /// before it is triangulated (1: the grid as given).
    pub subdivide: usize,
}

/// The keys of a grid, beside `depths` or `csv`.
const GRID_KEYS: [&str; 5] = ["x0", "y0", "dx", "dy", "subdivide"];

impl<'de> Deserialize<'de> for SeabedSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let mut t = crate::tagged::Parts::read(d)?;
        let given: (Option<f64>, Option<Vec<Vec<f64>>>, Option<PathBuf>) =
            (t.opt("depth")?, t.opt("depths")?, t.opt("csv")?);
        let shape = match given {
            (Some(depth), None, None) => {
                if let Some(k) = GRID_KEYS.iter().find(|k| t.0.contains_key(**k)) {
                    return Err(D::Error::custom(format!(
                        "`{k}`: a flat seabed (`depth`) has no grid; give `depths` or `csv` for one"
                    )));
                }
                SeabedShape::Flat { depth }
            }
            (None, Some(depths), None) => SeabedShape::Grid(DepthGrid::take(&mut t, depths, None)?),
            (None, None, Some(csv)) => {
                SeabedShape::Grid(DepthGrid::take(&mut t, Vec::new(), Some(csv))?)
            }
            _ => {
                return Err(D::Error::custom(
                    "give one of `depth` (flat), `depths` (a grid) or `csv` (a grid file)",
                ));
            }
        };
        let contact = t
            .take("contact", || {
                Some(crate::table::Table(ContactSpec::default()))
            })?
            .0;
        t.finish(&[
            "depth",
            "depths",
            "csv",
            "x0",
            "y0",
            "dx",
            "dy",
            "subdivide",
            "contact",
        ])?;
        Ok(Self { shape, contact })
    }
}

impl DepthGrid {
    /// The grid's keys beside its depths.
    fn take<E: serde::de::Error>(
        t: &mut crate::tagged::Parts,
        depths: Vec<Vec<f64>>,
        csv: Option<PathBuf>,
    ) -> Result<Self, E> {
        let mut spacing = |name: &str| -> Result<f64, E> {
            t.opt(name)?
                .ok_or_else(|| E::custom(format!("a depth grid needs its spacing `{name}` (m)")))
        };
        let (dx, dy) = (spacing("dx")?, spacing("dy")?);
        Ok(Self {
            depths,
            csv,
            x0: t.take("x0", || Some(0.0))?,
            y0: t.take("y0", || Some(0.0))?,
            dx,
            dy,
            subdivide: t.take("subdivide", || Some(1))?,
        })
    }
}

/// An obstacle's shape by `shape`, with that shape's keys (m).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(tag = "shape", rename_all = "kebab-case", deny_unknown_fields)]
pub enum ObstacleShape {
    /// A box of `half_extents = [a, b, c]` along its x, y, z.
    Box {
        /// Half extents (m).
        half_extents: [f64; 3],
    },
    /// A sphere.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// A cylinder along its z axis.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Half its height (m).
        half_height: f64,
    },
    /// A capsule: a segment along its z axis, swept by a sphere.
    Capsule {
        /// Radius (m).
        radius: f64,
        /// Half the segment's length (m).
        half_height: f64,
    },
}

/// One obstacle with its pose in NED.
#[derive(Debug, Clone, PartialEq)]
pub struct ObstacleSpec {
    /// Name, reported in collision events.
    pub name: String,
    /// Centre in NED (m).
    pub position: [f64; 3],
    /// Attitude `[roll, pitch, yaw]` (deg, zyx as the vehicle's); default level.
    pub attitude_deg: [f64; 3],
    /// The shape and its size.
    pub shape: ObstacleShape,
    /// The obstacle's contact, over `[world.contact]`.
    pub contact: ContactSpec,
}

impl<'de> Deserialize<'de> for ObstacleSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let mut t = crate::tagged::Parts::read(d)?;
        Ok(Self {
            name: t.take("name", || None)?,
            position: t.take("position", || None)?,
            attitude_deg: t.take("attitude_deg", || Some([0.0; 3]))?,
            contact: t
                .take("contact", || {
                    Some(crate::table::Table(ContactSpec::default()))
                })?
                .0,
            shape: t.kind("shape", None, "obstacle")?,
        })
    }
}

/// Default sonar beams.
pub fn default_beams() -> usize {
    5
}
/// Default sonar fan width (deg).
pub fn default_fov_deg() -> f64 {
    60.0
}
/// Default sensor update rate (Hz).
pub const DEFAULT_SENSOR_RATE: f64 = 10.0;

/// Range sensor kinds, with each kind's keys.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum SensorKind {
    /// One ray, down by default.
    Altimeter {},
    /// A horizontal fan of `beams` rays over `fov_deg`, forward by default.
    Sonar {
        /// Number of beams (default 5).
        #[serde(default = "default_beams")]
        beams: usize,
        /// The fan's width (deg, default 60).
        #[serde(default = "default_fov_deg")]
        fov_deg: f64,
    },
}

/// A range sensor: rays from a mounting pose on the body.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorSpec {
    /// Name (unique).
    pub name: String,
    /// Mounting position in the body frame (m); default the origin.
    pub position: [f64; 3],
    /// Mounting attitude `[roll, pitch, yaw]` (deg) of the sensor frame, whose x axis is the
    /// boresight; default: pitch -90 (down) for an altimeter, 0 (forward) for a sonar.
    pub attitude_deg: Option<[f64; 3]>,
    /// Maximum range (m).
    pub max_range: f64,
    /// Update rate (Hz); default [`DEFAULT_SENSOR_RATE`].
    pub rate: f64,
    /// Standard deviation of the range noise (m), Gaussian, seeded; default 0.
    pub noise_std: f64,
    /// Seed of the noise.
    pub seed: u64,
    /// The kind and its keys.
    pub kind: SensorKind,
}

impl SensorSpec {
    /// `true` for an altimeter.
    pub fn is_altimeter(&self) -> bool {
        matches!(self.kind, SensorKind::Altimeter {})
    }
}

impl<'de> Deserialize<'de> for SensorSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let mut t = crate::tagged::Parts::read(d)?;
        Ok(Self {
            name: t.take("name", || None)?,
            position: t.take("position", || Some([0.0; 3]))?,
            attitude_deg: t.take("attitude_deg", || Some(None))?,
            max_range: t.take("max_range", || None)?,
            rate: t.take("rate", || Some(DEFAULT_SENSOR_RATE))?,
            noise_std: t.take("noise_std", || Some(0.0))?,
            seed: t.take("seed", || Some(0))?,
            kind: t.kind("kind", None, "sensor")?,
        })
    }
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

impl WorldSpec {
    /// Every contact law, the seabed, the obstacles and the sensors in range.
    pub(super) fn check(&self) -> Check {
        self.contact.check("world.contact")?;
        if let Some(b) = &self.seabed {
            b.contact.check("world.seabed.contact")?;
            b.shape.check("world.seabed")?;
        }
        for (i, o) in self.obstacles.iter().enumerate() {
            o.contact.check(&format!("world.obstacle[{i}].contact"))?;
        }
        obstacles(self)?;
        sensors(self)
    }
}

/// The largest contact stiffness per point (N/m).
const MAX_STIFFNESS: f64 = 1e9;

impl ContactSpec {
    /// A contact law's keys in range.
    fn check(&self, key: &str) -> Check {
        let c = self;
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
}

impl SeabedShape {
    /// A flat depth, or a grid, in range.
    fn check(&self, key: &str) -> Check {
        let g = match self {
            SeabedShape::Flat { depth } => return coordinate(&format!("{key}.depth"), *depth),
            SeabedShape::Grid(g) => g,
        };
        extent(&format!("{key}.dx"), g.dx, "the grid spacing")?;
        extent(&format!("{key}.dy"), g.dy, "the grid spacing")?;
        coordinate(&format!("{key}.x0"), g.x0)?;
        coordinate(&format!("{key}.y0"), g.y0)?;
        if !(1..=64).contains(&g.subdivide) {
            return Err((
                format!("{key}.subdivide"),
                format!("must be in 1..=64, got {}", g.subdivide),
            ));
        }
        let depths = if g.csv.is_some() { "csv" } else { "depths" };
        grid(&format!("{key}.{depths}"), &g.depths)?;
        let cells = (g.depths.len() - 1) * (g.depths[0].len() - 1) * g.subdivide.pow(2);
        if cells > MAX_CELLS {
            return Err((
                format!("{key}.subdivide"),
                format!("the grid would have {cells} cells, more than {MAX_CELLS}"),
            ));
        }
        Ok(())
    }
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
