//! The AmbController interface: the one variable table from which the get/set dispatch,
//! modelDescription.xml, the GUID and the documentation page are derived.
//!
//! Each row is `NAME = value reference: variable => accessor` ([`vr`]`::NAME` and
//! [`fmi_core::Access`]): a new variable is this one edit. Value references: inputs 1..,
//! outputs 10.., parameters 100.., drive (speed profile and speed loop) 120...

use model_description::builders::*;
use model_description::*;

use fmi_core::{field, Access};

use crate::current::OutputKind;
use crate::AmbController;

/// Value references: inputs 1.., outputs 10.., parameters 100.., drive (speed profile and
/// speed loop) 120...
/// Defaults of the table, by name.
pub mod defaults {
    /// Equal to the rotor's k1 = `amb.k`, so that the closed loop's natural frequency is the
    /// rotor's ω_n = √(k1/m) = 857 rad/s and η keeps its meaning.
    pub const KP: f64 = 2.467e6;
    /// Damping ratio ζ = kd / (2 √(kp m)) = 0.35 for m = 3.36 kg.
    pub const KD: f64 = 2000.0;
    /// Integral corner ki/kp = 40 rad/s, a decade and more below ω_n: removes the gravity sag
    /// m g / kp = 13 µm within about 0.1 s.
    pub const KI: f64 = 1.0e8;
    /// Derivative filter corner 1/Tf = 10^4 rad/s.
    pub const TF: f64 = 1.0e-4;
    pub const FMAX: f64 = 600.0;
    pub const T_FAIL: f64 = 0.6;
    pub const OMEGA_START: f64 = 0.0;
    /// η = 1.5 ω_n: the top of the paper's speed range.
    pub const OMEGA_END: f64 = 1285.0;
    pub const RAMP_T_START: f64 = 0.1;
    pub const RAMP_T_END: f64 = 0.5;

    // The speed loop (crate::speed): the plant is the rotor's spin, I_p Ω' = T − T_load with
    // I_p = 1e-3 kg m² (rotor.Ip, Table 1). PI gains for the closed-loop polynomial
    // I_p (s² + 2 ζ ω_s s + ω_s²) with ω_s = DRIVE_BANDWIDTH and ζ = 1 (critically damped: a
    // speed step overshoots by e^-2 = 13.5 % only through the PI zero, and a load step gives
    // no ringing). ω_s = 20 rad/s is 43 times below the AMB loop's 857 rad/s (the two loops
    // do not interact; the unbalance's torque m g e cos θ ≈ 1e-3 N m at Ω is filtered out)
    // and fast enough for the touchdown friction torque μ N R ≈ 0.015 · 1000 N · 9.7e-3 m
    // = 0.15 N m: a load step of T_L costs a peak speed error T_L / (e I_p ω_s) = 2.8 rad/s
    // (0.3 % of 857 rad/s) at t = 1/ω_s = 50 ms, and no steady-state error.

    /// The speed loop's design natural frequency ω_s, rad/s.
    pub const DRIVE_BANDWIDTH: f64 = 20.0;
    /// kp = 2 ζ ω_s I_p = 2 · 1 · 20 · 1e-3.
    pub const DRIVE_KP: f64 = 0.04;
    /// ki = ω_s² I_p = 400 · 1e-3.
    pub const DRIVE_KI: f64 = 0.4;
    /// The torque the default ramp needs, I_p (OMEGA_END − OMEGA_START) / (RAMP_T_END −
    /// RAMP_T_START) = 1e-3 · 1285 / 0.4 = 3.2 N m, plus the contact friction's 0.15 N m and
    /// room for the PI's corrections: 5 N m (a limit of 1–2 N m would leave the default ramp
    /// behind and saturated up to tFail).
    pub const DRIVE_TORQUE_MAX: f64 = 5.0;
    /// The rotor's polar inertia I_p (rotor.Ip) for the feed-forward I_p Ω_cmd'.
    pub const DRIVE_IP: f64 = 1.0e-3;

    // The current output (crate::current): the estimates equal the rotor FMUs' default
    // actuator (docs/actuator.md): k_i = 4 k_a i0 / g0² and k_s = 4 k_a i0² / g0³ for k_a =
    // 7.2e-6 N m²/A², i0 = 2.5 A, g0 = 6e-4 m. With kp they put the current limit 2.5 A at
    // |x| = 2.5 k_i / (kp + k_s) = 1.5e-4 m, half the clearance.

    /// k̂_i = 4 · 7.2e-6 · 2.5 / 6e-4² N/A.
    pub const KI_ESTIMATE: f64 = 200.0;
    /// k̂_s = 4 · 7.2e-6 · 2.5² / 6e-4³ N/m.
    pub const KS_ESTIMATE: f64 = 2.5e6 / 3.0;
}

/// The controller's one enumeration type: what it outputs.
pub const ENUMERATIONS: &[Enumeration] = &[OutputKind::ENUMERATION];

pub const UNITS: &[Unit] = &[
    si_units::METRE,
    si_units::SECOND,
    si_units::RADIAN_PER_SECOND,
    si_units::NEWTON,
    si_units::NEWTON_PER_METRE,
    si_units::NEWTON_SECOND_PER_METRE,
    si_units::unit("N/(m.s)", si(1, 0, -3, 0)),
    si_units::KILOGRAM_METRE2,
    si_units::NEWTON_METRE,
    si_units::NEWTON_METRE_SECOND_PER_RADIAN,
    si_units::unit("N.m/rad", si(1, 2, -2, -1)),
    si_units::AMPERE,
    si_units::NEWTON_PER_AMPERE,
];

pub const REAL_TYPES: &[RealType] = &[
    si_units::LENGTH,
    si_units::TIME,
    si_units::ANGULAR_VELOCITY,
    si_units::FORCE,
    si_units::SPRING_CONSTANT,
    si_units::DAMPING_CONSTANT,
    si_units::typed("Torque", "N.m"),
    si_units::typed("MomentOfInertia", "kg.m2"),
];

model_description::variable_table! {
    accessors: Access<AmbController>;
    // ---- inputs
    SENSOR_X = 1: real_input("sensor.x", "m", 0.0, "Measured rotor position x (connect to the rotor's rotor.x)").with_nominal(3e-4) => field!(Real, measured[0]),
    SENSOR_Y = 2: real_input("sensor.y", "m", 0.0, "Measured rotor position y (connect to the rotor's rotor.y)").with_nominal(3e-4) => field!(Real, measured[1]),
    SENSOR_OMEGA = 3: real_input("sensor.Omega", "rad/s", 0.0, "Measured spin speed, the speed loop's feedback (connect to the rotor's rotor.Omega in torque mode)").with_nominal(1e3) => field!(Real, measured[crate::SPEED]),
    // ---- outputs
    AMB_FX = 10: output(
        "amb.Fx",
        BaseType::Real,
        Some("N"),
        &[vr::SENSOR_X],
        "Commanded AMB force in x on the rotor: sat(kp e + ki int(e) + kd de/dt filtered), e = x0 - sensor.x; 0 from tFail on",
    ) => Access::RealOf(|c| c.force_output(0)),
    AMB_FY = 11: output(
        "amb.Fy",
        BaseType::Real,
        Some("N"),
        &[vr::SENSOR_Y],
        "Commanded AMB force in y on the rotor: sat(kp e + ki int(e) + kd de/dt filtered), e = y0 - sensor.y; 0 from tFail on",
    ) => Access::RealOf(|c| c.force_output(1)),
    DRIVE_OMEGA = 12: output(
        "drive.Omega",
        BaseType::Real,
        Some("rad/s"),
        &[],
        "Drive speed command: drive.OmegaStart until ramp.tStart, linear ramp to drive.OmegaEnd at ramp.tEnd, then constant (connect to the rotor's drive.Omega)",
    ) => Access::RealOf(|c| c.ramp.at(c.time)),
    POWERED = 13: output(
        "controller.powered",
        BaseType::Boolean,
        None,
        &[],
        "true before tFail; false from tFail on (power loss: zero forces and zero drive torque)",
    ) => Access::BooleanOf(|c| c.powered()),
    SATURATED = 14: output(
        "controller.saturated",
        BaseType::Boolean,
        None,
        &[vr::SENSOR_X, vr::SENSOR_Y],
        "A force command is clipped to +-Fmax (its integrator is then held when the error drives it further into saturation)",
    ) => Access::BooleanOf(|c| c.command(0).saturated || c.command(1).saturated),
    DRIVE_TORQUE = 15: output(
        "drive.torque",
        BaseType::Real,
        Some("N.m"),
        &[vr::SENSOR_OMEGA],
        "Drive torque command on the rotor: sat(drive.kp e + drive.ki int(e) + drive.Ip dOmega_cmd/dt) within +-drive.torqueMax, e = drive.Omega - sensor.Omega; 0 from tFail on (connect to the rotor's drive.torque, drive.mode = torque)",
    ) => Access::RealOf(|c| c.drive_torque().torque),
    DRIVE_SATURATED = 16: output(
        "drive.saturated",
        BaseType::Boolean,
        None,
        &[vr::SENSOR_OMEGA],
        "The drive torque command is clipped to +-drive.torqueMax (its integrator is then held when the speed error drives it further into saturation)",
    ) => Access::BooleanOf(|c| c.drive_torque().saturated),
    AMB_IX = 17: output(
        "amb.ix",
        BaseType::Real,
        Some("A"),
        &[vr::SENSOR_X],
        "Control current command in x for a current-driven actuator (controller.command = current): (F - amb.ksEstimate sensor.x) / amb.kiEstimate with F the force command; 0 when the controller outputs forces, and from tFail on (connect to the rotor's amb.ix, amb.actuator = currents)",
    ) => Access::RealOf(|c| c.current_output(0)),
    AMB_IY = 18: output(
        "amb.iy",
        BaseType::Real,
        Some("A"),
        &[vr::SENSOR_Y],
        "Control current command in y for a current-driven actuator (controller.command = current): (F - amb.ksEstimate sensor.y) / amb.kiEstimate with F the force command; 0 when the controller outputs forces, and from tFail on",
    ) => Access::RealOf(|c| c.current_output(1)),
    // ---- parameters
    KP = 100: real_parameter(
        "kp", Variability::Tunable,
        "N/m",
        defaults::KP,
        Some(0.0),
        "Proportional gain (equivalent bearing stiffness) of both axes",
    ) => field!(Real, gains.kp),
    KD = 101: real_parameter(
        "kd", Variability::Tunable,
        "N.s/m",
        defaults::KD,
        Some(0.0),
        "Derivative gain (equivalent bearing damping) of both axes",
    ) => field!(Real, gains.kd),
    KI = 102: real_parameter(
        "ki", Variability::Tunable,
        "N/(m.s)",
        defaults::KI,
        Some(0.0),
        "Integral gain of both axes",
    ) => field!(Real, gains.ki),
    TF = 103: real_parameter(
        "Tf", Variability::Fixed,
        "s",
        defaults::TF,
        Some(0.0),
        "Time constant of the first-order filter of the derivative term, kd s / (Tf s + 1); > 0",
    ) => field!(Real, gains.filter_time),
    X0 = 104: real_parameter(
        "x0", Variability::Tunable,
        "m",
        0.0,
        None,
        "Position set point x",
    ) => field!(Real, set_point[0]),
    Y0 = 105: real_parameter(
        "y0", Variability::Tunable,
        "m",
        0.0,
        None,
        "Position set point y",
    ) => field!(Real, set_point[1]),
    FMAX = 106: real_parameter(
        "Fmax", Variability::Tunable,
        "N",
        defaults::FMAX,
        Some(0.0),
        "Force saturation: each axis' command is clipped to [-Fmax, Fmax]",
    ) => field!(Real, gains.force_limit),
    T_FAIL = 107: real_parameter(
        "tFail", Variability::Tunable,
        "s",
        defaults::T_FAIL,
        None,
        "Failure time: from the first communication point t >= tFail on, both force commands are 0 (power loss)",
    ) => field!(Real, fail_time),
    OUTPUT = 108: enum_parameter(
        "controller.command",
        enumeration_index(ENUMERATIONS, OutputKind::ENUMERATION.name),
        OutputKind::Force.code(),
        "What the controller commands: force = 1 (amb.Fx, amb.Fy for the rotor's spring-damper AMB model's force inputs), current = 2 (amb.ix, amb.iy for its current-driven actuator, amb.actuator = currents)",
    ) => field!(Integer, output),
    KI_ESTIMATE = 109: real_parameter(
        "amb.kiEstimate", Variability::Tunable,
        "N/A",
        defaults::KI_ESTIMATE,
        Some(0.0),
        "The current output's estimate of the actuator's current gain k_i (> 0): amb.ix = (F - amb.ksEstimate sensor.x) / amb.kiEstimate",
    ) => field!(Real, conversion.gain),
    KS_ESTIMATE = 110: real_parameter(
        "amb.ksEstimate", Variability::Tunable,
        "N/m",
        defaults::KS_ESTIMATE,
        Some(0.0),
        "The current output's estimate of the actuator's negative stiffness k_s (>= 0), compensated in the current command",
    ) => field!(Real, conversion.negative_stiffness),
    OMEGA_START = 120: real_parameter(
        "drive.OmegaStart", Variability::Tunable,
        "rad/s",
        defaults::OMEGA_START,
        None,
        "Drive speed command drive.Omega before ramp.tStart (the ramp's start value)",
    ) => field!(Real, ramp.omega_start),
    OMEGA_END = 121: real_parameter(
        "drive.OmegaEnd", Variability::Tunable,
        "rad/s",
        defaults::OMEGA_END,
        None,
        "Drive speed command drive.Omega from ramp.tEnd on (the ramp's end value)",
    ) => field!(Real, ramp.omega_end),
    RAMP_T_START = 122: real_parameter(
        "ramp.tStart", Variability::Tunable,
        "s",
        defaults::RAMP_T_START,
        None,
        "Start of the drive speed ramp from drive.OmegaStart",
    ) => field!(Real, ramp.t_start),
    RAMP_T_END = 123: real_parameter(
        "ramp.tEnd", Variability::Tunable,
        "s",
        defaults::RAMP_T_END,
        None,
        "End of the drive speed ramp, reaching drive.OmegaEnd (>= ramp.tStart)",
    ) => field!(Real, ramp.t_end),
    DRIVE_KP = 124: real_parameter(
        "drive.kp", Variability::Tunable,
        "N.m.s/rad",
        defaults::DRIVE_KP,
        Some(0.0),
        "Proportional gain of the speed loop (2 zeta omega_s Ip: omega_s = 20 rad/s, zeta = 1 for Ip = 1e-3 kg m2)",
    ) => field!(Real, drive.kp),
    DRIVE_KI = 125: real_parameter(
        "drive.ki", Variability::Tunable,
        "N.m/rad",
        defaults::DRIVE_KI,
        Some(0.0),
        "Integral gain of the speed loop (omega_s^2 Ip): no steady-state speed error under a constant load torque",
    ) => field!(Real, drive.ki),
    DRIVE_TORQUE_MAX = 126: real_parameter(
        "drive.torqueMax", Variability::Tunable,
        "N.m",
        defaults::DRIVE_TORQUE_MAX,
        Some(0.0),
        "Drive torque saturation: drive.torque is clipped to [-drive.torqueMax, drive.torqueMax]",
    ) => field!(Real, drive.torque_limit),
    DRIVE_IP = 127: real_parameter(
        "drive.Ip", Variability::Tunable,
        "kg.m2",
        defaults::DRIVE_IP,
        Some(0.0),
        "Inertia of the speed loop's feed-forward drive.Ip dOmega_cmd/dt (the rotor's rotor.Ip; 0 = no feed-forward)",
    ) => field!(Real, drive.inertia),
}

declare_interface!();

/// Everything of the description besides the tables.
pub const fn model_info() -> ModelInfo {
    // Alone it only shows its open-loop output for the held default inputs; the closed loop
    // with RotorAuxBearing is in docs/closed-loop.md. The step is the closed loop's
    // communication step (docs/communication-step.md).
    ModelInfo::project(
        "AmbController",
        "PID position controller of an AMB-levitated rotor (per axis x and y, filtered derivative, force saturation, power loss at tFail) with a drive-speed ramp command and a speed loop commanding the drive torque (also 0 from tFail on); pairs with RotorAuxBearing (amb.active = false; drive.mode = torque for the torque command)",
        "AmbController build.rs (model_description crate)",
        DefaultExperiment::new(0.0, 0.8, 5e-5, 1e-8),
        REAL_TYPES,
    )
}
