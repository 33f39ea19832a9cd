//! How each row of the variable table ([`crate::interface`]) reaches the model: the
//! [`Binding`] that the row carries after its `=>`. [`RotorFmu`](super::RotorFmu)'s getters
//! and setters look the binding up by value reference and do what its kind says; no other
//! code knows which field a value reference means.

use crate::interface;
use crate::model::system::state;
use crate::model::{Inputs, Outputs, Parameters, Ramp};
use crate::solver::SolverSettings;
use model_description::RowIndex;

/// Where a variable lives, by kind. The function pointers name one field each: a new
/// variable of an existing kind needs no code besides its row.
#[derive(Clone, Copy)]
pub enum Binding {
    /// A continuous Real input, held as a ramp (value and slope, for input derivatives).
    Input(fn(&mut Inputs) -> &mut Ramp),
    /// A Boolean input.
    Switch(fn(&mut Inputs) -> &mut bool),
    /// A Real parameter of the physics, and whether its row's `min` is exclusive (the
    /// parameter must exceed it) or inclusive ([`Parameters::validate`]).
    Parameter(fn(&mut Parameters) -> &mut f64, Min),
    /// A Real setting of the integrator.
    Setting(fn(&mut SolverSettings) -> &mut f64),
    /// An enumeration parameter of the physics.
    Choice(Choice),
    /// `rotor.startLevitated`: the initial state is the AMB's steady orbit
    /// ([`crate::model::levitated`]), computed at initialization.
    StartLevitated,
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

/// Whether a Real parameter's row `min` is a bound it may take (`min="0"` and `>= 0`) or
/// one it must exceed (`min="0"` and `> 0`: a mass, a stiffness).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Min {
    Inclusive,
    Exclusive,
}

/// An enumeration parameter: its integer code and how a code is set (refused, naming the
/// variable, given as the second argument, and the allowed codes, when it is not one of them).
#[derive(Clone, Copy)]
pub struct Choice {
    pub get: fn(&Parameters) -> i32,
    pub set: fn(&mut Parameters, &str, i32) -> Result<(), String>,
}

/// An enumeration setting of the integrator, like [`Choice`].
#[derive(Clone, Copy)]
pub struct SettingChoice {
    pub get: fn(&SolverSettings) -> i32,
    pub set: fn(&mut SolverSettings, &str, i32) -> Result<(), String>,
}

/// `choice!(Choice, field)`: the [`Binding::Choice`] of the [`Parameters`] field `field`, an
/// enum declared with [`model_description::enumeration!`] (its codes are the enum's);
/// `choice!(SettingChoice, field)` likewise for a [`SolverSettings`] field.
macro_rules! choice {
    ($kind:ident, $($field:ident).+) => {
        $crate::adapter::binding::Binding::$kind($crate::adapter::binding::$kind {
            get: |p| p.$($field).+.code(),
            set: |p, name, code| {
                p.$($field).+ = model_description::Enumerated::from_code_of(name, code)?;
                Ok(())
            },
        })
    };
}
pub(crate) use choice;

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
/// Length of the Model Exchange state vector: the thirteen states of [`state`] and seven energies.
pub const ME_STATES: usize = state::COUNT + ME_ENERGIES;
const _: () = assert!(ME_STATES == interface::ME_STATE_COUNT);

/// Value reference → row, checked at compile time (unique, below 512).
const INDEX: RowIndex<512> = RowIndex::new(interface::VARIABLES);

/// The binding of value reference `vr` (the glue only passes value references of the table).
pub fn of(vr: u32) -> Option<Binding> {
    INDEX.row(vr).map(|row| interface::ACCESSORS[row])
}

/// The name of value reference `vr`'s row.
pub fn name(vr: u32) -> &'static str {
    INDEX
        .row(vr)
        .map_or("(no variable)", |row| interface::VARIABLES[row].name)
}
