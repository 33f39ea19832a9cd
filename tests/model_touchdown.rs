//! The first-touchdown observers (`touchdown.*` outputs, docs/ensembles.md): the first impact's
//! time and velocity against free fall, every observer against the event the model located
//! and logged for it, and the heat at the first stick against a run stopped there.

mod common;

use common::*;
use rotor_aux_bearing::model::system::{quadrature, Touchdown};
use rotor_aux_bearing::model::{
    BearingParameters, ContactEvent, ContactEventKind, FrictionModel, Outputs, Parameters,
    RaceModel, BACKWARD_WHIRL_RATIO,
};
use rotor_aux_bearing::simulation::Simulation;

/// A balanced rotor (e = 0) falling from rest at the bearing centre with the AMB off onto a
/// rotating race, stick–slip friction, g = 9.81, spinning at 857 rad/s.
fn fall() -> (Parameters, Simulation) {
    let p = Parameters {
        gravity: 9.81,
        eccentricity: 0.0,
        bearing: BearingParameters {
            race_model: RaceModel::Rotating,
            friction_model: FrictionModel::StickSlip,
            ..Parameters::default().bearing
        },
        ..Parameters::default()
    };
    let sim = simulation(
        p,
        inputs(857.0, false),
        1e-10,
        rotor_state(0.0, 0.0, 0.0, 0.0),
    );
    (p, sim)
}

/// Runs `sim` to `t_end` in steps of 0.1 ms, collecting every event (the log keeps the latest
/// 32, far more than one step has).
fn events_until(sim: &mut Simulation, t_end: f64) -> Vec<ContactEvent> {
    let mut events = Vec::new();
    let mut seen = 0;
    let steps = (t_end / 1e-4).round() as usize;
    for k in 1..=steps {
        sim.advance_to(k as f64 * 1e-4).expect("integrates");
        events.extend(sim.system().events_since(seen));
        seen = sim.system().event_total;
    }
    events
}

/// Free fall from rest at the centre: the rotor meets the race after √(2c/g) at √(2gc). The
/// integrator is exact for the quadratic fall and the onset is located to round-off: 1e-9.
#[test]
fn the_first_impact_is_the_free_fall_onto_the_race() {
    let (p, mut sim) = fall();
    assert_eq!(sim.system().touchdown, Touchdown::default());
    let out = sim.outputs();
    assert_eq!(
        (out.impact_time, out.impact_velocity, out.impact_force),
        (0.0, 0.0, 0.0)
    );
    events_until(&mut sim, 0.01);
    let (t, v) = sim
        .system()
        .touchdown
        .impact
        .expect("the rotor has touched down");
    assert_rel(
        t,
        (2.0 * p.clearance / p.gravity).sqrt(),
        1e-9,
        "t_impact = √(2c/g)",
    );
    assert_rel(
        v,
        (2.0 * p.gravity * p.clearance).sqrt(),
        1e-9,
        "v_impact = √(2gc)",
    );
    let out = sim.outputs();
    assert_eq!((out.impact_time, out.impact_velocity), (t, v));
}

/// Each observer is the logged event it stands for, bit for bit: the first onset's time and
/// δ', the first loss's peak N (the largest N of the first contact), the first stick's time;
/// later contacts and sticks change none of them.
#[test]
fn the_observers_are_the_first_onset_loss_and_stick() {
    let (_, mut sim) = fall();
    let events = events_until(&mut sim, 0.6);
    let first = |kind| {
        events
            .iter()
            .find(|e| e.kind == kind)
            .copied()
            .unwrap_or_else(|| panic!("a {kind:?} event by t = 0.6 s"))
    };
    let (onset, loss, stick) = (
        first(ContactEventKind::Onset),
        first(ContactEventKind::Loss),
        first(ContactEventKind::Stick),
    );
    let onsets = events
        .iter()
        .filter(|e| e.kind == ContactEventKind::Onset)
        .count();
    assert!(onsets > 1, "the rotor bounces: {onsets} onsets");
    let td = sim.system().touchdown;
    assert_eq!(td.impact, Some((onset.time, onset.penetration_rate)));
    assert_eq!(td.impact_force, loss.peak_normal_force);
    assert!(td.impact_force > 0.0);
    assert_eq!(td.rolling_time, Some(stick.time));
    let out = sim.outputs();
    assert!(out.rolled);
    assert_eq!(
        (
            out.impact_time,
            out.impact_force,
            out.rolling_time,
            out.rolling_heat
        ),
        (
            onset.time,
            loss.peak_normal_force,
            stick.time,
            td.rolling_heat
        )
    );
    // The heat at the first stick: energy.friction of a run stopped there (its own step
    // sequence: the integrator's tolerance, 1e-10, bounds the difference), below the heat
    // of the whole run and above zero.
    let (_, mut to_stick) = fall();
    to_stick.advance_to(stick.time).expect("integrates");
    let heat = to_stick.quadratures()[quadrature::FRICTION_HEAT];
    assert_rel(
        td.rolling_heat,
        heat,
        1e-8,
        "touchdown.rollingHeat = energy.friction at the stick",
    );
    assert!(td.rolling_heat > 0.0 && td.rolling_heat <= out.friction_energy);
}

/// While the first contact lasts, touchdown.impactForce follows its running peak, as
/// contact.Nmax does; the regularised law never sticks, so touchdown.rolled stays false.
#[test]
fn the_impact_force_grows_during_the_first_contact_and_regularised_friction_never_rolls() {
    let (mut p, _) = fall();
    p.friction_model = FrictionModel::Regularised;
    let mut sim = simulation(
        p,
        inputs(857.0, false),
        1e-10,
        rotor_state(0.0, 0.0, 0.0, 0.0),
    );
    let mut during = 0;
    for k in 1..=200 {
        sim.advance_to(k as f64 * 5e-5).expect("integrates");
        let out = sim.outputs();
        if sim.system().in_first_contact() {
            during += 1;
            assert_eq!(
                out.impact_force,
                out.peak_normal_force,
                "at t = {}",
                sim.time()
            );
            assert!(out.impact_force >= out.normal_force);
        }
        assert!(!out.rolled && out.rolling_time == 0.0);
    }
    assert!(during > 3, "{during} samples inside the first contact");
}

/// whirl.backwardTime is the measure of the time with whirl.backward (in contact, ψ'/Ω <
/// BACKWARD_WHIRL_RATIO, docs/model.md section 5), its switches located as events. A balanced
/// rotor falls from the centre onto the fixed race at Ω = 1.5 ω_n with μ = 0.3 (stick–slip),
/// which whips backward (docs/touchdown.md section 5). Sampled every 2 µs over 0.1 s, with the
/// predicate evaluated from each sample's own state (not the model's flag):
/// - the flag equals the predicate at every sample where ψ'/Ω is more than 1e-6 from the
///   threshold (the switches are located, not seen at the next sample);
/// - the sampled measure (samples × 2 µs) equals whirl.backwardTime to one sample per switch.
#[test]
fn the_backward_whirl_time_is_the_measure_of_the_backward_samples() {
    let p = Parameters {
        gravity: 9.81,
        eccentricity: 0.0,
        bearing: BearingParameters {
            friction_coefficient: 0.3,
            friction_model: FrictionModel::StickSlip,
            ..Parameters::default().bearing
        },
        ..Parameters::default()
    };
    let omega = 1.5 * p.natural_frequency();
    let mut sim = simulation(
        p,
        inputs(omega, false),
        1e-10,
        rotor_state(0.0, 0.0, 0.0, 0.0),
    );
    let dt = 2e-6;
    let (mut sampled, mut switches, mut before) = (0.0, 0, false);
    for k in 1..=50_000 {
        sim.advance_to(k as f64 * dt).expect("integrates");
        let out = sim.outputs();
        let backward = Outputs::whirls_backward(out.contact_active, out.whirl_ratio);
        if (out.whirl_ratio - BACKWARD_WHIRL_RATIO).abs() > 1e-6 || !out.contact_active {
            assert_eq!(
                out.backward_whirl,
                backward,
                "whirl.backward at t = {}",
                sim.time()
            );
        }
        if backward {
            sampled += dt;
        }
        switches += usize::from(backward != before);
        before = backward;
    }
    let time = sim.outputs().backward_whirl_time;
    assert!(
        time > 0.02 && switches > 0,
        "{time} s backward, {switches} switches"
    );
    assert_abs(
        time,
        sampled,
        dt * switches as f64,
        "whirl.backwardTime against the sampled measure",
    );
}
