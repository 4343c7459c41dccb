//! The vehicle's hull as a parry shape: a body of revolution of the Myring profile, its
//! convex hull, and what its geometry says about the model's mass, buoyancy and inertia.
//!
//! The same shape is used for contacts in the world and, as a triangle mesh, for the hull
//! drawn in the recording.

use fathom_model::MassProperties;
pub use fathom_model::hull::HullProfile;
use parry3d_f64::math::Vector;
use parry3d_f64::shape::{ConvexPolyhedron, Shape};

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
    /// Compare the hull of `profile` with the vehicle's mass properties.
    pub fn of(profile: &HullProfile, m: &MassProperties) -> Self {
        Self::new(&profile.shape(), m.rho, m.g, m.mass, m.buoyancy, m.inertia)
    }

    /// Compare the hull `shape` with a model of mass `mass`, buoyancy `buoyancy`, inertia
    /// `inertia` in water of density `rho` under gravity `g`.
    pub fn new(
        shape: &ConvexPolyhedron,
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
        if (moments[1] - moments[2]).abs() > 1e-9 * moments[1].abs() {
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
        let check = HullCheck::new(&h.shape(), 1025.0, 9.81, mass, 300.0, [1.0; 3]);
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
