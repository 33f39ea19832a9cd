//! The controller's current output (docs/actuator.md, "The controller's current output"): its
//! force command turned into control-current commands for a current-driven actuator
//! (`amb.actuator = currents` of the rotor FMUs), with the controller's own estimates of the
//! actuator's current gain k̂_i and negative stiffness k̂_s.
//!
//! The actuator's linearised law is f = k_i i + k_s s (s the displacement at the actuator,
//! k_s > 0 pulling the rotor further off). The command i_ref = (F_cmd − k̂_s s) / k̂_i gives
//! f = F_cmd where the estimates are right: the loop's static stiffness stays the controller's
//! kp, and the negative stiffness is compensated. (The specification writes + k̂_s s with s the
//! controller's error x0 − x; with x0 = 0 that is the same. The compensation uses the measured
//! position itself, because the negative stiffness acts on the offset from the magnets'
//! centre, not from the set point.)

use model_description::enumeration;

enumeration! {
    /// What the controller outputs: forces for the rotor's spring–damper AMB model (its
    /// external force inputs), or control currents for the current-driven actuator.
    pub enum OutputKind: "AmbController.Output", "What the controller commands" { Force = 1, "force", "Forces amb.Fx, amb.Fy (amb.ix, amb.iy are 0)"; Current = 2, "current", "Control currents amb.ix, amb.iy = (F - ksEstimate x) / kiEstimate (amb.Fx, amb.Fy are 0)"; }
}

/// The conversion of a force command into a current command.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurrentConversion {
    /// `amb.kiEstimate`: k̂_i (N/A).
    pub gain: f64,
    /// `amb.ksEstimate`: k̂_s (N/m).
    pub negative_stiffness: f64,
}

impl CurrentConversion {
    /// i_ref = (F − k̂_s x) / k̂_i (A) for the force command `force` (N) at the measured
    /// position `position` (m).
    pub fn current(&self, force: f64, position: f64) -> f64 {
        (force - self.negative_stiffness * position) / self.gain
    }

    /// k̂_i finite and positive, k̂_s finite and not negative.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.gain.is_finite() && self.gain > 0.0) {
            return Err(format!(
                "amb.kiEstimate = {} must be finite and positive",
                self.gain
            ));
        }
        if !(self.negative_stiffness.is_finite() && self.negative_stiffness >= 0.0) {
            return Err(format!(
                "amb.ksEstimate = {} must be finite and not negative",
                self.negative_stiffness
            ));
        }
        Ok(())
    }
}
