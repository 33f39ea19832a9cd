//! The glue's fuzz suite (`fmi_harness::suite::fuzz`: random call sequences of every `fmi2*`
//! function and of the `fmi3*` Co-Simulation functions, every invariant checked after every
//! call) on the RotorAuxBearing library, Co-Simulation and Model Exchange.
//!
//! Environment: `FUZZ_SEED`, `FUZZ_SECONDS`, `FUZZ_SEQUENCE`, `FUZZ_KEEP_GOING`,
//! `FUZZ_LENIENT`, `FUZZ_LONG_STEPS`, `FUZZ_CALL_LIMIT` (the suite's documentation).
//! `scripts/fuzz.sh [seconds]` runs it long in release.

mod subject;

fmi_harness::fuzz_suite!(subject::SUBJECT);
