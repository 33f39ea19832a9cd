//! The shared rules on a glue of three states, so that the texts and transitions that both
//! glues rely on are checked once here (docs/fmi-conformance.md: an illegal call is an
//! error naming the state; an error puts the instance in Error; a panic makes it Fatal).

use std::cell::RefCell;

use super::*;

crate::fmi_states! {
    /// A test state machine.
    pub enum Test {
        Running = 1 << 0,
        Error = 1 << 1,
        Fatal = 1 << 2,
    }
}

struct Fake {
    state: Test,
    kind: u8,
    logged: RefCell<Vec<(LogCategory, String)>>,
}

const DISCARD: i32 = 2;
const ERROR: i32 = 3;
const FATAL: i32 = 4;

impl Frame for Fake {
    type Status = i32;
    type State = Test;
    type Kind = u8;
    type Failure = (i32, String);
    const DISCARD: i32 = DISCARD;
    const ERROR: i32 = ERROR;
    const FATAL: i32 = FATAL;

    fn state_mut(&mut self) -> &mut Test {
        &mut self.state
    }
    fn kind(&self) -> u8 {
        self.kind
    }
    fn instantiated(&self) -> String {
        format!("as kind {}", self.kind)
    }
    fn log(&self, category: LogCategory, message: &str) {
        self.logged
            .borrow_mut()
            .push((category, message.to_owned()));
    }
    fn error(message: String) -> (i32, String) {
        (ERROR, message)
    }
    fn into_parts(failure: (i32, String)) -> (i32, String) {
        failure
    }
}

fn fake(state: Test) -> Fake {
    Fake {
        state,
        kind: 1,
        logged: RefCell::new(Vec::new()),
    }
}

const SPEC: FnSpec<u8> = FnSpec {
    name: "testFunction",
    allowed: 1 << 0,
    only: Some(1),
};

#[test]
fn an_illegal_call_is_one_error_naming_the_state_and_the_allowed_ones() {
    let mut instance = fake(Test::Error);
    let status = run(&mut instance, &SPEC, |_| panic!("the body must not run"));
    assert_eq!(status, ERROR);
    assert_eq!(instance.state, Test::Error);
    assert_eq!(
        *instance.logged.borrow(),
        [(
            LogCategory::StatusError,
            "testFunction: illegal call sequence: not allowed in state Error (allowed in: \
             Running)"
                .to_owned()
        )]
    );
}

#[test]
fn a_function_of_the_other_interface_type_is_an_illegal_call() {
    let mut instance = fake(Test::Running);
    instance.kind = 2;
    let spec = FnSpec {
        only: Some(1),
        ..SPEC
    };
    assert_eq!(run(&mut instance, &spec, |_| Ok(0)), ERROR);
    assert_eq!(instance.state, Test::Error);
    assert_eq!(
        instance.logged.borrow()[0].1,
        "testFunction: illegal call sequence: this instance was instantiated as kind 2, and \
         testFunction belongs to the other interface type"
    );
    // A function of both interface types (`only: None`) is allowed on either.
    let mut instance = fake(Test::Running);
    instance.kind = 2;
    let both = FnSpec { only: None, ..SPEC };
    assert_eq!(run(&mut instance, &both, |_| Ok(0)), 0);
    assert!(instance.logged.borrow().is_empty());
}

#[test]
fn a_discard_keeps_the_state_an_error_moves_to_error_and_fatal_stays_fatal() {
    let mut instance = fake(Test::Running);
    let status = run(&mut instance, &SPEC, |_| Err((DISCARD, "why".to_owned())));
    assert_eq!((status, instance.state), (DISCARD, Test::Running));
    assert_eq!(
        *instance.logged.borrow(),
        [(LogCategory::StatusDiscard, "testFunction: why".to_owned())]
    );

    let status = run(&mut instance, &SPEC, |_| Err((ERROR, "bad".to_owned())));
    assert_eq!((status, instance.state), (ERROR, Test::Error));
    assert_eq!(
        instance.logged.borrow()[1],
        (LogCategory::StatusError, "testFunction: bad".to_owned())
    );

    // An error reported while Fatal (allowed here only to reach `fail`) leaves it Fatal.
    let mut instance = fake(Test::Fatal);
    let any = FnSpec {
        allowed: Test::Fatal.bit(),
        ..SPEC
    };
    let status = run(&mut instance, &any, |_| Err((ERROR, "bad".to_owned())));
    assert_eq!((status, instance.state), (ERROR, Test::Fatal));
}

#[test]
fn a_panic_is_fatal_with_one_message_naming_it() {
    let mut instance = fake(Test::Running);
    let status = run(&mut instance, &SPEC, |_| panic!("boom"));
    assert_eq!((status, instance.state), (FATAL, Test::Fatal));
    assert_eq!(
        *instance.logged.borrow(),
        [(
            LogCategory::StatusFatal,
            "testFunction: internal error (panic: boom); the instance can only be freed".to_owned()
        )]
    );
}

#[test]
fn states_are_named_after_their_variants_and_found_by_their_bit() {
    assert_eq!(describe_mask::<Test>(0), "no state");
    assert_eq!(describe_mask::<Test>(0b101), "Running, Fatal");
    assert_eq!(Test::from_bit(1 << 1), Some(Test::Error));
    assert_eq!(Test::from_bit(1 << 3), None);
    assert_eq!(Test::Fatal.to_string(), "Fatal");
}
