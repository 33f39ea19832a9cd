//! The glue's no-allocation suite (`fmi_harness::suite::no_alloc`) on the RotorAuxBearing
//! crate, linked as an rlib: `fmi2SetReal` of the inputs, `fmi2DoStep` and the getters of
//! every output allocate nothing over two drops with contacts, with logging off and with
//! logging on but the category logEvents disabled; with logEvents on the messages arrive.
//!
//! Run: `cargo test --release -p rotor_aux_bearing_fmu --test no_alloc -- --nocapture`.

mod subject;

use fmi_harness::suite::no_alloc::{
    assert_log_events_are_delivered_and_counted, assert_no_allocation, Counting, Exports, Logging,
};
use fmi_harness::suite::Scenario;
use rotor_aux_bearing::interface::{amb_actuator, friction_model, race_model, vr};
use subject::{CLEARANCE, SUBJECT};

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// The two drops: default parameters, drive.Omega = 857 rad/s, rotor released at
/// rotor.x(0) = 0.9 c.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Drop {
    /// The AMB on (the test suites' touchdown): 13 contacts in the first 0.05 s.
    Levitated,
    /// The AMB off, the rotating race and stick–slip friction: bouncing contacts throughout,
    /// and stick and slip events once the race has spun up.
    StickSlip,
    /// The current-driven actuator (docs/actuator.md) with a command of 2 A on x and a slew
    /// limit S = 5e3 A/s: it slews for (2 − S/ω_a)/S = 0.29 ms, three frames (amb.saturated),
    /// then follows freely. Its force is off (amb.active =
    /// false: a command that pressed the rotor against the race would pull it through the
    /// contact towards the magnet, docs/actuator.md), so the rotor bounces in the race.
    Currents,
}

const CURRENTS: Scenario = Scenario {
    reals: &[
        (vr::DRIVE_OMEGA, 857.0),
        (vr::ROTOR_X, 0.9 * CLEARANCE),
        (vr::AMB_IX, 2.0),
        (vr::AMB_SLEW_RATE, 5e3),
    ],
    integers: &[(vr::AMB_ACTUATOR, amb_actuator::CURRENTS)],
    booleans: &[(vr::AMB_ACTIVE, false)],
};

const STICK_SLIP: Scenario = Scenario {
    reals: &[(vr::DRIVE_OMEGA, 857.0), (vr::ROTOR_X, 0.9 * CLEARANCE)],
    integers: &[
        (vr::RACE_MODEL, race_model::ROTATING),
        (vr::CONTACT_FRICTION_MODEL, friction_model::STICK_SLIP),
    ],
    booleans: &[(vr::AMB_ACTIVE, false)],
};

impl Drop {
    /// The frames counted: 0.2 s, and 1 s for stick–slip to set in.
    fn frames(self) -> usize {
        match self {
            Drop::Levitated | Drop::Currents => 2000,
            Drop::StickSlip => 10_000,
        }
    }

    fn scenario(self) -> Scenario {
        match self {
            Drop::Levitated => SUBJECT.scenario,
            Drop::StickSlip => STICK_SLIP,
            Drop::Currents => CURRENTS,
        }
    }
}

fn exports() -> Exports {
    fmi_harness::linked_exports!(rotor_aux_bearing_fmu)
}

/// Zero allocations over the drop's frames with contacts, and nothing delivered to the
/// logger. Over the stick–slip drop, also stick and slip events (contact.sticking changes).
fn check(logging: Logging, drop: Drop) {
    let api = exports();
    let watch = Some(match drop {
        Drop::Currents => vr::AMB_SATURATED,
        _ => vr::CONTACT_STICKING,
    });
    let w = assert_no_allocation(
        &api,
        &SUBJECT,
        &drop.scenario(),
        logging,
        drop.frames(),
        watch,
    );
    if drop == Drop::StickSlip {
        assert!(w.changes >= 2, "no stick-slip events ({drop:?}: {w:?})");
    }
    if drop == Drop::Currents {
        assert!(w.changes >= 1, "amb.saturated never changed ({w:?})");
    }
}

/// One test per logging mode and drop: `name: logging, drop;`.
macro_rules! no_allocation_tests {
    ($($name:ident: $logging:ident, $drop:ident;)*) => {$(
        #[test]
        fn $name() {
            check(Logging::$logging, Drop::$drop);
        }
    )*};
}

no_allocation_tests! {
    no_allocation_with_logging_off: Off, Levitated;
    no_allocation_with_log_events_disabled: OnWithoutEvents, Levitated;
    no_allocation_with_stick_slip_logging_off: Off, StickSlip;
    no_allocation_with_stick_slip_log_events_disabled: OnWithoutEvents, StickSlip;
    no_allocation_with_currents_logging_off: Off, Currents;
}

/// With logEvents on the frames of the stick–slip drop deliver one message per event (onset
/// and loss each: more messages than contacts), which may allocate: the counter sees those
/// allocations, so the zeros above are not vacuous.
#[test]
fn messages_of_log_events_are_delivered_and_counted() {
    let api = exports();
    let frames = Drop::StickSlip.frames();
    let w = assert_log_events_are_delivered_and_counted(&api, &SUBJECT, &STICK_SLIP, frames);
    assert!(
        w.events > w.contacts as usize,
        "{} logEvents messages for {} contacts (onset and loss each)",
        w.events,
        w.contacts
    );
}
