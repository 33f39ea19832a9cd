//! The RotorTwoBearings library as the glue's suites see it (`fmi_harness::suite`): the
//! cdylib of this package (Co-Simulation and Model Exchange), its table, and the touchdown the
//! suites run.

#![allow(dead_code)] // each test file uses part of it

use fmi_harness::suite::{Scenario, Subject};
use fmi_harness::FmuLibrary;
use rotor_two_bearings::interface::{vr, VARIABLES};

/// Both auxiliary bearings' radial clearance c (m), the default.
pub const CLEARANCE: f64 = 3e-4;

/// The RotorTwoBearings FMU: the cdylib of this package.
pub const ROTOR: FmuLibrary = FmuLibrary::new("rotor_two_bearings_fmu", rotor_two_bearings::GUID);

/// The planar suites' touchdown in two planes: default parameters (both AMBs on), Ω = 857
/// rad/s, the axis released at x = 0.9 c without tilt, so that both stations start at 0.9 c;
/// an AMB force of 1e20 N at station A cannot be integrated. A serialized state restarts the
/// integrator (docs/two-planes.md section 8), so it continues to the tolerance only.
pub const SUBJECT: Subject = Subject::touchdown(ROTOR, VARIABLES, TOUCHDOWN, &ONSETS, vr::AMB_A_FX)
    .restarting_from_serialized_states();

const TOUCHDOWN: Scenario =
    Scenario::reals(&[(vr::DRIVE_OMEGA, 857.0), (vr::ROTOR_X, 0.9 * CLEARANCE)]);
/// Contact onsets in bearing A and in bearing B.
const ONSETS: [u32; 2] = [vr::BEARING_A_COUNT, vr::BEARING_B_COUNT];
