//! The two-plane rotor's equations of motion in speed mode (docs/two-planes.md section 2) and
//! their [`HybridSystem`] for the integrator of `rotor_aux_bearing`. Without contacts it
//! has no events (M = 0) and no quadratures (Q = 0); [`crate::contacts`] adds the bearings.

use nalgebra::Vector2;
use rotor_aux_bearing::model::actuator::Mode;
use rotor_aux_bearing::model::Ramp;
use rotor_aux_bearing::solver::HybridSystem;

use crate::forces::{
    actuator_force, amb_force, couple_unbalance_moment, unbalance_force, Resultant, StationForce,
};
use crate::parameters::{ParameterError, Parameters};
use crate::state::{
    station, State, BETA_X, BETA_Y, CURRENTS, N, OMEGA, ROTOR_STATES, THETA, VX, VY, W_X, W_Y, X, Y,
};
use rotor_aux_bearing::solver::IndexSet;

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

/// The inputs: the drive speed (speed mode), the drive torque (torque mode), each AMB's
/// external force (`ambA.Fx`, `ambA.Fy`, `ambB.*`) and its current commands (`ambA.ix`,
/// `ambA.iy`, `ambB.*`: ramps, the planar `Ramp`, so that their slope enters the actuator's
/// event functions; docs/two-planes.md section 11).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inputs {
    pub drive: SpeedRamp,
    /// `drive.torque`: T on the spin in torque mode (N m).
    pub drive_torque: f64,
    pub amb_force: [Vector2<f64>; 2],
    /// `amb_current[amb][axis]`: the current command i_ref (A) of AMB A, B, axis x, y.
    pub amb_current: [[Ramp; 2]; 2],
}

impl Default for Inputs {
    fn default() -> Self {
        Inputs {
            drive: SpeedRamp::constant(857.0),
            drive_torque: 0.0,
            amb_force: [Vector2::zeros(); 2],
            amb_current: [[Ramp::default(); 2]; 2],
        }
    }
}

/// The rotor with its parameters and inputs: the right-hand side of the state of
/// [`crate::state`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoPlaneRotor {
    params: Parameters,
    pub inputs: Inputs,
    /// The current-driven actuators' modes, `amb_modes[amb][axis]` (docs/two-planes.md
    /// section 11; all free with the spring–damper).
    pub amb_modes: [[Mode; 2]; 2],
}

impl TwoPlaneRotor {
    /// The rotor with validated parameters.
    pub fn new(params: Parameters, inputs: Inputs) -> Result<Self, ParameterError> {
        params.validate()?;
        Ok(TwoPlaneRotor {
            params,
            inputs,
            amb_modes: [[Mode::default(); 2]; 2],
        })
    }

    /// The control currents of AMB `j` (x, y) at `y` (A).
    pub fn currents(y: &State, j: usize) -> [f64; 2] {
        CURRENTS[j].map(|i| y[i])
    }

    /// The rates of the control currents in their modes at (t, y) into `dydt`
    /// (`Actuator::current_rate`; with the spring–damper they stay 0).
    fn current_rates(&self, t: f64, y: &State, dydt: &mut State) {
        if !self.params.currents() {
            return;
        }
        for (j, indices) in CURRENTS.iter().enumerate() {
            let actuator = &self.params.amb[j].actuator;
            for (axis, &i) in indices.iter().enumerate() {
                let command = self.inputs.amb_current[j][axis].at(t);
                dydt[i] = actuator.current_rate(self.amb_modes[j][axis], y[i], command);
            }
        }
    }

    pub fn params(&self) -> &Parameters {
        &self.params
    }

    /// The forces of both AMBs at (t, y), as station forces.
    #[inline]
    pub fn amb_forces(&self, y: &State) -> [StationForce; 2] {
        let p = &self.params;
        if p.currents() {
            let at = |j: usize| {
                let input = self.inputs.amb_force[j];
                let currents = Self::currents(y, j);
                actuator_force(&p.amb[j], &station(y, p.amb[j].z), currents, input)
            };
            return [at(0), at(1)];
        }
        let at = |j: usize| amb_force(&p.amb[j], &station(y, p.amb[j].z), self.inputs.amb_force[j]);
        // Written out rather than `[0, 1].map`, which is not inlined on the right-hand side's
        // path (its result then makes a round trip through memory).
        [at(0), at(1)]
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
        let mut dydt = [0.0; N];
        self.derivatives_into(t, y, extra, &mut dydt);
        dydt
    }

    /// [`Self::derivatives_with`] written into `dydt` (every element: the bearings' states and
    /// Ω do not evolve), without a state returned by value on the right-hand side's path.
    pub fn derivatives_into(
        &self,
        t: f64,
        y: &State,
        extra: impl IntoIterator<Item = StationForce>,
        dydt: &mut State,
    ) {
        let p = &self.params;
        let omega = self.inputs.drive.at(t);
        let omega_dot = self.inputs.drive.slope;
        let stations = Resultant::of(self.amb_forces(y).into_iter().chain(extra));
        let f_u = unbalance_force(p.mass, p.eccentricity, omega, omega_dot, y[THETA]);
        // Without a couple unbalance (χ = 0, the default) its moment is 0 exactly: its sine
        // and cosine are not needed.
        let m_u = if p.couple_angle == 0.0 {
            Vector2::zeros()
        } else {
            couple_unbalance_moment(
                p.transverse_inertia - p.polar_inertia,
                p.couple_angle,
                omega,
                omega_dot,
                y[THETA] + p.couple_phase,
            )
        };
        let accel = (stations.force + f_u) / p.mass - Vector2::new(0.0, p.gravity);
        // (Ω β)' = Ω' β + Ω ω: the gyroscopic terms moved to the right-hand side.
        let gyro_x = p.polar_inertia * (omega_dot * y[BETA_Y] + omega * y[W_Y]);
        let gyro_y = p.polar_inertia * (omega_dot * y[BETA_X] + omega * y[W_X]);
        let moment = stations.moment + m_u;
        let tilt_accel = Vector2::new(
            (moment.x - gyro_x) / p.transverse_inertia,
            (moment.y + gyro_y) / p.transverse_inertia,
        );
        rigid_body_rates(y, accel, tilt_accel, omega, dydt);
        self.current_rates(t, y, dydt);
    }

    /// The AMBs' power at `y`: the dampers' dissipation Σ_j d_j |u'(z_j)|² (active AMBs with
    /// the spring–damper) and the external power: the force inputs' Σ_j F_in,j · u'(z_j), with
    /// current-driven actuators their forces' too (docs/two-planes.md section 11) (W).
    pub fn amb_powers(&self, y: &State) -> (f64, f64) {
        let p = &self.params;
        let mut damping = 0.0;
        let mut external = 0.0;
        if p.currents() {
            for amb_force in self.amb_forces(y) {
                external += amb_force.force.dot(&station(y, amb_force.z).velocity);
            }
            return (damping, external);
        }
        for (amb, input) in p.amb.iter().zip(self.inputs.amb_force) {
            let v = station(y, amb.z).velocity;
            if amb.active {
                damping += amb.damping * v.norm_squared();
            }
            external += input.dot(&v);
        }
        (damping, external)
    }

    /// The principal axis's tilt P = Φ + χ e^{iψ} (ψ = θ + φ_χ) and its rate, as (re, im)
    /// pairs: docs/two-planes.md section 2, "Torque mode". Φ = β_y − i β_x.
    fn principal_tilt(&self, y: &State, omega: f64) -> (Vector2<f64>, Vector2<f64>) {
        self.principal_tilt_at(y, omega, (y[THETA] + self.params.couple_phase).sin_cos())
    }

    /// [`Self::principal_tilt`] with (sin ψ, cos ψ) given.
    fn principal_tilt_at(
        &self,
        y: &State,
        omega: f64,
        (sin, cos): (f64, f64),
    ) -> (Vector2<f64>, Vector2<f64>) {
        let chi = self.params.couple_angle;
        (
            Vector2::new(y[BETA_Y] + chi * cos, -y[BETA_X] + chi * sin),
            Vector2::new(y[W_Y] - chi * omega * sin, -y[W_X] + chi * omega * cos),
        )
    }

    /// The state derivative in torque mode (docs/two-planes.md section 2, "Torque mode"): the
    /// Euler–Lagrange equations of
    ///
    /// L = ½ m |r_G'|² + ½ I_t |P'|² + ½ I_p θ'² + ½ I_p θ' Im(P P'*) − V,
    ///
    /// r_G = (x + e cos θ, y + e sin θ), P = Φ + χ e^{i(θ + φ_χ)}, V = m g y_G, with the AMBs
    /// and the further station forces `extra` as generalised forces through u(z) and
    /// `spin_torque` (the friction torques Σ R_k f_k) with the input `drive.torque` on θ. In
    /// the coordinates (x, y, P, θ) the mass matrix couples θ'' to the translation (m e) and
    /// to the tilt (½ I_p P); it is solved in closed form for θ'' = Ω' first.
    pub fn torque_mode_derivatives(
        &self,
        t: f64,
        y: &State,
        extra: impl IntoIterator<Item = StationForce>,
        spin_torque: f64,
    ) -> State {
        let mut dydt = [0.0; N];
        self.torque_mode_derivatives_into(t, y, extra, spin_torque, &mut dydt);
        dydt
    }

    /// [`Self::torque_mode_derivatives`] written into `dydt` (every element).
    pub fn torque_mode_derivatives_into(
        &self,
        t: f64,
        y: &State,
        extra: impl IntoIterator<Item = StationForce>,
        spin_torque: f64,
        dydt: &mut State,
    ) {
        let p = &self.params;
        let (m, e, ip, it) = (
            p.mass,
            p.eccentricity,
            p.polar_inertia,
            p.transverse_inertia,
        );
        let omega = y[OMEGA];
        let stations = Resultant::of(self.amb_forces(y).into_iter().chain(extra));
        let (sin, cos) = y[THETA].sin_cos();
        let (sin_psi, cos_psi) = (y[THETA] + p.couple_phase).sin_cos();
        let chi = p.couple_angle;
        let (tilt, rate) = self.principal_tilt_at(y, omega, (sin_psi, cos_psi));
        // Generalised forces: Q_r = ΣF − (0, m g); Q_P = Σ z F = (M_y, −M_x); on θ the drive,
        // the friction torques, the stations' forces through ∂u(z)/∂θ = z χ (sin ψ, −cos ψ)
        // and gravity through ∂y_G/∂θ = e cos θ.
        let q_r = stations.force - Vector2::new(0.0, m * p.gravity);
        let q_p = Vector2::new(stations.moment.y, -stations.moment.x);
        let q_theta =
            self.inputs.drive_torque + spin_torque + chi * (sin_psi * q_p.x - cos_psi * q_p.y)
                - m * p.gravity * e * cos;
        // The right-hand sides of the rows of r and P with θ'' = 0.
        let rhs_r = q_r + m * e * omega * omega * Vector2::new(cos, sin);
        let rhs_p = q_p + ip * omega * Vector2::new(-rate.y, rate.x);
        // θ'' from the θ row with r'' and P'' eliminated: the m e² terms cancel.
        let effective = ip - ip * ip * tilt.norm_squared() / (4.0 * it);
        let omega_dot = (q_theta + e * (sin * q_r.x - cos * q_r.y)
            - ip / (2.0 * it) * (tilt.y * rhs_p.x - tilt.x * rhs_p.y))
            / effective;
        let accel = (rhs_r + m * e * omega_dot * Vector2::new(sin, -cos)) / m;
        let tilt_accel = (rhs_p + 0.5 * ip * omega_dot * Vector2::new(-tilt.y, tilt.x)) / it;
        // Back to the geometric axis: β_y = P_re − χ cos ψ, β_x = χ sin ψ − P_im.
        let axis_tilt_accel = Vector2::new(
            chi * (omega_dot * cos_psi - omega * omega * sin_psi) - tilt_accel.y,
            tilt_accel.x + chi * (omega * omega * cos_psi + omega_dot * sin_psi),
        );
        rigid_body_rates(y, accel, axis_tilt_accel, omega, dydt);
        dydt[OMEGA] = omega_dot;
        self.current_rates(t, y, dydt);
    }

    /// The rotor's energy in torque mode at `y` (J): the kinetic energy of the Lagrangian of
    /// [`Self::torque_mode_derivatives`], gravity on the mass centre and the active AMBs'
    /// springs ½ k_j |u(z_j)|².
    pub fn energy(&self, t: f64, y: &State) -> f64 {
        let _ = t;
        let p = &self.params;
        let omega = y[OMEGA];
        let (sin, cos) = y[THETA].sin_cos();
        let e = p.eccentricity;
        let vg = Vector2::new(y[VX] - e * omega * sin, y[VY] + e * omega * cos);
        let (tilt, rate) = self.principal_tilt(y, omega);
        let kinetic = 0.5 * p.mass * vg.norm_squared()
            + 0.5 * p.transverse_inertia * rate.norm_squared()
            + 0.5 * p.polar_inertia * omega * omega
            + 0.5 * p.polar_inertia * omega * (tilt.y * rate.x - tilt.x * rate.y);
        let springs: f64 = p
            .active_ambs()
            .map(|a| 0.5 * a.stiffness * station(y, a.z).position.norm_squared())
            .sum();
        kinetic + p.mass * p.gravity * (y[Y] + e * sin) + springs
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

/// The rigid rotor's rows of the state derivative (docs/two-planes.md section 2), both drive
/// modes: x' = vx, y' = vy, (vx', vy') = `accel`, β' = ω, (ω_x', ω_y') = `tilt_accel`,
/// θ' = Ω; every other element (the bearings' states, Ω) 0.
fn rigid_body_rates(
    y: &State,
    accel: Vector2<f64>,
    tilt_accel: Vector2<f64>,
    omega: f64,
    dydt: &mut State,
) {
    *dydt = [0.0; N];
    dydt[X] = y[VX];
    dydt[Y] = y[VY];
    dydt[VX] = accel.x;
    dydt[VY] = accel.y;
    dydt[BETA_X] = y[W_X];
    dydt[BETA_Y] = y[W_Y];
    dydt[W_X] = tilt_accel.x;
    dydt[W_Y] = tilt_accel.y;
    dydt[THETA] = omega;
}

/// The rotor without contacts has no events: zero event functions, zero quadratures.
impl HybridSystem<N, 0, 0> for TwoPlaneRotor {
    fn derivatives(&self, t: f64, y: &State, dydt: &mut State, _dqdt: &mut [f64; 0]) {
        self.derivatives_into(t, y, [], dydt);
    }

    /// The rotor's nine states (speed mode: the bearings' states and Ω do not evolve).
    fn evolving_states(&self) -> IndexSet {
        IndexSet::prefix(ROTOR_STATES)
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
