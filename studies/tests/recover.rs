//! Row 35 of the specification (docs/actuator.md, "Recovery after a shock (row 35)"): the
//! recovery study's outcome on each side of the boundary, for each AMB model.

use rotor_aux_bearing::model::actuator::AmbModel;
use rotor_studies::analysis::recover::{run_traced, Held, Outcome, RecoverSpec, Recovery};
use rotor_studies::analysis::Case;

/// The planar defaults with `model` at η.
fn case(model: AmbModel, eta: f64) -> Case {
    let mut c = Case::default();
    c.params.amb_model = model;
    c.set_eta(eta);
    c
}

/// A run of a 1 ms pulse of `force` N along −y (the study's defaults) and its check samples.
fn recover(model: AmbModel, eta: f64, force: f64) -> (Recovery, Vec<[f64; 6]>, Case) {
    let c = case(model, eta);
    let spec = RecoverSpec {
        force,
        ..RecoverSpec::default()
    };
    let mut trace = Vec::new();
    let r = run_traced(&c, &spec, Some(&mut trace)).expect("the run");
    (r, trace, c)
}

/// Caught: every check sample of the 50 forcing periods from the catch on is out of contact
/// (N = 0) and within 0.1 c of the steady orbit, and the window lasts 50 periods.
fn assert_caught_window(r: &Recovery, trace: &[[f64; 6]], c: &Case, spec: &RecoverSpec) {
    let from = r.pulse_start + spec.duration + r.caught_after.expect("caught");
    let period = c.forcing_period();
    let window: Vec<_> = trace.iter().filter(|s| s[0] >= from - 1e-12).collect();
    let span = window.last().unwrap()[0] - window[0][0];
    assert!(
        span >= spec.caught_periods * period * (1.0 - 1e-9),
        "the clean window lasts {span} s, need {} periods of {period} s",
        spec.caught_periods
    );
    for s in window {
        assert_eq!(s[3], 0.0, "no contact at t = {} in the window", s[0]);
        assert!(
            s[2] < spec.caught_radius,
            "within 0.1 c of the orbit at t = {}: {} c",
            s[0],
            s[2]
        );
    }
}

/// The largest distance from the orbit that a rectangular pulse F for τ gives the linear
/// spring–damper after it, undamped: x = (F/k1) · 2 |sin(ω_n τ/2)| (ζ = 0.017 lowers it by
/// about ζ ω_n times the time to the peak, under 5 %).
fn linear_excursion(c: &Case, force: f64, tau: f64) -> f64 {
    let p = &c.params;
    force / p.amb_stiffness * 2.0 * (p.natural_frequency() * tau / 2.0).sin().abs() / p.clearance
}

/// Row 35, small pulse, both AMB models: F = 300 N for 1 ms at η = 1.5 moves the rotor
/// 0.34 c off its orbit (linear theory, 5 % for the spring–damper; 10 % for the currents,
/// whose loop is the spring–damper's up to the amplifier's lag when not saturated), less than
/// the clearance minus the unbalance orbit (0.175 c): no touchdown, back on the orbit.
#[test]
fn row_35_a_small_pulse_does_not_touch_down() {
    let spec = RecoverSpec::default();
    for (model, tol) in [(AmbModel::SpringDamper, 0.05), (AmbModel::Currents, 0.10)] {
        let (r, trace, c) = recover(model, 1.5, 300.0);
        assert_eq!(r.outcome, Outcome::NoTouchdown, "{model:?}: {r:?}");
        assert_eq!(r.contacts, 0);
        assert_eq!(r.peak_normal_force, 0.0);
        assert_eq!(r.saturated_time, 0.0, "{model:?}: never at the limits");
        let expected = linear_excursion(&c, 300.0, spec.duration);
        assert!(
            (r.max_deviation - expected).abs() < tol * expected,
            "{model:?}: excursion {} c against {expected} c",
            r.max_deviation
        );
        assert_caught_window(&r, &trace, &c, &spec);
    }
}

/// Row 35, large pulse, both AMB models: F = 1500 N for 1 ms at η = 1.5 would move the linear
/// rotor 1.68 c off its orbit: it touches down (contact onsets, N > 0), and with μ = 0.015 the
/// AMB catches it again: no contact and within 0.1 c of the orbit for 50 periods. The currents
/// sit at their limits for part of it (amb.saturated).
#[test]
fn row_35_a_large_pulse_touches_down_and_is_caught() {
    let spec = RecoverSpec::default();
    for model in [AmbModel::SpringDamper, AmbModel::Currents] {
        let (r, trace, c) = recover(model, 1.5, 1500.0);
        assert!(linear_excursion(&c, 1500.0, spec.duration) > 1.0);
        assert_eq!(r.outcome, Outcome::Caught, "{model:?}: {r:?}");
        assert!(r.contacts > 0 && r.peak_normal_force > 0.0, "{r:?}");
        assert_eq!(
            r.saturated_time > 0.0,
            model == AmbModel::Currents,
            "{model:?}: the limits are the actuator's"
        );
        assert_caught_window(&r, &trace, &c, &spec);
    }
}

/// Row 35, not caught within the watch (120 periods). The spring–damper just above resonance
/// (η = 1.1, its unbalance orbit 0.56 c) after F = 1100 N stays on the race in a rub: some
/// check sample of the last 50 periods has N > 0. The current-driven AMB at η = 0.8 (orbit
/// 0.17 c) after the same pulse leaves the race for a large orbit with its currents at their
/// limits: the last 50 periods are clear of the race, but more than 0.5 c from the steady orbit
/// at times, and the actuator saturated for most of the watch.
#[test]
fn row_35_a_large_pulse_nearer_resonance_is_not_caught() {
    let spec = RecoverSpec::default();
    for (model, eta, held) in [
        (AmbModel::SpringDamper, 1.1, Held::Rub),
        (AmbModel::Currents, 0.8, Held::OffOrbit),
    ] {
        let (r, trace, c) = recover(model, eta, 1100.0);
        assert_eq!(r.outcome, Outcome::Held(held), "{model:?}: {r:?}");
        assert!(r.caught_after.is_none() && r.contacts > 0);
        let end = trace.last().unwrap()[0];
        let last: Vec<_> = trace
            .iter()
            .filter(|s| s[0] >= end - spec.caught_periods * c.forcing_period())
            .collect();
        match held {
            Held::Rub => assert!(
                last.iter().any(|s| s[3] > 0.0),
                "in contact in the last 50 periods"
            ),
            _ => {
                assert!(last.iter().all(|s| s[3] == 0.0), "clear of the race");
                assert!(
                    last.iter().any(|s| s[2] > 0.5),
                    "more than 0.5 c off the orbit in the last 50 periods"
                );
                assert!(r.saturated_time > 0.5 * r.watched, "{r:?}");
            }
        }
    }
}
