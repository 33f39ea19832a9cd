//! Time histories: a run sampled at fixed fractions of the forcing period, at constant drive
//! speed or along a drive-speed profile (run-up, run-down).

use std::f64::consts::TAU;

use rotor_aux_bearing::model::system::state;
use rotor_aux_bearing::model::Ramp;
use rotor_aux_bearing::simulation::Simulation;
use rotor_aux_bearing::solver::SolverError;

/// One sample, nondimensional where marked (docs/model.md §4).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// t (s) and τ = ω_n t.
    pub t: f64,
    pub tau: f64,
    /// η = Ω/ω_n at t.
    pub eta: f64,
    /// Ω (rad/s) at t.
    pub omega: f64,
    /// X, Y, X' = dX/dτ, Y', and the radius |p|/c relative to the bearing centre.
    pub x: f64,
    pub y: f64,
    pub vx: f64,
    pub vy: f64,
    pub radius: f64,
    /// N̄ = N/(k1 c).
    pub normal_force: f64,
    /// ψ'/Ω.
    pub whirl_ratio: f64,
    pub in_contact: bool,
    pub contact_count: u64,
    /// race.omega: the race's spin ω_r (rad/s), 0 for the fixed race.
    pub race_omega: f64,
    /// R Ω + v_t, the rotor's surface speed at the contact point relative to the bearing
    /// centre's frame (m/s; v_t of the nearest point of the race also while apart), and
    /// R_r ω_r, the race's surface speed (m/s). v_s = their difference.
    pub rotor_surface_speed: f64,
    pub race_surface_speed: f64,
    /// contact.slip: v_s = v_t + R Ω - R_r ω_r (m/s), 0 when apart.
    pub slip: f64,
    /// contact.sticking: in contact and sticking (stick–slip law).
    pub sticking: bool,
    /// energy.friction, energy.raceDrag: heat of friction and of the race's drag so far (J).
    pub friction_energy: f64,
    pub race_drag_energy: f64,
}

/// The sample of the simulation's current point.
pub fn sample_now(sim: &Simulation) -> Sample {
    let p = sim.params();
    let (c, wn) = (p.clearance, p.natural_frequency());
    let y = sim.state();
    let o = sim.outputs();
    let kin = sim.system().kinematics(y);
    let race_surface_speed = sim.system().race_surface(y, None).speed;
    // drive.Omega in speed mode, the spin state rotor.Omega in torque mode
    let omega = sim.system().spin(sim.time(), y);
    Sample {
        t: sim.time(),
        tau: o.nd_time,
        eta: o.nd_eta,
        omega,
        x: y[state::X] / c,
        y: y[state::Y] / c,
        vx: y[state::VX] / (c * wn),
        vy: y[state::VY] / (c * wn),
        radius: kin.radius / c,
        normal_force: o.nd_normal_force,
        whirl_ratio: o.whirl_ratio,
        in_contact: o.contact_active,
        contact_count: o.contact_count,
        race_omega: y[state::OMEGA_R],
        rotor_surface_speed: kin.tangential_velocity + p.contact_radius * omega,
        race_surface_speed,
        slip: o.slip_velocity,
        sticking: o.sticking,
        friction_energy: o.friction_energy,
        race_drag_energy: o.race_drag_energy,
    }
}

/// Run `periods` forcing periods at the simulation's constant drive speed, `per_period`
/// samples each (plus the start); contact events between samples are still located exactly.
pub fn constant_speed(
    sim: &mut Simulation,
    periods: f64,
    per_period: usize,
) -> Result<Vec<Sample>, SolverError> {
    let omega = sim.inputs().drive_speed.value;
    let dt = TAU / omega / per_period as f64;
    let steps = (periods * per_period as f64).round() as usize;
    let t0 = sim.time();
    let mut out = Vec::with_capacity(steps + 1);
    out.push(sample_now(sim));
    for k in 1..=steps {
        sim.advance_to(t0 + k as f64 * dt)?;
        out.push(sample_now(sim));
    }
    Ok(out)
}

/// A time history at a glance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Summary {
    /// τ of the first and the last sample.
    pub first_tau: f64,
    pub last_tau: f64,
    /// Contact onsets from the first sample to the last.
    pub onsets: u64,
    /// Percentage of the samples in contact.
    pub contact_percent: f64,
    /// Largest N̄ and largest radius (units of c) of the samples.
    pub peak_normal_force: f64,
    pub peak_radius: f64,
    /// Mean whirl ratio of the samples in contact; None when none is.
    pub contact_whirl_mean: Option<f64>,
}

/// The summary of `rows`, sampled from `sim` (whose current point stands in for the last
/// sample of an empty history).
pub fn summary(rows: &[Sample], sim: &Simulation) -> Summary {
    let last = rows.last().copied().unwrap_or(sample_now(sim));
    let first_count = rows.first().map_or(0, |s| s.contact_count);
    let in_contact = rows.iter().filter(|s| s.in_contact).count();
    let contact_whirl: Vec<f64> = rows
        .iter()
        .filter(|s| s.in_contact)
        .map(|s| s.whirl_ratio)
        .collect();
    Summary {
        first_tau: rows.first().map_or(0.0, |s| s.tau),
        last_tau: last.tau,
        onsets: last.contact_count - first_count,
        contact_percent: 100.0 * in_contact as f64 / rows.len().max(1) as f64,
        peak_normal_force: rows.iter().map(|s| s.normal_force).fold(0.0, f64::max),
        peak_radius: rows.iter().map(|s| s.radius).fold(0.0, f64::max),
        contact_whirl_mean: (!contact_whirl.is_empty())
            .then(|| contact_whirl.iter().sum::<f64>() / contact_whirl.len() as f64),
    }
}

/// A drive-speed profile Ω(t) from the profile's start (t = 0 of the profile).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DriveProfile {
    /// Ω from `start` to `end` (rad/s) linearly over `duration` (s): exact (one ramp input).
    Linear { start: f64, end: f64, duration: f64 },
    /// The aerodynamic run-down Ω = Ω0 e^{-t/T} over `duration` (s), approximated by linear
    /// ramps through the exact values at the ends of intervals of `segment` (s); the chord
    /// error is at most Ω (segment/T)²/8.
    Exponential {
        start: f64,
        time_constant: f64,
        duration: f64,
        segment: f64,
    },
}

impl DriveProfile {
    pub fn duration(&self) -> f64 {
        match *self {
            DriveProfile::Linear { duration, .. } | DriveProfile::Exponential { duration, .. } => {
                duration
            }
        }
    }

    /// Exact Ω(t) of the profile (rad/s).
    pub fn omega(&self, t: f64) -> f64 {
        match *self {
            DriveProfile::Linear {
                start,
                end,
                duration,
            } => start + (end - start) * (t / duration).clamp(0.0, 1.0),
            DriveProfile::Exponential {
                start,
                time_constant,
                ..
            } => start * (-t / time_constant).exp(),
        }
    }

    /// The ramp input valid from profile time `t` and the profile time where it ends.
    /// `t0` is the simulation time of the profile's start.
    fn ramp_from(&self, t: f64, t0: f64) -> (Ramp, f64) {
        match *self {
            DriveProfile::Linear {
                start,
                end,
                duration,
            } => (
                Ramp {
                    value: start,
                    slope: (end - start) / duration,
                    t_ref: t0,
                },
                duration,
            ),
            DriveProfile::Exponential {
                segment, duration, ..
            } => {
                let t1 = (t + segment).min(duration);
                let (w0, w1) = (self.omega(t), self.omega(t1));
                (
                    Ramp {
                        value: w0,
                        slope: (w1 - w0) / (t1 - t),
                        t_ref: t0 + t,
                    },
                    t1,
                )
            }
        }
    }
}

/// The largest radius per revolution of the unbalance (θ advancing by 2π).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Revolution {
    /// Time (s) at the revolution's end, mean η over it.
    pub t: f64,
    pub eta: f64,
    pub max_radius: f64,
    pub max_normal_force: f64,
    /// Any contact during the revolution (by the onset counter or the samples).
    pub contact: bool,
    /// Mean whirl ratio of the samples.
    pub whirl_ratio: f64,
}

/// Follow the drive profile from the simulation's current time, `per_revolution` samples per
/// revolution at the current speed. Returns every sample and the per-revolution envelope.
pub fn along_profile(
    sim: &mut Simulation,
    profile: &DriveProfile,
    per_revolution: usize,
) -> Result<(Vec<Sample>, Vec<Revolution>), SolverError> {
    let t0 = sim.time();
    let mut samples = vec![sample_now(sim)];
    let mut revolutions = Vec::new();
    let mut rev_start_theta = (sim.state()[state::THETA] / TAU).floor();
    let mut acc: Vec<Sample> = Vec::new();
    let mut count_at_rev = sim.system().contact_count;
    let mut t = 0.0;
    let end = profile.duration();
    while t < end {
        let (ramp, seg_end) = profile.ramp_from(t, t0);
        let mut inputs = *sim.inputs();
        inputs.drive_speed = ramp;
        sim.set_inputs(inputs);
        while t < seg_end {
            let omega = profile.omega(t).max(1e-9);
            let dt = (TAU / omega / per_revolution as f64).min(seg_end - t);
            t = if seg_end - (t + dt) < 1e-3 * dt {
                seg_end
            } else {
                t + dt
            };
            sim.advance_to(t0 + t)?;
            let s = sample_now(sim);
            samples.push(s);
            acc.push(s);
            let rev = (sim.state()[state::THETA] / TAU).floor();
            if rev > rev_start_theta || t >= end {
                let n = acc.len() as f64;
                let count = sim.system().contact_count;
                revolutions.push(Revolution {
                    t: s.t,
                    eta: acc.iter().map(|a| a.eta).sum::<f64>() / n,
                    max_radius: acc.iter().map(|a| a.radius).fold(0.0, f64::max),
                    max_normal_force: acc.iter().map(|a| a.normal_force).fold(0.0, f64::max),
                    contact: count > count_at_rev || acc.iter().any(|a| a.in_contact),
                    whirl_ratio: acc.iter().map(|a| a.whirl_ratio).sum::<f64>() / n,
                });
                count_at_rev = count;
                acc.clear();
                rev_start_theta = rev;
            }
        }
    }
    Ok((samples, revolutions))
}
