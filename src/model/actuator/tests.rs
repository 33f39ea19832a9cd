//! The actuator component alone (docs/actuator.md; MODEL.md section 10, rows 30 and 34's
//! static part, and the amplifier's modes that rows 33 and 34 run through the FMU).

use super::*;

fn defaults() -> Actuator {
    Actuator::default()
}

/// Relative difference.
fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Row 30: the nonlinear law's slopes at s = 0, i = 0 are k_i = 4 k_a i0 / g0² = 200 N/A and
/// k_s = 4 k_a i0² / g0³ = 8.3333e5 N/m (1e-7 rel), by central differences of the force
/// itself (the law is linear in i at s = 0; in s the truncation is 2 (h/g0)² = 6e-10 at
/// h = 1e-8 m), and the closed-form gradient agrees with them.
#[test]
fn row_30_the_linearisation_at_the_centre() {
    let a = defaults();
    let (hs, hi) = (1e-8, 1e-4);
    let ks = (a.force(hs, 0.0) - a.force(-hs, 0.0)) / (2.0 * hs);
    let ki = (a.force(0.0, hi) - a.force(0.0, -hi)) / (2.0 * hi);
    assert!(rel(ki, 200.0) < 1e-7, "k_i = {ki}");
    assert!(rel(ks, 8.333_333_333e5) < 1e-7, "k_s = {ks}");
    assert!(rel(a.current_gain(), ki) < 1e-7 && rel(a.negative_stiffness(), ks) < 1e-7);
    let (ds, di) = a.force_gradient(0.0, 0.0);
    assert!(rel(ds, a.negative_stiffness()) < 1e-14 && rel(di, a.current_gain()) < 1e-14);
}

/// The closed-form gradient off the centre (s = 1.5e-4 m, i = 1.3 A) against central
/// differences (steps 1e-8 m, 1e-5 A: truncation below 1e-8 rel).
#[test]
fn the_gradient_off_the_centre() {
    let a = defaults();
    let (s, i) = (1.5e-4, 1.3);
    let (ds, di) = a.force_gradient(s, i);
    let fd_s = (a.force(s + 1e-8, i) - a.force(s - 1e-8, i)) / 2e-8;
    let fd_i = (a.force(s, i + 1e-5) - a.force(s, i - 1e-5)) / 2e-5;
    assert!(rel(ds, fd_s) < 1e-7, "{ds} {fd_s}");
    assert!(rel(di, fd_i) < 1e-7, "{di} {fd_i}");
}

/// The linearised law is the tangent f = k_i i + k_s s, and both laws are odd: f(−s, −i) =
/// −f(s, i) (the two magnets mirror each other).
#[test]
fn the_linearised_law_and_the_symmetry() {
    let nonlinear = defaults();
    let linear = Actuator {
        law: ForceLaw::Linearised,
        ..nonlinear
    };
    for (s, i) in [(1e-4, 0.5), (-2e-4, 1.7), (3e-5, -2.2)] {
        assert_eq!(
            linear.force(s, i),
            linear.current_gain() * i + linear.negative_stiffness() * s
        );
        for a in [nonlinear, linear] {
            assert!((a.force(-s, -i) + a.force(s, i)).abs() <= 1e-12 * a.force(s, i).abs());
        }
    }
    // The law is odd, so the linearisation's error is third order: relative to the force, of
    // the order of (s/g0)² and (i/i0)², a few 1e-4 at s = g0/100, i = i0/100.
    let (s, i) = (6e-6, 0.025);
    assert!(rel(linear.force(s, i), nonlinear.force(s, i)) < 1e-3);
    assert!(
        rel(linear.force(s, i), nonlinear.force(s, i)) > 1e-6,
        "a real difference"
    );
}

/// Row 34's static part: i_lim = min(i0, i_max − i0) = 2.5 A, and at the centre the force
/// there is k_a [(i0 + i_lim)² − (i0 − i_lim)²] / g0² = 500 N (1e-9 rel).
#[test]
fn row_34_the_current_limit_and_its_force() {
    let a = defaults();
    assert_eq!(a.current_limit(), 2.5);
    let expected = 7.2e-6 * ((2.5f64 + 2.5).powi(2) - 0.0) / 6.0e-4f64.powi(2);
    assert!(rel(a.force(0.0, a.current_limit()), expected) < 1e-9);
    assert!(rel(expected, 500.0) < 1e-9);
    let low_bias = Actuator {
        bias_current: 1.0,
        ..a
    };
    assert_eq!(low_bias.current_limit(), 1.0);
    let high_bias = Actuator {
        bias_current: 4.0,
        ..a
    };
    assert_eq!(high_bias.current_limit(), 1.0);
}

/// The command clamp: beyond ±i_lim the loop follows the limit; a command exactly on the
/// limit keeps the mode it had (no chattering), unless its rate takes it across.
#[test]
fn the_command_clamp_and_a_command_on_the_limit() {
    let a = defaults();
    let free = Mode::default();
    let upper = |slew| Mode {
        command: Clamp::Upper,
        slew,
    };
    assert_eq!(a.mode_from(free, 2.5, 10.0, 0.0).command, Clamp::Upper);
    assert_eq!(a.mode_from(free, -2.5, -10.0, 0.0).command, Clamp::Lower);
    assert_eq!(a.mode_from(free, 1.0, 1.0, 0.0), free);
    // On the limit: the rate decides, else the mode before.
    assert_eq!(a.mode_from(free, 2.5, 2.5, 0.0), free);
    assert_eq!(
        a.mode_from(upper(Clamp::Free), 2.5, 2.5, 0.0),
        upper(Clamp::Free)
    );
    assert_eq!(a.mode_from(free, 2.5, 2.5, 1.0).command, Clamp::Upper);
    assert_eq!(
        a.mode_from(upper(Clamp::Free), 2.5, 2.5, -1.0).command,
        Clamp::Free
    );
    // Clamped, the current follows i_lim, not the command.
    let m = a.mode_from(free, 2.0, 10.0, 0.0);
    assert_eq!(m, upper(Clamp::Free));
    assert_eq!(a.current_rate(m, 2.0, 10.0), 9425.0 * 0.5);
    assert!(m.saturated() && !free.saturated());
}

/// Row 33's switch point: after a command step 0 → 2 A the current rises at S while the
/// demand ω_a (2 − i) exceeds S; the slew function ω_a (2 − i) − S vanishes at i = 2 − S/ω_a,
/// where the free rate equals S (the rate is continuous across the switch: no kink in i').
#[test]
fn row_33_the_slew_switch_point() {
    let a = defaults();
    let m = a.mode_from(Mode::default(), 0.0, 2.0, 0.0);
    assert_eq!(
        m,
        Mode {
            command: Clamp::Free,
            slew: Clamp::Upper
        }
    );
    assert_eq!(a.current_rate(m, 0.0, 2.0), a.slew_rate);
    let switch = 2.0 - a.slew_rate / a.bandwidth;
    let (g, dg) = a.event_functions(m, switch, 2.0, 0.0);
    assert!(g[SLEW_EVENT].abs() < 1e-12 * a.slew_rate);
    assert!(rel(dg[SLEW_EVENT], -a.bandwidth * a.slew_rate) < 1e-15);
    let after = a.mode_from(m, switch, 2.0, 0.0);
    assert_eq!(after, Mode::default());
    assert!(rel(a.current_rate(after, switch, 2.0), a.slew_rate) < 1e-12);
}

/// The event functions' rates are their time derivatives along the motion i' =
/// current_rate, i_ref' given, in every mode (central differences, 1e-6 rel), and each is
/// positive where its mode holds.
#[test]
fn the_event_rates_are_the_derivatives_along_the_motion() {
    let a = defaults();
    let cases = [
        (0.3, 1.0, 40.0),  // free, free
        (0.0, 2.0, 100.0), // free command, slew upper
        (0.1, -2.0, 7.0),  // free command, slew lower
        (2.0, 4.0, -30.0), // command upper, free slew
        (-1.0, -6.0, 3.0), // command lower, slew lower
    ];
    for (current, command, command_rate) in cases {
        let mode = a.mode_from(Mode::default(), current, command, command_rate);
        let (g, dg) = a.event_functions(mode, current, command, command_rate);
        let di = a.current_rate(mode, current, command);
        let h = 1e-7;
        let at = |s: f64| {
            a.event_functions(
                mode,
                current + s * di,
                command + s * command_rate,
                command_rate,
            )
            .0
        };
        let (plus, minus) = (at(h), at(-h));
        for k in 0..EVENTS {
            assert!(g[k] > 0.0, "{mode:?}: function {k} = {}", g[k]);
            let fd = (plus[k] - minus[k]) / (2.0 * h);
            assert!(
                (fd - dg[k]).abs() <= 1e-6 * dg[k].abs().max(1.0),
                "{mode:?} {k}: {fd} {}",
                dg[k]
            );
        }
    }
}

/// Impossible parameters are refused naming the parameter: each not finite or not positive,
/// a bias current at or above the coil limit, an air gap not larger than the clearance plus
/// misalignment.
#[test]
fn impossible_parameters_are_refused_naming_the_parameter() {
    let a = defaults();
    assert_eq!(a.validate(3e-4), Ok(()));
    type Spoil = fn(&mut Actuator);
    let spoil: [(Spoil, Field); 8] = [
        (|a| a.force_constant = 0.0, Field::ForceConstant),
        (|a| a.bias_current = f64::NAN, Field::BiasCurrent),
        (|a| a.air_gap = -1.0, Field::AirGap),
        (|a| a.max_current = f64::INFINITY, Field::MaxCurrent),
        (|a| a.bandwidth = 0.0, Field::Bandwidth),
        (|a| a.slew_rate = -5.0, Field::SlewRate),
        (|a| a.bias_current = 5.0, Field::BiasCurrent),
        (|a| a.air_gap = 3e-4, Field::AirGap),
    ];
    for (spoil, field) in spoil {
        let mut b = a;
        spoil(&mut b);
        let refusal = b.validate(3e-4).expect_err("refused");
        assert_eq!(refusal.field, field, "{refusal:?}");
    }
    assert_eq!(Field::MaxCurrent.suffix(), "iMax");
}
