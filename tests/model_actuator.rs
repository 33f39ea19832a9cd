//! The current-driven AMB (docs/actuator.md): rows 31–34 of its checks through the planar
//! model and its integrator (row 30, the linearisation, is a unit test of
//! `src/model/actuator.rs`).

mod common;

use common::*;
use nalgebra::Complex;
use rotor_aux_bearing::model::actuator::{AmbModel, ForceLaw};
use rotor_aux_bearing::model::system::{quadrature, state, Quadratures};
use rotor_aux_bearing::model::{Inputs, Parameters, Ramp, RotorSystem, State};
use rotor_aux_bearing::solver::{HybridSystem, IndexSet, Integrator};

/// The planar defaults with the current-driven actuator (`amb.actuator = currents`).
fn currents(law: ForceLaw) -> Parameters {
    let mut p = Parameters {
        amb_model: AmbModel::Currents,
        ..Parameters::default()
    };
    p.actuator.law = law;
    p
}

/// Inputs at rest with current commands `ix`, `iy` (A).
fn commands(ix: f64, iy: f64) -> Inputs {
    Inputs {
        amb_current: [Ramp::constant(ix), Ramp::constant(iy)],
        ..inputs(0.0, true)
    }
}

/// Row 32: with i_ref = 0 the linearised actuator is a negative spring k_s: from a small
/// offset at rest, x = x0 cosh(λ t) with λ = √(k_s/m) = 498.012 1/s (planar defaults), 1e-4
/// relative (the simulation agrees with cosh to far better: 1e-8); the energy balance closes
/// with the actuator's work.
#[test]
fn row_32_negative_stiffness_grows_as_cosh() {
    let p = Parameters {
        eccentricity: 0.0,
        ..currents(ForceLaw::Linearised)
    };
    let rate = (p.actuator.negative_stiffness() / p.mass).sqrt();
    assert_abs(rate, 498.012, 5e-4, "√(k_s/m) against docs/actuator.md");
    let x0 = 1e-3 * p.clearance;
    let mut sim = simulation(p, commands(0.0, 0.0), 1e-11, rotor_state(x0, 0.0, 0.0, 0.0));
    for t in [2e-3, 5e-3, 1e-2] {
        sim.advance_to(t).unwrap();
        let x = sim.state()[state::X];
        assert_rel(x, x0 * (rate * t).cosh(), 1e-8, &format!("x at t = {t}"));
        let measured = (x / x0).acosh() / t;
        eprintln!(
            "row 32, t = {t}: x/cosh {:.2e}, rate {:.2e} rel",
            x / (x0 * (rate * t).cosh()) - 1.0,
            measured / rate - 1.0
        );
        assert_rel(measured, rate, 1e-4, &format!("the growth rate at t = {t}"));
        assert_eq!(
            sim.state()[state::CURRENT_X],
            0.0,
            "i stays 0 with i_ref = 0"
        );
        // The kinetic energy gained is the actuator's work, booked in energy.ambInput
        // (docs/actuator.md, "Energy"): the balance closes to the integrator's tolerance.
        let balance = sim.energy_balance();
        assert!(balance.external > 0.0, "the actuator did work");
        assert!(
            balance.residual.abs() <= 1e-8 * balance.largest_term(),
            "energy balance at t = {t}: {balance:?}"
        );
    }
}

/// Row 33: a command step 0 → 2 A. The demanded rate ω_a (2 − i) exceeds S, so the current
/// rises at S until ω_a (2 − i) = S, at i* = 2 − S/ω_a, t* = i*/S (the located slew event,
/// 1e-12 s), then approaches 2 A as 2 − (S/ω_a) e^{−ω_a (t − t*)} (1e-9 relative).
#[test]
fn row_33_slew_then_exponential() {
    let p = currents(ForceLaw::Nonlinear);
    let a = p.actuator;
    let (slew, bandwidth) = (a.slew_rate, a.bandwidth);
    let switch_current = 2.0 - slew / bandwidth;
    let switch_time = switch_current / slew;
    let mut sim = simulation(
        p,
        commands(2.0, 0.0),
        1e-12,
        rotor_state(0.0, 0.0, 0.0, 0.0),
    );
    assert!(
        sim.system().amb_modes[0].saturated(),
        "slewing from the start"
    );
    let (_, event) = sim.advance_to_first_event(1e-3).unwrap();
    let event = event.expect("the slew limit ends inside the step");
    eprintln!(
        "row 33: t* located {:.2e} s from (2 - S/ω_a)/S",
        event - switch_time
    );
    assert_abs(
        event,
        switch_time,
        1e-12,
        "the slew switch t* = (2 - S/ω_a)/S",
    );
    assert!(!sim.system().amb_modes[0].saturated(), "free after t*");
    assert_rel(
        sim.state()[state::CURRENT_X],
        switch_current,
        1e-12,
        "i at the switch",
    );
    for t in [5e-5, 1e-4, 3e-4] {
        sim.advance_to(t).unwrap();
        let expected = 2.0 - slew / bandwidth * (-bandwidth * (t - switch_time)).exp();
        assert_rel(
            sim.state()[state::CURRENT_X],
            expected,
            1e-9,
            &format!("i at t = {t}"),
        );
    }
}

/// Row 34: a command of 10 A is clamped to i_lim = min(i0, i_max − i0) = 2.5 A: the current
/// settles there (1e-9 relative) with amb.saturated true, and the force at the centre is
/// k_a [(i0 + i_lim)² − (i0 − i_lim)²] / g0² = 500 N (1e-9 relative).
#[test]
fn row_34_current_limit() {
    let p = currents(ForceLaw::Nonlinear);
    let a = p.actuator;
    let limit = a.current_limit();
    assert_eq!(limit, 2.5, "i_lim at the defaults");
    let expected_force = a.force_constant
        * ((a.bias_current + limit).powi(2) - (a.bias_current - limit).powi(2))
        / a.air_gap.powi(2);
    assert_rel(expected_force, 500.0, 1e-12, "the formula at the defaults");
    // amb.active = false: the current loop runs but the force does not act, so the rotor
    // (at rest, Ω = 0) stays at s = 0 and the force is the law's there.
    let held = Inputs {
        amb_active: false,
        ..commands(10.0, 0.0)
    };
    let mut sim = simulation(p, held, 1e-12, rotor_state(0.0, 0.0, 0.0, 0.0));
    sim.advance_to(5e-3).unwrap();
    let current = sim.state()[state::CURRENT_X];
    eprintln!(
        "row 34: i {:.2e} rel from i_lim, f {:.2e} rel from 500 N",
        current / limit - 1.0,
        a.force(0.0, current) / expected_force - 1.0
    );
    assert_rel(current, limit, 1e-9, "i at the coil limit");
    assert!(sim.outputs().amb_saturated, "amb.saturated at the limit");
    assert_rel(a.force(0.0, current), expected_force, 1e-9, "f at s = 0");
}

/// The loop of row 31: the rotor with the linearised actuator, its commands computed from its
/// own state, i_ref = (−(k1 + k_s) s − d1 s')/k_i on each axis, so that with an ideal
/// amplifier the force k_i i + k_s s is the spring–damper's −k1 s − d1 s'. (MODEL.md prints
/// "+ k_s s" in i_ref; with f = k_i i + k_s s that doubles the negative stiffness instead of
/// cancelling it: docs/actuator.md.)
struct Loop(RotorSystem);

impl Loop {
    fn with_commands(&self, y: &State) -> RotorSystem {
        let mut sys = self.0;
        let p = &sys.params;
        let (k, d) = (
            p.amb_stiffness + p.actuator.negative_stiffness(),
            p.amb_damping,
        );
        let ki = p.actuator.current_gain();
        for (axis, (s, v)) in [(state::X, state::VX), (state::Y, state::VY)]
            .into_iter()
            .enumerate()
        {
            sys.inputs.amb_current[axis] = Ramp::constant((-k * y[s] - d * y[v]) / ki);
        }
        sys
    }
}

const N: usize = state::COUNT;
const Q: usize = quadrature::COUNT;
const M: usize = rotor_aux_bearing::model::system::event::COUNT;

impl HybridSystem<N, Q, M> for Loop {
    fn derivatives(&self, t: f64, y: &State, dydt: &mut State, dqdt: &mut Quadratures) {
        self.with_commands(y).derivatives(t, y, dydt, dqdt)
    }
    fn event_functions(
        &self,
        t: f64,
        y: &State,
        dydt: &State,
        s: &mut [f64; M],
        dsdt: &mut [f64; M],
    ) {
        self.with_commands(y).event_functions(t, y, dydt, s, dsdt)
    }
    fn handle_event(&mut self, t: f64, y: &State, index: usize) {
        panic!("no event expected in the levitated loop: {index} at t = {t}, y = {y:?}");
    }
    fn evolving_states(&self) -> IndexSet {
        self.0.evolving_states()
    }
    fn evolving_quadratures(&self) -> IndexSet {
        self.0.evolving_quadratures()
    }
}

/// The complex amplitude X of x = Re(X e^{jΩt}) (y = Im) in the loop of [`Loop`] with the
/// current loop's lag G = ω_a/(jΩ + ω_a): m x'' = k_i i + k_s x + m e Ω² e^{jΩt} with
/// k_i I = G (−(k1 + k_s) − jΩ d1) X gives X = m e Ω² / (G((k1 + k_s) + jΩ d1) − k_s − mΩ²).
/// G = 1 is row 2's spring–damper response m e Ω² / (k1 − mΩ² + jΩ d1). Also returns I.
fn lagged_response(p: &Parameters, omega: f64, bandwidth: f64) -> (Complex<f64>, Complex<f64>) {
    let j = Complex::new(0.0, 1.0);
    let ks = p.actuator.negative_stiffness();
    let g = bandwidth / (j * omega + bandwidth);
    let loop_gain = (p.amb_stiffness + ks) + j * omega * p.amb_damping;
    let x = p.mass * p.eccentricity * omega * omega / (g * loop_gain - ks - p.mass * omega * omega);
    let i = -g * loop_gain * x / p.actuator.current_gain();
    (x, i)
}

/// Row 31: the current loop closed around the linearised actuator reproduces row 2's unbalance
/// response. The simulation, started on the periodic orbit of the lagged loop, stays on it
/// (amplitude and phase 1e-7 relative after 20 periods, at ω_a = 1e5 and 1e6: at the default
/// 9425 rad/s this loop with the paper's d1 is unstable, docs/actuator.md);
/// the lagged response tends to the spring–damper's as ω_a grows, within 1e-5 relative at
/// ω_a = 1e9 (the ideal amplifier of the row), whose simulation an explicit integrator cannot
/// afford (steps of 3 ns).
#[test]
fn row_31_current_loop_reproduces_the_unbalance_response() {
    for eta in [0.55, 1.28] {
        let p0 = currents(ForceLaw::Linearised);
        let omega = p0.drive_speed_for(eta);
        let (ideal, _) = lagged_response(&p0, omega, 1e9);
        let zeta = p0.damping_ratio();
        let row_2 = (p0.eccentricity / p0.clearance) * eta * eta
            / ((1.0 - eta * eta).powi(2) + (2.0 * zeta * eta).powi(2)).sqrt();
        assert_rel(
            ideal.norm() / p0.clearance,
            row_2,
            1e-5,
            "ideal amplifier = row 2",
        );
        for bandwidth in [1e5, 1e6] {
            let mut p = p0;
            p.actuator.bandwidth = bandwidth;
            let (x, i) = lagged_response(&p, omega, bandwidth);
            let mut y0 = rotor_state(x.re, x.im, -omega * x.im, omega * x.re);
            y0[state::CURRENT_X] = i.re;
            y0[state::CURRENT_Y] = i.im;
            let sim = simulation(p, inputs(omega, true), 1e-11, y0);
            let nominals =
                rotor_aux_bearing::interface::state_nominals(p.clearance, p.amb_stiffness, p.mass);
            let mut integrator = Integrator::<N, Q, M>::new(
                settings(1e-11),
                nominals[..N].try_into().unwrap(),
                0.0,
                y0,
                [0.0; Q],
            );
            let mut system = Loop(*sim.system());
            // The clamp modes of the loop's own commands (the simulation's are those of 0 A).
            let mut start = system.with_commands(&y0);
            start.refresh_amb_modes(0.0, &y0);
            system.0.amb_modes = start.amb_modes;
            let t_end = 20.0 * TWO_PI / omega;
            integrator.advance_to(&mut system, t_end).unwrap();
            let y = integrator.state();
            let expected = x * Complex::from_polar(1.0, omega * t_end);
            let what = format!("η = {eta}, ω_a = {bandwidth}");
            eprintln!(
                "row 31, {what}: |X| {:.2e} rel from the lagged loop, which is {:.2e} rel from row 2",
                y[state::X].hypot(y[state::Y]) / x.norm() - 1.0,
                x.norm() / p.clearance / row_2 - 1.0
            );
            assert_rel(
                y[state::X].hypot(y[state::Y]),
                x.norm(),
                1e-7,
                &format!("|X| at {what}"),
            );
            let phase = (Complex::new(y[state::X], y[state::Y]) / expected).arg();
            assert_abs(phase, 0.0, 1e-7, &format!("phase at {what}"));
        }
    }
}
