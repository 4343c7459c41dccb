//! Tracking and control metrics of a run, accumulated once per control period.
//!
//! A *segment* starts at t = 0 and at every change of a piecewise-constant raw reference (a
//! depth step). The tracking-error statistics (against the prefiltered reference `y_d` the
//! controller tracks) skip the first `settle` seconds of each segment; the step statistics
//! (overshoot, settling time, steady-state error) are per segment, measured against the
//! raw reference and the step size `r_new - y(start)`. Each tracking statistic is given over
//! the whole run too (`*_whole`), which includes the transients the window skips.

use serde::Serialize;

use crate::recorder::PlaneSample;

/// Metrics of one plane of one run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlaneMetrics {
    /// RMS tracking error `y - y_d` (against the prefiltered reference the controller is
    /// given) over the whole run (rad or m).
    pub rms_error_whole: f64,
    /// Largest `|y - y_d|` over the whole run.
    pub max_error_whole: f64,
    /// RMS of `y - y_d` outside the settling windows (`output.settle` seconds after the
    /// start of each segment): the post-transient figure; NaN when nothing is outside.
    pub rms_error_settled: f64,
    /// Largest `|y - y_d|` outside the settling windows.
    pub max_error_settled: f64,
    /// Integral of `|y - y_d|` over the whole run (rad s or m s).
    pub iae: f64,
    /// Overshoot of each step beyond its target, in % of the step (0 if none).
    pub overshoot_pct: Vec<f64>,
    /// Time from each step to the last entry into the 2 % band (s); NaN if never settled.
    pub settling_time: Vec<f64>,
    /// Mean `|y - y_ref|` over the last 10 % of each segment (`|y - y_d|` for a sine).
    pub steady_state_error: Vec<f64>,
    /// Integral of `u^2` (rad^2 s).
    pub control_energy: f64,
    /// Sum of `|u_k - u_(k-1)|` (rad): the chattering measure.
    pub control_total_variation: f64,
    /// Time with the fin at its limit (s).
    pub time_saturated: f64,
    /// Time with the fin at its limit in each segment (s): per depth step, or the whole
    /// run for a continuous reference.
    pub time_saturated_per_step: Vec<f64>,
    /// RMS of the true lumped uncertainty e (rad).
    pub rms_e: f64,
    /// Largest `|e|` (rad).
    pub max_abs_e: f64,
    /// Largest `|sigma|` over the run; NaN for controllers without a surface.
    pub max_abs_sigma: f64,
    /// Reaching time: from t = 0 to the last instant of the first segment at which
    /// `|sigma|` exceeded 5 % of `|sigma(0)|` (s); NaN when the run starts on the surface
    /// (`|sigma(0)| < 1e-9`) or the controller has none.
    pub sigma_reach_time: f64,
    /// RMS of `e - e_hat` (rad); NaN for controllers without an estimate.
    pub rms_e_minus_e_hat: f64,
}

/// Metrics of a run, per plane.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunMetrics {
    /// Controller set.
    pub controller: String,
    /// Steering metrics.
    pub steering: Option<PlaneMetrics>,
    /// Diving metrics.
    pub diving: Option<PlaneMetrics>,
    /// Simulated time (s): shorter than the scene's if the run stopped early.
    pub simulated_secs: f64,
    /// Contacts with the seabed or obstacles, in time order (each when it began).
    pub collisions: Vec<crate::world::Contact>,
    /// Waypoint following: the cross-track error from the path (none without waypoints).
    pub cross_track: Option<CrossTrack>,
    /// Station keeping: the errors from the held position and heading (none without it).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub station: Option<StationMetrics>,
}

/// How well a station was kept, over the control instants after the scene's settling
/// window (`output.settle`), or over the whole run when it is shorter.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StationMetrics {
    /// RMS horizontal distance from the held position (m).
    pub rms_horizontal: f64,
    /// Largest horizontal distance (m).
    pub max_horizontal: f64,
    /// RMS depth error (m).
    pub rms_depth: f64,
    /// RMS heading error (deg).
    pub rms_heading_deg: f64,
    /// Over the whole run: RMS and largest norm of the force the thrusters could not give
    /// of the commanded one (N) ...
    pub unmet_force_rms: f64,
    /// ...
    pub unmet_force_max: f64,
    /// ... and of the moment (N m) ...
    pub unmet_moment_rms: f64,
    /// ...
    pub unmet_moment_max: f64,
    /// ... and the time (s) during which more than 1 % of the commanded force or moment
    /// was not given (saturated thrusters, or a direction the allocation does not span).
    pub unmet_secs: f64,
}

/// Accumulates [`StationMetrics`].
#[derive(Debug, Clone, Copy, Default)]
pub struct StationAccumulator {
    settle: f64,
    sums: [f64; 3],
    max: f64,
    n: u64,
    /// Unmet force and moment: sums of squares, largest, instants, seconds.
    unmet_sums: [f64; 2],
    unmet_max: [f64; 2],
    unmet_n: u64,
    unmet_secs: f64,
}

/// The norms of the force and the moment of a wrench `[X Y Z K M N]`.
fn norms(w: &[f64; 6]) -> [f64; 2] {
    let n = |a: &[f64]| a.iter().map(|v| v * v).sum::<f64>().sqrt();
    [n(&w[..3]), n(&w[3..])]
}

impl StationAccumulator {
    /// Counting from `settle` (s) on.
    pub fn new(settle: f64) -> Self {
        Self {
            settle,
            ..Self::default()
        }
    }
    /// One control instant's errors: horizontal distance, depth (m), heading (rad).
    pub fn add(&mut self, t: f64, horizontal: f64, depth: f64, heading: f64) {
        if t + 1e-9 < self.settle {
            return;
        }
        self.sums[0] += horizontal * horizontal;
        self.sums[1] += depth * depth;
        self.sums[2] += heading * heading;
        self.max = self.max.max(horizontal);
        self.n += 1;
    }
    /// One control instant's commanded wrench `tau` and the part `unmet` the allocation
    /// could not give, held for `period` (s).
    pub fn add_unmet(&mut self, tau: &[f64; 6], unmet: &[f64; 6], period: f64) {
        let (asked, short) = (norms(tau), norms(unmet));
        for ((sum, max), s) in self
            .unmet_sums
            .iter_mut()
            .zip(&mut self.unmet_max)
            .zip(short)
        {
            *sum += s * s;
            *max = max.max(s);
        }
        if (0..2).any(|k| short[k] > 0.01 * asked[k] && short[k] > 1e-9) {
            self.unmet_secs += period;
        }
        self.unmet_n += 1;
    }

    /// The metrics; none before the settling window ended.
    pub fn finish(&self) -> Option<StationMetrics> {
        let rms = |s: f64| (s / self.n as f64).sqrt();
        let unmet_rms = |s: f64| (s / self.unmet_n.max(1) as f64).sqrt();
        (self.n > 0).then(|| StationMetrics {
            rms_horizontal: rms(self.sums[0]),
            max_horizontal: self.max,
            rms_depth: rms(self.sums[1]),
            rms_heading_deg: rms(self.sums[2]).to_degrees(),
            unmet_force_rms: unmet_rms(self.unmet_sums[0]),
            unmet_force_max: self.unmet_max[0],
            unmet_moment_rms: unmet_rms(self.unmet_sums[1]),
            unmet_moment_max: self.unmet_max[1],
            unmet_secs: self.unmet_secs,
        })
    }
}

impl RunMetrics {
    /// The metrics of `plane`, when it was controlled.
    pub fn plane(&self, plane: fathom_model::Plane) -> Option<&PlaneMetrics> {
        match plane {
            fathom_model::Plane::Steering => self.steering.as_ref(),
            fathom_model::Plane::Diving => self.diving.as_ref(),
        }
    }
    /// The slot of `plane`'s metrics.
    pub fn plane_mut(&mut self, plane: fathom_model::Plane) -> &mut Option<PlaneMetrics> {
        match plane {
            fathom_model::Plane::Steering => &mut self.steering,
            fathom_model::Plane::Diving => &mut self.diving,
        }
    }
}

/// The cross-track error of a line-of-sight run, sampled once per control period over the
/// whole run (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CrossTrack {
    /// RMS (m).
    pub rms: f64,
    /// Largest magnitude (m).
    pub max: f64,
}

/// Accumulates the cross-track error of a line-of-sight run into a [`CrossTrack`].
#[derive(Debug, Clone, Copy, Default)]
pub struct CrossTrackAccumulator {
    sum_sq: f64,
    max: f64,
    n: u64,
}

impl CrossTrackAccumulator {
    /// One control instant's cross-track error (m).
    pub fn add(&mut self, e: f64) {
        self.sum_sq += e * e;
        self.max = self.max.max(e.abs());
        self.n += 1;
    }
    /// RMS and largest magnitude; none without samples.
    pub fn finish(&self) -> Option<CrossTrack> {
        (self.n > 0).then(|| CrossTrack {
            rms: (self.sum_sq / self.n as f64).sqrt(),
            max: self.max,
        })
    }
}

#[derive(Debug, Clone)]
struct Segment {
    start: f64,
    target: f64,
    step: f64,
    peak_beyond: f64,
    last_outside: f64,
    saturated: f64,
    tail: TailMean,
}

/// The mean of `|error|` over the last 10 % of a segment whose end is not known yet, in
/// memory bounded by [`TailMean::MAX_BLOCKS`]: samples are kept from `0.9 t + 0.1 start` on
/// (the earliest the tail of any later end can begin), one per block while they fit, then
/// in blocks of 2, 4, ... samples (pairs merged), so a segment longer than about
/// `10 MAX_BLOCKS` control periods has its tail's start rounded to a block.
#[derive(Debug, Clone)]
struct TailMean {
    /// `(t of the first sample, t of the last, sum, count)` per block, in time order.
    blocks: std::collections::VecDeque<(f64, f64, f64, u64)>,
    block: u64,
}

impl TailMean {
    /// The most blocks kept (8192, 256 KiB: exact for tails up to that many samples, a
    /// segment of 820 s at 100 Hz).
    const MAX_BLOCKS: usize = 1 << 13;

    fn new() -> Self {
        Self {
            blocks: std::collections::VecDeque::new(),
            block: 1,
        }
    }

    /// Add the sample `x` at `t` of a segment that started at `start`.
    fn push(&mut self, start: f64, t: f64, x: f64) {
        match self.blocks.back_mut() {
            Some(b) if b.3 < self.block => {
                b.1 = t;
                b.2 += x;
                b.3 += 1;
            }
            _ => self.blocks.push_back((t, t, x, 1)),
        }
        let earliest = t - 0.1 * (t - start);
        while self.blocks.front().is_some_and(|b| b.1 < earliest) {
            self.blocks.pop_front();
        }
        if self.blocks.len() > Self::MAX_BLOCKS {
            self.merge();
        }
    }

    /// Halve the number of blocks by merging neighbours.
    fn merge(&mut self) {
        let old = std::mem::take(&mut self.blocks);
        let mut it = old.into_iter();
        while let Some(a) = it.next() {
            self.blocks.push_back(match it.next() {
                Some(b) => (a.0, b.1, a.2 + b.2, a.3 + b.3),
                None => a,
            });
        }
        self.block *= 2;
    }

    /// The mean over the blocks that start at or after `from`; NaN if none.
    fn mean_from(&self, from: f64) -> f64 {
        let (sum, n) = self
            .blocks
            .iter()
            .filter(|b| b.0 >= from)
            .fold((0.0, 0), |(s, n), b| (s + b.2, n + b.3));
        if n == 0 { f64::NAN } else { sum / n as f64 }
    }
}

/// The reaching of the sliding surface from `sigma(0)` (first segment only).
#[derive(Debug, Clone, Copy)]
struct Reaching {
    /// `|sigma(0)|`.
    sigma0: f64,
    /// The last instant `|sigma|` was above 5 % of `|sigma(0)|`.
    last_above: f64,
}

/// Accumulates [`PlaneMetrics`] sample by sample.
#[derive(Debug, Clone)]
pub struct PlaneAccumulator {
    stepwise: bool,
    settle: f64,
    period: f64,
    limit: f64,
    n_track: usize,
    sum_sq: f64,
    max_error: f64,
    sum_sq_whole: f64,
    max_error_whole: f64,
    max_e: f64,
    max_sigma: f64,
    reaching: Option<Reaching>,
    iae: f64,
    energy: f64,
    tv: f64,
    saturated: f64,
    sum_e: f64,
    sum_de: f64,
    n: usize,
    has_estimate: bool,
    last_u: Option<f64>,
    last_ref: Option<f64>,
    segments: Vec<Segment>,
}

impl PlaneAccumulator {
    /// Metrics with the settling window `settle` (s), control period (s), fin limit (rad).
    /// `stepwise`: the reference is piecewise constant, so each change starts a segment; a
    /// continuous reference (a sine) is one segment from t = 0.
    pub fn new(settle: f64, period: f64, limit: f64, stepwise: bool) -> Self {
        Self {
            stepwise,
            settle,
            period,
            limit,
            n_track: 0,
            sum_sq: 0.0,
            max_error: 0.0,
            sum_sq_whole: 0.0,
            max_error_whole: 0.0,
            max_e: f64::NAN,
            max_sigma: f64::NAN,
            reaching: None,
            iae: 0.0,
            energy: 0.0,
            tv: 0.0,
            saturated: 0.0,
            sum_e: 0.0,
            sum_de: 0.0,
            n: 0,
            has_estimate: false,
            last_u: None,
            last_ref: None,
            segments: Vec::new(),
        }
    }

    /// One control instant `t` (s): the plane's sample as the controller saw it (output
    /// `x[2]`, raw reference, prefiltered reference `x_d[2]`, applied input, e and e_hat).
    pub fn add(&mut self, t: f64, s: &PlaneSample) {
        let (y, y_ref, y_d, u, e, e_hat) = (s.x[2], s.y_ref, s.x_d[2], s.u, s.e, s.e_hat);
        let changed = match self.last_ref {
            None => true,
            Some(r) => self.stepwise && (r - y_ref).abs() > 1e-12,
        };
        if changed {
            self.segments.push(Segment {
                start: t,
                target: y_ref,
                step: if self.stepwise { y_ref - y } else { 0.0 },
                peak_beyond: 0.0,
                last_outside: t,
                saturated: 0.0,
                tail: TailMean::new(),
            });
        }
        self.last_ref = Some(y_ref);
        let err = y - y_ref;
        let track = y - y_d;
        self.sum_sq_whole += track * track;
        self.max_error_whole = self.max_error_whole.max(track.abs());
        self.add_sigma(t, s.sigma);
        let seg = self.segments.last_mut().expect("a segment was pushed");
        if t - seg.start >= self.settle {
            self.n_track += 1;
            self.sum_sq += track * track;
            self.max_error = self.max_error.max(track.abs());
        }
        if seg.step.abs() > 1e-12 {
            seg.peak_beyond = seg.peak_beyond.max((y - seg.target) * seg.step.signum());
            if err.abs() > 0.02 * seg.step.abs() {
                seg.last_outside = t;
            }
        }
        // Steady-state error: against the raw target for steps, the prefiltered reference
        // for a continuous one (a sine's raw reference leads by the prefilter's phase lag).
        let start = seg.start;
        seg.tail.push(
            start,
            t,
            if self.stepwise {
                err.abs()
            } else {
                track.abs()
            },
        );
        self.iae += track.abs() * self.period;
        self.energy += u * u * self.period;
        if let Some(prev) = self.last_u {
            self.tv += (u - prev).abs();
        }
        self.last_u = Some(u);
        if u.abs() >= self.limit * (1.0 - 1e-9) {
            self.saturated += self.period;
            seg.saturated += self.period;
        }
        self.n += 1;
        self.sum_e += e * e;
        self.max_e = self.max_e.max(e.abs());
        if !e_hat.is_nan() {
            self.has_estimate = true;
            self.sum_de += (e - e_hat).powi(2);
        }
    }

    /// The surface statistics of one instant: the largest `|sigma|`, and the reaching in
    /// the first segment.
    fn add_sigma(&mut self, t: f64, sigma: f64) {
        if sigma.is_nan() {
            return;
        }
        self.max_sigma = self.max_sigma.max(sigma.abs());
        let reach = self.reaching.get_or_insert(Reaching {
            sigma0: sigma.abs(),
            last_above: t,
        });
        if self.segments.len() == 1 && sigma.abs() > 0.05 * reach.sigma0 {
            reach.last_above = t;
        }
    }

    /// The metrics so far.
    pub fn finish(&self, t_end: f64) -> PlaneMetrics {
        let n = self.n.max(1) as f64;
        let mut overshoot = Vec::new();
        let mut settling = Vec::new();
        let mut steady = Vec::new();
        for (i, s) in self.segments.iter().enumerate() {
            let end = self.segments.get(i + 1).map_or(t_end, |n| n.start);
            if s.step.abs() > 1e-12 {
                overshoot.push(100.0 * s.peak_beyond.max(0.0) / s.step.abs());
                settling.push(if end - s.last_outside > 0.1 * (end - s.start) {
                    s.last_outside - s.start
                } else {
                    f64::NAN
                });
            }
            steady.push(s.tail.mean_from(end - 0.1 * (end - s.start)));
        }
        PlaneMetrics {
            rms_error_whole: (self.sum_sq_whole / n).sqrt(),
            max_error_whole: self.max_error_whole,
            rms_error_settled: if self.n_track > 0 {
                (self.sum_sq / self.n_track as f64).sqrt()
            } else {
                f64::NAN
            },
            max_error_settled: self.max_error,
            iae: self.iae,
            overshoot_pct: overshoot,
            settling_time: settling,
            steady_state_error: steady,
            control_energy: self.energy,
            control_total_variation: self.tv,
            time_saturated: self.saturated,
            time_saturated_per_step: self.segments.iter().map(|s| s.saturated).collect(),
            rms_e: (self.sum_e / n).sqrt(),
            max_abs_e: self.max_e,
            max_abs_sigma: self.max_sigma,
            sigma_reach_time: match self.reaching {
                Some(r) if r.sigma0 >= 1e-9 => r.last_above,
                _ => f64::NAN,
            },
            rms_e_minus_e_hat: if self.has_estimate {
                (self.sum_de / n).sqrt()
            } else {
                f64::NAN
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::TailMean;

    /// The tail mean as the whole list of samples gives it.
    fn naive(samples: &[(f64, f64)], from: f64) -> f64 {
        let tail: Vec<f64> = samples
            .iter()
            .filter(|(t, _)| *t >= from)
            .map(|s| s.1)
            .collect();
        tail.iter().sum::<f64>() / tail.len() as f64
    }

    fn run(n: usize) -> (TailMean, Vec<(f64, f64)>, f64) {
        let (start, dt) = (3.0, 0.05);
        let mut tail = TailMean::new();
        let mut all = Vec::new();
        for k in 0..n {
            let t = start + k as f64 * dt;
            let x = (0.37 * k as f64).sin().abs() + 1e-3 * k as f64;
            tail.push(start, t, x);
            all.push((t, x));
        }
        let end = start + n as f64 * dt;
        (tail, all, end - 0.1 * (end - start))
    }

    #[test]
    fn the_tail_mean_is_exact_while_the_tail_fits_and_bounded_after() {
        let (tail, all, from) = run(80_000);
        assert!(tail.blocks.len() <= TailMean::MAX_BLOCKS);
        assert_eq!(tail.mean_from(from).to_bits(), naive(&all, from).to_bits());
        // 2 million samples: a tail of 200 000 in blocks of 32; the memory stays bounded
        // and the mean moves by less than a block's share.
        let (tail, all, from) = run(2_000_000);
        assert!(tail.blocks.len() <= TailMean::MAX_BLOCKS && tail.block > 1);
        let (got, want) = (tail.mean_from(from), naive(&all, from));
        assert!((got - want).abs() < 1e-4 * want, "{got} vs {want}");
    }
}
