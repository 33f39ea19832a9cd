//! The drive's speed loop: PI on the spin speed with feed-forward of the commanded
//! acceleration, torque saturation with conditional-integration anti-windup. Plain Rust, no FMI.
//!
//! With the speed error e = Ω_cmd − Ω_meas and the command's slope Ω_cmd', the unsaturated
//! torque is
//!
//! ```text
//! u = kp e + ki I + Ip Ω_cmd',      I' = e
//! ```
//!
//! and the torque is u clipped to [−Tmax, Tmax]. Over a communication step the measurement is
//! held at its value at the step's start (as the position inputs are, see [`crate::pid`]) and
//! the command Ω_cmd(t) is the speed ramp, a known function of time, so the integrator is
//! advanced exactly: I(t + h) = I(t) + ∫ Ω_cmd dτ − Ω_meas h over [t, t + h]
//! ([`crate::SpeedRamp::error_integral`]). The integrator is held over the step when the torque
//! at the step's start is saturated and e has the sign that drives it further into saturation
//! (conditional integration, as the position loop's). The result does not depend on how a
//! step with held inputs is subdivided. One consequence of the held measurement: while the
//! command ramps at α, the integrator sees each step's mean error and settles where that is
//! zero, with the sampled speed α h / 2 ahead of the command (0.16 rad/s for the default ramp
//! at h = 1e-4 s).
//!
//! # Design
//! On the rotor's spin, I_p Ω' = T − T_load (I_p + m e² in torque mode: m e² = 2.9e-9 kg m² is
//! negligible beside I_p = 1e-3 kg m²). With the PI law the closed loop from the command to Ω
//! has the characteristic polynomial I_p s² + kp s + ki; for a natural frequency ω_s and
//! damping ζ, kp = 2 ζ ω_s I_p and ki = ω_s² I_p. The feed-forward Ip Ω_cmd' supplies the
//! torque a ramp needs, so the PI part only corrects the load and the model's error. See
//! [`crate::interface::defaults`] for the chosen values.

/// Gains and limit of the speed loop.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DriveGains {
    /// Proportional gain, N m s/rad.
    pub kp: f64,
    /// Integral gain, N m/rad.
    pub ki: f64,
    /// Torque saturation, N m (≥ 0).
    pub torque_limit: f64,
    /// Inertia of the feed-forward Ip Ω_cmd', kg m² (≥ 0; 0 switches the feed-forward off).
    pub inertia: f64,
}

impl DriveGains {
    /// `Err` names the first parameter that makes the law meaningless.
    pub fn validate(&self) -> Result<(), String> {
        let nonnegative = [
            ("drive.kp", self.kp),
            ("drive.ki", self.ki),
            ("drive.torqueMax", self.torque_limit),
            ("drive.Ip", self.inertia),
        ];
        for (name, value) in nonnegative {
            if value.is_nan() || value < 0.0 {
                return Err(format!("{name} = {value} must be >= 0"));
            }
        }
        Ok(())
    }
}

/// The state of the speed loop.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SpeedLoop {
    /// ∫ e dt, rad.
    pub integral: f64,
}

/// The drive torque and whether it was clipped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Torque {
    pub torque: f64,
    pub saturated: bool,
}

impl SpeedLoop {
    /// The unsaturated torque for the error `e` and the command's slope `slope`.
    pub fn unsaturated(&self, g: &DriveGains, e: f64, slope: f64) -> f64 {
        g.kp * e + g.ki * self.integral + g.inertia * slope
    }

    /// The torque for the error `e` and the command's slope `slope`, clipped to ±Tmax.
    pub fn command(&self, g: &DriveGains, e: f64, slope: f64) -> Torque {
        let u = self.unsaturated(g, e, slope);
        // max/min, not clamp: a getter may run before the limit is validated (pid.rs).
        let torque = u.max(-g.torque_limit).min(g.torque_limit);
        Torque {
            torque,
            saturated: torque != u,
        }
    }

    /// Advances the integrator over a step: `e` and `slope` are the error and the command's
    /// slope at the step's start (they decide the anti-windup), `error_integral` is ∫ e dt over
    /// the step.
    pub fn advance(&mut self, g: &DriveGains, e: f64, slope: f64, error_integral: f64) {
        let u = self.unsaturated(g, e, slope);
        let winding_up = u.abs() > g.torque_limit && e * u > 0.0;
        if !winding_up {
            self.integral += error_integral;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: DriveGains = DriveGains {
        kp: 0.04,
        ki: 0.4,
        torque_limit: 5.0,
        inertia: 1e-3,
    };

    #[test]
    fn torque_is_pi_plus_feed_forward() {
        let s = SpeedLoop { integral: 2.0 };
        // 0.04·10 + 0.4·2 + 1e-3·1000 = 0.4 + 0.8 + 1 = 2.2 N m, exact to round-off.
        let t = s.command(&G, 10.0, 1000.0);
        assert!((t.torque - 2.2).abs() < 1e-15, "{t:?}");
        assert!(!t.saturated);
    }

    #[test]
    fn saturation_clips_and_holds_the_integrator_only_while_winding_up() {
        let mut s = SpeedLoop::default();
        let e = 200.0; // kp e = 8 N m > Tmax
        assert_eq!(
            s.command(&G, e, 0.0),
            Torque {
                torque: 5.0,
                saturated: true
            }
        );
        assert_eq!(s.command(&G, -e, 0.0).torque, -5.0);
        s.advance(&G, e, 0.0, e * 1e-4);
        assert_eq!(s.integral, 0.0, "held while winding up");
        // Saturated by the feed-forward alone (1e-3 · 1e4 = 10 N m) while the rotor runs ahead
        // (e < 0): the integrator unwinds.
        s.advance(&G, -1.0, 1e4, -1e-4);
        assert_eq!(s.integral, -1e-4);
        // Inside the limits it integrates.
        s.advance(&G, 1.0, 0.0, 1e-4);
        assert_eq!(s.integral, 0.0);
    }

    #[test]
    fn invalid_gains_are_named() {
        assert!(G.validate().is_ok());
        let bad = DriveGains { ki: -1.0, ..G };
        assert_eq!(
            bad.validate().unwrap_err(),
            "drive.ki = -1 must be >= 0".to_string()
        );
        let bad = DriveGains {
            torque_limit: f64::NAN,
            ..G
        };
        assert!(bad
            .validate()
            .unwrap_err()
            .contains("drive.torqueMax = NaN"));
    }
}
