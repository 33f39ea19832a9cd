//! Checks that docs/model.md section 7 does not list: the compliant mount, misalignment and a
//! grazing contact that starts and ends inside one integrator step.

mod common;

use common::*;
use nalgebra::Vector2;
use rotor_aux_bearing::model::system::state;
use rotor_aux_bearing::model::{
    BearingParameters, ContactEventKind, Mount, Parameters, RotorSystem,
};
use rotor_aux_bearing::solver::HybridSystem;

/// Newton's third law at the contact: with a compliant mount the bearing gets -F_c, so the
/// total momentum changes only by the external forces: m a + mb ab = F_amb + F_u + F_mount + F_g,
/// to rounding (1e-12 relative to the contact force).
#[test]
fn compliant_mount_reaction_is_minus_the_contact_force() {
    let p = Parameters {
        gravity: 9.81,
        bearing: BearingParameters {
            mount: Mount::Compliant,
            ..Parameters::default().bearing
        },
        ..Parameters::default()
    };
    let mut y = rotor_state(0.7 * p.clearance, 0.75 * p.clearance, 0.3, -0.2);
    y[state::XB] = 2e-6;
    y[state::YB] = -1e-6;
    y[state::VXB] = 0.01;
    y[state::VYB] = 0.02;
    y[state::THETA] = 0.4;
    let sys = RotorSystem::new(p, inputs(900.0, true), &y);
    assert!(sys.mode.in_contact, "the state penetrates the race");
    let (mut dydt, mut dqdt) = (
        [0.0; state::COUNT],
        [0.0; rotor_aux_bearing::model::system::quadrature::COUNT],
    );
    sys.derivatives(0.0, &y, &mut dydt, &mut dqdt);
    let f = sys.forces(0.0, &y);
    let momentum_rate = p.mass * Vector2::new(dydt[state::VX], dydt[state::VY])
        + p.bearing_mass * Vector2::new(dydt[state::VXB], dydt[state::VYB]);
    let external =
        f.amb + f.unbalance + f.mount + Vector2::new(0.0, -(p.mass + p.bearing_mass) * p.gravity);
    let contact = f.contact.force.norm();
    assert!(contact > 10.0, "a real contact force, {contact} N");
    assert!(
        (momentum_rate - external).norm() <= 1e-12 * contact,
        "{momentum_rate} vs {external}"
    );
}

/// Static rest on a compliant mount under gravity (AMB off, drive stopped): the bearing carries
/// both masses, yb = -(m + mb) g / k2, and the rotor sits δ = (m g / kH)^{2/3} into the race:
/// y = yb - c - δ. After the oscillation has died out: 1e-6 relative to the static deflections.
#[test]
fn compliant_mount_static_deflection_under_gravity() {
    let p = Parameters {
        gravity: 9.81,
        eccentricity: 0.0,
        bearing: BearingParameters {
            mount: Mount::Compliant,
            ..Parameters::default().bearing
        },
        ..Parameters::default()
    };
    let yb = -(p.mass + p.bearing_mass) * p.gravity / p.mount_stiffness;
    let delta = (p.mass * p.gravity / p.hertz_stiffness).powf(2.0 / 3.0);
    let y_rotor = yb - p.clearance - delta;
    // Dropped from just touching the race, the bearing in its unloaded seat.
    let mut sim = simulation(
        p,
        inputs(0.0, false),
        1e-10,
        rotor_state(0.0, -p.clearance, 0.0, 0.0),
    );
    sim.advance_to(1.5).unwrap();
    let s = sim.state();
    assert_abs(
        s[state::YB],
        yb,
        1e-6 * yb.abs(),
        "bearing static deflection",
    );
    assert_abs(s[state::Y], y_rotor, 1e-6 * delta, "rotor rest position");
    assert_abs(
        sim.outputs().penetration,
        delta,
        1e-6 * delta,
        "static penetration",
    );
    assert_abs(
        sim.outputs().normal_force,
        p.mass * p.gravity,
        1e-6 * p.mass * p.gravity,
        "N = m g",
    );
    assert_eq!(s[state::X], 0.0, "no sideways force without drive speed");
}

/// A bearing seat offset by (xs, ys) moves the contact onset by the offset: a free rotor moving
/// straight at v from the centre touches at t = (c + xs)/v (1e-12 s: the motion is linear, so
/// the only error is the event location).
#[test]
fn misalignment_shifts_contact_onset_by_the_offset() {
    let v = 0.2;
    for (offset, direction) in [(0.0, 0), (5e-5, 0), (-8e-5, 0), (6e-5, 1)] {
        let mut misalignment = [0.0, 0.0];
        misalignment[direction] = offset;
        let p = Parameters {
            bearing: BearingParameters {
                misalignment,
                ..impact_params().bearing
            },
            ..impact_params()
        };
        let start = if direction == 0 {
            rotor_state(0.0, 0.0, v, 0.0)
        } else {
            rotor_state(0.0, 0.0, 0.0, v)
        };
        let mut sim = simulation(p, inputs(0.0, false), 1e-10, start);
        run_until(&mut sim, 1e-3, 0.1, |s| s.outputs().contact_count == 1);
        let onset = sim.system().events_since(0).next().unwrap();
        assert_eq!(onset.kind, ContactEventKind::Onset);
        assert_abs(
            onset.time,
            (p.clearance + offset) / v,
            1e-12,
            &format!("onset time with offset {offset} m"),
        );
        assert_abs(onset.penetration_rate, v, 1e-9 * v, "impact velocity");
    }
}

/// A grazing contact: an elliptic orbit (AMB on, no damping) whose far end overshoots the race
/// by 1e-6 c. The contact lasts about 4 µs, far less than one integrator step (the step is
/// ~10x longer and the whole half period is one communication step), so neither end of the
/// step sees it; the search inside the step must. Onset time against the free ellipse, where
/// sin²(ω t) = (c² - b²)/(a² - b²), to 1e-9 s.
#[test]
fn grazing_contact_inside_one_step_is_found() {
    let p = Parameters {
        amb_damping: 0.0,
        eccentricity: 0.0,
        ..impact_params()
    };
    let wn = p.natural_frequency();
    let a = p.clearance * (1.0 + 1e-6);
    let b = 0.5 * a;
    // x = a sin(ω t), y = -b cos(ω t): the far end (a, 0) at t = T/4.
    let start = rotor_state(0.0, -b, a * wn, 0.0);
    let mut sim = simulation(p, inputs(0.0, true), 1e-10, start);
    let half_period = std::f64::consts::PI / wn;
    sim.advance_to(half_period).unwrap();
    let events: Vec<_> = sim.system().events_since(0).collect();
    assert_eq!(
        sim.outputs().contact_count,
        1,
        "the grazing contact is counted: {events:?}"
    );
    assert_eq!(events.len(), 2, "one onset and one loss: {events:?}");
    let c = p.clearance;
    let t_on = (((c * c - b * b) / (a * a - b * b)).sqrt()).asin() / wn;
    assert_abs(events[0].time, t_on, 1e-9, "grazing onset time");
    let duration = events[1].time - events[0].time;
    let steps = sim.stats().accepted_steps;
    assert!(
        duration < 0.2 * half_period / steps as f64,
        "contact {duration:e} s must lie well within one of {steps} steps"
    );
}
