//! The RotorAuxBearing FMU's model behind the FMI glue (crate `fmi2`): maps the variable
//! table of [`crate::interface`] onto the physics and the simulation, through the
//! [`binding::Binding`] each row carries. The thin crate `fmu/rotor_aux_bearing` exports it
//! as the shared library.

pub mod binding;
mod snapshot;

use crate::interface;
use crate::model::actuator::{self, AmbModel};
use crate::model::contact::hunt_crossley_factor;
use crate::model::levitated;
use crate::model::system::{event, quadrature, state, Quadratures};
use crate::model::{
    ContactEventKind, ContactLaw, DriveMode, FrictionModel, Inputs, Outputs, Parameters, Ramp,
    RotorSystem, State, BACKWARD_WHIRL_RATIO,
};
use crate::simulation::Simulation;
use crate::solver::{HybridSystem, SolverSettings};
use binding::{
    Binding, ME_AMB_DAMPING_ENERGY, ME_AMB_INPUT_ENERGY, ME_CONTACT_DAMPING_ENERGY,
    ME_DRIVE_ENERGY, ME_ENERGIES, ME_FRICTION_ENERGY, ME_MOUNT_DAMPING_ENERGY, ME_RACE_DRAG_ENERGY,
    ME_STATES,
};
use fmi_core::{CoSimModel, EventInfo, LogCategory, LogSink, ModelExchange, StepEvent, StepResult};
use model_description::Variable;

/// One FMU instance's model: parameters, inputs and initial state as set by the importer, and
/// the running simulation after initialization.
#[derive(Clone, Debug)]
pub struct RotorFmu {
    params: Parameters,
    settings: SolverSettings,
    /// The tolerance of fmi2SetupExperiment, which tightens `solver.rtol` when smaller.
    experiment_tolerance: Option<f64>,
    start_time: f64,
    inputs: Inputs,
    /// States as set before initialization.
    initial_state: State,
    /// `rotor.startLevitated`: initialization replaces the rotor's and the bearing's states
    /// of `initial_state` by the AMB's steady orbit.
    start_levitated: bool,
    /// From fmi2ExitInitializationMode on.
    simulation: Option<Simulation>,
    /// Outputs at the current point, refreshed after every step and every set.
    outputs: Outputs,
    /// Events of the simulation already written to the log.
    events_logged: u64,
    /// Model Exchange: the point the importer's integrator set (from
    /// fmi2ExitInitializationMode on). The simulation's system then holds the mode, the
    /// counters and the event log; its integrator stays idle.
    exchange: Option<Exchange>,
}

/// The continuous state of a Model Exchange instance, as the importer set it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Exchange {
    pub(crate) time: f64,
    pub(crate) state: State,
    /// The energies of the Model Exchange state vector in its order (`energy.friction`,
    /// `energy.contactDamping`, `energy.raceDrag`, `energy.drive`, `energy.ambInput`,
    /// `energy.ambDamping`, `energy.mountDamping`; J): continuous states in Model Exchange,
    /// quadratures in Co-Simulation.
    pub(crate) energies: [f64; ME_ENERGIES],
}

/// The Model Exchange event indicator of whirl.backward, after those of the Co-Simulation
/// integrator ([`event`]).
const WHIRL_INDICATOR: usize = 2;
/// The event indicators of the stick–slip law (the mode-signed event functions
/// `event::SLIP` and `event::STICK`, +1 where inactive), after the whirl indicator.
const SLIP_INDICATOR: usize = 3;
const STICK_INDICATOR: usize = 4;

/// The quadrature of each energy of the Model Exchange state vector, in its order (index
/// `ME_FRICTION_ENERGY + k`).
const ME_ENERGY_QUADRATURES: [usize; ME_ENERGIES] = [
    quadrature::FRICTION_HEAT,
    quadrature::CONTACT_DAMPING,
    quadrature::RACE_DRAG,
    quadrature::DRIVE_WORK,
    quadrature::EXTERNAL_WORK,
    quadrature::AMB_DAMPING,
    quadrature::MOUNT_DAMPING,
];
const _: () = {
    assert!(ME_FRICTION_ENERGY == state::COUNT);
    assert!(ME_CONTACT_DAMPING_ENERGY == ME_FRICTION_ENERGY + 1);
    assert!(ME_RACE_DRAG_ENERGY == ME_FRICTION_ENERGY + 2);
    assert!(ME_DRIVE_ENERGY == ME_FRICTION_ENERGY + 3);
    assert!(ME_AMB_INPUT_ENERGY == ME_FRICTION_ENERGY + 4);
    assert!(ME_AMB_DAMPING_ENERGY == ME_FRICTION_ENERGY + 5);
    assert!(ME_MOUNT_DAMPING_ENERGY == ME_FRICTION_ENERGY + 6);
};

fn settings_default() -> SolverSettings {
    SolverSettings {
        rtol: interface::defaults::SOLVER_RTOL,
        max_step: interface::defaults::SOLVER_MAX_STEP,
        ..SolverSettings::default()
    }
}

impl RotorFmu {
    fn state(&self) -> &State {
        if let Some(ex) = &self.exchange {
            return &ex.state;
        }
        self.simulation
            .as_ref()
            .map_or(&self.initial_state, |s| s.state())
    }

    /// The spin Ω at the current point (rotor.Omega): the state in torque mode, drive.Omega
    /// in speed mode; before initialization the value set (the start value).
    fn spin(&self) -> f64 {
        match &self.simulation {
            Some(sim) => sim.system().spin(self.time(), self.state()),
            None => self.initial_state[state::OMEGA],
        }
    }

    /// The value of state `i` as the variable reads it: rotor.Omega is the spin.
    fn state_value(&self, i: usize) -> f64 {
        if i == state::OMEGA {
            self.spin()
        } else {
            self.state()[i]
        }
    }

    /// The Co-Simulation quadratures, with the seven energies of Model Exchange in their
    /// places (the other quadratures are not integrated there: they feed no variable).
    fn exchange_quadratures(ex: &Exchange) -> Quadratures {
        let mut q = [0.0; quadrature::COUNT];
        for (k, &j) in ME_ENERGY_QUADRATURES.iter().enumerate() {
            q[j] = ex.energies[k];
        }
        q
    }

    /// The relative tolerance the integrator uses: `solver.rtol`, or the experiment's
    /// tolerance where that is smaller (importers such as OMSimulator always pass one, 1e-4 by
    /// default, which must not loosen the event location this model is configured for).
    fn rtol_in_use(&self) -> f64 {
        self.experiment_tolerance
            .map_or(self.settings.rtol, |tol| tol.min(self.settings.rtol))
    }

    /// The state the simulation starts from: the start values set, or with
    /// `rotor.startLevitated` the AMB's steady orbit ([`levitated::start`]) at the initial
    /// spin (drive.Omega at the start in speed mode, rotor.Omega's start value in torque mode).
    fn start_state(&self) -> Result<State, String> {
        if !self.start_levitated {
            return Ok(self.initial_state);
        }
        // Invalid parameters are refused by their own message first.
        self.params.validate().map_err(|e| e.to_string())?;
        let speed = &self.inputs.drive_speed;
        let omega = match self.params.drive_mode {
            DriveMode::Speed if speed.slope != 0.0 => {
                return Err(format!(
                    "rotor.startLevitated = true needs a constant drive.Omega at the start (its \
                     derivative is {} rad/s2)",
                    speed.slope
                ))
            }
            DriveMode::Speed => speed.at(self.start_time),
            DriveMode::Torque => self.initial_state[state::OMEGA],
        };
        levitated::start(&self.params, &self.inputs, omega, &self.initial_state)
            .map_err(|e| format!("rotor.startLevitated = true: {e}"))
    }

    fn refresh_outputs(&mut self) {
        self.outputs = match &self.simulation {
            Some(sim) => match &self.exchange {
                Some(ex) => Outputs::of(
                    sim.system(),
                    ex.time,
                    &ex.state,
                    &Self::exchange_quadratures(ex),
                ),
                None => sim.outputs(),
            },
            None => {
                let system = RotorSystem::new(self.params, self.inputs, &self.initial_state);
                Outputs::of(
                    &system,
                    self.start_time,
                    &self.initial_state,
                    &[0.0; quadrature::COUNT],
                )
            }
        };
    }

    /// The input ramp of a Real input's value reference.
    fn input_ramp(&mut self, vr: u32) -> Option<&mut Ramp> {
        match binding::of(vr)? {
            Binding::Input(ramp) => Some(ramp(&mut self.inputs)),
            _ => None,
        }
    }

    /// The system, time, state and quadratures at the current point.
    fn current_point(&self) -> (RotorSystem, f64, State, [f64; quadrature::COUNT]) {
        match &self.simulation {
            Some(sim) => match &self.exchange {
                Some(ex) => (
                    *sim.system(),
                    ex.time,
                    ex.state,
                    Self::exchange_quadratures(ex),
                ),
                None => (*sim.system(), sim.time(), *sim.state(), *sim.quadratures()),
            },
            None => (
                RotorSystem::new(self.params, self.inputs, &self.initial_state),
                self.start_time,
                self.initial_state,
                [0.0; quadrature::COUNT],
            ),
        }
    }

    /// The model's event functions and their rates at the current point.
    fn mode_functions(&self) -> ([f64; event::COUNT], [f64; event::COUNT]) {
        let (system, t, y, _) = self.current_point();
        let (dydt, _) = self.rhs();
        let (mut s, mut ds) = ([0.0; event::COUNT], [0.0; event::COUNT]);
        system.event_functions(t, &y, &dydt, &mut s, &mut ds);
        (s, ds)
    }

    /// The right-hand side at the current point as the Model Exchange derivative vector (the
    /// states' derivatives, then the seven energies' rates). der(rotor.Omega) is Ω' in both
    /// drive modes: in speed mode the slope of drive.Omega (0 in Model Exchange, which has no
    /// input derivatives).
    fn derivatives(&self) -> [f64; ME_STATES] {
        let (dydt, dqdt) = self.rhs();
        let mut dx = [0.0; ME_STATES];
        dx[..state::COUNT].copy_from_slice(&dydt);
        dx[state::OMEGA] = self.spin_acceleration(&dydt);
        for (k, &j) in ME_ENERGY_QUADRATURES.iter().enumerate() {
            dx[ME_FRICTION_ENERGY + k] = dqdt[j];
        }
        dx
    }

    /// Ω' along the right-hand side `dydt` of the current point.
    fn spin_acceleration(&self, dydt: &State) -> f64 {
        match &self.simulation {
            Some(sim) => sim.system().spin_acceleration(dydt),
            None => RotorSystem::new(self.params, self.inputs, &self.initial_state)
                .spin_acceleration(dydt),
        }
    }

    /// The right-hand side at the current point: state and quadrature derivatives.
    fn rhs(&self) -> (State, Quadratures) {
        let mut dydt = [0.0; state::COUNT];
        let mut dqdt = [0.0; quadrature::COUNT];
        let (system, t, y, _) = self.current_point();
        system.derivatives(t, &y, &mut dydt, &mut dqdt);
        (dydt, dqdt)
    }

    /// The first computed Real (output or local, e.g. a derivative) that is not finite, as
    /// "name = value" (for an instance that would otherwise report inf or NaN). The
    /// derivatives cost one right-hand side; `with_derivatives = false` skips them where the
    /// integrator has just checked them (after a successful step).
    fn non_finite_output(&self, with_derivatives: bool) -> Option<String> {
        use model_description::Causality::{Local, Output};
        let computed = interface::VARIABLES
            .iter()
            .filter(|v| matches!(v.causality, Output | Local))
            .filter(|v| v.base_type == model_description::BaseType::Real);
        let dx = if with_derivatives {
            self.derivatives()
        } else {
            [0.0; ME_STATES]
        };
        let mut values = computed.filter_map(|v| {
            let value = match binding::of(v.value_reference) {
                Some(Binding::Derivative(_)) if !with_derivatives => return None,
                Some(Binding::Derivative(i)) => dx[i],
                _ => self.get_real(v.value_reference),
            };
            Some((v.name, value))
        });
        values
            .find(|(_, value)| !value.is_finite())
            .map(|(name, value)| format!("{name} = {value}"))
    }

    /// Set a Real (a state before initialization, an input or a parameter) without the
    /// overflow check of `set_real`.
    fn apply_real(&mut self, vr: u32, value: f64) -> Result<(), String> {
        match binding::of(vr) {
            Some(Binding::State(i)) => {
                self.initial_state[i] = value;
                self.refresh_outputs();
                return Ok(());
            }
            Some(Binding::Input(ramp)) => *ramp(&mut self.inputs) = Ramp::constant(value),
            Some(Binding::Setting(setting)) => *setting(&mut self.settings) = value,
            Some(Binding::Parameter(parameter, _)) => {
                let before = self.params;
                *parameter(&mut self.params) = value;
                if let Err(e) = self.apply_tunable() {
                    self.params = before;
                    return Err(e);
                }
            }
            _ => return Err(format!("value reference {vr} is not a settable Real")),
        }
        self.apply_inputs();
        Ok(())
    }

    /// The state-vector index of a state's value reference.
    #[cfg(test)]
    fn state_index(vr: u32) -> Option<usize> {
        match binding::of(vr)? {
            Binding::State(i) => Some(i),
            _ => None,
        }
    }

    /// A tunable parameter changed after initialization: hand it to the simulation (a jump
    /// of the energy it causes is taken at the current point, the importer's in Model
    /// Exchange).
    fn apply_tunable(&mut self) -> Result<(), String> {
        let exchange = self.exchange;
        if let Some(sim) = &mut self.simulation {
            match exchange {
                Some(ex) => sim
                    .set_parameters_at(self.params, ex.time, &ex.state)
                    .map(|_| ()),
                None => sim.set_parameters(self.params),
            }
            .map_err(|e| e.to_string())?;
        }
        Ok(())
    }

    fn apply_inputs(&mut self) {
        let exchange = self.exchange;
        if let Some(sim) = &mut self.simulation {
            match exchange {
                Some(ex) => {
                    sim.set_inputs_at(self.inputs, ex.time, &ex.state);
                }
                None => sim.set_inputs(self.inputs),
            }
        }
        self.refresh_outputs();
    }

    /// `fmi2DoStep`/`fmi3DoStep` from `t` to `t + h`, or (`stop_at_event`) to the first event
    /// inside, whose time is returned.
    fn step(
        &mut self,
        t: f64,
        h: f64,
        stop_at_event: bool,
        log: &mut dyn FnMut(LogCategory, &str),
    ) -> (StepResult, Option<f64>) {
        let Some(sim) = &mut self.simulation else {
            let function = if stop_at_event {
                "fmi3DoStep"
            } else {
                "fmi2DoStep"
            };
            return (
                StepResult::Error(format!("{function}: the model is not initialized")),
                None,
            );
        };
        let t_end = t + h;
        // A step budget in proportion to the step (10^5 plus one per 10 ns, at most 10^7), so
        // that a hopeless step ends in a Discard within a fraction of a second, not minutes.
        let budget = crate::solver::step_budget(h);
        sim.set_max_steps(budget);
        let t_end = t_end.max(sim.time());
        let result = if stop_at_event {
            sim.advance_to_first_event(t_end)
        } else {
            sim.advance_to(t_end).map(|report| (report, None))
        };
        self.log_new_events(log);
        self.refresh_outputs();
        match result {
            Ok((_, event)) => match self.non_finite_output(false) {
                None => (StepResult::Ok, event),
                Some(problem) => (
                    StepResult::Error(format!("the outputs overflow: {problem}")),
                    event,
                ),
            },
            // The glue frames it with the function, the step and the last successful time.
            Err(e) => (StepResult::Discard(e.to_string()), None),
        }
    }

    /// The events since the last call, one logEvents message each. Nothing is formatted when
    /// logEvents would not be delivered (`fmi_core::log_enabled`): then `fmi2DoStep` allocates
    /// nothing (docs/fmi-conformance.md, real-time use).
    fn log_new_events(&mut self, log: &mut dyn FnMut(LogCategory, &str)) {
        let Some(sim) = &self.simulation else { return };
        let system = sim.system();
        if !fmi_core::log_enabled(LogCategory::Events) {
            self.events_logged = system.event_total;
            return;
        }
        let lost = system
            .event_total
            .saturating_sub(self.events_logged)
            .saturating_sub(crate::model::system::EVENT_LOG_LEN as u64);
        if lost > 0 {
            log(
                LogCategory::Events,
                &format!("{lost} contact events in this step were not logged (too many)"),
            );
        }
        for e in system.events_since(self.events_logged) {
            let message = match e.kind {
                ContactEventKind::Onset => format!(
                    "contact onset at t = {:.12} s, impact velocity {:.6e} m/s (contact #{})",
                    e.time, e.penetration_rate, system.contact_count
                ),
                ContactEventKind::Loss => format!(
                    "contact loss at t = {:.12} s, separation velocity {:.6e} m/s, peak normal force {:.6e} N",
                    e.time, -e.penetration_rate, e.peak_normal_force
                ),
                ContactEventKind::ForceReleased => {
                    format!("Hunt-Crossley normal force reached 0 at t = {:.12} s (fast rebound, still touching)", e.time)
                }
                ContactEventKind::ForceRestored => format!("Hunt-Crossley normal force positive again at t = {:.12} s", e.time),
                ContactEventKind::Stick => format!(
                    "stick at t = {:.12} s: slip speed 0, tangential force {:.6e} N within mu N",
                    e.time, e.peak_normal_force
                ),
                ContactEventKind::Slip => format!(
                    "slip at t = {:.12} s: the force needed to stick, {:.6e} N, reached mu N",
                    e.time, e.peak_normal_force
                ),
                ContactEventKind::SlipReversed => format!(
                    "slip reversed at t = {:.12} s: sticking would need {:.6e} N, more than mu N",
                    e.time, e.peak_normal_force
                ),
            };
            log(LogCategory::Events, &message);
        }
        self.events_logged = system.event_total;
    }
}

impl CoSimModel for RotorFmu {
    const MODEL_IDENTIFIER: &'static str = "RotorAuxBearing";
    const GUID: &'static str = crate::GUID;

    fn variables() -> &'static [Variable] {
        interface::VARIABLES
    }

    fn new() -> Self {
        let inputs = Inputs {
            drive_speed: Ramp::constant(interface::defaults::DRIVE_OMEGA),
            ..Inputs::default()
        };
        let mut fmu = RotorFmu {
            params: Parameters::default(),
            settings: settings_default(),
            experiment_tolerance: None,
            start_time: 0.0,
            inputs,
            initial_state: {
                let mut y = [0.0; state::COUNT];
                y[state::OMEGA] = interface::defaults::ROTOR_OMEGA;
                y
            },
            start_levitated: false,
            simulation: None,
            outputs: Outputs::default(),
            events_logged: 0,
            exchange: None,
        };
        fmu.refresh_outputs();
        fmu
    }

    fn get_real(&self, vr: u32) -> f64 {
        match binding::of(vr) {
            Some(Binding::State(i)) => self.state_value(i),
            Some(Binding::Derivative(i)) => self.derivatives()[i],
            Some(Binding::Input(ramp)) => ramp(&mut { self.inputs }).at(self.time()),
            Some(Binding::Parameter(parameter, _)) => *parameter(&mut { self.params }),
            Some(Binding::Setting(setting)) => *setting(&mut { self.settings }),
            Some(Binding::Output(output)) => output(&self.outputs),
            _ => f64::NAN,
        }
    }

    fn get_integer(&self, vr: u32) -> i32 {
        match binding::of(vr) {
            Some(Binding::Count(count)) => count(&self.outputs).min(i32::MAX as u64) as i32,
            Some(Binding::Choice(choice)) => (choice.get)(&self.params),
            Some(Binding::SettingChoice(choice)) => (choice.get)(&self.settings),
            _ => 0,
        }
    }

    fn get_boolean(&self, vr: u32) -> bool {
        match binding::of(vr) {
            Some(Binding::Switch(switch)) => *switch(&mut { self.inputs }),
            Some(Binding::StartLevitated) => self.start_levitated,
            Some(Binding::Flag(flag)) => flag(&self.outputs),
            _ => false,
        }
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), String> {
        let (inputs, params) = (self.inputs, self.params);
        self.apply_real(vr, value)?;
        // After initialization a finite input or tunable parameter can still overflow the
        // model (drive.Omega = 1e300 squares to inf): refuse it and keep the previous value.
        if self.simulation.is_some() {
            if let Some(problem) = self.non_finite_output(true) {
                self.inputs = inputs;
                self.params = params;
                // Both were valid before the change.
                let _ = self.apply_tunable();
                self.apply_inputs();
                return Err(format!("the value makes the model overflow: {problem}"));
            }
        }
        Ok(())
    }

    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), String> {
        match binding::of(vr) {
            Some(Binding::Choice(choice)) => {
                (choice.set)(&mut self.params, binding::name(vr), value)?
            }
            Some(Binding::SettingChoice(choice)) => {
                (choice.set)(&mut self.settings, binding::name(vr), value)?
            }
            _ => return Err(format!("value reference {vr} is not a settable Integer")),
        }
        self.refresh_outputs();
        Ok(())
    }

    fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), String> {
        match binding::of(vr) {
            Some(Binding::Switch(switch)) => *switch(&mut self.inputs) = value,
            Some(Binding::StartLevitated) => {
                self.start_levitated = value;
                return Ok(());
            }
            _ => return Err(format!("value reference {vr} is not a settable Boolean")),
        }
        self.apply_inputs();
        Ok(())
    }

    fn setup_experiment(&mut self, start_time: f64, tolerance: Option<f64>) {
        self.start_time = start_time;
        self.experiment_tolerance = tolerance;
        // No time passes before initialization: a ramp set so far starts at the start time.
        let [fx, fy] = &mut self.inputs.amb_force;
        let [ix, iy] = &mut self.inputs.amb_current;
        for ramp in [
            fx,
            fy,
            &mut self.inputs.drive_speed,
            &mut self.inputs.drive_torque,
            ix,
            iy,
        ] {
            ramp.t_ref = start_time;
        }
        self.refresh_outputs();
    }

    fn exit_initialization(&mut self) -> Result<(), String> {
        let settings = SolverSettings {
            rtol: self.rtol_in_use(),
            ..self.settings
        };
        let initial = self.start_state()?;
        let sim = Simulation::new(self.params, self.inputs, settings, self.start_time, initial)
            .map_err(|e| e.to_string())?;
        self.simulation = Some(sim);
        self.exchange = None;
        self.events_logged = 0;
        self.refresh_outputs();
        if let Some(problem) = self.non_finite_output(true) {
            self.simulation = None;
            self.refresh_outputs();
            return Err(format!(
                "the start state (rotor.x = {}, rotor.y = {}, rotor.vx = {}, rotor.vy = {}) gives {problem}: \
                 the values overflow",
                self.initial_state[0], self.initial_state[1], self.initial_state[2], self.initial_state[3]
            ));
        }
        Ok(())
    }

    fn initialization_message(&self) -> Option<String> {
        let rtol = self.rtol_in_use();
        Some(match self.experiment_tolerance {
            Some(tol) if tol < self.settings.rtol => format!(
                "relative tolerance {rtol:e} (the experiment's tolerance, tighter than solver.rtol = {:e})",
                self.settings.rtol
            ),
            Some(tol) => format!(
                "relative tolerance {rtol:e} (solver.rtol; the experiment's tolerance {tol:e} does not loosen it)"
            ),
            None => format!("relative tolerance {rtol:e} (solver.rtol)"),
        })
    }

    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn FnMut(LogCategory, &str)) -> StepResult {
        self.step(t, h, false, log).0
    }

    /// FMI 3.0 early return: the step ends right after the first contact onset or loss (or
    /// stick–slip transition, Hunt–Crossley force release) the integrator locates inside it,
    /// with the mode switched ([`Simulation::advance_to_first_event`]).
    fn do_step_to_event(&mut self, t: f64, h: f64, log: LogSink<'_>) -> (StepResult, Option<f64>) {
        self.step(t, h, true, log)
    }

    fn time(&self) -> f64 {
        if let Some(ex) = &self.exchange {
            return ex.time;
        }
        self.simulation
            .as_ref()
            .map_or(self.start_time, |s| s.time())
    }

    const STATE_VERSION: u32 = snapshot::STATE_VERSION;

    fn serialize(&self, out: &mut Vec<u8>) {
        snapshot::write(self, out);
    }

    fn deserialize(bytes: &[u8]) -> Result<Self, String> {
        snapshot::read(bytes)
    }

    const MAX_OUTPUT_DERIVATIVE_ORDER: i32 = 1;

    /// A first derivative makes the input the ramp `u(t) = u(t_c) + u' (t - t_c)` from the
    /// current time `t_c` on, over this step and (unless the importer sets it again) the
    /// following ones; `fmi2SetReal` makes it constant again.
    fn set_real_input_derivative(&mut self, vr: u32, order: i32, value: f64) -> Result<(), String> {
        if order != 1 {
            return Err(
                "only first derivatives are interpolated (the input is a linear ramp over the \
                 step)"
                    .into(),
            );
        }
        let now = self.time();
        let ramp = self
            .input_ramp(vr)
            .ok_or_else(|| format!("value reference {vr} is not a Real input"))?;
        *ramp = Ramp {
            value: ramp.at(now),
            slope: value,
            t_ref: now,
        };
        self.apply_inputs();
        Ok(())
    }

    /// First derivatives at the current point, from the right-hand side in the current mode
    /// (one-sided at an event): the states' derivatives, and for every other Real output the
    /// chain rule of [`Outputs::rates`] (the contact law's derivative, the whirl's, the
    /// energies' dissipation rates; contact.Nmax: N' while N is at its running maximum and
    /// increasing, else 0). Every Real output answers.
    fn get_real_output_derivative(&self, vr: u32, order: i32) -> Result<f64, String> {
        if order != 1 {
            return Err(
                "only first derivatives are provided (maxOutputDerivativeOrder=\"1\")".into(),
            );
        }
        let (system, t, y, _) = self.current_point();
        let (dydt, dqdt) = self.rhs();
        match binding::of(vr) {
            Some(Binding::State(state::OMEGA)) => Ok(system.spin_acceleration(&dydt)),
            Some(Binding::State(i)) => Ok(dydt[i]),
            Some(Binding::Output(output)) => {
                Ok(output(&Outputs::rates(&system, t, &y, &dydt, &dqdt)))
            }
            _ => Err(format!("value reference {vr} is not a Real output")),
        }
    }
}

/// Model Exchange (FMI 2.0.4 chapter 3): the importer integrates the twenty continuous states
/// (the thirteen of [`state`] and seven energies) and locates the contact events.
///
/// Event indicators are the raw, mode-independent functions, continuous across a mode switch
/// (a mode-signed indicator would jump from -0 to +0 when the mode switches, which an importer
/// that compares the indicators before and after the event takes for a second crossing):
/// - z0 = δ / c, the gap: the rotor touches while z0 > 0;
/// - z1 = 1 + 1.5 α δ', the Hunt–Crossley factor, while in Hertz contact (N is clamped to 0
///   while z1 < 0); +1 otherwise. It jumps only at a contact onset (to a value > 1, since
///   δ' > 0 there) or loss, instants that are events anyway.
/// - z2 = ψ'/Ω + 0.01, the whirl ratio less [`BACKWARD_WHIRL_RATIO`], while in contact; +1
///   otherwise (jumps only at an onset or a loss). whirl.backward (in contact and z2 < 0) is a Boolean output, so it may change only
///   in Event Mode: it is frozen at the value of the last event, and z2's sign changes make
///   the events at which it changes (the mode does not switch there).
/// - z3, z4: the stick–slip law's event functions (docs/model.md 8.2) while in contact with
///   that law, +1 otherwise: z3 = d v_s while slipping in direction d (slip → stick or
///   reversal at its root), z4 = μ N − |f*| while sticking (stick → slip at its root).
/// - z5–z8, with `amb.actuator = currents`: per axis x, y the actuator's clamp indicators
///   i_lim − |i_ref| and S − |ω_a (clamp(i_ref) − i)| (docs/actuator.md), mode-independent;
///   +1 for the spring–damper. `fmi2NewDiscreteStates` re-derives the clamps from them.
///
/// In Continuous-Time Mode the mode is frozen (as in the Co-Simulation integrator, which
/// integrates each mode past its event and interpolates back). `fmi2NewDiscreteStates`
/// switches the mode the signs call for (δ > 0: contact; δ = 0 exactly: the sign of δ'
/// decides, so that an importer that stops exactly on the root switches correctly), counts the
/// onset, and logs it under logEvents as Co-Simulation does. `fmi2CompletedIntegratorStep`
/// samples contact.Nmax.
///
/// The spin: in torque mode rotor.Omega is a state like the others, der(rotor.Omega) = Ω' of
/// the 3×3 system of docs/model.md 8.3. In speed mode the spin is the input drive.Omega, and
/// rotor.Omega reads it (fmi2GetContinuousStates too); its derivative is the input's slope,
/// which Model Exchange does not know (no input derivatives), so 0, and Ω' = 0 in the
/// unbalance force as before. The value an importer sets for it is not used in speed mode.
impl ModelExchange for RotorFmu {
    const NUMBER_OF_CONTINUOUS_STATES: usize = ME_STATES;
    const NUMBER_OF_EVENT_INDICATORS: usize = interface::NUMBER_OF_EVENT_INDICATORS as usize;

    fn enter_model_exchange(&mut self, _t: f64) -> Result<(), String> {
        let sim = self
            .simulation
            .as_ref()
            .ok_or("the model is not initialized")?;
        self.exchange = Some(Exchange {
            time: sim.time(),
            state: *sim.state(),
            energies: [0.0; ME_ENERGIES],
        });
        self.refresh_outputs();
        Ok(())
    }

    fn set_time(&mut self, t: f64) {
        if let Some(ex) = &mut self.exchange {
            ex.time = t;
            self.refresh_outputs();
        }
    }

    fn set_continuous_states(&mut self, x: &[f64]) {
        if let Some(ex) = &mut self.exchange {
            ex.state.copy_from_slice(&x[..state::COUNT]);
            ex.energies.copy_from_slice(&x[state::COUNT..ME_STATES]);
            self.refresh_outputs();
        }
    }

    fn get_continuous_states(&self, x: &mut [f64]) {
        let energies = self.exchange.map_or([0.0; ME_ENERGIES], |ex| ex.energies);
        x[..state::COUNT].copy_from_slice(self.state());
        x[state::OMEGA] = self.spin();
        x[state::COUNT..ME_STATES].copy_from_slice(&energies);
    }

    /// [`interface::state_nominals`] of the parameters in use: c for positions, c ω_n for
    /// velocities, 1 for θ, ω_n for the spins, ½ k1 c² for the energies (the scales of the Co-Simulation
    /// integrator's error control; at the defaults, the XML's `nominal` attributes).
    fn get_nominals_of_continuous_states(&self, nominals: &mut [f64]) {
        let p = &self.params;
        nominals.copy_from_slice(&interface::state_nominals(
            p.clearance,
            p.amb_stiffness,
            p.mass,
        ));
    }

    fn get_derivatives(&self, dx: &mut [f64]) {
        dx.copy_from_slice(&self.derivatives());
    }

    fn get_event_indicators(&self, z: &mut [f64]) {
        let (system, _, y, _) = self.current_point();
        let p = &system.params;
        let kin = system.kinematics(&y);
        z[event::GAP] = kin.penetration / p.clearance;
        z[event::DAMPING_FACTOR] = if system.mode.in_contact && p.contact_law == ContactLaw::Hertz {
            hunt_crossley_factor(p, kin.penetration_rate)
        } else {
            1.0
        };
        // whirl.backward = in contact and ψ'/Ω < BACKWARD_WHIRL_RATIO (the outputs are those of
        // this point).
        z[WHIRL_INDICATOR] = if system.mode.in_contact {
            self.outputs.whirl_ratio - BACKWARD_WHIRL_RATIO
        } else {
            1.0
        };
        let (s, _) = self.mode_functions();
        z[SLIP_INDICATOR] = s[event::SLIP];
        z[STICK_INDICATOR] = s[event::STICK];
        // The actuator's clamps: mode-independent indicators (continuous across a switch).
        for axis in 0..2 {
            let first = event::amb(axis, 0);
            let indicators = match p.amb_model {
                AmbModel::SpringDamper => [1.0; actuator::EVENTS],
                AmbModel::Currents => p.actuator.indicators(
                    y[state::CURRENT_X + axis],
                    system.inputs.amb_current[axis].at(self.time()),
                ),
            };
            z[first..first + actuator::EVENTS].copy_from_slice(&indicators);
        }
    }

    fn new_discrete_states(
        &mut self,
        log: &mut dyn FnMut(LogCategory, &str),
    ) -> Result<EventInfo, String> {
        let (Some(sim), Some(ex)) = (&mut self.simulation, &self.exchange) else {
            return Err("the model is not initialized for Model Exchange".into());
        };
        let (t, y) = (ex.time, ex.state);
        let q = Self::exchange_quadratures(ex);
        let system = &mut sim.system;
        let kin = system.kinematics(&y);
        // The sign of a value, or of its rate where the value is exactly 0, or `current`.
        let positive = crate::model::positive_from;
        let touching = positive(
            kin.penetration,
            kin.penetration_rate,
            system.mode.in_contact,
        );
        if touching != system.mode.in_contact {
            system.handle_event(t, &y, event::GAP);
        }
        if system.mode.in_contact && system.params.contact_law == ContactLaw::Hertz {
            let factor = hunt_crossley_factor(&system.params, kin.penetration_rate);
            let clamped = !positive(factor, 0.0, !system.mode.damping_clamped);
            if clamped != system.mode.damping_clamped {
                system.handle_event(t, &y, event::DAMPING_FACTOR);
            }
        }
        // Stick–slip: the slip speed reached 0 in the slip direction, or sticking needs more
        // than μ N (the mode-signed functions are negative, or 0 with a falling rate).
        // The mode functions of the current mode: evaluated once, again only after a
        // stick–slip event has changed the mode.
        let mut functions = None;
        if system.mode.in_contact && system.params.friction_model == FrictionModel::StickSlip {
            let (s, ds) = self.mode_functions();
            let system = &mut self.simulation.as_mut().expect("initialized").system;
            match [event::SLIP, event::STICK]
                .into_iter()
                .find(|&index| !positive(s[index], ds[index], true))
            {
                Some(index) => system.handle_event_at(t, &y, &q, index),
                None => functions = Some((s, ds)),
            }
        }
        // whirl.backward, in the mode after the events above: its mode-signed function is
        // negative, or 0 and falling (a Boolean output changes only in Event Mode).
        let (s, ds) = functions.unwrap_or_else(|| self.mode_functions());
        let system = &mut self.simulation.as_mut().expect("initialized").system;
        if !positive(s[event::WHIRL], ds[event::WHIRL], true) {
            system.handle_event_at(t, &y, &q, event::WHIRL);
        }
        // The actuator's clamps that hold from this point on.
        system.refresh_amb_modes(t, &y);
        system.observe(t, &y);
        self.log_new_events(log);
        self.refresh_outputs();
        Ok(EventInfo::default())
    }

    fn completed_integrator_step(&mut self, _log: &mut dyn FnMut(LogCategory, &str)) -> StepEvent {
        if let (Some(sim), Some(ex)) = (&mut self.simulation, &self.exchange) {
            sim.system.observe(ex.time, &ex.state);
            self.refresh_outputs();
        }
        StepEvent::default()
    }
}

#[cfg(test)]
mod test_fmu;

#[cfg(test)]
mod state_tests;

#[cfg(test)]
mod me_tests;

#[cfg(test)]
mod output_rate_tests;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::interface::vr;
    use model_description::{BaseType, Causality};

    /// The table's start values are the physics defaults (two places state them; this keeps
    /// them equal).
    #[test]
    fn table_start_values_are_the_physics_defaults() {
        let fmu = RotorFmu::new();
        for v in interface::VARIABLES {
            let Some(start) = v.start else { continue };
            let actual = match v.base_type {
                BaseType::Real => fmu.get_real(v.value_reference),
                BaseType::Integer | BaseType::Enumeration(_) => {
                    fmu.get_integer(v.value_reference) as f64
                }
                BaseType::Boolean => fmu.get_boolean(v.value_reference) as i32 as f64,
            };
            assert_eq!(actual, start, "{}", v.name);
        }
    }

    /// Every parameter and input of the table is settable, and reads back what was set.
    #[test]
    fn every_settable_variable_round_trips() {
        let settable = |v: &&Variable| {
            matches!(v.causality, Causality::Parameter | Causality::Input)
                || RotorFmu::state_index(v.value_reference).is_some()
        };
        for v in interface::VARIABLES.iter().filter(settable) {
            let mut fmu = RotorFmu::new();
            match v.base_type {
                BaseType::Real => {
                    let value = v.start.unwrap_or(0.0) * 0.5 + 1e-6;
                    fmu.set_real(v.value_reference, value)
                        .unwrap_or_else(|e| panic!("{}: {e}", v.name));
                    assert_eq!(fmu.get_real(v.value_reference), value, "{}", v.name);
                }
                BaseType::Enumeration(i) if v.causality == Causality::Parameter => {
                    // every code of the type, then one past the largest
                    let items = interface::ENUMERATIONS[i].items;
                    for &(_, value, _) in items {
                        fmu.set_integer(v.value_reference, value).unwrap();
                        assert_eq!(fmu.get_integer(v.value_reference), value, "{}", v.name);
                    }
                    let past = items.iter().map(|item| item.1).max().unwrap() + 1;
                    assert!(fmu
                        .set_integer(v.value_reference, past)
                        .unwrap_err()
                        .contains(v.name));
                }
                BaseType::Integer if v.causality == Causality::Parameter => {
                    panic!("{}: the table has no Integer parameters", v.name)
                }
                BaseType::Boolean => {
                    let value = !fmu.get_boolean(v.value_reference);
                    fmu.set_boolean(v.value_reference, value).unwrap();
                    assert_eq!(fmu.get_boolean(v.value_reference), value, "{}", v.name);
                }
                _ => {}
            }
        }
    }

    /// Each row's accessor is of the kind its causality and base type call for (a row cannot
    /// lack one: `variable_table!` does not compile a row without `=> accessor`).
    #[test]
    fn every_row_has_an_accessor_of_its_kind() {
        use model_description::Initial;
        use BaseType::{Boolean, Enumeration, Integer, Real};
        use Causality::{Input, Local, Output, Parameter};
        assert_eq!(interface::ACCESSORS.len(), interface::VARIABLES.len());
        for (v, binding) in interface::VARIABLES.iter().zip(interface::ACCESSORS) {
            let fits = match binding {
                Binding::Input(_) => (v.causality, v.base_type) == (Input, Real),
                Binding::Switch(_) => (v.causality, v.base_type) == (Input, Boolean),
                Binding::StartLevitated => (v.causality, v.base_type) == (Parameter, Boolean),
                Binding::Parameter(..) | Binding::Setting(_) => {
                    (v.causality, v.base_type) == (Parameter, Real)
                }
                Binding::Choice(_) | Binding::SettingChoice(_) => {
                    v.causality == Parameter && matches!(v.base_type, Enumeration(_))
                }
                Binding::State(_) => {
                    (v.causality, v.base_type, v.initial) == (Output, Real, Initial::Exact)
                }
                Binding::Output(_) => {
                    (v.causality, v.base_type, v.initial) == (Output, Real, Initial::Calculated)
                }
                Binding::Flag(_) => (v.causality, v.base_type) == (Output, Boolean),
                Binding::Count(_) => (v.causality, v.base_type) == (Output, Integer),
                Binding::Derivative(_) => (v.causality, v.base_type) == (Local, Real),
            };
            assert!(fits, "{}: its accessor is of the wrong kind", v.name);
        }
    }

    /// No two rows share storage: every settable Real set to a value of its own reads back
    /// that value; the states and `der(...)` variables cover their vectors once each, and
    /// each `der(x)` is bound to the index of `x` (ModelStructure's pairing).
    #[test]
    fn no_two_rows_share_a_field() {
        let mut fmu = RotorFmu::new();
        let settable: Vec<(u32, f64)> = interface::VARIABLES
            .iter()
            .zip(interface::ACCESSORS)
            .enumerate()
            .filter(|(_, (_, b))| {
                matches!(
                    b,
                    Binding::Input(_)
                        | Binding::Parameter(..)
                        | Binding::Setting(_)
                        | Binding::State(_)
                )
            })
            .map(|(i, (v, _))| (v.value_reference, 1000.0 + i as f64))
            .collect();
        for &(vr, value) in &settable {
            fmu.set_real(vr, value).unwrap();
        }
        for &(vr, value) in &settable {
            assert_eq!(fmu.get_real(vr), value, "value reference {vr}");
        }
        let indices = |wanted: fn(&Binding) -> Option<usize>| {
            let mut found: Vec<usize> = interface::ACCESSORS.iter().filter_map(wanted).collect();
            found.sort_unstable();
            found
        };
        let states = indices(|b| match b {
            Binding::State(i) => Some(*i),
            _ => None,
        });
        assert_eq!(states, (0..state::COUNT).collect::<Vec<_>>());
        let derivatives = indices(|b| match b {
            Binding::Derivative(i) => Some(*i),
            _ => None,
        });
        assert_eq!(derivatives, (0..ME_STATES).collect::<Vec<_>>());
        for pair in interface::CONTINUOUS_STATES.iter().take(state::COUNT) {
            let (Some(Binding::State(x)), Some(Binding::Derivative(dx))) =
                (binding::of(pair.state), binding::of(pair.derivative))
            else {
                panic!("state {} or its derivative is not bound as one", pair.state);
            };
            assert_eq!(x, dx, "value reference {}", pair.state);
        }
    }

    /// The experiment's tolerance tightens solver.rtol and never loosens it, and the message
    /// logged at initialization names the tolerance in use.
    #[test]
    fn the_experiment_tolerance_only_tightens_solver_rtol() {
        let rtol = interface::defaults::SOLVER_RTOL;
        for (tolerance, expected) in [(None, rtol), (Some(1e-4), rtol), (Some(1e-10), 1e-10)] {
            let mut fmu = RotorFmu::new();
            fmu.setup_experiment(0.0, tolerance);
            fmu.exit_initialization().unwrap();
            let used = fmu.simulation.as_ref().unwrap().integrator.settings.rtol;
            assert_eq!(used, expected, "tolerance {tolerance:?}");
            let message = fmu.initialization_message().unwrap();
            assert!(
                message.contains(&format!("relative tolerance {expected:e}")),
                "{message}"
            );
        }
        // A solver.rtol set looser than the experiment's tolerance is tightened to it.
        let mut fmu = RotorFmu::new();
        fmu.set_real(vr::SOLVER_RTOL, 1e-3).unwrap();
        fmu.setup_experiment(0.0, Some(1e-6));
        fmu.exit_initialization().unwrap();
        assert_eq!(
            fmu.simulation.as_ref().unwrap().integrator.settings.rtol,
            1e-6
        );
    }

    #[test]
    fn impossible_parameters_are_refused_at_initialization_by_name() {
        let mut fmu = RotorFmu::new();
        fmu.set_real(vr::ROTOR_M, -3.0).unwrap();
        let err = fmu.exit_initialization().unwrap_err();
        assert!(err.contains("rotor.m") && err.contains("-3"), "{err}");
    }

    /// rotor.startLevitated: the rotor starts on the AMB's steady orbit (docs/model.md row 2),
    /// so over one forcing period with the AMB on its distance from the bearing centre stays
    /// |H| m e Ω² and it comes back to its start (both to 1e-6 of the radius: no transient,
    /// which from rest would ring at ζ = 0.017 for seconds). η = 1.5 (orbit 0.175 c).
    #[test]
    fn a_levitated_start_is_the_steady_orbit() {
        let omega = 1.5 * Parameters::default().natural_frequency();
        let mut fmu = RotorFmu::new();
        fmu.set_real(vr::DRIVE_OMEGA, omega).unwrap();
        fmu.set_real(vr::ROTOR_THETA, 0.7).unwrap();
        fmu.set_boolean(vr::START_LEVITATED, true).unwrap();
        fmu.setup_experiment(0.0, None);
        fmu.exit_initialization().unwrap();
        let orbit = levitated::orbit(&fmu.params, &fmu.inputs, omega, 0.7);
        let p = &fmu.params;
        assert!(
            (orbit.radius / p.clearance - 0.175).abs() < 1e-3,
            "{orbit:?}"
        );
        let start = [fmu.get_real(vr::ROTOR_X), fmu.get_real(vr::ROTOR_Y)];
        assert_eq!(start, orbit.position);
        let period = std::f64::consts::TAU / omega;
        for k in 0..64 {
            let t = k as f64 * period / 64.0;
            assert_eq!(
                fmu.do_step(t, period / 64.0, &mut |_, _| {}),
                StepResult::Ok
            );
            let r = fmu.get_real(vr::ROTOR_X).hypot(fmu.get_real(vr::ROTOR_Y));
            assert!(
                (r - orbit.radius).abs() < 1e-6 * orbit.radius,
                "r = {r:e} at step {k}"
            );
        }
        let end = [fmu.get_real(vr::ROTOR_X), fmu.get_real(vr::ROTOR_Y)];
        let moved = (end[0] - start[0]).hypot(end[1] - start[1]);
        assert!(
            moved < 1e-6 * orbit.radius,
            "moved {moved:e} m over a period"
        );
        assert_eq!(fmu.get_integer(vr::CONTACT_COUNT), 0);
    }

    /// At η = 1 the steady orbit would be e/(2ζ) = 2.8 c, and with the AMB off there is none:
    /// initialization refuses both, naming the parameter.
    #[test]
    fn a_levitated_start_the_amb_cannot_hold_is_refused() {
        let mut fmu = RotorFmu::new();
        fmu.set_boolean(vr::START_LEVITATED, true).unwrap();
        let err = fmu.exit_initialization().unwrap_err();
        assert!(
            err.starts_with("rotor.startLevitated = true: at Omega"),
            "{err}"
        );
        assert!(err.contains("reaches 2.8"), "{err}");
        let mut fmu = RotorFmu::new();
        fmu.set_real(vr::DRIVE_OMEGA, 1285.0).unwrap();
        fmu.set_boolean(vr::START_LEVITATED, true).unwrap();
        fmu.set_boolean(vr::AMB_ACTIVE, false).unwrap();
        let err = fmu.exit_initialization().unwrap_err();
        assert!(err.contains("amb.active = false"), "{err}");
    }
}
