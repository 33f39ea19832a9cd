//! The glue's no-allocation suite (`fmi_harness::suite::no_alloc`) on the RotorTwoBearings
//! crate, linked as an rlib: `fmi2SetReal` of the six Real inputs, `fmi2DoStep` and the
//! getters of every output allocate nothing over two drops with contacts in both bearings
//! (the suites' touchdown with both AMBs on, and a drop with both AMBs off and gravity), with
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

/// With logEvents on the drop's contact events arrive as messages, which allocate: the
/// counter sees them, so the zeros above are not vacuous.
#[test]
fn messages_of_log_events_are_delivered_and_counted() {
    assert_log_events_are_delivered_and_counted(&exports(), &SUBJECT, &DROP, FRAMES);
}
