//! The two-plane rotor linearised about the centred, untilted axis with the AMBs only
//! (docs/two-planes.md section 4): M q'' + (C + Ω G) q' + K q = f for q = (x, y, β_x, β_y),
//! its modes at a spin Ω from the eigenvalues of the 8×8 first-order matrix, each classified
//! as cylindrical or conical and forward or backward, and the steady response to the
//! unbalance.
//!
//! Analysis only: nothing here is used by the right-hand side in [`crate::rotor`]; the test
//! `linear_matrices_are_the_jacobian_of_the_right_hand_side` ties the two together.

use nalgebra::{Complex, Matrix4, SMatrix, Schur, Vector4};

use crate::parameters::{ParameterError, Parameters};

/// The 8×8 real first-order matrix of (q, q').
pub type FirstOrder = SMatrix<f64, 8, 8>;
type C64 = Complex<f64>;

/// Index of x, y, β_x, β_y in q (the same order as in the state, [`crate::state`]).
const QX: usize = 0;
const QY: usize = 1;
const QBX: usize = 2;
const QBY: usize = 3;

/// Why a linear analysis failed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LinearError {
    /// The parameters are impossible.
    Parameter(ParameterError),
    /// Ω is not finite.
    InvalidSpeed(f64),
    /// The eigenvalue or linear solver did not converge (or the system is singular at this Ω).
    NoConvergence { omega: f64 },
}

impl std::fmt::Display for LinearError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LinearError::Parameter(e) => e.fmt(f),
            LinearError::InvalidSpeed(omega) => write!(f, "spin speed {omega} rad/s not finite"),
            LinearError::NoConvergence { omega } => write!(
                f,
                "linear analysis at {omega} rad/s: the eigenvalue or linear solver failed"
            ),
        }
    }
}

impl std::error::Error for LinearError {}

impl From<ParameterError> for LinearError {
    fn from(e: ParameterError) -> Self {
        LinearError::Parameter(e)
    }
}

/// The mode shape: which motion carries most of the mode's kinetic energy.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// Translation dominant: m |u|² > I_t |Φ|².
    Cylindrical,
    /// Tilt dominant.
    Conical,
}

/// The sense of the whirl, relative to a positive spin (from +x towards +y): for Ω > 0,
/// forward turns with the spin (for Ω < 0 the labels keep their fixed sense).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Whirl {
    /// u, Φ ∝ e^{+iωt}, ω > 0.
    Forward,
    /// u, Φ ∝ e^{−iωt}.
    Backward,
}

/// One mode at a given Ω.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mode {
    /// The (damped) natural frequency Im λ > 0 (rad/s).
    pub frequency: f64,
    /// −Re λ (1/s): positive for a decaying mode.
    pub decay_rate: f64,
    pub shape: Shape,
    pub whirl: Whirl,
    /// The tilt's share of the mode's kinetic energy, I_t |Φ|² / (m |u|² + I_t |Φ|²), in [0, 1].
    pub tilt_share: f64,
    /// The forward-whirling share of the mode's kinetic energy, in [0, 1].
    pub forward_share: f64,
}

/// The steady response to the unbalance at constant Ω as complex amplitudes relative to the
/// unbalance phase e^{iθ}: u(t) = a e^{iθ} + b e^{−iθ} and likewise Φ(t) (u = x + i y at the
/// mass centre's plane, Φ = β_y − i β_x).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SteadyWhirl {
    /// (forward a, backward b) of u (m).
    pub translation: [C64; 2],
    /// (forward a, backward b) of Φ (rad).
    pub tilt: [C64; 2],
}

/// M q'' + (C + Ω G) q' + K q = f about the centred axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearSystem {
    /// diag(m, m, I_t, I_t).
    pub mass: Matrix4<f64>,
    /// The gyroscopic matrix per unit spin: Ω G with G[β_x][β_y] = I_p, G[β_y][β_x] = −I_p.
    pub gyroscopic: Matrix4<f64>,
    /// Σ_j d_j S_jᵀ S_j over the active AMBs, S_j the station map q ↦ u(z_j).
    pub damping: Matrix4<f64>,
    /// Σ_j k_j S_jᵀ S_j over the active AMBs.
    pub stiffness: Matrix4<f64>,
    /// The kinetic-energy weights (m, m, I_t, I_t) of the classification.
    weights: Vector4<f64>,
    /// The unbalance data: m e, (I_t − I_p) χ, φ_χ.
    static_unbalance: f64,
    couple_unbalance: f64,
    couple_phase: f64,
}

/// The station map S(z): u(z) = S q = (x + z β_y, y − z β_x). Its transpose maps a station
/// force onto the generalised forces (F_x, F_y, −z F_y, z F_x).
fn station_map(z: f64) -> SMatrix<f64, 2, 4> {
    SMatrix::<f64, 2, 4>::new(1.0, 0.0, 0.0, z, 0.0, 1.0, -z, 0.0)
}

/// The 90° rotation about the spin axis acting on q: (x, y) ↦ (−y, x), (β_x, β_y) ↦ (−β_y,
/// β_x). Its eigenvalue +i belongs to forward whirl, −i to backward.
fn quarter_turn() -> Matrix4<C64> {
    let mut r = Matrix4::<C64>::zeros();
    let one = C64::new(1.0, 0.0);
    r[(QX, QY)] = -one;
    r[(QY, QX)] = one;
    r[(QBX, QBY)] = -one;
    r[(QBY, QBX)] = one;
    r
}

impl LinearSystem {
    /// The linearisation of docs/two-planes.md section 4 for valid parameters.
    pub fn about_centred_axis(p: &Parameters) -> Result<Self, ParameterError> {
        p.validate()?;
        let weights = Vector4::new(p.mass, p.mass, p.transverse_inertia, p.transverse_inertia);
        let mut gyroscopic = Matrix4::zeros();
        gyroscopic[(QBX, QBY)] = p.polar_inertia;
        gyroscopic[(QBY, QBX)] = -p.polar_inertia;
        let (mut damping, mut stiffness) = (Matrix4::zeros(), Matrix4::zeros());
        for amb in p.active_ambs() {
            let s = station_map(amb.z);
            let sts = s.transpose() * s;
            stiffness += amb.stiffness * sts;
            damping += amb.damping * sts;
        }
        Ok(LinearSystem {
            mass: Matrix4::from_diagonal(&weights),
            gyroscopic,
            damping,
            stiffness,
            weights,
            static_unbalance: p.mass * p.eccentricity,
            couple_unbalance: (p.transverse_inertia - p.polar_inertia) * p.couple_angle,
            couple_phase: p.couple_phase,
        })
    }

    /// The first-order matrix A of (q, q')' = A (q, q') at spin Ω:
    /// [[0, I], [−M⁻¹ K, −M⁻¹ (C + Ω G)]].
    pub fn first_order(&self, omega: f64) -> FirstOrder {
        // M is diagonal with positive entries (validated).
        let m_inv = Matrix4::from_diagonal(&self.weights.map(|w| 1.0 / w));
        let lower_left = -m_inv * self.stiffness;
        let lower_right = -m_inv * (self.damping + omega * self.gyroscopic);
        let mut a = FirstOrder::zeros();
        a.fixed_view_mut::<4, 4>(0, 4)
            .copy_from(&Matrix4::identity());
        a.fixed_view_mut::<4, 4>(4, 0).copy_from(&lower_left);
        a.fixed_view_mut::<4, 4>(4, 4).copy_from(&lower_right);
        a
    }

    /// The quadratic matrix D(λ) = λ² M + λ (C + Ω G) + K, singular at the eigenvalues; its
    /// null vectors are the displacement halves of the eigenvectors of [`Self::first_order`].
    pub fn dynamic_stiffness(&self, omega: f64, lambda: C64) -> Matrix4<C64> {
        let c = self.damping + omega * self.gyroscopic;
        self.mass.map(C64::from) * (lambda * lambda)
            + c.map(C64::from) * lambda
            + self.stiffness.map(C64::from)
    }

    /// The oscillating modes at spin Ω, in increasing frequency: one per eigenvalue of the
    /// first-order matrix with Im λ > 0 (four for an underdamped rotor on two active AMBs;
    /// overdamped or rigid-body motions have none). Equal eigenvalues (a forward and a backward
    /// mode of the same frequency, as at Ω = 0) are split into their forward and backward
    /// parts by the rotor's rotational symmetry.
    pub fn modes(&self, omega: f64) -> Result<Vec<Mode>, LinearError> {
        if !omega.is_finite() {
            return Err(LinearError::InvalidSpeed(omega));
        }
        let failed = LinearError::NoConvergence { omega };
        let a = self.first_order(omega);
        // Valid parameters can still overflow (k = 1e308): no NaN or infinity reaches Schur.
        if !a.iter().all(|v| v.is_finite()) {
            return Err(failed);
        }
        let schur = Schur::try_new(a, f64::EPSILON, 100_000).ok_or(failed)?;
        let eigenvalues = schur.complex_eigenvalues();
        let scale = eigenvalues.iter().map(|l| l.norm()).fold(0.0, f64::max);
        let mut oscillating: Vec<C64> = eigenvalues
            .iter()
            .copied()
            .filter(|l| l.im > 1e-9 * scale)
            .collect();
        oscillating.sort_by(|a, b| a.im.total_cmp(&b.im));
        let mut modes = Vec::with_capacity(oscillating.len());
        let mut i = 0;
        while i < oscillating.len() {
            // Eigenvalues equal to round-off form one cluster, an eigenspace of that dimension.
            let mut j = i + 1;
            while j < oscillating.len()
                && (oscillating[j] - oscillating[i]).norm() <= 1e-7 * oscillating[i].norm()
            {
                j += 1;
            }
            let cluster = &oscillating[i..j];
            let lambda = cluster.iter().sum::<C64>() / cluster.len() as f64;
            for q in self.mode_vectors(omega, lambda, cluster.len())? {
                modes.push(self.classify(lambda, &q));
            }
            i = j;
        }
        Ok(modes)
    }

    /// `count` independent displacement vectors of the modes at eigenvalue λ: the null vectors
    /// of D(λ) (the right singular vectors of its `count` smallest singular values), each
    /// purely forward or backward where the eigenspace holds both senses.
    fn mode_vectors(
        &self,
        omega: f64,
        lambda: C64,
        count: usize,
    ) -> Result<Vec<Vector4<C64>>, LinearError> {
        let failed = LinearError::NoConvergence { omega };
        let svd = self
            .dynamic_stiffness(omega, lambda)
            .try_svd(false, true, f64::EPSILON, 100_000)
            .ok_or(failed)?;
        let v_t = svd.v_t.ok_or(failed)?;
        // The null space is spanned by the rows of Vᴴ (conjugated) of the smallest singular
        // values: order them largest first (try_svd does; not relied upon here).
        let mut order: Vec<usize> = (0..4).collect();
        order.sort_by(|&a, &b| svd.singular_values[b].total_cmp(&svd.singular_values[a]));
        let null: Vec<Vector4<C64>> = order[4 - count.min(4)..]
            .iter()
            .map(|&r| v_t.row(r).transpose().map(|c| c.conj()))
            .collect();
        if null.len() == 1 {
            return Ok(null);
        }
        // The eigenspace is invariant under the quarter turn R; its forward and backward parts
        // are the images of the projections (I ∓ i R)/2.
        let r = quarter_turn();
        let half_i = C64::new(0.0, 0.5);
        let half = C64::new(0.5, 0.0);
        let forward = |v: &Vector4<C64>| v * half - (r * v) * half_i;
        let backward = |v: &Vector4<C64>| v * half + (r * v) * half_i;
        let mut split = independent(null.iter().map(forward));
        split.extend(independent(null.iter().map(backward)));
        if split.len() == null.len() {
            Ok(split)
        } else {
            // Not rotationally symmetric (cannot happen with isotropic stations): keep the
            // null vectors as they are.
            Ok(null)
        }
    }

    /// The class of the mode with eigenvalue λ and displacement vector q.
    fn classify(&self, lambda: C64, q: &Vector4<C64>) -> Mode {
        let w = &self.weights;
        let i = C64::new(0.0, 1.0);
        // Forward and backward amplitudes of u = x + i y and Φ = β_y − i β_x for the real
        // motion Re(q e^{λt}).
        let u_forward = q[QX] + i * q[QY];
        let u_backward = q[QX] - i * q[QY];
        let phi_forward = q[QBY] - i * q[QBX];
        let phi_backward = q[QBY] + i * q[QBX];
        let forward = w[QX] * u_forward.norm_sqr() + w[QBX] * phi_forward.norm_sqr();
        let backward = w[QX] * u_backward.norm_sqr() + w[QBX] * phi_backward.norm_sqr();
        let translation = w[QX] * (q[QX].norm_sqr() + q[QY].norm_sqr());
        let tilt = w[QBX] * (q[QBX].norm_sqr() + q[QBY].norm_sqr());
        let tilt_share = tilt / (translation + tilt);
        let forward_share = forward / (forward + backward);
        Mode {
            frequency: lambda.im,
            decay_rate: -lambda.re,
            shape: if tilt_share > 0.5 {
                Shape::Conical
            } else {
                Shape::Cylindrical
            },
            whirl: if forward_share > 0.5 {
                Whirl::Forward
            } else {
                Whirl::Backward
            },
            tilt_share,
            forward_share,
        }
    }

    /// The steady response to the static unbalance m e and the couple unbalance (I_t − I_p) χ
    /// at constant Ω: Z(Ω) Q = F with Z = K − Ω² M + iΩ (C + Ω G) and the unbalance's
    /// complex generalised forces F = (m e Ω², −i m e Ω², i A, A), A = (I_t − I_p) χ Ω²
    /// e^{iφ_χ} (the real forcing Re(F e^{iθ})).
    pub fn unbalance_response(&self, omega: f64) -> Result<SteadyWhirl, LinearError> {
        if !omega.is_finite() {
            return Err(LinearError::InvalidSpeed(omega));
        }
        let i = C64::new(0.0, 1.0);
        let elastic = self.stiffness - self.mass * (omega * omega);
        let viscous = (self.damping + omega * self.gyroscopic) * omega;
        let z = elastic.zip_map(&viscous, C64::new);
        let f_static = C64::from(self.static_unbalance * omega * omega);
        let f_couple =
            self.couple_unbalance * omega * omega * C64::from_polar(1.0, self.couple_phase);
        let f = Vector4::new(f_static, -i * f_static, i * f_couple, f_couple);
        let q = z
            .lu()
            .solve(&f)
            .filter(|q| q.iter().all(|c| c.re.is_finite() && c.im.is_finite()))
            .ok_or(LinearError::NoConvergence { omega })?;
        let half = 0.5;
        Ok(SteadyWhirl {
            translation: [
                (q[QX] + i * q[QY]) * half,
                (q[QX].conj() + i * q[QY].conj()) * half,
            ],
            tilt: [
                (q[QBY] - i * q[QBX]) * half,
                (q[QBY].conj() - i * q[QBX].conj()) * half,
            ],
        })
    }
}

/// The levitated start of `rotor.startLevitated` (docs/two-planes.md section 9): the steady
/// orbit of the linear system on the active AMBs at constant Ω and unbalance phase θ, the
/// static sag under gravity (K q = (0, −m g, 0, 0)) plus the unbalance response
/// [`LinearSystem::unbalance_response`] evaluated at θ, as the state vector of [`crate::state`]
/// (its θ entry is `theta`).
pub fn levitated_start(
    p: &Parameters,
    omega: f64,
    theta: f64,
) -> Result<crate::state::State, LinearError> {
    use crate::state;
    let linear = LinearSystem::about_centred_axis(p)?;
    let whirl = linear.unbalance_response(omega)?;
    let sag = linear
        .stiffness
        .lu()
        .solve(&Vector4::new(0.0, -p.mass * p.gravity, 0.0, 0.0))
        .filter(|q| q.iter().all(|x| x.is_finite()))
        .ok_or(LinearError::NoConvergence { omega })?;
    let i = C64::new(0.0, 1.0);
    let turn = C64::from_polar(1.0, theta);
    // u = a e^{iθ} + b e^{−iθ}, u' = iΩ (a e^{iθ} − b e^{−iθ}); likewise Φ.
    let at = |[a, b]: [C64; 2]| {
        (
            a * turn + b * turn.conj(),
            i * omega * (a * turn - b * turn.conj()),
        )
    };
    let (u, du) = at(whirl.translation);
    let (phi, dphi) = at(whirl.tilt);
    let mut y = [0.0; state::N];
    y[state::X] = sag[QX] + u.re;
    y[state::Y] = sag[QY] + u.im;
    y[state::VX] = du.re;
    y[state::VY] = du.im;
    // Φ = β_y − i β_x.
    y[state::BETA_Y] = sag[QBY] + phi.re;
    y[state::BETA_X] = sag[QBX] - phi.im;
    y[state::W_Y] = dphi.re;
    y[state::W_X] = -dphi.im;
    y[state::THETA] = theta;
    Ok(y)
}

/// The linearly independent vectors among `vectors` (modified Gram–Schmidt; a vector whose
/// remainder is below 1e-6 of the largest input counts as dependent), normalised.
fn independent(vectors: impl Iterator<Item = Vector4<C64>>) -> Vec<Vector4<C64>> {
    let mut vectors: Vec<Vector4<C64>> = vectors.collect();
    // The largest first, so that a vector that is nearly zero (all round-off) comes last.
    vectors.sort_by(|a, b| b.norm().total_cmp(&a.norm()));
    let largest = vectors.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let mut basis: Vec<Vector4<C64>> = Vec::new();
    for v in vectors {
        let mut rest = v;
        for b in &basis {
            rest -= b * b.dotc(&rest);
        }
        let norm = rest.norm();
        if norm > 1e-6 * largest {
            basis.push(rest / C64::from(norm));
        }
    }
    basis
}

#[cfg(test)]
mod tests;
