//! Logging: the enabled categories, unknown categories, messages safe for printf.

use super::*;

#[test]
fn logging_follows_the_enabled_categories_and_errors_always_pass() {
    // loggingOn = false: events and discards are silent, errors are not.
    let fmu = Fmu::new("quiet", false);
    fmu.init_failing(1, 3.5);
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
    fmu.init_failing(1, 3.5);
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
        logger.filter.is_enabled(LogCategory::StatusDiscard),
        "still everything enabled"
    );
}

#[test]
fn percent_signs_in_messages_arrive_literally() {
    let fmu = Fmu::failing(5, 0.05);
    // `expect_one` also asserts that every format had only `%%` escapes.
    fmu.expect_one(fmu.step(0.0, 0.1), DISCARD, &["100% %s %n %d%% failed"]);
}

/// What an importer built on the FMI Library does with a message after printf (FMI 2.0.4
/// section 2.1.5): `##` is a literal `#`, and `#<type><vr>#` (type r, i, b or s) is replaced by
/// the name of that variable. `Err` for a reference to no variable or an unterminated one.
fn expand_variable_references(
    message: &str,
    name_of: impl Fn(char, u32) -> Option<String>,
) -> Result<String, String> {
    let mut out = String::new();
    let mut rest = message;
    while let Some(at) = rest.find('#') {
        out.push_str(&rest[..at]);
        rest = &rest[at + 1..];
        if let Some(after) = rest.strip_prefix('#') {
            out.push('#');
            rest = after;
            continue;
        }
        let end = rest
            .find('#')
            .ok_or_else(|| format!("unterminated reference in {message:?}"))?;
        let reference = &rest[..end];
        let mut chars = reference.chars();
        let kind = chars.next().ok_or("empty reference")?;
        let vr: u32 = chars
            .as_str()
            .parse()
            .map_err(|_| format!("bad reference #{reference}# in {message:?}"))?;
        out.push_str(&name_of(kind, vr).ok_or_else(|| format!("no variable #{reference}#"))?);
        rest = &rest[end + 1..];
    }
    out.push_str(rest);
    Ok(out)
}

#[test]
fn hash_signs_in_messages_arrive_literally_after_variable_reference_expansion() {
    let name_of = |kind: char, vr: u32| {
        let base = match kind {
            'r' => BaseType::Real,
            'i' => BaseType::Integer,
            'b' => BaseType::Boolean,
            _ => return None,
        };
        fmi_core::toy::VARIABLES
            .iter()
            .find(|v| v.value_reference == vr && v.base_type == base)
            .map(|v| v.name.to_owned())
    };
    // The expander itself: a reference is replaced, `##` is one `#`.
    assert_eq!(
        expand_variable_references("#r3# = 1, ## 2", name_of).unwrap(),
        "x = 1, # 2"
    );
    // The toy's reason holds "contact #3" and "#r0#", which must both arrive as written.
    let fmu = Fmu::failing(5, 0.05);
    assert_eq!(fmu.step(0.0, 0.1), DISCARD);
    let records = fmu.take();
    assert_eq!(records.len(), 1, "{records:#?}");
    let shown = expand_variable_references(&records[0].message, name_of).unwrap();
    assert!(
        shown.ends_with("100% %s %n %d%% failed at contact #3 (#r0# is x)"),
        "{shown:?} (as sent: {:?})",
        records[0].message
    );
}

/// `log_enabled` answers for the instance inside a model call that gets a log closure (errors
/// and fatals always delivered), `true` outside one, and is restored after a panic; the
/// closure formats nothing for a disabled category.
#[test]
fn log_enabled_follows_the_instance_inside_a_model_call_only() {
    use crate::logging::Logger;
    use fmi_core::logging::Log;
    use fmi_core::{log_enabled, LogCategory};
    let recorder = Box::<Recorder>::default();
    let all = |expected: [bool; 5]| {
        let answers = LogCategory::ALL.map(log_enabled);
        assert_eq!(answers, expected, "log_enabled of {:?}", LogCategory::ALL);
    };
    all([true; 5]);
    let mut logger = Logger::new(recorder.callbacks(), "scoped", false);
    logger.with_model_log("fmi2DoStep", |log| {
        all([false, false, false, true, true]);
        log(LogCategory::Events, "not delivered");
    });
    recorder.expect_silent();
    all([true; 5]);
    logger
        .filter
        .set_debug_logging(true, &["logEvents"])
        .unwrap();
    logger.with_model_log("fmi2DoStep", |log| {
        all([true, false, false, true, true]);
        log(LogCategory::Events, "delivered");
        log(LogCategory::StatusWarning, "not delivered");
    });
    recorder.expect_one(OK, &["fmi2DoStep: delivered"]);
    logger.filter.set_debug_logging(false, &[]).unwrap();
    let panicked = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        logger.with_model_log("fmi2DoStep", |_| {
            all([false, false, false, true, true]);
            panic!("inside the model");
        })
    }));
    assert!(panicked.is_err());
    all([true; 5]);
}
