//! AmbController: a PID position controller of an AMB-levitated rotor, packaged as an FMI 2.0
//! Co-Simulation FMU on the generic FMI glue (crate `fmi2`), like RotorAuxBearing.
//!
//! - [`interface`]: the variable table, the single source of truth of the interface; each
//!   row carries its [`Access`], through which fmi_core's default getters, setters and
//!   FMU-state bytes reach the fields;
//! - [`pid`]: the control law of one axis (plain Rust);
//! - [`speed`]: the drive's speed loop, the torque command `drive.torque` (plain Rust);
//! - [`AmbController`]: the model behind the glue; the thin crate `fmu/amb_controller`
//!   exports it as the shared library.
//!
//! # Behaviour inside a communication step
//! The inputs `sensor.x`, `sensor.y`, `sensor.Omega` are held at the values the importer set
//! for the step's start (zero-order hold); the controller states are integrated exactly for
//! those held inputs (see [`pid`]; the speed loop's integrator also for the speed command,
//! which is a known function of time, see [`speed`]). The outputs at a communication point t
//! are the law's value for the states at t and the inputs set at t (direct feedthrough: an
//! output reflects an input set after the last step). Until the first step the derivative
//! filter follows the error, so the first measurement gives no derivative kick. From the first
//! communication point t ≥ tFail on (with the glue's round-off tolerance of
//! 1e-9 max(|t|, 1) s) the forces and the drive torque are 0 and the states are frozen: power
//! loss of the AMB and the drive together. The speed command `drive.Omega` goes on (it is the
//! set point, not a power stage).

pub mod current;
pub mod interface;
pub mod pid;
pub mod speed;

use current::{CurrentConversion, OutputKind};
use fmi_core::serial::{Reader, Writer};
use fmi_core::{access, Access, CoSimModel, LogCategory, LogSink, StepResult};
use model_description::{Causality, Enumerated, RowIndex, Variable};
use pid::{Axis, Command, Gains};
use speed::{DriveGains, SpeedLoop, Torque};

/// The interface GUID of [`interface`]: what instantiation checks, computed from the table by
/// the function the XML writers use.
/// Its modelDescription.xml files are [`interface::INTERFACE`]'s `fmi2_xml` and `fmi3_xml`.
pub const GUID: &str = interface::GUID.as_str();

/// Index of `sensor.Omega` in the measured inputs.
pub const SPEED: usize = 2;

/// Value reference → row of [`interface::VARIABLES`], checked at compile time.
const INDEX: RowIndex<128> = RowIndex::new(interface::VARIABLES);

/// The drive-speed command: constant, linear ramp, constant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SpeedRamp {
    pub omega_start: f64,
    pub omega_end: f64,
    pub t_start: f64,
    pub t_end: f64,
}

impl SpeedRamp {
    pub fn at(&self, t: f64) -> f64 {
        if t >= self.t_end {
            self.omega_end
        } else if t <= self.t_start {
            self.omega_start
        } else {
            let s = (t - self.t_start) / (self.t_end - self.t_start);
            self.omega_start + s * (self.omega_end - self.omega_start)
        }
    }

    /// The slope of the command just after `t` (the one a step starting at `t` sees): the
    /// ramp's inside [tStart, tEnd), 0 elsewhere (a step, tEnd = tStart, has none). A corner
    /// within the glue's round-off tolerance 1e-9 max(|t|, 1) s before `t` counts as passed
    /// (as tFail does), so that a communication point that misses tEnd by round-off does not
    /// feed forward a whole step of ramp that is not there.
    pub fn slope(&self, t: f64) -> f64 {
        let tolerance = 1e-9 * t.abs().max(1.0);
        if self.t_start - tolerance <= t && t < self.t_end - tolerance {
            (self.omega_end - self.omega_start) / (self.t_end - self.t_start)
        } else {
            0.0
        }
    }

    /// ∫ (command − `measured`) dt over [a, b], exact for the piecewise linear command (each
    /// piece's length times its mean error; a step at tStart = tEnd is exact too).
    pub fn error_integral(&self, a: f64, b: f64, measured: f64) -> f64 {
        let piece = |lo: f64, hi: f64, mean: f64| {
            if hi > lo {
                (hi - lo) * (mean - measured)
            } else {
                0.0
            }
        };
        let (lo, hi) = (a.max(self.t_start), b.min(self.t_end));
        piece(a, b.min(self.t_start), self.omega_start)
            + piece(lo, hi, 0.5 * (self.at(lo) + self.at(hi)))
            + piece(a.max(self.t_end), b, self.omega_end)
    }
}

/// One instance of the controller: parameters, held inputs, the two axes' and the speed loop's
/// states and the time.
#[derive(Clone, Debug, PartialEq)]
pub struct AmbController {
    gains: Gains,
    set_point: [f64; 2],
    fail_time: f64,
    ramp: SpeedRamp,
    drive: DriveGains,
    /// `controller.command`: the code of an [`OutputKind`] (checked at initialization).
    output: i32,
    /// `amb.kiEstimate`, `amb.ksEstimate`: the current output's conversion.
    conversion: CurrentConversion,
    /// `sensor.x`, `sensor.y`, `sensor.Omega` as last set.
    measured: [f64; 3],
    axes: [Axis; 2],
    speed: SpeedLoop,
    /// False until the first step: the derivative filter then follows the error.
    primed: bool,
    /// fmi2ExitInitializationMode has validated the parameters.
    initialized: bool,
    time: f64,
}

impl AmbController {
    fn error(&self, axis: usize) -> f64 {
        self.set_point[axis] - self.measured[axis]
    }

    /// The axis' states in force now (at rest on the current error before the first step).
    fn axis_state(&self, axis: usize) -> Axis {
        if self.primed {
            self.axes[axis]
        } else {
            Axis {
                filter: self.error(axis),
                ..self.axes[axis]
            }
        }
    }

    /// Power is on at the current time.
    pub fn powered(&self) -> bool {
        self.time < self.fail_time - 1e-9 * self.fail_time.abs().max(1.0)
    }

    /// The force command of an axis at the current time and inputs.
    pub fn command(&self, axis: usize) -> Command {
        if !self.powered() {
            return Command {
                force: 0.0,
                saturated: false,
            };
        }
        self.axis_state(axis).command(&self.gains, self.error(axis))
    }

    /// What the controller outputs ([`OutputKind`]; forces while `controller.command` holds
    /// no code, which initialization refuses).
    pub fn output_kind(&self) -> OutputKind {
        OutputKind::from_code(self.output).unwrap_or(OutputKind::Force)
    }

    /// `amb.Fx`, `amb.Fy`: the force command of an axis when the controller outputs forces,
    /// else 0 (so that a loop wired for both never actuates twice).
    pub fn force_output(&self, axis: usize) -> f64 {
        match self.output_kind() {
            OutputKind::Force => self.command(axis).force,
            OutputKind::Current => 0.0,
        }
    }

    /// `amb.ix`, `amb.iy`: the force command turned into a control current, (F − k̂_s x) /
    /// k̂_i with x the measured position (docs/actuator.md), when the controller outputs
    /// currents; else 0, and 0 from tFail on (power loss).
    pub fn current_output(&self, axis: usize) -> f64 {
        match self.output_kind() {
            OutputKind::Current if self.powered() => self
                .conversion
                .current(self.command(axis).force, self.measured[axis]),
            _ => 0.0,
        }
    }

    /// Both current commands are finite (a huge position or a tiny k̂_i would overflow them).
    fn currents_finite(&self) -> Result<(), String> {
        for (axis, name) in ["amb.ix", "amb.iy"].into_iter().enumerate() {
            let current = self.current_output(axis);
            if !current.is_finite() {
                return Err(format!(
                    "the current command {name} = (F - amb.ksEstimate x) / amb.kiEstimate would be {current}"
                ));
            }
        }
        Ok(())
    }

    /// The speed error: the command `drive.Omega` − `sensor.Omega`, rad/s.
    fn speed_error(&self) -> f64 {
        self.ramp.at(self.time) - self.measured[SPEED]
    }

    /// The drive torque command at the current time and inputs (0 from tFail on).
    pub fn drive_torque(&self) -> Torque {
        if !self.powered() {
            return Torque {
                torque: 0.0,
                saturated: false,
            };
        }
        self.speed
            .command(&self.drive, self.speed_error(), self.ramp.slope(self.time))
    }

    fn validate(&self) -> Result<(), String> {
        self.gains.validate()?;
        if OutputKind::from_code(self.output).is_none() {
            return Err(format!(
                "controller.command = {} is none of force = 1, current = 2",
                self.output
            ));
        }
        self.conversion.validate()?;
        self.currents_finite()?;
        self.drive.validate()?;
        if self.ramp.t_end.is_nan() || self.ramp.t_end < self.ramp.t_start {
            return Err(format!(
                "ramp.tEnd = {} must be >= ramp.tStart = {}",
                self.ramp.t_end, self.ramp.t_start
            ));
        }
        Ok(())
    }
}

impl CoSimModel for AmbController {
    const MODEL_IDENTIFIER: &'static str = "AmbController";
    const GUID: &'static str = GUID;

    fn variables() -> &'static [Variable] {
        interface::VARIABLES
    }

    /// Every parameter at its table start value, the states at rest.
    fn new() -> Self {
        access::with_starts(AmbController {
            gains: Gains::default(),
            set_point: [0.0; 2],
            fail_time: 0.0,
            ramp: SpeedRamp::default(),
            drive: DriveGains::default(),
            output: OutputKind::Force.code(),
            conversion: CurrentConversion {
                gain: 0.0,
                negative_stiffness: 0.0,
            },
            measured: [0.0; 3],
            axes: [Axis::default(); 2],
            speed: SpeedLoop::default(),
            primed: false,
            initialized: false,
            time: 0.0,
        })
    }

    fn access(vr: u32) -> Option<Access<Self>> {
        INDEX.row(vr).map(|row| interface::ACCESSORS[row])
    }

    /// After initialization a tunable change must keep the law meaningful; before,
    /// exit_initialization checks the final combination.
    fn check_set(&self, vr: u32) -> Result<(), String> {
        // The parameters are validated; a sensor input, set at every step, cannot make them
        // inconsistent, but a huge finite one would overflow the current command.
        let Some(row) = INDEX.row(vr) else {
            return Ok(());
        };
        let variable = &interface::VARIABLES[row];
        if self.initialized && variable.causality == Causality::Parameter {
            // validate checks the current commands too.
            return self.validate();
        }
        self.currents_finite().map_err(|why| {
            format!(
                "{} = {:?}: {why}",
                variable.name,
                access::real::<Self>(vr).map_or(f64::NAN, |get| get(self))
            )
        })
    }

    fn setup_experiment(&mut self, start_time: f64, _tolerance: Option<f64>) {
        // The law is integrated exactly: there is no tolerance to honour.
        self.time = start_time;
    }

    fn exit_initialization(&mut self) -> Result<(), String> {
        self.validate()?;
        self.axes = [Axis::default(); 2];
        self.speed = SpeedLoop::default();
        self.primed = false;
        self.initialized = true;
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn FnMut(LogCategory, &str)) -> StepResult {
        let was_powered = self.powered();
        if was_powered {
            for axis in 0..2 {
                let e = self.error(axis);
                let mut state = self.axis_state(axis);
                state.advance(&self.gains, e, h);
                self.axes[axis] = state;
            }
            let error_integral = self.ramp.error_integral(t, t + h, self.measured[SPEED]);
            let (e, slope) = (self.speed_error(), self.ramp.slope(self.time));
            self.speed.advance(&self.drive, e, slope, error_integral);
            self.primed = true;
        }
        self.time = t + h;
        if was_powered && !self.powered() {
            log(
                LogCategory::Events,
                &format!(
                    "power loss (tFail = {}): force commands and drive torque are 0 from t = {} s on",
                    self.fail_time, self.time
                ),
            );
        }
        StepResult::Ok
    }

    fn time(&self) -> f64 {
        self.time
    }

    /// FMI 3.0 with event mode and early return: the power loss at tFail is a time event.
    /// A step that would pass tFail ends exactly there (the controller's states advance over
    /// `(t, tFail]` only, and the outputs are 0 from tFail on), so the switch is exact
    /// instead of at the first communication point `t >= tFail`; its time is returned. A
    /// step ending within the tolerance of [`AmbController::powered`] of tFail is a plain
    /// step whose end is the event. Otherwise as [`CoSimModel::do_step`].
    fn do_step_to_event(&mut self, t: f64, h: f64, log: LogSink<'_>) -> (StepResult, Option<f64>) {
        let was_powered = self.powered();
        let fail = self.fail_time;
        let tolerance = 1e-9 * fail.abs().max(1.0);
        if was_powered && fail > t && fail < t + h - tolerance {
            let result = self.do_step(t, fail - t, log);
            // Exactly tFail (t + (tFail - t) may round off it by an ulp).
            self.time = fail;
            return (result, Some(fail));
        }
        let result = self.do_step(t, h, log);
        let event = (was_powered && !self.powered()).then_some(self.time);
        (result, event)
    }

    /// tFail while the power is on (FMI 3.0 `nextEventTime`); none after the power loss.
    fn next_event_time(&self) -> Option<f64> {
        (self.powered() && self.fail_time.is_finite()).then_some(self.fail_time)
    }

    /// 5: the inputs and parameters in table order ([`access::write_settable`]), then the
    /// states; 5 added `controller.command`, `amb.kiEstimate` and `amb.ksEstimate`; 4 put the
    /// inputs before the parameters; 3 added `sensor.Omega` and the speed loop's integrator.
    const STATE_VERSION: u32 = 5;

    fn serialize(&self, out: &mut Vec<u8>) {
        let mut w = Writer::new(out);
        access::write_settable(self, &mut w);
        for axis in &self.axes {
            w.f64s(&[axis.integral, axis.filter]);
        }
        w.f64(self.speed.integral);
        w.bool(self.primed);
        w.bool(self.initialized);
        w.f64(self.time);
    }

    fn deserialize(bytes: &[u8]) -> Result<Self, String> {
        let mut r = Reader::new(bytes);
        let mut model = AmbController::new();
        access::read_settable(&mut model, &mut r)?;
        for axis in 0..2 {
            let [integral, filter] = r.f64s("axis states")?;
            model.axes[axis] = Axis { integral, filter };
        }
        model.speed.integral = r.f64("speed loop integral")?;
        model.primed = r.bool("primed")?;
        model.initialized = r.bool("initialized")?;
        model.time = r.f64("time")?;
        r.finish("AmbController state")?;
        // A state taken before initialization may hold parameters not validated yet: they are
        // checked at fmi2ExitInitializationMode, as for an instance that never left it.
        if model.initialized {
            model.validate()?;
        }
        Ok(model)
    }
}

#[cfg(test)]
mod tests;
