//! The glue's fuzz suite (`fmi_harness::suite::fuzz`: random call sequences of every `fmi2*`
//! function and of the `fmi3*` Co-Simulation functions, every invariant checked after every
//! call) on the AmbController library (Co-Simulation only). The stress and no-allocation
//! suites need a scenario with contacts and an input that forces a Discard, which a PID
//! controller has not; its own ABI tests cover its calls.
//!
//! Run with `cargo test --release -p amb_controller_fmu --test fmi2_fuzz -- --nocapture`.

use fmi_harness::suite::{Scenario, Subject};
use fmi_harness::FmuLibrary;

const SUBJECT: Subject = Subject {
    library: FmuLibrary::new("amb_controller_fmu", amb_controller::GUID),
    variables: amb_controller::interface::VARIABLES,
    model_exchange: false,
    scenario: Scenario {
        reals: &[],
        integers: &[],
        booleans: &[],
    },
    contacts: &[],
    min_contacts: 0,
    discard_input: None,
    serialized_continues_bit_for_bit: true,
};

fmi_harness::fuzz_suite!(SUBJECT);
