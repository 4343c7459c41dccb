//! The time-varying environment: the ocean current as the plant sees it, step by step.

use fathom_model::{Current, GaussMarkov};
use fathom_scene::{CurrentSpec, CurrentVariation};
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{RngCore, SeedableRng};

/// A uniform draw in the open interval (0, 1) from 53 bits of the stream (as MSS's `rand`
/// draws (0, 1); never 0, whose logarithm Box-Muller would take).
pub(crate) fn unit_open(rng: &mut ChaCha8Rng) -> f64 {
    ((rng.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
}

/// A standard normal draw by the Box-Muller transform from two 53-bit uniforms
/// (deterministic for a given stream).
pub(crate) fn standard_normal(rng: &mut ChaCha8Rng) -> f64 {
    let (u1, u2) = (unit_open(rng), unit_open(rng));
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

/// The ocean current of a scene as a process in time.
///
/// The current is held constant over each integration step (evaluated at the step's start),
/// as MSS's `SIMnpsauv.m` and `SIMremus100.m` update `Vc` once per step. The Gauss-Markov
/// deviation starts from its stationary distribution, so its statistics do not depend on
/// time; the speed is clipped at zero (the direction is fixed).
#[derive(Debug, Clone)]
pub struct CurrentProcess {
    spec: Option<CurrentSpec>,
    gauss_markov: Option<(GaussMarkov, ChaCha8Rng)>,
    deviation: f64,
}

impl CurrentProcess {
    /// The process of `spec` (none: no current).
    pub fn new(spec: Option<CurrentSpec>) -> Self {
        let mut deviation = 0.0;
        let gauss_markov = match spec.map(|c| c.variation) {
            Some(CurrentVariation::GaussMarkov {
                sigma,
                time_constant,
                seed,
            }) => {
                let gm = GaussMarkov {
                    time_constant,
                    sigma,
                };
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                deviation = gm.sigma * standard_normal(&mut rng);
                Some((gm, rng))
            }
            _ => None,
        };
        Self {
            spec,
            gauss_markov,
            deviation,
        }
    }

    /// The current over the step that starts at `t`.
    pub fn at(&self, t: f64) -> Current {
        let Some(c) = self.spec else {
            return Current::NONE;
        };
        let speed = match c.variation {
            CurrentVariation::Constant {} => c.speed,
            CurrentVariation::Sinusoidal { amplitude, period } => {
                c.speed + amplitude * (2.0 * std::f64::consts::PI * t / period).sin()
            }
            CurrentVariation::GaussMarkov { .. } => c.speed + self.deviation,
        };
        Current {
            speed: speed.max(0.0),
            direction: c.direction_deg.to_radians(),
            vertical: c.vertical,
        }
    }

    /// Advance the random part by one step of `h` (s).
    pub fn advance(&mut self, h: f64) {
        if let Some((gm, rng)) = &mut self.gauss_markov {
            self.deviation = gm.step(self.deviation, h, standard_normal(rng));
        }
    }

    /// `true` when the current changes in time.
    pub fn varies(&self) -> bool {
        self.spec
            .is_some_and(|c| !matches!(c.variation, CurrentVariation::Constant {}))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(variation: CurrentVariation) -> CurrentSpec {
        CurrentSpec {
            speed: 0.5,
            direction_deg: 90.0,
            vertical: 0.0,
            variation,
        }
    }
    const SINE: CurrentVariation = CurrentVariation::Sinusoidal {
        amplitude: 0.2,
        period: 100.0,
    };
    fn gauss_markov(seed: u64) -> CurrentVariation {
        CurrentVariation::GaussMarkov {
            sigma: 0.1,
            time_constant: 20.0,
            seed,
        }
    }

    #[test]
    fn sinusoidal_current_follows_its_formula() {
        let p = CurrentProcess::new(Some(spec(SINE)));
        for t in [0.0, 25.0, 60.0, 75.0] {
            let want = 0.5 + 0.2 * (2.0 * std::f64::consts::PI * t / 100.0).sin();
            assert!((p.at(t).speed - want).abs() < 1e-15);
            assert!((p.at(t).direction - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        }
    }

    #[test]
    fn gauss_markov_current_has_its_mean_spread_and_correlation_time() {
        // 20 000 correlation times at h = 1 s: the sample statistics are within a few
        // percent of the process's (standard error of the variance ~ sqrt(2 T / N)).
        let mut p = CurrentProcess::new(Some(spec(gauss_markov(7))));
        let (h, n) = (1.0, 400_000);
        let mut xs = Vec::with_capacity(n);
        for _ in 0..n {
            xs.push(p.at(0.0).speed - 0.5);
            p.advance(h);
        }
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 0.01, "mean deviation {mean}");
        assert!((var.sqrt() - 0.1).abs() < 0.005, "std {}", var.sqrt());
        // Autocorrelation at a lag of T is exp(-1).
        let lag = 20;
        let c: f64 = xs
            .windows(lag + 1)
            .map(|w| (w[0] - mean) * (w[lag] - mean))
            .sum::<f64>()
            / (n - lag) as f64
            / var;
        assert!(
            (c - (-1.0f64).exp()).abs() < 0.03,
            "autocorrelation at T: {c}"
        );
    }

    #[test]
    fn the_same_seed_gives_the_same_current_and_another_seed_does_not() {
        let run = |seed| {
            let mut p = CurrentProcess::new(Some(spec(gauss_markov(seed))));
            (0..100)
                .map(|_| {
                    p.advance(0.1);
                    p.at(0.0).speed.to_bits()
                })
                .collect::<Vec<_>>()
        };
        assert_eq!(run(7), run(7));
        assert_ne!(run(7), run(8));
    }
}
