//! The glue's fuzz suite (`fmi_harness::suite::fuzz`) on the RotorTwoBearings library
//! (Co-Simulation only: fmi2Instantiate must refuse Model Exchange). The environment
//! variables of the suite (`FUZZ_SEED`, `FUZZ_SECONDS`, …) apply.
//!
//! Run with `cargo test --release -p rotor_two_bearings_fmu --test fmi2_fuzz -- --nocapture`.

mod subject;

fmi_harness::fuzz_suite!(subject::SUBJECT);
