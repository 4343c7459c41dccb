//! The sea's surface from a directional sea's components: linear (Airy) waves in deep
//! water, summed (Fossen 2021, Sec. 10.2.4, eq. 10.64 with the deep-water dispersion
//! `k = w^2 / g`), each with its own random phase.

use super::DirectionalSea;

/// Acceleration of gravity of the dispersion relation (m/s^2), MSS's.
const G: f64 = 9.81;

/// A sea surface: components `(amplitude, w, k, direction, phase)` travelling towards
/// `main_direction + mu` (rad from north).
#[derive(Debug, Clone, PartialEq)]
pub struct Sea {
    components: Vec<[f64; 5]>,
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
                let phase = 2.0 * std::f64::consts::PI * uniform();
                components.push([sea.amp[i][j], w, w * w / G, main_direction + mu, phase]);
            }
        }
        Self { components }
    }

    /// The elevation (m, up positive) at north `x`, east `y` (m) and time `t` (s):
    /// `sum A cos(w t - k (x cos b + y sin b) + phase)`.
    pub fn elevation(&self, x: f64, y: f64, t: f64) -> f64 {
        self.components
            .iter()
            .map(|&[a, w, k, b, phase]| a * (w * t - k * (x * b.cos() + y * b.sin()) + phase).cos())
            .sum()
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
