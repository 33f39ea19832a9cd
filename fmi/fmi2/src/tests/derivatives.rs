//! Input and output derivatives, and directional derivatives (not supported).

use super::*;

#[test]
fn an_input_derivative_makes_the_input_a_ramp_and_set_real_resets_it() {
    let fmu = Fmu::in_state(State::StepComplete);
    fmu.expect_ok(fmu.set_real(FORCE, 1.0));
    fmu.expect_ok(fmu.set_input_derivative(FORCE, 1, 2.0));
    assert_eq!(fmu.real(FORCE), 1.0, "the ramp starts at the current point");
    fmu.expect_ok(fmu.step(0.0, 0.5));
    assert_eq!(fmu.real(FORCE), 2.0, "after the step: value + slope h");
    fmu.expect_ok(fmu.step(0.5, 0.5));
    assert_eq!(
        fmu.real(FORCE),
        3.0,
        "the ramp continues until the input is set again"
    );
    fmu.expect_ok(fmu.set_real(FORCE, 1.5));
    fmu.expect_ok(fmu.step(1.0, 0.5));
    assert_eq!(
        fmu.real(FORCE),
        1.5,
        "fmi2SetReal reset the derivative to 0"
    );
}

#[test]
fn input_derivatives_refuse_bad_orders_non_inputs_and_non_finite_values() {
    let cases: [(u32, i32, f64, &[&str]); 5] = [
        (FORCE, 0, 1.0, &["order 0", "'force'", ">= 1"]),
        (FORCE, 2, 1.0, &["order 2", "'force'", "order 1 only"]),
        (MASS, 1, 1.0, &["'m'", "Parameter", "only Real inputs"]),
        (FORCE, 1, f64::NAN, &["'force'", "NaN", "finite"]),
        (42, 1, 1.0, &["unknown value reference 42"]),
    ];
    for (vr, order, value, needles) in cases {
        let fmu = Fmu::in_state(State::StepComplete);
        let mut all = vec!["fmi2SetRealInputDerivatives"];
        all.extend_from_slice(needles);
        fmu.expect_error(fmu.set_input_derivative(vr, order, value), &all);
    }
    // the Boolean input has value reference 0 too, but no Real input derivative
    let fmu = Fmu::in_state(State::Terminated);
    fmu.expect_error(
        fmu.set_input_derivative(FORCE, 1, 1.0),
        &["fmi2SetRealInputDerivatives", "illegal call sequence"],
    );
}

#[test]
fn output_derivatives_answer_where_the_model_has_them() {
    let fmu = Fmu::in_state(State::StepComplete);
    fmu.expect_ok(fmu.step(0.0, 0.1));
    let (status, dx) = fmu.output_derivative(X, 1);
    fmu.expect_ok(status);
    assert_eq!(dx, fmu.real(V));
    let (status, _) = fmu.output_derivative(V, 1);
    fmu.expect_error(
        status,
        &["fmi2GetRealOutputDerivatives", "'v'", "acceleration"],
    );
    let fmu = Fmu::in_state(State::StepComplete);
    let (status, _) = fmu.output_derivative(X, 2);
    fmu.expect_error(
        status,
        &["order 2", "'x'", "maxOutputDerivativeOrder=\"1\""],
    );
    let fmu = Fmu::in_state(State::StepComplete);
    let (status, _) = fmu.output_derivative(FORCE, 1);
    fmu.expect_error(status, &["'force'", "only outputs"]);
}

#[test]
fn directional_derivatives_say_they_are_not_supported() {
    let fmu = Fmu::in_state(State::StepComplete);
    let name = "fmi2GetDirectionalDerivative";
    fmu.expect_error(
        invoke(fmu.c, name),
        &[name, "not supported", "providesDirectionalDerivative"],
    );
}
