//! Benchmark of the rayon ensemble engine (issue 22, docs/ensembles.md): the cases of
//! docs/ensembles/default-drop.toml (the default drop over the unbalance phase, 0.5 s after
//! the failure) run on rayon pools of 1 and 2 threads. Prints the median over 5 repeats of
//! the wall time of 64 cases, the cases per second per core, and the speed-up from 1 to 2
//! threads (the machine is shared: read medians and ratios, not single timings).
//!
//! Run: `cargo bench -p rotor_studies --bench ensemble`.

use std::time::Instant;

use rayon::prelude::*;
use rotor_studies::analysis::ensemble::{case, Ensemble};

const CASES: u64 = 64;
const REPEATS: usize = 5;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../docs/ensembles/default-drop.toml"
    );
    let text = std::fs::read_to_string(path).expect("the default ensemble file");
    let e = Ensemble::parse(&text).expect("a valid ensemble");
    let mut medians = Vec::new();
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a pool");
        let times: Vec<f64> = (0..REPEATS)
            .map(|_| {
                let started = Instant::now();
                let failed = pool.install(|| {
                    (0..CASES)
                        .into_par_iter()
                        .filter(|&i| case::run(&e, i).is_err())
                        .count()
                });
                assert_eq!(failed, 0, "every case of the default drop runs");
                started.elapsed().as_secs_f64()
            })
            .collect();
        let wall = median(times);
        println!(
            "ensemble default drop, {CASES} cases on {threads} thread(s): median {:.3} s, \
             {:.1} ms per case, {:.1} cases/s per core",
            wall,
            1e3 * wall / CASES as f64,
            CASES as f64 / wall / threads as f64
        );
        medians.push(wall);
    }
    println!(
        "speed-up 1 -> 2 threads: {:.2} (parallel efficiency {:.0} %)",
        medians[0] / medians[1],
        50.0 * medians[0] / medians[1]
    );
}
