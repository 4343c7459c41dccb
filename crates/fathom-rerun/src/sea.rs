//! The sea of a scene with waves: each run's elevation above the vehicle and the wave
//! loads as plots (`plots/waves/<quantity>/<run>`), and, for the first run, the surface as
//! a moving mesh (`world/sea`).

use std::sync::Arc;

use fathom_model::waves::Sea;
use fathom_sim::RecordError;
use rerun::RecordingStream;

use crate::backend;
use crate::layout::{WAVE_SERIES, series_path};
use crate::worker::{Series, Stream};

/// The surface is drawn this often (s of simulated time).
const SURFACE_PERIOD: f64 = 1.0;
/// Half the side of the square of surface drawn around the vehicle (m), and its vertices
/// per side.
const SURFACE_HALF: f64 = 40.0;
const SURFACE_N: usize = 41;

/// A run's wave plots, and for the first run the surface.
pub(crate) struct WaveStream {
    series: Vec<Series>,
    surface: Option<Surface>,
}

/// The surface around the vehicle, drawn every [`SURFACE_PERIOD`].
struct Surface {
    sea: Arc<Sea>,
    next: f64,
    triangles: Vec<[u32; 3]>,
}

impl WaveStream {
    /// The stream of run `run`; `surface` draws the sea (the first run's).
    pub(crate) fn new(run: &str, sea: Option<Arc<Sea>>) -> Self {
        let n = SURFACE_N as u32;
        let triangles = (0..n - 1)
            .flat_map(|i| (0..n - 1).map(move |j| (i, j)))
            .flat_map(|(i, j)| {
                let k = i * n + j;
                [[k, k + 1, k + n], [k + 1, k + n + 1, k + n]]
            })
            .collect();
        Self {
            series: WAVE_SERIES
                .iter()
                .map(|(q, _, _)| Series::new(series_path("waves", q, run), 1, true))
                .collect(),
            surface: sea.map(|sea| Surface {
                sea,
                next: 0.0,
                triangles,
            }),
        }
    }
}

impl Surface {
    /// The elevation over the square around `(x, y)` at `t`, as a lit mesh (NED: z = -eta,
    /// with its normals), coloured from deep blue (troughs) to pale (crests) over +-2 m.
    fn log(&self, rec: &RecordingStream, t: f64, x: f64, y: f64) -> Result<(), RecordError> {
        let step = 2.0 * SURFACE_HALF / (SURFACE_N - 1) as f64;
        let (x0, y0) = (x - SURFACE_HALF, y - SURFACE_HALF);
        let grid = self
            .sea
            .elevation_grid((x0, step, SURFACE_N), (y0, step, SURFACE_N), t);
        let n = SURFACE_N;
        let at = |i: usize, j: usize| grid[i.min(n - 1) * n + j.min(n - 1)];
        let mut vertices = Vec::with_capacity(n * n);
        let mut normals = Vec::with_capacity(n * n);
        let mut colours = Vec::with_capacity(n * n);
        for i in 0..n {
            for j in 0..n {
                let eta = at(i, j);
                vertices.push([
                    (x0 + i as f64 * step) as f32,
                    (y0 + j as f64 * step) as f32,
                    -eta as f32,
                ]);
                // The slopes by central (one-sided at the edges) differences; the normal of
                // z = -eta pointing up (NED -z): (-eta_n, -eta_e, -1), normalised.
                let slope = |lo: f64, hi: f64, span: usize| (hi - lo) / (span as f64 * step);
                let (i0, i1, j0, j1) = (
                    i.saturating_sub(1),
                    (i + 1).min(n - 1),
                    j.saturating_sub(1),
                    (j + 1).min(n - 1),
                );
                let eta_n = slope(at(i0, j), at(i1, j), i1 - i0);
                let eta_e = slope(at(i, j0), at(i, j1), j1 - j0);
                let norm = (eta_n * eta_n + eta_e * eta_e + 1.0).sqrt();
                normals.push([
                    (-eta_n / norm) as f32,
                    (-eta_e / norm) as f32,
                    (-1.0 / norm) as f32,
                ]);
                let shade = ((eta + 2.0) / 4.0).clamp(0.0, 1.0);
                let mix = |lo: f64, hi: f64| (lo + (hi - lo) * shade) as u8;
                colours.push(rerun::Color::from_unmultiplied_rgba(
                    mix(20.0, 170.0),
                    mix(60.0, 210.0),
                    mix(120.0, 240.0),
                    150,
                ));
            }
        }
        rec.set_duration_secs("sim_time", t);
        rec.log(
            "world/sea",
            &rerun::Mesh3D::new(vertices)
                .with_triangle_indices(self.triangles.iter().copied())
                .with_vertex_normals(normals)
                .with_vertex_colors(colours),
        )
        .map_err(backend)
    }
}

impl Stream for WaveStream {
    fn width(&self) -> usize {
        9
    }

    fn row(&mut self, rec: &RecordingStream, t: f64, r: &[f64]) -> Result<(), RecordError> {
        for (s, (_, _, k)) in self.series.iter_mut().zip(WAVE_SERIES) {
            s.add(t, &r[k..=k]);
            s.send_full(rec)?;
        }
        if let Some(surface) = &mut self.surface
            && t >= surface.next
        {
            surface.next = t + SURFACE_PERIOD;
            surface.log(rec, t, r[0], r[1])?;
        }
        Ok(())
    }

    fn flush(&mut self, rec: &RecordingStream) -> Result<(), RecordError> {
        self.series.iter_mut().try_for_each(|s| s.finish(rec))
    }
}
