//! The geometry the world and the contact response share: poses from `eta`, the seabed
//! grid and its heightfield, and the cheap bounds of the world's objects.

use parry3d_f64::bounding_volume::{Aabb, BoundingVolume};
use parry3d_f64::glamx::{DQuat, EulerRot};
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::shape::HeightField;
use parry3d_f64::utils::Array2;

/// `eta = [x y z phi theta psi]` (NED, rad) as a rapier/parry pose: translation `[x y z]`,
/// rotation `R_zyx(phi, theta, psi) = R_z(psi) R_y(theta) R_x(phi)` (\[Fossen2021\] Eq. 2.18).
pub fn ned_pose(eta: &[f64; 6]) -> Pose {
    Pose::from_parts(
        Vector::new(eta[0], eta[1], eta[2]),
        DQuat::from_euler(EulerRot::ZYX, eta[5], eta[4], eta[3]),
    )
}

/// A triangle mesh (vertices in NED or body axes, m).
pub type Mesh = (Vec<[f64; 3]>, Vec<[u32; 3]>);

/// What a world object is, for the cheap pre-checks and the reports.
#[derive(Debug, Clone)]
pub(crate) enum Bound {
    /// Flat seabed at this depth.
    Flat(f64),
    /// Seabed grid: the depths (rows north, columns east) and where they are.
    Grid(Grid),
    /// An obstacle inside this box.
    Box(Aabb),
}

/// A depth grid in NED: `depths[i][j]` at north `x0 + i dx`, east `y0 + j dy`.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// North of the first row (m).
    pub x0: f64,
    /// East of the first column (m).
    pub y0: f64,
    /// Row spacing (m).
    pub dx: f64,
    /// Column spacing (m).
    pub dy: f64,
    /// Depths (m, down positive).
    pub depths: Vec<Vec<f64>>,
}

impl Bound {
    /// Whether the sphere of radius `r` about `c` (NED) can touch the object.
    pub(crate) fn near(&self, c: Vector, r: f64) -> bool {
        match self {
            Bound::Flat(depth) => c.z + r >= *depth,
            Bound::Grid(g) => c.z + r >= g.shallowest_under(c.x, c.y, r),
            Bound::Box(b) => {
                let sphere = Aabb::new(c - Vector::splat(r), c + Vector::splat(r));
                b.intersects(&sphere)
            }
        }
    }
}

impl Grid {
    /// The slopes `(d depth / d north, d depth / d east)` of the bilinear surface at
    /// (north, east); zero beyond the grid, where its depth is held.
    pub fn gradient(&self, x: f64, y: f64) -> (f64, f64) {
        let (ni, nj) = (self.depths.len(), self.depths[0].len());
        let fi = (x - self.x0) / self.dx;
        let fj = (y - self.y0) / self.dy;
        let inside_i = (0.0..=(ni - 1) as f64).contains(&fi);
        let inside_j = (0.0..=(nj - 1) as f64).contains(&fj);
        let fi_c = fi.clamp(0.0, (ni - 1) as f64);
        let fj_c = fj.clamp(0.0, (nj - 1) as f64);
        let (i, j) = ((fi_c as usize).min(ni - 2), (fj_c as usize).min(nj - 2));
        let (s, t) = (fi_c - i as f64, fj_c - j as f64);
        let d = &self.depths;
        let dd_ds = (1.0 - t) * (d[i + 1][j] - d[i][j]) + t * (d[i + 1][j + 1] - d[i][j + 1]);
        let dd_dt = (1.0 - s) * (d[i][j + 1] - d[i][j]) + s * (d[i + 1][j + 1] - d[i + 1][j]);
        (
            if inside_i { dd_ds / self.dx } else { 0.0 },
            if inside_j { dd_dt / self.dy } else { 0.0 },
        )
    }

    /// The depth by bilinear interpolation at (north, east), clamped to the grid.
    pub fn bilinear(&self, x: f64, y: f64) -> f64 {
        let (ni, nj) = (self.depths.len(), self.depths[0].len());
        let fi = ((x - self.x0) / self.dx).clamp(0.0, (ni - 1) as f64);
        let fj = ((y - self.y0) / self.dy).clamp(0.0, (nj - 1) as f64);
        let (i, j) = ((fi as usize).min(ni - 2), (fj as usize).min(nj - 2));
        let (s, t) = (fi - i as f64, fj - j as f64);
        let d = &self.depths;
        (1.0 - s) * (1.0 - t) * d[i][j]
            + s * (1.0 - t) * d[i + 1][j]
            + (1.0 - s) * t * d[i][j + 1]
            + s * t * d[i + 1][j + 1]
    }

    /// The grid with each cell split into `k` x `k` cells, the new nodes on the bilinear
    /// surface.
    pub fn subdivided(&self, k: usize) -> Grid {
        if k <= 1 {
            return self.clone();
        }
        let (ni, nj) = (self.depths.len(), self.depths[0].len());
        let (dx, dy) = (self.dx / k as f64, self.dy / k as f64);
        let depths = (0..=(ni - 1) * k)
            .map(|i| {
                (0..=(nj - 1) * k)
                    .map(|j| self.bilinear(self.x0 + i as f64 * dx, self.y0 + j as f64 * dy))
                    .collect()
            })
            .collect();
        Grid {
            x0: self.x0,
            y0: self.y0,
            dx,
            dy,
            depths,
        }
    }

    /// The shallowest depth over the cells that the square `[x - r, x + r] x [y - r, y + r]`
    /// touches (`+inf` outside the grid).
    fn shallowest_under(&self, x: f64, y: f64, r: f64) -> f64 {
        let (ni, nj) = (self.depths.len(), self.depths[0].len());
        let lo_i = ((x - r - self.x0) / self.dx).floor();
        let hi_i = ((x + r - self.x0) / self.dx).ceil();
        let lo_j = ((y - r - self.y0) / self.dy).floor();
        let hi_j = ((y + r - self.y0) / self.dy).ceil();
        if hi_i < 0.0 || hi_j < 0.0 || lo_i > (ni - 1) as f64 || lo_j > (nj - 1) as f64 {
            return f64::INFINITY;
        }
        let clamp_i = |v: f64| (v.max(0.0) as usize).min(ni - 1);
        let clamp_j = |v: f64| (v.max(0.0) as usize).min(nj - 1);
        let mut m = f64::INFINITY;
        for row in &self.depths[clamp_i(lo_i)..=clamp_i(hi_i)] {
            for d in &row[clamp_j(lo_j)..=clamp_j(hi_j)] {
                m = m.min(*d);
            }
        }
        m
    }
}

/// The heightfield of a depth grid and its pose in NED (see the module's frames).
///
/// parry's `heights_zx[(i, j)]` has rows along its local z (east, our columns) and columns
/// along its local x (north, our rows), stored column-major: the data is our rows, in order,
/// negated.
pub fn seabed_grid(g: &Grid) -> (HeightField, Pose) {
    let (ni, nj) = (g.depths.len(), g.depths[0].len());
    let data: Vec<f64> = g.depths.iter().flatten().map(|d| -d).collect();
    let heights = Array2::new(nj, ni, data);
    let (sx, sy) = ((ni - 1) as f64 * g.dx, (nj - 1) as f64 * g.dy);
    let field = HeightField::new(heights, Vector::new(sx, 1.0, sy));
    let pose = Pose::from_parts(
        Vector::new(g.x0 + sx / 2.0, g.y0 + sy / 2.0, 0.0),
        DQuat::from_rotation_x(-std::f64::consts::FRAC_PI_2),
    );
    (field, pose)
}
