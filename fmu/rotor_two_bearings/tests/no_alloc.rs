//! The glue's no-allocation suite (`fmi_harness::suite::no_alloc`) on the RotorTwoBearings
//! crate, linked as an rlib: `fmi2SetReal` of the ten Real inputs, `fmi2DoStep` and the
//! getters of every output allocate nothing over three drops with contacts in both bearings
//! (the suites' touchdown with both AMBs on, a drop with both AMBs off and gravity, and the
//! current-driven AMBs' pull into the bearings, docs/two-planes.md section 11), with
//! logging off and with logging on but logEvents disabled; with logEvents on the messages
//! arrive.
//!
//! Run: `cargo test --release -p rotor_two_bearings_fmu --test no_alloc -- --nocapture`.

mod subject;

use fmi_harness::suite::no_alloc::{
    assert_log_events_are_delivered_and_counted, assert_no_allocation, Counting, Exports, Logging,
};
use fmi_harness::suite::Scenario;
use rotor_two_bearings::interface::vr;
use subject::SUBJECT;

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// 0.2 s of frames of 1e-4 s.
const FRAMES: usize = 2000;

/// Gravity on and both AMBs off from the start, Ω = 857 rad/s, from the centre: the rotor
/// falls onto both bearings and bounces.
const DROP: Scenario = Scenario {
    reals: &[(vr::GRAVITY, 9.81)],
    integers: &[],
    booleans: &[(vr::AMB_A_ACTIVE, false), (vr::AMB_B_ACTIVE, false)],
};

/// `amb.actuator = currents` without a controller in the drop above (gravity, from the
/// centre), with weak actuators (k_a = 1e-9 N m²/A², forces below 0.1 N, so that the rotor
/// bounces as in the drop): AMB A's x command 10 A (clamped to the current limit), AMB B's y
/// command -2 A (it slews first), the actuators' states and clamp events running.
const ACTUATED: Scenario = Scenario {
    reals: &[
        (vr::GRAVITY, 9.81),
        (vr::AMB_A_KA, 1e-9),
        (vr::AMB_B_KA, 1e-9),
        (vr::AMB_A_IX, 10.0),
        (vr::AMB_B_IY, -2.0),
    ],
    integers: &[(vr::AMB_ACTUATOR, 2)],
    booleans: &[],
};

fn exports() -> Exports {
    fmi_harness::linked_exports!(rotor_two_bearings_fmu)
}

/// Zero allocations, every call OK, nothing logged, and contacts in both bearings (the watched
/// output bearingB.active changes).
fn check(scenario: &Scenario, logging: Logging) {
    let api = exports();
    let watch = Some(vr::BEARING_B_ACTIVE);
    let w = assert_no_allocation(&api, &SUBJECT, scenario, logging, FRAMES, watch);
    assert!(w.changes >= 2, "bearing B never touched: {w:?}");
}

#[test]
fn no_allocation_at_the_touchdown_with_logging_off() {
    check(&SUBJECT.scenario, Logging::Off);
}

#[test]
fn no_allocation_at_the_touchdown_with_log_events_disabled() {
    check(&SUBJECT.scenario, Logging::OnWithoutEvents);
}

#[test]
fn no_allocation_in_a_drop_with_logging_off() {
    check(&DROP, Logging::Off);
}

#[test]
fn no_allocation_in_a_drop_with_log_events_disabled() {
    check(&DROP, Logging::OnWithoutEvents);
}

#[test]
fn no_allocation_with_current_driven_ambs() {
    check(&ACTUATED, Logging::Off);
}

/// With logEvents on the drop's contact events arrive as messages, which allocate: the
/// counter sees them, so the zeros above are not vacuous.
#[test]
fn messages_of_log_events_are_delivered_and_counted() {
    assert_log_events_are_delivered_and_counted(&exports(), &SUBJECT, &DROP, FRAMES);
}
