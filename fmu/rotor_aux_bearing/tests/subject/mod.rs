//! The RotorAuxBearing library as the glue's suites see it (`fmi_harness::suite`): the cdylib
//! of this package, its table, and the touchdown the suites run.

#![allow(dead_code)] // each test file uses part of it

use fmi_harness::suite::{Scenario, Subject};
use fmi_harness::FmuLibrary;
use rotor_aux_bearing::interface::{self, vr};

/// The auxiliary bearing's radial clearance c (m), the default.
pub const CLEARANCE: f64 = 3e-4;

/// The RotorAuxBearing FMU: the cdylib of this package.
pub const ROTOR: FmuLibrary = FmuLibrary::new("rotor_aux_bearing_fmu", rotor_aux_bearing::GUID);

/// Default parameters, Ω = 857 rad/s, released at x = 0.9 c with the AMB on: 13 contacts in
/// the first 0.05 s; an AMB force of 1e20 N cannot be integrated.
pub const SUBJECT: Subject = Subject {
    library: ROTOR,
    variables: interface::VARIABLES,
    model_exchange: true,
    scenario: Scenario {
        reals: &[(vr::DRIVE_OMEGA, 857.0), (vr::ROTOR_X, 0.9 * CLEARANCE)],
        integers: &[],
        booleans: &[],
    },
    contacts: &[vr::CONTACT_COUNT],
    min_contacts: 5,
    discard_input: Some((vr::AMB_FX, 1e20)),
    serialized_continues_bit_for_bit: true,
};
