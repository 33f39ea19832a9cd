//! The toy models: a damped spring–mass oscillator (Co-Simulation and Model Exchange) and
//! `CoSimOnly`, the same oscillator without Model Exchange. Version-neutral (the core's traits
//! only), so the core's own tests and both glues' tests drive the same model (feature `toy`).

use model_description::{BaseType, Causality, Initial, Variability, Variable};

use crate::serial::{Reader, Writer};
use crate::{CoSimModel, EventInfo, LogCategory, ModelExchange, StepEvent, StepResult};

// ----- the toy model -----------------------------------------------------------------------

pub use BaseType::{Boolean as B, Integer as I, Real as R};
pub use Causality::{Input, Local, Output, Parameter};
pub use Initial::{Approx, Calculated, Exact, Unset};
pub use Variability::{Constant, Continuous, Discrete, Fixed, Tunable};

// Real value references
pub const FORCE: u32 = 0;
pub const MASS: u32 = 1;
pub const DAMPING: u32 = 2;
pub const X: u32 = 3;
pub const V: u32 = 4;
pub const FAILURE_TIME: u32 = 5;
pub const GUESS: u32 = 6;
pub const GRAVITY: u32 = 7;
// Integer value references (a separate space: 0 is also a Real)
pub const STEPS: u32 = 0;
pub const FAILURE_MODE: u32 = 1;
// Boolean value references
pub const DAMPING_ON: u32 = 0;

// One row a line, as a table (rustfmt would break the longer rows over eight lines).
#[rustfmt::skip]
pub static VARIABLES: [Variable; 11] = [
    Variable::new("force", FORCE, R, Input, Continuous, Unset, "").with_start(0.0),
    Variable::new("m", MASS, R, Parameter, Fixed, Exact, "").with_start(1.0),
    Variable::new("d", DAMPING, R, Parameter, Tunable, Exact, "").with_start(0.5),
    Variable::new("x", X, R, Output, Continuous, Exact, "").with_start(1.0),
    Variable::new("v", V, R, Output, Continuous, Calculated, ""),
    Variable::new("failure.time", FAILURE_TIME, R, Parameter, Tunable, Exact, "").with_start(1e9),
    Variable::new("guess", GUESS, R, Local, Continuous, Approx, "").with_start(0.0),
    Variable::new("g", GRAVITY, R, Local, Constant, Exact, "").with_start(9.81),
    Variable::new("steps", STEPS, I, Output, Discrete, Calculated, ""),
    Variable::new("failure.mode", FAILURE_MODE, I, Parameter, Tunable, Exact, "").with_start(0.0),
    Variable::new("damping.on", DAMPING_ON, B, Input, Discrete, Unset, "").with_start(1.0),
];

pub const GUID: &str = "{toy-oscillator-0001}";

/// `m x'' + d x' + x = force`, integrated by symplectic Euler with substeps ≤ 1 ms.
/// `failure.mode` makes a step that crosses `failure.time` fail:
/// 1 Discard, 2 Terminate, 3 Error, 4 panic, 5 Discard with a `%`-laden reason.
/// The input `force` may be a ramp: `force + force_slope (t - force_t_ref)`
/// (`fmi2SetRealInputDerivatives`); `x` and `v` have first derivatives.
#[derive(Clone, Debug)]
pub struct Oscillator {
    pub force: f64,
    pub force_slope: f64,
    pub force_t_ref: f64,
    pub m: f64,
    pub d: f64,
    pub x: f64,
    pub v: f64,
    pub failure_time: f64,
    pub guess: f64,
    pub steps: i32,
    pub failure_mode: i32,
    pub damping_on: bool,
    pub t: f64,
    pub tolerance: Option<f64>,
    /// Model Exchange: the relation x > 0, frozen in Continuous-Time Mode.
    pub positive: bool,
    /// Model Exchange: a crossing was handled and one more event iteration is requested.
    pub pending: bool,
}

impl CoSimModel for Oscillator {
    const MODEL_IDENTIFIER: &'static str = "Oscillator";
    const GUID: &'static str = GUID;

    fn variables() -> &'static [Variable] {
        &VARIABLES
    }

    fn new() -> Self {
        Oscillator {
            force: 0.0,
            force_slope: 0.0,
            force_t_ref: 0.0,
            m: 1.0,
            d: 0.5,
            x: 1.0,
            v: 0.0,
            failure_time: 1e9,
            guess: 0.0,
            steps: 0,
            failure_mode: 0,
            damping_on: true,
            t: 0.0,
            tolerance: None,
            positive: true,
            pending: false,
        }
    }

    fn get_real(&self, vr: u32) -> f64 {
        match vr {
            FORCE => self.force_at(self.t),
            MASS => self.m,
            DAMPING => self.d,
            X => self.x,
            V => self.v,
            FAILURE_TIME => self.failure_time,
            GUESS => self.guess,
            GRAVITY => 9.81,
            _ => unreachable!("glue checked vr {vr}"),
        }
    }

    fn get_integer(&self, vr: u32) -> i32 {
        match vr {
            STEPS => self.steps,
            FAILURE_MODE => self.failure_mode,
            _ => unreachable!(),
        }
    }

    fn get_boolean(&self, vr: u32) -> bool {
        assert_eq!(vr, DAMPING_ON);
        self.damping_on
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), String> {
        match vr {
            FORCE => {
                self.force = value;
                self.force_slope = 0.0;
                self.force_t_ref = self.t;
            }
            MASS => self.m = value,
            DAMPING if value < 0.0 => return Err("a damping coefficient must be >= 0".into()),
            DAMPING => self.d = value,
            X => self.x = value,
            FAILURE_TIME => self.failure_time = value,
            GUESS => self.guess = value,
            _ => unreachable!("glue refuses vr {vr}"),
        }
        Ok(())
    }

    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), String> {
        assert_eq!(vr, FAILURE_MODE);
        self.failure_mode = value;
        Ok(())
    }

    fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), String> {
        assert_eq!(vr, DAMPING_ON);
        self.damping_on = value;
        Ok(())
    }

    fn setup_experiment(&mut self, _start_time: f64, tolerance: Option<f64>) {
        self.tolerance = tolerance;
    }

    fn exit_initialization(&mut self) -> Result<(), String> {
        if self.m > 0.0 {
            Ok(())
        } else {
            Err(format!("parameter 'm' = {:?} must be > 0", self.m))
        }
    }

    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn FnMut(LogCategory, &str)) -> StepResult {
        self.t = t;
        let failing = self.failure_mode != 0 && t + h > self.failure_time;
        let end = if failing { self.failure_time } else { t + h };
        let n = ((end - t) / 1e-3).ceil().max(1.0) as usize;
        let dt = (end - t) / n as f64;
        for _ in 0..n {
            let damping = if self.damping_on { self.d } else { 0.0 };
            let a = (self.force_at(self.t) - damping * self.v - self.x) / self.m;
            self.v += a * dt;
            let x_before = self.x;
            self.x += self.v * dt;
            self.t += dt;
            if x_before.signum() != self.x.signum() {
                log(
                    LogCategory::Events,
                    &format!("x crossed zero near t = {:.3}", self.t),
                );
            }
        }
        self.t = end;
        if !failing {
            self.steps += 1;
            return StepResult::Ok;
        }
        match self.failure_mode {
            1 => StepResult::Discard("the toy integrator gave up".into()),
            2 => StepResult::Terminate("the toy reached its end".into()),
            3 => StepResult::Error("the toy is broken".into()),
            4 => panic!("toy model panicked at t = {end}"),
            _ => StepResult::Discard("100% %s %n %d%% failed at contact #3 (#r0# is x)".into()),
        }
    }

    fn time(&self) -> f64 {
        self.t
    }

    const STATE_VERSION: u32 = 4;

    fn serialize(&self, out: &mut Vec<u8>) {
        let mut w = Writer::new(out);
        w.f64s(&[
            self.force,
            self.force_slope,
            self.force_t_ref,
            self.m,
            self.d,
            self.x,
            self.v,
            self.failure_time,
            self.guess,
        ]);
        w.u32(self.steps as u32);
        w.u32(self.failure_mode as u32);
        w.bool(self.damping_on);
        w.f64(self.t);
        w.option_f64(self.tolerance);
        w.bool(self.positive);
        w.bool(self.pending);
    }

    fn deserialize(bytes: &[u8]) -> Result<Self, String> {
        let mut r = Reader::new(bytes);
        let [force, force_slope, force_t_ref, m, d, x, v, failure_time, guess] =
            r.f64s("oscillator reals")?;
        let model = Oscillator {
            force,
            force_slope,
            force_t_ref,
            m,
            d,
            x,
            v,
            failure_time,
            guess,
            steps: r.u32("steps")? as i32,
            failure_mode: r.u32("failure.mode")? as i32,
            damping_on: r.bool("damping.on")?,
            t: r.f64("t")?,
            tolerance: r.option_f64("tolerance")?,
            positive: r.bool("positive")?,
            pending: r.bool("pending")?,
        };
        r.finish("the oscillator")?;
        Ok(model)
    }

    const MAX_OUTPUT_DERIVATIVE_ORDER: i32 = 1;

    fn set_real_input_derivative(&mut self, vr: u32, order: i32, value: f64) -> Result<(), String> {
        assert_eq!(vr, FORCE);
        if order != 1 {
            return Err("the toy interpolates its input linearly (order 1 only)".into());
        }
        self.force = self.force_at(self.t);
        self.force_slope = value;
        self.force_t_ref = self.t;
        Ok(())
    }

    fn get_real_output_derivative(&self, vr: u32, order: i32) -> Result<f64, String> {
        assert_eq!(order, 1);
        match vr {
            X => Ok(self.v),
            V => Err("the toy does not tell its acceleration".into()),
            _ => unreachable!("glue checked vr {vr}"),
        }
    }
}

impl Oscillator {
    pub fn force_at(&self, t: f64) -> f64 {
        self.force + self.force_slope * (t - self.force_t_ref)
    }

    pub fn acceleration(&self, t: f64, x: f64, v: f64) -> f64 {
        let damping = if self.damping_on { self.d } else { 0.0 };
        (self.force_at(t) - damping * v - x) / self.m
    }
}

/// Model Exchange of the oscillator: states (x, v), one event indicator z = x. Each zero
/// crossing counts in `steps` and is logged; it asks for one more event iteration
/// (`newDiscreteStatesNeeded`), so the importer's iteration loop is exercised too.
impl ModelExchange for Oscillator {
    const NUMBER_OF_CONTINUOUS_STATES: usize = 2;
    const NUMBER_OF_EVENT_INDICATORS: usize = 1;

    fn enter_model_exchange(&mut self, t: f64) -> Result<(), String> {
        self.t = t;
        self.positive = self.x > 0.0;
        Ok(())
    }

    fn set_time(&mut self, t: f64) {
        self.t = t;
    }

    fn set_continuous_states(&mut self, x: &[f64]) {
        self.x = x[0];
        self.v = x[1];
    }

    fn get_continuous_states(&self, x: &mut [f64]) {
        x.copy_from_slice(&[self.x, self.v]);
    }

    fn get_nominals_of_continuous_states(&self, nominals: &mut [f64]) {
        nominals.copy_from_slice(&[1.0, 1.0]);
    }

    fn get_derivatives(&self, dx: &mut [f64]) {
        dx.copy_from_slice(&[self.v, self.acceleration(self.t, self.x, self.v)]);
    }

    fn get_event_indicators(&self, z: &mut [f64]) {
        z[0] = self.x;
    }

    fn new_discrete_states(
        &mut self,
        log: &mut dyn FnMut(LogCategory, &str),
    ) -> Result<EventInfo, String> {
        if self.failure_mode == 3 {
            return Err("the toy is broken".into());
        }
        if std::mem::take(&mut self.pending) {
            return Ok(EventInfo::default());
        }
        let positive = if self.x != 0.0 {
            self.x > 0.0
        } else {
            self.v > 0.0
        };
        if positive != self.positive {
            self.positive = positive;
            self.steps += 1;
            self.pending = true;
            log(
                LogCategory::Events,
                &format!("x crossed zero at t = {:.9}", self.t),
            );
        }
        Ok(EventInfo {
            new_discrete_states_needed: self.pending,
            terminate_simulation: self.failure_mode == 2 && self.t >= self.failure_time,
            ..EventInfo::default()
        })
    }

    fn completed_integrator_step(&mut self, _log: &mut dyn FnMut(LogCategory, &str)) -> StepEvent {
        StepEvent {
            enter_event_mode: false,
            terminate_simulation: false,
        }
    }
}

/// A Co-Simulation-only model: it implements `CoSimModel` but not `ModelExchange`, and
/// `export_fmi2!` without `model_exchange` still exports it.
#[derive(Clone)]
pub struct CoSimOnly(pub Oscillator);

impl CoSimModel for CoSimOnly {
    const MODEL_IDENTIFIER: &'static str = "CoSimOnly";
    const GUID: &'static str = GUID;
    fn variables() -> &'static [Variable] {
        Oscillator::variables()
    }
    fn new() -> Self {
        CoSimOnly(Oscillator::new())
    }
    fn get_real(&self, vr: u32) -> f64 {
        self.0.get_real(vr)
    }
    fn get_integer(&self, vr: u32) -> i32 {
        self.0.get_integer(vr)
    }
    fn get_boolean(&self, vr: u32) -> bool {
        self.0.get_boolean(vr)
    }
    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), String> {
        self.0.set_real(vr, value)
    }
    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), String> {
        self.0.set_integer(vr, value)
    }
    fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), String> {
        self.0.set_boolean(vr, value)
    }
    fn setup_experiment(&mut self, start_time: f64, tolerance: Option<f64>) {
        self.0.setup_experiment(start_time, tolerance)
    }
    fn exit_initialization(&mut self) -> Result<(), String> {
        self.0.exit_initialization()
    }
    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn FnMut(LogCategory, &str)) -> StepResult {
        self.0.do_step(t, h, log)
    }
    fn time(&self) -> f64 {
        self.0.time()
    }
    fn serialize(&self, out: &mut Vec<u8>) {
        self.0.serialize(out)
    }
    fn deserialize(bytes: &[u8]) -> Result<Self, String> {
        Oscillator::deserialize(bytes).map(CoSimOnly)
    }
}
