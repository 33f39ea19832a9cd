//! The byte layout of a [`RotorFmu`] in a serialized FMU state: every field, in declaration
//! order, little-endian (`f64` as its bit pattern, so every value survives exactly); booleans
//! and enumerations are checked when read. The outputs are not stored: they are a function of
//! the rest and are recomputed, bit for bit, by `refresh_outputs`.
//!
//! The parameters follow the variable table ([`write_parameters`]); bump [`STATE_VERSION`]
//! whenever the rest of this layout changes. A snapshot of an older layout is refused by the
//! envelope (`model state version`).

use super::binding::Binding;
use super::RotorFmu;
use crate::interface;
use crate::model::actuator::{self, Clamp};
use crate::model::system::{state, ContactMode, Touchdown, EVENT_LOG_LEN};
use crate::model::{
    ContactEvent, ContactEventKind, FrictionModel, Inputs, Outputs, Parameters, Ramp, RotorSystem,
};
use crate::simulation::{RotorIntegrator, Simulation};
use crate::solver::Lookahead;
use crate::solver::{Method, SolverSettings, SolverStats};
use fmi_core::serial::{Reader, Writer};
use model_description::Enumerated;

/// Version of the layout below (`CoSimModel::STATE_VERSION`).
pub(super) const STATE_VERSION: u32 = 12;

/// The parameters: the value of every Real parameter row (its bit pattern) and the code of
/// every enumeration row, in table order. Generic over the table: a new parameter row needs
/// no code here and no [`STATE_VERSION`] bump (it changes the GUID, which the envelope checks).
fn write_parameters(w: &mut Writer, p: &Parameters) {
    let mut p = *p;
    for access in interface::ACCESSORS {
        match access {
            Binding::Parameter(field, _) => w.f64(*field(&mut p)),
            Binding::Choice(choice) => w.u32((choice.get)(&p) as u32),
            _ => {}
        }
    }
}

/// Where the value of parameter row `vr` starts in [`write_parameters`]'s bytes (8 bytes per
/// Real, 4 per enumeration code before it).
#[cfg(test)]
pub(super) fn parameter_offset(vr: u32) -> usize {
    let mut offset = 0;
    for (v, access) in interface::VARIABLES.iter().zip(interface::ACCESSORS) {
        if v.value_reference == vr {
            return offset;
        }
        offset += match access {
            Binding::Parameter(..) => 8,
            Binding::Choice(_) => 4,
            _ => 0,
        };
    }
    panic!("vr {vr} is not a parameter row")
}

/// The parameters of [`write_parameters`]; an enumeration code that is none of the row's
/// items is refused, naming the variable and its codes.
fn read_parameters(r: &mut Reader) -> Result<Parameters, String> {
    // Every field is read: each has a row (`Parameters::default` has no placeholder left).
    let mut p = Parameters::BLANK;
    for (v, access) in interface::VARIABLES.iter().zip(interface::ACCESSORS) {
        match access {
            Binding::Parameter(field, _) => *field(&mut p) = r.f64(v.name)?,
            Binding::Choice(choice) => (choice.set)(&mut p, v.name, r.u32(v.name)? as i32)?,
            _ => {}
        }
    }
    Ok(p)
}

fn write_settings(w: &mut Writer, s: &SolverSettings) {
    w.f64s(&[s.rtol, s.max_step, s.event_time_tolerance, s.zeno_interval]);
    w.u32(s.zeno_limit);
    w.u64(s.max_steps);
    w.bool(s.interpolate_outputs);
    write_method(w, s.method);
}

/// A method as its `solver.method` code.
fn write_method(w: &mut Writer, m: Method) {
    w.u8(m.code() as u8);
}

fn read_method(r: &mut Reader, what: &str) -> Result<Method, String> {
    let code = r.u8(what)?;
    Method::from_code_of(what, i32::from(code))
}

fn read_settings(r: &mut Reader) -> Result<SolverSettings, String> {
    let [rtol, max_step, event_time_tolerance, zeno_interval] = r.f64s("solver settings")?;
    Ok(SolverSettings {
        rtol,
        max_step,
        event_time_tolerance,
        zeno_interval,
        zeno_limit: r.u32("solver zeno limit")?,
        max_steps: r.u64("solver max steps")?,
        interpolate_outputs: r.bool("solver interpolate_outputs")?,
        method: read_method(r, "solver.method")?,
    })
}

fn write_ramp(w: &mut Writer, ramp: &Ramp) {
    w.f64s(&[ramp.value, ramp.slope, ramp.t_ref]);
}

fn read_ramp(r: &mut Reader, what: &str) -> Result<Ramp, String> {
    let [value, slope, t_ref] = r.f64s(what)?;
    Ok(Ramp {
        value,
        slope,
        t_ref,
    })
}

fn write_inputs(w: &mut Writer, inputs: &Inputs) {
    write_ramp(w, &inputs.amb_force[0]);
    write_ramp(w, &inputs.amb_force[1]);
    w.bool(inputs.amb_active);
    write_ramp(w, &inputs.drive_speed);
    write_ramp(w, &inputs.drive_torque);
    write_ramp(w, &inputs.amb_current[0]);
    write_ramp(w, &inputs.amb_current[1]);
}

fn read_inputs(r: &mut Reader) -> Result<Inputs, String> {
    Ok(Inputs {
        amb_force: [read_ramp(r, "amb.Fx")?, read_ramp(r, "amb.Fy")?],
        amb_active: r.bool("amb.active")?,
        drive_speed: read_ramp(r, "drive.Omega")?,
        drive_torque: read_ramp(r, "drive.torque")?,
        amb_current: [read_ramp(r, "amb.ix")?, read_ramp(r, "amb.iy")?],
    })
}

fn write_system(w: &mut Writer, s: &RotorSystem) {
    write_parameters(w, &s.params);
    write_inputs(w, &s.inputs);
    w.bool(s.mode.in_contact);
    w.bool(s.mode.damping_clamped);
    w.bool(s.mode.sticking);
    w.bool(s.mode.slip_backward);
    w.bool(s.mode.backward_whirl);
    w.u64(s.contact_count);
    w.f64(s.peak_normal_force);
    w.f64(s.contact_peak);
    let td = &s.touchdown;
    w.bool(td.impact.is_some());
    let (impact_time, impact_velocity) = td.impact.unwrap_or_default();
    w.f64s(&[impact_time, impact_velocity, td.impact_force]);
    w.option_f64(td.rolling_time);
    w.f64(td.rolling_heat);
    w.f64(td.backward_whirl_time);
    w.f64(td.backward_whirl_since);
    w.u64(s.event_total);
    for e in &s.event_log {
        w.u8(match e.kind {
            ContactEventKind::Onset => 0,
            ContactEventKind::Loss => 1,
            ContactEventKind::ForceReleased => 2,
            ContactEventKind::ForceRestored => 3,
            ContactEventKind::Stick => 4,
            ContactEventKind::Slip => 5,
            ContactEventKind::SlipReversed => 6,
        });
        w.f64s(&[e.time, e.penetration_rate, e.peak_normal_force]);
    }
    w.f64(s.energy_reference);
    for mode in &s.amb_modes {
        w.u8(clamp_code(mode.command));
        w.u8(clamp_code(mode.slew));
    }
}

/// An actuator clamp as a byte: free 0, upper 1, lower 2.
fn clamp_code(clamp: Clamp) -> u8 {
    match clamp {
        Clamp::Free => 0,
        Clamp::Upper => 1,
        Clamp::Lower => 2,
    }
}

fn read_clamp(r: &mut Reader, what: &str) -> Result<Clamp, String> {
    match r.u8(what)? {
        0 => Ok(Clamp::Free),
        1 => Ok(Clamp::Upper),
        2 => Ok(Clamp::Lower),
        other => Err(format!("{what}: clamp {other} is not 0..=2")),
    }
}

fn read_system(r: &mut Reader) -> Result<RotorSystem, String> {
    let params = read_parameters(r)?;
    let inputs = read_inputs(r)?;
    let mode = ContactMode {
        in_contact: r.bool("contact mode")?,
        damping_clamped: r.bool("damping-clamped mode")?,
        sticking: r.bool("sticking mode")?,
        slip_backward: r.bool("slip direction")?,
        backward_whirl: r.bool("whirl.backward")?,
    };
    if mode.damping_clamped && !mode.in_contact {
        return Err("the contact mode is damping-clamped but not in contact".into());
    }
    if (mode.sticking || mode.slip_backward) && !mode.in_contact {
        return Err("the contact mode sticks or slips but is not in contact".into());
    }
    if mode.backward_whirl && !mode.in_contact {
        return Err("the contact mode whirls backward but is not in contact".into());
    }
    if mode.sticking && params.friction_model != FrictionModel::StickSlip {
        return Err("the contact mode sticks but the friction model is regularised".into());
    }
    let contact_count = r.u64("contact.count")?;
    let peak_normal_force = r.f64("contact.Nmax")?;
    let contact_peak = r.f64("contact peak")?;
    let impacted = r.bool("touchdown impact")?;
    let [impact_time, impact_velocity, impact_force] = r.f64s("touchdown impact")?;
    let touchdown = Touchdown {
        impact: impacted.then_some((impact_time, impact_velocity)),
        impact_force,
        rolling_time: r.option_f64("touchdown.rollingTime")?,
        rolling_heat: r.f64("touchdown.rollingHeat")?,
        backward_whirl_time: r.f64("whirl.backwardTime")?,
        backward_whirl_since: r.f64("the start of the backward whirl")?,
    };
    let event_total = r.u64("event total")?;
    let mut event_log = [ContactEvent {
        kind: ContactEventKind::Onset,
        time: 0.0,
        penetration_rate: 0.0,
        peak_normal_force: 0.0,
    }; EVENT_LOG_LEN];
    for (i, e) in event_log.iter_mut().enumerate() {
        e.kind = match r.u8("event kind")? {
            0 => ContactEventKind::Onset,
            1 => ContactEventKind::Loss,
            2 => ContactEventKind::ForceReleased,
            3 => ContactEventKind::ForceRestored,
            4 => ContactEventKind::Stick,
            5 => ContactEventKind::Slip,
            6 => ContactEventKind::SlipReversed,
            other => return Err(format!("event log entry {i}: kind {other} is not 0..=6")),
        };
        [e.time, e.penetration_rate, e.peak_normal_force] = r.f64s("event log entry")?;
    }
    let energy_reference = r.f64("the energy balance's reference")?;
    let mut amb_modes = [actuator::Mode::default(); 2];
    for mode in &mut amb_modes {
        mode.command = read_clamp(r, "the actuator's command clamp")?;
        mode.slew = read_clamp(r, "the actuator's slew clamp")?;
    }
    Ok(RotorSystem {
        amb_modes,
        energy_reference,
        params,
        inputs,
        mode,
        contact_count,
        peak_normal_force,
        contact_peak,
        touchdown,
        event_total,
        event_log,
    })
}

fn write_integrator(w: &mut Writer, p: &RotorIntegrator) {
    write_settings(w, &p.settings);
    w.f64s(&p.nominal);
    w.f64s(&p.quadrature_nominal);
    w.f64(p.t);
    w.f64s(&p.y);
    w.f64s(&p.q);
    w.f64s(&p.dydt);
    w.f64s(&p.dqdt);
    w.f64s(&p.s);
    w.f64s(&p.dsdt);
    w.bool(p.derivative_valid);
    w.f64(p.h_next);
    w.f64(p.facold);
    w.f64(p.last_event_time);
    w.u32(p.chattering_pairs);
    let s = &p.stats;
    for v in [
        s.rhs_evaluations,
        s.accepted_steps,
        s.rejected_steps,
        s.events,
    ] {
        w.u64(v);
    }
    w.bool(p.lookahead.is_some());
    if let Some(l) = &p.lookahead {
        // Event indices are < 2: 0 and 1 are the gap and the damping factor, 255 is none.
        w.u8(l.pending_event.map_or(u8::MAX, |i| i as u8));
        write_method(w, l.method);
        w.f64s(&[l.t0, l.h, l.t, l.pending_peak.unwrap_or(f64::NAN)]);
        for row in &l.c {
            w.f64s(row);
        }
        for row in &l.cq {
            w.f64s(row);
        }
        w.f64s(&l.y);
        w.f64s(&l.q);
    }
}

fn read_lookahead(
    r: &mut Reader,
) -> Result<Lookahead<{ state::COUNT }, { crate::model::system::quadrature::COUNT }>, String> {
    let pending_event = match r.u8("lookahead pending event")? {
        u8::MAX => None,
        i if (i as usize) < crate::model::system::event::COUNT => Some(i as usize),
        other => return Err(format!("pending event index {other} does not exist")),
    };
    let method = read_method(r, "lookahead method")?;
    let [t0, h, t, peak] = r.f64s("lookahead times")?;
    if !(peak.is_nan() || (0.0..=1.0).contains(&peak)) {
        return Err(format!(
            "pending peak position {peak} lies outside its step"
        ));
    }
    let mut c = [[0.0; state::COUNT]; 8];
    for row in &mut c {
        *row = r.f64s("lookahead interpolant")?;
    }
    let mut cq = [[0.0; crate::model::system::quadrature::COUNT]; 8];
    for row in &mut cq {
        *row = r.f64s("lookahead quadrature interpolant")?;
    }
    Ok(Lookahead {
        pending_event,
        pending_peak: (!peak.is_nan()).then_some(peak),
        method,
        t0,
        h,
        c,
        cq,
        t,
        y: r.f64s("lookahead state")?,
        q: r.f64s("lookahead quadratures")?,
    })
}

fn read_integrator(r: &mut Reader) -> Result<RotorIntegrator, String> {
    Ok(RotorIntegrator {
        settings: read_settings(r)?,
        nominal: r.f64s("integrator nominal")?,
        quadrature_nominal: r.f64s("integrator quadrature nominal")?,
        t: r.f64("integrator t")?,
        y: r.f64s("integrator y")?,
        q: r.f64s("integrator q")?,
        dydt: r.f64s("integrator dydt")?,
        dqdt: r.f64s("integrator dqdt")?,
        s: r.f64s("integrator s")?,
        dsdt: r.f64s("integrator dsdt")?,
        derivative_valid: r.bool("integrator derivative_valid")?,
        h_next: r.f64("integrator h_next")?,
        facold: r.f64("integrator facold")?,
        last_event_time: r.f64("integrator last_event_time")?,
        chattering_pairs: r.u32("integrator chattering_pairs")?,
        stats: SolverStats {
            rhs_evaluations: r.u64("solver stats")?,
            accepted_steps: r.u64("solver stats")?,
            rejected_steps: r.u64("solver stats")?,
            events: r.u64("solver stats")?,
        },
        lookahead: if r.bool("lookahead present")? {
            Some(read_lookahead(r)?)
        } else {
            None
        },
    })
}

pub(super) fn write(fmu: &RotorFmu, out: &mut Vec<u8>) {
    let mut w = Writer::new(out);
    write_parameters(&mut w, &fmu.params);
    write_settings(&mut w, &fmu.settings);
    w.option_f64(fmu.experiment_tolerance);
    w.f64(fmu.start_time);
    write_inputs(&mut w, &fmu.inputs);
    w.f64s(&fmu.initial_state);
    w.bool(fmu.start_levitated);
    w.bool(fmu.simulation.is_some());
    if let Some(sim) = &fmu.simulation {
        write_system(&mut w, &sim.system);
        write_integrator(&mut w, &sim.integrator);
    }
    w.u64(fmu.events_logged);
    w.bool(fmu.exchange.is_some());
    if let Some(ex) = &fmu.exchange {
        w.f64(ex.time);
        w.f64s(&ex.state);
        w.f64s(&ex.energies);
    }
}

pub(super) fn read(bytes: &[u8]) -> Result<RotorFmu, String> {
    let mut r = Reader::new(bytes);
    let params = read_parameters(&mut r)?;
    let settings = read_settings(&mut r)?;
    let experiment_tolerance = r.option_f64("the experiment tolerance")?;
    let start_time = r.f64("the start time")?;
    let inputs = read_inputs(&mut r)?;
    let initial_state: [f64; state::COUNT] = r.f64s("the initial state")?;
    let start_levitated = r.bool("rotor.startLevitated")?;
    let simulation = if r.bool("simulation present")? {
        let system = read_system(&mut r)?;
        let integrator = read_integrator(&mut r)?;
        Some(Simulation { system, integrator })
    } else {
        None
    };
    let events_logged = r.u64("events logged")?;
    let exchange = if r.bool("Model Exchange state present")? {
        if simulation.is_none() {
            return Err("a Model Exchange state without a simulation".into());
        }
        Some(super::Exchange {
            time: r.f64("the Model Exchange time")?,
            state: r.f64s("the Model Exchange states")?,
            energies: r.f64s("the Model Exchange energies")?,
        })
    } else {
        None
    };
    r.finish("the RotorAuxBearing state")?;
    let mut fmu = RotorFmu {
        params,
        settings,
        experiment_tolerance,
        start_time,
        inputs,
        initial_state,
        start_levitated,
        simulation,
        outputs: Outputs::default(),
        events_logged,
        exchange,
    };
    fmu.refresh_outputs();
    Ok(fmu)
}
