//! The continuous state of the two-plane rotor and the kinematics of a station on its axis
//! (docs/two-planes.md section 1).

use nalgebra::Vector2;

/// Number of continuous states: the rotor's [`ROTOR_STATES`], each bearing's five
/// ([`BEARING_STATES`]), the spin [`OMEGA`] and the AMBs' four control currents
/// ([`CURRENTS`]).
pub const N: usize = 24;

/// The rotor's translation, tilt and phase: the states of every configuration.
pub const ROTOR_STATES: usize = 9;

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

/// The indices of one auxiliary bearing's states (docs/two-planes.md section 6): its mount's
/// displacement from its misaligned seat and velocity (evolving with a compliant mount, zero
/// for a fixed one) and its race's spin ω_r (evolving with a rotating race, zero for a fixed
/// one).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BearingStates {
    /// `bearingA.mount.x`, `bearingA.mount.y` (m).
    pub xb: usize,
    pub yb: usize,
    /// `bearingA.mount.vx`, `bearingA.mount.vy` (m/s).
    pub vxb: usize,
    pub vyb: usize,
    /// `bearingA.race.omega` (rad/s).
    pub omega_r: usize,
}

const fn bearing_states(k: usize) -> BearingStates {
    let base = ROTOR_STATES + 5 * k;
    BearingStates {
        xb: base,
        yb: base + 1,
        vxb: base + 2,
        vyb: base + 3,
        omega_r: base + 4,
    }
}

/// Bearing A's and B's states.
pub const BEARING_STATES: [BearingStates; 2] = [bearing_states(0), bearing_states(1)];

/// `rotor.Omega`: the spin Ω, a state in torque mode (docs/two-planes.md section 2, "Torque
/// mode"); zero and not evolving in speed mode, where the input `drive.Omega` is the spin.
pub const OMEGA: usize = ROTOR_STATES + 10;

/// `ambA.currentX`, `ambA.currentY`, `ambB.currentX`, `ambB.currentY`: the control current
/// i_j of each AMB's axis x, y (A), `CURRENTS[amb][axis]`; states of the current-driven
/// actuator (docs/two-planes.md section 11), zero and not evolving with the spring–damper.
pub const CURRENTS: [[usize; 2]; 2] = [[OMEGA + 1, OMEGA + 2], [OMEGA + 3, OMEGA + 4]];

impl BearingStates {
    /// The mount's displacement and velocity at `y`.
    pub fn mount(&self, y: &State) -> StationMotion {
        StationMotion {
            position: Vector2::new(y[self.xb], y[self.yb]),
            velocity: Vector2::new(y[self.vxb], y[self.vyb]),
        }
    }

    /// The mount's acceleration from the state derivative `dydt`.
    pub fn mount_acceleration(&self, dydt: &State) -> Vector2<f64> {
        Vector2::new(dydt[self.vxb], dydt[self.vyb])
    }
}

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
    "bearingA.mount.x",
    "bearingA.mount.y",
    "bearingA.mount.vx",
    "bearingA.mount.vy",
    "bearingA.race.omega",
    "bearingB.mount.x",
    "bearingB.mount.y",
    "bearingB.mount.vx",
    "bearingB.mount.vy",
    "bearingB.race.omega",
    "rotor.Omega",
    "ambA.currentX",
    "ambA.currentY",
    "ambB.currentX",
    "ambB.currentY",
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
