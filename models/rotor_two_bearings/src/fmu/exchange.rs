//! Model Exchange of the RotorTwoBearings FMU (FMI 2.0.4 chapter 3, FMI 3.0 chapter 3;
//! docs/two-planes.md section 8): the importer integrates the physics state vector
//! ([`crate::state`], `N` states) and the energies (the `quadrature::COUNT` quadratures of
//! Co-Simulation), and locates the contact events on the event indicators.
//!
//! Written over `N`, `quadrature::COUNT` and `event::COUNT`: a further state or quadrature
//! needs only its `der(x)` row (the table's count is checked against [`ME_STATES`] at compile
//! time), a further event function its indicator.
//!
//! - Event indicators (one per event function, in the order of `crate::contacts::event`):
//!   the raw functions whose signs the mode-signed event functions follow, continuous across a
//!   mode switch as RotorAuxBearing's (a mode-signed indicator jumps from −0 to +0 where its
//!   mode switches, which an importer that compares the values before and after the event
//!   takes for a second crossing): per bearing δ_k/c_k, the Hunt–Crossley factor
//!   1 + 1.5 α δ_k' while that bearing is in Hertz contact, and the whirl ratio ψ'/Ω less
//!   the planar `BACKWARD_WHIRL_RATIO` while in contact (+1 otherwise; they jump only at an
//!   onset or loss, which are events anyway). `bearingA.backward` is a Boolean output: it
//!   changes only in Event Mode, at the whirl indicator's sign changes. The stick–slip
//!   functions are mode-signed already (+1 while inactive).
//! - In Continuous-Time Mode the modes are frozen (as in the Co-Simulation integrator, which
//!   integrates each mode past its event and interpolates back).
//! - `fmi2NewDiscreteStates` switches the modes the event functions call for: every one that
//!   is negative, or 0 and falling, is handled by `TwoBearingSystem::handle_event` (the onset
//!   counted, the first impact kept) until none is; the onsets are logged as in
//!   Co-Simulation. `fmi2CompletedIntegratorStep` samples `bearingA.Nmax`, `bearingB.Nmax`.

use fmi_core::{EventInfo, LogCategory, ModelExchange, StepEvent};
use rotor_aux_bearing::model::contact::hunt_crossley_factor;
use rotor_aux_bearing::model::{ContactLaw, BACKWARD_WHIRL_RATIO};
use rotor_aux_bearing::solver::HybridSystem;

use super::{log_onsets, Point, RotorTwoBearings, FIRST_ENERGY, ME_STATES};
use crate::contacts::{bearing_kinematics, event, quadrature};
use crate::state::N;

impl RotorTwoBearings {
    /// The importer's point, once in Model Exchange.
    fn exchange_mut(&mut self) -> Option<&mut Point> {
        self.run.as_mut().and_then(|run| run.exchange.as_mut())
    }

    /// The event functions (mode-signed, ≥ 0 while the modes hold) and their rates now.
    fn event_functions_now(&self) -> Option<([f64; event::COUNT], [f64; event::COUNT])> {
        let run = self.run.as_ref()?;
        let p = self.point();
        let mut dydt = [0.0; N];
        let mut dqdt = [0.0; quadrature::COUNT];
        run.system.derivatives(p.t, &p.y, &mut dydt, &mut dqdt);
        let (mut s, mut ds) = ([0.0; event::COUNT], [0.0; event::COUNT]);
        run.system
            .event_functions(p.t, &p.y, &dydt, &mut s, &mut ds);
        Some((s, ds))
    }
}

impl ModelExchange for RotorTwoBearings {
    const NUMBER_OF_CONTINUOUS_STATES: usize = ME_STATES;
    const NUMBER_OF_EVENT_INDICATORS: usize = event::COUNT;

    /// The importer takes over at the integrator's point (the start state, energies 0).
    fn enter_model_exchange(&mut self, _t: f64) -> Result<(), String> {
        let point = self.point();
        let run = self.run.as_mut().ok_or("the model is not initialized")?;
        run.exchange = Some(point);
        Ok(())
    }

    fn set_time(&mut self, t: f64) {
        if let Some(p) = self.exchange_mut() {
            p.t = t;
        }
    }

    fn set_continuous_states(&mut self, x: &[f64]) {
        if let Some(p) = self.exchange_mut() {
            p.y.copy_from_slice(&x[..N]);
            p.q.copy_from_slice(&x[FIRST_ENERGY..ME_STATES]);
        }
    }

    fn get_continuous_states(&self, x: &mut [f64]) {
        let p = self.point();
        x[..N].copy_from_slice(&p.y);
        x[FIRST_ENERGY..ME_STATES].copy_from_slice(&p.q);
    }

    /// The Co-Simulation integrator's error scales (`TwoBearingSystem::nominals`,
    /// `quadrature_nominals`) of the parameters in use; at the defaults, the XML's `nominal`
    /// attributes of the states.
    fn get_nominals_of_continuous_states(&self, nominals: &mut [f64]) {
        let Some(run) = &self.run else {
            nominals.fill(1.0);
            return;
        };
        nominals[..N].copy_from_slice(&run.system.nominals());
        nominals[FIRST_ENERGY..ME_STATES].copy_from_slice(&run.system.quadrature_nominals());
    }

    fn get_derivatives(&self, dx: &mut [f64]) {
        dx.copy_from_slice(&self.rates());
    }

    fn get_event_indicators(&self, z: &mut [f64]) {
        let Some(run) = &self.run else {
            z.fill(1.0);
            return;
        };
        let p = self.point();
        for (k, record) in run.system.bearings.iter().enumerate() {
            let b = &run.system.params().bearing[k];
            let kin = bearing_kinematics(b, k, &p.y);
            z[event::GAP + k] = kin.penetration / b.params.clearance;
            z[event::DAMPING_FACTOR + k] =
                if record.mode.in_contact && b.params.contact_law == ContactLaw::Hertz {
                    hunt_crossley_factor(&b.params, kin.penetration_rate)
                } else {
                    1.0
                };
        }
        // The stick-slip functions are signed by the mode already and +1 while inactive
        // (docs/two-planes.md section 6): they jump only at their own events.
        if let Some((s, _)) = self.event_functions_now() {
            z[event::SLIP..event::WHIRL].copy_from_slice(&s[event::SLIP..event::WHIRL]);
        }
        // The actuators' clamps: the planar indicators, continuous across a switch
        // (docs/two-planes.md section 11).
        z[event::ACTUATOR..].copy_from_slice(&run.system.actuator_indicators(p.t, &p.y));
        // bearingA.backward = in contact and psi'/Omega < BACKWARD_WHIRL_RATIO: the raw
        // whirl ratio less the threshold while in contact (the outputs' whirl ratio of this
        // point), +1 otherwise; it jumps only at an onset or loss.
        for k in 0..2 {
            z[event::WHIRL + k] = if run.system.bearings[k].mode.in_contact {
                self.bearing(k).whirl_ratio - BACKWARD_WHIRL_RATIO
            } else {
                1.0
            };
        }
    }

    fn new_discrete_states(
        &mut self,
        log: &mut dyn FnMut(LogCategory, &str),
    ) -> Result<EventInfo, String> {
        let p = self
            .run
            .as_ref()
            .and_then(|run| run.exchange)
            .ok_or("the model is not initialized for Model Exchange")?;
        let before = self.run.as_ref().expect("running").system.bearings;
        // Each switch can make another due (an onset that starts clamped, say); every event
        // function switches at most twice at one instant.
        for _ in 0..2 * event::ACTUATOR {
            let (s, ds) = self.event_functions_now().expect("running");
            let due = (0..event::ACTUATOR).find(|&i| s[i] < 0.0 || (s[i] == 0.0 && ds[i] < 0.0));
            let Some(index) = due else { break };
            let run = self.run.as_mut().expect("running");
            run.system.handle_event(p.t, &p.y, index);
        }
        let run = self.run.as_mut().expect("running");
        // The actuators' modes from the point the importer stopped at, past the roots
        // (`Actuator::mode_from`, docs/two-planes.md section 11).
        run.system.refresh_actuators(p.t, &p.y);
        run.system.observe(p.t, &p.y);
        let counts = before.map(|b| b.contact_count);
        log_onsets(&run.system, counts, (p.t, p.t), log);
        Ok(EventInfo::default())
    }

    fn completed_integrator_step(&mut self, _log: &mut dyn FnMut(LogCategory, &str)) -> StepEvent {
        if let Some(run) = &mut self.run {
            if let Some(p) = run.exchange {
                run.system.observe(p.t, &p.y);
            }
        }
        StepEvent::default()
    }
}
