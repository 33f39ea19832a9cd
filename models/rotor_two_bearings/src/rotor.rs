//! The two-plane rotor's equations of motion in speed mode (docs/two-planes.md section 2) and
//! their [`HybridSystem`] for the integrator of `rotor_aux_bearing`. Without contacts it
//! has no events (M = 0) and no quadratures (Q = 0); [`crate::contacts`] adds the bearings.

use nalgebra::Vector2;
use rotor_aux_bearing::solver::HybridSystem;

use crate::forces::{amb_force, couple_unbalance_moment, unbalance_force, Resultant, StationForce};
use crate::parameters::{ParameterError, Parameters};
use crate::state::{station, State, BETA_X, BETA_Y, N, THETA, VX, VY, W_X, W_Y, X, Y};

/// The prescribed spin Ω(t) = Ω0 + Ω' (t − t_ref) of speed mode (`drive.Omega` and its slope).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpeedRamp {
    /// Ω at `t_ref` (rad/s).
    pub omega: f64,
    /// Ω' (rad/s²).
    pub slope: f64,
    /// s.
    pub t_ref: f64,
}

impl SpeedRamp {
    /// A constant Ω.
    pub const fn constant(omega: f64) -> Self {
        SpeedRamp {
            omega,
            slope: 0.0,
            t_ref: 0.0,
        }
    }

    pub fn at(&self, t: f64) -> f64 {
        self.omega + self.slope * (t - self.t_ref)
    }
}

/// The inputs of speed mode: the drive speed and each AMB's external force (`ambA.Fx`, `ambA.Fy`,
/// `ambB.*`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inputs {
    pub drive: SpeedRamp,
    pub amb_force: [Vector2<f64>; 2],
}

impl Default for Inputs {
    fn default() -> Self {
        Inputs {
            drive: SpeedRamp::constant(857.0),
            amb_force: [Vector2::zeros(); 2],
        }
    }
}

/// The rotor with its parameters and inputs: the right-hand side of the state of
/// [`crate::state`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoPlaneRotor {
    params: Parameters,
    pub inputs: Inputs,
}

impl TwoPlaneRotor {
    /// The rotor with validated parameters.
    pub fn new(params: Parameters, inputs: Inputs) -> Result<Self, ParameterError> {
        params.validate()?;
        Ok(TwoPlaneRotor { params, inputs })
    }

    pub fn params(&self) -> &Parameters {
        &self.params
    }

    /// The forces of both AMBs at (t, y), as station forces.
    pub fn amb_forces(&self, y: &State) -> [StationForce; 2] {
        let p = &self.params;
        [0, 1].map(|j| amb_force(&p.amb[j], &station(y, p.amb[j].z), self.inputs.amb_force[j]))
    }

    /// The state derivative with the AMBs and the further station forces `extra` (the
    /// auxiliary bearings' contacts, [`crate::contacts`]); docs/two-planes.md section 2:
    ///
    /// - m (x'', y'') = Σ F_k + F_u + (0, −m g)
    /// - I_t β_x'' + I_p (Ω β_y)' = −Σ z_k F_ky + M_ux
    /// - I_t β_y'' − I_p (Ω β_x)' = Σ z_k F_kx + M_uy
    /// - θ' = Ω
    pub fn derivatives_with(
        &self,
        t: f64,
        y: &State,
        extra: impl IntoIterator<Item = StationForce>,
    ) -> State {
        let p = &self.params;
        let omega = self.inputs.drive.at(t);
        let omega_dot = self.inputs.drive.slope;
        let stations = Resultant::of(self.amb_forces(y).into_iter().chain(extra));
        let f_u = unbalance_force(p.mass, p.eccentricity, omega, omega_dot, y[THETA]);
        let m_u = couple_unbalance_moment(
            p.transverse_inertia - p.polar_inertia,
            p.couple_angle,
            omega,
            omega_dot,
            y[THETA] + p.couple_phase,
        );
        let accel = (stations.force + f_u) / p.mass - Vector2::new(0.0, p.gravity);
        // (Ω β)' = Ω' β + Ω ω: the gyroscopic terms moved to the right-hand side.
        let gyro_x = p.polar_inertia * (omega_dot * y[BETA_Y] + omega * y[W_Y]);
        let gyro_y = p.polar_inertia * (omega_dot * y[BETA_X] + omega * y[W_X]);
        let moment = stations.moment + m_u;
        let mut dydt = [0.0; N];
        dydt[X] = y[VX];
        dydt[Y] = y[VY];
        dydt[VX] = accel.x;
        dydt[VY] = accel.y;
        dydt[BETA_X] = y[W_X];
        dydt[BETA_Y] = y[W_Y];
        dydt[W_X] = (moment.x - gyro_x) / p.transverse_inertia;
        dydt[W_Y] = (moment.y + gyro_y) / p.transverse_inertia;
        dydt[THETA] = omega;
        dydt
    }

    /// The conserved quantities of the free rotor at constant Ω (no station forces, no
    /// unbalance, no gravity): the transverse kinetic energy ½ m |v|² + ½ I_t (ω_x² + ω_y²)
    /// and the transverse angular momentum about the mass centre, (L_x, L_y) =
    /// (I_t ω_x + I_p Ω β_y, I_t ω_y − I_p Ω β_x) (the spin's I_p Ω along the tilted axis,
    /// whose direction is (β_y, −β_x, 1)); docs/two-planes.md section 2.
    pub fn free_invariants(&self, t: f64, y: &State) -> (f64, Vector2<f64>) {
        let p = &self.params;
        let omega = self.inputs.drive.at(t);
        let energy = 0.5 * p.mass * (y[VX] * y[VX] + y[VY] * y[VY])
            + 0.5 * p.transverse_inertia * (y[W_X] * y[W_X] + y[W_Y] * y[W_Y]);
        let momentum = Vector2::new(
            p.transverse_inertia * y[W_X] + p.polar_inertia * omega * y[BETA_Y],
            p.transverse_inertia * y[W_Y] - p.polar_inertia * omega * y[BETA_X],
        );
        (energy, momentum)
    }
}

/// The rotor without contacts has no events: zero event functions, zero quadratures.
impl HybridSystem<N, 0, 0> for TwoPlaneRotor {
    fn derivatives(&self, t: f64, y: &State, dydt: &mut State, _dqdt: &mut [f64; 0]) {
        *dydt = self.derivatives_with(t, y, []);
    }

    fn event_functions(
        &self,
        _t: f64,
        _y: &State,
        _dydt: &State,
        _s: &mut [f64; 0],
        _dsdt: &mut [f64; 0],
    ) {
    }

    fn handle_event(&mut self, _t: f64, _y: &State, _index: usize) {}
}

#[cfg(test)]
mod tests;
