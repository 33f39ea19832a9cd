//! The classification of `analysis` on constructed cases whose answer is known.
//!
//! Cases with a misaligned bearing (bearing.xs = 0.8 c, linear contact kc = 1e8 N/m, otherwise
//! docs/model.md §3 defaults, from rest at the centre, 500 transient periods) were found by
//! sweeping η with `rotor-studies bifurcation` (docs/figures.md, Fig. 3b): period-3 at
//! η = 0.825, period-2 at η = 1.15 and chaos at η = 1.30, the same under both protocols.

use rotor_studies::analysis::classify::{find_period, zero_one_test, Motion};
use rotor_studies::analysis::section::{sample, settle, Section};
use rotor_studies::analysis::setup::Case;

#[path = "support/cases.rs"]
mod cases;
use cases::{classified, misaligned};

fn run(case: &Case, sampled: usize) -> (Section, rotor_studies::analysis::Classification) {
    let mut sim = case.start().unwrap();
    settle(&mut sim, 500).unwrap();
    let after = sim;
    let section = sample(&mut sim, sampled).unwrap();
    let c = classified(case, &section, &after);
    (section, c)
}

/// docs/model.md row 2/14: at η = 0.55 the linear unbalance response (radius 0.042197 c) never
/// touches: no-contact period-1, whose section is one point.
#[test]
fn linear_response_is_no_contact_period_1() {
    let mut case = Case::default();
    case.set_eta(0.55);
    let (section, c) = run(&case, 100);
    assert_eq!(c.motion, Motion::NoContactPeriod1);
    assert_eq!(section.onsets, 0);
    assert_eq!(section.contact_fraction, 0.0);
    let p = section.points[50];
    let r = (p.x * p.x + p.y * p.y).sqrt();
    assert!((r - 0.042197).abs() < 1e-5, "section radius {r}");
    assert!(c.best_return < 1e-6, "return distance {}", c.best_return);
}

#[test]
fn misaligned_impacting_orbit_at_eta_1_15_is_period_2() {
    let (section, c) = run(&misaligned(1.15), 100);
    assert_eq!(c.motion, Motion::Periodic(2), "{c:?}");
    assert!(
        section.onsets >= 100,
        "impacts every period: {}",
        section.onsets
    );
    // The two section points are distinct (not a period-1 counted twice).
    let (a, b) = (section.points[0].vector(), section.points[1].vector());
    assert!((a[0] - b[0]).abs() > 1e-2, "{a:?} {b:?}");
}

#[test]
fn misaligned_orbit_at_eta_0_825_is_period_3() {
    let (_, c) = run(&misaligned(0.825), 100);
    assert_eq!(c.motion, Motion::Periodic(3), "{c:?}");
}

/// Chaos: the largest Lyapunov exponent is clearly positive (≈ 0.4–0.5 per period) and the
/// 0–1 test agrees (K near 1). Estimated over 1000 periods: over 200 the finite-time estimate
/// still scatters (0.14 to 0.5 between integrations that differ by rounding).
#[test]
fn misaligned_orbit_at_eta_1_30_is_chaotic() {
    let (section, c) = run(&misaligned(1.30), 1000);
    assert_eq!(c.motion, Motion::Chaotic, "{c:?}");
    assert!(c.lyapunov > 0.2, "λ = {}", c.lyapunov);
    assert!(c.k01 > 0.9, "K = {}", c.k01);
    assert!(find_period(&section.points, 1e-4, 12).is_none());
}

/// The 0–1 test on series with a known answer: the logistic map at r = 4 (chaotic) and a
/// quasi-periodic sum of two incommensurate sines (regular).
#[test]
fn zero_one_test_separates_chaos_from_regular_series() {
    let mut x: f64 = 0.3;
    let chaotic: Vec<f64> = (0..1000)
        .map(|_| {
            x = 4.0 * x * (1.0 - x);
            x
        })
        .collect();
    let k = zero_one_test(&chaotic);
    assert!(k > 0.9, "logistic map K = {k}");
    let regular: Vec<f64> = (0..1000)
        .map(|j| (j as f64 * 0.7).sin() + 0.5 * (j as f64 * 0.7 * 2f64.sqrt()).sin())
        .collect();
    let k = zero_one_test(&regular);
    assert!(k.abs() < 0.2, "quasi-periodic K = {k}");
}

#[test]
fn motion_labels_round_trip() {
    for m in [
        Motion::NoContactPeriod1,
        Motion::Periodic(1),
        Motion::Periodic(7),
        Motion::QuasiPeriodic,
        Motion::Chaotic,
    ] {
        assert_eq!(Motion::from_label(&m.label()), Some(m));
    }
}
