//! Contact between rotor and auxiliary-bearing race (docs/model.md section 2).

use nalgebra::Vector2;

use super::parameters::{BearingParameters, ContactLaw};

/// Relative geometry of rotor and race at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kinematics {
    /// p: rotor centre relative to the bearing centre (m).
    pub offset: Vector2<f64>,
    /// r = |p| (m).
    pub radius: f64,
    /// 1/r (1/m); 0 where the rotor is centred (r² below the normal range of f64, |p| <
    /// 1.5e-154 m), so that every quantity divided by r is 0 there, like n and t.
    pub inverse_radius: f64,
    /// n = p / r (zero where the rotor is centred, see `inverse_radius`).
    pub normal: Vector2<f64>,
    /// t = (-n_y, n_x).
    pub tangent: Vector2<f64>,
    /// δ = r - c (m); contact while δ > 0.
    pub penetration: f64,
    /// v_rel = rotor velocity - bearing velocity (m/s).
    pub relative_velocity: Vector2<f64>,
    /// δ' = v_rel · n (m/s).
    pub penetration_rate: f64,
    /// v_t = v_rel · t (m/s).
    pub tangential_velocity: f64,
}

impl Kinematics {
    /// `offset` = (x - xs - xb, y - ys - yb), `relative_velocity` = (vx - vxb, vy - vyb).
    pub fn new(offset: Vector2<f64>, relative_velocity: Vector2<f64>, clearance: f64) -> Self {
        let radius_squared = offset.norm_squared();
        let radius = radius_squared.sqrt();
        let centred = radius_squared < f64::MIN_POSITIVE;
        // n = p / r by a division, exact where p lies on an axis (docs/model.md section 7 row
        // 11). (δ' and v_t from p (1/r²) r instead, with the division beside the square root,
        // shorten the chain to N but cost one division more per evaluation: slower.)
        // Where the rotor is centred n, t and 1/r are 0: p is masked to 0 and the divisor kept
        // positive, so that the division needs no branch around it (a branch split it into
        // one division per component).
        let off_centre = if centred { 0.0 } else { 1.0 };
        let divisor = radius.max(f64::MIN_POSITIVE);
        let normal = (off_centre * offset) / divisor;
        let tangent = Vector2::new(-normal.y, normal.x);
        Kinematics {
            offset,
            radius,
            // For δ'', v_t' and the whirl (event functions, outputs, f*): the right-hand side
            // of a slipping contact does not compute it.
            inverse_radius: off_centre / divisor,
            normal,
            tangent,
            penetration: radius - clearance,
            relative_velocity,
            penetration_rate: relative_velocity.dot(&normal),
            tangential_velocity: relative_velocity.dot(&tangent),
        }
    }

    /// Whirl speed ψ' = (p × v_rel) / r² (rad/s), 0 at the centre.
    pub fn whirl_speed(&self) -> f64 {
        self.offset.perp(&self.relative_velocity) * self.inverse_radius * self.inverse_radius
    }

    /// ψ'' from the relative acceleration: d/dt (p × v_rel) / r² = (p × a_rel) / r² - 2 ψ' δ' / r
    /// (p × v_rel has the rate p × a_rel, r² the rate 2 r δ'), 0 at the centre.
    pub fn whirl_acceleration(&self, relative_acceleration: Vector2<f64>) -> f64 {
        let inverse = self.inverse_radius;
        (self.offset.perp(&relative_acceleration) * inverse
            - 2.0 * self.whirl_speed() * self.penetration_rate)
            * inverse
    }

    /// v_t' = a_rel · t - v_t δ' / r (t turns at the rate v_t / r), 0 at the centre.
    pub fn tangential_acceleration(&self, relative_acceleration: Vector2<f64>) -> f64 {
        relative_acceleration.dot(&self.tangent)
            - self.tangential_velocity * self.penetration_rate * self.inverse_radius
    }

    /// δ'' from the relative acceleration: a_rel · n + v_t² / r.
    pub fn penetration_acceleration(&self, relative_acceleration: Vector2<f64>) -> f64 {
        relative_acceleration.dot(&self.normal)
            + self.tangential_velocity * self.tangential_velocity * self.inverse_radius
    }
}

/// The contact force and what it dissipates, for one state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactForce {
    /// Normal force magnitude N (N).
    pub normal: f64,
    /// Elastic part of the normal force (kc δ or kH δ^1.5) (N).
    pub elastic: f64,
    /// Friction force along t (N): -μ N sat(v_s / v_ε).
    pub friction: f64,
    /// F_c = -N n + friction t, acting on the rotor (N). The bearing gets -F_c.
    pub force: Vector2<f64>,
    /// v_s = v_t + R Ω (m/s).
    pub slip_velocity: f64,
    /// Power dissipated as heat by friction, μ N sat(v_s/v_ε) v_s ≥ 0 (W).
    pub friction_heat_rate: f64,
    /// Power of the friction force on the relative translation, friction · v_t (W).
    pub friction_work_rate: f64,
    /// Power dissipated by contact damping, (N - N_elastic) δ' ≥ 0 (W).
    pub damping_rate: f64,
}

/// Which tangential law acts, with what the contact mode supplies (docs/model.md 8.2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Tangential {
    /// -μ N clamp(v_s / v_ε, -1, 1).
    Regularised,
    /// Stick–slip law, slipping: -μ N in the direction of the mode (`backward`: v_s < 0).
    Slipping { backward: bool },
    /// Stick–slip law, sticking: the force f* that holds v_s' = 0 (along t, on the rotor) and
    /// its time derivative.
    Sticking { force: f64, rate: f64 },
}

/// The race's surface at the contact: R_r ω_r (m/s) and its rate R_r ω_r' (m/s²); zero for
/// a fixed race.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RaceSurface {
    pub speed: f64,
    pub acceleration: f64,
}

/// The rotor's spin at the contact: Ω (rad/s) and Ω' (rad/s²).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Drive {
    pub speed: f64,
    pub acceleration: f64,
}

/// The whirl ratio ψ'/Ω below which a touching rotor counts as whirling backward
/// (docs/model.md section 5). Not 0: a rotor resting or rolling on the race without whirling has
/// ψ' of rounding size, or a slow pendulum swing (|ψ'/Ω| ~ 2e-3 after the race of row 18 sticks),
/// whose sign changes are no backward whirl, and each would be an event.
/// Backward whirl proper runs at |ψ'/Ω| of order 0.1 to 30.
pub const BACKWARD_WHIRL_RATIO: f64 = -0.01;

/// The whirl ratio ψ'/Ω; 0 without spin, and 0 where Ω is so small (a denormal) that the ratio
/// overflows.
pub fn whirl_ratio(whirl_speed: f64, spin: f64) -> f64 {
    Some(whirl_speed / spin)
        .filter(|r| spin != 0.0 && r.is_finite())
        .unwrap_or(0.0)
}

/// The rate of [`whirl_ratio`] `ratio`: ψ''/Ω - ψ' Ω'/Ω², 0 where the ratio is 0 or the rate
/// is not finite.
pub fn whirl_ratio_rate(
    ratio: f64,
    whirl_speed: f64,
    whirl_acceleration: f64,
    spin: f64,
    spin_acceleration: f64,
) -> f64 {
    if ratio == 0.0 {
        return 0.0;
    }
    let rate = whirl_acceleration / spin - whirl_speed * spin_acceleration / (spin * spin);
    if rate.is_finite() {
        rate
    } else {
        0.0
    }
}

/// One bearing's whirl event function and its rate (whirl.backward, docs/model.md section 5):
/// in contact, the whirl ratio ψ'/Ω less [`BACKWARD_WHIRL_RATIO`] signed by the mode's whirl
/// direction (negated while `backward`), with the rate of [`whirl_ratio_rate`] from the
/// relative acceleration of rotor and bearing and Ω'; (1, 0), never a zero, otherwise.
pub fn whirl_event(
    in_contact: bool,
    backward: bool,
    kin: &Kinematics,
    relative_acceleration: Vector2<f64>,
    spin: f64,
    spin_acceleration: f64,
) -> (f64, f64) {
    if !in_contact {
        return (1.0, 0.0);
    }
    let d = if backward { -1.0 } else { 1.0 };
    let speed = kin.whirl_speed();
    let ratio = whirl_ratio(speed, spin);
    let rate = whirl_ratio_rate(
        ratio,
        speed,
        kin.whirl_acceleration(relative_acceleration),
        spin,
        spin_acceleration,
    );
    (d * (ratio - BACKWARD_WHIRL_RATIO), d * rate)
}

/// The Hunt–Crossley damping factor 1 + 3/2 α δ'; N is clamped to 0 where it is negative.
pub fn hunt_crossley_factor(params: &BearingParameters, penetration_rate: f64) -> f64 {
    1.0 + 1.5 * params.hunt_crossley_alpha * penetration_rate
}

impl BearingParameters {
    /// Whether a contact at `kin` starts (or is) with its normal force clamped at 0: the
    /// Hertz law with a negative Hunt–Crossley factor (docs/model.md section 2).
    pub fn damping_clamped_at(&self, kin: &Kinematics) -> bool {
        self.contact_law == ContactLaw::Hertz
            && hunt_crossley_factor(self, kin.penetration_rate) < 0.0
    }
}

/// One bearing's gap event function and its rate (docs/model.md section 2): δ = r - c signed by
/// the mode, +δ in contact and -δ out of it, so that it is ≥ 0 while the mode holds and its
/// zero is the onset or the loss.
pub fn gap_event(in_contact: bool, kin: &Kinematics) -> (f64, f64) {
    let sign = if in_contact { 1.0 } else { -1.0 };
    (sign * kin.penetration, sign * kin.penetration_rate)
}

/// One bearing's Hunt–Crossley clamp event function and its rate: in contact under the Hertz
/// law, the factor 1 + 3/2 α δ' signed by the mode (negated while `clamped`), with the rate
/// 3/2 α δ'' from the relative acceleration of rotor and bearing; (1, 0), never a zero,
/// otherwise.
pub fn damping_event(
    params: &BearingParameters,
    in_contact: bool,
    clamped: bool,
    kin: &Kinematics,
    relative_acceleration: Vector2<f64>,
) -> (f64, f64) {
    if in_contact && params.contact_law == ContactLaw::Hertz {
        let sign = if clamped { -1.0 } else { 1.0 };
        let k = 1.5 * params.hunt_crossley_alpha;
        (
            sign * hunt_crossley_factor(params, kin.penetration_rate),
            sign * k * kin.penetration_acceleration(relative_acceleration),
        )
    } else {
        (1.0, 0.0)
    }
}

/// Contact force with the contact mode given: `clamped` means the Hunt–Crossley factor is
/// negative, so N = 0. Outside the contact (δ < 0 inside a trial step that has not yet been
/// cut back to the event) the law is continued smoothly (odd in δ), so that the integrator
/// sees one smooth right-hand side per mode and the event is located on it.
pub fn contact_force(
    params: &BearingParameters,
    kin: &Kinematics,
    drive_speed: f64,
    race: RaceSurface,
    clamped: bool,
    law: Tangential,
) -> ContactForce {
    let delta = kin.penetration;
    let (elastic, normal) = match params.contact_law {
        ContactLaw::PiecewiseLinear => {
            let n = params.linear_stiffness * delta;
            (n, n)
        }
        ContactLaw::Hertz => {
            // kH δ^{3/2} = (kH δ) √|δ|, and N = (kH δ (1 + 3/2 α δ')) √|δ|: the factors before
            // the root are ready when it is, so N is one product after it.
            let root = delta.abs().sqrt();
            let stiffness = params.hertz_stiffness * delta;
            let damped = if clamped {
                0.0
            } else {
                stiffness * hunt_crossley_factor(params, kin.penetration_rate) * root
            };
            (stiffness * root, damped)
        }
    };
    let slip_velocity = slip_velocity(params, kin, drive_speed, race);
    let mu = params.friction_coefficient;
    // A sliding friction is φ N with φ known before N, so F_c = N (φ t - n) is one product
    // after N.
    let sliding = |coefficient: f64| {
        let friction = coefficient * normal;
        let force = normal * (coefficient * kin.tangent - kin.normal);
        (friction, force, -friction * slip_velocity)
    };
    let (friction, force, friction_heat_rate) = match law {
        Tangential::Regularised => {
            sliding(-mu * (slip_velocity / params.slip_regularisation).clamp(-1.0, 1.0))
        }
        Tangential::Slipping { backward } => sliding(if backward { mu } else { -mu }),
        // Sticking: v_s = 0, no heat (exactly).
        Tangential::Sticking { force, .. } => {
            (force, force * kin.tangent - normal * kin.normal, 0.0)
        }
    };
    ContactForce {
        normal,
        elastic,
        friction,
        force,
        slip_velocity,
        friction_heat_rate,
        friction_work_rate: friction * (kin.tangential_velocity - race.speed),
        damping_rate: (normal - elastic) * kin.penetration_rate,
    }
}

/// v_s = v_t + R Ω - R_r ω_r (m/s).
pub fn slip_velocity(
    params: &BearingParameters,
    kin: &Kinematics,
    drive_speed: f64,
    race: RaceSurface,
) -> f64 {
    kin.tangential_velocity + params.contact_radius * drive_speed - race.speed
}

/// v_s' = v_t' + R Ω' - R_r ω_r' (m/s²), for the relative acceleration of rotor and bearing.
pub fn slip_acceleration(
    params: &BearingParameters,
    kin: &Kinematics,
    relative_acceleration: Vector2<f64>,
    drive_acceleration: f64,
    race: RaceSurface,
) -> f64 {
    kin.tangential_acceleration(relative_acceleration) + params.contact_radius * drive_acceleration
        - race.acceleration
}

/// Time derivatives of the contact force along the motion, in a fixed contact mode.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactForceRate {
    /// N' (N/s).
    pub normal: f64,
    /// Rate of the friction force along t (N/s).
    pub friction: f64,
    /// F_c' (N/s).
    pub force: Vector2<f64>,
}

/// The time derivative of [`contact_force`] (same mode `clamped`) for a relative
/// acceleration `relative_acceleration` and the drive's Ω and Ω', by the chain rule:
/// N' = kc δ' (linear), N' = 3/2 kH √|δ| δ' (1 + 3/2 α δ') + kH δ√|δ| 3/2 α δ'' (Hertz, 0 while
/// clamped); the friction -μ N sat(v_s/v_ε) has the rate -μ (N' sat + N sat'), sat' = v_s'/v_ε
/// inside the ramp and 0 outside it (one-sided on its kinks); n and t turn at the rate v_t/r:
/// n' = (v_t/r) t, t' = -(v_t/r) n.
pub fn contact_force_rate(
    params: &BearingParameters,
    kin: &Kinematics,
    relative_acceleration: Vector2<f64>,
    drive: Drive,
    race: RaceSurface,
    clamped: bool,
    law: Tangential,
) -> ContactForceRate {
    let f = contact_force(params, kin, drive.speed, race, clamped, law);
    let normal = normal_force_rate(params, kin, relative_acceleration, clamped);
    let slip = f.slip_velocity / params.slip_regularisation;
    let slip_rate = slip_acceleration(params, kin, relative_acceleration, drive.acceleration, race);
    let sat = slip.clamp(-1.0, 1.0);
    let sat_rate = if slip.abs() < 1.0 {
        slip_rate / params.slip_regularisation
    } else {
        0.0
    };
    let friction = match law {
        Tangential::Regularised => {
            -params.friction_coefficient * (normal * sat + f.normal * sat_rate)
        }
        Tangential::Slipping { backward } => {
            let d = if backward { -1.0 } else { 1.0 };
            -params.friction_coefficient * normal * d
        }
        Tangential::Sticking { rate, .. } => rate,
    };
    let turn = kin.tangential_velocity * kin.inverse_radius;
    let force = -normal * kin.normal - f.normal * turn * kin.tangent + friction * kin.tangent
        - f.friction * turn * kin.normal;
    ContactForceRate {
        normal,
        friction,
        force,
    }
}

/// dN/dt of the normal-force law (in contact, `clamped` as in [`contact_force`]), from the
/// relative acceleration of the rotor and the race: kc δ' (linear), or the derivative of
/// kH δ^{3/2} (1 + 3/2 α δ') (Hertz; docs/model.md section 2, "Normal force").
pub fn normal_force_rate(
    params: &BearingParameters,
    kin: &Kinematics,
    relative_acceleration: Vector2<f64>,
    clamped: bool,
) -> f64 {
    let delta = kin.penetration;
    let delta_rate = kin.penetration_rate;
    match params.contact_law {
        ContactLaw::PiecewiseLinear => params.linear_stiffness * delta_rate,
        ContactLaw::Hertz if clamped => 0.0,
        ContactLaw::Hertz => {
            let root = delta.abs().sqrt();
            let elastic = params.hertz_stiffness * delta * root;
            let elastic_rate = 1.5 * params.hertz_stiffness * root * delta_rate;
            let delta_acceleration = kin.penetration_acceleration(relative_acceleration);
            elastic_rate * hunt_crossley_factor(params, delta_rate)
                + elastic * 1.5 * params.hunt_crossley_alpha * delta_acceleration
        }
    }
}

/// The time step of the one-sided differences that give the rates of a sticking contact's f*
/// and of its stick margin (s).
pub const RATE_STEP: f64 = 1e-8;

/// `g` a short time [`RATE_STEP`] further along the motion `dydt` from (t, y), for a state of
/// any length (the planar model's and the two-plane rotor's).
pub fn along_motion<const N: usize>(
    t: f64,
    y: &[f64; N],
    dydt: &[f64; N],
    g: impl Fn(f64, &[f64; N]) -> f64,
) -> f64 {
    let mut ahead = *y;
    for (a, d) in ahead.iter_mut().zip(dydt) {
        *a += RATE_STEP * d;
    }
    g(t + RATE_STEP, &ahead)
}

/// The compliant mount's spring–damper force on the bearing (N), −k2 x_b − d2 v_b, for its
/// displacement `displacement` from the misaligned seat and its velocity `velocity`
/// (docs/model.md section 2, "Mount").
#[inline(always)]
pub fn mount_force(
    params: &BearingParameters,
    displacement: Vector2<f64>,
    velocity: Vector2<f64>,
) -> Vector2<f64> {
    -params.mount_stiffness * displacement - params.mount_damping * velocity
}

/// The compliant bearing's acceleration (m/s²): the mount's force `mount` less the contact
/// force `contact` on the rotor (the bearing gets −F_c), over m_b, and gravity `gravity`.
#[inline(always)]
pub fn bearing_acceleration(
    params: &BearingParameters,
    mount: Vector2<f64>,
    contact: Vector2<f64>,
    gravity: Vector2<f64>,
) -> Vector2<f64> {
    (mount - contact) * (1.0 / params.bearing_mass) + gravity
}

/// The power dissipated by the mount's damper, d2 |v_b|² (W).
#[inline(always)]
pub fn mount_damping_rate(params: &BearingParameters, velocity: Vector2<f64>) -> f64 {
    params.mount_damping * velocity.norm_squared()
}

/// The compliant bearing's energy (J): ½ m_b |v_b|² + ½ k2 |x_b|² + m_b g y_b.
#[inline(always)]
pub fn mount_energy(
    params: &BearingParameters,
    displacement: Vector2<f64>,
    velocity: Vector2<f64>,
    gravity: f64,
) -> f64 {
    0.5 * params.bearing_mass * (velocity.x * velocity.x + velocity.y * velocity.y)
        + 0.5
            * params.mount_stiffness
            * (displacement.x * displacement.x + displacement.y * displacement.y)
        + params.bearing_mass * gravity * displacement.y
}

/// The rotating race (docs/model.md 8.1): ω_r' from J ω_r' = −R_r f − T_d(ω_r), with `friction`
/// the friction force along t on the rotor (the race gets −f), and the drag's power
/// T_d ω_r (W).
#[inline(always)]
pub fn race_acceleration(params: &BearingParameters, race_speed: f64, friction: f64) -> (f64, f64) {
    let drag = params.race_drag(race_speed);
    (
        (-params.race_radius() * friction - drag) / params.race_inertia,
        drag * race_speed,
    )
}

/// The race's kinetic energy ½ J ω_r² (J).
#[inline(always)]
pub fn race_energy(params: &BearingParameters, race_speed: f64) -> f64 {
    0.5 * params.race_inertia * race_speed * race_speed
}

/// Elastic energy stored in the contact at penetration δ > 0 (J): ½ kc δ² or 2/5 kH δ^{5/2}.
pub fn elastic_energy(params: &BearingParameters, penetration: f64) -> f64 {
    if penetration <= 0.0 {
        return 0.0;
    }
    match params.contact_law {
        ContactLaw::PiecewiseLinear => 0.5 * params.linear_stiffness * penetration * penetration,
        ContactLaw::Hertz => {
            0.4 * params.hertz_stiffness * penetration * penetration * penetration.sqrt()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Parameters;

    #[test]
    fn friction_opposes_slip_model_md_row_11() {
        // docs/model.md §7 row 11: at p = (c + δ, 0), v = 0, Ω > 0 the friction force is (0, -μN), exactly.
        let params = Parameters::default();
        let delta = 1e-5;
        let kin = Kinematics::new(
            Vector2::new(params.clearance + delta, 0.0),
            Vector2::zeros(),
            params.clearance,
        );
        let f = contact_force(
            &params,
            &kin,
            1000.0,
            RaceSurface::default(),
            false,
            Tangential::Regularised,
        );
        let n = params.hertz_stiffness * delta.powf(1.5);
        assert!((f.normal - n).abs() <= 1e-12 * n);
        assert_eq!(f.force.y, -params.friction_coefficient * f.normal);
        assert_eq!(f.force.x, -f.normal);
    }

    #[test]
    fn dissipation_rates_are_non_negative() {
        let params = Parameters::default();
        for &(vn, vt) in &[(0.05, 0.3), (-0.05, -0.3), (-0.3, 0.0), (0.2, -20.0)] {
            let kin = Kinematics::new(
                Vector2::new(0.0, params.clearance + 2e-5),
                Vector2::new(vt, vn),
                params.clearance,
            );
            let clamped = hunt_crossley_factor(&params, kin.penetration_rate) < 0.0;
            let f = contact_force(
                &params,
                &kin,
                857.0,
                RaceSurface::default(),
                clamped,
                Tangential::Regularised,
            );
            assert!(
                f.friction_heat_rate >= 0.0 && f.damping_rate >= 0.0,
                "{f:?}"
            );
            assert!(f.normal >= 0.0);
        }
    }
}
