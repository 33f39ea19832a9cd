//! The output/event driver above the step: [`Integrator::advance_to`].
//!
//! It owns the output policy. With `interpolate_outputs` a step runs past the requested time
//! and the state there is interpolated on the step's continuous extension (kept as a
//! [`Lookahead`] for further requests inside the step); otherwise steps are shortened to land
//! on it. An event found in a step is handled at once, or, where it lies beyond the requested
//! time, deferred to the next call that passes it, so that the output grid changes nothing.
//! Changes from outside ([`Integrator::invalidate`]) restart at the requested time. The
//! driver also counts chattering events (Zeno limit) and the steps of one call (step budget).

use std::ops::ControlFlow;

use super::events::{self, Dense};
use super::integrator::Method;
use super::step::{ensure_dense, every, Step};
use super::{AdvanceReport, HybridSystem, Integrator, SolverError};

/// The output point of a step that went past the requested end time, and that step's
/// interpolant for further requests inside it. Where the step ended at an event that lies
/// beyond the requested time, the integration point is that event and its handling waits
/// for the next call that passes it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Lookahead<const N: usize, const Q: usize> {
    pub(crate) pending_event: Option<usize>,
    /// The position θ in the step of the monitored quantity's maximum
    /// ([`HybridSystem::monitored_rate`]) where the outputs have not reached it yet.
    pub(crate) pending_peak: Option<f64>,
    /// The method whose continuous extension `c`, `cq` are (rows beyond its own are zero).
    pub(crate) method: Method,
    pub(crate) t0: f64,
    pub(crate) h: f64,
    pub(crate) c: [[f64; N]; 8],
    pub(crate) cq: [[f64; Q]; 8],
    pub(crate) t: f64,
    pub(crate) y: [f64; N],
    pub(crate) q: [f64; Q],
}

impl<const N: usize, const Q: usize> Lookahead<N, Q> {
    /// The interpolant of `step` from `(y0, q0)` (the step's dense stages evaluated), standing
    /// at the step's start until it answers a time.
    fn new(
        step: &Step<N, Q>,
        y0: &[f64; N],
        q0: &[f64; Q],
        pending: Option<usize>,
        peak: Option<f64>,
    ) -> Self {
        Lookahead {
            pending_event: pending,
            pending_peak: peak,
            method: step.method,
            t0: step.t0,
            h: step.h,
            c: events::coefficients(step.method, step.h, y0, &step.y1, &step.k, step.evolving()),
            cq: events::coefficients(step.method, step.h, q0, &step.q1, &step.kq, &every::<Q>()),
            t: step.t0,
            y: *y0,
            q: *q0,
        }
    }

    fn theta(&self, t: f64) -> f64 {
        (t - self.t0) / self.h
    }

    /// Answer `t`, observing the monitored quantity's maximum if the outputs pass it, and the
    /// state at `t`.
    fn respond<const M: usize, S: HybridSystem<N, Q, M>>(&mut self, sys: &mut S, t: f64) {
        observe_peak(sys, self, self.theta(t));
        self.answer(t);
        sys.observe(self.t, &self.y);
    }

    /// Interpolate the output point at `t`.
    fn answer(&mut self, t: f64) {
        let theta = self.theta(t);
        self.t = t;
        self.y = events::interpolate(self.method, &self.c, theta);
        self.q = events::interpolate(self.method, &self.cq, theta);
    }
}

/// The requested end time and whether steps may run past it (outputs interpolated) or must
/// land on it: what the step needs to know of the output policy to size its trials.
#[derive(Clone, Copy, Debug)]
pub(super) struct Target {
    pub t_end: f64,
    pub step_past: bool,
}

/// The size of one trial step.
pub(super) struct TrialSize {
    pub h: f64,
    /// The step reaches `t_end` (so it is not too small, however short).
    pub reaches_end: bool,
    /// The step was shortened to end exactly at `t_end`.
    pub lands_on_end: bool,
}

impl Target {
    /// The trial step from `t` where the controller wants `h_wanted`.
    pub fn trial_size(self, t: f64, h_wanted: f64) -> TrialSize {
        let remaining = self.t_end - t;
        // Avoid leaving a sliver of a step before t_end.
        let reaches_end = h_wanted >= remaining * (1.0 - 1e-12);
        if self.step_past {
            let h = if reaches_end {
                h_wanted.max(remaining)
            } else {
                h_wanted
            };
            TrialSize {
                h,
                reaches_end,
                lands_on_end: false,
            }
        } else if reaches_end {
            TrialSize {
                h: remaining,
                reaches_end,
                lands_on_end: true,
            }
        } else {
            // Two halves rather than a long step and a sliver.
            let h = if h_wanted > 0.5 * remaining {
                0.5 * remaining
            } else {
                h_wanted
            };
            TrialSize {
                h,
                reaches_end,
                lands_on_end: false,
            }
        }
    }
}

/// Observe the lookahead's pending maximum of the monitored quantity if it lies at or before
/// `theta` (the outputs have reached it).
fn observe_peak<const N: usize, const Q: usize, const M: usize, S: HybridSystem<N, Q, M>>(
    sys: &mut S,
    l: &mut Lookahead<N, Q>,
    theta: f64,
) {
    if let Some(peak) = l.pending_peak.filter(|&peak| peak <= theta) {
        let y = events::interpolate(l.method, &l.c, peak);
        sys.observe(l.t0 + peak * l.h, &y);
        l.pending_peak = None;
    }
}

/// The steps (accepted and rejected) one call may still take.
pub(super) struct Budget {
    used: u64,
    max: u64,
}

impl Budget {
    /// Count one trial step at `t`.
    pub fn spend(&mut self, t: f64) -> Result<(), SolverError> {
        self.used += 1;
        if self.used > self.max {
            return Err(SolverError::TooManySteps { t, steps: self.max });
        }
        Ok(())
    }
}

impl<const N: usize, const Q: usize, const M: usize> Integrator<N, Q, M> {
    /// Integrate to exactly `t_end`, stopping at every event on the way, switching the mode
    /// there and restarting. On error the integrator stays at the last accepted point, which
    /// [`Integrator::t`] reports, and can be continued or reset.
    pub fn advance_to<S: HybridSystem<N, Q, M>>(
        &mut self,
        sys: &mut S,
        t_end: f64,
    ) -> Result<AdvanceReport, SolverError> {
        self.advance(sys, t_end, false).map(|(report, _)| report)
    }

    /// [`Integrator::advance_to`], but stop right after handling the first event located in
    /// `(t, t_end]` and return its time (`None`: no event, the integrator is at `t_end`);
    /// the early return of FMI 3.0 Co-Simulation (docs/architecture.md). The integration
    /// point is then the event itself, with the mode switched and no lookahead, so the next
    /// call continues from the event exactly as [`Integrator::advance_to`] would have
    /// continued inside the same call: a sequence of these calls that ends on the same
    /// requested times follows the same steps. An event that the lookahead deferred (it lies
    /// beyond the previous call's end time) is the first event of the call that passes it,
    /// and one exactly at `t_end` is handled in this call rather than deferred.
    pub fn advance_to_first_event<S: HybridSystem<N, Q, M>>(
        &mut self,
        sys: &mut S,
        t_end: f64,
    ) -> Result<(AdvanceReport, Option<f64>), SolverError> {
        self.advance(sys, t_end, true)
    }

    /// The two entries above: with `stop_at_event`, the call ends right after the first
    /// event it handles, and returns its time.
    fn advance<S: HybridSystem<N, Q, M>>(
        &mut self,
        sys: &mut S,
        t_end: f64,
        stop_at_event: bool,
    ) -> Result<(AdvanceReport, Option<f64>), SolverError> {
        let now = self.t();
        if !(t_end.is_finite() && t_end >= now) {
            return Err(SolverError::InvalidEndTime { t: now, t_end });
        }
        let mut report = AdvanceReport::default();
        if let Some(l) = &mut self.lookahead {
            // An event deferred to exactly t_end is due now when stopping at events.
            let event_due = stop_at_event && l.pending_event.is_some() && t_end == self.t;
            if t_end <= self.t && !event_due {
                // Still inside the step already taken.
                l.respond(sys, t_end);
                return Ok((report, None));
            }
        }
        if let Some(mut l) = self.lookahead.take() {
            // Past the step already taken: the rest of it is observed, and its deferred
            // event (if any) comes first.
            observe_peak(sys, &mut l, f64::INFINITY);
            match l.pending_event {
                Some(index) => {
                    self.handle_event(sys, index, &mut report)?;
                    if stop_at_event {
                        self.refresh_current_point(sys)?;
                        return Ok((report, Some(self.t)));
                    }
                }
                None => sys.observe(self.t, &self.y),
            }
        }
        let target = Target {
            t_end,
            step_past: self.settings.interpolate_outputs,
        };
        let mut budget = Budget {
            used: 0,
            max: self.settings.max_steps,
        };
        let mut step = Step::new(self.settings.method);
        let mut stopped_at = None;
        while self.t < t_end {
            self.step(sys, target, &mut budget, &mut step)?;
            let events_before = report.events;
            if self.follow(sys, &mut step, t_end, &mut report)?.is_break() {
                break;
            }
            if stop_at_event && report.events > events_before {
                stopped_at = Some(self.t);
                break;
            }
        }
        // Leave the derivative fresh so that a snapshot restores without re-evaluation.
        if !self.derivative_valid {
            self.refresh_current_point(sys)?;
        }
        Ok((report, stopped_at))
    }

    /// Move the integration point along an accepted step: to its end, or to the first event
    /// in it. The event is handled at once unless it lies beyond `t_end` with outputs
    /// interpolated; then it waits and the call is done (`Break`).
    fn follow<S: HybridSystem<N, Q, M>>(
        &mut self,
        sys: &mut S,
        step: &mut Step<N, Q>,
        t_end: f64,
        report: &mut AdvanceReport,
    ) -> Result<ControlFlow<()>, SolverError> {
        let (dydt1, dqdt1) = step.end_derivative();
        let (dydt1, dqdt1) = (*dydt1, *dqdt1);
        let mut s1 = [0.0; M];
        let mut dsdt1 = [0.0; M];
        sys.event_functions(step.t1, &step.y1, &dydt1, &mut s1, &mut dsdt1);
        let y0 = self.y;
        let stats = &mut self.stats;
        let found = events::locate(
            sys,
            || {
                ensure_dense(sys, step, &y0, stats);
                step.dense(&y0)
            },
            (&self.s, &self.dsdt),
            (&s1, &dsdt1),
            self.settings.event_time_tolerance,
        );

        let Some((event, dense)) = found else {
            if !step.y1.iter().all(|v| v.is_finite()) {
                return Err(SolverError::NonFinite { t: step.t1 });
            }
            // The monitored quantity's maximum inside the step, decided on the exact
            // derivatives at its ends (the continuous extension is built only where there
            // is one).
            let start = sys.monitored_rate(step.t0, &y0, &self.dydt);
            let end = sys.monitored_rate(step.t1, &step.y1, &dydt1);
            let peak = events::rises_then_falls(start, end).then(|| {
                ensure_dense(sys, step, &y0, &mut self.stats);
                self.locate_maximum(sys, &step.dense(&y0), start, 1.0, end)
            });
            let lookahead = (step.t1 > t_end).then(|| {
                ensure_dense(sys, step, &y0, &mut self.stats);
                Lookahead::new(step, &self.y, &self.q, None, peak.map(|(theta, _)| theta))
            });
            if let (None, Some((theta, y))) = (&lookahead, peak) {
                sys.observe(step.t0 + theta * step.h, &y);
            }
            self.t = step.t1;
            self.y = step.y1;
            self.q = step.q1;
            self.dydt = dydt1;
            self.dqdt = dqdt1;
            self.s = s1;
            self.dsdt = dsdt1;
            match lookahead {
                Some(l) => self.lookahead.insert(l).respond(sys, t_end),
                None => sys.observe(self.t, &self.y),
            }
            return Ok(ControlFlow::Continue(()));
        };

        let theta = event.theta;
        let t_event = if theta >= 1.0 {
            step.t1
        } else {
            step.t0 + theta * step.h
        };
        // The monitored quantity's maximum before the event.
        let start = sys.monitored_rate(step.t0, &self.y, &self.dydt);
        let end = events::monitored_rate(sys, &dense, theta);
        let peak = events::rises_then_falls(start, end)
            .then(|| self.locate_maximum(sys, &dense, start, theta, end));
        // An event beyond the requested time: stop the integration at it, answer the
        // requested time from the step's interpolant, and handle the event when a later call
        // passes it (so the output grid changes nothing).
        let deferred = (self.settings.interpolate_outputs && t_event > t_end).then(|| {
            let peak = peak.map(|(theta, _)| theta);
            Lookahead::new(step, &self.y, &self.q, Some(event.index), peak)
        });
        if let (None, Some((theta, y))) = (&deferred, peak) {
            sys.observe(step.t0 + theta * step.h, &y);
        }
        self.y = dense.state(theta);
        self.q = step.dense_quadratures(&self.q).state(theta);
        self.t = t_event;
        match deferred {
            Some(l) => {
                self.derivative_valid = false;
                self.lookahead.insert(l).respond(sys, t_end);
                Ok(ControlFlow::Break(()))
            }
            None => {
                self.handle_event(sys, event.index, report)?;
                Ok(ControlFlow::Continue(()))
            }
        }
    }

    /// The monitored quantity's maximum on `dense` between θ = 0 and `b` (one mode
    /// throughout), where its rate `start` > 0 at 0 and `end` < 0 at `b`: its position and
    /// the state there.
    fn locate_maximum<S: HybridSystem<N, Q, M>>(
        &self,
        sys: &S,
        dense: &Dense<N>,
        start: Option<f64>,
        b: f64,
        end: Option<f64>,
    ) -> (f64, [f64; N]) {
        let tol_theta = self.settings.event_time_tolerance / dense.h;
        let (ra, rb) = (start.unwrap_or(0.0), end.unwrap_or(0.0));
        let theta = events::monitored_maximum(sys, dense, (0.0, ra), (b, rb), tol_theta);
        (theta, dense.state(theta))
    }

    /// Switch the mode for event `index` at the integration point.
    fn handle_event<S: HybridSystem<N, Q, M>>(
        &mut self,
        sys: &mut S,
        index: usize,
        report: &mut AdvanceReport,
    ) -> Result<(), SolverError> {
        self.derivative_valid = false;
        sys.observe(self.t, &self.y);
        sys.handle_event_at(self.t, &self.y, &self.q, index);
        report.events += 1;
        self.stats.events += 1;
        self.count_chattering()
    }

    fn count_chattering(&mut self) -> Result<(), SolverError> {
        if self.t - self.last_event_time < self.settings.zeno_interval {
            self.chattering_pairs += 1;
            if self.chattering_pairs >= self.settings.zeno_limit {
                return Err(SolverError::Zeno {
                    t: self.t,
                    events: self.chattering_pairs + 1,
                });
            }
        } else {
            self.chattering_pairs = 0;
        }
        self.last_event_time = self.t;
        Ok(())
    }
}
