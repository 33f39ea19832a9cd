//! Set-ups that more than one test runs (docs/two-planes.md sections 5, 6 and 8): each a
//! [`Scenario`] of the physics, which the crate's tests integrate in-process and the FMU's
//! tests set through the C ABI by the variable table's names ([`Scenario::fmu_settings`]), so
//! that a set-up is written once. [`symmetric_reduction`] is MODEL.md row 22's map from the
//! planar rotor's parameters to the symmetric two-plane rotor's.

use fmi_core::{access, Access, CoSimModel};
use rotor_aux_bearing::model::{DriveMode, FrictionModel, RaceModel};
use rotor_aux_bearing::solver::SolverSettings;

pub use fmi_core::access::Value;

use crate::fmu::RotorTwoBearings;
use crate::parameters::{Parameters, A, B};
use crate::rotor::Inputs;
use crate::state::{State, N, OMEGA, Y};

/// One variable set before initialization: its name, value reference and value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setting {
    pub name: &'static str,
    pub vr: u32,
    pub value: Value,
}

/// A run of the physics: its parameters, inputs, start state, the integrator's relative
/// tolerance and how long it lasts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scenario {
    pub params: Parameters,
    pub inputs: Inputs,
    pub start: State,
    /// `solver.rtol`.
    pub rtol: f64,
    /// The run's length (s).
    pub duration: f64,
}

impl Scenario {
    /// The integrator's settings: the defaults with [`Scenario::rtol`].
    pub fn settings(&self) -> SolverSettings {
        SolverSettings {
            rtol: self.rtol,
            ..SolverSettings::default()
        }
    }

    /// The scenario as the RotorTwoBearings FMU's settings before initialization: every
    /// settable variable (parameter, input, start state, `solver.rtol`) whose value differs
    /// from its start value, by name (INTERFACE.md, "The two-plane FMU"), in table order.
    /// Checked by setting them, through the table's own setters, on a fresh model: its physics
    /// parameters, inputs, start state and tolerance must be the scenario's, or the error says
    /// which are not (as when the two bearings differ in a choice the FMU makes for both:
    /// `contact.law`, `contact.vSlip`, `contact.frictionModel`, `race.motion`).
    pub fn fmu_settings(&self) -> Result<Vec<Setting>, String> {
        let reference = RotorTwoBearings::new();
        let mut model = reference.clone();
        let p = self.params;
        let shared = |what: &str, a, b| match a == b {
            true => Ok(()),
            false => Err(format!(
                "the FMU sets {what} for both bearings: {a} and {b}"
            )),
        };
        let [pa, pb] = p.bearing.map(|b| b.params);
        shared("contact.law", pa.contact_law.code(), pb.contact_law.code())?;
        shared(
            "contact.frictionModel",
            pa.friction_model.code(),
            pb.friction_model.code(),
        )?;
        shared("race.motion", pa.race_model.code(), pb.race_model.code())?;
        if pa.slip_regularisation != pb.slip_regularisation {
            return Err("the FMU sets contact.vSlip for both bearings".into());
        }
        if self.inputs.drive.slope != 0.0 {
            return Err("drive.Omega is set as a constant, not a ramp".into());
        }
        model.params = p;
        model.contact_law = pa.contact_law.code();
        model.slip_regularisation = pa.slip_regularisation;
        model.friction_model = pa.friction_model.code();
        model.race_motion = pa.race_model.code();
        model.mount = p.bearing.map(|b| b.params.mount.code());
        model.drive_mode = p.drive_mode.code();
        model.omega = self.inputs.drive.omega;
        model.drive_torque = self.inputs.drive_torque;
        model.amb_force = self.inputs.amb_force.map(|f| [f.x, f.y]);
        model.start = self.start;
        model.settings.rtol = self.rtol;
        let mut settings = Vec::new();
        for row in RotorTwoBearings::variables() {
            let value = match RotorTwoBearings::access(row.value_reference) {
                Some(Access::Real { get, .. }) => Value::Real(get(&model)),
                Some(Access::Integer { get, .. }) => Value::Integer(get(&model)),
                Some(Access::Boolean { get, .. }) => Value::Boolean(get(&model)),
                _ => continue,
            };
            let start = match RotorTwoBearings::access(row.value_reference) {
                Some(Access::Real { get, .. }) => Value::Real(get(&reference)),
                Some(Access::Integer { get, .. }) => Value::Integer(get(&reference)),
                Some(Access::Boolean { get, .. }) => Value::Boolean(get(&reference)),
                _ => continue,
            };
            if value != start {
                settings.push(Setting {
                    name: row.name,
                    vr: row.value_reference,
                    value,
                });
            }
        }
        // The check: the settings, set by name on a fresh model, give this scenario.
        let mut fresh = RotorTwoBearings::new();
        for s in &settings {
            access::set(&mut fresh, s.vr, s.value)?;
        }
        let got = fresh.physics()?;
        if got != p {
            return Err(format!(
                "the FMU's table cannot hold these parameters: {p:?} set as {got:?}"
            ));
        }
        if fresh.start != self.start || fresh.settings.rtol != self.rtol {
            return Err("the start state or solver.rtol did not take".into());
        }
        let inputs = (fresh.omega, fresh.drive_torque, fresh.amb_force);
        if inputs != (model.omega, model.drive_torque, model.amb_force) {
            return Err("the inputs did not take".into());
        }
        Ok(settings)
    }
}

/// The stick–slip spin-up on the bearings of `params` (MODEL.md row 28's stick–slip case,
/// docs/two-planes.md section 5): torque mode with no drive torque, gravity 9.81 m/s², both
/// AMBs off, no static or couple unbalance (e = χ = 0), rotating races, the stick–slip law;
/// released at rest 1 µm above bearing A's race (1 µm inside the clearance below the centre)
/// spinning at Ω0 = 300 rad/s; 0.08 s at rtol 1e-11. The friction spins the races up and
/// brakes the spin until the contacts stick: a settled rotor, not a chaotic drop. The rest of
/// `params` (the stations, the races' inertia, the contact law) is kept.
pub fn stick_slip_spin_up(mut params: Parameters) -> Scenario {
    params.drive_mode = DriveMode::Torque;
    params.gravity = 9.81;
    params.eccentricity = 0.0;
    params.couple_angle = 0.0;
    for amb in &mut params.amb {
        amb.active = false;
    }
    for b in &mut params.bearing {
        b.params.race_model = RaceModel::Rotating;
        b.params.friction_model = FrictionModel::StickSlip;
    }
    let mut start = [0.0; N];
    start[OMEGA] = 300.0;
    start[Y] = -(params.bearing[A].params.clearance - 1e-6);
    Scenario {
        params,
        // drive.torque = 0 (drive.Omega is not used in torque mode).
        inputs: Inputs::default(),
        start,
        rtol: 1e-11,
        duration: 0.08,
    }
}

/// MODEL.md row 28's stick–slip case (`models/rotor_two_bearings/tests/torque_mode.rs` and,
/// through the C ABI, `fmu/rotor_two_bearings/tests/fmi2_bearing_choices.rs`):
/// [`stick_slip_spin_up`] of the default rotor with the bearings at z_1 = −0.08 and
/// z_2 = +0.16 m (they carry 2/3 and 1/3 of the weight, so their races catch up at different
/// times) and a light race ring, J = 2e-7 kg m² each (so that they catch up within the run).
pub fn row_28_stick_slip() -> Scenario {
    let mut p = Parameters::default();
    p.bearing[A].z = -0.08;
    p.bearing[B].z = 0.16;
    for b in &mut p.bearing {
        b.params.race_inertia = 2e-7;
    }
    stick_slip_spin_up(p)
}

/// MODEL.md row 22's symmetric two-plane rotor for the planar parameters `planar`: the default
/// stations (z_A = −z_B, z_1 = −z_2, asserted), χ = 0, the planar gravity, drive mode,
/// eccentricity and bearing, with in each plane kH/2, kc/2, m_b/2, k2/2, d2/2, J/2, b/2, T_c/2
/// (c, α, μ, R, the laws and choices as planar) and each AMB k1/2, d1/2 (the defaults, asserted)
/// and active as `amb_active` (the planar `amb.active` is an input, not a parameter).
pub fn symmetric_reduction(
    planar: &rotor_aux_bearing::model::Parameters,
    amb_active: bool,
) -> Parameters {
    let mut p = Parameters {
        gravity: planar.gravity,
        drive_mode: planar.drive_mode,
        couple_angle: 0.0,
        eccentricity: planar.eccentricity,
        ..Parameters::default()
    };
    for amb in &mut p.amb {
        amb.active = amb_active;
    }
    assert_eq!(p.bearing[A].z, -p.bearing[B].z);
    assert_eq!(p.amb[A].z, -p.amb[B].z);
    assert_eq!(p.amb[A].stiffness, 0.5 * planar.amb_stiffness);
    assert_eq!(p.amb[A].damping, 0.5 * planar.amb_damping);
    assert_eq!(p.mass, planar.mass);
    assert_eq!(p.polar_inertia, planar.polar_inertia);
    for b in &mut p.bearing {
        b.params = planar.bearing;
        b.params.hertz_stiffness = 0.5 * planar.hertz_stiffness;
        b.params.linear_stiffness = 0.5 * planar.linear_stiffness;
        b.params.bearing_mass = 0.5 * planar.bearing_mass;
        b.params.mount_stiffness = 0.5 * planar.mount_stiffness;
        b.params.mount_damping = 0.5 * planar.mount_damping;
        b.params.race_inertia = 0.5 * planar.race_inertia;
        b.params.race_drag_viscous = 0.5 * planar.race_drag_viscous;
        b.params.race_drag_coulomb = 0.5 * planar.race_drag_coulomb;
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Row 28's scenario as FMU settings: the choices and values it changes, by name, and
    /// nothing else (everything else is the table's start value).
    #[test]
    fn row_28_stick_slip_as_fmu_settings() {
        let s = row_28_stick_slip();
        let settings = s.fmu_settings().expect("the table holds it");
        let names: Vec<&str> = settings.iter().map(|s| s.name).collect();
        let value = |name| settings.iter().find(|s| s.name == name).map(|s| s.value);
        for name in [
            "drive.mode",
            "race.motion",
            "contact.frictionModel",
            "bearingA.z",
            "bearingB.z",
            "bearingA.race.J",
            "bearingB.race.J",
            "rotor.e",
            "gravity",
            "ambA.active",
            "ambB.active",
            "rotor.y",
            "rotor.Omega",
            "solver.rtol",
        ] {
            assert!(names.contains(&name), "{name} missing from {names:?}");
        }
        assert_eq!(value("rotor.Omega"), Some(Value::Real(300.0)));
        assert_eq!(value("ambA.active"), Some(Value::Boolean(false)));
    }

    /// A choice the FMU makes for both bearings cannot differ between them.
    #[test]
    fn bearings_with_different_shared_choices_are_refused() {
        let mut s = row_28_stick_slip();
        s.params.bearing[B].params.friction_model = FrictionModel::Regularised;
        let err = s.fmu_settings().expect_err("refused");
        assert!(err.contains("contact.frictionModel"), "{err}");
    }

    /// Row 22's reduction of the planar defaults halves exactly the per-bearing parameters
    /// and keeps the rest.
    #[test]
    fn symmetric_reduction_halves_the_bearing() {
        let planar = rotor_aux_bearing::model::Parameters::default();
        let p = symmetric_reduction(&planar, true);
        for b in &p.bearing {
            assert_eq!(b.params.hertz_stiffness, 0.5 * planar.hertz_stiffness);
            assert_eq!(b.params.race_inertia, 0.5 * planar.race_inertia);
            assert_eq!(b.params.clearance, planar.clearance);
            assert_eq!(b.params.friction_model, planar.friction_model);
        }
        assert_eq!(p.couple_angle, 0.0);
    }
}
