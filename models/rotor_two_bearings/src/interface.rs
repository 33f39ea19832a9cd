//! The RotorTwoBearings interface: the one variable table from which the get/set dispatch,
//! modelDescription.xml, the GUID and the documentation page are derived (docs/two-planes.md,
//! "The FMU"; docs/architecture.md, "Adding an FMU").
//!
//! Each row is `NAME = value reference: variable => accessor` ([`vr`]`::NAME` and
//! [`fmi_core::Access`]). Value references: inputs 1.., outputs 10.. (bearing A) and 20..
//! (bearing B), further outputs 30.. (bearing A), 40.. (bearing B) and 50.. (both), rotor
//! parameters 100.., AMBs 110.., bearings 120.. (A) and 130.. (B), the contact laws 140..,
//! solver 150.., states 200.., the `der(x)` rows of Model Exchange 300... The start values are
//! the physics defaults ([`crate::Parameters::default`], [`crate::Inputs::default`]); a test
//! checks that they agree. Each output declares what it depends on (ModelStructure): the
//! inputs and the Model Exchange states it is computed from.

use model_description::builders::*;
use model_description::Variability::Fixed;
use model_description::*;

use fmi_core::{field, Access};
use rotor_aux_bearing::model::actuator::{AmbModel, ForceLaw};
use rotor_aux_bearing::model::{ContactLaw, DriveMode, FrictionModel, Mount, RaceModel};
use rotor_aux_bearing::solver::Method;

use crate::contacts::{event, quadrature};
use crate::fmu::{RotorTwoBearings, FIRST_ENERGY};
use crate::parameters::{A, ACTUATOR, B};
use crate::state;

/// The enumeration types, in the order of the XML's TypeDefinitions.
pub const ENUMERATIONS: &[Enumeration] = &[
    ContactLaw::ENUMERATION,
    Mount::ENUMERATION,
    RaceModel::ENUMERATION,
    FrictionModel::ENUMERATION,
    DriveMode::ENUMERATION,
    Method::ENUMERATION,
    AmbModel::ENUMERATION,
    ForceLaw::ENUMERATION,
];

/// The index in [`ENUMERATIONS`] of `E`'s type.
const fn type_of<E: Enumerated>() -> usize {
    enumeration_index(ENUMERATIONS, E::ENUMERATION.name)
}

pub const UNITS: &[Unit] = rotor_units![
    si_units::unit("W", si(1, 2, -3, 0)),
    si_units::NEWTON_METRE,
    si_units::NEWTON_METRE_SECOND_PER_RADIAN,
    si_units::unit("rad/s2", si(0, 0, -2, 1)),
    // The current-driven AMBs (docs/two-planes.md section 11): A, A/s and k_a's N m²/A².
    si_units::unit("A", Some([0, 0, 0, 1, 0, 0, 0, 0])),
    si_units::unit("A/s", Some([0, 0, -1, 1, 0, 0, 0, 0])),
    si_units::unit("N.m2/A2", Some([1, 3, -2, -2, 0, 0, 0, 0])),
];

pub const REAL_TYPES: &[RealType] = rotor_real_types![];

// What the outputs depend on (ModelStructure), docs/two-planes.md sections 1 and 6. The axis at
// a station, u(z) = (x + z beta_y, y - z beta_x), takes the positions and tilts; the offset of
// bearing k's station to its centre, p = u(z_k) - (xs, ys) - x_b, the mount's displacement
// too (it moves with a compliant mount; listed always, since the dependencies are static);
// its rate the velocities, tilt rates and the mount's velocity as well; the whirl ratio
// psi'/Omega the spin (drive.Omega in speed mode, rotor.Omega in torque mode); the slip
// velocity v_s = v_t + R Omega - R_r omega_r, and with it the friction and the contact
// force, the race's spin as well.
const AXIS_X: &[u32] = &[vr::ROTOR_X, vr::ROTOR_BETA_Y];
const AXIS_Y: &[u32] = &[vr::ROTOR_Y, vr::ROTOR_BETA_X];
const OFFSET_A_X: &[u32] = &[vr::ROTOR_X, vr::ROTOR_BETA_Y, vr::BEARING_A_MOUNT_X];
const OFFSET_A_Y: &[u32] = &[vr::ROTOR_Y, vr::ROTOR_BETA_X, vr::BEARING_A_MOUNT_Y];
const OFFSET_B_X: &[u32] = &[vr::ROTOR_X, vr::ROTOR_BETA_Y, vr::BEARING_B_MOUNT_X];
const OFFSET_B_Y: &[u32] = &[vr::ROTOR_Y, vr::ROTOR_BETA_X, vr::BEARING_B_MOUNT_Y];

/// What bearing k's slip velocity depends on, `mount` the value reference of its first mount
/// state (`bearingA.mount.x`; the mount's four states and the race's spin follow it, as in
/// `state::BEARING_STATES`): the spin, the rotor's positions and tilts, the mount's
/// displacement, their rates, the race's spin. Its prefixes and parts are the other sets.
const fn slip(mount: u32) -> [u32; 15] {
    [
        vr::DRIVE_OMEGA,
        vr::ROTOR_OMEGA,
        vr::ROTOR_X,
        vr::ROTOR_Y,
        vr::ROTOR_BETA_X,
        vr::ROTOR_BETA_Y,
        mount,
        mount + 1,
        vr::ROTOR_VX,
        vr::ROTOR_VY,
        vr::ROTOR_W_X,
        vr::ROTOR_W_Y,
        mount + 2,
        mount + 3,
        mount + 4,
    ]
}
// slip()'s layout: each bearing's five states have consecutive value references.
const _: () = assert!(
    vr::BEARING_A_MOUNT_Y == vr::BEARING_A_MOUNT_X + 1
        && vr::BEARING_A_MOUNT_VX == vr::BEARING_A_MOUNT_X + 2
        && vr::BEARING_A_MOUNT_VY == vr::BEARING_A_MOUNT_X + 3
        && vr::BEARING_A_RACE_OMEGA == vr::BEARING_A_MOUNT_X + 4
        && vr::BEARING_B_MOUNT_Y == vr::BEARING_B_MOUNT_X + 1
        && vr::BEARING_B_MOUNT_VX == vr::BEARING_B_MOUNT_X + 2
        && vr::BEARING_B_MOUNT_VY == vr::BEARING_B_MOUNT_X + 3
        && vr::BEARING_B_RACE_OMEGA == vr::BEARING_B_MOUNT_X + 4
);
const SLIP_A: &[u32] = &slip(vr::BEARING_A_MOUNT_X);
const SLIP_B: &[u32] = &slip(vr::BEARING_B_MOUNT_X);
/// The whirl ratio (and bearingA.backward): the slip's without the race.
const WHIRL_A: &[u32] = SLIP_A.split_at(SLIP_A.len() - 1).0;
const WHIRL_B: &[u32] = SLIP_B.split_at(SLIP_B.len() - 1).0;
/// The offset and its rate: the contact's normal part (delta, delta').
const KINEMATICS_A: &[u32] = WHIRL_A.split_at(2).1;
const KINEMATICS_B: &[u32] = WHIRL_B.split_at(2).1;
/// Bearing A's offset p: the penetration.
const POSITIONS_A: &[u32] = KINEMATICS_A.split_at(6).0;
const POSITIONS_B: &[u32] = KINEMATICS_B.split_at(6).0;

// Every input and physics state (the current commands and the control currents, the force
// inputs and drive.torque first, then what E depends on: with current-driven AMBs E has no
// AMB term, docs/two-planes.md section 11), then the energies: the sets below are its parts.
const EVERYTHING: &[u32] = &[
    vr::AMB_A_IX,
    vr::AMB_A_IY,
    vr::AMB_B_IX,
    vr::AMB_B_IY,
    vr::AMB_A_CURRENT_X,
    vr::AMB_A_CURRENT_Y,
    vr::AMB_B_CURRENT_X,
    vr::AMB_B_CURRENT_Y,
    vr::AMB_A_FX,
    vr::AMB_A_FY,
    vr::AMB_B_FX,
    vr::AMB_B_FY,
    vr::DRIVE_TORQUE,
    vr::DRIVE_OMEGA,
    vr::AMB_A_ACTIVE,
    vr::AMB_B_ACTIVE,
    vr::ROTOR_X,
    vr::ROTOR_Y,
    vr::ROTOR_VX,
    vr::ROTOR_VY,
    vr::ROTOR_BETA_X,
    vr::ROTOR_BETA_Y,
    vr::ROTOR_W_X,
    vr::ROTOR_W_Y,
    vr::ROTOR_THETA,
    vr::BEARING_A_MOUNT_X,
    vr::BEARING_A_MOUNT_Y,
    vr::BEARING_A_MOUNT_VX,
    vr::BEARING_A_MOUNT_VY,
    vr::BEARING_A_RACE_OMEGA,
    vr::BEARING_B_MOUNT_X,
    vr::BEARING_B_MOUNT_Y,
    vr::BEARING_B_MOUNT_VX,
    vr::BEARING_B_MOUNT_VY,
    vr::BEARING_B_RACE_OMEGA,
    vr::ROTOR_OMEGA,
    vr::BEARING_A_ENERGY_FRICTION,
    vr::BEARING_B_ENERGY_FRICTION,
    vr::BEARING_A_ENERGY_CONTACT_DAMPING,
    vr::BEARING_B_ENERGY_CONTACT_DAMPING,
    vr::BEARING_A_ENERGY_MOUNT_DAMPING,
    vr::BEARING_B_ENERGY_MOUNT_DAMPING,
    vr::BEARING_A_ENERGY_RACE_DRAG,
    vr::BEARING_B_ENERGY_RACE_DRAG,
    vr::ENERGY_AMB_DAMPING,
    vr::ENERGY_AMB_INPUT,
    vr::ENERGY_DRIVE,
];
/// The energies of Model Exchange (the quadratures).
const ENERGIES: usize = quadrature::COUNT;
/// The friction and the contact force: the slip's, and under the stick-slip law while
/// sticking the force f* that holds the slip, which the accelerations set (the 2x2 stick
/// equations of docs/two-planes.md section 6: every force on the rotor, its mounts and races,
/// so every input and every physics state).
const FORCES: &[u32] = EVERYTHING.split_at(EVERYTHING.len() - ENERGIES).0;
/// The balance's residual: E and the energies.
const ENERGY_AND_WORKS: &[u32] = EVERYTHING.split_at(13).1;
/// What the energy E depends on: the spin, the AMB switches (a spring's energy counts while
/// it is on) and every physics state but the control currents.
const ENERGY: &[u32] = FORCES.split_at(13).1;
/// What `ambA.saturated` depends on: its commands and currents (its modes, re-derived when a
/// command is set).
const SATURATED_A: &[u32] = &[
    vr::AMB_A_IX,
    vr::AMB_A_IY,
    vr::AMB_A_CURRENT_X,
    vr::AMB_A_CURRENT_Y,
];
const SATURATED_B: &[u32] = &[
    vr::AMB_B_IX,
    vr::AMB_B_IY,
    vr::AMB_B_CURRENT_X,
    vr::AMB_B_CURRENT_Y,
];

model_description::variable_table! {
    accessors: Access<RotorTwoBearings>;
    // ---- inputs
    DRIVE_OMEGA = 1: real_input("drive.Omega", "rad/s", 857.0, "Prescribed spin speed Omega (speed mode): held over a communication step, or the ramp its first derivative sets (fmi2SetRealInputDerivatives)").with_nominal(1e3) => Access::Real { get: |m| m.drive_now(), set: |m, v| m.set_drive(v) },
    AMB_A_ACTIVE = 2: boolean_input("ambA.active", true, "AMB A on: its spring-damper, or with amb.actuator = currents its actuator's force (false = AMB failure: only ambA.Fx, ambA.Fy act; the current loop keeps running)") => field!(Boolean, params.amb[0].active),
    AMB_A_FX = 3: real_input("ambA.Fx", "N", 0.0, "External force on the rotor at AMB A's station, x (added to the spring-damper's)") => field!(Real, amb_force[0][0]),
    AMB_A_FY = 4: real_input("ambA.Fy", "N", 0.0, "External force on the rotor at AMB A's station, y (added to the spring-damper's)") => field!(Real, amb_force[0][1]),
    AMB_B_ACTIVE = 5: boolean_input("ambB.active", true, "AMB B on: its spring-damper, or with amb.actuator = currents its actuator's force (false = AMB failure: only ambB.Fx, ambB.Fy act; the current loop keeps running)") => field!(Boolean, params.amb[1].active),
    AMB_B_FX = 6: real_input("ambB.Fx", "N", 0.0, "External force on the rotor at AMB B's station, x (added to the spring-damper's)") => field!(Real, amb_force[1][0]),
    AMB_B_FY = 7: real_input("ambB.Fy", "N", 0.0, "External force on the rotor at AMB B's station, y (added to the spring-damper's)") => field!(Real, amb_force[1][1]),
    // ---- outputs, per bearing
    BEARING_A_X = 10: output("bearingA.x", BaseType::Real, Some("m"), OFFSET_A_X, "The rotor's axis at bearing A's station relative to the bearing centre, x") => Access::RealOf(|m| m.bearing(0).offset[0]),
    BEARING_A_Y = 11: output("bearingA.y", BaseType::Real, Some("m"), OFFSET_A_Y, "The rotor's axis at bearing A's station relative to the bearing centre, y") => Access::RealOf(|m| m.bearing(0).offset[1]),
    BEARING_A_ACTIVE = 12: output("bearingA.active", BaseType::Boolean, None, KINEMATICS_A, "Bearing A is in contact (its contact mode)") => Access::BooleanOf(|m| m.bearing(0).active),
    BEARING_A_COUNT = 13: output("bearingA.count", BaseType::Integer, None, KINEMATICS_A, "Contact onsets in bearing A so far (a contact present at the start is not an onset)") => Access::IntegerOf(|m| m.bearing(0).count),
    BEARING_A_PENETRATION = 14: output("bearingA.penetration", BaseType::Real, Some("m"), POSITIONS_A, "Penetration delta = r - c at bearing A (negative: the gap)") => Access::RealOf(|m| m.bearing(0).penetration),
    BEARING_A_N = 15: output("bearingA.N", BaseType::Real, Some("N"), KINEMATICS_A, "Normal force of bearing A's contact (0 outside it)") => Access::RealOf(|m| m.bearing(0).normal),
    BEARING_A_NMAX = 16: output("bearingA.Nmax", BaseType::Real, Some("N"), KINEMATICS_A, "Largest normal force of bearing A so far (over steps, events and located maxima)") => Access::RealOf(|m| m.bearing(0).peak),
    BEARING_A_ENERGY_FRICTION = 17: output("bearingA.energy.friction", BaseType::Real, Some("J"), &[vr::BEARING_A_ENERGY_FRICTION], "Heat generated by bearing A's friction so far (a continuous state in Model Exchange)") => Access::RealOf(|m| m.energy(quadrature::FRICTION_HEAT + A)),
    BEARING_B_X = 20: output("bearingB.x", BaseType::Real, Some("m"), OFFSET_B_X, "The rotor's axis at bearing B's station relative to the bearing centre, x") => Access::RealOf(|m| m.bearing(1).offset[0]),
    BEARING_B_Y = 21: output("bearingB.y", BaseType::Real, Some("m"), OFFSET_B_Y, "The rotor's axis at bearing B's station relative to the bearing centre, y") => Access::RealOf(|m| m.bearing(1).offset[1]),
    BEARING_B_ACTIVE = 22: output("bearingB.active", BaseType::Boolean, None, KINEMATICS_B, "Bearing B is in contact (its contact mode)") => Access::BooleanOf(|m| m.bearing(1).active),
    BEARING_B_COUNT = 23: output("bearingB.count", BaseType::Integer, None, KINEMATICS_B, "Contact onsets in bearing B so far (a contact present at the start is not an onset)") => Access::IntegerOf(|m| m.bearing(1).count),
    BEARING_B_PENETRATION = 24: output("bearingB.penetration", BaseType::Real, Some("m"), POSITIONS_B, "Penetration delta = r - c at bearing B (negative: the gap)") => Access::RealOf(|m| m.bearing(1).penetration),
    BEARING_B_N = 25: output("bearingB.N", BaseType::Real, Some("N"), KINEMATICS_B, "Normal force of bearing B's contact (0 outside it)") => Access::RealOf(|m| m.bearing(1).normal),
    BEARING_B_NMAX = 26: output("bearingB.Nmax", BaseType::Real, Some("N"), KINEMATICS_B, "Largest normal force of bearing B so far (over steps, events and located maxima)") => Access::RealOf(|m| m.bearing(1).peak),
    BEARING_B_ENERGY_FRICTION = 27: output("bearingB.energy.friction", BaseType::Real, Some("J"), &[vr::BEARING_B_ENERGY_FRICTION], "Heat generated by bearing B's friction so far (a continuous state in Model Exchange)") => Access::RealOf(|m| m.energy(quadrature::FRICTION_HEAT + B)),
    // ---- outputs, per bearing (A 30.., B 40..) and of both (50..)
    BEARING_A_FRICTION = 30: output("bearingA.friction", BaseType::Real, Some("N"), FORCES, "Friction force magnitude of bearing A's contact (mu N, regularised near zero slip; 0 outside it)") => Access::RealOf(|m| m.bearing(A).friction),
    BEARING_A_SLIP = 31: output("bearingA.slip", BaseType::Real, Some("m/s"), SLIP_A, "Slip velocity v_s = v_t + R Omega at bearing A (also outside the contact)") => Access::RealOf(|m| m.bearing(A).slip),
    BEARING_A_FX = 32: output("bearingA.Fx", BaseType::Real, Some("N"), FORCES, "Force of bearing A's contact on the rotor, x (normal plus friction)") => Access::RealOf(|m| m.bearing(A).force[0]),
    BEARING_A_FY = 33: output("bearingA.Fy", BaseType::Real, Some("N"), FORCES, "Force of bearing A's contact on the rotor, y (normal plus friction)") => Access::RealOf(|m| m.bearing(A).force[1]),
    BEARING_A_WHIRL_RATIO = 34: output("bearingA.whirlRatio", BaseType::Real, Some("1"), WHIRL_A, "Whirl ratio psi'/Omega of the axis at bearing A's station about the bearing centre (0 without spin)") => Access::RealOf(|m| m.bearing(A).whirl_ratio),
    BEARING_A_ENERGY_CONTACT_DAMPING = 35: output("bearingA.energy.contactDamping", BaseType::Real, Some("J"), &[vr::BEARING_A_ENERGY_CONTACT_DAMPING], "Energy dissipated by bearing A's Hunt-Crossley damping so far (a continuous state in Model Exchange)") => Access::RealOf(|m| m.energy(quadrature::CONTACT_DAMPING + A)),
    BEARING_A_ENERGY_MOUNT_DAMPING = 36: output("bearingA.energy.mountDamping", BaseType::Real, Some("J"), &[vr::BEARING_A_ENERGY_MOUNT_DAMPING], "Energy dissipated by bearing A's mount damper so far (compliant mount; a continuous state in Model Exchange)") => Access::RealOf(|m| m.energy(quadrature::MOUNT_DAMPING + A)),
    BEARING_A_ENERGY_RACE_DRAG = 37: output("bearingA.energy.raceDrag", BaseType::Real, Some("J"), &[vr::BEARING_A_ENERGY_RACE_DRAG], "Energy dissipated by bearing A's race drag so far (rotating race; a continuous state in Model Exchange)") => Access::RealOf(|m| m.energy(quadrature::RACE_DRAG + A)),
    BEARING_B_FRICTION = 40: output("bearingB.friction", BaseType::Real, Some("N"), FORCES, "Friction force magnitude of bearing B's contact (mu N, regularised near zero slip; 0 outside it)") => Access::RealOf(|m| m.bearing(B).friction),
    BEARING_B_SLIP = 41: output("bearingB.slip", BaseType::Real, Some("m/s"), SLIP_B, "Slip velocity v_s = v_t + R Omega at bearing B (also outside the contact)") => Access::RealOf(|m| m.bearing(B).slip),
    BEARING_B_FX = 42: output("bearingB.Fx", BaseType::Real, Some("N"), FORCES, "Force of bearing B's contact on the rotor, x (normal plus friction)") => Access::RealOf(|m| m.bearing(B).force[0]),
    BEARING_B_FY = 43: output("bearingB.Fy", BaseType::Real, Some("N"), FORCES, "Force of bearing B's contact on the rotor, y (normal plus friction)") => Access::RealOf(|m| m.bearing(B).force[1]),
    BEARING_B_WHIRL_RATIO = 44: output("bearingB.whirlRatio", BaseType::Real, Some("1"), WHIRL_B, "Whirl ratio psi'/Omega of the axis at bearing B's station about the bearing centre (0 without spin)") => Access::RealOf(|m| m.bearing(B).whirl_ratio),
    BEARING_B_ENERGY_CONTACT_DAMPING = 45: output("bearingB.energy.contactDamping", BaseType::Real, Some("J"), &[vr::BEARING_B_ENERGY_CONTACT_DAMPING], "Energy dissipated by bearing B's Hunt-Crossley damping so far (a continuous state in Model Exchange)") => Access::RealOf(|m| m.energy(quadrature::CONTACT_DAMPING + B)),
    ENERGY_FRICTION = 50: output("energy.friction", BaseType::Real, Some("J"), &[vr::BEARING_A_ENERGY_FRICTION, vr::BEARING_B_ENERGY_FRICTION], "Heat generated by both bearings' friction so far") => Access::RealOf(|m| m.energy(quadrature::FRICTION_HEAT + A) + m.energy(quadrature::FRICTION_HEAT + B)),
    ENERGY_CONTACT_DAMPING = 51: output("energy.contactDamping", BaseType::Real, Some("J"), &[vr::BEARING_A_ENERGY_CONTACT_DAMPING, vr::BEARING_B_ENERGY_CONTACT_DAMPING], "Energy dissipated by both bearings' contact damping so far") => Access::RealOf(|m| m.energy(quadrature::CONTACT_DAMPING + A) + m.energy(quadrature::CONTACT_DAMPING + B)),
    BEARING_B_ENERGY_MOUNT_DAMPING = 46: output("bearingB.energy.mountDamping", BaseType::Real, Some("J"), &[vr::BEARING_B_ENERGY_MOUNT_DAMPING], "Energy dissipated by bearing B's mount damper so far (compliant mount; a continuous state in Model Exchange)") => Access::RealOf(|m| m.energy(quadrature::MOUNT_DAMPING + B)),
    BEARING_B_ENERGY_RACE_DRAG = 47: output("bearingB.energy.raceDrag", BaseType::Real, Some("J"), &[vr::BEARING_B_ENERGY_RACE_DRAG], "Energy dissipated by bearing B's race drag so far (rotating race; a continuous state in Model Exchange)") => Access::RealOf(|m| m.energy(quadrature::RACE_DRAG + B)),
    ENERGY_MOUNT_DAMPING = 52: output("energy.mountDamping", BaseType::Real, Some("J"), &[vr::BEARING_A_ENERGY_MOUNT_DAMPING, vr::BEARING_B_ENERGY_MOUNT_DAMPING], "Energy dissipated by both bearings' mount dampers so far") => Access::RealOf(|m| m.energy(quadrature::MOUNT_DAMPING + A) + m.energy(quadrature::MOUNT_DAMPING + B)),
    ENERGY_RACE_DRAG = 53: output("energy.raceDrag", BaseType::Real, Some("J"), &[vr::BEARING_A_ENERGY_RACE_DRAG, vr::BEARING_B_ENERGY_RACE_DRAG], "Energy dissipated by both bearings' race drag so far") => Access::RealOf(|m| m.energy(quadrature::RACE_DRAG + A) + m.energy(quadrature::RACE_DRAG + B)),
    ENERGY_AMB_DAMPING = 54: output("energy.ambDamping", BaseType::Real, Some("J"), &[vr::ENERGY_AMB_DAMPING], "Energy dissipated by both AMBs' dampers so far (while active; a continuous state in Model Exchange)") => Access::RealOf(|m| m.energy(quadrature::AMB_DAMPING)),
    ENERGY_AMB_INPUT = 55: output("energy.ambInput", BaseType::Real, Some("J"), &[vr::ENERGY_AMB_INPUT], "Work of both AMBs' external force inputs so far and, with amb.actuator = currents, of the actuators' forces (a continuous state in Model Exchange)") => Access::RealOf(|m| m.energy(quadrature::EXTERNAL_WORK)),
    ENERGY_DRIVE = 56: output("energy.drive", BaseType::Real, Some("J"), &[vr::ENERGY_DRIVE], "Work of the drive torque so far (torque mode; 0 in speed mode; a continuous state in Model Exchange)") => Access::RealOf(|m| m.energy(quadrature::DRIVE_WORK)),
    BEARING_A_BACKWARD = 39: output("bearingA.backward", BaseType::Boolean, None, WHIRL_A, "Bearing A in contact and whirling backward (bearingA.whirlRatio < -0.01; its switches are located events)") => Access::BooleanOf(|m| m.bearing(A).backward),
    BEARING_B_BACKWARD = 49: output("bearingB.backward", BaseType::Boolean, None, WHIRL_B, "Bearing B in contact and whirling backward (bearingB.whirlRatio < -0.01; its switches are located events)") => Access::BooleanOf(|m| m.bearing(B).backward),
    ENERGY_MECHANICAL = 57: output("energy.mechanical", BaseType::Real, Some("J"), ENERGY, "Mechanical energy E: the rotor's kinetic energy (translation of the mass centre, tilt of the principal axis, spin 0.5 Ip Omega^2 and its gyroscopic part), gravity on the mass centre, the active AMBs' springs, the contacts' elastic energy, each compliant mount's kinetic, spring and gravity energy, each rotating race's kinetic energy") => Access::RealOf(|m| m.mechanical_energy()),
    ENERGY_BALANCE_RESIDUAL = 58: output("energy.balanceResidual", BaseType::Real, Some("J"), ENERGY_AND_WORKS, "Residual of the energy balance: E - E0 - (energy.drive + energy.ambInput - energy.ambDamping - energy.mountDamping - energy.contactDamping - energy.friction - energy.raceDrag); E0 is E at the start plus its jumps where an input changed it (ambA.active, ambB.active, a jump of drive.Omega). Zero up to the integrator's error in torque mode; in speed mode it is the drive's work, which energy.drive does not integrate there") => Access::RealOf(|m| m.energy_residual()),
    // ---- outputs, per AMB station: the position sensors' reading u(z_A), u(z_B)
    // (docs/two-planes.md section 1), what a decentralised controller per plane reads
    AMB_A_X = 60: output("ambA.x", BaseType::Real, Some("m"), AXIS_X, "The rotor's axis at AMB A's station, x: x + z_A betaY (the position sensor's reading)") => Access::RealOf(|m| state::station(&m.state(), m.params.amb[0].z).position.x),
    AMB_A_Y = 61: output("ambA.y", BaseType::Real, Some("m"), AXIS_Y, "The rotor's axis at AMB A's station, y: y - z_A betaX (the position sensor's reading)") => Access::RealOf(|m| state::station(&m.state(), m.params.amb[0].z).position.y),
    AMB_B_X = 62: output("ambB.x", BaseType::Real, Some("m"), AXIS_X, "The rotor's axis at AMB B's station, x: x + z_B betaY (the position sensor's reading)") => Access::RealOf(|m| state::station(&m.state(), m.params.amb[1].z).position.x),
    AMB_B_Y = 63: output("ambB.y", BaseType::Real, Some("m"), AXIS_Y, "The rotor's axis at AMB B's station, y: y - z_B betaX (the position sensor's reading)") => Access::RealOf(|m| state::station(&m.state(), m.params.amb[1].z).position.y),
    // ---- the current-driven AMBs (docs/two-planes.md section 11): the current commands
    // (ramps with their input derivatives), the saturation outputs
    AMB_A_IX = 70: real_input("ambA.ix", "A", 0.0, "Current command i_ref of AMB A, x (amb.actuator = currents): clamped to the current limit, followed by the current loop; held over a step or the ramp its first derivative sets") => Access::Real { get: |m| m.current_command(A, 0), set: |m, v| m.set_current_command(A, 0, v) },
    AMB_A_IY = 71: real_input("ambA.iy", "A", 0.0, "Current command i_ref of AMB A, y (as ambA.ix)") => Access::Real { get: |m| m.current_command(A, 1), set: |m, v| m.set_current_command(A, 1, v) },
    AMB_B_IX = 72: real_input("ambB.ix", "A", 0.0, "Current command i_ref of AMB B, x (as ambA.ix)") => Access::Real { get: |m| m.current_command(B, 0), set: |m, v| m.set_current_command(B, 0, v) },
    AMB_B_IY = 73: real_input("ambB.iy", "A", 0.0, "Current command i_ref of AMB B, y (as ambA.ix)") => Access::Real { get: |m| m.current_command(B, 1), set: |m, v| m.set_current_command(B, 1, v) },
    AMB_A_SATURATED = 74: output("ambA.saturated", BaseType::Boolean, None, SATURATED_A, "AMB A's actuator at its current or slew limit on either axis (amb.actuator = currents; switched at located events)") => Access::BooleanOf(|m| m.saturated(A)),
    AMB_B_SATURATED = 75: output("ambB.saturated", BaseType::Boolean, None, SATURATED_B, "AMB B's actuator at its current or slew limit on either axis (as ambA.saturated)") => Access::BooleanOf(|m| m.saturated(B)),
    AMB_ACTUATOR = 250: enum_parameter(
        "amb.actuator",
        type_of::<AmbModel>(),
        AmbModel::SpringDamper.code(),
        "Both AMBs: springDamper = 1 (the ideal closed loop ambA.k, ambA.d), currents = 2 (bias-current actuators driven by ambA.ix, ambA.iy, ambB.ix, ambB.iy)",
    ) => Access::Integer { get: |m| m.amb_model, set: |m, v| m.amb_model = v },
    AMB_FORCE_LAW = 251: enum_parameter(
        "amb.forceLaw",
        type_of::<ForceLaw>(),
        ForceLaw::Nonlinear.code(),
        "Both actuators' force law: nonlinear = 1 (bias-current law), linearised = 2 (its tangent at the centre)",
    ) => Access::Integer { get: |m| m.force_law, set: |m, v| m.force_law = v },
    AMB_A_KA = 252: real_parameter(
        "ambA.ka", Fixed, "N.m2/A2", ACTUATOR.force_constant, Some(0.0),
        "Actuator constant ka of AMB A (> 0; half the planar amb.ka: ki = 100 N/A, ks = 4.1667e5 N/m)",
    ) => field!(Real, params.amb[0].actuator.force_constant),
    AMB_A_I0 = 253: real_parameter(
        "ambA.i0", Fixed, "A", ACTUATOR.bias_current, Some(0.0),
        "Bias current i0 of AMB A's actuator (> 0, < ambA.iMax)",
    ) => field!(Real, params.amb[0].actuator.bias_current),
    AMB_A_G0 = 254: real_parameter(
        "ambA.g0", Fixed, "m", ACTUATOR.air_gap, Some(0.0),
        "Nominal air gap g0 of AMB A's actuator (> the largest auxiliary clearance plus its misalignment)",
    ) => field!(Real, params.amb[0].actuator.air_gap),
    AMB_A_IMAX = 255: real_parameter(
        "ambA.iMax", Fixed, "A", ACTUATOR.max_current, Some(0.0),
        "Coil current limit iMax of AMB A's actuator (> ambA.i0): |i| <= min(i0, iMax - i0)",
    ) => field!(Real, params.amb[0].actuator.max_current),
    AMB_A_BANDWIDTH = 256: real_parameter(
        "ambA.bandwidth", Fixed, "rad/s", ACTUATOR.bandwidth, Some(0.0),
        "Current-loop bandwidth omega_a of AMB A's amplifier (> 0)",
    ) => field!(Real, params.amb[0].actuator.bandwidth),
    AMB_A_SLEW_RATE = 257: real_parameter(
        "ambA.slewRate", Fixed, "A/s", ACTUATOR.slew_rate, Some(0.0),
        "Slew limit S = Umax / L of AMB A's amplifier (> 0)",
    ) => field!(Real, params.amb[0].actuator.slew_rate),
    AMB_B_KA = 262: real_parameter(
        "ambB.ka", Fixed, "N.m2/A2", ACTUATOR.force_constant, Some(0.0),
        "Actuator constant ka of AMB B (as ambA.ka)",
    ) => field!(Real, params.amb[1].actuator.force_constant),
    AMB_B_I0 = 263: real_parameter(
        "ambB.i0", Fixed, "A", ACTUATOR.bias_current, Some(0.0),
        "Bias current i0 of AMB B's actuator (as ambA.i0)",
    ) => field!(Real, params.amb[1].actuator.bias_current),
    AMB_B_G0 = 264: real_parameter(
        "ambB.g0", Fixed, "m", ACTUATOR.air_gap, Some(0.0),
        "Nominal air gap g0 of AMB B's actuator (as ambA.g0)",
    ) => field!(Real, params.amb[1].actuator.air_gap),
    AMB_B_IMAX = 265: real_parameter(
        "ambB.iMax", Fixed, "A", ACTUATOR.max_current, Some(0.0),
        "Coil current limit iMax of AMB B's actuator (as ambA.iMax)",
    ) => field!(Real, params.amb[1].actuator.max_current),
    AMB_B_BANDWIDTH = 266: real_parameter(
        "ambB.bandwidth", Fixed, "rad/s", ACTUATOR.bandwidth, Some(0.0),
        "Current-loop bandwidth omega_a of AMB B's amplifier (> 0)",
    ) => field!(Real, params.amb[1].actuator.bandwidth),
    AMB_B_SLEW_RATE = 267: real_parameter(
        "ambB.slewRate", Fixed, "A/s", ACTUATOR.slew_rate, Some(0.0),
        "Slew limit S of AMB B's amplifier (> 0)",
    ) => field!(Real, params.amb[1].actuator.slew_rate),
    // ---- parameters
    ROTOR_M = 100: real_parameter(
        "rotor.m", Fixed, "kg", 3.36, Some(0.0),
        "Rotor mass m (Table 1 of the paper; > 0)",
    ) => field!(Real, params.mass),
    ROTOR_E = 101: real_parameter(
        "rotor.e", Fixed, "m", 2.92e-5, Some(0.0),
        "Static unbalance: the mass centre's distance e from the geometric axis (Table 1; >= 0)",
    ) => field!(Real, params.eccentricity),
    ROTOR_IP = 102: real_parameter(
        "rotor.Ip", Fixed, "kg.m2", 0.001, Some(0.0),
        "Polar moment of inertia Ip (Table 1; > 0): the gyroscopic coupling of the tilts",
    ) => field!(Real, params.polar_inertia),
    ROTOR_IT = 103: real_parameter(
        "rotor.It", Fixed, "kg.m2", 0.017, Some(0.0),
        "Transverse moment of inertia It about the mass centre (Table 1; > 0)",
    ) => field!(Real, params.transverse_inertia),
    ROTOR_CHI = 104: real_parameter(
        "rotor.chi", Fixed, "rad", 0.0, Some(0.0),
        "Couple unbalance: the angle chi between the principal and the geometric axis (>= 0)",
    ) => field!(Real, params.couple_angle),
    ROTOR_PHI_CHI = 105: real_parameter(
        "rotor.phiChi", Fixed, "rad", 0.0, None,
        "Phase phi_chi of the couple unbalance ahead of the static one",
    ) => field!(Real, params.couple_phase),
    GRAVITY = 106: real_parameter(
        "gravity", Fixed, "m/s2", 0.0, None,
        "Gravitational acceleration g in -y at the mass centre (0: off, as in the paper)",
    ) => field!(Real, params.gravity),
    AMB_A_Z = 110: real_parameter(
        "ambA.z", Fixed, "m", -0.10, None,
        "Axial station z of AMB A from the mass centre's plane",
    ) => field!(Real, params.amb[0].z),
    AMB_A_K = 111: real_parameter(
        "ambA.k", Fixed, "N/m", 1.2335e6, Some(0.0),
        "Stiffness k of AMB A's spring-damper, x and y (>= 0; half the planar amb.k)",
    ) => field!(Real, params.amb[0].stiffness),
    AMB_A_D = 112: real_parameter(
        "ambA.d", Fixed, "N.s/m", 50.0, Some(0.0),
        "Damping d of AMB A's spring-damper, x and y (>= 0; half the planar amb.d)",
    ) => field!(Real, params.amb[0].damping),
    AMB_B_Z = 113: real_parameter(
        "ambB.z", Fixed, "m", 0.10, None,
        "Axial station z of AMB B from the mass centre's plane",
    ) => field!(Real, params.amb[1].z),
    AMB_B_K = 114: real_parameter(
        "ambB.k", Fixed, "N/m", 1.2335e6, Some(0.0),
        "Stiffness k of AMB B's spring-damper, x and y (>= 0; half the planar amb.k)",
    ) => field!(Real, params.amb[1].stiffness),
    AMB_B_D = 115: real_parameter(
        "ambB.d", Fixed, "N.s/m", 50.0, Some(0.0),
        "Damping d of AMB B's spring-damper, x and y (>= 0; half the planar amb.d)",
    ) => field!(Real, params.amb[1].damping),
    BEARING_A_Z = 120: real_parameter(
        "bearingA.z", Fixed, "m", -0.12, None,
        "Axial station z of auxiliary bearing A from the mass centre's plane",
    ) => field!(Real, params.bearing[0].z),
    BEARING_A_CLEARANCE = 121: real_parameter(
        "bearingA.clearance", Fixed, "m", 3.0e-4, Some(0.0),
        "Radial clearance c of auxiliary bearing A (> 0)",
    ) => field!(Real, params.bearing[0].params.clearance),
    BEARING_A_KH = 122: real_parameter(
        "bearingA.kH", Fixed, "N/m1.5", 2.4e9, Some(0.0),
        "Hertz contact stiffness kH of bearing A (N = kH delta^1.5 (1 + 1.5 alpha delta'); > 0)",
    ) => field!(Real, params.bearing[0].params.hertz_stiffness),
    BEARING_A_KC = 123: real_parameter(
        "bearingA.kc", Fixed, "N/m", 1.0e7, Some(0.0),
        "Contact stiffness kc of bearing A under the linear law (> 0)",
    ) => field!(Real, params.bearing[0].params.linear_stiffness),
    BEARING_A_ALPHA = 124: real_parameter(
        "bearingA.alpha", Fixed, "s/m", 5.0, Some(0.0),
        "Hunt-Crossley damping coefficient alpha of bearing A (Hertz law; >= 0)",
    ) => field!(Real, params.bearing[0].params.hunt_crossley_alpha),
    BEARING_A_MU = 125: real_parameter(
        "bearingA.mu", Fixed, "1", 0.015, Some(0.0),
        "Coulomb friction coefficient mu of bearing A (>= 0)",
    ) => field!(Real, params.bearing[0].params.friction_coefficient),
    BEARING_A_R = 126: real_parameter(
        "bearingA.R", Fixed, "m", 9.7e-3, Some(0.0),
        "Journal radius R at bearing A's contact (slip velocity v_t + R Omega; >= 0)",
    ) => field!(Real, params.bearing[0].params.contact_radius),
    BEARING_A_XS = 127: real_parameter(
        "bearingA.xs", Fixed, "m", 0.0, None,
        "Misalignment of bearing A's centre, x",
    ) => field!(Real, params.bearing[0].params.misalignment[0]),
    BEARING_A_YS = 128: real_parameter(
        "bearingA.ys", Fixed, "m", 0.0, None,
        "Misalignment of bearing A's centre, y",
    ) => field!(Real, params.bearing[0].params.misalignment[1]),
    BEARING_B_Z = 130: real_parameter(
        "bearingB.z", Fixed, "m", 0.12, None,
        "Axial station z of auxiliary bearing B from the mass centre's plane",
    ) => field!(Real, params.bearing[1].z),
    BEARING_B_CLEARANCE = 131: real_parameter(
        "bearingB.clearance", Fixed, "m", 3.0e-4, Some(0.0),
        "Radial clearance c of auxiliary bearing B (> 0)",
    ) => field!(Real, params.bearing[1].params.clearance),
    BEARING_B_KH = 132: real_parameter(
        "bearingB.kH", Fixed, "N/m1.5", 2.4e9, Some(0.0),
        "Hertz contact stiffness kH of bearing B (N = kH delta^1.5 (1 + 1.5 alpha delta'); > 0)",
    ) => field!(Real, params.bearing[1].params.hertz_stiffness),
    BEARING_B_KC = 133: real_parameter(
        "bearingB.kc", Fixed, "N/m", 1.0e7, Some(0.0),
        "Contact stiffness kc of bearing B under the linear law (> 0)",
    ) => field!(Real, params.bearing[1].params.linear_stiffness),
    BEARING_B_ALPHA = 134: real_parameter(
        "bearingB.alpha", Fixed, "s/m", 5.0, Some(0.0),
        "Hunt-Crossley damping coefficient alpha of bearing B (Hertz law; >= 0)",
    ) => field!(Real, params.bearing[1].params.hunt_crossley_alpha),
    BEARING_B_MU = 135: real_parameter(
        "bearingB.mu", Fixed, "1", 0.015, Some(0.0),
        "Coulomb friction coefficient mu of bearing B (>= 0)",
    ) => field!(Real, params.bearing[1].params.friction_coefficient),
    BEARING_B_R = 136: real_parameter(
        "bearingB.R", Fixed, "m", 9.7e-3, Some(0.0),
        "Journal radius R at bearing B's contact (slip velocity v_t + R Omega; >= 0)",
    ) => field!(Real, params.bearing[1].params.contact_radius),
    BEARING_B_XS = 137: real_parameter(
        "bearingB.xs", Fixed, "m", 0.0, None,
        "Misalignment of bearing B's centre, x",
    ) => field!(Real, params.bearing[1].params.misalignment[0]),
    BEARING_B_YS = 138: real_parameter(
        "bearingB.ys", Fixed, "m", 0.0, None,
        "Misalignment of bearing B's centre, y",
    ) => field!(Real, params.bearing[1].params.misalignment[1]),
    CONTACT_LAW = 140: enum_parameter(
        "contact.law",
        type_of::<ContactLaw>(),
        ContactLaw::Hertz.code(),
        "Normal-force law of both bearings: linear = 1 (N = kc delta), hertz = 2 (Hertz with Hunt-Crossley damping)",
    ) => Access::Integer { get: |m| m.contact_law, set: |m, v| m.contact_law = v },
    CONTACT_V_SLIP = 141: real_parameter(
        "contact.vSlip", Fixed, "m/s", 1.0e-3, Some(0.0),
        "Slip speed below which both bearings' Coulomb friction ramps linearly to zero (the regularised friction; > 0)",
    ) => field!(Real, slip_regularisation),
    // ---- the bearings' mounts and races, the friction law and the drive mode (the planar
    // FMU's bearing.mount, race.*, contact.frictionModel, drive.*: docs/two-planes.md
    // sections 2 and 6), with the drive torque input and the stick-slip outputs
    DRIVE_TORQUE = 8: real_input("drive.torque", "N.m", 0.0, "Drive torque T on the rotor in torque mode (drive.mode = torque; 0 = power loss). Ignored in speed mode") => field!(Real, drive_torque),
    BEARING_A_STICKING = 38: output("bearingA.sticking", BaseType::Boolean, None, SLIP_A, "Stick-slip friction: bearing A in contact and sticking (v_s = 0, no friction heat)") => Access::BooleanOf(|m| m.sticking(A)),
    BEARING_B_STICKING = 48: output("bearingB.sticking", BaseType::Boolean, None, SLIP_B, "Stick-slip friction: bearing B in contact and sticking (v_s = 0, no friction heat)") => Access::BooleanOf(|m| m.sticking(B)),
    CONTACT_FRICTION_MODEL = 145: enum_parameter(
        "contact.frictionModel",
        type_of::<FrictionModel>(),
        FrictionModel::Regularised.code(),
        "Tangential law of both bearings: regularised = 1 (ramp of width contact.vSlip), stickSlip = 2 (sticking as a contact mode)",
    ) => Access::Integer { get: |m| m.friction_model, set: |m, v| m.friction_model = v },
    RACE_MOTION = 146: enum_parameter(
        "race.motion",
        type_of::<RaceModel>(),
        RaceModel::Fixed.code(),
        "Inner races of both bearings: fixed = 1 (stand still), rotating = 2 (spin up, states bearingA.race.omega, bearingB.race.omega)",
    ) => Access::Integer { get: |m| m.race_motion, set: |m, v| m.race_motion = v },
    DRIVE_MODE = 147: enum_parameter(
        "drive.mode",
        type_of::<DriveMode>(),
        DriveMode::Speed.code(),
        "Spin: speed = 1 (prescribed by drive.Omega), torque = 2 (state rotor.Omega, driven by drive.torque and both bearings' friction torques)",
    ) => Access::Integer { get: |m| m.drive_mode, set: |m, v| m.drive_mode = v },
    BEARING_A_MOUNT = 160: enum_parameter(
        "bearingA.mount",
        type_of::<Mount>(),
        Mount::Fixed.code(),
        "Auxiliary bearing A's mount: fixed = 1 (rigid), compliant = 2 (mass on a spring-damper, states bearingA.mount.*)",
    ) => Access::Integer { get: |m| m.mount[0], set: |m, v| m.mount[0] = v },
    BEARING_A_M = 161: real_parameter(
        "bearingA.m", Fixed, "kg", 0.069, Some(0.0),
        "Mass mb of auxiliary bearing A (compliant mount; > 0)",
    ) => field!(Real, params.bearing[0].params.bearing_mass),
    BEARING_A_K = 162: real_parameter(
        "bearingA.k", Fixed, "N/m", 1.0e7, Some(0.0),
        "Mount stiffness k2 of bearing A (compliant mount; > 0)",
    ) => field!(Real, params.bearing[0].params.mount_stiffness),
    BEARING_A_D = 163: real_parameter(
        "bearingA.d", Fixed, "N.s/m", 500.0, Some(0.0),
        "Mount damping d2 of bearing A (compliant mount; >= 0)",
    ) => field!(Real, params.bearing[0].params.mount_damping),
    BEARING_A_RACE_J = 164: real_parameter(
        "bearingA.race.J", Fixed, "kg.m2", 2.0e-6, Some(0.0),
        "Polar moment of inertia J of bearing A's inner race about the bearing centre (rotating race; > 0)",
    ) => field!(Real, params.bearing[0].params.race_inertia),
    BEARING_A_RACE_DRAG_VISCOUS = 165: real_parameter(
        "bearingA.race.dragViscous", Fixed, "N.m.s/rad", 1.0e-7, Some(0.0),
        "Viscous drag b of bearing A's race ball bearing, T_d = b omega_r + T_c sgn(omega_r) (>= 0)",
    ) => field!(Real, params.bearing[0].params.race_drag_viscous),
    BEARING_A_RACE_DRAG_COULOMB = 166: real_parameter(
        "bearingA.race.dragCoulomb", Fixed, "N.m", 5.0e-4, Some(0.0),
        "Coulomb drag T_c of bearing A's race ball bearing (sgn ramped over R_r omega_r within contact.vSlip; >= 0)",
    ) => field!(Real, params.bearing[0].params.race_drag_coulomb),
    BEARING_B_MOUNT = 170: enum_parameter(
        "bearingB.mount",
        type_of::<Mount>(),
        Mount::Fixed.code(),
        "Auxiliary bearing B's mount: fixed = 1 (rigid), compliant = 2 (mass on a spring-damper, states bearingB.mount.*)",
    ) => Access::Integer { get: |m| m.mount[1], set: |m, v| m.mount[1] = v },
    BEARING_B_M = 171: real_parameter(
        "bearingB.m", Fixed, "kg", 0.069, Some(0.0),
        "Mass mb of auxiliary bearing B (compliant mount; > 0)",
    ) => field!(Real, params.bearing[1].params.bearing_mass),
    BEARING_B_K = 172: real_parameter(
        "bearingB.k", Fixed, "N/m", 1.0e7, Some(0.0),
        "Mount stiffness k2 of bearing B (compliant mount; > 0)",
    ) => field!(Real, params.bearing[1].params.mount_stiffness),
    BEARING_B_D = 173: real_parameter(
        "bearingB.d", Fixed, "N.s/m", 500.0, Some(0.0),
        "Mount damping d2 of bearing B (compliant mount; >= 0)",
    ) => field!(Real, params.bearing[1].params.mount_damping),
    BEARING_B_RACE_J = 174: real_parameter(
        "bearingB.race.J", Fixed, "kg.m2", 2.0e-6, Some(0.0),
        "Polar moment of inertia J of bearing B's inner race about the bearing centre (rotating race; > 0)",
    ) => field!(Real, params.bearing[1].params.race_inertia),
    BEARING_B_RACE_DRAG_VISCOUS = 175: real_parameter(
        "bearingB.race.dragViscous", Fixed, "N.m.s/rad", 1.0e-7, Some(0.0),
        "Viscous drag b of bearing B's race ball bearing, T_d = b omega_r + T_c sgn(omega_r) (>= 0)",
    ) => field!(Real, params.bearing[1].params.race_drag_viscous),
    BEARING_B_RACE_DRAG_COULOMB = 176: real_parameter(
        "bearingB.race.dragCoulomb", Fixed, "N.m", 5.0e-4, Some(0.0),
        "Coulomb drag T_c of bearing B's race ball bearing (sgn ramped over R_r omega_r within contact.vSlip; >= 0)",
    ) => field!(Real, params.bearing[1].params.race_drag_coulomb),
    SOLVER_RTOL = 150: real_parameter(
        "solver.rtol", Fixed, "1", 1.0e-8, None,
        "Relative tolerance of the integrator (> 0); a tolerance given to fmi2SetupExperiment can only tighten it",
    ).with_bounds(0.0, 1.0) => field!(Real, settings.rtol),
    SOLVER_MAX_STEP = 151: real_parameter(
        "solver.maxStep", Fixed, "s", 1.0e-3, None,
        "Largest internal integrator step (> 0)",
    ).with_min(0.0) => field!(Real, settings.max_step),
    SOLVER_METHOD = 152: enum_parameter(
        "solver.method",
        type_of::<Method>(),
        Method::Dop853.code(),
        "Runge-Kutta pair: dopri5 = 1, dop853 = 2",
    ) => Access::Integer { get: |m| m.method, set: |m, v| m.method = v },
    // ---- the drop study's start and first impacts (docs/two-planes.md section 9)
    START_LEVITATED = 190: boolean_parameter(
        "rotor.startLevitated",
        false,
        "Start on the AMBs' steady orbit (static sag plus the unbalance response of the linear system at drive.Omega and rotor.theta) instead of the start values of the translation and tilt states: no levitated transient. Needs both AMBs active and the orbit inside both clearances",
    ) => field!(Boolean, start_levitated),
    BEARING_A_IMPACT_TIME = 191: output("bearingA.impactTime", BaseType::Real, Some("s"), &[], "Time of bearing A's first contact onset (located exactly); 0 before it").discrete() => Access::RealOf(|m| m.first_impact(0).map_or(0.0, |(t, _)| t)),
    BEARING_A_IMPACT_VELOCITY = 192: output("bearingA.impactVelocity", BaseType::Real, Some("m/s"), &[], "Impact velocity of bearing A's first contact onset: the penetration rate delta' there; 0 before it").discrete() => Access::RealOf(|m| m.first_impact(0).map_or(0.0, |(_, v)| v)),
    BEARING_B_IMPACT_TIME = 193: output("bearingB.impactTime", BaseType::Real, Some("s"), &[], "Time of bearing B's first contact onset (located exactly); 0 before it").discrete() => Access::RealOf(|m| m.first_impact(1).map_or(0.0, |(t, _)| t)),
    BEARING_B_IMPACT_VELOCITY = 194: output("bearingB.impactVelocity", BaseType::Real, Some("m/s"), &[], "Impact velocity of bearing B's first contact onset: the penetration rate delta' there; 0 before it").discrete() => Access::RealOf(|m| m.first_impact(1).map_or(0.0, |(_, v)| v)),
    BEARING_A_BACKWARD_TIME = 195: output("bearingA.backwardTime", BaseType::Real, Some("s"), &[], "Time bearing A has spent whirling backward so far (bearingA.backward true; its switches are located events)") => Access::RealOf(|m| m.bearing(A).backward_time),
    BEARING_B_BACKWARD_TIME = 196: output("bearingB.backwardTime", BaseType::Real, Some("s"), &[], "Time bearing B has spent whirling backward so far (bearingB.backward true; its switches are located events)") => Access::RealOf(|m| m.bearing(B).backward_time),
    // ---- states (settable before initialization)
    ROTOR_X = 200: state("rotor.x", "m", 3e-4, "Geometric axis at the mass centre's plane, x").with_dependencies(&[vr::ROTOR_X]) => Access::Real { get: |m| m.state()[state::X], set: |m, v| m.start[state::X] = v },
    ROTOR_Y = 201: state("rotor.y", "m", 3e-4, "Geometric axis at the mass centre's plane, y").with_dependencies(&[vr::ROTOR_Y]) => Access::Real { get: |m| m.state()[state::Y], set: |m, v| m.start[state::Y] = v },
    ROTOR_VX = 202: state("rotor.vx", "m/s", 0.26, "Velocity of the axis at the mass centre's plane, x").with_dependencies(&[vr::ROTOR_VX]) => Access::Real { get: |m| m.state()[state::VX], set: |m, v| m.start[state::VX] = v },
    ROTOR_VY = 203: state("rotor.vy", "m/s", 0.26, "Velocity of the axis at the mass centre's plane, y").with_dependencies(&[vr::ROTOR_VY]) => Access::Real { get: |m| m.state()[state::VY], set: |m, v| m.start[state::VY] = v },
    ROTOR_BETA_X = 204: state("rotor.betaX", "rad", 2.5e-3, "Tilt beta_x about the x axis").with_dependencies(&[vr::ROTOR_BETA_X]) => Access::Real { get: |m| m.state()[state::BETA_X], set: |m, v| m.start[state::BETA_X] = v },
    ROTOR_BETA_Y = 205: state("rotor.betaY", "rad", 2.5e-3, "Tilt beta_y about the y axis").with_dependencies(&[vr::ROTOR_BETA_Y]) => Access::Real { get: |m| m.state()[state::BETA_Y], set: |m, v| m.start[state::BETA_Y] = v },
    ROTOR_W_X = 206: state("rotor.wX", "rad/s", 2.1, "Tilt rate omega_x = d(beta_x)/dt").with_dependencies(&[vr::ROTOR_W_X]) => Access::Real { get: |m| m.state()[state::W_X], set: |m, v| m.start[state::W_X] = v },
    ROTOR_W_Y = 207: state("rotor.wY", "rad/s", 2.1, "Tilt rate omega_y = d(beta_y)/dt").with_dependencies(&[vr::ROTOR_W_Y]) => Access::Real { get: |m| m.state()[state::W_Y], set: |m, v| m.start[state::W_Y] = v },
    ROTOR_THETA = 208: state("rotor.theta", "rad", 1.0, "Unbalance phase theta, d(theta)/dt = Omega").with_dependencies(&[vr::ROTOR_THETA]) => Access::Real { get: |m| m.state()[state::THETA], set: |m, v| m.start[state::THETA] = v },
    BEARING_A_MOUNT_X = 209: state("bearingA.mount.x", "m", 3e-4, "Displacement x of bearing A's centre from its misaligned seat (compliant mount; 0 for a fixed mount)").with_dependencies(&[vr::BEARING_A_MOUNT_X]) => Access::Real { get: |m| m.state()[state::BEARING_STATES[0].xb], set: |m, v| m.start[state::BEARING_STATES[0].xb] = v },
    BEARING_A_MOUNT_Y = 210: state("bearingA.mount.y", "m", 3e-4, "Displacement y of bearing A's centre from its misaligned seat (compliant mount; 0 for a fixed mount)").with_dependencies(&[vr::BEARING_A_MOUNT_Y]) => Access::Real { get: |m| m.state()[state::BEARING_STATES[0].yb], set: |m, v| m.start[state::BEARING_STATES[0].yb] = v },
    BEARING_A_MOUNT_VX = 211: state("bearingA.mount.vx", "m/s", 0.26, "Velocity x of bearing A's centre (compliant mount; 0 for a fixed mount)").with_dependencies(&[vr::BEARING_A_MOUNT_VX]) => Access::Real { get: |m| m.state()[state::BEARING_STATES[0].vxb], set: |m, v| m.start[state::BEARING_STATES[0].vxb] = v },
    BEARING_A_MOUNT_VY = 212: state("bearingA.mount.vy", "m/s", 0.26, "Velocity y of bearing A's centre (compliant mount; 0 for a fixed mount)").with_dependencies(&[vr::BEARING_A_MOUNT_VY]) => Access::Real { get: |m| m.state()[state::BEARING_STATES[0].vyb], set: |m, v| m.start[state::BEARING_STATES[0].vyb] = v },
    BEARING_A_RACE_OMEGA = 213: state("bearingA.race.omega", "rad/s", 857.0, "Spin omega_r of bearing A's inner race (rotating race; 0 for a fixed race)").with_dependencies(&[vr::BEARING_A_RACE_OMEGA]) => Access::Real { get: |m| m.state()[state::BEARING_STATES[0].omega_r], set: |m, v| m.start[state::BEARING_STATES[0].omega_r] = v },
    BEARING_B_MOUNT_X = 214: state("bearingB.mount.x", "m", 3e-4, "Displacement x of bearing B's centre from its misaligned seat (compliant mount; 0 for a fixed mount)").with_dependencies(&[vr::BEARING_B_MOUNT_X]) => Access::Real { get: |m| m.state()[state::BEARING_STATES[1].xb], set: |m, v| m.start[state::BEARING_STATES[1].xb] = v },
    BEARING_B_MOUNT_Y = 215: state("bearingB.mount.y", "m", 3e-4, "Displacement y of bearing B's centre from its misaligned seat (compliant mount; 0 for a fixed mount)").with_dependencies(&[vr::BEARING_B_MOUNT_Y]) => Access::Real { get: |m| m.state()[state::BEARING_STATES[1].yb], set: |m, v| m.start[state::BEARING_STATES[1].yb] = v },
    BEARING_B_MOUNT_VX = 216: state("bearingB.mount.vx", "m/s", 0.26, "Velocity x of bearing B's centre (compliant mount; 0 for a fixed mount)").with_dependencies(&[vr::BEARING_B_MOUNT_VX]) => Access::Real { get: |m| m.state()[state::BEARING_STATES[1].vxb], set: |m, v| m.start[state::BEARING_STATES[1].vxb] = v },
    BEARING_B_MOUNT_VY = 217: state("bearingB.mount.vy", "m/s", 0.26, "Velocity y of bearing B's centre (compliant mount; 0 for a fixed mount)").with_dependencies(&[vr::BEARING_B_MOUNT_VY]) => Access::Real { get: |m| m.state()[state::BEARING_STATES[1].vyb], set: |m, v| m.start[state::BEARING_STATES[1].vyb] = v },
    BEARING_B_RACE_OMEGA = 218: state("bearingB.race.omega", "rad/s", 857.0, "Spin omega_r of bearing B's inner race (rotating race; 0 for a fixed race)").with_dependencies(&[vr::BEARING_B_RACE_OMEGA]) => Access::Real { get: |m| m.state()[state::BEARING_STATES[1].omega_r], set: |m, v| m.start[state::BEARING_STATES[1].omega_r] = v },
    ROTOR_OMEGA = 219: state("rotor.Omega", "rad/s", 857.0, "Spin speed Omega: a state in torque mode (drive.mode = torque); not used in speed mode, where drive.Omega is the spin").with_dependencies(&[vr::ROTOR_OMEGA]) => Access::Real { get: |m| m.state()[state::OMEGA], set: |m, v| m.start[state::OMEGA] = v },
    AMB_A_CURRENT_X = 220: state("ambA.currentX", "A", 1.0, "Control current i of AMB A's actuator, x (amb.actuator = currents; 0 with the spring-damper)").with_dependencies(&[vr::AMB_A_CURRENT_X]) => Access::Real { get: |m| m.state()[state::CURRENTS[0][0]], set: |m, v| m.start[state::CURRENTS[0][0]] = v },
    AMB_A_CURRENT_Y = 221: state("ambA.currentY", "A", 1.0, "Control current i of AMB A's actuator, y (as ambA.currentX)").with_dependencies(&[vr::AMB_A_CURRENT_Y]) => Access::Real { get: |m| m.state()[state::CURRENTS[0][1]], set: |m, v| m.start[state::CURRENTS[0][1]] = v },
    AMB_B_CURRENT_X = 222: state("ambB.currentX", "A", 1.0, "Control current i of AMB B's actuator, x (as ambA.currentX)").with_dependencies(&[vr::AMB_B_CURRENT_X]) => Access::Real { get: |m| m.state()[state::CURRENTS[1][0]], set: |m, v| m.start[state::CURRENTS[1][0]] = v },
    AMB_B_CURRENT_Y = 223: state("ambB.currentY", "A", 1.0, "Control current i of AMB B's actuator, y (as ambA.currentX)").with_dependencies(&[vr::AMB_B_CURRENT_Y]) => Access::Real { get: |m| m.state()[state::CURRENTS[1][1]], set: |m, v| m.start[state::CURRENTS[1][1]] = v },
    // ---- Model Exchange: the state derivatives (the right-hand side at the current point, in
    // the current mode), the physics states in state order, then the energies in the order of
    // the quadratures (docs/two-planes.md section 8)
    DER_ROTOR_X = 300: derivative("der(rotor.x)", "m/s", "Time derivative of rotor.x") => Access::RealOf(|m| m.derivative(state::X)),
    DER_ROTOR_Y = 301: derivative("der(rotor.y)", "m/s", "Time derivative of rotor.y") => Access::RealOf(|m| m.derivative(state::Y)),
    DER_ROTOR_VX = 302: derivative("der(rotor.vx)", "m/s2", "Time derivative of rotor.vx") => Access::RealOf(|m| m.derivative(state::VX)),
    DER_ROTOR_VY = 303: derivative("der(rotor.vy)", "m/s2", "Time derivative of rotor.vy") => Access::RealOf(|m| m.derivative(state::VY)),
    DER_ROTOR_BETA_X = 304: derivative("der(rotor.betaX)", "rad/s", "Time derivative of rotor.betaX") => Access::RealOf(|m| m.derivative(state::BETA_X)),
    DER_ROTOR_BETA_Y = 305: derivative("der(rotor.betaY)", "rad/s", "Time derivative of rotor.betaY") => Access::RealOf(|m| m.derivative(state::BETA_Y)),
    DER_ROTOR_W_X = 306: derivative("der(rotor.wX)", "rad/s2", "Time derivative of rotor.wX") => Access::RealOf(|m| m.derivative(state::W_X)),
    DER_ROTOR_W_Y = 307: derivative("der(rotor.wY)", "rad/s2", "Time derivative of rotor.wY") => Access::RealOf(|m| m.derivative(state::W_Y)),
    DER_ROTOR_THETA = 308: derivative("der(rotor.theta)", "rad/s", "Time derivative of rotor.theta") => Access::RealOf(|m| m.derivative(state::THETA)),
    DER_BEARING_A_MOUNT_X = 309: derivative("der(bearingA.mount.x)", "m/s", "Time derivative of bearingA.mount.x") => Access::RealOf(|m| m.derivative(state::BEARING_STATES[0].xb)),
    DER_BEARING_A_MOUNT_Y = 310: derivative("der(bearingA.mount.y)", "m/s", "Time derivative of bearingA.mount.y") => Access::RealOf(|m| m.derivative(state::BEARING_STATES[0].yb)),
    DER_BEARING_A_MOUNT_VX = 311: derivative("der(bearingA.mount.vx)", "m/s2", "Time derivative of bearingA.mount.vx") => Access::RealOf(|m| m.derivative(state::BEARING_STATES[0].vxb)),
    DER_BEARING_A_MOUNT_VY = 312: derivative("der(bearingA.mount.vy)", "m/s2", "Time derivative of bearingA.mount.vy") => Access::RealOf(|m| m.derivative(state::BEARING_STATES[0].vyb)),
    DER_BEARING_A_RACE_OMEGA = 313: derivative("der(bearingA.race.omega)", "rad/s2", "Time derivative of bearingA.race.omega") => Access::RealOf(|m| m.derivative(state::BEARING_STATES[0].omega_r)),
    DER_BEARING_B_MOUNT_X = 314: derivative("der(bearingB.mount.x)", "m/s", "Time derivative of bearingB.mount.x") => Access::RealOf(|m| m.derivative(state::BEARING_STATES[1].xb)),
    DER_BEARING_B_MOUNT_Y = 315: derivative("der(bearingB.mount.y)", "m/s", "Time derivative of bearingB.mount.y") => Access::RealOf(|m| m.derivative(state::BEARING_STATES[1].yb)),
    DER_BEARING_B_MOUNT_VX = 316: derivative("der(bearingB.mount.vx)", "m/s2", "Time derivative of bearingB.mount.vx") => Access::RealOf(|m| m.derivative(state::BEARING_STATES[1].vxb)),
    DER_BEARING_B_MOUNT_VY = 317: derivative("der(bearingB.mount.vy)", "m/s2", "Time derivative of bearingB.mount.vy") => Access::RealOf(|m| m.derivative(state::BEARING_STATES[1].vyb)),
    DER_BEARING_B_RACE_OMEGA = 318: derivative("der(bearingB.race.omega)", "rad/s2", "Time derivative of bearingB.race.omega") => Access::RealOf(|m| m.derivative(state::BEARING_STATES[1].omega_r)),
    DER_ROTOR_OMEGA = 319: derivative("der(rotor.Omega)", "rad/s2", "Time derivative of rotor.Omega") => Access::RealOf(|m| m.derivative(state::OMEGA)),
    DER_AMB_A_CURRENT_X = 331: derivative("der(ambA.currentX)", "A/s", "Time derivative of ambA.currentX") => Access::RealOf(|m| m.derivative(state::CURRENTS[0][0])),
    DER_AMB_A_CURRENT_Y = 332: derivative("der(ambA.currentY)", "A/s", "Time derivative of ambA.currentY") => Access::RealOf(|m| m.derivative(state::CURRENTS[0][1])),
    DER_AMB_B_CURRENT_X = 333: derivative("der(ambB.currentX)", "A/s", "Time derivative of ambB.currentX") => Access::RealOf(|m| m.derivative(state::CURRENTS[1][0])),
    DER_AMB_B_CURRENT_Y = 334: derivative("der(ambB.currentY)", "A/s", "Time derivative of ambB.currentY") => Access::RealOf(|m| m.derivative(state::CURRENTS[1][1])),
    DER_BEARING_A_ENERGY_FRICTION = 320: derivative("der(bearingA.energy.friction)", "W", "Time derivative of bearingA.energy.friction (its dissipation rate)") => Access::RealOf(|m| m.derivative(FIRST_ENERGY + quadrature::FRICTION_HEAT + A)),
    DER_BEARING_B_ENERGY_FRICTION = 321: derivative("der(bearingB.energy.friction)", "W", "Time derivative of bearingB.energy.friction (its dissipation rate)") => Access::RealOf(|m| m.derivative(FIRST_ENERGY + quadrature::FRICTION_HEAT + B)),
    DER_BEARING_A_ENERGY_CONTACT_DAMPING = 322: derivative("der(bearingA.energy.contactDamping)", "W", "Time derivative of bearingA.energy.contactDamping (its dissipation rate)") => Access::RealOf(|m| m.derivative(FIRST_ENERGY + quadrature::CONTACT_DAMPING + A)),
    DER_BEARING_B_ENERGY_CONTACT_DAMPING = 323: derivative("der(bearingB.energy.contactDamping)", "W", "Time derivative of bearingB.energy.contactDamping (its dissipation rate)") => Access::RealOf(|m| m.derivative(FIRST_ENERGY + quadrature::CONTACT_DAMPING + B)),
    DER_BEARING_A_ENERGY_MOUNT_DAMPING = 324: derivative("der(bearingA.energy.mountDamping)", "W", "Time derivative of bearingA.energy.mountDamping (its dissipation or power)") => Access::RealOf(|m| m.derivative(FIRST_ENERGY + quadrature::MOUNT_DAMPING + A)),
    DER_BEARING_B_ENERGY_MOUNT_DAMPING = 325: derivative("der(bearingB.energy.mountDamping)", "W", "Time derivative of bearingB.energy.mountDamping (its dissipation or power)") => Access::RealOf(|m| m.derivative(FIRST_ENERGY + quadrature::MOUNT_DAMPING + B)),
    DER_BEARING_A_ENERGY_RACE_DRAG = 326: derivative("der(bearingA.energy.raceDrag)", "W", "Time derivative of bearingA.energy.raceDrag (its dissipation or power)") => Access::RealOf(|m| m.derivative(FIRST_ENERGY + quadrature::RACE_DRAG + A)),
    DER_BEARING_B_ENERGY_RACE_DRAG = 327: derivative("der(bearingB.energy.raceDrag)", "W", "Time derivative of bearingB.energy.raceDrag (its dissipation or power)") => Access::RealOf(|m| m.derivative(FIRST_ENERGY + quadrature::RACE_DRAG + B)),
    DER_ENERGY_AMB_DAMPING = 328: derivative("der(energy.ambDamping)", "W", "Time derivative of energy.ambDamping (its dissipation or power)") => Access::RealOf(|m| m.derivative(FIRST_ENERGY + quadrature::AMB_DAMPING)),
    DER_ENERGY_AMB_INPUT = 329: derivative("der(energy.ambInput)", "W", "Time derivative of energy.ambInput (its dissipation or power)") => Access::RealOf(|m| m.derivative(FIRST_ENERGY + quadrature::EXTERNAL_WORK)),
    DER_ENERGY_DRIVE = 330: derivative("der(energy.drive)", "W", "Time derivative of energy.drive (its dissipation or power)") => Access::RealOf(|m| m.derivative(FIRST_ENERGY + quadrature::DRIVE_WORK)),
}

/// Number of Model Exchange states: one per `der(x)` row.
pub const ME_STATE_COUNT: usize = count_derivatives(VARIABLES);

/// The continuous states of Model Exchange in the order of fmi2GetContinuousStates: the
/// `der(x)` rows in table order, each paired with its row `x` (the physics state vector, then
/// the energies that Co-Simulation integrates as quadratures).
pub const CONTINUOUS_STATES: &[ContinuousState] = &continuous_states::<ME_STATE_COUNT>(VARIABLES);

/// The event indicators in the order of `fmi2GetEventIndicators` (the order of the event
/// functions, `crate::contacts::event`): per bearing, the raw functions whose signs the
/// mode-signed event functions follow, continuous across the mode switch as RotorAuxBearing's.
pub const EVENT_INDICATORS: &[fmi3::EventIndicator] = &[
    fmi3::EventIndicator {
        name: "eventIndicator.bearingA.gap",
        description: "delta_A / c_A, bearing A's signed penetration over its clearance: the rotor touches bearing A while it is > 0 (onset and loss at its roots)",
    },
    fmi3::EventIndicator {
        name: "eventIndicator.bearingB.gap",
        description: "delta_B / c_B, as eventIndicator.bearingA.gap for bearing B",
    },
    fmi3::EventIndicator {
        name: "eventIndicator.bearingA.huntCrossley",
        description: "1 + 1.5 alpha delta_A', the Hunt-Crossley factor, while bearing A is in Hertz contact (its normal force is clamped to 0 while it is < 0); +1 otherwise",
    },
    fmi3::EventIndicator {
        name: "eventIndicator.bearingB.huntCrossley",
        description: "as eventIndicator.bearingA.huntCrossley for bearing B",
    },
    fmi3::EventIndicator {
        name: "eventIndicator.bearingA.slip",
        description: "Stick-slip law, bearing A slipping: its slip velocity signed by the slip direction (it sticks at the root); +1 otherwise",
    },
    fmi3::EventIndicator {
        name: "eventIndicator.bearingB.slip",
        description: "as eventIndicator.bearingA.slip for bearing B",
    },
    fmi3::EventIndicator {
        name: "eventIndicator.bearingA.stick",
        description: "Stick-slip law, bearing A sticking: mu N_A - |f_A|, the margin of its sticking force (it slips at the root); +1 otherwise",
    },
    fmi3::EventIndicator {
        name: "eventIndicator.bearingB.stick",
        description: "as eventIndicator.bearingA.stick for bearing B",
    },
    fmi3::EventIndicator {
        name: "eventIndicator.bearingA.whirl",
        description: "bearingA.whirlRatio + 0.01 while bearing A is in contact, +1 otherwise: bearingA.backward changes at its sign changes",
    },
    fmi3::EventIndicator {
        name: "eventIndicator.bearingB.whirl",
        description: "as eventIndicator.bearingA.whirl for bearing B",
    },
    fmi3::EventIndicator {
        name: "eventIndicator.ambA.x.command",
        description: "amb.actuator = currents: i_lim - |ambA.ix|, AMB A's x command against the current limit (clamped while negative; the clamp switches at its roots); +1 otherwise",
    },
    fmi3::EventIndicator {
        name: "eventIndicator.ambA.x.slew",
        description: "amb.actuator = currents: S - |omega_a (clamp(ambA.ix, +-i_lim) - ambA.currentX)|, the demanded current rate against the slew limit (slewing while negative); +1 otherwise",
    },
    fmi3::EventIndicator {
        name: "eventIndicator.ambA.y.command",
        description: "as eventIndicator.ambA.x.command for AMB A, y",
    },
    fmi3::EventIndicator {
        name: "eventIndicator.ambA.y.slew",
        description: "as eventIndicator.ambA.x.slew for AMB A, y",
    },
    fmi3::EventIndicator {
        name: "eventIndicator.ambB.x.command",
        description: "as eventIndicator.ambA.x.command for AMB B, x",
    },
    fmi3::EventIndicator {
        name: "eventIndicator.ambB.x.slew",
        description: "as eventIndicator.ambA.x.slew for AMB B, x",
    },
    fmi3::EventIndicator {
        name: "eventIndicator.ambB.y.command",
        description: "as eventIndicator.ambA.x.command for AMB B, y",
    },
    fmi3::EventIndicator {
        name: "eventIndicator.ambB.y.slew",
        description: "as eventIndicator.ambA.x.slew for AMB B, y",
    },
];

/// `numberOfEventIndicators`: [`EVENT_INDICATORS`].
pub const NUMBER_OF_EVENT_INDICATORS: u32 = EVENT_INDICATORS.len() as u32;

// One indicator per event function, one Model Exchange state per physics state and quadrature.
const _: () = assert!(EVENT_INDICATORS.len() == event::COUNT);
const _: () = assert!(ME_STATE_COUNT == FIRST_ENERGY + quadrature::COUNT);

declare_interface!();

/// Everything of the description besides the tables.
pub const fn model_info() -> ModelInfo {
    // From the centre with the AMBs on and gravity off: the unbalance orbit; 0.2 s.
    let base = ModelInfo::project(
        "RotorTwoBearings",
        "Rigid rotor in two bearing planes (tilt, gyroscopic coupling, static and couple unbalance) on two AMBs, dropping into its two auxiliary bearings (fixed or compliant mounts, fixed or rotating races, regularised or stick-slip friction), prescribed spin speed or drive torque; Co-Simulation (with FMI 3.0 event mode and early return) and Model Exchange",
        "RotorTwoBearings (model_description crate)",
        DefaultExperiment::new(0.0, 0.2, 1e-4, 1e-8),
        REAL_TYPES,
    );
    ModelInfo {
        co_simulation: Some(CoSimulationCapabilities {
            can_interpolate_inputs: true,
            max_output_derivative_order: 1,
            ..CoSimulationCapabilities::BASE
        }),
        model_exchange: Some(ModelExchangeCapabilities::BASE),
        number_of_event_indicators: NUMBER_OF_EVENT_INDICATORS,
        event_indicators: EVENT_INDICATORS,
        continuous_states: CONTINUOUS_STATES,
        ..base
    }
}

#[cfg(test)]
mod tests;
