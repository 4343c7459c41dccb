//! The two control planes of a cruising vehicle (seed paper Sec. 2-3): steering (heading by
//! rudder) and diving (depth by stern plane). Every layer names a plane with this one type;
//! its state indices, labels and units are written here once.

use std::ops::{Index, IndexMut};

use nalgebra::Vector3;

use crate::StateVector;

/// A control plane.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Plane {
    /// Heading by rudder; plane state `[v r psi]`, output psi.
    Steering,
    /// Depth by stern plane; plane state `[q theta z]`, output z.
    Diving,
}

impl Plane {
    /// Both planes, steering first (the order of every table and column set).
    pub const ALL: [Plane; 2] = [Plane::Steering, Plane::Diving];

    /// Name, as in scene keys, entity paths and tables.
    pub fn name(self) -> &'static str {
        match self {
            Plane::Steering => "steering",
            Plane::Diving => "diving",
        }
    }

    /// Indices of the plane state in the rigid-body state `[u v w p q r x y z phi theta
    /// psi]`: `[v r psi]` = `[1 5 11]`, `[q theta z]` = `[4 10 8]` (seed eq. 14, 19).
    pub fn state_indices(self) -> [usize; 3] {
        match self {
            Plane::Steering => [1, 5, 11],
            Plane::Diving => [4, 10, 8],
        }
    }

    /// Names of the plane state components.
    pub fn state_names(self) -> [&'static str; 3] {
        match self {
            Plane::Steering => ["v", "r", "psi"],
            Plane::Diving => ["q", "theta", "z"],
        }
    }

    /// Index of the output (psi or z) in the plane state.
    pub const OUTPUT: usize = 2;

    /// Index of the output (psi or z) in the rigid-body state.
    pub fn output_index(self) -> usize {
        self.state_indices()[Self::OUTPUT]
    }

    /// The output's name (`psi`, `z`).
    pub fn output_name(self) -> &'static str {
        self.state_names()[Self::OUTPUT]
    }

    /// The output as people read it: its display unit and the factor from SI to it
    /// (heading in degrees, depth in metres).
    pub fn display_unit(self) -> (&'static str, f64) {
        match self {
            Plane::Steering => ("deg", 180.0 / std::f64::consts::PI),
            Plane::Diving => ("m", 1.0),
        }
    }

    /// What the output is called in summaries (`heading`, `depth`).
    pub fn output_label(self) -> &'static str {
        match self {
            Plane::Steering => "heading",
            Plane::Diving => "depth",
        }
    }

    /// The fin of the plane (`delta_r`, `delta_s`).
    pub fn fin_name(self) -> &'static str {
        match self {
            Plane::Steering => "delta_r",
            Plane::Diving => "delta_s",
        }
    }

    /// The plane state of a full state whose first 12 components are `[nu, eta]`.
    pub fn of<S: StateVector>(self, x: &S) -> Vector3<f64> {
        let s = x.as_slice();
        let [a, b, c] = self.state_indices();
        Vector3::new(s[a], s[b], s[c])
    }
}

impl std::fmt::Display for Plane {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// One value per plane.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub struct PerPlane<T> {
    /// Steering.
    pub steering: T,
    /// Diving.
    pub diving: T,
}

impl<T> Index<Plane> for PerPlane<T> {
    type Output = T;
    fn index(&self, p: Plane) -> &T {
        match p {
            Plane::Steering => &self.steering,
            Plane::Diving => &self.diving,
        }
    }
}

impl<T> IndexMut<Plane> for PerPlane<T> {
    fn index_mut(&mut self, p: Plane) -> &mut T {
        match p {
            Plane::Steering => &mut self.steering,
            Plane::Diving => &mut self.diving,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_output_is_the_last_plane_state_and_names_match_the_rigid_body_order() {
        let names = crate::linearize::RIGID_BODY_STATES;
        for p in Plane::ALL {
            for (i, n) in p.state_indices().iter().zip(p.state_names()) {
                assert_eq!(names[*i], n, "{p}");
            }
        }
        assert_eq!(Plane::Steering.output_name(), "psi");
        assert_eq!(Plane::Diving.output_index(), 8);
    }
}
