//! Classification of a sampled section: period-n from the section's recurrence, and for
//! what is not periodic the largest Lyapunov exponent and the 0–1 test for chaos as a second
//! opinion.
//!
//! What the methods can tell for this nonsmooth system:
//! - Period-n is decided on the section alone: the smallest n ≤ `max_period` for which every
//!   sampled point returns within `period_tolerance` (max norm of the nondimensional
//!   (X, Y, X', Y')) after n periods. A slowly converging transient, or a period above
//!   `max_period`, is not recognised as periodic.
//! - The largest exponent is by default the variational one ([`LyapunovMethod::Variational`],
//!   [`super::lyapunov`], docs/lyapunov.md): the tangent dynamics integrated with the state,
//!   the saltation matrices applied at every event, Gram–Schmidt once per period. It is the
//!   derivative of the flow, so it has no separation to choose and no floor set by the
//!   solver's noise; its finite-time error on a torus (λ1 = 0) is O(1/t), so a value just
//!   above the threshold is confirmed over a longer run ([`ClassifySettings::lyapunov_confirm`]).
//!   It covers every configuration (a compliant mount's 8 to 10 tangent states included).
//! - The two-trajectory exponent ([`LyapunovMethod::TwoTrajectory`], [`largest_lyapunov`])
//!   needs no tangent dynamics, so it includes the jumps of the separation at contact onsets
//!   and losses without modelling them. But it is a finite-difference estimate, and the
//!   solver's noise sets its floor: the twin and the reference take different steps, their
//!   errors differ by ~rtol·(amplification) every period, and with the default separation
//!   1e-6 at rtol 1e-8 that moves the per-period log growth by up to ±4 and biases the mean
//!   upwards (+0.02 per period on a stable period-2 orbit, +0.09 on a torus, which it then
//!   calls chaotic; docs/lyapunov.md). Near grazing the two agree: the contact force is
//!   continuous at δ = 0, so the flow stays differentiable there.
//! - The 0–1 test (Gottwald–Melbourne, correlation form, median over 32 frequencies) on X of
//!   the section gives K ≈ 0 for regular and K ≈ 1 for chaotic motion; with only ~100 section
//!   points it is noisy and is reported, not used for the decision when λ is available.

use rotor_aux_bearing::model::system::state;
use rotor_aux_bearing::simulation::Simulation;
use rotor_aux_bearing::solver::{SolverError, SolverSettings};

pub use super::lyapunov::LyapunovMethod;
use super::lyapunov::{lyapunov_spectrum, tangent_states, Spectrum, SpectrumSettings};
use super::section::{Section, SectionPoint};
use super::setup::next_section_time;

/// The kind of motion of one sampled run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Motion {
    /// Period-1 without any contact: the linear unbalance response.
    NoContactPeriod1,
    /// Period-n with contact (n = 1: e.g. full annular rub or one impact per period).
    Periodic(usize),
    /// Not periodic up to `max_period`, largest exponent not above the threshold.
    QuasiPeriodic,
    /// Largest exponent above the threshold.
    Chaotic,
}

impl Motion {
    /// A short label, also the CSV value: `no-contact-P1`, `P2`, `quasi-periodic`, `chaotic`.
    pub fn label(&self) -> String {
        match self {
            Motion::NoContactPeriod1 => "no-contact-P1".into(),
            Motion::Periodic(n) => format!("P{n}"),
            Motion::QuasiPeriodic => "quasi-periodic".into(),
            Motion::Chaotic => "chaotic".into(),
        }
    }

    /// Parse a [`Motion::label`].
    pub fn from_label(s: &str) -> Option<Motion> {
        match s {
            "no-contact-P1" => Some(Motion::NoContactPeriod1),
            "quasi-periodic" => Some(Motion::QuasiPeriodic),
            "chaotic" => Some(Motion::Chaotic),
            _ => s.strip_prefix('P')?.parse().ok().map(Motion::Periodic),
        }
    }
}

/// How to classify.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClassifySettings {
    /// Return tolerance of the section (max norm, nondimensional units of c and c ω_n).
    pub period_tolerance: f64,
    /// Largest period looked for.
    pub max_period: usize,
    /// Compute the largest Lyapunov exponent for non-periodic runs.
    pub lyapunov: bool,
    /// Chaotic when λ (per forcing period, natural log) exceeds this.
    pub lyapunov_threshold: f64,
    /// Initial and renormalised separation of the two trajectories (nondimensional).
    pub separation: f64,
    /// How the largest exponent is estimated (default: the variational equations).
    pub lyapunov_method: LyapunovMethod,
    /// A variational exponent above the threshold but below `CONFIRM_BELOW` times it is
    /// estimated again over this many times the sampled periods, and that decides (1: never).
    /// On a torus λ1 = 0 and the finite-time estimate errs by O(1/t): over 100 periods it can
    /// pass the threshold (η = 1.2143 of the misaligned linear grid: 0.028, over 1000 periods
    /// −0.0007); a weakly chaotic orbit stays above it.
    pub lyapunov_confirm: usize,
    /// Also compute the whole variational spectrum over the sampled periods, for every
    /// motion ([`classify_with_spectrum`]): a periodic orbit's exponents are its Floquet
    /// exponents, and its λ is then their largest instead of NaN.
    pub spectrum: bool,
}

/// See [`ClassifySettings::lyapunov_confirm`].
pub const CONFIRM_BELOW: f64 = 5.0;

impl Default for ClassifySettings {
    fn default() -> Self {
        ClassifySettings {
            period_tolerance: 1e-4,
            max_period: 12,
            lyapunov: true,
            lyapunov_threshold: 0.02,
            separation: 1e-6,
            lyapunov_method: LyapunovMethod::default(),
            lyapunov_confirm: 10,
            spectrum: false,
        }
    }
}

/// The result of [`classify`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Classification {
    pub motion: Motion,
    /// Smallest max-norm return distance over periods 1..=max_period, and the period where it
    /// is smallest (a measure of how close to periodic the run is).
    pub best_return: f64,
    pub best_period: usize,
    /// Largest Lyapunov exponent per forcing period (NaN: not computed), by the method of
    /// [`ClassifySettings::lyapunov_method`] ([`effective_method`]), over the sampled periods
    /// (or, confirmed, [`ClassifySettings::lyapunov_confirm`] times as many).
    pub lyapunov: f64,
    /// 0–1 test statistic K (NaN: too few points).
    pub k01: f64,
}

/// Max-norm return distance of the section after `n` periods (over all pairs).
pub fn return_distance(points: &[SectionPoint], n: usize) -> f64 {
    if n == 0 || points.len() <= n {
        return f64::INFINITY;
    }
    points
        .iter()
        .zip(&points[n..])
        .map(|(a, b)| {
            let (a, b) = (a.vector(), b.vector());
            (0..4).map(|i| (a[i] - b[i]).abs()).fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

/// The smallest period n ≤ `max_period` whose return distance is within `tolerance`; the
/// section must hold at least 3 n points (so that a period is seen repeating twice).
pub fn find_period(points: &[SectionPoint], tolerance: f64, max_period: usize) -> Option<usize> {
    (1..=max_period)
        .take_while(|&n| points.len() >= 3 * n)
        .find(|&n| return_distance(points, n) <= tolerance)
}

/// The 0–1 test for chaos (Gottwald & Melbourne 2009, correlation method) on the series φ.
/// K near 0: regular; near 1: chaotic. Frequencies c are 32 fixed values in (π/5, 4π/5)
/// (deterministic, so results repeat); the statistic is their median. NaN below 20 points.
pub fn zero_one_test(phi: &[f64]) -> f64 {
    let n = phi.len();
    if n < 20 {
        return f64::NAN;
    }
    let mean = phi.iter().sum::<f64>() / n as f64;
    let phi: Vec<f64> = phi.iter().map(|v| v - mean).collect();
    let var = phi.iter().map(|v| v * v).sum::<f64>() / n as f64;
    if var <= 1e-300 {
        return 0.0;
    }
    let n_cut = (n / 10).max(3);
    let m_terms = n - n_cut;
    let pi = std::f64::consts::PI;
    let mut ks: Vec<f64> = (0..32)
        .map(|i| {
            // Fixed quasi-random (golden ratio) frequencies in (π/5, 4π/5).
            let u = (0.5 + i as f64 * 0.618_033_988_749_895) % 1.0;
            let c = pi / 5.0 + u * 3.0 * pi / 5.0;
            let (mut p, mut q) = (vec![0.0; n + 1], vec![0.0; n + 1]);
            for j in 0..n {
                let a = (j + 1) as f64 * c;
                p[j + 1] = p[j] + phi[j] * a.cos();
                q[j + 1] = q[j] + phi[j] * a.sin();
            }
            let d: Vec<f64> = (1..=n_cut)
                .map(|k| {
                    let m = (1..=m_terms)
                        .map(|j| (p[j + k] - p[j]).powi(2) + (q[j + k] - q[j]).powi(2))
                        .sum::<f64>()
                        / m_terms as f64;
                    // The mean was removed, so the oscillatory term of M vanishes.
                    m
                })
                .collect();
            correlation(&(1..=n_cut).map(|k| k as f64).collect::<Vec<_>>(), &d)
        })
        .collect();
    ks.sort_by(|a, b| a.total_cmp(b));
    ks[ks.len() / 2]
}

fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    if saa <= 0.0 || sbb <= 0.0 {
        0.0
    } else {
        sab / (saa * sbb).sqrt()
    }
}

/// Indices of the states that the separation is measured in, with their scales: the
/// tangent states' positions and velocities (the rotor's, and the mount's if compliant).
fn perturbed_states(sim: &Simulation) -> Vec<(usize, f64)> {
    tangent_states(sim)
        .into_iter()
        .filter(|&(i, _)| i != state::OMEGA_R && i != state::OMEGA)
        .collect()
}

/// Largest Lyapunov exponent per forcing period (natural log) of the motion that `sim`
/// (constant drive speed, integrated with `solver`) follows from now: a twin started `separation` away (nondimensional,
/// along the diagonal of the rotor's position–velocity space) is integrated alongside and
/// pulled back to that distance once per period; the exponent is the mean log growth over
/// `periods`, the first fifth discarded while the separation turns into the most unstable
/// direction.
pub fn largest_lyapunov(
    sim: &Simulation,
    solver: SolverSettings,
    periods: usize,
    separation: f64,
) -> Result<f64, SolverError> {
    let mut reference = *sim;
    let omega = sim.inputs().drive_speed.value;
    let period = std::f64::consts::TAU / omega;
    let t0 = next_section_time(sim.time(), sim.state()[state::THETA], omega);
    let components = perturbed_states(sim);
    let twin_at = |reference: &Simulation, direction: &[f64]| {
        let mut y = *reference.state();
        for (&(i, scale), d) in components.iter().zip(direction) {
            y[i] += separation * scale * d;
        }
        Simulation::new(
            *reference.params(),
            *reference.inputs(),
            solver,
            reference.time(),
            y,
        )
        .expect("a twin of a valid simulation is valid")
    };
    let norm = 1.0 / (components.len() as f64).sqrt();
    let mut direction = vec![norm; components.len()];
    let mut twin = twin_at(&reference, &direction);
    let skip = (periods / 5).min(20);
    let (mut sum, mut counted) = (0.0, 0usize);
    for k in 1..=periods {
        let t = t0 + k as f64 * period;
        reference.advance_to(t)?;
        twin.advance_to(t)?;
        let (yr, yt) = (reference.state(), twin.state());
        let diff: Vec<f64> = components
            .iter()
            .map(|&(i, scale)| (yt[i] - yr[i]) / scale)
            .collect();
        let d = diff.iter().map(|v| v * v).sum::<f64>().sqrt();
        if k > skip {
            sum += (d.max(1e-300) / separation).ln();
            counted += 1;
        }
        if d > 0.0 {
            direction = diff.iter().map(|v| v / d).collect();
        }
        twin = twin_at(&reference, &direction);
    }
    Ok(if counted > 0 {
        sum / counted as f64
    } else {
        f64::NAN
    })
}

/// The method [`largest_exponent`] uses for `sim` when `method` is asked for: `method` itself
/// (the variational equations cover every configuration, a compliant mount's 8 to 10 tangent
/// states included, docs/lyapunov.md); the command line's summaries name it.
pub fn effective_method(_sim: &Simulation, method: LyapunovMethod) -> LyapunovMethod {
    method
}

/// The largest Lyapunov exponent per forcing period over `periods` periods from `sim`, by
/// `settings.lyapunov_method`, and the method used.
pub fn largest_exponent(
    sim: &Simulation,
    solver: SolverSettings,
    periods: usize,
    settings: &ClassifySettings,
) -> Result<(f64, LyapunovMethod), SolverError> {
    match effective_method(sim, settings.lyapunov_method) {
        LyapunovMethod::Variational => {
            let s = lyapunov_spectrum(sim, solver, &SpectrumSettings::new(periods))?;
            Ok((s.largest(), LyapunovMethod::Variational))
        }
        LyapunovMethod::TwoTrajectory => {
            let lambda = largest_lyapunov(sim, solver, periods, settings.separation)?;
            Ok((lambda, LyapunovMethod::TwoTrajectory))
        }
    }
}

/// Classify the sampled section; `after_transient` is the simulation where sampling began
/// (for the exponent, which re-runs the sampled periods with a twin).
pub fn classify(
    section: &Section,
    after_transient: &Simulation,
    solver: SolverSettings,
    settings: &ClassifySettings,
) -> Result<Classification, SolverError> {
    let settings = ClassifySettings {
        spectrum: false,
        ..*settings
    };
    classify_with_spectrum(section, after_transient, solver, &settings).map(|(c, _)| c)
}

/// [`classify`], and with [`ClassifySettings::spectrum`] the whole Lyapunov spectrum of the
/// motion over the sampled periods by the variational equations ([`lyapunov_spectrum`]),
/// whatever the motion: for a periodic orbit its exponents are the Floquet exponents
/// ln |μ_i| per period, and its λ is their largest (NaN without the spectrum). The motion
/// found is the same with or without it; where the variational method decides, its λ is the
/// spectrum's largest exponent (the same computation, not repeated).
pub fn classify_with_spectrum(
    section: &Section,
    after_transient: &Simulation,
    solver: SolverSettings,
    settings: &ClassifySettings,
) -> Result<(Classification, Option<Spectrum>), SolverError> {
    let points = &section.points;
    let spectrum = if settings.spectrum {
        Some(lyapunov_spectrum(
            after_transient,
            solver,
            &SpectrumSettings::new(points.len()),
        )?)
    } else {
        None
    };
    let exponent = |periods: usize| match &spectrum {
        Some(s)
            if periods == points.len()
                && effective_method(after_transient, settings.lyapunov_method)
                    == LyapunovMethod::Variational =>
        {
            Ok((s.largest(), LyapunovMethod::Variational))
        }
        _ => largest_exponent(after_transient, solver, periods, settings),
    };
    let floquet = spectrum.as_ref().map_or(f64::NAN, Spectrum::largest);
    let (best_period, best_return) = (1..=settings.max_period)
        .take_while(|&n| points.len() >= 3 * n)
        .map(|n| (n, return_distance(points, n)))
        .fold(
            (0, f64::INFINITY),
            |best, cur| {
                if cur.1 < best.1 {
                    cur
                } else {
                    best
                }
            },
        );
    let period = find_period(points, settings.period_tolerance, settings.max_period);
    // A period-n orbit also returns after 2n, 3n, …: report the period found.
    let (best_period, best_return) = match period {
        Some(n) => (n, return_distance(points, n)),
        None => (best_period, best_return),
    };
    let phi: Vec<f64> = points.iter().map(|p| p.x).collect();
    let no_contact = section.onsets == 0 && section.contact_fraction == 0.0;
    let (motion, lyapunov, k01) = match period {
        Some(1) if no_contact => (Motion::NoContactPeriod1, floquet, 0.0),
        Some(n) => (Motion::Periodic(n), floquet, 0.0),
        None => {
            let k01 = zero_one_test(&phi);
            if settings.lyapunov {
                let (mut lambda, method) = exponent(points.len())?;
                let threshold = settings.lyapunov_threshold;
                if method == LyapunovMethod::Variational
                    && settings.lyapunov_confirm > 1
                    && lambda > threshold
                    && lambda < CONFIRM_BELOW * threshold
                {
                    let periods = points.len() * settings.lyapunov_confirm;
                    lambda = exponent(periods)?.0;
                }
                let motion = if lambda > settings.lyapunov_threshold {
                    Motion::Chaotic
                } else {
                    Motion::QuasiPeriodic
                };
                (motion, lambda, k01)
            } else if k01 > 0.5 {
                (Motion::Chaotic, f64::NAN, k01)
            } else {
                (Motion::QuasiPeriodic, f64::NAN, k01)
            }
        }
    };
    let classification = Classification {
        motion,
        best_return,
        best_period,
        lyapunov,
        k01,
    };
    Ok((classification, spectrum))
}
