//! Torsethaugen's two-peaked spectrum, as MSS computes it (`LIBRARY/environment/
//! torsetSpectrum.m`, after Torsethaugen and Haver 2004): a wind-sea and a swell peak whose
//! shares follow from `Hs` and the peak period; the sea is wind dominated when `Tp` is
//! below `tf = 6.6 Hs^(1/3)`. The constants are MSS's.

use std::f64::consts::PI;

/// The shape of one peak: its normalisation `g0`, `n`, `m`, the peak enhancement `gamma`
/// with its correction `agamma`, the peak period and the peak's height share.
struct Peak {
    g0: f64,
    n: f64,
    m: f64,
    gamma: f64,
    agamma: f64,
    tp: f64,
    hs: f64,
}

/// `g0 = 1 / ((1/m) Gamma((n-1)/m) (n/m)^(-(n-1)/m))`, written as MSS writes both signs.
fn g0(n: f64, m: f64) -> f64 {
    let arg = (n - 1.0) / m;
    if arg < 0.0 {
        1. / ((1. / m) * libm::tgamma(arg) * ((n / m).powf(-arg)))
    } else {
        1. / ((1. / m) * libm::tgamma(arg) / ((n / m).powf(arg)))
    }
}

/// The peak enhancement correction `(1 + f1 ln(gamma)^f2) / gamma` of a peak of `n`, `m`.
fn agamma(n: f64, m: f64, gamma: f64) -> f64 {
    let a1m = 4.1;
    let b1m = 2.0 * (m.powf(0.28)) - 5.3;
    let c1m = -1.45 * (m.powf(0.1)) + 0.96;
    let a2m = 2.2 / (m.powf(3.3)) + 0.57;
    let b2m = -0.58 * (m.powf(0.37)) + 0.53;
    let c2m = -1.04 / (m.powf(1.9)) + 0.94;
    let f1 = if c1m < 0.0 {
        a1m / (n - b1m).powf(-c1m)
    } else {
        a1m * (n - b1m).powf(c1m)
    };
    let f2 = if b2m < 0.0 {
        a2m / n.powf(-b2m) + c2m
    } else {
        a2m * n.powf(b2m) + c2m
    };
    (1.0 + f1 * gamma.ln().powf(f2)) / gamma
}

/// The two peaks (wind sea, swell) of a sea of `hs` and peak period `tp`.
fn peaks(hs: f64, tp: f64) -> (Peak, Peak) {
    let (af, ae, au, a10, a1) = (6.6, 2.0, 25.0, 0.7, 0.5);
    let (kg, kg0, kg1, r, k0, k00, b1) = (35.0, 3.5, 1.0, 0.857, 0.5, 3.2, 2.0);
    let m0: f64 = 4.0;
    let (a20, a2, a3, s0, s1, b2, b3) = (0.6, 0.3, 6.0, 0.08, 3.0, 0.7, 3.0);
    let tf = af * hs.powf(1. / 3.);
    if tp < tf {
        // Wind-sea dominated.
        let tl = ae * (hs.powf(0.5));
        let eps1 = (tf - tp) / (tf - tl);
        let rpw = (1.0 - a10) * (-((eps1 / a1).powf(2.0))).exp() + a10;
        let (hsw, hss) = (rpw * hs, (1. - rpw.powf(2.0)).sqrt() * hs);
        let sp = (2.0 * PI / 9.81) * hsw / (tp.powf(2.0));
        let gammaw = kg * (1.0 + kg0 * (-hs / kg1).exp()) * (sp.powf(r));
        let nw = k0 * hs.sqrt() + k00;
        let mw = m0;
        let (ns, ms) = (nw, mw.max(1.0));
        let wind = Peak {
            g0: g0(nw, mw),
            n: nw,
            m: mw,
            gamma: gammaw,
            agamma: agamma(nw, mw, gammaw),
            tp,
            hs: hsw,
        };
        let swell = Peak {
            g0: g0(ns, ms),
            n: ns,
            m: ms,
            gamma: 1.,
            agamma: agamma(ns, ms, 1.),
            tp: tf + b1,
            hs: hss,
        };
        (wind, swell)
    } else {
        // Swell dominated.
        let epsu = (tp - tf) / (au - tf);
        let rps = (1. - a20) * (-((epsu / a2).powf(2.0))).exp() + a20;
        let (hss, hsw) = (rps * hs, (1. - rps.powf(2.0)).sqrt() * hs);
        let ns = k0 * hs.sqrt() + k00;
        let ms = m0;
        let nw = ns;
        let mw = m0 * (1.0 - b2 * (-hs / b3).exp());
        let s4 = s0 * (1.0 - (-hs / s1).exp());
        let g0w = g0(nw, mw);
        let tpw = ((g0w * hsw.powf(2.0)) / (16.0 * s4 * (0.4f64.powf(nw)))).powf(1. / (nw - 1.));
        let sf = (2.0 * PI / 9.81) * hs / (tf.powf(2.0));
        let gamma_f = kg * (1.0 + kg0 * (-hs / kg1).exp()) * sf.powf(r);
        let gammas = gamma_f * (1. + a3 * epsu);
        let wind = Peak {
            g0: g0w,
            n: nw,
            m: mw,
            gamma: 1.,
            agamma: agamma(nw, mw, 1.),
            tp: tpw,
            hs: hsw,
        };
        let swell = Peak {
            g0: g0(ns, ms),
            n: ns,
            m: ms,
            gamma: gammas,
            agamma: agamma(ns, ms, gammas),
            tp,
            hs: hss,
        };
        (wind, swell)
    }
}

/// One peak's density at `w`: sigma switches from 0.07 to 0.09 after the last frequency
/// whose `f Tp` is below 1 (MSS's `find(.., 'last')`).
fn peak_density(p: &Peak, w: &[f64]) -> Vec<f64> {
    let (sigma_a2, sigma_b2) = (2.0 * 0.07f64.powf(2.0), 2.0 * 0.09f64.powf(2.0));
    let fdenorm = (p.tp * (p.hs.powf(2.0))) / 16.0;
    let fn_: Vec<f64> = w.iter().map(|w| w / (2.0 * PI) * p.tp).collect();
    let last_below = fn_.iter().rposition(|v| *v < 1.0);
    fn_.iter()
        .enumerate()
        .map(|(i, &f)| {
            let sigma2 = if last_below.is_some_and(|l| i <= l) {
                sigma_a2
            } else {
                sigma_b2
            };
            let d = f - 1.0;
            let ftest = (-((d * d) / sigma2)).exp();
            let gamma_f = p.gamma.powf(ftest);
            let gamma_s = f.powf(-p.n) * (-(p.n / p.m) * f.powf(-p.m)).exp();
            p.g0 * p.agamma * gamma_s * gamma_f * fdenorm / (2.0 * PI)
        })
        .collect()
}

/// The density at `w` (rad/s, ascending): the two peaks' sum; all zeros for `hs = 0`, or
/// where MSS's arithmetic turns complex (NaN here), as MSS sets it.
pub(super) fn density(hs: f64, w0: f64, w: &[f64]) -> Vec<f64> {
    if hs <= 0.0 {
        return vec![0.0; w.len()];
    }
    let tp = 2.0 * PI / w0;
    let (wind, swell) = peaks(hs, tp);
    let s: Vec<f64> = peak_density(&wind, w)
        .iter()
        .zip(peak_density(&swell, w))
        .map(|(a, b)| a + b)
        .collect();
    if s.iter().any(|v| v.is_nan()) {
        return vec![0.0; w.len()];
    }
    s
}
