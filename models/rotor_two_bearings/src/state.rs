//! The continuous state of the two-plane rotor and the kinematics of a station on its axis
//! (docs/two-planes.md section 1).

use nalgebra::Vector2;

/// Number of continuous states.
pub const N: usize = 9;

/// The state vector: see the index constants.
pub type State = [f64; N];

/// `rotor.x`: the geometric axis at the mass centre's plane z = 0, x (m).
pub const X: usize = 0;
/// `rotor.y` (m).
pub const Y: usize = 1;
/// `rotor.vx` (m/s).
pub const VX: usize = 2;
/// `rotor.vy` (m/s).
pub const VY: usize = 3;
/// `rotor.betaX`: tilt β_x about the x axis (rad).
pub const BETA_X: usize = 4;
/// `rotor.betaY`: tilt β_y about the y axis (rad).
pub const BETA_Y: usize = 5;
/// `rotor.wX`: ω_x = β_x' (rad/s).
pub const W_X: usize = 6;
/// `rotor.wY`: ω_y = β_y' (rad/s).
pub const W_Y: usize = 7;
/// `rotor.theta`: the unbalance phase θ, θ' = Ω (rad).
pub const THETA: usize = 8;

/// The FMU names of the states, in index order.
pub const STATE_NAMES: [&str; N] = [
    "rotor.x",
    "rotor.y",
    "rotor.vx",
    "rotor.vy",
    "rotor.betaX",
    "rotor.betaY",
    "rotor.wX",
    "rotor.wY",
    "rotor.theta",
];

/// Where the geometric axis is at one station and how fast it moves there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StationMotion {
    /// u(z) = (x + z β_y, y − z β_x) (m).
    pub position: Vector2<f64>,
    /// u'(z) = (vx + z ω_y, vy − z ω_x) (m/s).
    pub velocity: Vector2<f64>,
}

/// The axis at station `z` for state `y` (small tilts: docs/two-planes.md section 1).
pub fn station(y: &State, z: f64) -> StationMotion {
    StationMotion {
        position: Vector2::new(y[X] + z * y[BETA_Y], y[Y] - z * y[BETA_X]),
        velocity: Vector2::new(y[VX] + z * y[W_Y], y[VY] - z * y[W_X]),
    }
}

/// The tilt in complex form, Φ = β_y − i β_x, as (re, im): u(z) = (x + i y) + z Φ.
pub fn tilt_phasor(y: &State) -> Vector2<f64> {
    Vector2::new(y[BETA_Y], -y[BETA_X])
}

/// The axis's acceleration at station `z`, u''(z) = (vx' + z ω_y', vy' − z ω_x'), from the state
/// derivative `dydt` (docs/two-planes.md section 1).
pub fn station_acceleration(dydt: &State, z: f64) -> Vector2<f64> {
    Vector2::new(dydt[VX] + z * dydt[W_Y], dydt[VY] - z * dydt[W_X])
}
