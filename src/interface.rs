//! The RotorAuxBearing interface: the one variable table from which the FMI get/set dispatch,
//! both modelDescription.xml files, the GUID, the documentation page, the parameters'
//! defaults, bounds and FMU-state layout, and the name tests are derived (docs/interface.md is
//! its rendering).
//!
//! Each row is `NAME = value reference: variable => accessor`: the constant [`vr`]`::NAME`,
//! the variable with its start value, bounds and description, and the accessor
//! ([`crate::adapter::binding::Binding`]) where the adapter reads and writes it, so a new
//! variable is this one edit (docs/architecture.md, "Adding a variable"). The enumeration
//! types are declared once each, with their Rust enums ([`crate::model::ContactLaw`], …).

use model_description::builders::*;
use model_description::*;

use crate::adapter::binding::{self, Binding, Min::Exclusive, Min::Inclusive};
use crate::model::actuator::{self, AmbModel, ForceLaw};
use crate::model::system::state;
use crate::model::{ContactLaw, DriveMode, FrictionModel, Mount, Parameters, RaceModel};
use crate::solver::Method;

/// The FMU's enumeration types, in the order of the XML's TypeDefinitions; each is declared
/// with its Rust enum ([`model_description::enumeration!`]).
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

/// The index in [`ENUMERATIONS`] of `E`'s type (an enumeration row's base type).
const fn type_of<E: Enumerated>() -> usize {
    enumeration_index(ENUMERATIONS, E::ENUMERATION.name)
}

/// `codes!(module: Enum { NAME = Variant, … })`: a module of the enumeration's codes by name.
macro_rules! codes {
    ($($module:ident: $ty:ident { $($name:ident = $variant:ident),+ })+) => {$(
        #[doc = concat!("The codes of [`", stringify!($ty), "`] by name.")]
        pub mod $module {
            $(pub const $name: i32 = super::$ty::$variant.code();)+
        }
    )+};
}

// The enumeration codes by name, for the tests of the FMU crates: derived from the
// enumerations' one declaration, not a second list of codes.
codes! {
    contact_law: ContactLaw { LINEAR = PiecewiseLinear, HERTZ = Hertz }
    bearing_mount: Mount { FIXED = Fixed, COMPLIANT = Compliant }
    race_model: RaceModel { FIXED = Fixed, ROTATING = Rotating }
    friction_model: FrictionModel { REGULARISED = Regularised, STICK_SLIP = StickSlip }
    solver_method: Method { DOPRI5 = Dopri5, DOP853 = Dop853 }
    drive_mode: DriveMode { SPEED = Speed, TORQUE = Torque }
    amb_actuator: AmbModel { SPRING_DAMPER = SpringDamper, CURRENTS = Currents }
    amb_force_law: ForceLaw { NONLINEAR = Nonlinear, LINEARISED = Linearised }
}

pub const UNITS: &[Unit] = rotor_units![
    si_units::unit("W", si(1, 2, -3, 0)),
    si_units::NEWTON_METRE,
    si_units::NEWTON_METRE_SECOND_PER_RADIAN,
    si_units::unit("rad/s2", si(0, 0, -2, 1)),
    si_units::AMPERE,
    si_units::AMPERE_PER_SECOND,
    si_units::ACTUATOR_CONSTANT,
];

pub const REAL_TYPES: &[RealType] = rotor_real_types![];

/// Start values of the table by name, for code that wants one. The clearance, the AMB
/// stiffness and the rotor mass are the one place of their literal (their rows use these):
/// the states' nominals are scaled by them, and a row cannot read another row of the table it
/// is part of. The others are read from their rows.
pub mod defaults {
    use super::{start_of, vr, VARIABLES};

    pub const ROTOR_M: f64 = 3.36;
    pub const AMB_K: f64 = 2.467e6;
    pub const CLEARANCE: f64 = 3.0e-4;

    pub const DRIVE_OMEGA: f64 = start_of(VARIABLES, vr::DRIVE_OMEGA);
    /// The start value of rotor.Omega, the initial spin in torque mode.
    pub const ROTOR_OMEGA: f64 = start_of(VARIABLES, vr::ROTOR_OMEGA);
    pub const ROTOR_R: f64 = start_of(VARIABLES, vr::ROTOR_R);
    pub const CONTACT_V_SLIP: f64 = start_of(VARIABLES, vr::CONTACT_V_SLIP);
    pub const SOLVER_RTOL: f64 = start_of(VARIABLES, vr::SOLVER_RTOL);
    pub const SOLVER_MAX_STEP: f64 = start_of(VARIABLES, vr::SOLVER_MAX_STEP);
}

/// The nominal of a continuous state of unit `unit`, from the clearance c, the AMB stiffness
/// k1 and the rotor mass m: c for positions, c ω_n (ω_n = √(k1/m)) for velocities, 1 for
/// angles, ω_n for spins, ½ k1 c² for energies, 1 A for currents. The one source of the XML `nominal`
/// attributes (at the defaults), of `fmi2GetNominalsOfContinuousStates` and of the
/// Co-Simulation integrator's error scales (at the parameters in use).
pub const fn nominal(unit: &str, clearance: f64, amb_stiffness: f64, mass: f64) -> f64 {
    let c = clearance;
    let wn = const_sqrt(amb_stiffness / mass);
    if str_eq(unit, "m") {
        c
    } else if str_eq(unit, "m/s") {
        c * wn
    } else if str_eq(unit, "rad") {
        1.0
    } else if str_eq(unit, "rad/s") {
        wn
    } else if str_eq(unit, "J") {
        0.5 * amb_stiffness * c * c
    } else if str_eq(unit, "A") {
        1.0
    } else {
        panic!("no nominal scale for this unit")
    }
}

/// [`nominal`] at the default parameters (what modelDescription.xml states).
const fn default_nominal(unit: &str) -> f64 {
    nominal(
        unit,
        defaults::CLEARANCE,
        defaults::AMB_K,
        defaults::ROTOR_M,
    )
}

/// A continuous state ([`state`]) with its nominal at the defaults ([`default_nominal`]).
const fn scaled_state(
    name: &'static str,
    unit: &'static str,
    description: &'static str,
) -> Variable {
    state(name, unit, default_nominal(unit), description)
}

/// The nominals of the Model Exchange states in their order ([`CONTINUOUS_STATES`]): each
/// state's [`nominal`] by its unit.
pub const fn state_nominals(
    clearance: f64,
    amb_stiffness: f64,
    mass: f64,
) -> [f64; ME_STATE_COUNT] {
    let mut nominals = [0.0; ME_STATE_COUNT];
    let mut i = 0;
    while i < ME_STATE_COUNT {
        let unit = match row(VARIABLES, CONTINUOUS_STATES[i].state).unit {
            Some(unit) => unit,
            None => panic!("a continuous state has no unit"),
        };
        nominals[i] = nominal(unit, clearance, amb_stiffness, mass);
        i += 1;
    }
    nominals
}

/// √x for x > 0 and finite, usable in a constant (f64::sqrt is not a const fn): Newton's
/// iteration from a power of two near the root, until it stops decreasing (it then sits on the
/// root to within one unit in the last place).
const fn const_sqrt(x: f64) -> f64 {
    if !(x > 0.0 && x < f64::INFINITY) {
        return f64::NAN;
    }
    // 2^(e/2) for x = m 2^e: the exponent field halved.
    let exponent = ((x.to_bits() >> 52) & 0x7ff) as i64 - 1023;
    let mut r = f64::from_bits((((exponent / 2 + 1) + 1023) as u64) << 52);
    loop {
        let next = 0.5 * (r + x / r);
        if next >= r {
            return r;
        }
        r = next;
    }
}

use BaseType::{Boolean, Integer, Real};
use Variability::{Fixed, Tunable};

/// The spin Ω: the input drive.Omega in speed mode, the state rotor.Omega in torque mode.
const OMEGA: &[u32] = &[vr::DRIVE_OMEGA, vr::ROTOR_OMEGA];

// The continuous states the outputs are computed from (Model Exchange's knowns besides the
// inputs and time). The contact kinematics (δ, δ', v_t, ψ') use the positions and velocities
// of rotor and bearing, not θ.
const POSITIONS: &[u32] = &[vr::ROTOR_X, vr::ROTOR_Y, vr::BEARING_X, vr::BEARING_Y];
/// Ω and the kinematic states: the slip velocity and the whirl ratio need both.
const KINEMATICS_AND_OMEGA: &[u32] = &[
    vr::DRIVE_OMEGA,
    vr::ROTOR_OMEGA,
    vr::ROTOR_X,
    vr::ROTOR_Y,
    vr::ROTOR_VX,
    vr::ROTOR_VY,
    vr::BEARING_X,
    vr::BEARING_Y,
    vr::BEARING_VX,
    vr::BEARING_VY,
];
/// The kinematic states alone.
const KINEMATICS: &[u32] = KINEMATICS_AND_OMEGA.split_at(2).1;
/// What the slip speed v_s = v_t + R Omega - R_r omega_r depends on, and with it the friction.
const SLIP: &[u32] = &[
    vr::DRIVE_OMEGA,
    vr::ROTOR_OMEGA,
    vr::ROTOR_X,
    vr::ROTOR_Y,
    vr::ROTOR_VX,
    vr::ROTOR_VY,
    vr::BEARING_X,
    vr::BEARING_Y,
    vr::BEARING_VX,
    vr::BEARING_VY,
    vr::RACE_OMEGA,
];
/// What the energy E depends on: Ω, amb.active (the AMB spring's energy counts while it is on)
/// and every mechanical state.
const ENERGY: &[u32] = &[
    vr::DRIVE_OMEGA,
    vr::AMB_ACTIVE,
    vr::ROTOR_X,
    vr::ROTOR_Y,
    vr::ROTOR_VX,
    vr::ROTOR_VY,
    vr::ROTOR_THETA,
    vr::BEARING_X,
    vr::BEARING_Y,
    vr::BEARING_VX,
    vr::BEARING_VY,
    vr::RACE_OMEGA,
    vr::ROTOR_OMEGA,
];
/// The balance's residual: E and the seven energies of Model Exchange.
const ENERGY_AND_WORKS: &[u32] = &[
    vr::DRIVE_OMEGA,
    vr::AMB_ACTIVE,
    vr::ROTOR_X,
    vr::ROTOR_Y,
    vr::ROTOR_VX,
    vr::ROTOR_VY,
    vr::ROTOR_THETA,
    vr::BEARING_X,
    vr::BEARING_Y,
    vr::BEARING_VX,
    vr::BEARING_VY,
    vr::RACE_OMEGA,
    vr::ROTOR_OMEGA,
    vr::ENERGY_FRICTION,
    vr::ENERGY_CONTACT_DAMPING,
    vr::ENERGY_RACE_DRAG,
    vr::ENERGY_DRIVE,
    vr::ENERGY_AMB_INPUT,
    vr::ENERGY_AMB_DAMPING,
    vr::ENERGY_MOUNT_DAMPING,
];

model_description::variable_table! {
    accessors: Binding;
    // ---- inputs
    AMB_FX = 1: real_input(
        "amb.Fx",
        "N",
        0.0,
        "External AMB force on the rotor, x (a controller's command); added to the internal spring-damper force",
    ) => Binding::Input(|u| &mut u.amb_force[0]),
    AMB_FY = 2: real_input(
        "amb.Fy",
        "N",
        0.0,
        "External AMB force on the rotor, y (a controller's command); added to the internal spring-damper force",
    ) => Binding::Input(|u| &mut u.amb_force[1]),
    AMB_ACTIVE = 3: boolean_input("amb.active", true, "Internal AMB spring-damper on (false = AMB failure: only amb.Fx, amb.Fy act)") => Binding::Switch(|u| &mut u.amb_active),
    DRIVE_OMEGA = 4: real_input(
        "drive.Omega",
        "rad/s",
        857.0,
        "Drive (spin) speed Omega in speed mode (drive.mode = speed); its phase rotor.theta is integrated and dOmega/dt enters the unbalance force. Ignored in torque mode",
    ) => Binding::Input(|u| &mut u.drive_speed),
    DRIVE_TORQUE = 5: real_input(
        "drive.torque",
        "N.m",
        0.0,
        "Drive torque T on the rotor in torque mode (drive.mode = torque; 0 = power loss). Ignored in speed mode",
    ) => Binding::Input(|u| &mut u.drive_torque),
    AMB_IX = 6: real_input(
        "amb.ix",
        "A",
        0.0,
        "Control current command i_ref of the AMB's x axis (amb.actuator = currents; a controller's output): the current loop follows it within the coil and slew limits. Ignored by the spring-damper",
    ) => Binding::Input(|u| &mut u.amb_current[0]),
    AMB_IY = 7: real_input(
        "amb.iy",
        "A",
        0.0,
        "Control current command i_ref of the AMB's y axis (amb.actuator = currents). Ignored by the spring-damper",
    ) => Binding::Input(|u| &mut u.amb_current[1]),
    // ---- parameters
    ROTOR_M = 100: real_parameter(
        "rotor.m",
        Fixed,
        "kg",
        defaults::ROTOR_M,
        Some(0.0),
        "Rotor mass m (must be > 0)",
    ) => Binding::Parameter(|p| &mut p.mass, Exclusive),
    ROTOR_E = 101: real_parameter(
        "rotor.e",
        Fixed,
        "m",
        2.92e-5,
        Some(0.0),
        "Unbalance eccentricity e",
    ) => Binding::Parameter(|p| &mut p.eccentricity, Inclusive),
    ROTOR_R = 102: real_parameter(
        "rotor.R",
        Fixed,
        "m",
        9.7e-3,
        Some(0.0),
        "Rotor radius R at the contact (slip velocity v_t + R Omega)",
    ) => Binding::Parameter(|p| &mut p.contact_radius, Inclusive),
    AMB_K = 103: real_parameter(
        "amb.k",
        Tunable,
        "N/m",
        defaults::AMB_K,
        Some(0.0),
        "AMB stiffness k1 (tunable: may be changed between communication steps)",
    ) => Binding::Parameter(|p| &mut p.amb_stiffness, Exclusive),
    AMB_D = 104: real_parameter(
        "amb.d",
        Tunable,
        "N.s/m",
        100.0,
        Some(0.0),
        "AMB damping d1 (tunable: may be changed between communication steps)",
    ) => Binding::Parameter(|p| &mut p.amb_damping, Inclusive),
    CLEARANCE = 105: real_parameter(
        "clearance",
        Fixed,
        "m",
        defaults::CLEARANCE,
        Some(0.0),
        "Radial clearance c between rotor and auxiliary bearing (must be > 0)",
    ) => Binding::Parameter(|p| &mut p.clearance, Exclusive),
    GRAVITY = 106: real_parameter(
        "gravity",
        Tunable,
        "m/s2",
        0.0,
        None,
        "Gravitational acceleration g in -y (0: off, as in the paper; tunable: may be changed between communication steps)",
    ) => Binding::Parameter(|p| &mut p.gravity, Inclusive),
    BEARING_XS = 107: real_parameter(
        "bearing.xs",
        Fixed,
        "m",
        0.0,
        None,
        "Misalignment of the auxiliary-bearing centre, x",
    ) => Binding::Parameter(|p| &mut p.misalignment[0], Inclusive),
    BEARING_YS = 108: real_parameter(
        "bearing.ys",
        Fixed,
        "m",
        0.0,
        None,
        "Misalignment of the auxiliary-bearing centre, y",
    ) => Binding::Parameter(|p| &mut p.misalignment[1], Inclusive),
    BEARING_MOUNT = 109: enum_parameter(
        "bearing.mount",
        type_of::<Mount>(),
        Mount::Fixed.code(),
        "Auxiliary-bearing mount: fixed = 1 (rigid), compliant = 2 (mass on a spring-damper)",
    ) => binding::choice!(Choice, mount),
    RACE_MODEL = 121: enum_parameter(
        "race.motion",
        type_of::<RaceModel>(),
        RaceModel::Fixed.code(),
        "Inner race: fixed = 1 (stands still), rotating = 2 (spins up, state race.omega)",
    ) => binding::choice!(Choice, race_model),
    RACE_J = 122: real_parameter(
        "race.J",
        Fixed,
        "kg.m2",
        2.0e-6,
        Some(0.0),
        "Polar moment of inertia J of the inner race about the bearing centre (rotating race; must be > 0)",
    ) => Binding::Parameter(|p| &mut p.race_inertia, Exclusive),
    RACE_DRAG_VISCOUS = 123: real_parameter(
        "race.dragViscous",
        Fixed,
        "N.m.s/rad",
        1.0e-7,
        Some(0.0),
        "Viscous drag b of the race's ball bearing, T_d = b omega_r + T_c sgn(omega_r)",
    ) => Binding::Parameter(|p| &mut p.race_drag_viscous, Inclusive),
    RACE_DRAG_COULOMB = 124: real_parameter(
        "race.dragCoulomb",
        Fixed,
        "N.m",
        5.0e-4,
        Some(0.0),
        "Coulomb drag T_c of the race's ball bearing (sgn ramped over R_r omega_r within contact.vSlip)",
    ) => Binding::Parameter(|p| &mut p.race_drag_coulomb, Inclusive),
    CONTACT_FRICTION_MODEL = 125: enum_parameter(
        "contact.frictionModel",
        type_of::<FrictionModel>(),
        FrictionModel::StickSlip.code(),
        "Tangential law: regularised = 1 (ramp of width contact.vSlip), stickSlip = 2 (sticking as a contact mode)",
    ) => binding::choice!(Choice, friction_model),
    DRIVE_MODE = 126: enum_parameter(
        "drive.mode",
        type_of::<DriveMode>(),
        DriveMode::Speed.code(),
        "Spin: speed = 1 (prescribed by drive.Omega), torque = 2 (state rotor.Omega, driven by drive.torque and the friction torque)",
    ) => binding::choice!(Choice, drive_mode),
    AMB_ACTUATOR = 128: enum_parameter(
        "amb.actuator",
        type_of::<AmbModel>(),
        AmbModel::SpringDamper.code(),
        "The AMB: springDamper = 1 (the paper's ideal closed loop amb.k, amb.d), currents = 2 (bias-current actuator driven by amb.ix, amb.iy: negative stiffness, coil current limit, slew limit)",
    ) => binding::choice!(Choice, amb_model),
    AMB_FORCE_LAW = 129: enum_parameter(
        "amb.forceLaw",
        type_of::<ForceLaw>(),
        ForceLaw::Nonlinear.code(),
        "Actuator force law (amb.actuator = currents): nonlinear = 1 (ka [(i0 + i)^2/(g0 - s)^2 - (i0 - i)^2/(g0 + s)^2]), linearised = 2 (ki i + ks s)",
    ) => binding::choice!(Choice, actuator.law),
    AMB_KA = 130: real_parameter(
        "amb.ka",
        Fixed,
        "N.m2/A2",
        actuator::PLANAR.force_constant,
        Some(0.0),
        "Actuator constant ka (amb.actuator = currents): ki = 4 ka i0 / g0^2, ks = 4 ka i0^2 / g0^3",
    ) => Binding::Parameter(|p| &mut p.actuator.force_constant, Exclusive),
    AMB_I0 = 131: real_parameter(
        "amb.i0",
        Fixed,
        "A",
        actuator::PLANAR.bias_current,
        Some(0.0),
        "Bias current i0 of the actuator's opposed coils (amb.actuator = currents; must be below amb.iMax)",
    ) => Binding::Parameter(|p| &mut p.actuator.bias_current, Exclusive),
    AMB_G0 = 132: real_parameter(
        "amb.g0",
        Fixed,
        "m",
        actuator::PLANAR.air_gap,
        Some(0.0),
        "Nominal air gap g0 of the actuator (amb.actuator = currents; must exceed the clearance plus the misalignment)",
    ) => Binding::Parameter(|p| &mut p.actuator.air_gap, Exclusive),
    AMB_IMAX = 133: real_parameter(
        "amb.iMax",
        Fixed,
        "A",
        actuator::PLANAR.max_current,
        Some(0.0),
        "Coil current limit iMax: 0 <= i0 +- i <= iMax, so |i| <= min(i0, iMax - i0) (amb.actuator = currents)",
    ) => Binding::Parameter(|p| &mut p.actuator.max_current, Exclusive),
    AMB_BANDWIDTH = 134: real_parameter(
        "amb.bandwidth",
        Fixed,
        "rad/s",
        actuator::PLANAR.bandwidth,
        Some(0.0),
        "Current-loop bandwidth omega_a: i' = omega_a (i_ref - i) within the slew limit (amb.actuator = currents)",
    ) => Binding::Parameter(|p| &mut p.actuator.bandwidth, Exclusive),
    AMB_SLEW_RATE = 135: real_parameter(
        "amb.slewRate",
        Fixed,
        "A/s",
        actuator::PLANAR.slew_rate,
        Some(0.0),
        "Amplifier slew limit S = U_max / L on |i'| (amb.actuator = currents)",
    ) => Binding::Parameter(|p| &mut p.actuator.slew_rate, Exclusive),
    START_LEVITATED = 127: boolean_parameter(
        "rotor.startLevitated",
        false,
        "Start on the AMB's steady orbit without contact (static sag plus the unbalance response at the initial spin and rotor.theta; a compliant bearing at its sag) instead of the start values of rotor.x, rotor.y, rotor.vx, rotor.vy and the bearing's states: no levitated transient. Needs amb.active and an orbit inside the clearance",
    ) => Binding::StartLevitated,
    BEARING_M = 110: real_parameter(
        "bearing.m",
        Fixed,
        "kg",
        0.069,
        Some(0.0),
        "Auxiliary-bearing mass mb (compliant mount; must be > 0)",
    ) => Binding::Parameter(|p| &mut p.bearing_mass, Exclusive),
    BEARING_K = 111: real_parameter(
        "bearing.k",
        Fixed,
        "N/m",
        1.0e7,
        Some(0.0),
        "Mount stiffness k2 (compliant mount)",
    ) => Binding::Parameter(|p| &mut p.mount_stiffness, Exclusive),
    BEARING_D = 112: real_parameter(
        "bearing.d",
        Fixed,
        "N.s/m",
        500.0,
        Some(0.0),
        "Mount damping d2 (compliant mount)",
    ) => Binding::Parameter(|p| &mut p.mount_damping, Inclusive),
    CONTACT_LAW = 113: enum_parameter(
        "contact.law",
        type_of::<ContactLaw>(),
        ContactLaw::Hertz.code(),
        "Normal-force law: linear = 1 (N = kc delta), hertz = 2 (Hertz with Hunt-Crossley damping)",
    ) => binding::choice!(Choice, contact_law),
    CONTACT_KC = 114: real_parameter(
        "contact.kc",
        Fixed,
        "N/m",
        1.0e7,
        Some(0.0),
        "Contact stiffness kc of the linear law",
    ) => Binding::Parameter(|p| &mut p.linear_stiffness, Exclusive),
    CONTACT_KH = 115: real_parameter(
        "contact.kH",
        Fixed,
        "N/m1.5",
        2.4e9,
        Some(0.0),
        "Hertz contact stiffness kH (N = kH delta^1.5 (1 + 1.5 alpha delta'))",
    ) => Binding::Parameter(|p| &mut p.hertz_stiffness, Exclusive),
    CONTACT_ALPHA = 116: real_parameter(
        "contact.alpha",
        Fixed,
        "s/m",
        5.0,
        Some(0.0),
        "Hunt-Crossley damping coefficient alpha of the Hertz law",
    ) => Binding::Parameter(|p| &mut p.hunt_crossley_alpha, Inclusive),
    CONTACT_MU = 117: real_parameter(
        "contact.mu",
        Tunable,
        "1",
        0.015,
        Some(0.0),
        "Coulomb friction coefficient mu (tunable: may be changed between communication steps)",
    ) => Binding::Parameter(|p| &mut p.friction_coefficient, Inclusive),
    ROTOR_IP = 119: real_parameter(
        "rotor.Ip",
        Fixed,
        "kg.m2",
        0.001,
        Some(0.0),
        "Polar moment of inertia Ip of the rotor about its mass centre (Table 1 of the paper): the spin's inertia in torque mode and in the energy 0.5 Ip Omega^2 (the gyroscopic effect is neglected, as in the paper; must be > 0)",
    ) => Binding::Parameter(|p| &mut p.polar_inertia, Exclusive),
    ROTOR_IT = 120: real_parameter(
        "rotor.It",
        Fixed,
        "kg.m2",
        0.017,
        Some(0.0),
        "Transverse moment of inertia of the rotor (Table 1 of the paper); unused by the planar model",
    ) => Binding::Parameter(|p| &mut p.transverse_inertia, Exclusive),
    CONTACT_V_SLIP = 118: real_parameter(
        "contact.vSlip",
        Fixed,
        "m/s",
        1.0e-3,
        Some(0.0),
        "Slip speed below which the Coulomb friction force ramps linearly to zero (regularisation of sgn(v_s), must be > 0)",
    ) => Binding::Parameter(|p| &mut p.slip_regularisation, Exclusive),
    SOLVER_RTOL = 150: real_parameter(
            "solver.rtol",
            Fixed,
            "1",
            1.0e-8,
            None,
            "Relative tolerance of the integrator (must be > 0); a tolerance given to fmi2SetupExperiment can only tighten it: the integrator uses the smaller of the two",
        ).with_bounds(0.0, 1.0) => Binding::Setting(|s| &mut s.rtol),
    SOLVER_MAX_STEP = 151: real_parameter(
            "solver.maxStep",
            Fixed,
            "s",
            1.0e-3,
            None,
            "Largest internal integrator step (must be > 0)",
        ).with_min(0.0) => Binding::Setting(|s| &mut s.max_step),
    SOLVER_METHOD = 152: enum_parameter(
        "solver.method",
        type_of::<Method>(),
        Method::Dop853.code(),
        "Runge-Kutta pair: dopri5 = 1 (5th order, 4th-order dense output), dop853 = 2 (8th order, 7th-order dense output); events, grazing and outputs use the method's own dense output",
    ) => binding::choice!(SettingChoice, method),
    // ---- states (settable before initialization)
    ROTOR_X = 200: scaled_state("rotor.x", "m", "Rotor centre position x (absolute frame)").with_dependencies(&[vr::ROTOR_X]) => Binding::State(state::X),
    ROTOR_Y = 201: scaled_state("rotor.y", "m", "Rotor centre position y (absolute frame)").with_dependencies(&[vr::ROTOR_Y]) => Binding::State(state::Y),
    ROTOR_VX = 202: scaled_state("rotor.vx", "m/s", "Rotor centre velocity x").with_dependencies(&[vr::ROTOR_VX]) => Binding::State(state::VX),
    ROTOR_VY = 203: scaled_state("rotor.vy", "m/s", "Rotor centre velocity y").with_dependencies(&[vr::ROTOR_VY]) => Binding::State(state::VY),
    ROTOR_THETA = 204: scaled_state(
        "rotor.theta",
        "rad",
        "Unbalance phase angle theta, dtheta/dt = Omega (drive.Omega in speed mode, rotor.Omega in torque mode)",
    ).with_dependencies(&[vr::ROTOR_THETA]) => Binding::State(state::THETA),
    BEARING_X = 205: scaled_state(
        "bearing.x",
        "m",
        "Auxiliary-bearing centre displacement x (compliant mount; 0 for a fixed mount)",
    ).with_dependencies(&[vr::BEARING_X]) => Binding::State(state::XB),
    BEARING_Y = 206: scaled_state(
        "bearing.y",
        "m",
        "Auxiliary-bearing centre displacement y (compliant mount; 0 for a fixed mount)",
    ).with_dependencies(&[vr::BEARING_Y]) => Binding::State(state::YB),
    BEARING_VX = 207: scaled_state(
        "bearing.vx",
        "m/s",
        "Auxiliary-bearing centre velocity x (compliant mount; 0 for a fixed mount)",
    ).with_dependencies(&[vr::BEARING_VX]) => Binding::State(state::VXB),
    BEARING_VY = 208: scaled_state(
        "bearing.vy",
        "m/s",
        "Auxiliary-bearing centre velocity y (compliant mount; 0 for a fixed mount)",
    ).with_dependencies(&[vr::BEARING_VY]) => Binding::State(state::VYB),
    RACE_OMEGA = 209: scaled_state(
        "race.omega",
        "rad/s",
        "Spin of the auxiliary bearing's inner race (rotating race; 0 for a fixed race)",
    ).with_dependencies(&[vr::RACE_OMEGA]) => Binding::State(state::OMEGA_R),
    ROTOR_OMEGA = 210: scaled_state(
        "rotor.Omega",
        "rad/s",
        "Spin speed Omega of the rotor: a state in torque mode (its start value is the initial spin); in speed mode it reads drive.Omega and the value set is not used",
    ).with_start(857.0).with_dependencies(&[vr::ROTOR_OMEGA, vr::DRIVE_OMEGA]) => Binding::State(state::OMEGA),
    AMB_CURRENT_X = 211: scaled_state(
        "amb.currentX",
        "A",
        "Control current i of the AMB's x axis (amb.actuator = currents; 0 for the spring-damper)",
    ).with_dependencies(&[vr::AMB_CURRENT_X]) => Binding::State(state::CURRENT_X),
    AMB_CURRENT_Y = 212: scaled_state(
        "amb.currentY",
        "A",
        "Control current i of the AMB's y axis (amb.actuator = currents; 0 for the spring-damper)",
    ).with_dependencies(&[vr::AMB_CURRENT_Y]) => Binding::State(state::CURRENT_Y),
    // ---- outputs
    CONTACT_ACTIVE = 300: output(
        "contact.active",
        Boolean,
        None,
        KINEMATICS,
        "Rotor touches the bearing: penetration > 0 (even while a Hunt-Crossley N is clamped to 0)",
    ) => Binding::Flag(|o| o.contact_active),
    CONTACT_COUNT = 301: output(
            "contact.count",
            Integer,
            None,
            KINEMATICS,
            "Number of contact onsets so far (a contact present at the start is not an onset)",
        ).with_min(0.0) => Binding::Count(|o| o.contact_count),
    CONTACT_PENETRATION = 302: output(
            "contact.penetration",
            Real,
            Some("m"),
            POSITIONS,
            "Penetration delta = r - c, 0 when apart",
        ).with_min(0.0) => Binding::Output(|o| o.penetration),
    CONTACT_N = 303: output(
            "contact.N",
            Real,
            Some("N"),
            KINEMATICS,
            "Normal contact force magnitude N (never adhesive)",
        ).with_min(0.0) => Binding::Output(|o| o.normal_force),
    CONTACT_FRICTION = 304: output(
            "contact.friction",
            Real,
            Some("N"),
            SLIP,
            "Friction force magnitude (mu N, regularised near zero slip v_t + R Omega)",
        ).with_min(0.0) => Binding::Output(|o| o.friction_force),
    CONTACT_FX = 305: output(
        "contact.Fx",
        Real,
        Some("N"),
        SLIP,
        "Contact force on the rotor, x (normal plus friction)",
    ) => Binding::Output(|o| o.contact_force[0]),
    CONTACT_FY = 306: output(
        "contact.Fy",
        Real,
        Some("N"),
        SLIP,
        "Contact force on the rotor, y (normal plus friction)",
    ) => Binding::Output(|o| o.contact_force[1]),
    CONTACT_NMAX = 307: output(
            "contact.Nmax",
            Real,
            Some("N"),
            KINEMATICS,
            "Largest normal force N so far (over accepted integrator steps and events)",
        ).with_min(0.0) => Binding::Output(|o| o.peak_normal_force),
    AMB_FORCE_X = 308: output(
        "amb.forceX",
        Real,
        Some("N"),
        &[vr::AMB_FX, vr::AMB_ACTIVE, vr::ROTOR_X, vr::ROTOR_VX, vr::AMB_CURRENT_X],
        "Total AMB force on the rotor, x: the spring-damper's or the actuator's (if amb.active) plus amb.Fx",
    ) => Binding::Output(|o| o.amb_force[0]),
    AMB_FORCE_Y = 309: output(
        "amb.forceY",
        Real,
        Some("N"),
        &[vr::AMB_FY, vr::AMB_ACTIVE, vr::ROTOR_Y, vr::ROTOR_VY, vr::AMB_CURRENT_Y],
        "Total AMB force on the rotor, y: the spring-damper's or the actuator's (if amb.active) plus amb.Fy",
    ) => Binding::Output(|o| o.amb_force[1]),
    WHIRL_SPEED = 310: output(
        "whirl.speed",
        Real,
        Some("rad/s"),
        KINEMATICS,
        "Whirl speed psi' = (p x v_rel) / r^2 of the rotor centre about the bearing centre",
    ) => Binding::Output(|o| o.whirl_speed),
    WHIRL_RATIO = 311: output(
        "whirl.ratio",
        Real,
        Some("1"),
        KINEMATICS_AND_OMEGA,
        "Whirl ratio psi'/Omega (0 when Omega = 0); negative is backward whirl",
    ) => Binding::Output(|o| o.whirl_ratio),
    WHIRL_BACKWARD = 312: output(
        "whirl.backward",
        Boolean,
        None,
        KINEMATICS_AND_OMEGA,
        "In contact and whirling backward (whirl.ratio < -0.01)",
    ) => Binding::Flag(|o| o.backward_whirl),
    ENERGY_FRICTION = 313: output(
            "energy.friction",
            Real,
            Some("J"),
            &[vr::ENERGY_FRICTION],
            "Energy dissipated by friction so far (a continuous state in Model Exchange)",
        ).with_min(0.0).with_nominal(default_nominal("J")) => Binding::Output(|o| o.friction_energy),
    ENERGY_CONTACT_DAMPING = 314: output(
            "energy.contactDamping",
            Real,
            Some("J"),
            &[vr::ENERGY_CONTACT_DAMPING],
            "Energy dissipated by contact (Hunt-Crossley) damping so far (a continuous state in Model Exchange)",
        ).with_min(0.0).with_nominal(default_nominal("J")) => Binding::Output(|o| o.contact_damping_energy),
    ENERGY_RACE_DRAG = 322: output(
            "energy.raceDrag",
            Real,
            Some("J"),
            &[vr::ENERGY_RACE_DRAG],
            "Energy dissipated by the race's drag so far (rotating race; a continuous state in Model Exchange)",
        ).with_min(0.0).with_nominal(default_nominal("J")) => Binding::Output(|o| o.race_drag_energy),
    ENERGY_DRIVE = 323: output(
            "energy.drive",
            Real,
            Some("J"),
            &[vr::ENERGY_DRIVE],
            "Work of the drive torque so far, integral of T Omega dt: drive.torque in torque mode, the torque that holds Omega to drive.Omega in speed mode (a continuous state in Model Exchange)",
        ).with_nominal(default_nominal("J")) => Binding::Output(|o| o.drive_energy),
    ENERGY_AMB_INPUT = 324: output(
            "energy.ambInput",
            Real,
            Some("J"),
            &[vr::ENERGY_AMB_INPUT],
            "Work of the AMB forces besides the spring-damper's so far: the force inputs amb.Fx, amb.Fy and, with amb.actuator = currents, the actuator's force (a continuous state in Model Exchange)",
        ).with_nominal(default_nominal("J")) => Binding::Output(|o| o.external_energy),
    ENERGY_AMB_DAMPING = 325: output(
            "energy.ambDamping",
            Real,
            Some("J"),
            &[vr::ENERGY_AMB_DAMPING],
            "Energy dissipated by the internal AMB damper so far (a continuous state in Model Exchange)",
        ).with_min(0.0).with_nominal(default_nominal("J")) => Binding::Output(|o| o.amb_damping_energy),
    ENERGY_MOUNT_DAMPING = 326: output(
            "energy.mountDamping",
            Real,
            Some("J"),
            &[vr::ENERGY_MOUNT_DAMPING],
            "Energy dissipated by the compliant mount's damper so far (a continuous state in Model Exchange)",
        ).with_min(0.0).with_nominal(default_nominal("J")) => Binding::Output(|o| o.mount_damping_energy),
    ENERGY_MECHANICAL = 327: output(
            "energy.mechanical",
            Real,
            Some("J"),
            ENERGY,
            "Mechanical energy E: kinetic (mass centre, spin 0.5 Ip Omega^2, race, bearing), AMB spring (while amb.active), contact, mount and gravity potentials",
        ) => Binding::Output(|o| o.mechanical_energy),
    ENERGY_BALANCE_RESIDUAL = 328: output(
            "energy.balanceResidual",
            Real,
            Some("J"),
            ENERGY_AND_WORKS,
            "Residual of the energy balance: E - E0 - (energy.drive + energy.ambInput - energy.ambDamping - energy.mountDamping - energy.contactDamping - energy.friction - energy.raceDrag); E0 is E at the start plus its jumps where an input or parameter changed it (amb.active, amb.k, gravity, a jump of drive.Omega). Zero up to the integrator's error",
        ) => Binding::Output(|o| o.energy_residual),
    CONTACT_SLIP = 320: output(
        "contact.slip",
        Real,
        Some("m/s"),
        SLIP,
        "Slip speed v_s = v_t + R Omega - R_r race.omega at the contact, 0 when apart",
    ) => Binding::Output(|o| o.slip_velocity),
    CONTACT_STICKING = 321: output(
        "contact.sticking",
        Boolean,
        None,
        SLIP,
        "Stick-slip friction: in contact and sticking (v_s = 0, no friction heat)",
    ) => Binding::Flag(|o| o.sticking),
    ND_X = 315: output(
        "nd.X",
        Real,
        Some("1"),
        &[vr::ROTOR_X],
        "Nondimensional rotor position X = x / c",
    ) => Binding::Output(|o| o.nd_x),
    ND_Y = 316: output(
        "nd.Y",
        Real,
        Some("1"),
        &[vr::ROTOR_Y],
        "Nondimensional rotor position Y = y / c",
    ) => Binding::Output(|o| o.nd_y),
    ND_N = 317: output(
            "nd.N",
            Real,
            Some("1"),
            KINEMATICS,
            "Nondimensional normal force N / (k1 c)",
        ).with_min(0.0) => Binding::Output(|o| o.nd_normal_force),
    ND_TAU = 318: output(
        "nd.tau",
        Real,
        Some("1"),
        &[],
        "Nondimensional time tau = omega_n t, omega_n = sqrt(k1 / m)",
    ) => Binding::Output(|o| o.nd_time),
    ND_ETA = 319: output(
        "nd.eta",
        Real,
        Some("1"),
        OMEGA,
        "Nondimensional drive speed eta = Omega / omega_n",
    ) => Binding::Output(|o| o.nd_eta),
    // ---- the first touchdown (docs/ensembles.md: the drop quantities an importer reads exactly)
    TOUCHDOWN_IMPACT_TIME = 329: output(
        "touchdown.impactTime",
        Real,
        Some("s"),
        KINEMATICS,
        "Time of the first contact onset (located exactly); 0 before it",
    ).discrete() => Binding::Output(|o| o.impact_time),
    TOUCHDOWN_IMPACT_VELOCITY = 330: output(
        "touchdown.impactVelocity",
        Real,
        Some("m/s"),
        KINEMATICS,
        "Impact velocity of the first contact onset: the penetration rate delta' there; 0 before it",
    ).discrete() => Binding::Output(|o| o.impact_velocity),
    TOUCHDOWN_IMPACT_FORCE = 331: output(
            "touchdown.impactForce",
            Real,
            Some("N"),
            KINEMATICS,
            "Largest normal force N of the first contact (so far, while it lasts)",
        ).with_min(0.0) => Binding::Output(|o| o.impact_force),
    TOUCHDOWN_ROLLED = 332: output(
        "touchdown.rolled",
        Boolean,
        None,
        &[],
        "Stick-slip friction: the contact has stuck at least once (rolling without slip; with a rotating race, the race has caught up with the rotor)",
    ) => Binding::Flag(|o| o.rolled),
    TOUCHDOWN_ROLLING_TIME = 333: output(
        "touchdown.rollingTime",
        Real,
        Some("s"),
        SLIP,
        "Time of the first stick (located exactly; see touchdown.rolled); 0 before it",
    ).discrete() => Binding::Output(|o| o.rolling_time),
    TOUCHDOWN_ROLLING_HEAT = 334: output(
        "touchdown.rollingHeat",
        Real,
        Some("J"),
        SLIP,
        "Friction heat energy.friction at the first stick (the heat of the race's spin-up; see touchdown.rolled); 0 before it",
    ).discrete() => Binding::Output(|o| o.rolling_heat),
    WHIRL_BACKWARD_TIME = 335: output(
        "whirl.backwardTime",
        Real,
        Some("s"),
        // Time alone between events: no state or input acts on it at an instant.
        &[],
        "Time spent whirling backward so far (whirl.backward true; its switches are located events)",
    ) => Binding::Output(|o| o.backward_whirl_time),
    AMB_SATURATED = 336: output(
        "amb.saturated",
        Boolean,
        None,
        &[vr::AMB_IX, vr::AMB_IY, vr::AMB_CURRENT_X, vr::AMB_CURRENT_Y],
        "amb.actuator = currents: an axis's current loop is at its coil current limit or its slew limit (the switches are located events)",
    ) => Binding::Flag(|o| o.amb_saturated),
    // ---- state derivatives (the right-hand side at the current point, in the current mode)
    DER_ROTOR_X = 400: derivative("der(rotor.x)", "m/s", "Time derivative of rotor.x") => Binding::Derivative(state::X),
    DER_ROTOR_Y = 401: derivative("der(rotor.y)", "m/s", "Time derivative of rotor.y") => Binding::Derivative(state::Y),
    DER_ROTOR_VX = 402: derivative(
        "der(rotor.vx)",
        "m/s2",
        "Time derivative of rotor.vx (rotor acceleration x)",
    ) => Binding::Derivative(state::VX),
    DER_ROTOR_VY = 403: derivative(
        "der(rotor.vy)",
        "m/s2",
        "Time derivative of rotor.vy (rotor acceleration y)",
    ) => Binding::Derivative(state::VY),
    DER_ROTOR_THETA = 404: derivative(
        "der(rotor.theta)",
        "rad/s",
        "Time derivative of rotor.theta (= drive.Omega)",
    ) => Binding::Derivative(state::THETA),
    DER_BEARING_X = 405: derivative(
        "der(bearing.x)",
        "m/s",
        "Time derivative of bearing.x (0 for a fixed mount)",
    ) => Binding::Derivative(state::XB),
    DER_BEARING_Y = 406: derivative(
        "der(bearing.y)",
        "m/s",
        "Time derivative of bearing.y (0 for a fixed mount)",
    ) => Binding::Derivative(state::YB),
    DER_BEARING_VX = 407: derivative(
        "der(bearing.vx)",
        "m/s2",
        "Time derivative of bearing.vx (0 for a fixed mount)",
    ) => Binding::Derivative(state::VXB),
    DER_BEARING_VY = 408: derivative(
        "der(bearing.vy)",
        "m/s2",
        "Time derivative of bearing.vy (0 for a fixed mount)",
    ) => Binding::Derivative(state::VYB),
    DER_RACE_OMEGA = 411: derivative(
        "der(race.omega)",
        "rad/s2",
        "Time derivative of race.omega (0 for a fixed race)",
    ) => Binding::Derivative(state::OMEGA_R),
    DER_ROTOR_OMEGA = 413: derivative(
        "der(rotor.Omega)",
        "rad/s2",
        "Time derivative of rotor.Omega: the spin's acceleration in torque mode; in speed mode the slope of drive.Omega (an input derivative of Co-Simulation; 0 in Model Exchange)",
    ) => Binding::Derivative(state::OMEGA),
    DER_AMB_CURRENT_X = 418: derivative(
        "der(amb.currentX)",
        "A/s",
        "Time derivative of amb.currentX (0 for the spring-damper)",
    ) => Binding::Derivative(state::CURRENT_X),
    DER_AMB_CURRENT_Y = 419: derivative(
        "der(amb.currentY)",
        "A/s",
        "Time derivative of amb.currentY (0 for the spring-damper)",
    ) => Binding::Derivative(state::CURRENT_Y),
    DER_ENERGY_FRICTION = 409: derivative(
        "der(energy.friction)",
        "W",
        "Time derivative of energy.friction (friction heat rate)",
    ) => Binding::Derivative(binding::ME_FRICTION_ENERGY),
    DER_ENERGY_CONTACT_DAMPING = 410: derivative(
        "der(energy.contactDamping)",
        "W",
        "Time derivative of energy.contactDamping (contact damping power)",
    ) => Binding::Derivative(binding::ME_CONTACT_DAMPING_ENERGY),
    DER_ENERGY_RACE_DRAG = 412: derivative(
        "der(energy.raceDrag)",
        "W",
        "Time derivative of energy.raceDrag (race drag power)",
    ) => Binding::Derivative(binding::ME_RACE_DRAG_ENERGY),
    DER_ENERGY_DRIVE = 414: derivative(
        "der(energy.drive)",
        "W",
        "Time derivative of energy.drive (drive power T Omega)",
    ) => Binding::Derivative(binding::ME_DRIVE_ENERGY),
    DER_ENERGY_AMB_INPUT = 415: derivative(
        "der(energy.ambInput)",
        "W",
        "Time derivative of energy.ambInput (power of amb.Fx, amb.Fy)",
    ) => Binding::Derivative(binding::ME_AMB_INPUT_ENERGY),
    DER_ENERGY_AMB_DAMPING = 416: derivative(
        "der(energy.ambDamping)",
        "W",
        "Time derivative of energy.ambDamping (AMB damper power)",
    ) => Binding::Derivative(binding::ME_AMB_DAMPING_ENERGY),
    DER_ENERGY_MOUNT_DAMPING = 417: derivative(
        "der(energy.mountDamping)",
        "W",
        "Time derivative of energy.mountDamping (mount damper power)",
    ) => Binding::Derivative(binding::ME_MOUNT_DAMPING_ENERGY),
}

/// Number of Model Exchange states: one per `der(x)` row.
pub const ME_STATE_COUNT: usize = count_derivatives(VARIABLES);

/// The continuous states of Model Exchange, in the order of the state vector of
/// fmi2GetContinuousStates: the `der(x)` rows in table order, each paired with its row `x`
/// (the eleven mechanical states: the bearing's four stay 0 with derivative 0 for a fixed
/// mount, race.omega for a fixed race, rotor.Omega follows drive.Omega in speed mode; the
/// actuator's two currents, 0 for the spring–damper; and seven energies, which Co-Simulation
/// integrates as quadratures).
pub const CONTINUOUS_STATES: &[ContinuousState] = &continuous_states::<ME_STATE_COUNT>(VARIABLES);

/// The event indicators in the order of `fmi2GetEventIndicators`/`fmi3GetEventIndicators`
/// (docs/interface.md); the descriptions say where each is zero. FMI 3.0 declares a
/// variable for each.
pub const EVENT_INDICATORS: &[fmi3::EventIndicator] = &[
    fmi3::EventIndicator {
        name: "eventIndicator.gap",
        description: "z0 = delta / c, the signed penetration (negative: the gap) over the clearance: the rotor touches the \
                      race while z0 > 0 (contact onset and loss at its roots)",
    },
    fmi3::EventIndicator {
        name: "eventIndicator.huntCrossley",
        description: "z1 = 1 + 1.5 alpha delta', the Hunt-Crossley factor, while in Hertz \
                      contact (the normal force is clamped to 0 while z1 < 0); +1 otherwise",
    },
    fmi3::EventIndicator {
        name: "eventIndicator.whirl",
        description: "z2 = whirl.ratio + 0.01 while in contact, +1 otherwise: whirl.backward \
                      changes at its sign changes",
    },
    fmi3::EventIndicator {
        name: "eventIndicator.slip",
        description: "z3 = d v_s, the slip speed in the slip direction d, while slipping under \
                      the stick-slip law (slip to stick or reversal at its root); +1 otherwise",
    },
    fmi3::EventIndicator {
        name: "eventIndicator.stick",
        description: "z4 = mu N - |f*| while sticking under the stick-slip law (stick to slip \
                      at its root); +1 otherwise",
    },
    fmi3::EventIndicator {
        name: "eventIndicator.ambCommandX",
        description: "z5 = i_lim - |amb.ix| (amb.actuator = currents; +1 otherwise): the x \
                      command is clamped to the coil limit while z5 < 0",
    },
    fmi3::EventIndicator {
        name: "eventIndicator.ambSlewX",
        description: "z6 = S - |omega_a (clamp(amb.ix, i_lim) - amb.currentX)| (amb.actuator = \
                      currents; +1 otherwise): the x current slews at the limit S while z6 < 0",
    },
    fmi3::EventIndicator {
        name: "eventIndicator.ambCommandY",
        description: "z7 = i_lim - |amb.iy|, as z5 for the y axis",
    },
    fmi3::EventIndicator {
        name: "eventIndicator.ambSlewY",
        description: "z8 = S - |omega_a (clamp(amb.iy, i_lim) - amb.currentY)|, as z6 for the \
                      y axis",
    },
];

/// `numberOfEventIndicators`: [`EVENT_INDICATORS`].
pub const NUMBER_OF_EVENT_INDICATORS: u32 = EVENT_INDICATORS.len() as u32;

declare_interface!();

/// The name of the planar actuator's parameter `field` (`amb.i0`, …): its row's.
pub fn amb_parameter_name(field: actuator::Field) -> &'static str {
    VARIABLES
        .iter()
        .find(|v| v.name.strip_prefix("amb.") == Some(field.suffix()))
        .map_or("amb", |v| v.name)
}

/// The Real parameter rows of the physics, each with the field it sets (the studies' flags,
/// scenario keys and sweepable parameters).
pub fn real_parameters(
) -> impl Iterator<Item = (&'static Variable, fn(&mut Parameters) -> &mut f64)> {
    VARIABLES
        .iter()
        .zip(ACCESSORS)
        .filter_map(|(v, a)| match a {
            Binding::Parameter(field, _) => Some((v, *field)),
            _ => None,
        })
}

/// The enumeration parameter rows of the physics, each with its binding and its type.
pub fn choice_parameters(
) -> impl Iterator<Item = (&'static Variable, binding::Choice, &'static Enumeration)> {
    VARIABLES
        .iter()
        .zip(ACCESSORS)
        .filter_map(|(v, a)| match (a, v.base_type) {
            (Binding::Choice(choice), BaseType::Enumeration(i)) => {
                Some((v, *choice, &ENUMERATIONS[i]))
            }
            _ => None,
        })
}

/// The parameters at the start values of the table's rows: each Real parameter row's start
/// written through its accessor, each enumeration row's start code set.
pub fn default_parameters() -> Parameters {
    let mut p = Parameters::BLANK;
    for (v, access) in VARIABLES.iter().zip(ACCESSORS) {
        match access {
            Binding::Parameter(field, _) => *field(&mut p) = v.start.unwrap_or(f64::NAN),
            Binding::Choice(choice) => {
                let code = v.start.unwrap_or(0.0) as i32;
                (choice.set)(&mut p, v.name, code).expect("a row's start is one of its codes");
            }
            _ => {}
        }
    }
    p
}

/// Checks every Real parameter row's value against the row's bounds (`min`, exclusive where
/// the accessor says [`binding::Min::Exclusive`]; `max`) and for being finite, in table order.
pub fn validate_parameters(p: &Parameters) -> Result<(), crate::model::ParameterError> {
    for (v, access) in VARIABLES.iter().zip(ACCESSORS) {
        let Binding::Parameter(field, min) = access else {
            continue;
        };
        let value = *field(&mut { *p });
        let fail = |reason| {
            Err(crate::model::ParameterError {
                name: v.name,
                value,
                reason,
            })
        };
        if !value.is_finite() {
            return fail("must be a finite number");
        }
        match (v.min, min) {
            (Some(m), binding::Min::Exclusive) if value <= m => {
                return fail(if m == 0.0 {
                    "must be positive"
                } else {
                    "is at or below its minimum"
                })
            }
            (Some(m), binding::Min::Inclusive) if value < m => {
                return fail(if m == 0.0 {
                    "must not be negative"
                } else {
                    "is below its minimum"
                })
            }
            _ => {}
        }
        if v.max.is_some_and(|m| value > m) {
            return fail("is above its maximum");
        }
    }
    Ok(())
}

pub const LOG_CATEGORIES: &[LogCategory] = STANDARD_LOG_CATEGORIES;

/// Everything of the description besides the tables.
pub const fn model_info() -> ModelInfo {
    // At the default drive speed (eta = 1.0) the steady orbit of the contact-free linear
    // system (e eta^2 / (2 zeta eta) ~ 0.84 mm) exceeds the clearance (0.3 mm), so the run from
    // rest grows its orbit until it touches the bearing: 0.5 s shows the touchdown and what
    // follows.
    let base = ModelInfo::project(
        "RotorAuxBearing",
        "AMB-supported rigid rotor touching down in its auxiliary bearing (planar, after Xie, Nordmann, Aeschlimann): unbalance, Hertz/Hunt-Crossley or linear contact with Coulomb or stick-slip friction, fixed or compliant bearing mount, fixed or rotating race, prescribed spin speed or spin driven by a torque",
        "RotorAuxBearing build.rs (model_description crate)",
        DefaultExperiment::new(0.0, 0.5, 1e-4, 1e-8),
        REAL_TYPES,
    );
    ModelInfo {
        co_simulation: Some(CoSimulationCapabilities {
            can_interpolate_inputs: true,
            max_output_derivative_order: 1,
            ..CoSimulationCapabilities::BASE
        }),
        // fmi2CompletedIntegratorStep samples contact.Nmax at every accepted step.
        model_exchange: Some(ModelExchangeCapabilities::BASE),
        number_of_event_indicators: NUMBER_OF_EVENT_INDICATORS,
        event_indicators: EVENT_INDICATORS,
        continuous_states: CONTINUOUS_STATES,
        ..base
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn find(name: &str) -> &'static Variable {
        VARIABLES
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("{name} missing"))
    }

    #[test]
    fn table_passes_the_fmi_checks() {
        // The FMI 2.0 and 3.0 rules (docs/fmi-conformance.md), every broken one listed.
        INTERFACE.check().unwrap();
    }

    #[test]
    fn interface_md_names_units_and_starts() {
        // (name, unit, start) from docs/interface.md; None = no start (calculated output)
        let expected: &[(&str, Option<&str>, Option<f64>)] = &[
            ("amb.Fx", Some("N"), Some(0.0)),
            ("amb.Fy", Some("N"), Some(0.0)),
            ("amb.active", None, Some(1.0)),
            ("drive.Omega", Some("rad/s"), Some(857.0)),
            ("rotor.m", Some("kg"), Some(3.36)),
            ("rotor.e", Some("m"), Some(2.92e-5)),
            ("rotor.R", Some("m"), Some(9.7e-3)),
            ("amb.k", Some("N/m"), Some(2.467e6)),
            ("amb.d", Some("N.s/m"), Some(100.0)),
            ("clearance", Some("m"), Some(3e-4)),
            ("gravity", Some("m/s2"), Some(0.0)),
            ("bearing.xs", Some("m"), Some(0.0)),
            ("bearing.ys", Some("m"), Some(0.0)),
            ("contact.law", None, Some(2.0)),
            ("contact.kc", Some("N/m"), Some(1e7)),
            ("contact.kH", Some("N/m1.5"), Some(2.4e9)),
            ("contact.alpha", Some("s/m"), Some(5.0)),
            ("contact.mu", Some("1"), Some(0.015)),
            ("bearing.mount", None, Some(1.0)),
            ("bearing.m", Some("kg"), Some(0.069)),
            ("bearing.k", Some("N/m"), Some(1e7)),
            ("bearing.d", Some("N.s/m"), Some(500.0)),
            ("solver.rtol", Some("1"), Some(1e-8)),
            ("solver.maxStep", Some("s"), Some(1e-3)),
            ("contact.active", None, None),
            ("contact.count", None, None),
            ("contact.penetration", Some("m"), None),
            ("contact.N", Some("N"), None),
            ("contact.friction", Some("N"), None),
            ("contact.Fx", Some("N"), None),
            ("contact.Fy", Some("N"), None),
            ("contact.Nmax", Some("N"), None),
            ("amb.forceX", Some("N"), None),
            ("amb.forceY", Some("N"), None),
            ("whirl.speed", Some("rad/s"), None),
            ("whirl.ratio", Some("1"), None),
            ("whirl.backward", None, None),
            ("energy.friction", Some("J"), None),
            ("energy.contactDamping", Some("J"), None),
            ("nd.X", Some("1"), None),
            ("nd.Y", Some("1"), None),
            ("nd.N", Some("1"), None),
            ("nd.tau", Some("1"), None),
            ("nd.eta", Some("1"), None),
        ];
        for &(name, unit, start) in expected {
            let v = find(name);
            assert_eq!(v.unit, unit, "{name}");
            assert_eq!(v.start, start, "{name}");
        }
        // the positions, velocities and angle of the state vector
        for name in &crate::simulation::STATE_NAMES[..crate::model::system::state::OMEGA_R] {
            let v = find(name);
            assert_eq!(
                (v.causality, v.variability, v.initial, v.start),
                (
                    Causality::Output,
                    Variability::Continuous,
                    Initial::Exact,
                    Some(0.0)
                ),
                "{name}"
            );
            // as an output, a state is a function of itself (Model Exchange's knowns)
            let Dependencies::Only(vrs) = v.dependencies else {
                panic!("{name}: dependencies not declared")
            };
            assert_eq!(vrs, [v.value_reference], "{name}");
        }
    }

    #[test]
    fn causalities_and_dependencies() {
        assert_eq!(find("amb.active").base_type, BaseType::Boolean);
        assert_eq!(find("amb.active").variability, Variability::Discrete);
        assert_eq!(find("contact.count").base_type, BaseType::Integer);
        for tunable in ["amb.k", "amb.d", "contact.mu", "gravity"] {
            assert_eq!(find(tunable).variability, Variability::Tunable, "{tunable}");
            assert!(find(tunable).description.contains("tunable"), "{tunable}");
        }
        let inputs: Vec<&str> = VARIABLES
            .iter()
            .filter(|v| v.causality == Causality::Input)
            .map(|v| v.name)
            .collect();
        assert_eq!(
            inputs,
            [
                "amb.Fx",
                "amb.Fy",
                "amb.active",
                "drive.Omega",
                "drive.torque",
                "amb.ix",
                "amb.iy"
            ]
        );
        // the input dependencies (the Co-Simulation view; the states are for Model Exchange)
        let inputs_of = |name: &str| -> Vec<u32> {
            let Dependencies::Only(vrs) = find(name).dependencies else {
                panic!("{name}: dependencies not declared")
            };
            let is_input = |vr: &&u32| {
                VARIABLES
                    .iter()
                    .any(|v| v.value_reference == **vr && v.causality == Causality::Input)
            };
            vrs.iter().filter(is_input).copied().collect()
        };
        assert_eq!(inputs_of("amb.forceX"), [vr::AMB_FX, vr::AMB_ACTIVE]);
        assert_eq!(inputs_of("amb.forceY"), [vr::AMB_FY, vr::AMB_ACTIVE]);
        for omega_dependent in [
            "whirl.ratio",
            "whirl.backward",
            "nd.eta",
            "contact.Fx",
            "contact.Fy",
            "contact.friction",
        ] {
            assert_eq!(
                inputs_of(omega_dependent),
                [vr::DRIVE_OMEGA],
                "{omega_dependent}"
            );
        }
        // every output declares its dependencies explicitly
        assert!(VARIABLES
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .all(|v| v.dependencies != Dependencies::All));
        assert!(!VARIABLES
            .iter()
            .any(|v| v.causality == Causality::Independent));
    }

    #[test]
    fn both_descriptions_carry_the_library_guid() {
        let guid = interface_guid(&model_info(), VARIABLES, ENUMERATIONS, UNITS);
        assert_eq!(crate::GUID, guid.as_str());
        let xml = INTERFACE.fmi2_xml("2000-01-01T00:00:00Z");
        assert!(xml.contains(&format!("guid=\"{guid}\"")));
        assert!(xml.contains("modelIdentifier=\"RotorAuxBearing\""));
        let xml3 = INTERFACE.fmi3_xml("2000-01-01T00:00:00Z");
        assert!(xml3.contains(&format!("instantiationToken=\"{guid}\"")));
    }
}
