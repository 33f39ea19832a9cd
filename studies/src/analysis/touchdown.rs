//! A touchdown: the rotor run from its initial state (for a drop: AMB off, gravity on) with
//! what the race and the friction do on the way — every located contact event, the start
//! of rolling (the race's surface catching up with the rotor's, R_r ω_r = R Ω + v_t), the
//! friction heat until then and after, and how the orbit ends (docs/touchdown.md).

use std::f64::consts::TAU;

use rotor_aux_bearing::model::system::EVENT_LOG_LEN;
use rotor_aux_bearing::model::{ContactEvent, ContactEventKind, FrictionModel};
use rotor_aux_bearing::simulation::Simulation;
use rotor_aux_bearing::solver::SolverError;

use super::history::{sample_now, Sample};
use super::setup::Case;

/// How the start of rolling was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RollingBy {
    /// Stick–slip law: the first located `Stick` event (exact to the event location).
    StickEvent,
    /// Regularised law: the first sample in contact with |v_s| ≤ v_ε (`contact.vSlip`), the
    /// ramp of the law: to within one sample interval.
    SlipWithinRamp,
}

/// The start of rolling.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rolling {
    /// Time (s).
    pub time: f64,
    pub by: RollingBy,
    /// energy.friction at that time (J).
    pub heat: f64,
    /// energy.raceDrag at that time (J).
    pub race_drag: f64,
    /// ω_r (rad/s) and R Ω + v_t (m/s) at that time.
    pub race_omega: f64,
    pub rotor_surface_speed: f64,
}

/// One touchdown run.
#[derive(Clone, Debug)]
pub struct TouchdownRun {
    pub case: Case,
    /// The samples: every `1/per_period` forcing period from t = 0 for [`run`] (a drop adds
    /// the failure time, `super::drop`).
    pub samples: Vec<Sample>,
    /// Every located event, in order (those the model's log kept).
    pub events: Vec<ContactEvent>,
    /// Events that happened but fell out of the model's log between two samples (more than
    /// [`EVENT_LOG_LEN`] in one sample interval); 0 in a sound run.
    pub events_lost: u64,
    pub rolling: Option<Rolling>,
    /// The simulation at the end.
    pub end: Simulation,
}

/// Run `case` from t = 0 for `duration` (s), `per_period` samples per forcing period.
pub fn run(case: &Case, duration: f64, per_period: usize) -> Result<TouchdownRun, String> {
    let sim = case.start().map_err(|e| e.to_string())?;
    let dt = case.forcing_period() / per_period.max(1) as f64;
    let steps = (duration / dt).round().max(1.0) as usize;
    let mut run = TouchdownRun::start(case, sim, steps + 1);
    for k in 1..=steps {
        run.advance_to(if k == steps { duration } else { k as f64 * dt })?;
    }
    Ok(run)
}

impl TouchdownRun {
    /// A recording of `case` from the simulation `sim` (its current point is the first
    /// sample), with room for `capacity` samples.
    pub fn start(case: &Case, sim: Simulation, capacity: usize) -> TouchdownRun {
        let mut samples = Vec::with_capacity(capacity);
        samples.push(sample_now(&sim));
        TouchdownRun {
            case: *case,
            samples,
            events: Vec::new(),
            events_lost: 0,
            rolling: None,
            end: sim,
        }
    }

    /// Advance the simulation to `t` and record a sample there, with the events located on
    /// the way and the start of rolling if it happened ([`Rolling::find`]: the first `Stick`
    /// event under the stick–slip law, else the first sample in contact with |v_s| ≤ v_ε).
    /// Returns the simulation as it was before (the previous sample's point).
    pub fn advance_to(&mut self, t: f64) -> Result<Simulation, String> {
        let p = &self.case.params;
        let rule = RollingRule::of(
            p.friction_model == FrictionModel::StickSlip,
            p.slip_regularisation,
        );
        let before = self.end;
        let seen = self.end.system().event_total;
        self.end
            .advance_to(t)
            .map_err(|e: SolverError| e.to_string())?;
        let total = self.end.system().event_total;
        self.events_lost += (total - seen).saturating_sub(EVENT_LOG_LEN as u64);
        let new: Vec<ContactEvent> = self.end.system().events_since(seen).collect();
        let s = sample_now(&self.end);
        if self.rolling.is_none() {
            let stick = new
                .iter()
                .find(|e| e.kind == ContactEventKind::Stick)
                .map(|e| e.time);
            let at_stick = |time: f64| {
                let mut at = before;
                at.advance_to(time).map_err(|e| e.to_string())?;
                Ok(BearingPoint::from(&sample_now(&at)))
            };
            self.rolling = Rolling::find(rule, stick, at_stick, &BearingPoint::from(&s))?;
        }
        self.events.extend(new);
        self.samples.push(s);
        Ok(before)
    }
}

/// One bearing at one point of a run, what the start of rolling is judged and recorded on:
/// the planar model's one bearing ([`Sample`]) or one of the two-plane rotor's
/// (docs/two-planes.md section 9).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BearingPoint {
    pub t: f64,
    pub in_contact: bool,
    /// v_s = R Ω + v_t − R_r ω_r (m/s).
    pub slip: f64,
    /// The bearing's friction heat and race drag loss so far (J).
    pub heat: f64,
    pub race_drag: f64,
    /// ω_r (rad/s) and R Ω + v_t (m/s).
    pub race_omega: f64,
    pub rotor_surface_speed: f64,
}

impl From<&Sample> for BearingPoint {
    fn from(s: &Sample) -> BearingPoint {
        BearingPoint {
            t: s.t,
            in_contact: s.in_contact,
            slip: s.slip,
            heat: s.friction_energy,
            race_drag: s.race_drag_energy,
            race_omega: s.race_omega,
            rotor_surface_speed: s.rotor_surface_speed,
        }
    }
}

/// What marks the start of rolling under the friction law (docs/touchdown.md).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RollingRule {
    /// Stick–slip law: the first located `Stick` event.
    StickEvent,
    /// Regularised law: the first sample in contact with |v_s| ≤ v_ε (`contact.vSlip`).
    SlipWithin(f64),
}

impl RollingRule {
    /// The rule of the stick–slip law (`stick_slip`) or of the regularised law of ramp `v_eps`.
    pub fn of(stick_slip: bool, v_eps: f64) -> RollingRule {
        if stick_slip {
            RollingRule::StickEvent
        } else {
            RollingRule::SlipWithin(v_eps)
        }
    }
}

impl Rolling {
    /// The start of rolling at point `p`, found `by`.
    pub fn at(p: &BearingPoint, by: RollingBy) -> Rolling {
        Rolling {
            time: p.t,
            by,
            heat: p.heat,
            race_drag: p.race_drag,
            race_omega: p.race_omega,
            rotor_surface_speed: p.rotor_surface_speed,
        }
    }

    /// One bearing's start of rolling in one sample interval of a run that has not rolled
    /// before it: under [`RollingRule::StickEvent`] the first stick located in the interval
    /// (`stick`, its time; `at_stick` gives the bearing's point there), under
    /// [`RollingRule::SlipWithin`] the interval's end sample `end` if it is in contact with
    /// |v_s| ≤ v_ε. None: not in this interval.
    pub fn find(
        rule: RollingRule,
        stick: Option<f64>,
        at_stick: impl FnOnce(f64) -> Result<BearingPoint, String>,
        end: &BearingPoint,
    ) -> Result<Option<Rolling>, String> {
        Ok(match (rule, stick) {
            (RollingRule::StickEvent, Some(time)) => {
                Some(Rolling::at(&at_stick(time)?, RollingBy::StickEvent))
            }
            (RollingRule::StickEvent, None) => None,
            (RollingRule::SlipWithin(v_eps), _) => (end.in_contact && end.slip.abs() <= v_eps)
                .then(|| Rolling::at(end, RollingBy::SlipWithinRamp)),
        })
    }
}

/// How the orbit ends, over the last part of the run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ending {
    /// No contact in the window.
    Free,
    /// In contact throughout, no onset, turning less than once about the bearing centre.
    Resting,
    /// In contact throughout, turning at least once about the bearing centre (a rub; the
    /// sign of `Tail::turns` gives its direction).
    FullContactWhirl,
    /// Contacts start and end in the window.
    Bouncing,
}

impl Ending {
    pub fn label(&self) -> &'static str {
        match self {
            Ending::Free => "free (no contact)",
            Ending::Resting => "settled on the race",
            Ending::FullContactWhirl => "whirls in full contact",
            Ending::Bouncing => "bounces",
        }
    }

    /// A one-word name, for CSV files: free, settled, whirls, bounces.
    pub fn key(&self) -> &'static str {
        match self {
            Ending::Free => "free",
            Ending::Resting => "settled",
            Ending::FullContactWhirl => "whirls",
            Ending::Bouncing => "bounces",
        }
    }

    /// The ending of a [`Ending::key`].
    pub fn from_key(key: &str) -> Option<Ending> {
        [
            Ending::Free,
            Ending::Resting,
            Ending::FullContactWhirl,
            Ending::Bouncing,
        ]
        .into_iter()
        .find(|e| e.key() == key)
    }
}

/// The orbit over the window at the end of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tail {
    /// Window start and end (s).
    pub from: f64,
    pub to: f64,
    /// Share of the window's samples in contact; contact onsets in the window.
    pub contact_fraction: f64,
    pub onsets: u64,
    /// Mean and largest radius (units of c).
    pub mean_radius: f64,
    pub max_radius: f64,
    /// Net turns of the rotor centre about the bearing centre (unwrapped angle / 2π), and
    /// their mean rate relative to the drive speed, turns / (window Ω / 2π): ψ'/Ω on average
    /// (negative: backward).
    pub turns: f64,
    pub turn_rate: f64,
    /// Mean whirl ratio ψ'/Ω of the samples in contact (NaN if none).
    pub contact_whirl: f64,
    pub ending: Ending,
}

/// The orbit over the last `window` seconds of the run (its samples from `end - window`).
pub fn tail(run: &TouchdownRun, window: f64) -> Tail {
    let end = run.samples.last().map_or(0.0, |s| s.t);
    let from = (end - window).max(0.0);
    let rows: Vec<&Sample> = run.samples.iter().filter(|s| s.t >= from).collect();
    let n = rows.len().max(1) as f64;
    let in_contact = rows.iter().filter(|s| s.in_contact).count();
    let onsets = match (rows.first(), rows.last()) {
        (Some(a), Some(b)) => b.contact_count - a.contact_count,
        _ => 0,
    };
    let mut turns = 0.0;
    for w in rows.windows(2) {
        let a0 = w[0].y.atan2(w[0].x);
        let a1 = w[1].y.atan2(w[1].x);
        turns += (a1 - a0 + std::f64::consts::PI).rem_euclid(TAU) - std::f64::consts::PI;
    }
    turns /= TAU;
    let whirl: Vec<f64> = rows
        .iter()
        .filter(|s| s.in_contact)
        .map(|s| s.whirl_ratio)
        .collect();
    let contact_whirl = super::mean_or_nan(&whirl);
    let full = in_contact == rows.len() && onsets == 0;
    let ending = match () {
        _ if in_contact == 0 => Ending::Free,
        _ if full && turns.abs() >= 1.0 => Ending::FullContactWhirl,
        _ if full => Ending::Resting,
        _ => Ending::Bouncing,
    };
    let revolutions = (end - from) * run.case.inputs.drive_speed.value / TAU;
    Tail {
        from,
        to: end,
        contact_fraction: in_contact as f64 / n,
        onsets,
        mean_radius: rows.iter().map(|s| s.radius).sum::<f64>() / n,
        max_radius: rows.iter().map(|s| s.radius).fold(0.0, f64::max),
        turns,
        turn_rate: turns / revolutions.max(f64::MIN_POSITIVE),
        contact_whirl,
        ending,
    }
}

/// The numbers of a run that docs/touchdown.md reports.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Report {
    /// First contact onset: time (s) and impact velocity δ' (m/s).
    pub first_contact: Option<(f64, f64)>,
    pub onsets: u64,
    /// Largest N of the run (N).
    pub peak_normal_force: f64,
    pub rolling: Option<Rolling>,
    /// Stick and slip events (stick–slip law).
    pub sticks: usize,
    pub slips: usize,
    /// energy.friction and energy.raceDrag at the end (J).
    pub heat: f64,
    pub race_drag: f64,
    /// Friction heat after rolling started (J) and its mean power (W); None without rolling.
    pub heat_after: Option<(f64, f64)>,
    /// Largest |v_s| of the samples in contact after rolling started (m/s).
    pub slip_after: Option<f64>,
    /// Share of the samples in contact after rolling started that roll: sticking (stick–slip
    /// law) or with |v_s| ≤ v_ε (regularised law).
    pub rolling_share: Option<f64>,
    /// ω_r at the end (rad/s) and the smallest and largest ω_r after rolling started.
    pub race_omega_end: f64,
    pub race_omega_after: Option<(f64, f64)>,
    /// R Ω / R_r with Ω at the end (the drive speed in speed mode): the race speed of rolling
    /// with the rotor's centre at rest (rad/s).
    pub rolling_race_omega: f64,
}

pub fn report(run: &TouchdownRun) -> Report {
    let p = &run.case.params;
    let end = sample_now(&run.end);
    let first_contact = run
        .events
        .iter()
        .find(|e| e.kind == ContactEventKind::Onset)
        .map(|e| (e.time, e.penetration_rate));
    let after: Vec<&Sample> = match run.rolling {
        Some(r) => run.samples.iter().filter(|s| s.t >= r.time).collect(),
        None => Vec::new(),
    };
    let duration = end.t;
    let heat_after = run.rolling.map(|r| {
        let q = end.friction_energy - r.heat;
        (q, q / (duration - r.time).max(f64::MIN_POSITIVE))
    });
    let slip_after = run.rolling.map(|_| {
        after
            .iter()
            .filter(|s| s.in_contact)
            .map(|s| s.slip.abs())
            .fold(0.0, f64::max)
    });
    let stick_slip = p.friction_model == FrictionModel::StickSlip;
    let rolling_share = run.rolling.map(|_| {
        let contact: Vec<&&Sample> = after.iter().filter(|s| s.in_contact).collect();
        let rolls = contact
            .iter()
            .filter(|s| {
                if stick_slip {
                    s.sticking
                } else {
                    s.slip.abs() <= p.slip_regularisation
                }
            })
            .count();
        rolls as f64 / contact.len().max(1) as f64
    });
    let race_omega_after = run.rolling.map(|_| {
        after
            .iter()
            .map(|s| s.race_omega)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), w| {
                (a.min(w), b.max(w))
            })
    });
    let count = |k: ContactEventKind| run.events.iter().filter(|e| e.kind == k).count();
    Report {
        first_contact,
        onsets: end.contact_count,
        peak_normal_force: run.end.outputs().peak_normal_force,
        rolling: run.rolling,
        sticks: count(ContactEventKind::Stick),
        slips: count(ContactEventKind::Slip),
        heat: end.friction_energy,
        race_drag: end.race_drag_energy,
        heat_after,
        slip_after,
        rolling_share,
        race_omega_end: end.race_omega,
        race_omega_after,
        rolling_race_omega: p.contact_radius * end.omega / p.race_radius(),
    }
}
