//! The stroboscopic (Poincaré) section: the state sampled once per forcing period at
//! θ ≡ 0 (mod 2π), after a transient, with the contact time and whirl measured on the way.

use rotor_aux_bearing::model::system::state;
use rotor_aux_bearing::model::ContactEventKind;
use rotor_aux_bearing::simulation::Simulation;
use rotor_aux_bearing::solver::SolverError;

use super::setup::next_section_time_at;

/// One section point, nondimensional (docs/model.md §4): X = x/c, X' = dX/dτ = vx/(c ω_n).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SectionPoint {
    /// τ = ω_n t.
    pub tau: f64,
    pub x: f64,
    pub y: f64,
    pub vx: f64,
    pub vy: f64,
    /// ψ'/Ω at the sample (relative to the bearing centre).
    pub whirl_ratio: f64,
    pub in_contact: bool,
}

impl SectionPoint {
    /// The nondimensional rotor state (X, Y, X', Y').
    pub fn vector(&self) -> [f64; 4] {
        [self.x, self.y, self.vx, self.vy]
    }
}

/// The sampled periods of one run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Section {
    pub points: Vec<SectionPoint>,
    /// Fraction of the sampled time spent in contact (δ > 0), from the located onset and
    /// loss times.
    pub contact_fraction: f64,
    /// Contact onsets in the sampled periods (exact, from the model's counter).
    pub onsets: u64,
    /// Largest N̄ = N/(k1 c) seen at the samples and, through the event log, of any contact.
    pub peak_normal_force: f64,
    /// True when more events happened in one period than the event log keeps, so that
    /// `contact_fraction` is only approximate.
    pub events_lost: bool,
    /// The time-mean whirl ratio ψ'/Ω over the sampled periods: the net angle the rotor
    /// centre turned about the bearing centre, divided by the angle Ω t the unbalance
    /// turned (+1: forward synchronous, < 0: backward whirl, about 0: no whirl). Counted from
    /// [`WHIRL_SUBSTEPS`] points per period (the output grid does not change the
    /// trajectory), so it is exact while |ψ'/Ω| stays below half of that.
    pub whirl_time_mean: f64,
}

/// Points per forcing period at which [`sample_at`] follows the rotor's angle about the
/// bearing centre for [`Section::whirl_time_mean`].
pub const WHIRL_SUBSTEPS: usize = 32;

/// The time of step `j` of `m` within period `k` (from 1) after `t0`: t0 + (k − 1 + j/m) T,
/// the period's end exactly t0 + k T at j = m (so that the section times do not drift).
pub fn substep_time(t0: f64, period: f64, k: usize, j: usize, m: usize) -> f64 {
    if j == m {
        t0 + k as f64 * period
    } else {
        t0 + ((k - 1) as f64 + j as f64 / m as f64) * period
    }
}

/// The angle of the rotor centre about the bearing centre (rad).
fn whirl_angle(sim: &Simulation) -> f64 {
    let p = sim.params();
    let y = sim.state();
    (y[state::Y] - p.misalignment[1] - y[state::YB])
        .atan2(y[state::X] - p.misalignment[0] - y[state::XB])
}

/// Contact time bookkeeping from the simulation's event log.
struct ContactClock {
    seen: u64,
    since: Option<f64>,
    in_contact_time: f64,
    lost: bool,
    peak: f64,
}

impl ContactClock {
    fn new(sim: &Simulation) -> Self {
        ContactClock {
            seen: sim.system().event_total,
            since: sim.system().mode.in_contact.then(|| sim.time()),
            in_contact_time: 0.0,
            lost: false,
            peak: 0.0,
        }
    }

    fn update(&mut self, sim: &Simulation) {
        let system = sim.system();
        if system.event_total - self.seen > rotor_aux_bearing::model::system::EVENT_LOG_LEN as u64 {
            self.lost = true;
        }
        for ev in system.events_since(self.seen) {
            match ev.kind {
                ContactEventKind::Onset => {
                    self.since = Some(ev.time);
                }
                ContactEventKind::Loss => {
                    if let Some(t0) = self.since.take() {
                        self.in_contact_time += ev.time - t0;
                    }
                    self.peak = self.peak.max(ev.peak_normal_force);
                }
                _ => {}
            }
        }
        self.seen = system.event_total;
        // A contact that the log lost track of: trust the mode.
        if system.mode.in_contact && self.since.is_none() {
            self.since = Some(sim.time());
        }
        if !system.mode.in_contact {
            self.since = None;
        }
    }

    fn total(&self, now: f64) -> f64 {
        self.in_contact_time + self.since.map_or(0.0, |t0| now - t0)
    }
}

/// Advance `sim` (constant drive speed) over `transient` forcing periods to the section, so
/// that it stands on the section θ ≡ 0 (mod 2π) when this returns.
pub fn settle(sim: &mut Simulation, transient: usize) -> Result<(), SolverError> {
    settle_at(sim, transient, 0.0)
}

/// [`settle`] onto the section θ ≡ `phase` (mod 2π): to the first such time, then
/// `transient` forcing periods further.
pub fn settle_at(sim: &mut Simulation, transient: usize, phase: f64) -> Result<(), SolverError> {
    let omega = sim.inputs().drive_speed.value;
    let period = std::f64::consts::TAU / omega;
    let t0 = next_section_time_at(sim.time(), sim.state()[state::THETA], omega, phase);
    sim.advance_to(t0 + transient as f64 * period)?;
    Ok(())
}

/// Sample `periods` section points from a simulation that stands on the section.
pub fn sample(sim: &mut Simulation, periods: usize) -> Result<Section, SolverError> {
    sample_at(sim, periods, 0.0)
}

/// [`sample`] on the section θ ≡ `phase` (mod 2π).
pub fn sample_at(sim: &mut Simulation, periods: usize, phase: f64) -> Result<Section, SolverError> {
    let p = *sim.params();
    let omega = sim.inputs().drive_speed.value;
    let period = std::f64::consts::TAU / omega;
    let wn = p.natural_frequency();
    let t0 = next_section_time_at(sim.time(), sim.state()[state::THETA], omega, phase);
    let mut clock = ContactClock::new(sim);
    let start = sim.time();
    let start_count = sim.system().contact_count;
    let mut section = Section {
        points: Vec::with_capacity(periods),
        ..Section::default()
    };
    let mut peak: f64 = 0.0;
    // the turns are counted from the section on (t0 may be a period ahead when θ stands a
    // rounding error past it)
    if t0 > sim.time() {
        sim.advance_to(t0)?;
        clock.update(sim);
    }
    let whirl_start = sim.time();
    let mut angle = whirl_angle(sim);
    let mut turned = 0.0;
    for k in 1..=periods {
        for j in 1..=WHIRL_SUBSTEPS {
            let t = substep_time(t0, period, k, j, WHIRL_SUBSTEPS);
            sim.advance_to(t)?;
            let now = whirl_angle(sim);
            let d = now - angle;
            turned += d - std::f64::consts::TAU * (d / std::f64::consts::TAU).round();
            angle = now;
        }
        clock.update(sim);
        let y = sim.state();
        let o = sim.outputs();
        peak = peak.max(o.nd_normal_force);
        section.points.push(SectionPoint {
            tau: wn * sim.time(),
            x: y[state::X] / p.clearance,
            y: y[state::Y] / p.clearance,
            vx: y[state::VX] / (p.clearance * wn),
            vy: y[state::VY] / (p.clearance * wn),
            whirl_ratio: o.whirl_ratio,
            in_contact: o.contact_active,
        });
    }
    let span = sim.time() - start;
    let whirl_span = sim.time() - whirl_start;
    section.whirl_time_mean = if whirl_span > 0.0 {
        turned / (omega * whirl_span)
    } else {
        f64::NAN
    };
    section.contact_fraction = if span > 0.0 {
        (clock.total(sim.time()) / span).clamp(0.0, 1.0)
    } else {
        0.0
    };
    // The counter is exact even when the event log overflowed.
    section.onsets = sim.system().contact_count - start_count;
    section.events_lost = clock.lost;
    let nbar = p.amb_stiffness * p.clearance;
    section.peak_normal_force = peak.max(clock.peak / nbar);
    Ok(section)
}
