//! The rapier3d/parry3d world: the seabed, obstacles, the vehicle's kinematic body, contacts
//! and range sensors.
//!
//! # Frames
//! The rapier world frame *is* the NED earth frame: x north, y east, z down (a right-handed
//! frame, so no axis is flipped). Poses go from `eta = [x y z phi theta psi]` to rapier in
//! [`ned_pose`] and nowhere else. Two shapes are defined by parry in its own conventions and
//! turned once, when they are built:
//! - the heightfield, whose heights are along its local +y and whose grid spans its local
//!   x (columns) and z (rows): rotated by -90 deg about x, local x -> north, local z -> east,
//!   local +y -> up (-z), so a height is minus a depth (see [`seabed_grid`]);
//! - the cylinder, whose axis is its local y: rotated by +90 deg about x so that its axis is
//!   the obstacle's z, as the scene says.
//!
//! # Per step
//! The Fossen integrator owns the motion. [`World::set_pose`] moves the vehicle's kinematic
//! rapier body to the integrated pose; [`World::contacts`] first compares the hull's bounding
//! sphere with each object's bounds (the seabed's shallowest depth under the vehicle, the
//! obstacles' boxes) and runs parry's narrow phase only on what could touch; the sensors
//! cast rays through rapier's query pipeline at their own rates.

use fathom_scene::{
    CollisionAction, ContactSpec, ObstacleShape, ObstacleSpec, SeabedShape, SeabedSpec, SensorKind,
    SensorSpec, WorldSpec,
};
use parry3d_f64::glamx::{DQuat, EulerRot};
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::query::{self, Ray};
use parry3d_f64::shape::{Ball, Capsule, ConvexPolyhedron, Cuboid, Cylinder, HalfSpace};
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::SeedableRng;
use rapier3d_f64::prelude::{
    BroadPhaseBvh, ColliderBuilder, ColliderHandle, ColliderSet, CollisionPipeline, IslandManager,
    NarrowPhase, QueryFilter, RigidBodyBuilder, RigidBodyHandle, RigidBodySet, SharedShape,
};

use crate::SimError;
use crate::contact::{ContactLaw, ContactResponse, Surface, substeps};
use crate::environment::standard_normal;
pub(crate) use crate::geometry::Bound;
pub use crate::geometry::{Grid, Mesh, ned_pose, seabed_grid};

struct Object {
    name: String,
    bound: Bound,
    collider: ColliderHandle,
    touching: bool,
    /// What its contact points probe, and its contact law's keys (over the world's).
    surface: Surface,
    contact: ObjectContact,
}

/// One object's contact law as the scene gives it: its own keys over `[world.contact]`,
/// and the key an error about its stiffness points at.
#[derive(Debug, Clone, Default)]
pub struct ObjectContact {
    /// The merged keys.
    pub contact: ContactSpec,
    /// `world.seabed.contact.stiffness` when the object sets it, else
    /// `world.contact.stiffness`.
    pub stiffness_key: String,
}

/// Each object's contact law, in the world's order (the seabed, then the obstacles).
pub fn object_contacts(spec: &WorldSpec) -> Vec<ObjectContact> {
    let seabed = spec
        .seabed
        .iter()
        .map(|b| ("world.seabed".to_owned(), &b.contact));
    let obstacles = spec
        .obstacles
        .iter()
        .enumerate()
        .map(|(i, o)| (format!("world.obstacle[{i}]"), &o.contact));
    seabed
        .chain(obstacles)
        .map(|(table, own)| ObjectContact {
            contact: own.over(&spec.contact),
            stiffness_key: match own.stiffness {
                Some(_) => format!("{table}.contact.stiffness"),
                None => "world.contact.stiffness".to_owned(),
            },
        })
        .collect()
}

/// Refuse a contact law the step `h` (s) cannot resolve, for a vehicle of mass `mass` (kg)
/// under gravity `g` whose hull has `points` contact points: the check of
/// [`World::respond`], without building the world.
pub fn check_contact(
    spec: &WorldSpec,
    points: usize,
    mass: f64,
    g: f64,
    h: f64,
) -> Result<(), SimError> {
    for c in object_contacts(spec) {
        let k = ContactLaw::stiffness_of(&c.contact, mass, g);
        substeps(k, mass, points, h).map_err(|m| world_err(c.stiffness_key, m))?;
    }
    Ok(())
}

/// A contact that began: the vehicle touched `object`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Contact {
    /// Time (s).
    pub t: f64,
    /// The object's name (`seabed` for the seabed).
    pub object: String,
    /// The contact point on the object, NED (m).
    pub point: [f64; 3],
    /// Penetration depth (m, >= 0).
    pub penetration: f64,
}

/// One range sensor's rays and state.
struct Sensor {
    /// An altimeter (else a sonar).
    altimeter: bool,
    /// Origin in the body frame (m).
    origin: Vector,
    /// Unit ray directions in the body frame.
    directions: Vec<Vector>,
    max_range: f64,
    period: f64,
    next: f64,
    noise_std: f64,
    rng: ChaCha8Rng,
}

/// Where a sensor's rays start and point, in the body frame, for drawing them.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorGeometry {
    /// Name.
    pub name: String,
    /// Origin (m, body).
    pub origin: [f64; 3],
    /// Unit directions (body).
    pub directions: Vec<[f64; 3]>,
    /// Maximum range (m).
    pub max_range: f64,
}

/// The static geometry for a recording: seabed and obstacle meshes (NED) and the sensors.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WorldGeometry {
    /// Named meshes in NED: `seabed` and each obstacle.
    pub meshes: Vec<(String, Mesh)>,
    /// The range sensors.
    pub sensors: Vec<SensorGeometry>,
}

/// The world of a run.
pub struct World {
    bodies: RigidBodySet,
    colliders: ColliderSet,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    vehicle: RigidBodyHandle,
    /// The hull's convex parts, in body axes.
    hull: Vec<ConvexPolyhedron>,
    /// Radius of the hull's bounding sphere about the body origin (m).
    hull_radius: f64,
    pose: Pose,
    objects: Vec<Object>,
    sensors: Vec<Sensor>,
    /// The latest reading of every ray, in sensor order (m; NaN: no return).
    ranges: Vec<f64>,
    /// What a collision does.
    pub on_collision: CollisionAction,
    geometry: WorldGeometry,
    /// The contact response, once [`World::respond`] set it up.
    response: Option<ContactResponse>,
}

fn world_err(key: String, message: impl Into<String>) -> SimError {
    SimError::Scene {
        key,
        message: message.into(),
    }
}

fn mesh_of(vertices: &[Vector], triangles: &[[u32; 3]], pose: &Pose) -> Mesh {
    (
        vertices
            .iter()
            .map(|v| {
                let p = pose.transform_point(*v);
                [p.x, p.y, p.z]
            })
            .collect(),
        triangles.to_vec(),
    )
}

/// Unit directions of a sensor in the body frame.
fn sensor_directions(s: &SensorSpec) -> Vec<Vector> {
    let [roll, pitch, yaw] = s.attitude_deg.unwrap_or(match s.kind {
        SensorKind::Altimeter {} => [0.0, -90.0, 0.0],
        SensorKind::Sonar { .. } => [0.0, 0.0, 0.0],
    });
    let mount = DQuat::from_euler(
        EulerRot::ZYX,
        yaw.to_radians(),
        pitch.to_radians(),
        roll.to_radians(),
    );
    let fan: Vec<f64> = match s.kind {
        SensorKind::Altimeter {} => vec![0.0],
        SensorKind::Sonar { beams, fov_deg } => {
            let n = beams;
            let fov = fov_deg.to_radians();
            if n == 1 {
                vec![0.0]
            } else {
                (0..n)
                    .map(|k| -fov / 2.0 + fov * k as f64 / (n - 1) as f64)
                    .collect()
            }
        }
    };
    fan.into_iter()
        .map(|a| mount * Vector::new(a.cos(), a.sin(), 0.0))
        .collect()
}

/// The static part of a world while it is built: the fixed colliders, the objects they
/// stand for, and their drawn geometry.
struct Builder {
    bodies: RigidBodySet,
    colliders: ColliderSet,
    ground: RigidBodyHandle,
    objects: Vec<Object>,
    geometry: WorldGeometry,
}

impl Builder {
    fn new() -> Self {
        let mut bodies = RigidBodySet::new();
        let ground = bodies.insert(RigidBodyBuilder::fixed());
        Self {
            bodies,
            colliders: ColliderSet::new(),
            ground,
            objects: Vec::new(),
            geometry: WorldGeometry::default(),
        }
    }

    fn add(&mut self, name: &str, shape: SharedShape, pose: Pose, bound: Bound) {
        let surface = match &bound {
            Bound::Flat(depth) => Surface::Flat(*depth),
            Bound::Grid(g) => Surface::Grid(g.clone()),
            Bound::Box(aabb) => Surface::Solid {
                shape: shape.clone(),
                pose,
                aabb: *aabb,
            },
        };
        let collider = self.colliders.insert_with_parent(
            ColliderBuilder::new(shape).position(pose),
            self.ground,
            &mut self.bodies,
        );
        self.objects.push(Object {
            name: name.to_owned(),
            bound,
            collider,
            touching: false,
            surface,
            contact: ObjectContact::default(),
        });
    }

    /// A flat seabed (a half-space, drawn as a 2 km square) or a depth grid (a heightfield).
    fn seabed(&mut self, b: &SeabedSpec) {
        let g = match &b.shape {
            SeabedShape::Grid(g) => g,
            &SeabedShape::Flat { depth } => {
                // Outward normal up (-z), through the point at the seabed depth.
                let pose = Pose::from_translation(Vector::new(0.0, 0.0, depth));
                let shape = SharedShape::new(HalfSpace::new(Vector::new(0.0, 0.0, -1.0)));
                self.add("seabed", shape, pose, Bound::Flat(depth));
                let h = 1000.0;
                let square = vec![
                    [-h, -h, depth],
                    [h, -h, depth],
                    [h, h, depth],
                    [-h, h, depth],
                ];
                self.geometry
                    .meshes
                    .push(("seabed".into(), (square, vec![[0, 1, 2], [0, 2, 3]])));
                return;
            }
        };
        let grid = Grid {
            x0: g.x0,
            y0: g.y0,
            dx: g.dx,
            dy: g.dy,
            depths: g.depths.clone(),
        }
        .subdivided(g.subdivide);
        let (field, pose) = seabed_grid(&grid);
        let (v, t) = field.to_trimesh();
        self.geometry
            .meshes
            .push(("seabed".into(), mesh_of(&v, &t, &pose)));
        self.add("seabed", SharedShape::new(field), pose, Bound::Grid(grid));
    }

    /// An obstacle at its pose.
    fn obstacle(&mut self, o: &ObstacleSpec) {
        let [roll, pitch, yaw] = o.attitude_deg.map(f64::to_radians);
        let [x, y, z] = o.position;
        let pose = ned_pose(&[x, y, z, roll, pitch, yaw]);
        let (shape, local, mesh) = obstacle_shape(o, &pose);
        let at = pose * local;
        let bound = Bound::Box(shape.compute_aabb(&at));
        self.geometry.meshes.push((o.name.clone(), mesh));
        self.add(&o.name, shape, at, bound);
    }
}

/// An obstacle's parry shape, its pose in the obstacle frame, and its drawn mesh.
fn obstacle_shape(o: &ObstacleSpec, pose: &Pose) -> (SharedShape, Pose, Mesh) {
    match o.shape {
        ObstacleShape::Box { half_extents: h } => {
            let s = Cuboid::new(Vector::new(h[0], h[1], h[2]));
            let (v, t) = s.to_trimesh();
            (SharedShape::new(s), Pose::IDENTITY, mesh_of(&v, &t, pose))
        }
        ObstacleShape::Sphere { radius } => {
            let s = Ball::new(radius);
            let (v, t) = s.to_trimesh(16, 32);
            (SharedShape::new(s), Pose::IDENTITY, mesh_of(&v, &t, pose))
        }
        ObstacleShape::Cylinder {
            radius,
            half_height,
        } => {
            let s = Cylinder::new(half_height, radius);
            // parry's cylinder axis is its local y; the scene's is z.
            let local = Pose::from_rotation(DQuat::from_rotation_x(std::f64::consts::FRAC_PI_2));
            let (v, t) = s.to_trimesh(32);
            (
                SharedShape::new(s),
                local,
                mesh_of(&v, &t, &(*pose * local)),
            )
        }
        ObstacleShape::Capsule {
            radius,
            half_height,
        } => {
            let s = Capsule::new_z(half_height, radius);
            let (v, t) = s.to_trimesh(16, 16);
            (SharedShape::new(s), Pose::IDENTITY, mesh_of(&v, &t, pose))
        }
    }
}

/// A sensor's rays and what is drawn of it.
fn sensor(s: &SensorSpec) -> (Sensor, SensorGeometry) {
    let directions = sensor_directions(s);
    let geometry = SensorGeometry {
        name: s.name.clone(),
        origin: s.position,
        directions: directions.iter().map(|d| [d.x, d.y, d.z]).collect(),
        max_range: s.max_range,
    };
    let sensor = Sensor {
        altimeter: s.is_altimeter(),
        origin: Vector::new(s.position[0], s.position[1], s.position[2]),
        directions,
        max_range: s.max_range,
        period: 1.0 / s.rate,
        next: 0.0,
        noise_std: s.noise_std,
        rng: ChaCha8Rng::seed_from_u64(s.seed),
    };
    (sensor, geometry)
}

impl World {
    /// Build the world of `spec` around a vehicle whose hull has the convex parts `hull`
    /// (body axes).
    pub fn new(spec: &WorldSpec, hull: Vec<ConvexPolyhedron>) -> Result<Self, SimError> {
        let mut b = Builder::new();
        if let Some(seabed) = &spec.seabed {
            b.seabed(seabed);
        }
        for o in &spec.obstacles {
            b.obstacle(o);
        }
        // One object per seabed and obstacle, in the same order.
        for (o, c) in b.objects.iter_mut().zip(object_contacts(spec)) {
            o.contact = c;
        }
        let Builder {
            mut bodies,
            mut colliders,
            objects,
            mut geometry,
            ..
        } = b;
        let hull_radius = hull
            .iter()
            .flat_map(|part| part.points())
            .map(|p| p.length())
            .fold(0.0, f64::max);
        let vehicle = bodies.insert(RigidBodyBuilder::kinematic_position_based());
        let compound = SharedShape::compound(
            hull.iter()
                .map(|part| (Pose::IDENTITY, SharedShape::new(part.clone())))
                .collect(),
        );
        colliders.insert_with_parent(ColliderBuilder::new(compound), vehicle, &mut bodies);
        let (sensors, drawn): (Vec<Sensor>, Vec<SensorGeometry>) =
            spec.sensors.iter().map(sensor).unzip();
        geometry.sensors = drawn;
        let n_rays = sensors.iter().map(|s| s.directions.len()).sum();
        // One collision-detection pass builds rapier's broad-phase BVH over the static
        // colliders; they never move, so it is not run again.
        let mut broad_phase = BroadPhaseBvh::new();
        let mut narrow_phase = NarrowPhase::new();
        CollisionPipeline::new().step(
            0.0,
            &mut IslandManager::new(),
            &mut broad_phase,
            &mut narrow_phase,
            &mut bodies,
            &mut colliders,
            &(),
            &(),
        );
        Ok(Self {
            bodies,
            colliders,
            broad_phase,
            narrow_phase,
            vehicle,
            hull,
            hull_radius,
            pose: Pose::IDENTITY,
            objects,
            sensors,
            ranges: vec![f64::NAN; n_rays],
            on_collision: spec.on_collision,
            geometry,
            response: None,
        })
    }

    /// Whether a contact ends the run (`on_collision = "stop"`).
    pub fn stops_on_contact(&self) -> bool {
        self.on_collision == CollisionAction::Stop
    }

    /// Make contacts push back (`on_collision = "respond"`): the hull's contact points
    /// `skin` (body axes) on a vehicle of mass `mass` (kg) under gravity `g`, integrated at
    /// the step `h` (s). A stiffness too high for the step is an error at its key.
    pub fn respond(
        &mut self,
        skin: Vec<Vector>,
        mass: f64,
        g: f64,
        h: f64,
    ) -> Result<(), SimError> {
        let objects = self
            .objects
            .iter()
            .map(|o| {
                let law = ContactLaw::new(&o.contact.contact, mass, g);
                (o.surface.clone(), o.bound.clone(), law)
            })
            .collect();
        let response = ContactResponse::new(skin, mass, objects, h).map_err(|(i, message)| {
            world_err(self.objects[i].contact.stiffness_key.clone(), message)
        })?;
        self.response = Some(response);
        Ok(())
    }

    /// The contact response, when contacts push back.
    pub fn response(&self) -> Option<&ContactResponse> {
        self.response.as_ref()
    }

    /// The contact response, to settle after a step.
    pub fn response_mut(&mut self) -> Option<&mut ContactResponse> {
        self.response.as_mut()
    }

    /// The static geometry, for recorders.
    pub fn geometry(&self) -> &WorldGeometry {
        &self.geometry
    }

    /// Move the vehicle's kinematic body to `eta` (NED, rad).
    pub fn set_pose(&mut self, eta: &[f64; 6]) {
        self.pose = ned_pose(eta);
        if let Some(b) = self.bodies.get_mut(self.vehicle) {
            b.set_position(self.pose, false);
        }
    }

    /// Contacts that began at this pose (a contact is reported once, when it starts; it can
    /// start again after the vehicle has left the object).
    pub fn contacts(&mut self, t: f64) -> Vec<Contact> {
        // Responding, the contact points say when a contact began (also one that began
        // and ended within a step's substeps).
        if let Some(r) = self.response.as_mut() {
            return r
                .take_began()
                .into_iter()
                .map(|(i, point, penetration)| Contact {
                    t,
                    object: self.objects[i].name.clone(),
                    point,
                    penetration,
                })
                .collect();
        }
        let c = self.pose.translation;
        let r = self.hull_radius;
        let mut began = Vec::new();
        for o in &mut self.objects {
            // Skip what cannot touch the hull's bounding sphere.
            if !o.bound.near(c, r) {
                o.touching = false;
                continue;
            }
            let Some(co) = self.colliders.get(o.collider) else {
                continue;
            };
            // The object first: parry 0.31's convex-halfspace contact (hull first) applies
            // the relative pose the wrong way round; halfspace-first is right.
            // The deepest contact over the hull's parts.
            let hit = self
                .hull
                .iter()
                .filter_map(|part| {
                    query::contact(co.position(), co.shape(), &self.pose, part, 0.0)
                        .ok()
                        .flatten()
                })
                .filter(|k| k.dist <= 0.0)
                .min_by(|a, b| a.dist.total_cmp(&b.dist));
            match hit {
                Some(k) if !o.touching => {
                    o.touching = true;
                    began.push(Contact {
                        t,
                        object: o.name.clone(),
                        point: [k.point1.x, k.point1.y, k.point1.z],
                        penetration: -k.dist,
                    });
                }
                Some(_) => {}
                None => o.touching = false,
            }
        }
        began
    }

    /// Update the sensors whose time has come (rays from the current pose). Returns `true`
    /// when a reading changed.
    pub fn scan(&mut self, t: f64) -> bool {
        let query = self.broad_phase.as_query_pipeline(
            self.narrow_phase.query_dispatcher(),
            &self.bodies,
            &self.colliders,
            QueryFilter::default().exclude_rigid_body(self.vehicle),
        );
        let mut k = 0;
        let mut changed = false;
        for s in &mut self.sensors {
            let due = t + 1e-9 >= s.next;
            if due {
                s.next += s.period * ((t + 1e-9 - s.next) / s.period).floor().max(0.0) + s.period;
            }
            for d in &s.directions {
                if due {
                    let origin = self.pose.transform_point(s.origin);
                    let dir = self.pose.transform_vector(*d);
                    let range = query
                        .cast_ray(&Ray::new(origin, dir), s.max_range, true)
                        .map_or(f64::NAN, |(_, toi)| toi);
                    let noise = if s.noise_std > 0.0 {
                        s.noise_std * standard_normal(&mut s.rng)
                    } else {
                        0.0
                    };
                    // No return stays NaN (f64::max would turn it into 0).
                    self.ranges[k] = if range.is_finite() {
                        (range + noise).max(0.0)
                    } else {
                        f64::NAN
                    };
                    changed = true;
                }
                k += 1;
            }
        }
        changed
    }

    /// The index in [`World::ranges`] of the altimeter `name`, or of the first altimeter.
    pub fn altimeter_ray(&self, name: Option<&str>) -> Option<usize> {
        let mut ray = 0;
        for (s, g) in self.sensors.iter().zip(&self.geometry.sensors) {
            if s.altimeter && name.is_none_or(|n| n == g.name) {
                return Some(ray);
            }
            ray += s.directions.len();
        }
        None
    }

    /// The latest range of every ray, sensors in scene order (m; NaN: nothing within range).
    pub fn ranges(&self) -> &[f64] {
        &self.ranges
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use parry3d_f64::shape::HeightField;

    fn grid() -> Grid {
        Grid {
            x0: -10.0,
            y0: 5.0,
            dx: 10.0,
            dy: 20.0,
            depths: vec![
                vec![50.0, 52.0, 60.0],
                vec![48.0, 55.0, 58.0],
                vec![45.0, 47.0, 70.0],
            ],
        }
    }

    /// Depth of the heightfield straight below (x, y), by a ray cast on the parry shape.
    fn cast_depth(field: &HeightField, pose: &Pose, x: f64, y: f64) -> f64 {
        let ray = Ray::new(Vector::new(x, y, 0.0), Vector::new(0.0, 0.0, 1.0));
        use parry3d_f64::query::RayCast;
        field
            .cast_ray(pose, &ray, 1000.0, true)
            .expect("over the grid")
    }

    #[test]
    fn heightfield_is_the_grid_at_its_nodes_and_on_its_edges() {
        let g = grid();
        let (field, pose) = seabed_grid(&g);
        for i in 0..3 {
            for j in 0..3 {
                let (x, y) = (g.x0 + i as f64 * g.dx, g.y0 + j as f64 * g.dy);
                // A ray exactly on the outer boundary may miss: 1 um inside it.
                let inside = |v: f64, lo: f64, hi: f64| v.clamp(lo + 1e-6, hi - 1e-6);
                let (xi, yi) = (
                    inside(x, g.x0, g.x0 + 2.0 * g.dx),
                    inside(y, g.y0, g.y0 + 2.0 * g.dy),
                );
                let d = cast_depth(&field, &pose, xi, yi);
                assert!(
                    (d - g.bilinear(xi, yi)).abs() < 1e-6,
                    "node ({i}, {j}): {d}"
                );
                assert!((d - g.depths[i][j]).abs() < 1e-4, "node ({i}, {j}): {d}");
                // Half-way along the cell edges the triangulation is linear, as bilinear is
                // (1e-6: the 1 um step inside the boundary meets the twist).
                if i < 2 {
                    let d = cast_depth(&field, &pose, x + g.dx / 2.0, yi);
                    assert!((d - g.bilinear(x + g.dx / 2.0, yi)).abs() < 1e-6);
                }
                if j < 2 {
                    let d = cast_depth(&field, &pose, xi, y + g.dy / 2.0);
                    assert!((d - g.bilinear(xi, y + g.dy / 2.0)).abs() < 1e-6);
                }
            }
        }
    }

    #[test]
    fn inside_a_cell_the_heightfield_departs_from_bilinear_by_at_most_a_quarter_twist() {
        // Two triangles per cell against the bilinear patch: they differ by the twist
        // term, |d00 - d10 - d01 + d11| s t or (1-s)(1-t) <= twist / 4. Subdividing k times
        // divides the bound by k^2.
        for k in [1, 4] {
            let g = grid();
            let fine = g.subdivided(k);
            let (field, pose) = seabed_grid(&fine);
            let d = &g.depths;
            let twist = (0..2)
                .flat_map(|i| (0..2).map(move |j| (i, j)))
                .map(|(i, j)| (d[i][j] - d[i + 1][j] - d[i][j + 1] + d[i + 1][j + 1]).abs())
                .fold(0.0, f64::max);
            let bound = twist / 4.0 / (k * k) as f64 + 1e-9;
            let mut worst: f64 = 0.0;
            for a in 1..40 {
                for b in 1..40 {
                    let x = g.x0 + 2.0 * g.dx * a as f64 / 40.0;
                    let y = g.y0 + 2.0 * g.dy * b as f64 / 40.0;
                    let e = (cast_depth(&field, &pose, x, y) - g.bilinear(x, y)).abs();
                    worst = worst.max(e);
                }
            }
            assert!(worst <= bound, "k = {k}: {worst} > {bound}");
            assert!(worst > 0.0 || twist == 0.0);
        }
    }
}
