//! The integrator's settings, work counters and whole state, and what can be asked of it or
//! set between calls. The step is in `step` (tableaux in `dopri5`, `dop853`), the output/event
//! driver in `driver`.

use super::driver::Lookahead;

model_description::enumeration! {
    /// The embedded Runge–Kutta pair, each with the continuous extension of its own order that
    /// the event location, the grazing search and the output interpolation use (the FMU's
    /// `solver.method`): Dormand–Prince 5(4), 7 stages (6 evaluations per step, first same as
    /// last), with a 4th-order continuous extension (Hairer's DOPRI5); or Dormand–Prince
    /// 8(5,3), 12 evaluations per step, with a 7th-order continuous extension that costs 3
    /// more, only for steps whose interior is looked at (Hairer's DOP853), the default.
    #[derive(Default)]
    pub enum Method: "RotorAuxBearing.SolverMethod", "Embedded Runge-Kutta pair of the integrator" { Dopri5 = 1, "dopri5", "Dormand-Prince 5(4) with a 4th-order dense output (Hairer's DOPRI5)"; #[default] Dop853 = 2, "dop853", "Dormand-Prince 8(5,3) with a 7th-order dense output (Hairer's DOP853)"; }
}

/// Integrator settings. `rtol` applies to every dynamic state; the absolute tolerance of
/// state `i` is `rtol * nominal[i]` (see [`Integrator::new`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolverSettings {
    /// Relative tolerance (1).
    pub rtol: f64,
    /// Largest step (s). Also bounds how long a grazing contact can hide inside one step.
    pub max_step: f64,
    /// Width (s) to which an event time is located.
    pub event_time_tolerance: f64,
    /// Two events closer than this (s) count as a chattering pair.
    pub zeno_interval: f64,
    /// This many chattering pairs in a row end the integration with
    /// [`SolverError::Zeno`](super::SolverError::Zeno).
    pub zeno_limit: u32,
    /// Most steps (accepted and rejected) in one call of [`Integrator::advance_to`].
    pub max_steps: u64,
    /// Step past a requested end time and interpolate the state there (dense output) instead
    /// of shortening the step to hit it: the integration then does not depend on the output
    /// grid. Any change of inputs, parameters or state (see [`Integrator::invalidate`])
    /// restarts exactly at the output time.
    pub interpolate_outputs: bool,
    /// The Runge–Kutta pair.
    pub method: Method,
}

impl Default for SolverSettings {
    fn default() -> Self {
        SolverSettings {
            rtol: 1e-8,
            max_step: 1e-3,
            event_time_tolerance: 1e-13,
            zeno_interval: 1e-9,
            zeno_limit: 100,
            max_steps: 10_000_000,
            interpolate_outputs: true,
            method: Method::default(),
        }
    }
}

/// Work counters, cumulative since construction.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SolverStats {
    pub rhs_evaluations: u64,
    pub accepted_steps: u64,
    pub rejected_steps: u64,
    pub events: u64,
}

/// The integrator and its whole state: time, dynamic states, quadratures, the derivative at
/// the current point (first-same-as-last), the proposed next step and the work counters.
#[derive(Clone, Copy, Debug)]
pub struct Integrator<const N: usize, const Q: usize, const M: usize> {
    pub(crate) settings: SolverSettings,
    pub(crate) nominal: [f64; N],
    /// Typical magnitudes of the quadratures: their absolute tolerance is `rtol * nominal`.
    pub(crate) quadrature_nominal: [f64; Q],
    pub(crate) t: f64,
    pub(crate) y: [f64; N],
    pub(crate) q: [f64; Q],
    pub(crate) dydt: [f64; N],
    pub(crate) dqdt: [f64; Q],
    pub(crate) s: [f64; M],
    pub(crate) dsdt: [f64; M],
    /// `dydt`, `dqdt`, `s`, `dsdt` belong to the current point and mode.
    pub(crate) derivative_valid: bool,
    /// The step the controller proposes next (0: not known yet).
    pub(crate) h_next: f64,
    pub(crate) facold: f64,
    pub(crate) last_event_time: f64,
    pub(crate) chattering_pairs: u32,
    pub(crate) stats: SolverStats,
    /// Set while the integration point lies beyond the last requested end time.
    pub(crate) lookahead: Option<Lookahead<N, Q>>,
}

impl<const N: usize, const Q: usize, const M: usize> Integrator<N, Q, M> {
    /// An integrator at time `t`, state `y`, quadratures `q`. `nominal[i]` is the typical
    /// magnitude of state `i`: its absolute tolerance is `rtol * nominal[i]`.
    pub fn new(
        settings: SolverSettings,
        nominal: [f64; N],
        t: f64,
        y: [f64; N],
        q: [f64; Q],
    ) -> Self {
        Integrator {
            settings,
            nominal,
            quadrature_nominal: [1.0; Q],
            t,
            y,
            q,
            dydt: [0.0; N],
            dqdt: [0.0; Q],
            s: [0.0; M],
            dsdt: [0.0; M],
            derivative_valid: false,
            h_next: 0.0,
            facold: 1e-4,
            last_event_time: f64::NEG_INFINITY,
            chattering_pairs: 0,
            stats: SolverStats::default(),
            lookahead: None,
        }
    }

    /// Typical magnitudes of the quadratures (default 1 in their unit): their absolute
    /// tolerance is `rtol * nominal`.
    pub fn with_quadrature_nominal(mut self, nominal: [f64; Q]) -> Self {
        self.quadrature_nominal = nominal;
        self
    }

    /// The time of the last requested end point (or of the last accepted point after an error).
    pub fn t(&self) -> f64 {
        self.lookahead.as_ref().map_or(self.t, |l| l.t)
    }
    /// The state at [`Integrator::t`].
    pub fn state(&self) -> &[f64; N] {
        self.lookahead.as_ref().map_or(&self.y, |l| &l.y)
    }
    /// The quadratures at [`Integrator::t`].
    pub fn quadratures(&self) -> &[f64; Q] {
        self.lookahead.as_ref().map_or(&self.q, |l| &l.q)
    }
    pub fn stats(&self) -> SolverStats {
        self.stats
    }
    pub fn settings(&self) -> &SolverSettings {
        &self.settings
    }
    /// The step size the controller would try next (0 before the first step).
    pub fn proposed_step(&self) -> f64 {
        self.h_next
    }

    /// Replace the time, state and quadratures (e.g. a user setting the state).
    pub fn set_state(&mut self, t: f64, y: [f64; N], q: [f64; Q]) {
        self.lookahead = None;
        self.t = t;
        self.y = y;
        self.q = q;
        self.derivative_valid = false;
    }

    /// The right-hand side changed at the current point (an input or the mode changed
    /// from outside): restart from [`Integrator::t`] and re-evaluate before the next step.
    pub fn invalidate(&mut self) {
        if let Some(l) = self.lookahead.take() {
            self.t = l.t;
            self.y = l.y;
            self.q = l.q;
        }
        self.derivative_valid = false;
    }

    /// Most integrator steps (accepted and rejected) the next advances may take, without
    /// restarting the integration (unlike [`Integrator::set_settings`]).
    pub fn set_max_steps(&mut self, max_steps: u64) {
        self.settings.max_steps = max_steps;
    }

    pub fn set_settings(&mut self, settings: SolverSettings) {
        self.invalidate();
        self.settings = settings;
        self.h_next = self.h_next.min(settings.max_step);
    }
}

/// The step budget of one communication step of length `h` (s): 10^5 plus one per 10 ns, at
/// most 10^7, so that a hopeless step ends in a Discard within a fraction of a second, not
/// minutes (the FMUs' `fmi2DoStep`; docs/fmi-conformance.md).
pub fn step_budget(h: f64) -> u64 {
    (1e5 + h / 1e-8).min(1e7) as u64
}
