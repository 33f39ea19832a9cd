//! A study case: parameters, drive speed, solver settings and the initial state, and the
//! table of every parameter a study can set or sweep by its FMU variable name.

use std::f64::consts::TAU;

use rotor_aux_bearing::model::system::state;
use rotor_aux_bearing::model::{
    ContactLaw, DriveMode, FrictionModel, Inputs, Mount, Parameters, RaceModel, Ramp, State,
};
use rotor_aux_bearing::simulation::{SetupError, Simulation};
use rotor_aux_bearing::solver::SolverSettings;

/// Everything that defines a run except what is swept or ramped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Case {
    pub params: Parameters,
    /// Inputs; `drive_speed` is the constant drive speed Ω (rad/s) of a fixed-speed study.
    pub inputs: Inputs,
    pub settings: SolverSettings,
    /// Initial state at t = 0 (SI, state order of [`state`]).
    pub initial: State,
}

impl Default for Case {
    fn default() -> Self {
        Case {
            params: Parameters::default(),
            inputs: Inputs::default(),
            settings: SolverSettings::default(),
            initial: [0.0; state::COUNT],
        }
    }
}

impl Case {
    /// η = Ω/ω_n of the constant drive speed.
    pub fn eta(&self) -> f64 {
        self.inputs.drive_speed.value / self.params.natural_frequency()
    }

    /// Set the constant drive speed from η.
    pub fn set_eta(&mut self, eta: f64) {
        self.set_drive_speed(self.params.drive_speed_for(eta));
    }

    /// Set the constant drive speed Ω (rad/s); in torque mode also the spin state's start.
    pub fn set_drive_speed(&mut self, omega: f64) {
        self.inputs.drive_speed = Ramp::constant(omega);
        if self.params.drive_mode == DriveMode::Torque {
            self.initial[state::OMEGA] = omega;
        }
    }

    /// Forcing period 2π/Ω (s) of the constant drive speed.
    pub fn forcing_period(&self) -> f64 {
        TAU / self.inputs.drive_speed.value
    }

    /// Run the case in torque mode (`drive.mode = torque`) with the constant drive torque
    /// `torque` (N m), the spin state `rotor.Omega` starting at the drive speed Ω (which
    /// then is the initial spin only: η and the forcing period of the case are the start's).
    pub fn set_torque_mode(&mut self, torque: f64) {
        self.params.drive_mode = DriveMode::Torque;
        self.inputs.drive_torque = Ramp::constant(torque);
        self.set_drive_speed(self.inputs.drive_speed.value);
    }

    /// A simulation from the initial state at t = 0.
    pub fn start(&self) -> Result<Simulation, SetupError> {
        Simulation::new(self.params, self.inputs, self.settings, 0.0, self.initial)
    }

    /// Set a parameter (or `eta`) by its FMU variable name, SI units.
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), String> {
        if name == "eta" || name == "nd.eta" {
            self.set_eta(value);
            return Ok(());
        }
        if name == "drive.Omega" {
            self.set_drive_speed(value);
            return Ok(());
        }
        let eta = self.eta();
        let entry = PARAMETERS.iter().find(|p| p.name == name).ok_or_else(|| {
            format!(
                "unknown parameter {name:?}; known: eta, drive.Omega, {}",
                names()
            )
        })?;
        (entry.set)(&mut self.params, value);
        // η stays what it was when ω_n changes (rotor.m, amb.k): the sweep variable is η.
        if name == "rotor.m" || name == "amb.k" {
            self.set_eta(eta);
        }
        self.params.validate().map_err(|e| e.to_string())
    }

    /// Read a parameter (or `eta`) by name.
    pub fn get(&self, name: &str) -> Option<f64> {
        match name {
            "eta" | "nd.eta" => Some(self.eta()),
            "drive.Omega" => Some(self.inputs.drive_speed.value),
            _ => PARAMETERS
                .iter()
                .find(|p| p.name == name)
                .map(|p| (p.get)(&self.params)),
        }
    }
}

/// A real parameter that studies can set or sweep.
pub struct ParameterEntry {
    /// FMU variable name (docs/interface.md).
    pub name: &'static str,
    pub unit: &'static str,
    pub set: fn(&mut Parameters, f64),
    pub get: fn(&Parameters) -> f64,
}

macro_rules! entry {
    ($name:literal, $unit:literal, $($field:tt)+) => {
        ParameterEntry {
            name: $name,
            unit: $unit,
            set: |p, v| p.$($field)+ = v,
            get: |p| p.$($field)+,
        }
    };
}

/// Every real parameter of docs/interface.md (the enums `contact.law`, `bearing.mount`,
/// `race.motion` and `contact.frictionModel` are not sweepable).
pub const PARAMETERS: [ParameterEntry; 21] = [
    entry!("rotor.m", "kg", mass),
    entry!("rotor.e", "m", eccentricity),
    entry!("rotor.R", "m", contact_radius),
    entry!("rotor.Ip", "kg m^2", polar_inertia),
    entry!("amb.k", "N/m", amb_stiffness),
    entry!("amb.d", "N s/m", amb_damping),
    entry!("clearance", "m", clearance),
    entry!("gravity", "m/s^2", gravity),
    entry!("contact.kc", "N/m", linear_stiffness),
    entry!("contact.kH", "N/m^1.5", hertz_stiffness),
    entry!("contact.alpha", "s/m", hunt_crossley_alpha),
    entry!("contact.mu", "1", friction_coefficient),
    entry!("contact.vSlip", "m/s", slip_regularisation),
    entry!("bearing.m", "kg", bearing_mass),
    entry!("bearing.k", "N/m", mount_stiffness),
    entry!("bearing.d", "N s/m", mount_damping),
    entry!("bearing.xs", "m", misalignment[0]),
    entry!("bearing.ys", "m", misalignment[1]),
    entry!("race.J", "kg m^2", race_inertia),
    entry!("race.dragViscous", "N m s/rad", race_drag_viscous),
    entry!("race.dragCoulomb", "N m", race_drag_coulomb),
];

fn names() -> String {
    PARAMETERS
        .iter()
        .map(|p| p.name)
        .collect::<Vec<_>>()
        .join(", ")
}

/// The contact law by its docs/interface.md enumeration name.
pub fn contact_law_named(name: &str) -> Result<ContactLaw, String> {
    match name {
        "hertz" | "2" => Ok(ContactLaw::Hertz),
        "linear" | "1" => Ok(ContactLaw::PiecewiseLinear),
        _ => Err(format!("contact.law {name:?}: expected hertz or linear")),
    }
}

/// The mount by its docs/interface.md enumeration name.
pub fn mount_named(name: &str) -> Result<Mount, String> {
    match name {
        "fixed" | "1" => Ok(Mount::Fixed),
        "compliant" | "2" => Ok(Mount::Compliant),
        _ => Err(format!(
            "bearing.mount {name:?}: expected fixed or compliant"
        )),
    }
}

/// The race's motion by its FMU enumeration name (`race.motion`: fixed = 1, rotating = 2).
pub fn race_motion_named(name: &str) -> Result<RaceModel, String> {
    match name {
        "fixed" | "1" => Ok(RaceModel::Fixed),
        "rotating" | "2" => Ok(RaceModel::Rotating),
        _ => Err(format!(
            "race.motion {name:?}: expected fixed or rotating (or 1, 2)"
        )),
    }
}

/// The friction law by its FMU enumeration name (`contact.frictionModel`: regularised = 1,
/// stickSlip = 2).
pub fn friction_model_named(name: &str) -> Result<FrictionModel, String> {
    match name {
        "regularised" | "1" => Ok(FrictionModel::Regularised),
        "stickSlip" | "2" => Ok(FrictionModel::StickSlip),
        _ => Err(format!(
            "contact.frictionModel {name:?}: expected regularised or stickSlip (or 1, 2)"
        )),
    }
}

/// The FMU enumeration name of the race's motion.
pub fn race_motion_name(model: RaceModel) -> &'static str {
    match model {
        RaceModel::Fixed => "fixed",
        RaceModel::Rotating => "rotating",
    }
}

/// The FMU enumeration name of the friction law.
pub fn friction_model_name(model: FrictionModel) -> &'static str {
    match model {
        FrictionModel::Regularised => "regularised",
        FrictionModel::StickSlip => "stickSlip",
    }
}

/// A short label of the contact law for file contents.
pub fn contact_law_name(law: ContactLaw) -> &'static str {
    match law {
        ContactLaw::Hertz => "hertz",
        ContactLaw::PiecewiseLinear => "linear",
    }
}

/// The first time ≥ `t` at which the unbalance phase θ is a multiple of 2π, for the constant
/// drive speed `omega` (rad/s), given θ at `t`: the stroboscopic (Poincaré) section is θ ≡ 0.
pub fn next_section_time(t: f64, theta: f64, omega: f64) -> f64 {
    let phase = theta.rem_euclid(TAU);
    let to_go = if phase < 1e-12 * TAU || TAU - phase < 1e-12 * TAU {
        0.0
    } else {
        TAU - phase
    };
    t + to_go / omega
}
