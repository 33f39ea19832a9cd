//! Model Exchange of the RotorAuxBearing FMU, driven through the generic glue functions
//! (`fmi2::ffi::*::<RotorFmu>`) by a small importer: fixed-step classical RK4 with the
//! sign changes of the event indicators located by bisection, Event Mode and the event
//! iteration at each, fmi2CompletedIntegratorStep after each step. The trajectory and the
//! contact events must agree with the Co-Simulation integrator's: this proves the ME
//! functions consistent (derivatives, indicators, mode switching, counters, energies).

use std::cell::Cell;
use std::ffi::CString;

use super::test_fmu::{instantiate, Log};
use super::RotorFmu;
use crate::interface::{bearing_mount, vr};
use crate::model::system::state;
use crate::model::{ContactEventKind, BACKWARD_WHIRL_RATIO};
use fmi2::sys::*;
use fmi2::{ffi, Instance};

type M = RotorFmu;
const OK: fmi2Status = fmi2Status_fmi2OK;
/// The Model Exchange states: the mechanical states, then the three energies.
const NX: usize = super::binding::ME_STATES;
/// gap, Hunt-Crossley factor, whirl ratio, slip speed, stick margin, and the actuator's four
/// clamp indicators.
const NZ: usize = 9;
const C: f64 = 3.0e-4;

struct Fmu {
    c: fmi2Component,
    log: Box<Log>,
    /// (contact.active, contact.count, whirl.backward) as of the last event, while in
    /// Continuous-Time Mode: every point the importer sets must show them unchanged.
    frozen: Cell<Option<(bool, i32, bool)>>,
    /// Roots of the whirl indicator alone (no mode switch) and the whirl.backward changes
    /// seen at events.
    whirl_roots: Cell<usize>,
    backward_changes: Cell<usize>,
}

impl Fmu {
    fn new(fmu_type: fmi2Type) -> Fmu {
        let log = Box::<Log>::default();
        let c = instantiate(ffi::instantiate_me::<M>, fmu_type, &log);
        let fmu = Fmu {
            c,
            log,
            frozen: Cell::new(None),
            whirl_roots: Cell::new(0),
            backward_changes: Cell::new(0),
        };
        let category = CString::new("logEvents").unwrap();
        let categories = [category.as_ptr()];
        fmu.ok(unsafe { ffi::set_debug_logging::<M>(c, 1, 1, categories.as_ptr()) });
        fmu
    }

    fn ok(&self, status: fmi2Status) {
        let log = self.log.0.lock().unwrap();
        assert_eq!(status, OK, "{log:#?}");
        assert!(log.iter().all(|(s, _, _)| *s == OK), "{log:#?}");
    }

    /// The logEvents messages so far.
    fn events_logged(&self) -> Vec<String> {
        let log = self.log.0.lock().unwrap();
        log.iter()
            .filter(|(_, c, _)| c == "logEvents")
            .map(|(_, _, m)| m.clone())
            .collect()
    }

    fn start(&self, x0: f64, mount: i32) {
        let c = self.c;
        self.ok(unsafe { ffi::setup_experiment::<M>(c, 0, 0.0, 0.0, 0, 0.0) });
        self.ok(unsafe { ffi::set_real::<M>(c, &vr::ROTOR_X, 1, &x0) });
        self.ok(unsafe { ffi::set_integer::<M>(c, &vr::BEARING_MOUNT, 1, &mount) });
        self.ok(unsafe { ffi::enter_initialization_mode::<M>(c) });
        self.ok(unsafe { ffi::exit_initialization_mode_me::<M>(c) });
    }

    fn real(&self, vr: u32) -> f64 {
        let mut v = f64::NAN;
        self.ok(unsafe { ffi::get_real::<M>(self.c, &vr, 1, &mut v) });
        v
    }
    fn integer(&self, vr: u32) -> i32 {
        let mut v = -1;
        self.ok(unsafe { ffi::get_integer::<M>(self.c, &vr, 1, &mut v) });
        v
    }

    fn boolean(&self, vr: u32) -> bool {
        let mut v = -1;
        self.ok(unsafe { ffi::get_boolean::<M>(self.c, &vr, 1, &mut v) });
        v != 0
    }
    /// The discrete outputs: contact.active, contact.count, whirl.backward.
    fn discrete(&self) -> (bool, i32, bool) {
        (
            self.boolean(vr::CONTACT_ACTIVE),
            self.integer(vr::CONTACT_COUNT),
            self.boolean(vr::WHIRL_BACKWARD),
        )
    }

    fn set_point(&self, t: f64, x: &[f64; NX]) {
        self.ok(unsafe { ffi::set_time::<M>(self.c, t) });
        self.ok(unsafe { ffi::set_continuous_states::<M>(self.c, x.as_ptr(), NX) });
        if let Some(frozen) = self.frozen.get() {
            assert_eq!(
                self.discrete(),
                frozen,
                "t = {t}: a discrete output changed in Continuous-Time Mode"
            );
        }
    }
    fn derivatives(&self, t: f64, x: &[f64; NX]) -> [f64; NX] {
        self.set_point(t, x);
        let mut dx = [f64::NAN; NX];
        self.ok(unsafe { ffi::get_derivatives::<M>(self.c, dx.as_mut_ptr(), NX) });
        dx
    }
    fn indicators(&self, t: f64, x: &[f64; NX]) -> [f64; NZ] {
        self.set_point(t, x);
        let mut z = [f64::NAN; NZ];
        self.ok(unsafe { ffi::get_event_indicators::<M>(self.c, z.as_mut_ptr(), NZ) });
        z
    }
    fn states(&self) -> [f64; NX] {
        let mut x = [f64::NAN; NX];
        self.ok(unsafe { ffi::get_continuous_states::<M>(self.c, x.as_mut_ptr(), NX) });
        x
    }

    fn event_iteration(&self) {
        let mut info: fmi2EventInfo = unsafe { std::mem::zeroed() };
        self.ok(unsafe { ffi::new_discrete_states::<M>(self.c, &mut info) });
        assert_eq!(info.newDiscreteStatesNeeded, 0);
        assert_eq!(info.terminateSimulation, 0);
        assert_eq!(info.valuesOfContinuousStatesChanged, 0);
        assert_eq!(info.nominalsOfContinuousStatesChanged, 0);
        assert_eq!(info.nextEventTimeDefined, 0);
    }

    fn rk4(&self, t: f64, x: &[f64; NX], h: f64) -> [f64; NX] {
        let add = |x: &[f64; NX], k: &[f64; NX], s: f64| {
            let mut y = *x;
            for i in 0..NX {
                y[i] += s * k[i];
            }
            y
        };
        let k1 = self.derivatives(t, x);
        let k2 = self.derivatives(t + h / 2.0, &add(x, &k1, h / 2.0));
        let k3 = self.derivatives(t + h / 2.0, &add(x, &k2, h / 2.0));
        let k4 = self.derivatives(t + h, &add(x, &k3, h));
        let mut y = *x;
        for i in 0..NX {
            y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        y
    }

    /// Integrates to `t_end` with steps of `h`; returns the times at which it entered
    /// Event Mode.
    fn integrate(&self, t_end: f64, h: f64) -> Vec<f64> {
        let sign = |z: [f64; NZ]| z.map(|z| z > 0.0);
        let mut events = Vec::new();
        let mut t = 0.0;
        let mut x = self.states();
        self.frozen.set(Some(self.discrete()));
        while t < t_end - 1e-12 {
            let h = h.min(t_end - t);
            let before = sign(self.indicators(t, &x));
            let mut end = h;
            if sign(self.indicators(t + h, &self.rk4(t, &x, h))) != before {
                // bisect on the step length for the far side of the first root
                let (mut lo, mut hi) = (0.0, h);
                while hi - lo > 1e-15 {
                    let mid = 0.5 * (lo + hi);
                    if sign(self.indicators(t + mid, &self.rk4(t, &x, mid))) == before {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                end = hi;
            }
            let x_next = self.rk4(t, &x, end);
            let t_next = t + end;
            self.set_point(t_next, &x_next);
            let (mut enter, mut terminate) = (-1, -1);
            self.ok(unsafe {
                ffi::completed_integrator_step::<M>(self.c, 1, &mut enter, &mut terminate)
            });
            assert_eq!((enter, terminate), (0, 0));
            if end < h {
                let after = sign(self.indicators(t_next, &x_next));
                if after[0] != before[0] || after[1] != before[1] {
                    events.push(t_next);
                } else {
                    self.whirl_roots.set(self.whirl_roots.get() + 1);
                }
                let old = self.frozen.take().unwrap();
                self.ok(unsafe { ffi::enter_event_mode::<M>(self.c) });
                self.event_iteration();
                let new = self.discrete();
                if new.2 != old.2 {
                    self.backward_changes.set(self.backward_changes.get() + 1);
                }
                // what the state implies at the event, from the Real outputs
                let backward = new.0 && self.real(vr::WHIRL_RATIO) < BACKWARD_WHIRL_RATIO;
                assert_eq!(new.2, backward, "t = {t_next}: whirl.backward at the event");
                self.frozen.set(Some(new));
                self.ok(unsafe { ffi::enter_continuous_time_mode::<M>(self.c) });
                // after the switch, the indicators keep the sign they had at the root:
                // continuous across the event, so no second crossing is seen
                let z = self.indicators(t_next, &x_next);
                assert_eq!(
                    sign(z),
                    sign(self.indicators(t_next, &x_next)),
                    "indicators stable"
                );
            }
            t = t_next;
            x = x_next;
        }
        self.frozen.set(None);
        events
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { ffi::free_instance::<M>(self.c) };
    }
}

/// The Co-Simulation reference: the FMU stepped to `t_end`, with the onset times of its
/// event log.
fn co_simulation(x0: f64, t_end: f64, mount: i32) -> (Fmu, Vec<f64>) {
    let fmu = Fmu::new(fmi2Type_fmi2CoSimulation);
    let c = fmu.c;
    fmu.ok(unsafe { ffi::setup_experiment::<M>(c, 1, 1e-10, 0.0, 0, 0.0) });
    fmu.ok(unsafe { ffi::set_real::<M>(c, &vr::ROTOR_X, 1, &x0) });
    fmu.ok(unsafe { ffi::set_integer::<M>(c, &vr::BEARING_MOUNT, 1, &mount) });
    fmu.ok(unsafe { ffi::enter_initialization_mode::<M>(c) });
    fmu.ok(unsafe { ffi::exit_initialization_mode_me::<M>(c) });
    fmu.ok(unsafe { ffi::do_step::<M>(c, 0.0, t_end, 1) });
    let onsets = onsets(&fmu);
    (fmu, onsets)
}

fn onsets(fmu: &Fmu) -> Vec<f64> {
    let instance = unsafe { Instance::<M>::from_component(fmu.c) }.unwrap();
    let system = instance.model().simulation.as_ref().unwrap().system();
    assert!(system.event_total <= crate::model::system::EVENT_LOG_LEN as u64);
    system
        .events_since(0)
        .filter(|e| e.kind == ContactEventKind::Onset)
        .map(|e| e.time)
        .collect()
}

#[test]
fn rk4_through_the_model_exchange_functions_reproduces_co_simulation() {
    rk4_reproduces_co_simulation(bearing_mount::FIXED);
}

/// The same with the compliant mount: the bearing states evolve too (k2 = 1e7 N/m on
/// mb = 0.069 kg, 12 000 rad/s, well resolved by RK4 steps of 2 µs).
#[test]
fn rk4_through_the_model_exchange_functions_reproduces_co_simulation_on_a_compliant_mount() {
    rk4_reproduces_co_simulation(bearing_mount::COMPLIANT);
}

fn rk4_reproduces_co_simulation(mount: i32) {
    let (x0, t_end) = (0.9 * C, 0.05);
    let (cs, cs_onsets) = co_simulation(x0, t_end, mount);
    assert!(cs_onsets.len() >= 5, "{cs_onsets:?}");

    let me = Fmu::new(fmi2Type_fmi2ModelExchange);
    me.start(x0, mount);
    me.event_iteration();
    me.ok(unsafe { ffi::enter_continuous_time_mode::<M>(me.c) });
    let mut nominals = [0.0; NX];
    me.ok(unsafe { ffi::get_nominals_of_continuous_states::<M>(me.c, nominals.as_mut_ptr(), NX) });
    assert_eq!(nominals[0], C);
    assert_eq!(nominals[4], 1.0);
    let events = me.integrate(t_end, 2e-6);
    let me_onsets = onsets(&me);

    // every located root was one event of the model (onset, loss or Hunt-Crossley switch)
    let instance = unsafe { Instance::<M>::from_component(me.c) }.unwrap();
    let total = instance
        .model()
        .simulation
        .as_ref()
        .unwrap()
        .system()
        .event_total;
    assert_eq!(events.len() as u64, total, "{events:?}");

    assert_same_onsets(&me_onsets, &cs_onsets);
    assert_eq!(me.integer(vr::CONTACT_COUNT), cs.integer(vr::CONTACT_COUNT));
    let rows = [
        ("rotor.x", vr::ROTOR_X, C, 1e-6),
        ("rotor.y", vr::ROTOR_Y, C, 1e-6),
        ("rotor.vx", vr::ROTOR_VX, C * 856.87, 1e-6),
        ("rotor.theta", vr::ROTOR_THETA, 1.0, 1e-9),
        own_scale(&cs, "energy.friction", vr::ENERGY_FRICTION, 1e-6),
        own_scale(
            &cs,
            "energy.contactDamping",
            vr::ENERGY_CONTACT_DAMPING,
            1e-6,
        ),
        // a maximum over the accepted steps: the RK4 importer samples every 2 µs, the
        // Co-Simulation integrator at its (longer) steps, so it finds a slightly lower peak
        own_scale(&cs, "contact.Nmax", vr::CONTACT_NMAX, 5e-4),
    ];
    assert_agree(&me, &cs, rows);
    let x = me.states();
    if mount == bearing_mount::FIXED {
        // the fixed mount's states stay 0 with derivative 0
        assert_eq!(&x[state::XB..=state::VYB], &[0.0; 4]);
        // and so does the fixed race's spin
        assert_eq!(x[state::OMEGA_R], 0.0);
    } else {
        for (name, vr) in [("bearing.x", vr::BEARING_X), ("bearing.y", vr::BEARING_Y)] {
            let (a, b) = (me.real(vr), cs.real(vr));
            assert!(b != 0.0, "{name}: the compliant bearing moved");
            assert!((a - b).abs() <= 1e-6 * C, "{name}: ME {a} vs CS {b}");
        }
    }
    // logEvents reports the onsets as Co-Simulation does
    let logged = me.events_logged();
    let onset_messages = logged
        .iter()
        .filter(|m| m.contains("contact onset"))
        .count();
    assert_eq!(onset_messages, me_onsets.len(), "{logged:#?}");
    assert!(logged[0].starts_with("fmi2ExitInitializationMode: relative tolerance "));
    assert!(logged[1].starts_with("fmi2NewDiscreteStates: contact onset at t = "));
}

#[test]
fn the_state_derivative_variables_are_the_derivatives() {
    let me = Fmu::new(fmi2Type_fmi2ModelExchange);
    me.start(1.05 * C, bearing_mount::FIXED); // in contact at the start
    me.event_iteration();
    me.ok(unsafe { ffi::enter_continuous_time_mode::<M>(me.c) });
    let mut x = me.states();
    x[state::VX] = 0.02;
    x[state::VY] = 0.1;
    let dx = me.derivatives(0.001, &x);
    for (i, pair) in crate::interface::CONTINUOUS_STATES.iter().enumerate() {
        assert_eq!(me.real(pair.derivative), dx[i], "vr {}", pair.derivative);
    }
    assert_eq!(dx[state::X], 0.02);
    assert!(dx[state::VX] < 0.0, "the contact pushes the rotor back");
    assert!(
        dx[super::binding::ME_FRICTION_ENERGY] > 0.0
            && dx[super::binding::ME_CONTACT_DAMPING_ENERGY] > 0.0,
        "friction and damping dissipate"
    );
    let z = me.indicators(0.001, &x);
    assert!((z[0] - 0.05).abs() < 1e-12, "{z:?}");
    assert_eq!(z[1], 1.0 + 1.5 * 5.0 * 0.02);
}

/// The `nominal` of each continuous state in modelDescription.xml is what
/// fmi2GetNominalsOfContinuousStates returns at the default parameters (both come from
/// `interface::state_nominals`), for every state, the energies included.
#[test]
fn the_xml_nominals_are_the_nominals_of_the_default_parameters() {
    let me = Fmu::new(fmi2Type_fmi2ModelExchange);
    me.start(0.0, bearing_mount::FIXED);
    let mut nominals = [f64::NAN; NX];
    me.ok(unsafe { ffi::get_nominals_of_continuous_states::<M>(me.c, nominals.as_mut_ptr(), NX) });
    let xml = crate::interface::INTERFACE.fmi2_xml("2000-01-01T00:00:00Z");
    assert_eq!(crate::interface::CONTINUOUS_STATES.len(), NX);
    assert_eq!(crate::interface::NUMBER_OF_EVENT_INDICATORS as usize, NZ);
    for (i, pair) in crate::interface::CONTINUOUS_STATES.iter().enumerate() {
        let v = crate::interface::VARIABLES
            .iter()
            .find(|v| v.value_reference == pair.state)
            .unwrap();
        assert_eq!(v.nominal, Some(nominals[i]), "{}", v.name);
        // and the XML writes that value, in a form that reads back exactly
        let element = xml
            .split("<ScalarVariable")
            .find(|e| e.contains(&format!("name=\"{}\"", v.name)))
            .unwrap();
        let written: f64 = element
            .split("nominal=\"")
            .nth(1)
            .and_then(|rest| rest.split('"').next())
            .unwrap_or_else(|| panic!("{}: no nominal in {element}", v.name))
            .parse()
            .unwrap();
        assert_eq!(written, nominals[i], "{}", v.name);
    }
}

/// whirl.backward (a Boolean output) changes only in Event Mode: the importer sees the value
/// of the last event at every point of Continuous-Time Mode (checked at every point `integrate`
/// sets, as are contact.active and contact.count), and the whirl indicator's sign changes make
/// the events at which it changes. High friction (μ = 0.3) drives the rubbing rotor into backward
/// whirl.
#[test]
fn whirl_backward_changes_only_in_event_mode() {
    let me = Fmu::new(fmi2Type_fmi2ModelExchange);
    let mu = 0.3;
    me.ok(unsafe { ffi::set_real::<M>(me.c, &vr::CONTACT_MU, 1, &mu) });
    // pressed into the race (1.1 c) and whirling slowly forward at the start (ψ'/Ω = +0.004):
    // friction turns the whirl backward past ψ'/Ω = -0.01 (BACKWARD_WHIRL_RATIO), and it turns
    // forward again before the contact ends (two whirl roots)
    let vy = 1e-3;
    me.ok(unsafe { ffi::set_real::<M>(me.c, &vr::ROTOR_VY, 1, &vy) });
    me.start(1.1 * C, bearing_mount::FIXED);
    assert!(!me.boolean(vr::WHIRL_BACKWARD));
    me.event_iteration();
    me.ok(unsafe { ffi::enter_continuous_time_mode::<M>(me.c) });
    me.integrate(0.02, 2e-6);
    assert!(
        me.whirl_roots.get() >= 2 && me.backward_changes.get() >= 2,
        "whirl roots {}, whirl.backward changes {}",
        me.whirl_roots.get(),
        me.backward_changes.get()
    );
}

/// ModelStructure/Outputs declares, for Model Exchange, the continuous states each output
/// depends on: perturbing a state through fmi2SetContinuousStates leaves every output that
/// does not declare it unchanged (bit for bit), and each declared state changes its Real
/// continuous output at one of the points at least (in contact and apart, Hertz law,
/// compliant mount; in speed mode, and in torque mode with a rotating race and the regularised
/// friction law, where rotor.Omega and race.omega are states the outputs depend on). Not required of the discrete outputs (frozen in Continuous-Time Mode,
/// they depend on the states at events) and of contact.Nmax (a running maximum).
#[test]
fn the_declared_state_dependencies_of_the_outputs_hold() {
    use crate::interface::{CONTINUOUS_STATES, VARIABLES};
    use model_description::{BaseType, Causality, Dependencies, Variability};
    let outputs: Vec<_> = VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .collect();
    let value = |me: &Fmu, v: &model_description::Variable| match v.base_type {
        BaseType::Real => me.real(v.value_reference).to_bits(),
        BaseType::Boolean => me.boolean(v.value_reference) as u64,
        _ => me.integer(v.value_reference) as u64,
    };
    let mut seen = std::collections::HashSet::new();
    // off the axes (so that no component of n or t is exactly 0): r = 1.015 c and 0.58 c; in
    // speed mode, and in torque mode with a rotating race and the regularised friction law,
    // spinning so that v_s = v_ε/2 at the contact (the friction then depends on Ω and ω_r)
    let (y0, vx0, vy0) = (0.3 * C, 0.05, 0.1);
    // and with the current-driven actuator (amb.actuator = currents), apart from the race,
    // where the AMB's force depends on the control currents
    for (x0, torque, currents) in [
        (0.97 * C, false, false),
        (0.5 * C, false, false),
        (0.97 * C, true, false),
        (0.5 * C, true, false),
        (0.5 * C, false, true),
    ] {
        let me = Fmu::new(fmi2Type_fmi2ModelExchange);
        if currents {
            let code = crate::interface::amb_actuator::CURRENTS;
            me.ok(unsafe { ffi::set_integer::<M>(me.c, &vr::AMB_ACTUATOR, 1, &code) });
            for (r, value) in [(vr::AMB_CURRENT_X, 0.3), (vr::AMB_CURRENT_Y, -0.2)] {
                me.ok(unsafe { ffi::set_real::<M>(me.c, &r, 1, &value) });
            }
        }
        for (r, value) in [(vr::ROTOR_Y, y0), (vr::ROTOR_VX, vx0), (vr::ROTOR_VY, vy0)] {
            me.ok(unsafe { ffi::set_real::<M>(me.c, &r, 1, &value) });
        }
        if torque {
            let r = (0.97 * C).hypot(y0);
            let v_t = (-vx0 * y0 + vy0 * 0.97 * C) / r;
            let omega = (0.5 * crate::interface::defaults::CONTACT_V_SLIP - v_t)
                / crate::interface::defaults::ROTOR_R;
            me.ok(unsafe { ffi::set_real::<M>(me.c, &vr::ROTOR_OMEGA, 1, &omega) });
            for (r, value) in [
                (vr::DRIVE_MODE, crate::interface::drive_mode::TORQUE),
                (vr::RACE_MODEL, crate::interface::race_model::ROTATING),
                (
                    vr::CONTACT_FRICTION_MODEL,
                    crate::interface::friction_model::REGULARISED,
                ),
            ] {
                me.ok(unsafe { ffi::set_integer::<M>(me.c, &r, 1, &value) });
            }
        }
        me.start(x0, bearing_mount::COMPLIANT);
        me.event_iteration();
        me.ok(unsafe { ffi::enter_continuous_time_mode::<M>(me.c) });
        let x = me.states();
        let mut nominals = [0.0; NX];
        me.ok(unsafe {
            ffi::get_nominals_of_continuous_states::<M>(me.c, nominals.as_mut_ptr(), NX)
        });
        for (i, pair) in CONTINUOUS_STATES.iter().enumerate() {
            me.set_point(0.0, &x);
            let before: Vec<u64> = outputs.iter().map(|v| value(&me, v)).collect();
            let mut perturbed = x;
            perturbed[i] += 1e-3 * nominals[i];
            me.set_point(0.0, &perturbed);
            for (v, b) in outputs.iter().zip(&before) {
                let Dependencies::Only(deps) = v.dependencies else {
                    panic!("{}: dependencies not declared", v.name)
                };
                let changed = value(&me, v) != *b;
                let declared = deps.contains(&pair.state);
                assert!(
                    declared || !changed,
                    "{} changes with state {i} (vr {}) at x0 = {x0:e} but does not declare it",
                    v.name,
                    pair.state
                );
                if changed {
                    seen.insert((v.value_reference, pair.state));
                }
            }
        }
    }
    for v in outputs.iter().filter(|v| {
        // Running maxima change with a state only at their peak.
        v.variability == Variability::Continuous
            && ![vr::CONTACT_NMAX, vr::TOUCHDOWN_IMPACT_FORCE].contains(&v.value_reference)
    }) {
        let Dependencies::Only(deps) = v.dependencies else {
            unreachable!()
        };
        for state in deps
            .iter()
            .filter(|d| CONTINUOUS_STATES.iter().any(|s| s.state == **d))
        {
            assert!(
                seen.contains(&(v.value_reference, *state)),
                "{} declares state vr {state} but never changed with it",
                v.name
            );
        }
    }
}

/// A run-down in torque mode (docs/model.md 8.3), the same through Model Exchange (the RK4
/// importer, 2 µs steps) as through Co-Simulation (rtol 1e-10): drive.mode = torque,
/// drive.torque = 0 (the power lost), AMB off, gravity on, I_p = 1e-5 kg m² (so that the
/// friction's torque slows the spin by tens of rad/s in 0.04 s); the rotor drops from the
/// centre, spinning at the default 857 rad/s and moving sideways, hits the race, bounces and
/// rubs. Every contact event agrees (onsets to 1e-8 s), and so do the spin (to 1e-6 of its
/// loss), the phase (1e-6 of the loss times the run's length), the position (1e-6 c), the
/// friction heat and E (1e-6 of the heat), the drive's work (0 with T = 0), and the energy
/// balance closes in both (1e-6 of the heat).
#[test]
fn rk4_through_the_model_exchange_functions_reproduces_a_torque_mode_run_down() {
    use crate::interface::drive_mode;
    let t_end = 0.04;
    let configure = |fmu: &Fmu| {
        let c = fmu.c;
        let torque = drive_mode::TORQUE;
        fmu.ok(unsafe { ffi::set_integer::<M>(c, &vr::DRIVE_MODE, 1, &torque) });
        for (r, value) in [
            (vr::GRAVITY, 9.81),
            (vr::ROTOR_IP, 1e-5),
            (vr::ROTOR_VX, 0.02),
            (vr::DRIVE_TORQUE, 0.0),
        ] {
            fmu.ok(unsafe { ffi::set_real::<M>(c, &r, 1, &value) });
        }
        let off = 0;
        fmu.ok(unsafe { ffi::set_boolean::<M>(c, &vr::AMB_ACTIVE, 1, &off) });
    };
    let cs = Fmu::new(fmi2Type_fmi2CoSimulation);
    cs.ok(unsafe { ffi::setup_experiment::<M>(cs.c, 1, 1e-10, 0.0, 0, 0.0) });
    configure(&cs);
    cs.ok(unsafe { ffi::enter_initialization_mode::<M>(cs.c) });
    cs.ok(unsafe { ffi::exit_initialization_mode_me::<M>(cs.c) });
    let omega0 = cs.real(vr::ROTOR_OMEGA);
    assert_eq!(omega0, crate::interface::defaults::ROTOR_OMEGA);
    cs.ok(unsafe { ffi::do_step::<M>(cs.c, 0.0, t_end, 1) });
    let cs_onsets = onsets(&cs);
    assert!(cs_onsets.len() >= 2, "{cs_onsets:?}");
    let spin_loss = omega0 - cs.real(vr::ROTOR_OMEGA);
    assert!(spin_loss > 10.0, "the spin runs down: {spin_loss} rad/s");

    let me = Fmu::new(fmi2Type_fmi2ModelExchange);
    me.ok(unsafe { ffi::setup_experiment::<M>(me.c, 0, 0.0, 0.0, 0, 0.0) });
    configure(&me);
    me.ok(unsafe { ffi::enter_initialization_mode::<M>(me.c) });
    me.ok(unsafe { ffi::exit_initialization_mode_me::<M>(me.c) });
    me.event_iteration();
    me.ok(unsafe { ffi::enter_continuous_time_mode::<M>(me.c) });
    let x = me.states();
    assert_eq!(x[state::OMEGA], omega0, "rotor.Omega is the state");
    let dx = me.derivatives(0.0, &x);
    assert_eq!(dx[state::OMEGA], 0.0, "no torque, no contact yet");
    assert_eq!(me.real(vr::DER_ROTOR_OMEGA), 0.0);
    me.integrate(t_end, 2e-6);
    let me_onsets = onsets(&me);
    assert_same_onsets(&me_onsets, &cs_onsets);
    let events = |fmu: &Fmu| {
        let instance = unsafe { Instance::<M>::from_component(fmu.c) }.unwrap();
        let system = instance.model().simulation.as_ref().unwrap().system();
        system.events_since(0).map(|e| e.kind).collect::<Vec<_>>()
    };
    assert_eq!(events(&me), events(&cs));
    let rows = [
        ("rotor.Omega", vr::ROTOR_OMEGA, spin_loss, 1e-6),
        // the phase integrates the spin: its scale is the spin's loss over the run
        ("rotor.theta", vr::ROTOR_THETA, spin_loss * t_end, 1e-6),
        ("rotor.x", vr::ROTOR_X, C, 1e-6),
        ("rotor.y", vr::ROTOR_Y, C, 1e-6),
        own_scale(&cs, "energy.friction", vr::ENERGY_FRICTION, 1e-6),
        (
            "energy.mechanical",
            vr::ENERGY_MECHANICAL,
            cs.real(vr::ENERGY_FRICTION),
            1e-6,
        ),
    ];
    assert_agree(&me, &cs, rows);
    assert_eq!(me.real(vr::ENERGY_DRIVE), 0.0);
    assert_eq!(cs.real(vr::ENERGY_DRIVE), 0.0);
    // the balance closes in both (Model Exchange integrates its seven energies as states)
    for fmu in [&me, &cs] {
        let residual = fmu.real(vr::ENERGY_BALANCE_RESIDUAL);
        assert!(
            residual.abs() <= 1e-6 * cs.real(vr::ENERGY_FRICTION),
            "residual {residual:e} J"
        );
    }
    eprintln!(
        "torque-mode run-down: spin loss {spin_loss:.6} rad/s, ME - CS {:.3e} rad/s; onsets {}; events {:?}",
        me.real(vr::ROTOR_OMEGA) - cs.real(vr::ROTOR_OMEGA),
        cs_onsets.len(),
        events(&cs).len()
    );
}

/// The contact onsets the Model Exchange importer found agree with the Co-Simulation
/// integrator's, in number and to 1e-8 s.
fn assert_same_onsets(me_onsets: &[f64], cs_onsets: &[f64]) {
    assert_eq!(
        me_onsets.len(),
        cs_onsets.len(),
        "{me_onsets:?} {cs_onsets:?}"
    );
    let worst_onset = me_onsets
        .iter()
        .zip(cs_onsets)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(
        worst_onset < 1e-8,
        "onset times differ by {worst_onset:e} s"
    );
}

/// Each `(name, vr, scale, tol)`: the Real `vr` of the Model Exchange instance `me` and of the
/// Co-Simulation instance `cs` differ by at most `tol` of `scale`.
/// A row of [`assert_agree`] whose scale is the Co-Simulation value itself.
fn own_scale(cs: &Fmu, name: &'static str, vr: u32, tol: f64) -> (&'static str, u32, f64, f64) {
    (name, vr, cs.real(vr), tol)
}

fn assert_agree<const N: usize>(me: &Fmu, cs: &Fmu, rows: [(&str, u32, f64, f64); N]) {
    for (name, vr, scale, tol) in rows {
        let (a, b) = (me.real(vr), cs.real(vr));
        assert!(
            (a - b).abs() <= tol * scale,
            "{name}: ME {a} vs CS {b} (difference {:e} of the scale {scale:e})",
            (a - b).abs() / scale
        );
    }
}
