//! The RotorAuxBearing library as the glue's suites see it (`fmi_harness::suite`): the cdylib
//! of this package, its table, and the touchdown the suites run.

#![allow(dead_code)] // each test file uses part of it

use fmi_harness::suite::{Scenario, Subject};
use fmi_harness::FmuLibrary;
use rotor_aux_bearing::interface::{vr, VARIABLES};

/// The auxiliary bearing's radial clearance c (m), the default.
pub const CLEARANCE: f64 = 3e-4;

/// The RotorAuxBearing FMU: the cdylib of this package.
pub const ROTOR: FmuLibrary = FmuLibrary::new("rotor_aux_bearing_fmu", rotor_aux_bearing::GUID);

/// Default parameters, Ω = 857 rad/s, released at x = 0.9 c with the AMB on: 13 contacts in
/// the first 0.05 s; an AMB force of 1e20 N cannot be integrated.
pub const SUBJECT: Subject = Subject::touchdown(ROTOR, VARIABLES, TOUCHDOWN, &CONTACTS, vr::AMB_FX);

const TOUCHDOWN: Scenario =
    Scenario::reals(&[(vr::DRIVE_OMEGA, 857.0), (vr::ROTOR_X, 0.9 * CLEARANCE)]);
const CONTACTS: [u32; 1] = [vr::CONTACT_COUNT];
