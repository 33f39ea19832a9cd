//! The model behind the RotorTwoBearings FMU (docs/two-planes.md, "The FMU"): the table's
//! fields, and [`fmi_core::CoSimModel`] over [`TwoBearingSystem`] and the `Integrator` of
//! `rotor_aux_bearing`. The thin crate `fmu/rotor_two_bearings` exports it.
//!
//! # Behaviour inside a communication step
//! The inputs (`drive.Omega`, `ambA.active`, `ambA.Fx`, `ambA.Fy`, and B's) are held at the
//! values set for the step's start (zero-order hold): a changed input restarts the integrator
//! at the communication point. Every contact onset and loss of both bearings, and every
//! release and restoration of the Hunt–Crossley clamp, is located inside the step by the
//! integrator's event handling (docs/architecture.md), not at the communication points.
//! Parameters are validated once, at fmi2ExitInitializationMode, by
//! [`Parameters::validate`]: a refused value gives one message naming its variable.

use fmi_core::serial::{Reader, Writer};
use fmi_core::{access, Access, CoSimModel, LogCategory, StepResult};
use model_description::{Enumerated, RowIndex, Variable};
use nalgebra::Vector2;
use rotor_aux_bearing::model::contact::Kinematics;
use rotor_aux_bearing::model::{ContactLaw, ContactMode};
use rotor_aux_bearing::solver::{Integrator, Method, SolverSettings};

use crate::contacts::{bearing_kinematics, event, quadrature, Quadratures, TwoBearingSystem};
use crate::interface;
use crate::parameters::Parameters;
use crate::rotor::{Inputs, SpeedRamp};
use crate::state::{State, N};

/// The interface GUID of [`interface`]: what instantiation checks.
pub const GUID: &str = interface::GUID.as_str();

/// Value reference → row of [`interface::VARIABLES`], checked at compile time.
const INDEX: RowIndex<256> = RowIndex::new(interface::VARIABLES);

type TwoPlaneIntegrator = Integrator<N, { quadrature::COUNT }, { event::COUNT }>;

/// The running simulation, from fmi2ExitInitializationMode on.
#[derive(Clone, Debug)]
struct Run {
    system: TwoBearingSystem,
    solver: TwoPlaneIntegrator,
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
    pub friction_heat: f64,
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
    /// `solver.rtol`, `solver.maxStep` (the method from `method`).
    pub(crate) settings: SolverSettings,
    /// `solver.method`'s code, checked at initialization.
    pub(crate) method: i32,
    /// `drive.Omega` (rad/s).
    pub(crate) omega: f64,
    /// `ambA.Fx`, `ambA.Fy`, `ambB.Fx`, `ambB.Fy` (N).
    pub(crate) amb_force: [[f64; 2]; 2],
    /// The states' start values (settable before initialization).
    pub(crate) start: State,
    tolerance: Option<f64>,
    start_time: f64,
    run: Option<Run>,
}

impl RotorTwoBearings {
    /// The state now: the integrator's once running, the start values before.
    pub fn state(&self) -> State {
        self.run.as_ref().map_or(self.start, |r| *r.solver.state())
    }

    /// The inputs as set now.
    fn inputs(&self) -> Inputs {
        Inputs {
            drive: SpeedRamp::constant(self.omega),
            amb_force: self.amb_force.map(|[x, y]| Vector2::new(x, y)),
        }
    }

    /// The parameters of the physics: the table's, with the laws' choices applied to both
    /// bearings.
    fn physics(&self) -> Result<Parameters, String> {
        let law = ContactLaw::from_code_of("contact.law", self.contact_law)?;
        let mut p = self.params;
        for b in &mut p.bearing {
            b.params.contact_law = law;
            b.params.slip_regularisation = self.slip_regularisation;
        }
        Ok(p)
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

    /// Bearing `k`'s outputs now.
    pub fn bearing(&self, k: usize) -> BearingOutputs {
        let y = self.state();
        let (kin, active, count, normal, peak, heat): (Kinematics, _, _, _, _, _) = match &self.run
        {
            Some(run) => {
                let t = run.solver.t();
                let record = run.system.bearings[k];
                let contact = run.system.contact(k, t, &y).expect("bearing A or B");
                (
                    contact.kinematics,
                    record.mode.in_contact,
                    i32::try_from(record.contact_count).unwrap_or(i32::MAX),
                    contact.force.normal.max(0.0),
                    record.peak_normal_force,
                    run.solver.quadratures()[quadrature::FRICTION_HEAT + k],
                )
            }
            None => {
                let b = &self.params.bearing[k];
                let kin = bearing_kinematics(b, &y);
                (kin, kin.penetration > 0.0, 0, 0.0, 0.0, 0.0)
            }
        };
        BearingOutputs {
            offset: [kin.offset.x, kin.offset.y],
            active,
            count,
            penetration: kin.penetration,
            normal,
            peak,
            friction_heat: heat,
        }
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
        let y = *run.solver.state();
        let records = run.system.bearings;
        let mut system = self.system(&y)?;
        system.bearings = records;
        let run = self.run.as_mut().expect("running");
        run.system = system;
        run.solver.invalidate();
        Ok(())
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
            settings: SolverSettings::default(),
            method: Method::Dop853.code(),
            omega: 0.0,
            amb_force: [[0.0; 2]; 2],
            start: [0.0; N],
            tolerance: None,
            start_time: 0.0,
            run: None,
        })
    }

    fn access(vr: u32) -> Option<Access<Self>> {
        INDEX.row(vr).map(|row| interface::ACCESSORS[row])
    }

    fn setup_experiment(&mut self, start_time: f64, tolerance: Option<f64>) {
        self.start_time = start_time;
        self.tolerance = tolerance;
    }

    fn exit_initialization(&mut self) -> Result<(), String> {
        let settings = self.solver_settings()?;
        let system = self.system(&self.start)?;
        let solver = system.integrator(settings, self.start_time, self.start);
        self.run = Some(Run { system, solver });
        // As the planar FMU: a start state whose outputs overflow is refused rather than
        // reported as inf (docs/fmi-conformance.md, "Outputs stay finite").
        if let Some(problem) = access::first_non_finite(self) {
            self.run = None;
            return Err(format!(
                "the start state (rotor.x = {}, rotor.y = {}) gives {problem}: the values overflow",
                self.start[crate::state::X],
                self.start[crate::state::Y]
            ));
        }
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn FnMut(LogCategory, &str)) -> StepResult {
        if let Err(why) = self.apply_inputs() {
            return StepResult::Error(why);
        }
        let Some(run) = self.run.as_mut() else {
            return StepResult::Error("fmi2DoStep before initialization".into());
        };
        let before = run.system.bearings.map(|b| b.contact_count);
        // The planar FMU's step budget: a hopeless step is a quick Discard (src/adapter/mod.rs).
        run.solver
            .set_max_steps(rotor_aux_bearing::solver::step_budget(h));
        if let Err(why) = run.solver.advance_to(&mut run.system, t + h) {
            return StepResult::Discard(format!("the integrator stopped: {why}"));
        }
        // Nothing is formatted when logEvents would not be delivered, so that a step
        // allocates nothing then (docs/fmi-conformance.md, fmu/rotor_two_bearings/tests/no_alloc.rs).
        let log_events = fmi_core::log_enabled(LogCategory::Events);
        for (k, name) in ["A", "B"].into_iter().enumerate() {
            let onsets = run.system.bearings[k].contact_count - before[k];
            if onsets > 0 && log_events {
                log(
                    LogCategory::Events,
                    &format!(
                        "bearing{name}: {onsets} contact onset(s) in ({t}, {}] s",
                        t + h
                    ),
                );
            }
        }
        match access::first_non_finite(self) {
            None => StepResult::Ok,
            Some(problem) => StepResult::Error(format!("the outputs overflow: {problem}")),
        }
    }

    fn time(&self) -> f64 {
        self.run.as_ref().map_or(self.start_time, |r| r.solver.t())
    }

    /// 1: the inputs and parameters in table order ([`access::write_settable`]), the start
    /// time and tolerance, then, once running, the time, state, quadratures and both
    /// bearings' records. The integrator's step-size history is not kept: a restored state
    /// continues from its point with a fresh start (to the tolerance, not bit for bit; an
    /// fmi2GetFMUstate copy continues bit for bit).
    const STATE_VERSION: u32 = 1;

    fn serialize(&self, out: &mut Vec<u8>) {
        let mut w = Writer::new(out);
        access::write_settable(self, &mut w);
        w.f64s(&self.start);
        w.f64(self.start_time);
        w.option_f64(self.tolerance);
        w.bool(self.run.is_some());
        if let Some(run) = &self.run {
            w.f64(run.solver.t());
            w.f64s(run.solver.state());
            w.f64s(run.solver.quadratures());
            for record in &run.system.bearings {
                w.bool(record.mode.in_contact);
                w.bool(record.mode.damping_clamped);
                w.u64(record.contact_count);
                w.f64(record.peak_normal_force);
                w.option_f64(record.first_impact.map(|(t, _)| t));
                w.option_f64(record.first_impact.map(|(_, v)| v));
            }
        }
    }

    fn deserialize(bytes: &[u8]) -> Result<Self, String> {
        let mut r = Reader::new(bytes);
        let mut model = RotorTwoBearings::new();
        access::read_settable(&mut model, &mut r)?;
        model.start = r.f64s("start state")?;
        model.start_time = r.f64("start time")?;
        model.tolerance = r.option_f64("tolerance")?;
        if r.bool("running")? {
            let t = r.f64("time")?;
            let y: State = r.f64s("state")?;
            let q: Quadratures = r.f64s("quadratures")?;
            let mut system = model.system(&y)?;
            for record in &mut system.bearings {
                record.mode = ContactMode {
                    in_contact: r.bool("in contact")?,
                    damping_clamped: r.bool("damping clamped")?,
                    ..ContactMode::default()
                };
                record.contact_count = r.u64("contact count")?;
                record.peak_normal_force = r.f64("peak normal force")?;
                let time = r.option_f64("first impact time")?;
                let speed = r.option_f64("first impact speed")?;
                record.first_impact = time.zip(speed);
            }
            let settings = model.solver_settings()?;
            let mut solver = system.integrator(settings, t, y);
            solver.set_state(t, y, q);
            model.run = Some(Run { system, solver });
        }
        r.finish("RotorTwoBearings state")?;
        Ok(model)
    }
}

#[cfg(test)]
mod tests;
