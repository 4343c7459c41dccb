//! The vehicle's hull as parry shapes: a body of revolution of the Myring profile (one
//! convex part) or two pontoons (two convex parts, a parry compound), and what its geometry
//! says about the model's mass, buoyancy and inertia.
//!
//! The same parts are used for contacts in the world and, as a triangle mesh, for the hull
//! drawn in the recording.

use fathom_model::MassProperties;
pub use fathom_model::hull::{Hull, HullProfile, Pontoons};
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::shape::{ConvexPolyhedron, Shape, SharedShape};

/// A hull as convex parts in body axes.
pub trait HullParts {
    /// Its convex parts (one for a body of revolution, one per pontoon).
    fn parts(&self) -> Vec<ConvexPolyhedron>;
    /// The parts below the body plane `z = waterline` (all of it when `None`): what
    /// displaces water.
    fn submerged_parts(&self, waterline: Option<f64>) -> Vec<ConvexPolyhedron>;
    /// The contact points of the hull (body axes): where a contact pushes back
    /// (crate::contact). A body of revolution: 12 sections of 8 points and the two tips;
    /// a box: its corners, edge midpoints and face centres; pontoons: 12 sections of their
    /// keel, bilges and deck edges each.
    fn contact_points(&self) -> Vec<Vector>;
    /// The parts as one parry compound shape.
    fn compound(&self) -> SharedShape {
        SharedShape::compound(
            self.parts()
                .into_iter()
                .map(|p| (Pose::IDENTITY, SharedShape::new(p)))
                .collect(),
        )
    }
    /// One triangle mesh of every part, for drawing.
    fn trimesh(&self) -> (Vec<Vector>, Vec<[u32; 3]>) {
        let (mut vertices, mut triangles) = (Vec::new(), Vec::new());
        for part in self.parts() {
            let (v, t) = part.to_trimesh();
            let base = vertices.len() as u32;
            vertices.extend(v);
            triangles.extend(
                t.into_iter()
                    .map(|[a, b, c]| [a + base, b + base, c + base]),
            );
        }
        (vertices, triangles)
    }
}

impl HullParts for Hull {
    fn parts(&self) -> Vec<ConvexPolyhedron> {
        match self {
            Hull::Revolution(h) => vec![h.shape()],
            Hull::Catamaran(p) => [-1.0, 1.0]
                .map(|side| pontoon_shape(p, side, None))
                .to_vec(),
            Hull::Box(b) => vec![clip(&box_corners(b), None)],
        }
    }
    fn contact_points(&self) -> Vec<Vector> {
        match self {
            Hull::Revolution(h) => h.surface_points(12, 8),
            Hull::Catamaran(p) => [-1.0, 1.0]
                .into_iter()
                .flat_map(|side| pontoon_contact_points(p, side))
                .collect(),
            Hull::Box(b) => {
                let (l, w, h) = (b.length / 2.0, b.width / 2.0, b.height / 2.0);
                let mut pts = Vec::with_capacity(26);
                for i in [-1.0, 0.0, 1.0] {
                    for j in [-1.0, 0.0, 1.0] {
                        for k in [-1.0, 0.0, 1.0] {
                            // The centre is inside: only points on the surface.
                            if i != 0.0 || j != 0.0 || k != 0.0 {
                                pts.push(Vector::new(i * l, j * w, k * h));
                            }
                        }
                    }
                }
                pts
            }
        }
    }
    fn submerged_parts(&self, waterline: Option<f64>) -> Vec<ConvexPolyhedron> {
        match self {
            Hull::Revolution(h) => vec![clip(&h.surface_points(48, 32), waterline)],
            Hull::Catamaran(p) => [-1.0, 1.0]
                .map(|side| pontoon_shape(p, side, waterline))
                .to_vec(),
            Hull::Box(b) => vec![clip(&box_corners(b), waterline)],
        }
    }
}

/// The eight corners of a box centred on the CO.
fn box_corners(b: &fathom_model::hull::HullBox) -> Vec<Vector> {
    let (l, w, h) = (b.length / 2.0, b.width / 2.0, b.height / 2.0);
    let mut pts = Vec::with_capacity(8);
    for sx in [-1.0, 1.0] {
        for sy in [-1.0, 1.0] {
            for sz in [-1.0, 1.0] {
                pts.push(Vector::new(sx * l, sy * w, sz * h));
            }
        }
    }
    pts
}

/// The convex hull of `points` with those above `z = waterline` moved down onto it: the
/// submerged part exactly where the body is no wider above the waterline than at it, a
/// bound from above otherwise (for a body of revolution floating above its axis).
fn clip(points: &[Vector], waterline: Option<f64>) -> ConvexPolyhedron {
    let pts: Vec<Vector> = match waterline {
        None => points.to_vec(),
        Some(w) => points
            .iter()
            .map(|p| Vector::new(p.x, p.y, p.z.max(w)))
            .collect(),
    };
    ConvexPolyhedron::from_convex_hull(&pts).expect("a hull part has a 3D convex hull")
}

/// The pontoon on `side` (-1 port, +1 starboard) as the convex hull of 48 stations of its
/// sections, each `2 x 13` points from the deck (or `waterline`, if given) to the keel.
pub fn pontoon_shape(p: &Pontoons, side: f64, waterline: Option<f64>) -> ConvexPolyhedron {
    // Above the keel, so that the part keeps a volume however high the waterline.
    let top = waterline
        .map_or(-p.freeboard, |w| w.max(-p.freeboard))
        .min(0.999 * p.draft);
    let mut pts = Vec::new();
    let stations = 48;
    for i in 0..=stations {
        let x = -p.length / 2.0 * (std::f64::consts::PI * i as f64 / stations as f64).cos();
        for j in 0..=12 {
            // Cosine-spaced depths, fine near the keel and the deck.
            let f = 0.5 - 0.5 * (std::f64::consts::PI * j as f64 / 12.0).cos();
            let z = top + f * (p.draft - top);
            let b = p.half_width(x, z).max(1e-4 * p.beam);
            for s in [-1.0, 1.0] {
                pts.push(Vector::new(x, side * p.y_offset + s * b, z));
            }
        }
    }
    ConvexPolyhedron::from_convex_hull(&pts).expect("a pontoon has a 3D convex hull")
}

/// Contact points of the pontoon on `side`: 12 cosine-spaced sections, each at the keel
/// and both sides at the keel, the mid-draft and the deck.
fn pontoon_contact_points(p: &Pontoons, side: f64) -> Vec<Vector> {
    let mut pts = Vec::new();
    let stations = 12;
    for i in 0..=stations {
        let x = -p.length / 2.0 * (std::f64::consts::PI * i as f64 / stations as f64).cos();
        for z in [p.draft, 0.5 * (p.draft - p.freeboard), -p.freeboard] {
            let b = p.half_width(x, z).max(1e-4 * p.beam);
            for s in [-1.0, 1.0] {
                pts.push(Vector::new(x, side * p.y_offset + s * b, z));
            }
        }
    }
    pts
}

/// The parry side of a [`HullProfile`].
pub trait HullShape {
    /// Points on the surface: `stations` sections from tail to nose (cosine-spaced, so the
    /// nose and tail are resolved), `sides` points each, body axes (x forward, y starboard,
    /// z down).
    fn surface_points(&self, stations: usize, sides: usize) -> Vec<Vector>;
    /// The convex hull of 48 sections of 32 points: the shape for contacts and drawing.
    fn shape(&self) -> ConvexPolyhedron;
}

impl HullShape for HullProfile {
    /// Points on the surface: `stations` sections from tail to nose (cosine-spaced, so the
    /// nose and tail are resolved), `sides` points each, body axes (x forward, y starboard,
    /// z down).
    fn surface_points(&self, stations: usize, sides: usize) -> Vec<Vector> {
        let l = self.length();
        let mut pts = Vec::with_capacity(stations * sides + 2);
        pts.push(Vector::new(-l / 2.0, 0.0, 0.0));
        pts.push(Vector::new(l / 2.0, 0.0, 0.0));
        for i in 1..stations {
            let x = -l / 2.0 * (std::f64::consts::PI * i as f64 / stations as f64).cos();
            let r = self.radius(x);
            if r <= 0.0 {
                continue;
            }
            for j in 0..sides {
                let a = 2.0 * std::f64::consts::PI * j as f64 / sides as f64;
                pts.push(Vector::new(x, r * a.cos(), r * a.sin()));
            }
        }
        pts
    }

    /// The convex hull of 48 sections of 32 points: the shape for contacts and drawing.
    fn shape(&self) -> ConvexPolyhedron {
        ConvexPolyhedron::from_convex_hull(&self.surface_points(48, 32))
            .expect("a body of revolution with positive radius has a 3D convex hull")
    }
}

/// What the hull's geometry says, next to the model's parameters.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct HullCheck {
    /// Displaced volume of the hull shape (m^3).
    pub volume: f64,
    /// Buoyancy of that volume, rho g V (N).
    pub geometric_buoyancy: f64,
    /// The model's buoyancy B (N).
    pub model_buoyancy: f64,
    /// The model's mass m (kg).
    pub model_mass: f64,
    /// Principal moments of inertia of the hull as a uniform solid of the model's mass,
    /// about its centroid, along x, y, z (kg m^2).
    pub geometric_inertia: [f64; 3],
    /// The model's I_x, I_y, I_z (kg m^2).
    pub model_inertia: [f64; 3],
}

/// Relative margin beyond which [`HullCheck::warnings`] reports the buoyancy.
pub const BUOYANCY_MARGIN: f64 = 0.10;
/// Relative margin beyond which [`HullCheck::warnings`] reports an inertia. Wider than the
/// buoyancy's: a real vehicle is not a uniform solid (batteries low, foam high).
pub const INERTIA_MARGIN: f64 = 0.30;

impl HullCheck {
    /// Compare the hull with the vehicle's mass properties: the volume below the
    /// waterline (all of it, submerged) against the buoyancy, the whole hull as a uniform
    /// solid against the inertia.
    pub fn of(hull: &Hull, m: &MassProperties) -> Self {
        let volume = hull
            .submerged_parts(m.waterline)
            .iter()
            .map(|p| p.mass_properties(1.0).mass())
            .sum::<f64>();
        let revolution = matches!(hull, Hull::Revolution(_));
        let mut check = Self::new(
            &hull.compound(),
            revolution,
            m.rho,
            m.g,
            m.mass,
            m.buoyancy,
            m.inertia,
        );
        check.volume = volume;
        check.geometric_buoyancy = m.rho * m.g * volume;
        check
    }

    /// Compare the hull `shape` (all of it submerged) with a model of mass `mass`,
    /// buoyancy `buoyancy`, inertia `inertia` in water of density `rho` under gravity `g`;
    /// `revolution` when it is a body of revolution along x (equal transverse moments).
    pub fn new(
        shape: &SharedShape,
        revolution: bool,
        rho: f64,
        g: f64,
        mass: f64,
        buoyancy: f64,
        inertia: [f64; 3],
    ) -> Self {
        let unit = shape.mass_properties(1.0);
        let volume = unit.mass();
        let solid = shape.mass_properties(mass / volume);
        // Principal axes of a body of revolution along x are the body axes; order them so.
        let frame = solid.principal_inertia_local_frame;
        let pi = solid.principal_inertia();
        let mut moments = [0.0; 3];
        for (k, m) in [pi.x, pi.y, pi.z].into_iter().enumerate() {
            let axis = frame
                * Vector::new(
                    f64::from(u8::from(k == 0)),
                    f64::from(u8::from(k == 1)),
                    f64::from(u8::from(k == 2)),
                );
            let along = [axis.x.abs(), axis.y.abs(), axis.z.abs()];
            let i = (0..3)
                .max_by(|&p, &q| along[p].total_cmp(&along[q]))
                .unwrap_or(k);
            moments[i] = m;
        }
        // The two transverse moments of a body of revolution are equal; a discretised hull
        // can swap its y and z principal axes, so pair them by size.
        if revolution && (moments[1] - moments[2]).abs() > 1e-9 * moments[1].abs() {
            let t = (moments[1] + moments[2]) / 2.0;
            moments[1] = t;
            moments[2] = t;
        }
        Self {
            volume,
            geometric_buoyancy: rho * g * volume,
            model_buoyancy: buoyancy,
            model_mass: mass,
            geometric_inertia: moments,
            model_inertia: inertia,
        }
    }

    /// One line per quantity that differs by more than its margin.
    pub fn warnings(&self) -> Vec<String> {
        let mut w = Vec::new();
        let rel = |a: f64, b: f64| (a - b) / b;
        let db = rel(self.geometric_buoyancy, self.model_buoyancy);
        if db.abs() > BUOYANCY_MARGIN {
            w.push(format!(
                "buoyancy: the hull displaces {:.4} m^3, rho g V = {:.1} N, but the model has B = {:.1} N ({:+.0} %, margin {:.0} %)",
                self.volume,
                self.geometric_buoyancy,
                self.model_buoyancy,
                100.0 * db,
                100.0 * BUOYANCY_MARGIN
            ));
        }
        for (k, axis) in ["I_x", "I_y", "I_z"].iter().enumerate() {
            let d = rel(self.geometric_inertia[k], self.model_inertia[k]);
            if d.abs() > INERTIA_MARGIN {
                w.push(format!(
                    "{axis}: the hull as a uniform solid of the model's mass has {:.2} kg m^2, the model {:.2} kg m^2 ({:+.0} %, margin {:.0} %)",
                    self.geometric_inertia[k],
                    self.model_inertia[k],
                    100.0 * d,
                    100.0 * INERTIA_MARGIN
                ));
            }
        }
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn myring_profile_is_continuous_and_closed() {
        let h = HullProfile::myring_remus(1.6, 0.19);
        assert!((h.length() - 1.6).abs() < 1e-12);
        assert!(h.radius(0.8).abs() < 1e-12, "nose tip");
        assert!(h.radius(-0.8).abs() < 1e-9, "tail tip");
        let (xa, xb) = (0.8 - h.a, 0.8 - h.a - h.b);
        for x in [xa, xb] {
            assert!(
                (h.radius(x + 1e-9) - h.radius(x - 1e-9)).abs() < 1e-6,
                "continuous at {x}"
            );
            assert!((h.radius(x) - 0.095).abs() < 1e-9);
        }
    }

    #[test]
    fn hull_volume_and_inertia_match_the_integrals_of_the_profile() {
        // Volume pi int r^2 dx and I_x = m/V * pi/2 int r^4 dx of the body of revolution, by
        // the midpoint rule; the convex hull of the discretised surface is within 1 %.
        let h = HullProfile::myring_remus(1.6, 0.19);
        let n = 20_000;
        let dx = h.length() / n as f64;
        let (mut v, mut ix) = (0.0, 0.0);
        for i in 0..n {
            let x = -0.8 + (i as f64 + 0.5) * dx;
            let r = h.radius(x);
            v += std::f64::consts::PI * r * r * dx;
            ix += std::f64::consts::PI / 2.0 * r.powi(4) * dx;
        }
        let mass = 30.0;
        let check = HullCheck::new(
            &SharedShape::new(h.shape()),
            true,
            1025.0,
            9.81,
            mass,
            300.0,
            [1.0; 3],
        );
        assert!(
            (check.volume - v).abs() < 0.01 * v,
            "{} vs {v}",
            check.volume
        );
        let ix = ix * mass / v;
        assert!(
            (check.geometric_inertia[0] - ix).abs() < 0.02 * ix,
            "{} vs {ix}",
            check.geometric_inertia[0]
        );
        assert!(
            check.geometric_inertia[1] > 10.0 * check.geometric_inertia[0],
            "slender"
        );
    }
}
