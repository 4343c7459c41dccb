//! Station keeping's allocation: per run, the norms of the commanded force and moment and
//! of the part the thrusters could not give (`plots/station/<force|moment>/<run>`, two
//! values per row: commanded, unmet).

use fathom_sim::RecordError;
use rerun::RecordingStream;

use crate::layout::{STATION_SERIES, series_path};
use crate::worker::{Series, Stream};

/// A run's allocation plots, from rows `[tau (6), unmet (6)]`.
pub(crate) struct AllocationStream {
    series: Vec<Series>,
}

impl AllocationStream {
    pub(crate) fn new(run: &str) -> Self {
        Self {
            series: STATION_SERIES
                .iter()
                .map(|(q, _)| Series::new(series_path("station", q, run), 2, true))
                .collect(),
        }
    }
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

impl Stream for AllocationStream {
    fn width(&self) -> usize {
        12
    }

    fn row(&mut self, rec: &RecordingStream, t: f64, r: &[f64]) -> Result<(), RecordError> {
        let rows = [
            [norm(&r[0..3]), norm(&r[6..9])],
            [norm(&r[3..6]), norm(&r[9..12])],
        ];
        for (s, v) in self.series.iter_mut().zip(rows) {
            s.add(t, &v);
            s.send_full(rec)?;
        }
        Ok(())
    }

    fn flush(&mut self, rec: &RecordingStream) -> Result<(), RecordError> {
        self.series.iter_mut().try_for_each(|s| s.finish(rec))
    }
}
