//! How each row of the variable table ([`crate::interface`]) reaches the model: the
//! [`Binding`] that the row carries after its `=>`. [`RotorFmu`](super::RotorFmu)'s getters
//! and setters look the binding up by value reference and do what its kind says; no other
//! code knows which field a value reference means.

use crate::interface::{
    self, bearing_mount, contact_law, drive_mode, friction_model, race_model, solver_method,
};
use crate::model::system::state;
use crate::model::{
    ContactLaw, DriveMode, FrictionModel, Inputs, Mount, Outputs, Parameters, RaceModel, Ramp,
};
use crate::solver::{Method, SolverSettings};
use model_description::RowIndex;

/// Where a variable lives, by kind. The function pointers name one field each: a new
/// variable of an existing kind needs no code besides its row.
#[derive(Clone, Copy)]
pub enum Binding {
    /// A continuous Real input, held as a ramp (value and slope, for input derivatives).
    Input(fn(&mut Inputs) -> &mut Ramp),
    /// A Boolean input.
    Switch(fn(&mut Inputs) -> &mut bool),
    /// A Real parameter of the physics.
    Parameter(fn(&mut Parameters) -> &mut f64),
    /// A Real setting of the integrator.
    Setting(fn(&mut SolverSettings) -> &mut f64),
    /// An enumeration parameter of the physics.
    Choice(Choice),
    /// An enumeration setting of the integrator.
    SettingChoice(SettingChoice),
    /// A continuous state: its index in the state vector ([`state`]).
    State(usize),
    /// A Real output.
    Output(fn(&Outputs) -> f64),
    /// A Boolean output.
    Flag(fn(&Outputs) -> bool),
    /// An Integer output (a counter).
    Count(fn(&Outputs) -> u64),
    /// A `der(...)` variable: its index in the Model Exchange state vector (the states of
    /// [`state`], then the energies [`ME_FRICTION_ENERGY`] to [`ME_MOUNT_DAMPING_ENERGY`]).
    Derivative(usize),
}

/// An enumeration parameter: its integer code and how a code is set (refused, naming the
/// variable and the allowed codes, when it is not one of them).
#[derive(Clone, Copy)]
pub struct Choice {
    pub get: fn(&Parameters) -> i32,
    pub set: fn(&mut Parameters, i32) -> Result<(), String>,
}

/// An enumeration setting of the integrator, like [`Choice`].
#[derive(Clone, Copy)]
pub struct SettingChoice {
    pub get: fn(&SolverSettings) -> i32,
    pub set: fn(&mut SolverSettings, i32) -> Result<(), String>,
}

const SOLVER_METHODS: [(i32, Method, &str); 2] = [
    (solver_method::DOPRI5, Method::Dopri5, "dopri5"),
    (solver_method::DOP853, Method::Dop853, "dop853"),
];

/// `solver.method`.
pub const SOLVER_METHOD: SettingChoice = SettingChoice {
    get: |s| enum_code(&SOLVER_METHODS, &s.method),
    set: |s, code| {
        s.method = enum_value("solver.method", code, &SOLVER_METHODS)?;
        Ok(())
    },
};

/// Index of `energy.friction` in the Model Exchange state vector.
pub const ME_FRICTION_ENERGY: usize = state::COUNT;
/// Index of `energy.contactDamping` in the Model Exchange state vector.
pub const ME_CONTACT_DAMPING_ENERGY: usize = state::COUNT + 1;
/// Index of `energy.raceDrag` in the Model Exchange state vector.
pub const ME_RACE_DRAG_ENERGY: usize = state::COUNT + 2;
/// Index of `energy.drive` in the Model Exchange state vector.
pub const ME_DRIVE_ENERGY: usize = state::COUNT + 3;
/// Index of `energy.ambInput` in the Model Exchange state vector.
pub const ME_AMB_INPUT_ENERGY: usize = state::COUNT + 4;
/// Index of `energy.ambDamping` in the Model Exchange state vector.
pub const ME_AMB_DAMPING_ENERGY: usize = state::COUNT + 5;
/// Index of `energy.mountDamping` in the Model Exchange state vector.
pub const ME_MOUNT_DAMPING_ENERGY: usize = state::COUNT + 6;
/// Number of energies among the Model Exchange states.
pub const ME_ENERGIES: usize = 7;
/// Length of the Model Exchange state vector: the eleven mechanical states and seven energies.
pub const ME_STATES: usize = state::COUNT + ME_ENERGIES;
const _: () = assert!(ME_STATES == interface::ME_STATE_COUNT);

const CONTACT_LAWS: [(i32, ContactLaw, &str); 2] = [
    (contact_law::LINEAR, ContactLaw::PiecewiseLinear, "linear"),
    (contact_law::HERTZ, ContactLaw::Hertz, "hertz"),
];
const MOUNTS: [(i32, Mount, &str); 2] = [
    (bearing_mount::FIXED, Mount::Fixed, "fixed"),
    (bearing_mount::COMPLIANT, Mount::Compliant, "compliant"),
];

/// `contact.law`.
pub const CONTACT_LAW: Choice = Choice {
    get: |p| enum_code(&CONTACT_LAWS, &p.contact_law),
    set: |p, code| {
        p.contact_law = enum_value("contact.law", code, &CONTACT_LAWS)?;
        Ok(())
    },
};

const RACE_MODELS: [(i32, RaceModel, &str); 2] = [
    (race_model::FIXED, RaceModel::Fixed, "fixed"),
    (race_model::ROTATING, RaceModel::Rotating, "rotating"),
];
const FRICTION_MODELS: [(i32, FrictionModel, &str); 2] = [
    (
        friction_model::REGULARISED,
        FrictionModel::Regularised,
        "regularised",
    ),
    (
        friction_model::STICK_SLIP,
        FrictionModel::StickSlip,
        "stickSlip",
    ),
];

/// `race.motion`.
pub const RACE_MODEL: Choice = Choice {
    get: |p| enum_code(&RACE_MODELS, &p.race_model),
    set: |p, code| {
        p.race_model = enum_value("race.motion", code, &RACE_MODELS)?;
        Ok(())
    },
};

/// `contact.frictionModel`.
pub const FRICTION_MODEL: Choice = Choice {
    get: |p| enum_code(&FRICTION_MODELS, &p.friction_model),
    set: |p, code| {
        p.friction_model = enum_value("contact.frictionModel", code, &FRICTION_MODELS)?;
        Ok(())
    },
};

const DRIVE_MODES: [(i32, DriveMode, &str); 2] = [
    (drive_mode::SPEED, DriveMode::Speed, "speed"),
    (drive_mode::TORQUE, DriveMode::Torque, "torque"),
];

/// `drive.mode`.
pub const DRIVE_MODE: Choice = Choice {
    get: |p| enum_code(&DRIVE_MODES, &p.drive_mode),
    set: |p, code| {
        p.drive_mode = enum_value("drive.mode", code, &DRIVE_MODES)?;
        Ok(())
    },
};

/// `bearing.mount`.
pub const MOUNT: Choice = Choice {
    get: |p| enum_code(&MOUNTS, &p.mount),
    set: |p, code| {
        p.mount = enum_value("bearing.mount", code, &MOUNTS)?;
        Ok(())
    },
};

/// The FMU's integer code of an enumeration value.
fn enum_code<T: PartialEq>(options: &[(i32, T, &str)], wanted: &T) -> i32 {
    options
        .iter()
        .find(|(_, t, _)| t == wanted)
        .map_or(0, |(v, _, _)| *v)
}

fn enum_value<T: Copy>(name: &str, value: i32, options: &[(i32, T, &str)]) -> Result<T, String> {
    options
        .iter()
        .find(|(v, _, _)| *v == value)
        .map(|(_, t, _)| *t)
        .ok_or_else(|| {
            let list: Vec<String> = options
                .iter()
                .map(|(v, _, n)| format!("{v} ({n})"))
                .collect();
            format!("{name} = {value} is not one of {}", list.join(", "))
        })
}

/// Value reference → row, checked at compile time (unique, below 512).
const INDEX: RowIndex<512> = RowIndex::new(interface::VARIABLES);

/// The binding of value reference `vr` (the glue only passes value references of the table).
pub fn of(vr: u32) -> Option<Binding> {
    INDEX.row(vr).map(|row| interface::ACCESSORS[row])
}
