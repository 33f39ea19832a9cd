//! The glue's stress suite (`fmi_harness::suite::stress`) on the RotorTwoBearings library:
//! eight instances on eight threads bit for bit, also through FMU states, steps past the stop
//! time or off the communication point, NULL for every pointer argument and the component,
//! odd instance names, log categories, `%` in messages and the valgrind workload, through
//! FMI 2.0 and FMI 3.0, over the touchdown of `subject::SUBJECT`.
//!
//! Run with `cargo test --release -p rotor_two_bearings_fmu --test fmi2_stress`.

mod subject;

fmi_harness::stress_suite!(subject::SUBJECT);
