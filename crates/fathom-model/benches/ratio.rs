//! The speed of each vehicle's `xdot` relative to NPS AUV II's, interleaved
//! (`cargo bench -p fathom-model --bench ratio`): 30 rounds of 200 000 calls per model, the
//! models taking turns within each round, and the best round of each (the machine's other
//! load only slows a round down). On a shared machine this ratio is steadier than two
//! criterion figures taken minutes apart. Figures: `docs/PERFORMANCE.md`.

#![allow(missing_docs, reason = "a benchmark program")]

use std::hint::black_box;
use std::time::Instant;

use fathom_model::linearize::trim;
use fathom_model::{Current, NpsAuv2, Otter, Remus100, Vehicle};

/// The best time per call (s) of `f` over the rounds, `f` called `n` times per round.
struct Best(f64);

impl Best {
    fn round(&mut self, n: u32, mut f: impl FnMut()) {
        let t0 = Instant::now();
        for _ in 0..n {
            f();
        }
        self.0 = self.0.min(t0.elapsed().as_secs_f64() / f64::from(n));
    }
}

fn main() {
    let nps = NpsAuv2::default();
    let remus = Remus100::default();
    let otter = Otter::default();
    let c = Current {
        speed: 0.3,
        direction: 1.0,
        vertical: 0.0,
    };
    let (tn, tr, to) = match (
        trim(&nps, 1.2, 10.0),
        trim(&remus, 1.5, 10.0),
        trim(&otter, 1.5, 0.0),
    ) {
        (Ok(a), Ok(b), Ok(c)) => (a, b, c),
        _ => {
            eprintln!("a trim failed");
            return;
        }
    };
    let (mut n, mut r, mut o) = (Best(f64::MAX), Best(f64::MAX), Best(f64::MAX));
    let calls = 200_000;
    for _ in 0..30 {
        n.round(calls, || {
            let _ = black_box(nps.xdot(black_box(&tn.x), black_box(&tn.u), black_box(&c)));
        });
        r.round(calls, || {
            let _ = black_box(remus.xdot(black_box(&tr.x), black_box(&tr.u), black_box(&c)));
        });
        o.round(calls, || {
            let _ = black_box(otter.xdot(black_box(&to.x), black_box(&to.u), black_box(&c)));
        });
    }
    println!(
        "xdot, best of 30 interleaved rounds: nps-auv2 {:.1} ns, remus100 {:.1} ns ({:.2} x), otter {:.1} ns ({:.2} x)",
        n.0 * 1e9,
        r.0 * 1e9,
        r.0 / n.0,
        o.0 * 1e9,
        o.0 / n.0
    );
}
