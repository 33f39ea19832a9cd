//! The integrator on systems with known solutions.

use super::{HybridSystem, Integrator, Method, SolverError, SolverSettings};

/// x'' = -x, with an event when x crosses `level` (mode-signed: s = ±(x - level)).
struct Oscillator {
    level: f64,
    above: bool,
    events: Vec<f64>,
}

impl HybridSystem<2, 1, 1> for Oscillator {
    fn derivatives(&self, _t: f64, y: &[f64; 2], dydt: &mut [f64; 2], dqdt: &mut [f64; 1]) {
        dydt[0] = y[1];
        dydt[1] = -y[0];
        // Quadrature of x²: ∫ sin² = t/2 - sin(2t)/4.
        dqdt[0] = y[0] * y[0];
    }
    fn event_functions(
        &self,
        _t: f64,
        y: &[f64; 2],
        dydt: &[f64; 2],
        s: &mut [f64; 1],
        ds: &mut [f64; 1],
    ) {
        let sign = if self.above { 1.0 } else { -1.0 };
        s[0] = sign * (y[0] - self.level);
        ds[0] = sign * dydt[0];
    }
    fn handle_event(&mut self, t: f64, _y: &[f64; 2], _index: usize) {
        self.above = !self.above;
        self.events.push(t);
    }
}

fn oscillator(level: f64) -> (Oscillator, Integrator<2, 1, 1>) {
    let settings = SolverSettings {
        rtol: 1e-10,
        max_step: 0.5,
        ..SolverSettings::default()
    };
    // x = sin t, v = cos t.
    let integrator = Integrator::new(settings, [1.0, 1.0], 0.0, [0.0, 1.0], [0.0]);
    (
        Oscillator {
            level,
            above: false,
            events: Vec::new(),
        },
        integrator,
    )
}

#[test]
fn reaches_exact_end_times_and_matches_the_solution() {
    let (mut sys, mut integ) = oscillator(2.0); // never crossed
    let mut t_end = 0.0;
    for k in 1..=1000 {
        // Irregular communication points.
        t_end += 0.01 * (1.0 + (k % 7) as f64);
        integ.advance_to(&mut sys, t_end).unwrap();
        assert_eq!(integ.t(), t_end, "lands exactly on the requested time");
    }
    let y = integ.state();
    assert!(
        (y[0] - t_end.sin()).abs() < 1e-8 && (y[1] - t_end.cos()).abs() < 1e-8,
        "{y:?} at {t_end}"
    );
    // The quadrature's local error is controlled to rtol = 1e-10 relative; over the ~800 steps
    // to t = 40 its global error may grow to ~100 rtol.
    let q = integ.quadratures()[0];
    assert!(
        (q - (t_end / 2.0 - (2.0 * t_end).sin() / 4.0)).abs() < 1e-8 * q,
        "quadrature {q}, error {:e}",
        q - (t_end / 2.0 - (2.0 * t_end).sin() / 4.0)
    );
    assert!(sys.events.is_empty());
}

#[test]
fn locates_crossings_to_the_event_tolerance() {
    // sin t = 0.5 at t = π/6 + 2πk and 5π/6 + 2πk.
    let (mut sys, mut integ) = oscillator(0.5);
    integ.advance_to(&mut sys, 13.0).unwrap();
    let pi = std::f64::consts::PI;
    let expected = [
        pi / 6.0,
        5.0 * pi / 6.0,
        pi / 6.0 + 2.0 * pi,
        5.0 * pi / 6.0 + 2.0 * pi,
    ];
    assert_eq!(sys.events.len(), expected.len(), "{:?}", sys.events);
    for (t, e) in sys.events.iter().zip(expected) {
        // The solution itself is accurate to ~1e-10; the location to 1e-13 s on top of it.
        assert!((t - e).abs() < 1e-9, "event at {t}, expected {e}");
    }
}

#[test]
fn finds_a_crossing_that_starts_and_ends_inside_one_step() {
    // sin t exceeds 0.9999 for 0.028 around π/2; a max step of 0.5 hides it between step ends.
    let (mut sys, mut integ) = oscillator(0.9999);
    integ.advance_to(&mut sys, 3.0).unwrap();
    assert_eq!(sys.events.len(), 2, "{:?}", sys.events);
    let half_width = (0.9999f64).acos();
    let pi2 = std::f64::consts::FRAC_PI_2;
    // Near the top x' = cos t ≈ 0.014, so a state error of 1e-10 moves the crossing by ~1e-8.
    for (t, e) in sys.events.iter().zip([pi2 - half_width, pi2 + half_width]) {
        assert!(
            (t - e).abs() < 3e-8,
            "event at {t}, expected {e}, error {:e}",
            t - e
        );
    }
}

/// A system that asks to switch again the moment it has switched: the integrator must stop
/// with a Zeno error instead of hanging.
struct Chatter;

impl HybridSystem<1, 0, 1> for Chatter {
    fn derivatives(&self, _t: f64, _y: &[f64; 1], dydt: &mut [f64; 1], _dq: &mut [f64; 0]) {
        dydt[0] = 0.0;
    }
    fn event_functions(
        &self,
        _t: f64,
        _y: &[f64; 1],
        _d: &[f64; 1],
        s: &mut [f64; 1],
        ds: &mut [f64; 1],
    ) {
        s[0] = -1.0;
        ds[0] = 0.0;
    }
    fn handle_event(&mut self, _t: f64, _y: &[f64; 1], _index: usize) {}
}

#[test]
fn endless_chattering_ends_in_a_zeno_error() {
    let settings = SolverSettings::default();
    let mut integ: Integrator<1, 0, 1> = Integrator::new(settings, [1.0], 0.0, [0.0], []);
    let err = integ.advance_to(&mut Chatter, 1.0).unwrap_err();
    assert!(matches!(err, SolverError::Zeno { .. }), "{err:?}");
    assert_eq!(integ.t(), 0.0, "stays at the last accepted time");
}

#[test]
fn rejects_an_end_time_in_the_past() {
    let (mut sys, mut integ) = oscillator(2.0);
    integ.advance_to(&mut sys, 1.0).unwrap();
    assert!(matches!(
        integ.advance_to(&mut sys, 0.5),
        Err(SolverError::InvalidEndTime { .. })
    ));
    assert!(matches!(
        integ.advance_to(&mut sys, f64::NAN),
        Err(SolverError::InvalidEndTime { .. })
    ));
    assert_eq!(integ.t(), 1.0);
}

#[test]
fn the_controller_power_is_accurate_to_1e_4() {
    for &x in &[1e-12, 3.7e-5, 0.02, 0.5, 1.0, 1.9, 7.0, 1e4] {
        for &p in &[0.17, 0.04, 0.2, -0.2] {
            let (approx, exact) = (super::step::approx_pow(x, p), x.powf(p));
            assert!(
                ((approx - exact) / exact).abs() < 1e-4,
                "{x}^{p}: {approx} vs {exact}"
            );
        }
    }
}

#[test]
fn keeps_its_step_size_across_short_calls() {
    // Without output interpolation: communication steps of 1e-3 on a problem whose natural
    // step is much longer make every call one step clipped to its end, and the proposed step
    // stays the natural one instead of shrinking to the clipped length.
    let (mut sys, mut integ) = oscillator(2.0);
    integ.set_settings(SolverSettings {
        interpolate_outputs: false,
        ..*integ.settings()
    });
    integ.advance_to(&mut sys, 1.0).unwrap();
    let natural = integ.proposed_step();
    assert!(natural > 0.01, "natural step {natural}");
    let before = integ.stats();
    for k in 1..=1000 {
        integ.advance_to(&mut sys, 1.0 + k as f64 * 1e-3).unwrap();
    }
    let steps = integ.stats().accepted_steps - before.accepted_steps;
    assert_eq!(steps, 1000, "one step per call");
    assert_eq!(integ.stats().rejected_steps, before.rejected_steps);
    assert!(
        integ.proposed_step() >= 0.5 * natural,
        "{} vs {natural}",
        integ.proposed_step()
    );
}

#[test]
fn with_output_interpolation_the_output_grid_does_not_change_the_integration() {
    // Output points only interpolate: the steps taken, the events found and the state
    // reached are bit for bit those of one call to the end.
    let (mut sys_a, mut a) = oscillator(0.5);
    a.advance_to(&mut sys_a, 20.0).unwrap();
    let (mut sys_b, mut b) = oscillator(0.5);
    let mut t = 0.0;
    for k in 0.. {
        t = (t + 1e-3 * (1 + k % 13) as f64).min(20.0);
        b.advance_to(&mut sys_b, t).unwrap();
        assert_eq!(b.t(), t);
        if t == 20.0 {
            break;
        }
    }
    assert_eq!(sys_a.events, sys_b.events);
    assert_eq!(a.stats().accepted_steps, b.stats().accepted_steps);
    assert_eq!(a.state(), b.state());
    assert_eq!(a.quadratures(), b.quadratures());
}

#[test]
fn stopping_at_each_event_follows_the_steps_of_one_call() {
    // FMI 3.0's early return (docs/fmi-conformance.md): a master on a grid of 0.37 that calls
    // `advance_to_first_event` and, after each early return, asks again for the same grid
    // point. Every return is at an event, with the integrator standing on it; the events, the
    // steps and the state at t = 13 are bit for bit those of plain calls on the grid, which
    // take the same steps as one call to the end (the test above). sin t = 0.5 four times.
    let grid = |k: usize| (0.37 * k as f64).min(13.0);
    let (mut sys_a, mut a) = oscillator(0.5);
    let (mut sys_b, mut b) = oscillator(0.5);
    let mut returns = Vec::new();
    for k in 1.. {
        let t_end = grid(k);
        a.advance_to(&mut sys_a, t_end).unwrap();
        loop {
            let (_, event) = b.advance_to_first_event(&mut sys_b, t_end).unwrap();
            match event {
                Some(te) => {
                    assert_eq!(b.t(), te, "the integrator stands on the event it returns");
                    assert_eq!(sys_b.events.last(), Some(&te), "the event was handled");
                    assert!(te <= t_end);
                    returns.push(te);
                }
                None => break,
            }
        }
        assert_eq!(b.t(), t_end);
        if t_end == 13.0 {
            break;
        }
    }
    assert_eq!(sys_a.events.len(), 4, "{:?}", sys_a.events);
    assert_eq!(returns, sys_a.events);
    assert_eq!(sys_b.events, sys_a.events);
    assert_eq!(a.stats().accepted_steps, b.stats().accepted_steps);
    assert_eq!(a.state(), b.state());
    assert_eq!(a.quadratures(), b.quadratures());
}

/// The rotor from x = 0.9 c at rest, integrated over `periods` forcing periods; the `k`-th
/// output comes `step(k)` periods after the one before. Also returns how many calls ended
/// before an event they had found (deferred to the next call).
fn rotor_run(
    params: crate::model::Parameters,
    eta: f64,
    periods: f64,
    step: impl Fn(u32) -> f64,
) -> (crate::simulation::Simulation, u32) {
    use crate::model::system::state;
    use crate::model::{Inputs, Ramp};
    let mut y0 = [0.0; state::COUNT];
    y0[state::X] = 0.9 * params.clearance;
    let inputs = Inputs {
        drive_speed: Ramp::constant(params.drive_speed_for(eta)),
        ..Inputs::default()
    };
    let settings = SolverSettings::default();
    let mut sim = crate::simulation::Simulation::new(params, inputs, settings, 0.0, y0).unwrap();
    let period = 2.0 * std::f64::consts::PI / params.drive_speed_for(eta);
    let t_final = periods * period;
    let (mut t, mut k, mut deferred) = (0.0, 0, 0);
    while t < t_final {
        k += 1;
        t = (t + step(k) * period).min(t_final);
        sim.advance_to(t).unwrap();
        assert_eq!(sim.time(), t);
        let lookahead = sim.integrator.lookahead;
        deferred += lookahead.is_some_and(|l| l.pending_event.is_some()) as u32;
    }
    (sim, deferred)
}

#[test]
fn the_rotor_trajectory_does_not_depend_on_the_output_grid() {
    // Hertz contact with a few impacts, the stiff linear law with many (events beyond an
    // output time are deferred to the next call), and a compliant mount: one call to the end,
    // outputs every T/64 and irregular outputs take the same steps, find the same events and
    // end in the same state, bit for bit.
    use crate::model::{BearingParameters, ContactLaw, Mount, Parameters};
    let cases = [
        (Parameters::default(), 1.0),
        (
            Parameters {
                bearing: BearingParameters {
                    contact_law: ContactLaw::PiecewiseLinear,
                    linear_stiffness: 1e8,
                    ..Parameters::default().bearing
                },
                ..Parameters::default()
            },
            1.28,
        ),
        (
            Parameters {
                bearing: BearingParameters {
                    mount: Mount::Compliant,
                    ..Parameters::default().bearing
                },
                ..Parameters::default()
            },
            1.28,
        ),
    ];
    let periods = 40.0;
    let regular = |_| 1.0 / 64.0;
    let irregular = |k: u32| (0.05 + ((k * 7919) % 23) as f64 / 7.0) / 64.0;
    // Event times and rates (the logged peak forces are sampled at the outputs too).
    let events = |sim: &crate::simulation::Simulation| {
        let log = &sim.system().event_log;
        log.map(|e| (e.kind, e.time, e.penetration_rate))
    };
    let mut deferred_total = 0;
    for (params, eta) in cases {
        let case = format!("{:?}, {:?} mount", params.contact_law, params.mount);
        let (one, _) = rotor_run(params, eta, periods, |_| periods);
        assert!(one.system().event_total > 0, "{case}: no contact");
        for (grid, (sim, deferred)) in [
            ("T/64", rotor_run(params, eta, periods, regular)),
            ("irregular", rotor_run(params, eta, periods, irregular)),
        ] {
            deferred_total += deferred;
            let (a, b) = (one.stats(), sim.stats());
            assert_eq!(a.accepted_steps, b.accepted_steps, "{case}, {grid}");
            assert_eq!(a.rejected_steps, b.rejected_steps, "{case}, {grid}");
            assert_eq!(a.events, b.events, "{case}, {grid}");
            assert_eq!(events(&one), events(&sim), "{case}, {grid}");
            assert_eq!(one.state(), sim.state(), "{case}, {grid}");
            assert_eq!(one.quadratures(), sim.quadratures(), "{case}, {grid}");
        }
    }
    assert!(deferred_total > 0, "no event lay beyond an output time");
}

#[test]
fn index_sets_hold_what_they_are_built_from() {
    use super::IndexSet;
    assert_eq!(IndexSet::prefix(0), IndexSet::EMPTY);
    assert!(IndexSet::EMPTY.is_empty());
    let set = IndexSet::range(2..5).with(7).union(IndexSet::prefix(1));
    assert_eq!(set.len(), 5);
    assert!(set.contains(0) && !set.contains(1) && set.contains(4) && !set.contains(5));
    assert!(set.contains(7) && !set.contains(64));
    let (indices, n) = set.indices::<8>();
    assert_eq!(&indices[..n], &[0, 2, 3, 4, 7]);
    // indices at or beyond the array length are left out
    let (indices, n) = set.indices::<5>();
    assert_eq!(&indices[..n], &[0, 2, 3, 4]);
    assert_eq!(IndexSet::prefix(64).len(), 64);
    // Beyond one 64-bit word (the tangent integration of docs/lyapunov.md with a compliant
    // mount has 11 + 8² = 75 states): the capacity is 128.
    assert_eq!(IndexSet::CAPACITY, 128);
    assert_eq!(IndexSet::prefix(128).len(), 128);
    assert!(IndexSet::prefix(128).contains(127) && !IndexSet::prefix(128).contains(128));
    let wide = IndexSet::range(60..75).with(127);
    assert_eq!(wide.len(), 16);
    assert!(!wide.contains(59) && wide.contains(63) && wide.contains(64) && wide.contains(74));
    assert!(!wide.contains(75) && !wide.contains(126) && wide.contains(127));
    let (indices, n) = wide.indices::<128>();
    let expected: Vec<usize> = (60..75).chain([127]).collect();
    assert_eq!(&indices[..n], &expected[..]);
    assert_eq!(IndexSet::range(64..128).len(), 64);
    assert_eq!(
        IndexSet::range(0..64).union(IndexSet::range(64..128)),
        IndexSet::prefix(128)
    );
}

/// The Kepler problem q'' = -q / |q|³ from the pericentre of an orbit of eccentricity `E`
/// (a = 1, period 2π): a smooth nonlinear test problem with a closed-form solution.
struct Kepler;

const KEPLER_E: f64 = 0.5;

impl HybridSystem<4, 0, 0> for Kepler {
    fn derivatives(&self, _t: f64, y: &[f64; 4], dydt: &mut [f64; 4], _dq: &mut [f64; 0]) {
        let r3 = (y[0] * y[0] + y[1] * y[1]).powf(1.5);
        *dydt = [y[2], y[3], -y[0] / r3, -y[1] / r3];
    }
    fn event_functions(
        &self,
        _: f64,
        _: &[f64; 4],
        _: &[f64; 4],
        _: &mut [f64; 0],
        _: &mut [f64; 0],
    ) {
    }
    fn handle_event(&mut self, _t: f64, _y: &[f64; 4], _index: usize) {}
}

/// The exact Kepler orbit at time `t`: Kepler's equation E - e sin E = t by Newton.
fn kepler_exact(t: f64) -> [f64; 4] {
    let e = KEPLER_E;
    let mut ea = t;
    for _ in 0..50 {
        ea -= (ea - e * ea.sin() - t) / (1.0 - e * ea.cos());
    }
    let (s, c) = ea.sin_cos();
    let b = (1.0 - e * e).sqrt();
    let de = 1.0 / (1.0 - e * c);
    [c - e, b * s, -s * de, b * c * de]
}

fn kepler_integrator(method: Method, t0: f64, h: f64, interpolate: bool) -> Integrator<4, 0, 0> {
    // rtol 1: the error never rejects, the step is h throughout (max_step and the first step).
    let settings = SolverSettings {
        rtol: 1.0,
        max_step: h,
        interpolate_outputs: interpolate,
        method,
        ..SolverSettings::default()
    };
    let mut integ = Integrator::new(settings, [1.0; 4], t0, kepler_exact(t0), []);
    integ.h_next = h;
    integ
}

fn max_error(a: &[f64; 4], b: &[f64; 4]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn sci(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:.2e}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// log2 of the ratios of successive errors as the step halves.
fn slopes(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

#[test]
fn the_global_error_has_the_order_of_the_method() {
    // One period of the Kepler orbit with constant steps 2π/n (n = 32 ... 256): the global
    // error falls as h^p, p = 5 (DOPRI5) and 8 (DOP853) (Hairer, Nørsett & Wanner I, II.10,
    // Fig. 10.3 shows the same slopes on this problem). The mean of log2 of the error ratios
    // over the halvings must be within 0.5 of p, each within 1.2 (the error constant of the
    // next order makes single ratios scatter: DOP853 gives 7.9, 6.9, 7.8).
    let period = 2.0 * std::f64::consts::PI;
    for (method, order, ns) in [
        (Method::Dopri5, 5.0, [128, 256, 512, 1024]),
        (Method::Dop853, 8.0, [32, 64, 128, 256]),
    ] {
        let errors: Vec<f64> = ns
            .iter()
            .map(|&n| {
                let mut integ = kepler_integrator(method, 0.0, period / n as f64, false);
                integ.advance_to(&mut Kepler, period).unwrap();
                let steps = integ.stats().accepted_steps;
                assert!(
                    steps >= n && steps <= n + 2,
                    "{method:?}, n {n}: {steps} steps"
                );
                max_error(integ.state(), &kepler_exact(period))
            })
            .collect();
        let s = slopes(&errors);
        println!("{method:?}: global errors {}, slopes {s:.2?}", sci(&errors));
        let mean = (errors[0] / errors[errors.len() - 1]).log2() / (errors.len() - 1) as f64;
        assert!(
            (mean - order).abs() < 0.5,
            "{method:?}: mean slope {mean}, errors {}",
            sci(&errors)
        );
        for slope in s {
            assert!(
                (slope - order).abs() < 1.2,
                "{method:?}: slope {slope}, errors {}",
                sci(&errors)
            );
        }
    }
}

#[test]
fn the_dense_output_has_the_order_of_the_method() {
    // One step of size h from the exact solution at t0 = 5.8 (approaching the pericentre at
    // 2π, where the orbit bends most), the state interpolated at θ = 0.3, 0.5, 0.8: the local error of a
    // continuous extension of order q is O(h^(q+1)): q = 4 for DOPRI5, 7 for DOP853. Its time
    // derivative (the grazing search uses it) is checked to order q as well. Each log2 of the
    // error ratio must be at least q + 1 - 0.7, for the rate q - 0.8 (measured: DOPRI5 4.8 to
    // 5.3 and 4.0 to 4.7; DOP853 8.3 to 9.4, where the longest step is not yet asymptotic, and
    // 7.1 to 8.0).
    let t0 = 5.8;
    for (method, order, hs) in [
        (Method::Dopri5, 4.0, [0.1, 0.05, 0.025, 0.0125]),
        (Method::Dop853, 7.0, [0.4, 0.2, 0.1, 0.05]),
    ] {
        for theta in [0.3, 0.5, 0.8] {
            let mut errors = Vec::new();
            let mut rate_errors = Vec::new();
            for h in hs {
                let mut integ = kepler_integrator(method, t0, h, true);
                let t = t0 + theta * h;
                integ.advance_to(&mut Kepler, t).unwrap();
                assert_eq!(integ.stats().accepted_steps, 1);
                errors.push(max_error(integ.state(), &kepler_exact(t)));
                // The derivative of the dense output against the exact rate.
                let l = integ.lookahead.unwrap();
                let dense = super::events::Dense::from_coefficients(l.method, l.t0, l.h, l.c);
                let rate = dense.derivative(theta);
                let mut exact_rate = [0.0; 4];
                Kepler.derivatives(t, &kepler_exact(t), &mut exact_rate, &mut []);
                rate_errors.push(max_error(&rate, &exact_rate));
            }
            let (s, sr) = (slopes(&errors), slopes(&rate_errors));
            println!(
                "{method:?} θ {theta}: errors {} slopes {s:.2?}; rate errors {} slopes {sr:.2?}",
                sci(&errors),
                sci(&rate_errors)
            );
            for slope in s {
                assert!(
                    slope > order + 1.0 - 0.7,
                    "{method:?}, θ {theta}: slope {slope}, errors {}",
                    sci(&errors)
                );
            }
            for slope in sr {
                assert!(
                    slope > order - 0.8,
                    "{method:?}, θ {theta}: rate slope {slope}, errors {}",
                    sci(&rate_errors)
                );
            }
        }
    }
}

/// x'' = -x from x = 0, v = 1 (x = sin t), keeping the running maximum of x from what it
/// observes; with `monitor`, x' is the monitored rate while x > 0 (as N is defined only in
/// contact), so the driver locates the maxima between the step ends.
struct PeakWatch {
    monitor: bool,
    peak: f64,
}

impl HybridSystem<2, 0, 0> for PeakWatch {
    fn derivatives(&self, _t: f64, y: &[f64; 2], dydt: &mut [f64; 2], _dq: &mut [f64; 0]) {
        *dydt = [y[1], -y[0]];
    }
    fn event_functions(
        &self,
        _: f64,
        _: &[f64; 2],
        _: &[f64; 2],
        _: &mut [f64; 0],
        _: &mut [f64; 0],
    ) {
    }
    fn handle_event(&mut self, _t: f64, _y: &[f64; 2], _index: usize) {}
    fn monitored_rate(&self, _t: f64, y: &[f64; 2], dydt: &[f64; 2]) -> Option<f64> {
        (self.monitor && y[0] > 0.0).then_some(dydt[0])
    }
    fn observe(&mut self, _t: f64, y: &[f64; 2]) {
        self.peak = self.peak.max(y[0]);
    }
}

/// The running maximum of sin over [0, t].
fn running_max_of_sin(t: f64) -> f64 {
    if t >= std::f64::consts::FRAC_PI_2 {
        1.0
    } else {
        t.sin()
    }
}

/// The peaks of a monitored quantity are located on the continuous extension (docs/model.md
/// row 4's contact.Nmax relies on it): with steps of up to 1.2 s (a fifth of the period),
/// the running maximum of x = sin t is 1 to the interpolant's accuracy (1e-7 here, rtol
/// 1e-7), where sampling at step ends and output points alone misses it by 100 times more;
/// and it is causal: at each output point it is the maximum of sin over the time so far,
/// never a peak the step has computed but the output has not reached (to 1e-7).
#[test]
fn the_running_maximum_is_located_between_step_ends() {
    for method in [Method::Dopri5, Method::Dop853] {
        for interpolate in [false, true] {
            let run = |monitor: bool| {
                let settings = SolverSettings {
                    rtol: 1e-7,
                    max_step: 1.2,
                    interpolate_outputs: interpolate,
                    method,
                    ..SolverSettings::default()
                };
                let mut integ = Integrator::new(settings, [1.0; 2], 0.0, [0.0, 1.0], []);
                let mut sys = PeakWatch { monitor, peak: 0.0 };
                // Outputs every 0.37 s: no output point falls on a maximum (t = π/2 + 2πk).
                let mut worst_causality = 0.0f64;
                for k in 1..=60 {
                    let t = 0.37 * k as f64;
                    integ.advance_to(&mut sys, t).unwrap();
                    worst_causality = worst_causality.max(sys.peak - running_max_of_sin(t));
                }
                (sys.peak, worst_causality, integ.stats().accepted_steps)
            };
            let (located, causality, steps) = run(true);
            let (sampled, _, _) = run(false);
            assert!(
                (located - 1.0).abs() < 1e-7,
                "{method:?}, interpolate {interpolate}: located peak {located} ({steps} steps)"
            );
            assert!(
                causality < 1e-7,
                "{method:?}, interpolate {interpolate}: a peak seen before its time ({causality:e})"
            );
            assert!(
                1.0 - sampled > 100.0 * (1.0 - located).abs(),
                "{method:?}, interpolate {interpolate}: the steps are too short to test this \
                 (sampled peak {sampled}, located {located})"
            );
            eprintln!(
                "{method:?}, interpolate {interpolate}: {steps} steps, peak located {:.1e} \
                 from 1, sampled {:.1e}",
                1.0 - located,
                1.0 - sampled
            );
        }
    }
}
