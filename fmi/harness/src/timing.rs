//! The FMUs' real-time benches: one `fmi2DoStep` at a time timed alone ([`time_steps`]), a
//! case run several times with each step's smallest time kept ([`repeat`], [`Repeated`]), the
//! command line ([`BenchArgs`]) and the statistics of the timings ([`quantile`], [`median`],
//! [`distribution`]).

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

/// The real-time benches' command line: `--runs N` (default 7, at least 3) and `--seconds S`
/// of simulated time (default 1); anything else (cargo bench passes `--bench`) is ignored.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BenchArgs {
    pub runs: usize,
    pub seconds: f64,
}

impl BenchArgs {
    /// The arguments of this process.
    pub fn from_env() -> Self {
        Self::parse(std::env::args().skip(1))
    }

    /// `args` without the program name. Panics on a flag without a number.
    pub fn parse(args: impl IntoIterator<Item = String>) -> Self {
        let (mut runs, mut seconds) = (7usize, 1.0f64);
        let mut args = args.into_iter();
        while let Some(arg) = args.next() {
            match arg.as_str() {
                "--runs" => runs = args.next().and_then(|v| v.parse().ok()).expect("--runs N"),
                "--seconds" => {
                    seconds = args
                        .next()
                        .and_then(|v| v.parse().ok())
                        .expect("--seconds S")
                }
                _ => {}
            }
        }
        BenchArgs {
            runs: runs.max(3),
            seconds,
        }
    }
}

/// A case timed `runs` times over the same `n` steps ([`repeat`]).
#[derive(Clone, Debug)]
pub struct Repeated<T> {
    /// Each run's step times (s).
    pub times: Vec<Vec<f64>>,
    /// Each run's [`distribution`].
    pub stats: Vec<[f64; 4]>,
    /// For every step its smallest time over the runs (s): the same step is the same
    /// computation in every run, so the minimum is its cost without interruptions by a shared
    /// machine.
    pub own: Vec<f64>,
    /// The last run's per-step events and its result.
    pub events: Vec<bool>,
    pub last: T,
}

/// `run` once with `n.min(2000)` steps as a warm-up, then `runs` times with `n` steps; `run(n)`
/// returns each step's time, whether it held an event and a result of the run (a count).
pub fn repeat<T>(
    runs: usize,
    n: usize,
    mut run: impl FnMut(usize) -> (Vec<f64>, Vec<bool>, T),
) -> Repeated<T> {
    run(n.min(2000));
    let mut times = Vec::with_capacity(runs);
    let mut stats = Vec::with_capacity(runs);
    let mut own = vec![f64::INFINITY; n];
    let mut last = None;
    for _ in 0..runs {
        let (t, events, result) = run(n);
        stats.push(distribution(&t));
        for (o, s) in own.iter_mut().zip(&t) {
            *o = o.min(*s);
        }
        times.push(t);
        last = Some((events, result));
    }
    let (events, last) = last.expect("at least one run");
    Repeated {
        times,
        stats,
        own,
        events,
        last,
    }
}

impl<T> Repeated<T> {
    /// Statistic `k` of [`distribution`] (median, 99 %, 99.9 %, largest): its median over the
    /// runs (s).
    pub fn column(&self, k: usize) -> f64 {
        median(self.stats.iter().map(|s| s[k]).collect())
    }

    /// The step of the largest own time, and that time (s).
    pub fn worst(&self) -> (usize, f64) {
        self.own
            .iter()
            .copied()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .expect("at least one step")
    }

    /// The share of the steps within `bound` (s): its median over the runs.
    pub fn share_within(&self, bound: f64) -> f64 {
        median(
            self.times
                .iter()
                .map(|t| t.iter().filter(|&&s| s <= bound).count() as f64 / t.len() as f64)
                .collect(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arguments_default_and_parse() {
        let none = BenchArgs::parse(Vec::<String>::new());
        assert_eq!(
            none,
            BenchArgs {
                runs: 7,
                seconds: 1.0
            }
        );
        let args = ["--bench", "--runs", "5", "--seconds", "0.5"].map(String::from);
        assert_eq!(
            BenchArgs::parse(args),
            BenchArgs {
                runs: 5,
                seconds: 0.5
            }
        );
        // Fewer than 3 runs would leave the medians of the runs meaningless.
        let one = ["--runs", "1"].map(String::from);
        assert_eq!(BenchArgs::parse(one).runs, 3);
    }

    #[test]
    fn repeat_takes_each_steps_minimum() {
        // The warm-up is r = 0, the runs r = 1, 2, 3; run r's step i takes (i + 1) ∓ (r − 1)
        // (− for even i): each step's minimum is i + 1 − 2 for even i (r = 3), i + 1 for odd
        // i (r = 1).
        let mut r = -1.0;
        let rep = repeat(3, 4, |n| {
            r += 1.0;
            let times = (0..n)
                .map(|i| (i + 1) as f64 + if i % 2 == 0 { -(r - 1.0) } else { r - 1.0 })
                .collect();
            (times, vec![false; n], r)
        });
        assert_eq!(rep.own, vec![-1.0, 2.0, 1.0, 4.0]);
        assert_eq!(rep.last, 3.0);
        assert_eq!(rep.worst(), (3, 4.0));
        // The runs' steps are [1, 2, 3, 4], [0, 3, 2, 5], [−1, 4, 1, 6]: within 3.0 are 3, 3
        // and 2 of the 4, shares with the median 3/4.
        assert_eq!(rep.share_within(3.0), 0.75);
    }
}
