//! The sea's surface from a directional sea's components: linear (Airy) waves in deep
//! water, summed (Fossen 2021, Sec. 10.2.4, eq. 10.64 with the deep-water dispersion
//! `k = w^2 / g`), each with its own random phase.

use super::{DirectionalSea, Spheroid};

/// Acceleration of gravity of the dispersion relation (m/s^2), MSS's.
const G: f64 = 9.81;

/// Which first-order loads a sea puts on a submerged spheroid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WaveLoadModel {
    /// MSS's `spheroidRAO` as MSS computes it.
    Mss,
    /// The incident-wave pressure integrated over the spheroid's volume (fathom's own).
    FroudeKrylov,
}

/// A sea surface: its components.
#[derive(Debug, Clone, PartialEq)]
pub struct Sea {
    components: Vec<Component>,
}

/// One linear wave: amplitude `a` (m), frequency `w` (rad/s), wave number `k = w^2 / g`
/// (1/m), phase (rad), and the cosine and sine of the direction `b` it travels towards
/// (`main_direction + mu`, rad from north).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Component {
    a: f64,
    w: f64,
    k: f64,
    phase: f64,
    cos_b: f64,
    sin_b: f64,
}

impl Component {
    /// Its phase at north `x`, east `y` and time `t`: `w t - k (x cos b + y sin b) + phase`.
    fn theta(&self, x: f64, y: f64, t: f64) -> f64 {
        self.w * t - self.k * (x * self.cos_b + y * self.sin_b) + self.phase
    }
}

/// What a sea does at a submerged spheroid's centre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpheroidSea {
    /// The first-order wave loads `[X Y Z K M N]` (N, N m; body axes).
    pub wrench: [f64; 6],
    /// The elevation above the centre (m, up positive), [`Sea::elevation`] there.
    pub elevation: f64,
}

impl Sea {
    /// The surface of `sea` whose waves travel towards `main_direction` (rad from north),
    /// each component's phase `2 pi u` from `uniform` (numbers in [0, 1)), by frequency then
    /// direction.
    pub fn new(
        sea: &DirectionalSea,
        main_direction: f64,
        mut uniform: impl FnMut() -> f64,
    ) -> Self {
        let mut components = Vec::new();
        for (i, &w) in sea.omega.iter().enumerate() {
            for (j, &mu) in sea.mu.iter().enumerate() {
                let b = main_direction + mu;
                components.push(Component {
                    a: sea.amp[i][j],
                    w,
                    k: w * w / G,
                    phase: 2.0 * std::f64::consts::PI * uniform(),
                    cos_b: b.cos(),
                    sin_b: b.sin(),
                });
            }
        }
        Self { components }
    }

    /// The elevation (m, up positive) at north `x`, east `y` (m) and time `t` (s):
    /// `sum A cos(w t - k (x cos b + y sin b) + phase)`.
    pub fn elevation(&self, x: f64, y: f64, t: f64) -> f64 {
        self.components
            .iter()
            .map(|c| c.a * c.theta(x, y, t).cos())
            .sum()
    }

    /// The first-order wave loads `[X Y Z K M N]` (N, N m; body axes, the heading only),
    /// and the elevation above the centre from the same phases, on `spheroid` with its centre at north `x`, east `y`, depth `z` (m) and heading
    /// `psi` (rad), at time `t` (s), summed over the components, each at its phase at the
    /// centre `theta = w t - k (x cos b + y sin b) + phase` (the elevation's; the travel of
    /// the vehicle gives the encounter frequency) and its direction relative to the
    /// heading, `b - psi`:
    /// - [`WaveLoadModel::Mss`]: MSS's spheroid loads ([`Spheroid::froude_krylov`]) as
    ///   magnitudes in phase with the elevation, `|F| A cos theta`, as MSS's RAO table holds
    ///   them (Fossen 2021, eq. 10.96);
    /// - [`WaveLoadModel::FroudeKrylov`]: the pressure integrated over the volume
    ///   ([`Spheroid::incident_loads`]), `A (C cos theta + S sin theta)`.
    ///
    /// Above the surface (`z < 0`) the loads are those at `z = 0`: both are for a
    /// submerged body.
    pub fn spheroid_loads(
        &self,
        spheroid: &Spheroid,
        model: WaveLoadModel,
        [x, y, z]: [f64; 3],
        psi: f64,
        t: f64,
    ) -> SpheroidSea {
        let depth = z.max(0.0);
        let (cos_psi, sin_psi) = (psi.cos(), psi.sin());
        let mut tau = [0.0; 6];
        let mut elevation = 0.0;
        for comp in &self.components {
            let (a, k, cb, sb) = (comp.a, comp.k, comp.cos_b, comp.sin_b);
            // cos and sin of the direction relative to the heading, b - psi.
            let (c, s) = (cb * cos_psi + sb * sin_psi, sb * cos_psi - cb * sin_psi);
            let theta = comp.theta(x, y, t);
            let cos_t = theta.cos();
            elevation += a * cos_t;
            match model {
                WaveLoadModel::Mss => {
                    let f = spheroid.loads(k, c, s, depth);
                    let wave = a * cos_t;
                    for (acc, f) in tau.iter_mut().zip(f) {
                        *acc += f.abs() * wave;
                    }
                }
                WaveLoadModel::FroudeKrylov => {
                    let (cos_part, sin_part) = spheroid.incident_loads(k, c, s, depth);
                    let sin_t = theta.sin();
                    for ((acc, p), q) in tau.iter_mut().zip(cos_part).zip(sin_part) {
                        *acc += a * (p * cos_t + q * sin_t);
                    }
                }
            }
        }
        SpheroidSea {
            wrench: tau,
            elevation,
        }
    }

    /// The elevation (m, up positive) at time `t` on the grid of north `x0 + i dx` and east
    /// `y0 + j dy` (`i < nx`, `j < ny`), row by row (`i` outer): [`Sea::elevation`] at each
    /// point, computed as `Re(e^(i(w t + phase)) e^(-i k x cos b) e^(-i k y sin b))` with
    /// the two last factors once per row and column, so a grid costs `nx + ny` sines per
    /// component rather than `nx ny` (the values differ from [`Sea::elevation`]'s at
    /// round-off).
    pub fn elevation_grid(
        &self,
        (x0, dx, nx): (f64, f64, usize),
        (y0, dy, ny): (f64, f64, usize),
        t: f64,
    ) -> Vec<f64> {
        let mut out = vec![0.0; nx * ny];
        let mut rows = vec![(0.0, 0.0); nx];
        let mut cols = vec![(0.0, 0.0); ny];
        for &Component {
            a,
            w,
            k,
            phase,
            cos_b: cb,
            sin_b: sb,
        } in &self.components
        {
            let (st, ct) = (w * t + phase).sin_cos();
            for (i, r) in rows.iter_mut().enumerate() {
                let (s, c) = (-k * (x0 + i as f64 * dx) * cb).sin_cos();
                // a e^(i(wt + phase)) e^(-i k x cos b)
                *r = (a * (ct * c - st * s), a * (ct * s + st * c));
            }
            for (j, col) in cols.iter_mut().enumerate() {
                *col = (-k * (y0 + j as f64 * dy) * sb).sin_cos();
            }
            for (i, &(re, im)) in rows.iter().enumerate() {
                for (o, &(s, c)) in out[i * ny..(i + 1) * ny].iter_mut().zip(&cols) {
                    *o += re * c - im * s;
                }
            }
        }
        out
    }

    /// The number of components.
    pub fn len(&self) -> usize {
        self.components.len()
    }

    /// `true` without components.
    pub fn is_empty(&self) -> bool {
        self.components.is_empty()
    }
}
