//! The control law of one axis: PID with a first-order filtered derivative, force saturation
//! with conditional-integration anti-windup. Plain Rust, no FMI.
//!
//! With the error e = set point − measurement, the unsaturated command is
//!
//! ```text
//! u = kp e + ki I + kd (e − z) / Tf,      I' = e,      z' = (e − z) / Tf
//! ```
//!
//! i.e. the transfer function kp + ki/s + kd s/(Tf s + 1) from e to u, and the force is
//! u clipped to [−Fmax, Fmax]. Over a communication step of length h the measurement (so e) is
//! held at its value at the step's start, and the states are integrated exactly for that held
//! error:
//!
//! ```text
//! I(t + h) = I(t) + e h,      z(t + h) = e + (z(t) − e) exp(−h / Tf)
//! ```
//!
//! so the controller does not depend on how a step is subdivided. The integrator is held over
//! the step when the command at the step's start is saturated and e has the sign that drives it
//! further into saturation (conditional integration).

/// Gains and limits shared by both axes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Gains {
    /// Proportional gain, N/m.
    pub kp: f64,
    /// Derivative gain, N s/m.
    pub kd: f64,
    /// Integral gain, N/(m s).
    pub ki: f64,
    /// Derivative filter time constant, s (> 0).
    pub filter_time: f64,
    /// Force saturation, N (≥ 0).
    pub force_limit: f64,
}

impl Gains {
    /// `Err` names the first parameter that makes the law meaningless.
    pub fn validate(&self) -> Result<(), String> {
        let nonnegative = [
            ("kp", self.kp),
            ("kd", self.kd),
            ("ki", self.ki),
            ("Fmax", self.force_limit),
        ];
        for (name, value) in nonnegative {
            if value.is_nan() || value < 0.0 {
                return Err(format!("{name} = {value} must be >= 0"));
            }
        }
        if self.filter_time.is_nan() || self.filter_time <= 0.0 {
            return Err(format!(
                "Tf = {} must be > 0 (the derivative needs a filter)",
                self.filter_time
            ));
        }
        Ok(())
    }
}

/// The states of one axis' controller.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Axis {
    /// ∫ e dt, m s.
    pub integral: f64,
    /// State of the derivative filter (a low-passed copy of e), m.
    pub filter: f64,
}

/// The force of one axis and whether it was clipped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Command {
    pub force: f64,
    pub saturated: bool,
}

impl Axis {
    /// The states at rest on the error `e`: no integral, no derivative.
    pub fn at_rest(e: f64) -> Self {
        Axis {
            integral: 0.0,
            filter: e,
        }
    }

    /// The unsaturated command for the error `e`.
    pub fn unsaturated(&self, g: &Gains, e: f64) -> f64 {
        g.kp * e + g.ki * self.integral + g.kd * (e - self.filter) / g.filter_time
    }

    /// The force for the error `e`, clipped to ±Fmax.
    pub fn command(&self, g: &Gains, e: f64) -> Command {
        let u = self.unsaturated(g, e);
        // max/min, not clamp: before fmi2ExitInitializationMode validates Fmax >= 0 a getter
        // may see a negative one, and clamp would panic (found by fmi_harness::suite::fuzz).
        let force = u.max(-g.force_limit).min(g.force_limit);
        Command {
            force,
            saturated: force != u,
        }
    }

    /// Advances the states exactly over `h` with the error held at `e`.
    pub fn advance(&mut self, g: &Gains, e: f64, h: f64) {
        let u = self.unsaturated(g, e);
        let winding_up = u.abs() > g.force_limit && e * u > 0.0;
        if !winding_up {
            self.integral += e * h;
        }
        self.filter = e + (self.filter - e) * (-h / g.filter_time).exp();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: Gains = Gains {
        kp: 2.0e6,
        kd: 1.0e3,
        ki: 1.0e8,
        filter_time: 1.0e-4,
        force_limit: 1.0e3,
    };

    /// For a held error the integral grows by e h per step, exactly (up to round-off).
    #[test]
    fn integral_of_a_held_error_is_e_times_t() {
        let (e, h) = (1e-5, 1e-4);
        let mut axis = Axis::at_rest(e);
        for _ in 0..1000 {
            axis.advance(&G, e, h);
        }
        let expected = e * 1000.0 * h;
        assert!((axis.integral - expected).abs() <= 1e-12 * expected);
    }

    /// The filter is integrated exactly: one step of h equals two of h/2
    /// (z(t) = e + (z0 − e) exp(−t/Tf)), to round-off.
    #[test]
    fn derivative_filter_is_exact_for_any_subdivision() {
        let (e, h) = (2e-5, 3e-4);
        let mut one = Axis::at_rest(0.0);
        one.advance(&G, e, h);
        let mut two = Axis::at_rest(0.0);
        two.advance(&G, e, h / 2.0);
        two.advance(&G, e, h / 2.0);
        let expected = e * (1.0 - (-h / G.filter_time).exp());
        assert!((one.filter - expected).abs() < 1e-18);
        assert!((two.filter - expected).abs() < 1e-18);
        assert!((one.integral - two.integral).abs() < 1e-20);
    }

    /// A step in e gives the derivative kick kd e / Tf, decaying as exp(−t/Tf).
    #[test]
    fn step_response_is_kp_plus_derivative_kick() {
        let g = Gains {
            ki: 0.0,
            force_limit: f64::INFINITY,
            ..G
        };
        let e = 1e-6;
        let mut axis = Axis::at_rest(0.0);
        let kick = g.kd * e / g.filter_time;
        assert!((axis.command(&g, e).force - (g.kp * e + kick)).abs() < 1e-9);
        axis.advance(&g, e, g.filter_time);
        let expected = g.kp * e + kick * (-1.0f64).exp();
        assert!((axis.command(&g, e).force - expected).abs() < 1e-9);
    }

    #[test]
    fn saturation_clips_and_holds_the_integrator() {
        let e = 1e-3; // kp e = 2000 N > Fmax
        let mut axis = Axis::at_rest(e);
        let c = axis.command(&G, e);
        assert_eq!(c.force, G.force_limit);
        assert!(c.saturated);
        axis.advance(&G, e, 1e-4);
        assert_eq!(axis.integral, 0.0, "held while winding up");
        assert_eq!(axis.command(&G, -e).force, -G.force_limit);
        // Inside the limits it integrates.
        axis.advance(&G, 1e-5, 1e-4);
        assert!(axis.integral > 0.0);
    }

    #[test]
    fn invalid_gains_are_named() {
        let bad = Gains {
            filter_time: 0.0,
            ..G
        };
        assert!(bad.validate().unwrap_err().contains("Tf"));
        let bad = Gains { kd: -1.0, ..G };
        assert!(bad.validate().unwrap_err().contains("kd = -1"));
        assert!(G.validate().is_ok());
    }
}
