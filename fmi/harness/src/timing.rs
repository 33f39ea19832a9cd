//! The FMUs' real-time benches: one `fmi2DoStep` at a time timed alone ([`time_steps`]), and
//! the statistics of the timings ([`quantile`], [`median`], [`distribution`]).

use std::time::Instant;

use crate::fmi2::{fmi2Boolean, fmi2True, Fmu, OK};

/// The `q`-quantile of sorted `v` (nearest rank).
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    let rank = (q * sorted.len() as f64).ceil() as usize;
    sorted[rank.clamp(1, sorted.len()) - 1]
}

/// The median (nearest rank) of `v`.
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    quantile(&v, 0.5)
}

/// Median, 99 %, 99.9 % and largest of `times`.
pub fn distribution(times: &[f64]) -> [f64; 4] {
    let mut sorted = times.to_vec();
    sorted.sort_by(f64::total_cmp);
    [
        quantile(&sorted, 0.5),
        quantile(&sorted, 0.99),
        quantile(&sorted, 0.999),
        sorted[sorted.len() - 1],
    ]
}

/// `n` steps of `h` from t = 0 through the C function pointer, each timed alone with
/// `Instant` (s); after each (untimed) `event` says whether the step held an event. Panics
/// unless every step is OK.
pub fn time_steps(
    f: &Fmu,
    h: f64,
    n: usize,
    mut event: impl FnMut(&Fmu) -> bool,
) -> (Vec<f64>, Vec<bool>) {
    let do_step = f.api.do_step.unwrap();
    let mut times = Vec::with_capacity(n);
    let mut events = Vec::with_capacity(n);
    event(f);
    let mut t = 0.0;
    for _ in 0..n {
        let start = Instant::now();
        // SAFETY: a live instance of `f.api`'s library.
        let status = unsafe { do_step(f.c, t, h, fmi2True as fmi2Boolean) };
        let elapsed = start.elapsed();
        assert_eq!(status, OK, "{:#?}", f.log.take());
        times.push(elapsed.as_secs_f64());
        events.push(event(f));
        t += h;
    }
    (times, events)
}
