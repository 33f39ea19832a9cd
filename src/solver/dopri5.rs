//! Dormand–Prince 5(4) with Hairer's step-size control (PI, as in DOPRI5): the step.
//!
//! `Integrator::step` has the shape of Hairer's DOPCOR: one loop of trial stages, error
//! estimate, new step size, then accept (return the step, whose 4th-order continuous extension
//! is built on demand) or reject (retry smaller). Where the step ends relative to the requested
//! time, and what happens at its end (outputs, events), is the driver's business (`driver`).

// Index loops over several arrays at once read like the formulas they implement.
#![allow(clippy::needless_range_loop)]

use super::driver::{Budget, Target, TrialSize};
use super::events::Dense;
use super::{HybridSystem, Integrator, SolverError};

// Butcher tableau of Dormand & Prince (1980).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// Difference of the 5th- and embedded 4th-order weights.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

// Step-size controller (Hairer & Wanner's DOPRI5 defaults).
const SAFETY: f64 = 0.9;
const BETA: f64 = 0.04;
const MAX_SHRINK: f64 = 0.2;
const MAX_GROWTH: f64 = 10.0;

/// A trial step and, once accepted, the step from the integration point `(t0, y0, q0)` (still
/// the integrator's own: an event may cut the step short) to `t1`, with all stages for its
/// continuous extension.
pub(super) struct Step<const N: usize, const Q: usize> {
    pub t0: f64,
    pub h: f64,
    /// `t0 + h`, or exactly the requested end time where the step was shortened to land there.
    pub t1: f64,
    pub y1: [f64; N],
    pub q1: [f64; Q],
    /// The stages; `k[6]` is the derivative at the end (first-same-as-last).
    pub k: [[f64; N]; 7],
    pub kq: [[f64; Q]; 7],
}

impl<const N: usize, const Q: usize> Step<N, Q> {
    /// Room for the steps of one call (zeros).
    pub fn new() -> Self {
        Step {
            t0: 0.0,
            h: 0.0,
            t1: 0.0,
            y1: [0.0; N],
            q1: [0.0; Q],
            k: [[0.0; N]; 7],
            kq: [[0.0; Q]; 7],
        }
    }

    /// The state's continuous extension over the step, from its start `y0`.
    pub fn dense(&self, y0: &[f64; N]) -> Dense<N> {
        Dense::new(self.t0, self.h, y0, &self.y1, &self.k)
    }
}

impl<const N: usize, const Q: usize, const M: usize> Integrator<N, Q, M> {
    /// Take one step from the integration point towards `target`, in the order of Hairer's
    /// DOPCOR: stages, error estimate, new step size (PI control), then accept or reject and
    /// retry. Every trial counts against `budget`. The accepted step is left in `step`; only
    /// the step size control and the work counters change: the caller moves the integration
    /// point along the step.
    pub(super) fn step<S: HybridSystem<N, Q, M>>(
        &mut self,
        sys: &S,
        target: Target,
        budget: &mut Budget,
        step: &mut Step<N, Q>,
    ) -> Result<(), SolverError> {
        if !self.derivative_valid {
            self.refresh_current_point(sys)?;
        }
        let h_max = self.settings.max_step;
        if self.h_next <= 0.0 {
            self.h_next = self.initial_step(sys, h_max);
        }
        let h_min = 1e-14 * self.t.abs().max(1e-3);
        let (states, n) = sys.evolving_states().indices::<N>();
        let (quads, nq) = sys.evolving_quadratures().indices::<Q>();
        let (states, quads) = (&states[..n], &quads[..nq]);
        let mut last_rejected = false;
        loop {
            let TrialSize {
                h,
                reaches_end,
                lands_on_end,
            } = target.trial_size(self.t, self.h_next.min(h_max));
            if h < h_min && !reaches_end {
                return Err(SolverError::StepSizeTooSmall { t: self.t, h });
            }
            budget.spend(self.t)?;

            self.stages(sys, h, states, step);
            let err = self.error_norm(step, states, quads);
            // A NaN error rejects too (and shrinks the step into the valid region).
            let accepted = err <= 1.0;
            let h_new = self.new_step_size(h, err, accepted, last_rejected);

            if accepted {
                self.stats.accepted_steps += 1;
                if lands_on_end {
                    // A step shortened to land on t_end says nothing about the natural size.
                    self.h_next = h_new.max(self.h_next);
                    step.t1 = target.t_end;
                } else {
                    self.h_next = h_new;
                }
                return Ok(());
            }
            self.stats.rejected_steps += 1;
            self.h_next = h_new;
            if self.h_next < h_min {
                return Err(SolverError::StepSizeTooSmall {
                    t: self.t,
                    h: self.h_next,
                });
            }
            last_rejected = true;
        }
    }

    /// Fill `step` with the trial stages of a step of size `h` and its 5th-order end point
    /// (in place: a step is a kilobyte). Only the states `evolving` evolve in this system: the
    /// others keep their values.
    fn stages<S: HybridSystem<N, Q, M>>(
        &mut self,
        sys: &S,
        h: f64,
        evolving: &[usize],
        step: &mut Step<N, Q>,
    ) {
        let t = self.t;
        let y = self.y;
        step.t0 = t;
        step.h = h;
        step.t1 = t + h;
        let Step { y1, q1, k, kq, .. } = step;
        *k = [[0.0; N]; 7];
        *kq = [[0.0; Q]; 7];
        k[0] = self.dydt;
        kq[0] = self.dqdt;
        let mut ys = y;

        for &i in evolving {
            ys[i] = y[i] + h * A21 * k[0][i];
        }
        let (k1, kq1) = split(k, kq, 1);
        self.eval(sys, t + C2 * h, &ys, k1, kq1);
        for &i in evolving {
            ys[i] = y[i] + h * (A31 * k[0][i] + A32 * k[1][i]);
        }
        let (k2, kq2) = split(k, kq, 2);
        self.eval(sys, t + C3 * h, &ys, k2, kq2);
        for &i in evolving {
            ys[i] = y[i] + h * (A41 * k[0][i] + A42 * k[1][i] + A43 * k[2][i]);
        }
        let (k3, kq3) = split(k, kq, 3);
        self.eval(sys, t + C4 * h, &ys, k3, kq3);
        for &i in evolving {
            ys[i] = y[i] + h * (A51 * k[0][i] + A52 * k[1][i] + A53 * k[2][i] + A54 * k[3][i]);
        }
        let (k4, kq4) = split(k, kq, 4);
        self.eval(sys, t + C5 * h, &ys, k4, kq4);
        for &i in evolving {
            ys[i] = y[i]
                + h * (A61 * k[0][i]
                    + A62 * k[1][i]
                    + A63 * k[2][i]
                    + A64 * k[3][i]
                    + A65 * k[4][i]);
        }
        let (k5, kq5) = split(k, kq, 5);
        self.eval(sys, t + h, &ys, k5, kq5);
        *y1 = y;
        for &i in evolving {
            y1[i] = y[i]
                + h * (A71 * k[0][i]
                    + A73 * k[2][i]
                    + A74 * k[3][i]
                    + A75 * k[4][i]
                    + A76 * k[5][i]);
        }
        let (k6, kq6) = split(k, kq, 6);
        self.eval(sys, t + h, y1, k6, kq6);
        // The quadratures do not feed back: their end point needs only the stages.
        for j in 0..Q {
            q1[j] = self.q[j]
                + h * (A71 * kq[0][j]
                    + A73 * kq[2][j]
                    + A74 * kq[3][j]
                    + A75 * kq[4][j]
                    + A76 * kq[5][j]);
        }
    }

    /// The RMS norm of the embedded error estimate relative to the tolerance: the larger of
    /// the evolving states' and the error-controlled quadratures' (their integrands can vary
    /// faster than the state, e.g. a power at twice the whirl frequency), so as not to dilute
    /// the state's norm.
    fn error_norm(&self, step: &Step<N, Q>, states: &[usize], quads: &[usize]) -> f64 {
        let (h, k, kq) = (step.h, &step.k, &step.kq);
        let (n, nq) = (states.len(), quads.len());
        let mut sum = 0.0;
        for &i in states {
            let e = h
                * (E1 * k[0][i]
                    + E3 * k[2][i]
                    + E4 * k[3][i]
                    + E5 * k[4][i]
                    + E6 * k[5][i]
                    + E7 * k[6][i]);
            let sk = self.scale(i, self.y[i], step.y1[i]);
            sum += (e / sk) * (e / sk);
        }
        let mut sum_q = 0.0;
        for &j in quads {
            let e = h
                * (E1 * kq[0][j]
                    + E3 * kq[2][j]
                    + E4 * kq[3][j]
                    + E5 * kq[4][j]
                    + E6 * kq[5][j]
                    + E7 * kq[6][j]);
            let sk = self.settings.rtol
                * (self.quadrature_nominal[j] + self.q[j].abs().max(step.q1[j].abs()));
            sum_q += (e / sk) * (e / sk);
        }
        (sum / n as f64).sqrt().max(if nq > 0 {
            (sum_q / nq as f64).sqrt()
        } else {
            0.0
        })
    }

    /// The step size to try after a trial of size `h` with error norm `err`: after an accepted
    /// step Hairer's PI control (never growing right after a rejection), after a rejected one
    /// a shrink by the error alone.
    fn new_step_size(&mut self, h: f64, err: f64, accepted: bool, last_rejected: bool) -> f64 {
        if !accepted {
            let shrink = if err.is_finite() {
                (err.powf(0.2) / SAFETY).min(1.0 / MAX_SHRINK)
            } else {
                1.0 / MAX_SHRINK
            };
            return h / shrink;
        }
        let fac11 = approx_pow(err, 0.2 - BETA * 0.75);
        let fac = (fac11 / approx_pow(self.facold, BETA) / SAFETY)
            .clamp(1.0 / MAX_GROWTH, 1.0 / MAX_SHRINK);
        self.facold = err.max(1e-4);
        let h_new = h / fac;
        if last_rejected {
            h_new.min(h)
        } else {
            h_new
        }
    }

    fn eval<S: HybridSystem<N, Q, M>>(
        &mut self,
        sys: &S,
        t: f64,
        y: &[f64; N],
        dydt: &mut [f64; N],
        dqdt: &mut [f64; Q],
    ) {
        self.stats.rhs_evaluations += 1;
        sys.derivatives(t, y, dydt, dqdt);
    }

    pub(super) fn refresh_current_point<S: HybridSystem<N, Q, M>>(
        &mut self,
        sys: &S,
    ) -> Result<(), SolverError> {
        let (t, y) = (self.t, self.y);
        let (mut dydt, mut dqdt) = ([0.0; N], [0.0; Q]);
        self.eval(sys, t, &y, &mut dydt, &mut dqdt);
        if !dydt.iter().chain(dqdt.iter()).all(|v| v.is_finite()) {
            return Err(SolverError::NonFinite { t });
        }
        self.dydt = dydt;
        self.dqdt = dqdt;
        sys.event_functions(t, &y, &dydt, &mut self.s, &mut self.dsdt);
        self.derivative_valid = true;
        Ok(())
    }

    fn scale(&self, i: usize, a: f64, b: f64) -> f64 {
        self.settings.rtol * (self.nominal[i] + a.abs().max(b.abs()))
    }

    /// Hairer's starting step: a step whose Euler error would be about the tolerance, over
    /// the evolving states (the others have zero derivatives and keep their values).
    fn initial_step<S: HybridSystem<N, Q, M>>(&mut self, sys: &S, h_max: f64) -> f64 {
        let (states, n) = sys.evolving_states().indices::<N>();
        let states = &states[..n];
        let (mut dnf, mut dny) = (0.0, 0.0);
        for &i in states {
            let sk = self.scale(i, self.y[i], self.y[i]);
            dnf += (self.dydt[i] / sk).powi(2);
            dny += (self.y[i] / sk).powi(2);
        }
        let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
            1e-6
        } else {
            (dny / dnf).sqrt() * 0.01
        };
        h = h.min(h_max);
        let mut y1 = [0.0; N];
        for i in 0..N {
            y1[i] = self.y[i] + h * self.dydt[i];
        }
        let (mut f1, mut fq) = ([0.0; N], [0.0; Q]);
        let t = self.t;
        self.eval(sys, t + h, &y1, &mut f1, &mut fq);
        let mut der2: f64 = 0.0;
        for &i in states {
            let sk = self.scale(i, self.y[i], self.y[i]);
            der2 += ((f1[i] - self.dydt[i]) / sk).powi(2);
        }
        let der2 = der2.sqrt() / h;
        let der12 = der2.abs().max(dnf.sqrt());
        let h1 = if der12 <= 1e-15 || !der12.is_finite() {
            (h * 1e-3).max(1e-6)
        } else {
            (0.01 / der12).powf(0.2)
        };
        (100.0 * h).min(h1).min(h_max)
    }
}

/// x^p for the step-size controller, to about 1e-4 relative: a step size needs no more, and
/// two libm `powf` calls per step cost as much as a right-hand side. x > 0 is assumed; values
/// below 1e-300 are treated as 1e-300.
pub(super) fn approx_pow(x: f64, p: f64) -> f64 {
    let x = x.max(1e-300);
    // log2 x = exponent + log2(mantissa), mantissa in [1, 2), ln m = 2 atanh((m-1)/(m+1)).
    let bits = x.to_bits();
    let exponent = ((bits >> 52) & 0x7ff) as i64 - 1023;
    let mantissa = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    let s = (mantissa - 1.0) / (mantissa + 1.0);
    let s2 = s * s;
    let ln_m = 2.0 * s * (1.0 + s2 * (1.0 / 3.0 + s2 * (1.0 / 5.0 + s2 / 7.0)));
    let y = p * (exponent as f64 + ln_m * std::f64::consts::LOG2_E);
    // 2^y = 2^n e^{f ln 2}, f in [0, 1).
    // floor without a libm call: truncate, then step down for negative fractions.
    let y = y.clamp(-1000.0, 1000.0);
    let truncated = y as i64 as f64;
    let n = if truncated > y {
        truncated - 1.0
    } else {
        truncated
    };
    let f = (y - n) * std::f64::consts::LN_2;
    let e_f = 1.0
        + f * (1.0
            + f * (0.5 + f * (1.0 / 6.0 + f * (1.0 / 24.0 + f * (1.0 / 120.0 + f / 720.0)))));
    e_f * f64::from_bits(((n as i64 + 1023) as u64) << 52)
}

/// Mutable views of stage `j` of the state and quadrature stages.
fn split<'a, const N: usize, const Q: usize>(
    k: &'a mut [[f64; N]; 7],
    kq: &'a mut [[f64; Q]; 7],
    j: usize,
) -> (&'a mut [f64; N], &'a mut [f64; Q]) {
    (&mut k[j], &mut kq[j])
}
