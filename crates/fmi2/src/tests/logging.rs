//! Logging: the enabled categories, unknown categories, messages safe for printf.

use super::*;

#[test]
fn logging_follows_the_enabled_categories_and_errors_always_pass() {
    // loggingOn = false: events and discards are silent, errors are not.
    let fmu = Fmu::new("quiet", false);
    fmu.expect_ok(fmu.set_integer(FAILURE_MODE, 1));
    fmu.expect_ok(fmu.set_real(FAILURE_TIME, 3.5));
    fmu.init();
    assert_eq!(fmu.step(0.0, 3.0), OK); // x crosses zero: an event
    assert_eq!(fmu.step(3.0, 1.0), DISCARD);
    assert!(fmu.take().is_empty());
    fmu.expect_error(fmu.step(3.5, 1.0), &["illegal call sequence"]);

    // loggingOn = true: everything.
    let fmu = Fmu::new("loud", true);
    fmu.init();
    fmu.expect_ok(fmu.step(0.0, 3.0));
    let fmu_events = Fmu::new("loud", true);
    fmu_events.init();
    assert_eq!(fmu_events.step(0.0, 3.0), OK);
    let events = fmu_events.take();
    assert!(!events.is_empty());
    assert!(events
        .iter()
        .all(|r| r.category == "logEvents" && r.status == OK && r.instance == "loud"));
    assert!(
        events[0]
            .message
            .starts_with("fmi2DoStep: x crossed zero near t = 1."),
        "{events:?}"
    );

    // Only logStatusDiscard: the event is filtered, the discard passes.
    let fmu = Fmu::new("picky", true);
    fmu.expect_ok(fmu.set_debug_logging(true, &["logStatusDiscard"]));
    fmu.expect_ok(fmu.set_integer(FAILURE_MODE, 1));
    fmu.expect_ok(fmu.set_real(FAILURE_TIME, 3.5));
    fmu.init();
    assert_eq!(fmu.step(0.0, 3.0), OK);
    assert!(fmu.take().is_empty());
    fmu.expect_one(fmu.step(3.0, 1.0), DISCARD, &["gave up"]);

    // Switching categories off and on.
    let fmu = Fmu::new("switch", true);
    fmu.expect_ok(fmu.set_debug_logging(false, &["logEvents"]));
    fmu.init();
    assert_eq!(fmu.step(0.0, 3.0), OK);
    assert!(fmu.take().is_empty());
    fmu.expect_ok(fmu.set_debug_logging(true, &["logAll"]));
    assert_eq!(fmu.step(3.0, 3.0), OK);
    assert!(!fmu.take().is_empty());
    fmu.expect_ok(fmu.set_debug_logging(false, &[]));
    assert_eq!(fmu.step(6.0, 3.0), OK);
    assert!(fmu.take().is_empty());
    fmu.expect_ok(fmu.set_debug_logging(true, &[]));
    assert_eq!(fmu.step(9.0, 3.0), OK);
    assert!(!fmu.take().is_empty());
}

#[test]
fn an_unknown_log_category_is_an_error_naming_it_and_changes_nothing() {
    let fmu = Fmu::in_state(State::StepComplete);
    let status = fmu.set_debug_logging(true, &["logEvents", "log%sNonsense%n"]);
    fmu.expect_error(
        status,
        &[
            "fmi2SetDebugLogging",
            "unknown log category \"log%sNonsense%n\"",
            "logStatusDiscard",
        ],
    );
    let logger = &unsafe { Instance::<M>::from_component(fmu.c) }
        .unwrap()
        .logger;
    assert!(
        logger.is_enabled(LogCategory::StatusDiscard),
        "still everything enabled"
    );
}

#[test]
fn percent_signs_in_messages_arrive_literally() {
    let fmu = Fmu::in_state(State::Instantiated);
    fmu.expect_ok(fmu.set_integer(FAILURE_MODE, 5));
    fmu.expect_ok(fmu.set_real(FAILURE_TIME, 0.05));
    fmu.init();
    // `expect_one` also asserts that every format had only `%%` escapes.
    fmu.expect_one(fmu.step(0.0, 0.1), DISCARD, &["100% %s %n %d%% failed"]);
}
