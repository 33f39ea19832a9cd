//! The model behind the RotorTwoBearings FMU (docs/two-planes.md, "The FMU"): the table's
//! fields, and [`fmi_core::CoSimModel`] over [`TwoBearingSystem`] and the `Integrator` of
//! `rotor_aux_bearing`. The thin crate `fmu/rotor_two_bearings` exports it.
//!
//! Model Exchange is [`exchange`] (`impl fmi_core::ModelExchange`).
//!
//! # Behaviour inside a communication step
//! The inputs (`drive.Omega`, `ambA.active`, `ambA.Fx`, `ambA.Fy`, and B's) are held at the
//! values set for the step's start (zero-order hold), `drive.Omega` or follows the ramp its
//! first derivative sets (fmi2SetRealInputDerivatives): a changed input restarts the
//! integrator at the communication point. With FMI 3.0 event mode and early return a step
//! ends right after the first contact onset or loss (or clamp switch) inside it. Every contact onset and loss of both bearings, and every
//! release and restoration of the Hunt–Crossley clamp, is located inside the step by the
//! integrator's event handling (docs/architecture.md), not at the communication points.
//! Parameters are validated once, at fmi2ExitInitializationMode, by
//! [`Parameters::validate`]: a refused value gives one message naming its variable.

use fmi_core::access::Value;
use fmi_core::serial::{Reader, Writer};
use fmi_core::{access, Access, CoSimModel, LogCategory, LogSink, StepResult};
use model_description::{Causality, Enumerated, RowIndex, Variable};
use nalgebra::Vector2;
use rotor_aux_bearing::model::actuator::{AmbModel, Clamp, ForceLaw, Mode};
use rotor_aux_bearing::model::contact::{whirl_ratio, Kinematics};
use rotor_aux_bearing::model::{
    ContactLaw, ContactMode, DriveMode, FrictionModel, Mount, RaceModel, Ramp,
};
use rotor_aux_bearing::solver::{HybridSystem, Integrator, Method, SolverSettings};
use std::cell::{Cell, RefCell};

use crate::contacts::{bearing_kinematics, event, quadrature, Quadratures, TwoBearingSystem};
use crate::interface::{self, vr};
use crate::parameters::Parameters;
use crate::rotor::{Inputs, SpeedRamp};
use crate::state::{State, N};

/// The interface GUID of [`interface`]: what instantiation checks.
pub const GUID: &str = interface::GUID.as_str();

/// Value reference → row of [`interface::VARIABLES`], checked at compile time.
const INDEX: RowIndex<400> = RowIndex::new(interface::VARIABLES);

type TwoPlaneIntegrator = Integrator<N, { quadrature::COUNT }, { event::COUNT }>;

/// Index of the first energy in the Model Exchange state vector: the physics states
/// ([`crate::state`]) come first, then the quadratures in their order.
pub const FIRST_ENERGY: usize = N;
/// Length of the Model Exchange state vector.
pub const ME_STATES: usize = N + quadrature::COUNT;

/// The time step of [`CoSimModel::get_real_output_derivative`]'s central difference along
/// the motion (s): its truncation error is (omega eps)^2 / 6, 1e-8 relative at the contact's
/// 1e4 rad/s, its rounding 1e-16 x / eps.
const OUTPUT_RATE_STEP: f64 = 1e-8;

/// A point of the motion: time, state and quadratures (the energies).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Point {
    pub(crate) t: f64,
    pub(crate) y: State,
    pub(crate) q: Quadratures,
}

/// The running simulation, from fmi2ExitInitializationMode on.
#[derive(Clone, Debug)]
struct Run {
    system: TwoBearingSystem,
    solver: TwoPlaneIntegrator,
    /// Model Exchange: the point the importer set (its integrator owns the motion; `solver`
    /// stays idle and `system` holds the modes and records). `None` in Co-Simulation.
    exchange: Option<Point>,
    /// E0 of `energy.balanceResidual`: the energy at the start plus its jumps where an input
    /// changed it (an AMB switched, a jump of drive.Omega), as the planar
    /// `RotorSystem::energy_reference`.
    energy_reference: f64,
}

/// The system built before initialization for the parameters, inputs and start state it
/// was built with (`None`: the physics refuses them), so that the outputs read before
/// initialization build it once, and again only after one of them changed.
#[derive(Clone, Debug)]
struct PreInitSystem {
    params: Parameters,
    inputs: Inputs,
    y: State,
    system: Option<TwoBearingSystem>,
}

/// What one bearing's output rows show.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BearingOutputs {
    /// The axis at the station relative to the bearing centre (m).
    pub offset: [f64; 2],
    pub active: bool,
    pub count: i32,
    pub penetration: f64,
    pub normal: f64,
    pub peak: f64,
    /// |friction force| (N).
    pub friction: f64,
    /// The slip velocity v_s (m/s).
    pub slip: f64,
    /// The contact force on the rotor (N).
    pub force: [f64; 2],
    /// ψ'/Ω of the station's offset.
    pub whirl_ratio: f64,
    /// In contact and whirling backward (the mode's whirl direction, switched at located
    /// events: ψ'/Ω < the planar `BACKWARD_WHIRL_RATIO`).
    pub backward: bool,
    /// The time spent whirling backward so far (s).
    pub backward_time: f64,
}

/// One instance of the two-plane rotor FMU: the table's fields, the start state and, once
/// initialized, the running system and its integrator.
#[derive(Clone, Debug)]
pub struct RotorTwoBearings {
    /// The physics' parameters (the per-bearing laws are set from `contact_law` and
    /// `slip_regularisation` at initialization), with `ambA.active`, `ambB.active`.
    pub(crate) params: Parameters,
    /// `contact.law`'s code, checked at initialization.
    pub(crate) contact_law: i32,
    /// `contact.vSlip` of both bearings (m/s).
    pub(crate) slip_regularisation: f64,
    /// `bearingA.mount`'s and `bearingB.mount`'s codes, checked at initialization.
    pub(crate) mount: [i32; 2],
    /// `race.motion`'s code (both bearings), checked at initialization.
    pub(crate) race_motion: i32,
    /// `contact.frictionModel`'s code (both bearings), checked at initialization.
    pub(crate) friction_model: i32,
    /// `drive.mode`'s code, checked at initialization.
    pub(crate) drive_mode: i32,
    /// `drive.torque` (N m; torque mode).
    pub(crate) drive_torque: f64,
    /// `solver.rtol`, `solver.maxStep` (the method from `method`).
    pub(crate) settings: SolverSettings,
    /// `solver.method`'s code, checked at initialization.
    pub(crate) method: i32,
    /// `drive.Omega` (rad/s) at `drive_t_ref`, its slope (rad/s²; the input derivative) and
    /// the time it was set.
    pub(crate) omega: f64,
    drive_slope: f64,
    drive_t_ref: f64,
    /// `ambA.Fx`, `ambA.Fy`, `ambB.Fx`, `ambB.Fy` (N).
    pub(crate) amb_force: [[f64; 2]; 2],
    /// `ambA.ix`, `ambA.iy`, `ambB.ix`, `ambB.iy` (A): each a ramp, its slope the input
    /// derivative (docs/two-planes.md section 11).
    pub(crate) amb_current: [[Ramp; 2]; 2],
    /// `amb.actuator`'s and `amb.forceLaw`'s codes, checked at initialization.
    pub(crate) amb_model: i32,
    pub(crate) force_law: i32,
    /// The states' start values (settable before initialization).
    pub(crate) start: State,
    /// `rotor.startLevitated`: initialization starts from the AMBs' steady orbit
    /// ([`crate::linear::levitated_start`]) instead of `start`'s translation and tilt.
    pub(crate) start_levitated: bool,
    tolerance: Option<f64>,
    start_time: f64,
    run: Option<Run>,
    /// Before initialization: the last system [`Self::with_system`] built.
    pre_init: RefCell<Option<PreInitSystem>>,
    /// While [`Self::first_non_finite`] runs: the rates of the point, evaluated once for all
    /// the `der(...)` rows instead of once per row (docs/two-planes.md section 10).
    rates_in_check: Cell<Option<[f64; ME_STATES]>>,
    /// Likewise the two bearings' outputs, once for all their rows.
    bearings_in_check: Cell<Option<[BearingOutputs; 2]>>,
}

impl RotorTwoBearings {
    /// The point now: the importer's in Model Exchange, the integrator's once running, the
    /// start values before.
    pub(crate) fn point(&self) -> Point {
        match &self.run {
            Some(Run {
                exchange: Some(p), ..
            }) => *p,
            Some(run) => Point {
                t: run.solver.t(),
                y: *run.solver.state(),
                q: *run.solver.quadratures(),
            },
            None => Point {
                t: self.start_time,
                y: self.start,
                q: [0.0; quadrature::COUNT],
            },
        }
    }

    /// The state now (see [`Self::point`]).
    pub fn state(&self) -> State {
        self.point().y
    }

    /// Quadrature `i` (an energy, J) now.
    pub(crate) fn energy(&self, i: usize) -> f64 {
        self.point().q[i]
    }

    /// The drive speed as set: `drive.Omega` and its ramp.
    pub(crate) fn drive(&self) -> SpeedRamp {
        SpeedRamp {
            omega: self.omega,
            slope: self.drive_slope,
            t_ref: self.drive_t_ref,
        }
    }

    /// `drive.Omega` now (on its ramp).
    pub(crate) fn drive_now(&self) -> f64 {
        self.drive().at(self.point().t)
    }

    /// `fmi2SetReal` of `drive.Omega`: constant from now on.
    pub(crate) fn set_drive(&mut self, omega: f64) {
        self.omega = omega;
        self.drive_slope = 0.0;
        self.drive_t_ref = self.point().t;
    }

    /// `ambA.ix` (`j` = A, `axis` = 0) … now (on its ramp).
    pub(crate) fn current_command(&self, j: usize, axis: usize) -> f64 {
        self.amb_current[j][axis].at(self.point().t)
    }

    /// `fmi2SetReal` of a current command: constant from now on.
    pub(crate) fn set_current_command(&mut self, j: usize, axis: usize, value: f64) {
        self.amb_current[j][axis] = Ramp {
            value,
            slope: 0.0,
            t_ref: self.point().t,
        };
    }

    /// `ambA.saturated`: either axis of AMB `j` at its current or slew limit (its modes;
    /// false with the spring–damper and before initialization with parameters the physics
    /// refuses).
    pub(crate) fn saturated(&self, j: usize) -> bool {
        let p = self.point();
        self.with_system(&p.y, |s| s.amb_modes()[j].iter().any(|m| m.saturated()))
            .unwrap_or(false)
    }

    /// The inputs as set now.
    fn inputs(&self) -> Inputs {
        Inputs {
            drive: self.drive(),
            drive_torque: self.drive_torque,
            amb_force: self.amb_force.map(|[x, y]| Vector2::new(x, y)),
            amb_current: self.amb_current,
        }
    }

    /// The parameters of the physics: the table's, with the laws' and the race's choices
    /// applied to both bearings, each bearing's mount and the drive mode (the choices by their
    /// codes, a bad code refused naming its variable).
    pub(crate) fn physics(&self) -> Result<Parameters, String> {
        let law = ContactLaw::from_code_of("contact.law", self.contact_law)?;
        let friction = FrictionModel::from_code_of("contact.frictionModel", self.friction_model)?;
        let race = RaceModel::from_code_of("race.motion", self.race_motion)?;
        let mounts = [
            Mount::from_code_of("bearingA.mount", self.mount[0])?,
            Mount::from_code_of("bearingB.mount", self.mount[1])?,
        ];
        let mut p = self.params;
        p.drive_mode = DriveMode::from_code_of("drive.mode", self.drive_mode)?;
        p.amb_model = AmbModel::from_code_of("amb.actuator", self.amb_model)?;
        let force_law = ForceLaw::from_code_of("amb.forceLaw", self.force_law)?;
        for amb in &mut p.amb {
            amb.actuator.law = force_law;
        }
        for (b, mount) in p.bearing.iter_mut().zip(mounts) {
            b.params.contact_law = law;
            b.params.slip_regularisation = self.slip_regularisation;
            b.params.friction_model = friction;
            b.params.race_model = race;
            b.params.mount = mount;
        }
        Ok(p)
    }

    /// Bearing `k` is in contact and sticking (the stick-slip law's mode; false under the
    /// regularised friction and before initialization).
    pub(crate) fn sticking(&self, k: usize) -> bool {
        self.run
            .as_ref()
            .is_some_and(|r| r.system.bearings[k].mode.sticking)
    }

    /// The solver settings: the table's, the method by its code, the tolerance of
    /// fmi2SetupExperiment only tightening `solver.rtol` (as RotorAuxBearing).
    fn solver_settings(&self) -> Result<SolverSettings, String> {
        let mut s = self.settings;
        s.method = Method::from_code_of("solver.method", self.method)?;
        if !(s.rtol > 0.0 && s.rtol <= 1.0) {
            return Err(format!(
                "parameter solver.rtol = {}: must be in (0, 1]",
                s.rtol
            ));
        }
        if !(s.max_step > 0.0 && s.max_step.is_finite()) {
            return Err(format!(
                "parameter solver.maxStep = {}: must be > 0 and finite",
                s.max_step
            ));
        }
        if let Some(tol) = self.tolerance.filter(|t| *t > 0.0 && t.is_finite()) {
            s.rtol = s.rtol.min(tol);
        }
        Ok(s)
    }

    /// The system for the current parameters and inputs at state `y` (validated).
    fn system(&self, y: &State) -> Result<TwoBearingSystem, String> {
        let p = self.physics()?;
        TwoBearingSystem::new(p, self.inputs(), y).map_err(|e| e.to_string())
    }

    /// Bearing `k`'s first contact onset so far: its time (s) and impact velocity δ' (m/s).
    pub fn first_impact(&self, k: usize) -> Option<(f64, f64)> {
        self.run
            .as_ref()
            .and_then(|r| r.system.bearings[k].first_impact)
    }

    /// The state initialization starts from: the start values, or with `rotor.startLevitated`
    /// the AMBs' steady orbit at drive.Omega and rotor.theta's start value (docs/two-planes.md
    /// section 9), refused where it is not inside both clearances.
    fn start_state(&self) -> Result<State, String> {
        if !self.start_levitated {
            return Ok(self.start);
        }
        let p = self.physics()?;
        p.validate().map_err(|e| e.to_string())?;
        if p.amb.iter().any(|a| !a.active) {
            return Err("rotor.startLevitated = true needs ambA.active and ambB.active".into());
        }
        if p.currents() {
            return Err(
                "rotor.startLevitated = true needs amb.actuator = springDamper (the orbit of the spring-dampers)"
                    .into(),
            );
        }
        let y = crate::linear::levitated_start(&p, self.omega, self.start[crate::state::THETA])
            .map_err(|e| format!("rotor.startLevitated = true: {e}"))?;
        for (k, name) in ["A", "B"].into_iter().enumerate() {
            let kin = bearing_kinematics(&p.bearing[k], k, &y);
            if kin.penetration >= 0.0 {
                return Err(format!(
                    "rotor.startLevitated = true: the levitated orbit touches bearing {name} \
                     (penetration {} m)",
                    kin.penetration
                ));
            }
        }
        Ok(y)
    }

    /// `f` of the running system, or before initialization of one built at `y` (None where
    /// the physics refuses the parameters). The one built before initialization is kept with
    /// the parameters, inputs and state it was built for, and rebuilt when any differs: a
    /// parameter set before initialization is seen by the next output read.
    fn with_system<R>(&self, y: &State, f: impl FnOnce(&TwoBearingSystem) -> R) -> Option<R> {
        if let Some(run) = &self.run {
            return Some(f(&run.system));
        }
        let params = self.physics().ok()?;
        let inputs = self.inputs();
        let mut cache = self.pre_init.borrow_mut();
        let fresh = cache
            .as_ref()
            .is_some_and(|c| c.params == params && c.inputs == inputs && c.y == *y);
        if !fresh {
            let system = TwoBearingSystem::new(params, inputs, y).ok();
            *cache = Some(PreInitSystem {
                params,
                inputs,
                y: *y,
                system,
            });
        }
        cache.as_ref().and_then(|c| c.system.as_ref()).map(f)
    }

    /// The state `y` at `t` with Ω the spin (drive.Omega in speed mode, where the state
    /// rotor.Omega is not used): the point at which the energy E is evaluated.
    fn with_spin(system: &TwoBearingSystem, t: f64, y: &State) -> State {
        let mut y = *y;
        y[crate::state::OMEGA] = system.spin(t, &y);
        y
    }

    /// `energy.mechanical` (J): the energy E of docs/two-planes.md section 2
    /// (`TwoBearingSystem::energy`) at the current point, with Ω the spin; 0 before
    /// initialization with parameters the physics refuses.
    pub(crate) fn mechanical_energy(&self) -> f64 {
        let p = self.point();
        self.with_system(&p.y, |s| s.energy(p.t, &Self::with_spin(s, p.t, &p.y)))
            .unwrap_or(0.0)
    }

    /// `energy.balanceResidual` (J): E − E0 − (drive and input work − the dissipations) of
    /// `TwoBearingSystem::energy_balance` with E0 the run's energy reference (the energy now
    /// before initialization, so 0 there).
    pub(crate) fn energy_residual(&self) -> f64 {
        let p = self.point();
        let reference = match &self.run {
            Some(run) => run.energy_reference,
            None => self.mechanical_energy(),
        };
        self.with_system(&p.y, |s| {
            s.energy_balance(p.t, &Self::with_spin(s, p.t, &p.y), &p.q, reference)
                .0
        })
        .unwrap_or(0.0)
    }

    /// Bearing `k`'s outputs now; before initialization with parameters the physics refuses,
    /// only the geometry (the rest 0).
    pub fn bearing(&self, k: usize) -> BearingOutputs {
        if let Some(bearings) = self.bearings_in_check.get() {
            return bearings[k];
        }
        let p = self.point();
        let outputs = |system: &TwoBearingSystem| {
            let record = system.bearings[k];
            let contact = system.contact(k, p.t, &p.y).expect("bearing A or B");
            let kin: Kinematics = contact.kinematics;
            let f = contact.force;
            BearingOutputs {
                offset: [kin.offset.x, kin.offset.y],
                active: record.mode.in_contact,
                count: i32::try_from(record.contact_count).unwrap_or(i32::MAX),
                penetration: kin.penetration,
                normal: f.normal.max(0.0),
                peak: record.peak_normal_force,
                friction: f.friction.abs(),
                slip: f.slip_velocity,
                force: [f.force.x, f.force.y],
                whirl_ratio: whirl_ratio(kin.whirl_speed(), system.spin(p.t, &p.y)),
                backward: record.mode.in_contact && record.mode.backward_whirl,
                backward_time: record.backward_whirl_time(p.t),
            }
        };
        self.with_system(&p.y, outputs).unwrap_or_else(|| {
            let kin = bearing_kinematics(&self.params.bearing[k], k, &p.y);
            BearingOutputs {
                offset: [kin.offset.x, kin.offset.y],
                active: kin.penetration > 0.0,
                count: 0,
                penetration: kin.penetration,
                normal: 0.0,
                peak: 0.0,
                friction: 0.0,
                slip: 0.0,
                force: [0.0; 2],
                whirl_ratio: 0.0,
                backward: false,
                backward_time: 0.0,
            }
        })
    }

    /// The right-hand side at the current point in the current mode as the Model Exchange
    /// derivative vector (the states' derivatives, then the quadratures' rates); NaN before
    /// initialization with parameters the physics refuses.
    pub(crate) fn rates(&self) -> [f64; ME_STATES] {
        let p = self.point();
        self.with_system(&p.y, |system| {
            let mut dx = [f64::NAN; ME_STATES];
            let (mut dydt, mut dqdt) = ([0.0; N], [0.0; quadrature::COUNT]);
            system.derivatives(p.t, &p.y, &mut dydt, &mut dqdt);
            dx[..N].copy_from_slice(&dydt);
            dx[FIRST_ENERGY..].copy_from_slice(&dqdt);
            dx
        })
        .unwrap_or([f64::NAN; ME_STATES])
    }

    /// Element `i` of [`Self::rates`] (a `der(x)` row).
    pub(crate) fn derivative(&self, i: usize) -> f64 {
        match self.rates_in_check.get() {
            Some(rates) => rates[i],
            None => self.rates()[i],
        }
    }

    /// The first output or local Real that is not finite, as "name = value"
    /// ([`access::first_non_finite`], with the rates and the bearings' outputs evaluated once
    /// for all their rows: the check runs after every step, docs/fmi-conformance.md "Outputs
    /// stay finite").
    fn first_non_finite(&self) -> Option<String> {
        self.rates_in_check.set(Some(self.rates()));
        self.bearings_in_check
            .set(Some([self.bearing(0), self.bearing(1)]));
        let problem = access::first_non_finite(self);
        self.rates_in_check.set(None);
        self.bearings_in_check.set(None);
        problem
    }

    /// Apply the inputs set since the last step: a changed input or AMB switch rebuilds the
    /// system (the bearings' records carry on) and restarts the integrator at its point.
    fn apply_inputs(&mut self) -> Result<(), String> {
        let inputs = self.inputs();
        let active = self.params.amb.map(|a| a.active);
        let Some(run) = &self.run else {
            return Ok(());
        };
        let same_inputs = run.system.rotor().inputs == inputs;
        let same_switches = run.system.params().amb.map(|a| a.active) == active;
        if same_inputs && same_switches {
            return Ok(());
        }
        let Point { t, y, .. } = self.point();
        let records = run.system.bearings;
        let modes = run.system.amb_modes();
        let exchange = run.exchange.is_some();
        let mut system = self.system(&y)?;
        system.bearings = records;
        // A jump of Ω makes ψ'/Ω jump: the whirl directions the state now implies.
        system.refresh_whirl(t, &y);
        // A command that jumped: the actuators' modes it now implies. In Model Exchange the
        // modes change in event mode only (new_discrete_states): an input is set in
        // continuous-time mode before the importer sets the states of its time, so the
        // point here may be another.
        system.set_amb_modes(modes);
        if !exchange {
            system.refresh_actuators(t, &y);
        }
        let run = self.run.as_mut().expect("running");
        // E's jump (an AMB spring switched, a jump of the spin) moves the reference.
        let energy = |s: &TwoBearingSystem| s.energy(t, &Self::with_spin(s, t, &y));
        run.energy_reference += energy(&system) - energy(&run.system);
        run.system = system;
        run.solver.invalidate();
        Ok(())
    }

    /// `fmi2DoStep`/`fmi3DoStep` from `t` to `t + h`, or (`stop_at_event`) to the first event
    /// inside, whose time is returned; the onsets are logged under logEvents.
    fn step(
        &mut self,
        t: f64,
        h: f64,
        stop_at_event: bool,
        log: LogSink<'_>,
    ) -> (StepResult, Option<f64>) {
        if let Err(why) = self.apply_inputs() {
            return (StepResult::Error(why), None);
        }
        let Some(run) = self.run.as_mut() else {
            return (
                StepResult::Error("the model is not initialized".into()),
                None,
            );
        };
        let before = run.system.bearings.map(|b| b.contact_count);
        let t_end = t + h;
        // The planar FMU's step budget: a hopeless step is a quick Discard (src/adapter/mod.rs).
        run.solver
            .set_max_steps(rotor_aux_bearing::solver::step_budget(h));
        let result = if stop_at_event {
            run.solver.advance_to_first_event(&mut run.system, t_end)
        } else {
            run.solver
                .advance_to(&mut run.system, t_end)
                .map(|report| (report, None))
        };
        log_onsets(&run.system, before, (t, t_end), log);
        match result {
            Ok((_, event)) => match self.first_non_finite() {
                None => (StepResult::Ok, event),
                Some(problem) => (
                    StepResult::Error(format!("the outputs overflow: {problem}")),
                    None,
                ),
            },
            Err(why) => (
                StepResult::Discard(format!("the integrator stopped: {why}")),
                None,
            ),
        }
    }
}

/// An actuator clamp's code in the FMU state: free 0, upper 1, lower 2.
fn clamp_code(clamp: Clamp) -> u8 {
    match clamp {
        Clamp::Free => 0,
        Clamp::Upper => 1,
        Clamp::Lower => 2,
    }
}

/// The clamp of [`clamp_code`]'s `code`.
fn clamp_of(code: u8) -> Result<Clamp, String> {
    match code {
        0 => Ok(Clamp::Free),
        1 => Ok(Clamp::Upper),
        2 => Ok(Clamp::Lower),
        _ => Err(format!("actuator clamp code {code} is not 0, 1 or 2")),
    }
}

/// One logEvents message per bearing with onsets since the counts `before`, over `span`
/// (nothing is formatted when logEvents would not be delivered).
fn log_onsets(system: &TwoBearingSystem, before: [u64; 2], span: (f64, f64), log: LogSink<'_>) {
    if !fmi_core::log_enabled(LogCategory::Events) {
        return;
    }
    for (k, name) in ["A", "B"].into_iter().enumerate() {
        let onsets = system.bearings[k].contact_count - before[k];
        if onsets > 0 {
            log(
                LogCategory::Events,
                &format!(
                    "bearing{name}: {onsets} contact onset(s) in ({}, {}] s",
                    span.0, span.1
                ),
            );
        }
    }
}

impl CoSimModel for RotorTwoBearings {
    const MODEL_IDENTIFIER: &'static str = "RotorTwoBearings";
    const GUID: &'static str = GUID;

    fn variables() -> &'static [Variable] {
        interface::VARIABLES
    }

    /// Every parameter and input at its table start value, the states at their starts.
    fn new() -> Self {
        access::with_starts(RotorTwoBearings {
            params: Parameters::default(),
            contact_law: ContactLaw::Hertz.code(),
            slip_regularisation: 0.0,
            mount: [0; 2],
            race_motion: 0,
            friction_model: 0,
            drive_mode: 0,
            drive_torque: 0.0,
            settings: SolverSettings::default(),
            method: Method::Dop853.code(),
            omega: 0.0,
            drive_slope: 0.0,
            drive_t_ref: 0.0,
            amb_force: [[0.0; 2]; 2],
            amb_current: [[Ramp::default(); 2]; 2],
            amb_model: 0,
            force_law: 0,
            start: [0.0; N],
            start_levitated: false,
            tolerance: None,
            start_time: 0.0,
            run: None,
            pre_init: RefCell::new(None),
            rates_in_check: Cell::new(None),
            bearings_in_check: Cell::new(None),
        })
    }

    fn access(vr: u32) -> Option<Access<Self>> {
        INDEX.row(vr).map(|row| interface::ACCESSORS[row])
    }

    /// An input changed after initialization reaches the system at once (Model Exchange's
    /// derivatives and every output reflect it; a Co-Simulation step restarts there).
    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), String> {
        let before = access::real::<Self>(vr).map(|get| get(self));
        access::set(self, vr, Value::Real(value))?;
        self.apply_inputs()?;
        // As the planar FMU: after initialization a finite input can still overflow the
        // model (ambA.Fx = -1.8e308 gives an infinite acceleration); refuse it and keep the
        // previous value (docs/fmi-conformance.md, "Outputs stay finite").
        if self.run.is_some() {
            if let (Some(problem), Some(old)) = (self.first_non_finite(), before) {
                access::set(self, vr, Value::Real(old))?;
                self.apply_inputs()?;
                return Err(format!("the value makes the model overflow: {problem}"));
            }
        }
        Ok(())
    }

    fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), String> {
        access::set(self, vr, Value::Boolean(value))?;
        self.apply_inputs()
    }

    fn setup_experiment(&mut self, start_time: f64, tolerance: Option<f64>) {
        self.start_time = start_time;
        self.tolerance = tolerance;
        // No time passes before initialization: a ramp set so far starts at the start time.
        self.drive_t_ref = start_time;
        for ramp in self.amb_current.iter_mut().flatten() {
            ramp.t_ref = start_time;
        }
    }

    fn exit_initialization(&mut self) -> Result<(), String> {
        let settings = self.solver_settings()?;
        let start = self.start_state()?;
        let system = self.system(&start)?;
        let solver = system.integrator(settings, self.start_time, start);
        let t0 = self.start_time;
        let energy_reference = system.energy(t0, &Self::with_spin(&system, t0, &start));
        self.run = Some(Run {
            system,
            solver,
            exchange: None,
            energy_reference,
        });
        // As the planar FMU: a start state whose outputs overflow is refused rather than
        // reported as inf (docs/fmi-conformance.md, "Outputs stay finite").
        if let Some(problem) = self.first_non_finite() {
            self.run = None;
            return Err(format!(
                "the start state (rotor.x = {}, rotor.y = {}) gives {problem}: the values overflow",
                start[crate::state::X],
                start[crate::state::Y]
            ));
        }
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn FnMut(LogCategory, &str)) -> StepResult {
        self.step(t, h, false, log).0
    }

    /// FMI 3.0 early return: the step ends right after the first contact onset or loss (or
    /// Hunt–Crossley clamp switch) of either bearing that the integrator locates inside it,
    /// with the mode switched (`Integrator::advance_to_first_event`).
    fn do_step_to_event(&mut self, t: f64, h: f64, log: LogSink<'_>) -> (StepResult, Option<f64>) {
        self.step(t, h, true, log)
    }

    fn time(&self) -> f64 {
        self.point().t
    }

    /// 5: the inputs and parameters in table order ([`access::write_settable`]), the drive's
    /// slope and reference time, the current commands' ramps, the start time and tolerance,
    /// then, once running, the time, state, quadratures, the energy reference, both bearings'
    /// records (with the stick-slip modes and sticks, the whirl direction and the backward
    /// whirl's time), the actuators' modes and the Model Exchange point (if any). The
    /// integrator's step-size history is not kept: a restored state continues from its point
    /// with a fresh start (to the tolerance, not bit for bit; an fmi2GetFMUstate copy
    /// continues bit for bit).
    const STATE_VERSION: u32 = 5;

    fn serialize(&self, out: &mut Vec<u8>) {
        let mut w = Writer::new(out);
        access::write_settable(self, &mut w);
        w.f64(self.drive_slope);
        w.f64(self.drive_t_ref);
        for ramp in self.amb_current.iter().flatten() {
            w.f64s(&[ramp.value, ramp.slope, ramp.t_ref]);
        }
        w.f64s(&self.start);
        w.f64(self.start_time);
        w.option_f64(self.tolerance);
        w.bool(self.run.is_some());
        if let Some(run) = &self.run {
            w.f64(run.solver.t());
            w.f64s(run.solver.state());
            w.f64s(run.solver.quadratures());
            w.f64(run.energy_reference);
            for record in &run.system.bearings {
                w.bool(record.mode.in_contact);
                w.bool(record.mode.damping_clamped);
                w.u64(record.contact_count);
                w.f64(record.peak_normal_force);
                w.option_f64(record.first_impact.map(|(t, _)| t));
                w.option_f64(record.first_impact.map(|(_, v)| v));
                w.bool(record.mode.sticking);
                w.bool(record.mode.slip_backward);
                w.bool(record.mode.backward_whirl);
                w.u64(record.stick_count);
                w.option_f64(record.first_stick);
                w.f64(record.backward_whirl_time);
                w.f64(record.backward_whirl_since);
            }
            for mode in run.system.amb_modes().iter().flatten() {
                w.u8(clamp_code(mode.command));
                w.u8(clamp_code(mode.slew));
            }
            w.bool(run.exchange.is_some());
            if let Some(p) = &run.exchange {
                w.f64(p.t);
                w.f64s(&p.y);
                w.f64s(&p.q);
            }
        }
    }

    fn deserialize(bytes: &[u8]) -> Result<Self, String> {
        let mut r = Reader::new(bytes);
        let mut model = RotorTwoBearings::new();
        access::read_settable(&mut model, &mut r)?;
        model.drive_slope = r.f64("drive slope")?;
        model.drive_t_ref = r.f64("drive reference time")?;
        for ramp in model.amb_current.iter_mut().flatten() {
            let [value, slope, t_ref] = r.f64s("current command")?;
            *ramp = Ramp {
                value,
                slope,
                t_ref,
            };
        }
        model.start = r.f64s("start state")?;
        model.start_time = r.f64("start time")?;
        model.tolerance = r.option_f64("tolerance")?;
        if r.bool("running")? {
            let t = r.f64("time")?;
            let y: State = r.f64s("state")?;
            let q: Quadratures = r.f64s("quadratures")?;
            let energy_reference = r.f64("energy reference")?;
            let mut system = model.system(&y)?;
            for record in &mut system.bearings {
                let in_contact = r.bool("in contact")?;
                let damping_clamped = r.bool("damping clamped")?;
                record.contact_count = r.u64("contact count")?;
                record.peak_normal_force = r.f64("peak normal force")?;
                let time = r.option_f64("first impact time")?;
                let speed = r.option_f64("first impact speed")?;
                record.first_impact = time.zip(speed);
                record.mode = ContactMode {
                    in_contact,
                    damping_clamped,
                    sticking: r.bool("sticking")?,
                    slip_backward: r.bool("slip backward")?,
                    backward_whirl: r.bool("backward whirl")?,
                };
                record.stick_count = r.u64("stick count")?;
                record.first_stick = r.option_f64("first stick time")?;
                record.backward_whirl_time = r.f64("backward whirl time")?;
                record.backward_whirl_since = r.f64("start of the backward whirl")?;
                if record.mode.backward_whirl && !record.mode.in_contact {
                    return Err("the state whirls backward out of contact".into());
                }
            }
            let mut modes = [[Mode::default(); 2]; 2];
            for mode in modes.iter_mut().flatten() {
                mode.command = clamp_of(r.u8("actuator command clamp")?)?;
                mode.slew = clamp_of(r.u8("actuator slew clamp")?)?;
            }
            if !system.params().currents() && modes.iter().flatten().any(|m| m.saturated()) {
                return Err(
                    "the state has actuator clamps with amb.actuator = springDamper".into(),
                );
            }
            system.set_amb_modes(modes);
            let settings = model.solver_settings()?;
            let mut solver = system.integrator(settings, t, y);
            solver.set_state(t, y, q);
            let exchange = if r.bool("model exchange")? {
                Some(Point {
                    t: r.f64("exchange time")?,
                    y: r.f64s("exchange state")?,
                    q: r.f64s("exchange energies")?,
                })
            } else {
                None
            };
            model.run = Some(Run {
                system,
                solver,
                exchange,
                energy_reference,
            });
        }
        r.finish("RotorTwoBearings state")?;
        Ok(model)
    }

    const MAX_OUTPUT_DERIVATIVE_ORDER: i32 = 1;

    /// A first derivative of `drive.Omega` makes it the ramp Ω(t) = Ω(t_c) + Ω' (t − t_c) from
    /// the current time t_c on (the physics takes Ω' in the unbalance and gyroscopic terms),
    /// over this step and the following ones until `fmi2SetReal` makes it constant again.
    /// Likewise a current command's (`ambA.ix`, …: docs/two-planes.md section 11), whose
    /// slope enters the actuator's event functions. The AMB force inputs are held over the
    /// step: the physics has no force ramp yet.
    fn set_real_input_derivative(&mut self, vr: u32, order: i32, value: f64) -> Result<(), String> {
        if order != 1 {
            return Err(
                "only first derivatives are interpolated (drive.Omega and the current commands are linear ramps over the step)"
                    .into(),
            );
        }
        let commands = [
            (vr::AMB_A_IX, 0, 0),
            (vr::AMB_A_IY, 0, 1),
            (vr::AMB_B_IX, 1, 0),
            (vr::AMB_B_IY, 1, 1),
        ];
        if let Some(&(_, j, axis)) = commands.iter().find(|c| c.0 == vr) {
            if !value.is_finite() {
                return Err(format!("the derivative {value} is not finite"));
            }
            let now = self.time();
            let ramp = &mut self.amb_current[j][axis];
            *ramp = Ramp {
                value: ramp.at(now),
                slope: value,
                t_ref: now,
            };
            return self.apply_inputs();
        }
        if vr != vr::DRIVE_OMEGA {
            return Err("only drive.Omega and the current commands are interpolated; the AMB force inputs are held over the step (docs/two-planes.md section 8)".into());
        }
        let now = self.time();
        self.omega = self.drive().at(now);
        self.drive_slope = value;
        self.drive_t_ref = now;
        self.apply_inputs()
    }

    /// The first derivative of a Real output at the current point: the central difference of
    /// the output along the motion, in the current mode (one-sided at an event): the output
    /// at (t ± ε, y ± ε y', q ± ε q') with (y', q') the right-hand side and ε
    /// [`OUTPUT_RATE_STEP`]. Exact but for rounding for the states and energies (linear in
    /// the point); the Nmax and count records are 0 (they change only at steps and events).
    fn get_real_output_derivative(&self, vr: u32, order: i32) -> Result<f64, String> {
        if order != 1 {
            return Err(
                "only first derivatives are provided (maxOutputDerivativeOrder=\"1\")".into(),
            );
        }
        let output = INDEX
            .row(vr)
            .map(|row| &interface::VARIABLES[row])
            .filter(|v| v.causality == Causality::Output);
        let (Some(_), Some(get)) = (output, access::real::<Self>(vr)) else {
            return Err(format!("value reference {vr} is not a Real output"));
        };
        if self.run.is_none() {
            return Err("the model is not initialized: there is no motion yet".into());
        }
        let p = self.point();
        let dx = self.rates();
        let along = |sign: f64| {
            let h = sign * OUTPUT_RATE_STEP;
            let mut m = self.clone();
            m.run.as_mut().expect("running").exchange = Some(Point {
                t: p.t + h,
                y: std::array::from_fn(|i| p.y[i] + h * dx[i]),
                q: std::array::from_fn(|i| p.q[i] + h * dx[FIRST_ENERGY + i]),
            });
            get(&m)
        };
        Ok((along(1.0) - along(-1.0)) / (2.0 * OUTPUT_RATE_STEP))
    }
}

mod exchange;

#[cfg(test)]
mod tests;
