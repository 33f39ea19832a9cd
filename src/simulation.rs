//! A simulation run: the physics ([`RotorSystem`]) driven by the event-locating integrator.
//! This is what the FMU and the command-line studies step.

use crate::model::system::{event, quadrature, state, EnergyBalance, Quadratures, State};
use crate::model::{DriveMode, Inputs, Outputs, ParameterError, Parameters, Ramp, RotorSystem};
use crate::solver::{AdvanceReport, Integrator, SolverError, SolverSettings, SolverStats};

pub type RotorIntegrator = Integrator<{ state::COUNT }, { quadrature::COUNT }, { event::COUNT }>;

/// A settings value that cannot be used.
#[derive(Clone, Debug, PartialEq)]
pub enum SetupError {
    Parameter(ParameterError),
    Solver {
        name: &'static str,
        value: f64,
        reason: &'static str,
    },
}

impl std::fmt::Display for SetupError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SetupError::Parameter(e) => e.fmt(f),
            SetupError::Solver {
                name,
                value,
                reason,
            } => write!(f, "parameter {name} = {value}: {reason}"),
        }
    }
}

impl std::error::Error for SetupError {}

impl From<ParameterError> for SetupError {
    fn from(e: ParameterError) -> Self {
        SetupError::Parameter(e)
    }
}

/// Check the solver settings the user can set.
pub fn validate_settings(s: &SolverSettings) -> Result<(), SetupError> {
    if !(s.rtol.is_finite() && s.rtol > 0.0 && s.rtol < 0.1) {
        return Err(SetupError::Solver {
            name: "solver.rtol",
            value: s.rtol,
            reason: "must lie in (0, 0.1)",
        });
    }
    if !(s.max_step.is_finite() && s.max_step > 0.0) {
        return Err(SetupError::Solver {
            name: "solver.maxStep",
            value: s.max_step,
            reason: "must be positive",
        });
    }
    Ok(())
}

/// A running simulation; a plain `Copy` value, so a snapshot is a copy.
#[derive(Clone, Copy, Debug)]
pub struct Simulation {
    pub(crate) system: RotorSystem,
    pub(crate) integrator: RotorIntegrator,
}

impl Simulation {
    /// Start at time `t0` in state `y0`, with all energies zero. The contact mode follows
    /// from `y0` (a contact present at the start is not counted as an onset).
    pub fn new(
        params: Parameters,
        inputs: Inputs,
        settings: SolverSettings,
        t0: f64,
        y0: State,
    ) -> Result<Self, SetupError> {
        params.validate()?;
        validate_settings(&settings)?;
        if let Some(i) = y0.iter().position(|v| !v.is_finite()) {
            return Err(SetupError::Solver {
                name: STATE_NAMES[i],
                value: y0[i],
                reason: "initial state must be finite",
            });
        }
        let mut system = RotorSystem::new(params, inputs, &y0);
        system.energy_reference = system.energy(t0, &y0);
        // The states' error scales are the Model Exchange nominals; the quadratures are
        // energies, on the scale of the AMB spring at the clearance (½ k1 c²).
        let nominals =
            crate::interface::state_nominals(params.clearance, params.amb_stiffness, params.mass);
        let mut nominal = [0.0; crate::model::system::state::COUNT];
        nominal.copy_from_slice(&nominals[..crate::model::system::state::COUNT]);
        let energy = nominals[nominals.len() - 1];
        let integrator = Integrator::new(settings, nominal, t0, y0, [0.0; quadrature::COUNT])
            .with_quadrature_nominal([energy; quadrature::COUNT]);
        Ok(Simulation { system, integrator })
    }

    /// Integrate to exactly `t_end`, handling every contact onset and loss on the way.
    pub fn advance_to(&mut self, t_end: f64) -> Result<AdvanceReport, SolverError> {
        self.integrator.advance_to(&mut self.system, t_end)
    }

    /// Integrate towards `t_end`, but stop right after the first event (contact onset or
    /// loss, stick–slip transition, Hunt–Crossley force release) located in `(t, t_end]`:
    /// its time, with the mode already switched, or `None` at `t_end`
    /// ([`crate::solver::Integrator::advance_to_first_event`]; FMI 3.0 early return).
    pub fn advance_to_first_event(
        &mut self,
        t_end: f64,
    ) -> Result<(AdvanceReport, Option<f64>), SolverError> {
        self.integrator
            .advance_to_first_event(&mut self.system, t_end)
    }

    /// Change the inputs from now on (ramps are referenced to their own `t_ref`). A jump of the
    /// energy E this causes (amb.active switched, a jump of drive.Omega in speed mode) goes into
    /// the balance's reference ([`RotorSystem::switch_to`]).
    pub fn set_inputs(&mut self, inputs: Inputs) {
        let (t, y) = (self.time(), *self.state());
        if self.set_inputs_at(inputs, t, &y) {
            self.refresh_mode();
        }
    }

    /// [`Simulation::set_inputs`] with the jump of E taken at (t, y): the current point of a
    /// Model Exchange importer, whose state the integrator does not hold. The modes stay: in
    /// Model Exchange they change only in Event Mode (`fmi2NewDiscreteStates` re-derives them
    /// from the importer's point), not at each input the importer sets between its
    /// right-hand-side calls. Whether the inputs changed.
    pub(crate) fn set_inputs_at(&mut self, inputs: Inputs, t: f64, y: &State) -> bool {
        let changed = inputs != self.system.inputs;
        if changed {
            let params = self.system.params;
            self.system.switch_to(params, inputs, t, y);
            self.integrator.invalidate();
        }
        changed
    }

    /// Change parameters from now on (tunable ones, between communication steps); a jump of
    /// E (amb.k, gravity) goes into the balance's reference.
    pub fn set_parameters(&mut self, params: Parameters) -> Result<(), ParameterError> {
        let (t, y) = (self.time(), *self.state());
        if self.set_parameters_at(params, t, &y)? {
            self.refresh_mode();
        }
        Ok(())
    }

    /// [`Simulation::set_parameters`] with the jump of E taken at (t, y); the modes stay, as
    /// in [`Simulation::set_inputs_at`]. Whether the parameters changed.
    pub(crate) fn set_parameters_at(
        &mut self,
        params: Parameters,
        t: f64,
        y: &State,
    ) -> Result<bool, ParameterError> {
        params.validate()?;
        let changed = params != self.system.params;
        if changed {
            let inputs = self.system.inputs;
            self.system.switch_to(params, inputs, t, y);
            self.integrator.invalidate();
        }
        Ok(changed)
    }

    /// Give the rotor's spin its own state from now on: switch to torque mode
    /// (`drive.mode = torque`) with the drive torque `drive_torque`, the spin state
    /// `rotor.Omega` starting at the current Ω (in speed mode `drive.Omega` at this time; in
    /// torque mode the state as it is, and only the torque changes). The time, the rest of
    /// the state, the quadratures (the energies so far) and the contact mode and event counts
    /// carry on, unlike a new [`Simulation::new`]. Ω is continuous across the switch, so E of
    /// docs/model.md 8.3 does not jump and the balance's reference stays (whatever E's jump,
    /// [`RotorSystem::switch_to`] books it). A drive that held the speed until now and fails
    /// is `switch_to_torque_mode(Ramp::constant(0.0))`.
    pub fn switch_to_torque_mode(&mut self, drive_torque: Ramp) {
        self.integrator.invalidate();
        let (t, q) = (self.time(), *self.quadratures());
        let mut y = *self.state();
        y[state::OMEGA] = self.system.spin(t, &y);
        self.integrator.set_state(t, y, q);
        let params = Parameters {
            drive_mode: DriveMode::Torque,
            ..self.system.params
        };
        let inputs = Inputs {
            drive_torque,
            ..self.system.inputs
        };
        self.system.switch_to(params, inputs, t, &y);
        self.refresh_mode();
    }

    /// The stick–slip mode and the actuator's clamps the state implies after a change from
    /// outside.
    fn refresh_mode(&mut self) {
        let (t, y) = (self.time(), *self.state());
        self.system.refresh_tangential_mode(t, &y);
        self.system.refresh_amb_modes(t, &y);
    }

    /// Most integrator steps (accepted and rejected) one [`Simulation::advance_to`] may take.
    pub fn set_max_steps(&mut self, max_steps: u64) {
        self.integrator.set_max_steps(max_steps);
    }

    pub fn inputs(&self) -> &Inputs {
        &self.system.inputs
    }
    pub fn system(&self) -> &RotorSystem {
        &self.system
    }
    pub fn params(&self) -> &Parameters {
        &self.system.params
    }
    pub fn time(&self) -> f64 {
        self.integrator.t()
    }
    pub fn state(&self) -> &State {
        self.integrator.state()
    }
    pub fn quadratures(&self) -> &Quadratures {
        self.integrator.quadratures()
    }
    pub fn stats(&self) -> SolverStats {
        self.integrator.stats()
    }
    pub fn outputs(&self) -> Outputs {
        Outputs::of(&self.system, self.time(), self.state(), self.quadratures())
    }
    pub fn mechanical_energy(&self) -> f64 {
        self.system.mechanical_energy(self.state())
    }

    /// The energy balance of docs/model.md 8.3 (both drive modes): E, its reference, the
    /// drive's and the external forces' work and the dissipations so far; its residual is
    /// zero up to the solver's error (row 20).
    pub fn energy_balance(&self) -> EnergyBalance {
        self.system
            .energy_balance(self.time(), self.state(), self.quadratures())
    }

    /// E(t) - E(0) minus the works and dissipations so far, with the energy of the geometric
    /// centre ([`RotorSystem::mechanical_energy`]) and the unbalance's work (speed mode):
    /// zero up to the solver's error (docs/model.md row 7), as long as `amb.active` did not
    /// switch.
    pub fn energy_balance_residual(&self, initial_energy: f64) -> f64 {
        use quadrature::*;
        let q = self.quadratures();
        let supplied = q[UNBALANCE_WORK] + q[EXTERNAL_WORK] + q[FRICTION_WORK];
        let dissipated = q[AMB_DAMPING] + q[CONTACT_DAMPING] + q[MOUNT_DAMPING] + q[RACE_DRAG];
        self.mechanical_energy() - initial_energy - (supplied - dissipated)
    }
}

/// FMU names of the state vector, in its order.
pub const STATE_NAMES: [&str; state::COUNT] = [
    "rotor.x",
    "rotor.y",
    "rotor.vx",
    "rotor.vy",
    "rotor.theta",
    "bearing.x",
    "bearing.y",
    "bearing.vx",
    "bearing.vy",
    "race.omega",
    "rotor.Omega",
    "amb.currentX",
    "amb.currentY",
];
