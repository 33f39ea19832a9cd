//! Lyapunov exponents of the nonsmooth rotor from its variational equations (docs/lyapunov.md).
//!
//! The tangent dynamics are integrated with the state by the project's own event-locating
//! integrator: [`Variational`] wraps a copy of any [`HybridSystem`] (here the [`RotorSystem`];
//! in the tests also a forced piecewise-linear oscillator) and carries, besides the state y, a matrix U of d tangent vectors over the d evolving mechanical states (rotor x, y,
//! vx, vy; the bearing's four with a compliant mount; ω_r with a rotating race; Ω in torque
//! mode; not the phase θ, which is time). In each contact mode U' = J U, with J = ∂f/∂y from
//! central differences of [`RotorSystem::derivatives`] in nondimensional coordinates. At each
//! event (contact onset and loss, Hunt–Crossley release, stick, slip) the tangent vectors
//! jump by the saltation matrix
//!
//!   S = I + (f⁺ − f⁻) nᵀ / ṡ⁻,
//!
//! with n = ∂s/∂y of the event function that fired (central differences), f∓ the vector fields
//! of the modes before and after the switch at the event point, and ṡ⁻ = ds/dt along f⁻ (which
//! also carries the explicit dependence of s on t and θ). The solver's `handle_event` may
//! change the mode but not the state, so the jump is carried as a right factor: the tangent
//! vectors are W = U B, and at an event B ← U⁻¹ S U B (U is invertible: it is a fundamental
//! matrix since the last renormalisation). Once per forcing period W is orthonormalised by
//! Gram–Schmidt (W = Q R, U ← Q, B ← I) and ln R_ii summed: the exponents per forcing period.
//!
//! For this model the vector field is continuous across the contact switching surfaces (the
//! normal force is 0 at δ = 0 and at a Hunt–Crossley release, friction is μN), so S = I up to
//! the event location's residual; it is not the identity at a stick (the slip speed's
//! perturbation is removed: sliding on v_s = 0) or where the slip reverses.

use nalgebra::DMatrix;

use rotor_aux_bearing::model::system::{event, quadrature, state, State};
use rotor_aux_bearing::model::{DriveMode, Mount, RaceModel, RotorSystem};
use rotor_aux_bearing::simulation::Simulation;
use rotor_aux_bearing::solver::{HybridSystem, IndexSet, Integrator, SolverError, SolverSettings};

use super::setup::next_section_time;

/// The number of dynamic states of the rotor.
const NY: usize = state::COUNT;
/// The rotor's tangent integrator's quadratures: the rotor's, then ∫ tr J dt (1), the
/// log-volume growth of the tangent space in the modes.
const NQ: usize = quadrature::COUNT + 1;

/// How the largest Lyapunov exponent of the classifier is estimated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LyapunovMethod {
    /// The variational equations with saltation matrices ([`lyapunov_spectrum`]), for every
    /// configuration.
    #[default]
    Variational,
    /// Two nearby trajectories, renormalised once per period
    /// ([`largest_lyapunov`](super::classify::largest_lyapunov)).
    TwoTrajectory,
}

impl LyapunovMethod {
    /// The label of the command line and the printed summaries.
    pub fn label(&self) -> &'static str {
        match self {
            LyapunovMethod::Variational => "variational",
            LyapunovMethod::TwoTrajectory => "two-trajectory",
        }
    }

    /// Parse a [`LyapunovMethod::label`].
    pub fn from_label(s: &str) -> Option<Self> {
        match s {
            "variational" => Some(LyapunovMethod::Variational),
            "two-trajectory" => Some(LyapunovMethod::TwoTrajectory),
            _ => None,
        }
    }
}

/// The evolving mechanical states of the configuration (the tangent space) with their
/// nondimensional scales: positions in c, velocities in c ω_n, ω_r in c ω_n / R_r (a surface
/// speed of c ω_n), Ω in c ω_n / R. The phase θ is not among them: it is time.
pub fn tangent_states(sim: &Simulation) -> Vec<(usize, f64)> {
    let p = sim.params();
    let (c, v) = (p.clearance, p.clearance * p.natural_frequency());
    let mut out = vec![(state::X, c), (state::Y, c), (state::VX, v), (state::VY, v)];
    if p.mount == Mount::Compliant {
        out.extend([
            (state::XB, c),
            (state::YB, c),
            (state::VXB, v),
            (state::VYB, v),
        ]);
    }
    if p.race_model == RaceModel::Rotating {
        out.push((state::OMEGA_R, v / p.race_radius()));
    }
    if p.drive_mode == DriveMode::Torque {
        out.push((state::OMEGA, v / p.contact_radius.max(p.clearance)));
    }
    out
}

/// Relative step of the central differences (in the nondimensional coordinates): the
/// truncation error (h/L)² with L ≈ c the scale on which the forces bend is 1e-12, the
/// rounding error ε/h about 1e-10 of the derivative.
pub const FD_STEP: f64 = 1e-6;

/// One event met by the tangent integration and its saltation matrix.
#[derive(Clone, Debug, PartialEq)]
pub struct Saltation {
    pub time: f64,
    /// The event function that fired ([`event`]).
    pub event: usize,
    /// S in the nondimensional coordinates of [`tangent_states`].
    pub matrix: DMatrix<f64>,
    /// ds/dt just before the event, along f⁻ (in the event function's unit per second).
    pub event_rate: f64,
}

impl Saltation {
    /// max |S − I| over the entries.
    pub fn deviation_from_identity(&self) -> f64 {
        let d = self.matrix.nrows();
        (self.matrix.clone() - DMatrix::<f64>::identity(d, d)).amax()
    }
}

/// The items over the variational types' parameters, written once: `S` a hybrid system of NY
/// states, QY quadratures and M event functions, D tangent vectors, N = NY + D², NQ = QY + 1.
/// `pub struct T { … }` declares T over them; `impl T { … }` and `impl Trait => T { … }`
/// implement T, or Trait for T, for every `S: HybridSystem<NY, QY, M>`.
macro_rules! over_variational {
    ($(#[$attr:meta])* pub struct $ty:ident { $($body:tt)* }) => {
        $(#[$attr])*
        pub struct $ty<S, const NY: usize, const QY: usize, const M: usize, const D: usize, const N: usize, const NQ: usize> {
            $($body)*
        }
    };
    (impl $ty:ident { $($body:tt)* }) => {
        over_variational!(@impl $ty [] { $($body)* });
    };
    (impl $tr:path => $ty:ident { $($body:tt)* }) => {
        over_variational!(@impl $ty [$tr for] { $($body)* });
    };
    (@impl $ty:ident [$($tr:tt)*] { $($body:tt)* }) => {
        impl<S, const NY: usize, const QY: usize, const M: usize, const D: usize, const N: usize, const NQ: usize>
            $($tr)* $ty<S, NY, QY, M, D, N, NQ>
        where
            S: HybridSystem<NY, QY, M>,
        { $($body)* }
    };
}

over_variational! {
    /// Any hybrid system and its tangent vectors as one hybrid system: state [y (NY); U (d × d,
    /// row major)], quadratures [the system's QY; ∫ tr J dt]. `N` must be NY + d² and `NQ`
    /// QY + 1 (checked when a [`VariationalFlow`] is built: stable Rust cannot compute them).
    pub struct Variational {
        system: S,
        /// Tangent state indices and their scales.
        dofs: [(usize, f64); D],
        /// The central differences' relative step.
        h: f64,
        /// The right factor of W = U B (row major).
        b: [[f64; D]; D],
        /// The saltations so far, in order, up to `keep`; `count` counts them all.
        saltations: Vec<Saltation>,
        keep: usize,
        count: u64,
        largest_deviation: f64,
        /// Σ ln |det S| over the saltations so far.
        log_det: f64,
    }
}

over_variational! {
    impl Variational {
        const LAYOUT: () = assert!(
            N == NY + D * D && NQ == QY + 1,
            "N must be NY + D² and NQ must be QY + 1"
        );

        fn split(z: &[f64; N]) -> [f64; NY] {
            let mut y = [0.0; NY];
            y.copy_from_slice(&z[..NY]);
            y
        }

        fn u(z: &[f64; N]) -> [[f64; D]; D] {
            let mut u = [[0.0; D]; D];
            for (i, row) in u.iter_mut().enumerate() {
                row.copy_from_slice(&z[NY + i * D..NY + (i + 1) * D]);
            }
            u
        }

        fn event_value(&self, t: f64, y: &[f64; NY], dydt: &[f64; NY], index: usize) -> (f64, f64) {
            let (mut s, mut ds) = ([0.0; M], [0.0; M]);
            self.system.event_functions(t, y, dydt, &mut s, &mut ds);
            (s[index], ds[index])
        }
    }
}

over_variational! {
    impl HybridSystem<N, NQ, M> => Variational {
        fn derivatives(&self, t: f64, z: &[f64; N], dz: &mut [f64; N], dq: &mut [f64; NQ]) {
            let y = Self::split(z);
            let (mut dy, mut q) = ([0.0; NY], [0.0; QY]);
            self.system.derivatives(t, &y, &mut dy, &mut q);
            dz[..NY].copy_from_slice(&dy);
            dq[..QY].copy_from_slice(&q);
            // J̃ by central differences, column by column.
            let mut jac = [[0.0; D]; D];
            let (mut fp, mut fm) = ([0.0; NY], [0.0; NY]);
            for (j, &(k, sk)) in self.dofs.iter().enumerate() {
                let (mut yp, mut ym) = (y, y);
                yp[k] += self.h * sk;
                ym[k] -= self.h * sk;
                let width = yp[k] - ym[k];
                self.system.derivatives(t, &yp, &mut fp, &mut q);
                self.system.derivatives(t, &ym, &mut fm, &mut q);
                for (i, &(r, sr)) in self.dofs.iter().enumerate() {
                    jac[i][j] = (fp[r] - fm[r]) / width * sk / sr;
                }
            }
            dq[QY] = (0..D).map(|i| jac[i][i]).sum();
            let u = Self::u(z);
            for i in 0..D {
                for j in 0..D {
                    dz[NY + i * D + j] = (0..D).map(|k| jac[i][k] * u[k][j]).sum();
                }
            }
        }

        fn event_functions(&self, t: f64, z: &[f64; N], dzdt: &[f64; N],
                           s: &mut [f64; M], dsdt: &mut [f64; M]) {
            let (y, dy) = (Self::split(z), Self::split(dzdt));
            self.system.event_functions(t, &y, &dy, s, dsdt);
        }

        fn handle_event(&mut self, t: f64, z: &[f64; N], index: usize) {
            let y = Self::split(z);
            let mut q = [0.0; QY];
            let (mut before, mut after) = ([0.0; NY], [0.0; NY]);
            self.system.derivatives(t, &y, &mut before, &mut q);
            let (_, rate) = self.event_value(t, &y, &before, index);
            // n = ∂s/∂y over the tangent states, nondimensional (∂s/∂ỹ_j = ∂s/∂y_j s_j).
            let mut normal = [0.0; D];
            for (j, &(k, sk)) in self.dofs.iter().enumerate() {
                let (mut yp, mut ym) = (y, y);
                yp[k] += self.h * sk;
                ym[k] -= self.h * sk;
                let width = yp[k] - ym[k];
                let (sp, _) = self.event_value(t, &yp, &before, index);
                let (sm, _) = self.event_value(t, &ym, &before, index);
                normal[j] = (sp - sm) / width * sk;
            }
            self.system.handle_event(t, &y, index);
            self.system.derivatives(t, &y, &mut after, &mut q);
            // S̃ = I + a nᵀ with a = (f⁺ − f⁻)/ṡ⁻, nondimensional.
            let mut a = [0.0; D];
            for (i, &(r, sr)) in self.dofs.iter().enumerate() {
                a[i] = (after[r] - before[r]) / sr / rate;
            }
            let mut matrix = DMatrix::<f64>::identity(D, D);
            for i in 0..D {
                for j in 0..D {
                    matrix[(i, j)] += a[i] * normal[j];
                }
            }
            let salt = Saltation {
                time: t,
                event: index,
                matrix,
                event_rate: rate,
            };
            self.largest_deviation = self.largest_deviation.max(salt.deviation_from_identity());
            self.count += 1;
            // det(I + a nᵀ) = 1 + nᵀ a.
            let det = 1.0 + (0..D).map(|i| normal[i] * a[i]).sum::<f64>();
            if det.is_finite() {
                self.log_det += det.abs().max(1e-300).ln();
            }
            if a.iter().all(|v| v.is_finite()) && a.iter().any(|&v| v != 0.0) {
                // B ← U⁻¹ S U B = B + (U⁻¹ a)(nᵀ U B).
                let u = DMatrix::from_fn(D, D, |i, j| z[NY + i * D + j]);
                let ub = &u * DMatrix::from_fn(D, D, |i, j| self.b[i][j]);
                let x = u
                    .lu()
                    .solve(&nalgebra::DVector::from_column_slice(&a))
                    .expect("a fundamental matrix is invertible");
                let row = nalgebra::RowDVector::from_row_slice(&normal) * ub;
                for i in 0..D {
                    for j in 0..D {
                        self.b[i][j] += x[i] * row[j];
                    }
                }
            }
            if self.saltations.len() < self.keep {
                self.saltations.push(salt);
            }
        }

        fn evolving_states(&self) -> IndexSet {
            self.system
                .evolving_states()
                .union(IndexSet::range(NY..NY + D * D))
        }

        /// The system's; ∫ tr J dt does not steer the step size.
        fn evolving_quadratures(&self) -> IndexSet {
            self.system.evolving_quadratures()
        }

        fn observe(&mut self, t: f64, z: &[f64; N]) {
            self.system.observe(t, &Self::split(z));
        }
    }
}

/// What a tangent integration of any system and dimension offers (the dimensions are const
/// parameters of the solver's state; this hides them): the input of [`renormalised_spectrum`].
pub trait TangentIntegration {
    /// Integrate to `t`, through every event, the tangent jumping by each saltation matrix.
    fn advance_to(&mut self, t: f64) -> Result<(), SolverError>;
    fn time(&self) -> f64;
    /// W, the tangent vectors as columns, in the nondimensional coordinates of the tangent
    /// states: since the start (or the last `set_tangent`) W = Φ W₀, Φ the flow's derivative.
    fn tangent(&self) -> DMatrix<f64>;
    /// Replace the tangent vectors (a renormalisation); restarts the integration here.
    fn set_tangent(&mut self, w: &DMatrix<f64>);
    /// ∫ tr J dt since the start (1).
    fn divergence_integral(&self) -> f64;
    fn saltations(&self) -> &[Saltation];
    fn saltation_count(&self) -> u64;
    fn largest_saltation_deviation(&self) -> f64;
    fn saltation_log_det(&self) -> f64;
    /// Evaluations of the augmented right-hand side (each is 2d + 1 of the system's).
    fn rhs_evaluations(&self) -> u64;
    /// The tangent states (index, scale).
    fn tangent_states(&self) -> &[(usize, f64)];
}

over_variational! {
    /// A hybrid system `S` (NY states, QY quadratures, M event functions) integrated with d = D
    /// tangent vectors over the states `dofs` (index, scale: the tangent's coordinates are the
    /// states over their scales), N = NY + D², NQ = QY + 1.
    pub struct VariationalFlow {
        system: Variational<S, NY, QY, M, D, N, NQ>,
        integrator: Integrator<N, NQ, M>,
        states: Vec<(usize, f64)>,
    }
}

/// Where a [`VariationalFlow`] starts and how it integrates.
#[derive(Clone, Copy, Debug)]
pub struct FlowStart<const NY: usize, const QY: usize> {
    pub time: f64,
    pub state: [f64; NY],
    pub quadratures: [f64; QY],
    /// The solver's nominal values of the states and of the quadratures (the tangent's entries
    /// get 1, ∫ tr J dt gets 1).
    pub state_nominal: [f64; NY],
    pub quadrature_nominal: [f64; QY],
    /// The solver settings; `interpolate_outputs` is switched off (the integration lands on the
    /// renormalisation times: the tangent is replaced there).
    pub solver: SolverSettings,
    /// The central differences' relative step.
    pub fd_step: f64,
    /// How many saltations to keep (all are counted).
    pub keep: usize,
}

over_variational! {
    impl VariationalFlow {
        /// `system` (in the mode of `start.state`) with W = I over `dofs`.
        pub fn new(system: S, dofs: [(usize, f64); D], start: &FlowStart<NY, QY>) -> Self {
            #[allow(clippy::let_unit_value)]
            let () = Variational::<S, NY, QY, M, D, N, NQ>::LAYOUT;
            let mut nominal = [1.0; N];
            nominal[..NY].copy_from_slice(&start.state_nominal);
            let mut z = [0.0; N];
            z[..NY].copy_from_slice(&start.state);
            let mut b = [[0.0; D]; D];
            for (i, row) in b.iter_mut().enumerate() {
                row[i] = 1.0;
                z[NY + i * D + i] = 1.0;
            }
            let mut q = [0.0; NQ];
            q[..QY].copy_from_slice(&start.quadratures);
            let settings = SolverSettings {
                interpolate_outputs: false,
                ..start.solver
            };
            let mut qn = [1.0; NQ];
            qn[..QY].copy_from_slice(&start.quadrature_nominal);
            let integrator =
                Integrator::new(settings, nominal, start.time, z, q).with_quadrature_nominal(qn);
            VariationalFlow {
                system: Variational {
                    system,
                    dofs,
                    h: start.fd_step,
                    b,
                    saltations: Vec::new(),
                    keep: start.keep,
                    count: 0,
                    largest_deviation: 0.0,
                    log_det: 0.0,
                },
                integrator,
                states: dofs.to_vec(),
            }
        }

        /// The system (its mode and counters) as the integration left it.
        pub fn system(&self) -> &S {
            &self.system.system
        }

        /// The system's state.
        pub fn state(&self) -> [f64; NY] {
            Variational::<S, NY, QY, M, D, N, NQ>::split(self.integrator.state())
        }
    }
}

over_variational! {
    impl TangentIntegration => VariationalFlow {
        fn advance_to(&mut self, t: f64) -> Result<(), SolverError> {
            self.integrator.advance_to(&mut self.system, t).map(|_| ())
        }
        fn time(&self) -> f64 {
            self.integrator.t()
        }
        fn tangent(&self) -> DMatrix<f64> {
            let z = self.integrator.state();
            let u = DMatrix::from_fn(D, D, |i, j| z[NY + i * D + j]);
            u * DMatrix::from_fn(D, D, |i, j| self.system.b[i][j])
        }
        fn set_tangent(&mut self, w: &DMatrix<f64>) {
            assert_eq!(w.shape(), (D, D));
            let mut z = *self.integrator.state();
            for i in 0..D {
                for j in 0..D {
                    z[NY + i * D + j] = w[(i, j)];
                    self.system.b[i][j] = if i == j { 1.0 } else { 0.0 };
                }
            }
            let (t, q) = (self.integrator.t(), *self.integrator.quadratures());
            self.integrator.set_state(t, z, q);
        }
        fn divergence_integral(&self) -> f64 {
            self.integrator.quadratures()[QY]
        }
        fn saltations(&self) -> &[Saltation] {
            &self.system.saltations
        }
        fn saltation_count(&self) -> u64 {
            self.system.count
        }
        fn largest_saltation_deviation(&self) -> f64 {
            self.system.largest_deviation
        }
        fn saltation_log_det(&self) -> f64 {
            self.system.log_det
        }
        fn rhs_evaluations(&self) -> u64 {
            self.integrator.stats().rhs_evaluations
        }
        fn tangent_states(&self) -> &[(usize, f64)] {
            &self.states
        }
    }
}

/// The rotor's tangent integration of any dimension.
trait RotorFlow: TangentIntegration {
    fn state(&self) -> State;
    fn rotor(&self) -> &RotorSystem;
}

/// The rotor's variational flow with d = D tangent states (N = 13 + D², the 13 states of `state`).
type RotorFlowOf<const D: usize, const N: usize> =
    VariationalFlow<RotorSystem, NY, { quadrature::COUNT }, { event::COUNT }, D, N, NQ>;

impl<const D: usize, const N: usize> RotorFlow for RotorFlowOf<D, N> {
    fn state(&self) -> State {
        VariationalFlow::state(self)
    }
    fn rotor(&self) -> &RotorSystem {
        self.system()
    }
}

fn rotor_flow<const D: usize, const N: usize>(
    sim: &Simulation,
    solver: SolverSettings,
    h: f64,
    keep: usize,
) -> RotorFlowOf<D, N> {
    let states = tangent_states(sim);
    let mut dofs = [(0, 1.0); D];
    dofs.copy_from_slice(&states);
    let p = sim.params();
    let nominals =
        rotor_aux_bearing::interface::state_nominals(p.clearance, p.amb_stiffness, p.mass);
    let mut state_nominal = [0.0; NY];
    state_nominal.copy_from_slice(&nominals[..NY]);
    let energy = nominals[nominals.len() - 1];
    let mut quadratures = [0.0; quadrature::COUNT];
    quadratures.copy_from_slice(sim.quadratures());
    let start = FlowStart {
        time: sim.time(),
        state: *sim.state(),
        quadratures,
        state_nominal,
        quadrature_nominal: [energy; quadrature::COUNT],
        solver,
        fd_step: h,
        keep,
    };
    VariationalFlow::new(*sim.system(), dofs, &start)
}

/// The rotor with its tangent vectors, integrated together from a simulation's current point
/// (its time, state, mode and quadratures) with the tangent W = I.
pub struct TangentFlow {
    flow: Box<dyn RotorFlow>,
    states: Vec<(usize, f64)>,
}

impl TangentFlow {
    /// Start at `sim`'s point with the solver settings `solver` (the tangent's entries join
    /// the error norm with nominal 1), central differences of relative step `fd_step`, and the
    /// first `keep` saltations kept (all are counted). Every configuration is supported: d is 4
    /// (fixed mount), 8 (compliant mount), one more with a rotating race and one more in
    /// torque mode, so 13 + d² ≤ 113 states, within the solver's 128-entry index set.
    pub fn new(sim: &Simulation, solver: SolverSettings, fd_step: f64, keep: usize) -> Self {
        let states = tangent_states(sim);
        let flow: Box<dyn RotorFlow> = match states.len() {
            4 => Box::new(rotor_flow::<4, 29>(sim, solver, fd_step, keep)),
            5 => Box::new(rotor_flow::<5, 38>(sim, solver, fd_step, keep)),
            6 => Box::new(rotor_flow::<6, 49>(sim, solver, fd_step, keep)),
            8 => Box::new(rotor_flow::<8, 77>(sim, solver, fd_step, keep)),
            9 => Box::new(rotor_flow::<9, 94>(sim, solver, fd_step, keep)),
            10 => Box::new(rotor_flow::<10, 113>(sim, solver, fd_step, keep)),
            d => unreachable!("tangent_states lists 4 to 6 or 8 to 10 states, not {d}"),
        };
        TangentFlow { flow, states }
    }

    /// The tangent states (index, scale).
    pub fn states(&self) -> &[(usize, f64)] {
        &self.states
    }
    /// The rotor's state.
    pub fn state(&self) -> State {
        self.flow.state()
    }
    /// The rotor (its mode and counters) as the tangent integration left it.
    pub fn rotor(&self) -> &RotorSystem {
        self.flow.rotor()
    }
    /// Evaluations of the rotor's right-hand side, 2d + 1 per augmented one.
    pub fn rotor_rhs_evaluations(&self) -> u64 {
        self.rhs_evaluations() * (2 * self.states.len() as u64 + 1)
    }
}

impl TangentIntegration for TangentFlow {
    fn advance_to(&mut self, t: f64) -> Result<(), SolverError> {
        self.flow.advance_to(t)
    }
    fn time(&self) -> f64 {
        self.flow.time()
    }
    fn tangent(&self) -> DMatrix<f64> {
        self.flow.tangent()
    }
    fn set_tangent(&mut self, w: &DMatrix<f64>) {
        self.flow.set_tangent(w)
    }
    fn divergence_integral(&self) -> f64 {
        self.flow.divergence_integral()
    }
    fn saltations(&self) -> &[Saltation] {
        self.flow.saltations()
    }
    fn saltation_count(&self) -> u64 {
        self.flow.saltation_count()
    }
    fn largest_saltation_deviation(&self) -> f64 {
        self.flow.largest_saltation_deviation()
    }
    fn saltation_log_det(&self) -> f64 {
        self.flow.saltation_log_det()
    }
    fn rhs_evaluations(&self) -> u64 {
        self.flow.rhs_evaluations()
    }
    fn tangent_states(&self) -> &[(usize, f64)] {
        &self.states
    }
}

/// Gram–Schmidt (modified, with one re-orthogonalisation pass) of the columns of `w`: Q with
/// orthonormal columns and the diagonal of R (the lengths the columns had after removing the
/// earlier ones), floored at 1e-300.
pub fn gram_schmidt(w: &DMatrix<f64>) -> (DMatrix<f64>, Vec<f64>) {
    let mut q = w.clone();
    let r = (0..w.ncols())
        .map(|j| {
            let mut v = q.column(j).into_owned();
            for _pass in 0..2 {
                for k in 0..j {
                    let qk = q.column(k);
                    let dot = qk.dot(&v);
                    v -= dot * qk;
                }
            }
            let norm = v.norm().max(1e-300);
            q.set_column(j, &(v / norm));
            norm
        })
        .collect();
    (q, r)
}

/// How to compute the spectrum.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpectrumSettings {
    /// Forcing periods integrated (renormalised at the end of each).
    pub periods: usize,
    /// Periods at the start left out of the averages while the tangent vectors turn into the
    /// Lyapunov directions (None: periods/5, at most 20, as the two-trajectory estimate).
    pub discard: Option<usize>,
    /// Relative step of the central differences.
    pub fd_step: f64,
    /// Gram–Schmidt this many times per period (1: at the section). More where a direction
    /// contracts so fast over one period that its R_ii would sink below the rounding of the
    /// others (e^{-λT} < 1e-12: a sticking contact's drift rate, 1000 1/s, at a slow drive).
    pub intervals_per_period: usize,
}

impl SpectrumSettings {
    pub fn new(periods: usize) -> Self {
        SpectrumSettings {
            periods,
            discard: None,
            fd_step: FD_STEP,
            intervals_per_period: 1,
        }
    }
    fn discarded(&self) -> usize {
        self.discard.unwrap_or((self.periods / 5).min(20))
    }
}

/// The Lyapunov spectrum of the motion a simulation follows from now.
#[derive(Clone, Debug, PartialEq)]
pub struct Spectrum {
    /// The tangent states (index, scale).
    pub states: Vec<(usize, f64)>,
    /// The exponents per forcing period (natural log), in Gram–Schmidt order (largest first,
    /// once the vectors have converged).
    pub exponents: Vec<f64>,
    /// The forcing period (s).
    pub period: f64,
    /// The periods averaged over.
    pub periods: usize,
    /// The largest exponent's per-period values' standard deviation over √periods: the
    /// standard error of its mean if the periods were independent (they are not quite).
    pub largest_standard_error: f64,
    /// ∫ tr J dt over the averaged periods divided by their number: the sum of the exponents
    /// per period without the saltations' ln |det S| (equal to the sum where S = I).
    pub divergence: f64,
    /// Σ ln |det S| over the averaged periods' saltations, per period: the sum of the
    /// exponents is `divergence + saltation_log_det` up to the integration's error.
    pub saltation_log_det: f64,
    /// The saltations met (all periods) and the largest max |S − I| among them.
    pub saltations: u64,
    pub largest_saltation_deviation: f64,
    /// Evaluations of the system's (the rotor's) right-hand side over all periods: 2d + 1 per
    /// evaluation of the augmented system (the central differences of J).
    pub rotor_rhs_evaluations: u64,
}

impl Spectrum {
    /// The largest exponent per forcing period.
    pub fn largest(&self) -> f64 {
        self.exponents.iter().copied().fold(f64::NAN, f64::max)
    }
    /// The exponents per second.
    pub fn per_unit_time(&self) -> Vec<f64> {
        self.exponents.iter().map(|l| l / self.period).collect()
    }
    /// Their sum per forcing period.
    pub fn sum(&self) -> f64 {
        self.exponents.iter().sum()
    }
}

/// The Lyapunov spectrum (per forcing period, natural log) of the motion that `sim` (constant
/// drive speed, integrated with `solver`) follows from now: the variational equations with the
/// state, W = I at the start, Gram–Schmidt at each section time θ ≡ 0 (mod 2π) (and
/// `intervals_per_period` − 1 times evenly in between), the mean
/// ln R_ii over `settings.periods` periods less the discarded first ones
/// ([`renormalised_spectrum`]).
pub fn lyapunov_spectrum(
    sim: &Simulation,
    solver: SolverSettings,
    settings: &SpectrumSettings,
) -> Result<Spectrum, SolverError> {
    let omega = sim.inputs().drive_speed.value;
    let period = std::f64::consts::TAU / omega;
    let t0 = next_section_time(sim.time(), sim.state()[state::THETA], omega);
    let mut flow = TangentFlow::new(sim, solver, settings.fd_step, 0);
    renormalised_spectrum(&mut flow, t0, period, settings)
}

/// The Lyapunov spectrum of any tangent integration `flow` (W = I now): Gram–Schmidt at
/// t0 + k `period` (and `intervals_per_period` − 1 times evenly in between), the mean ln R_ii
/// per period over `settings.periods` periods less the discarded first ones.
/// `settings.fd_step` is not used here (it is the flow's).
pub fn renormalised_spectrum(
    flow: &mut dyn TangentIntegration,
    t0: f64,
    period: f64,
    settings: &SpectrumSettings,
) -> Result<Spectrum, SolverError> {
    let d = flow.tangent_states().len();
    let skip = settings.discarded();
    let mut sums = vec![0.0; d];
    let mut largest = Vec::with_capacity(settings.periods);
    let (mut div_start, mut det_start) = (0.0, 0.0);
    let m = settings.intervals_per_period.max(1);
    for k in 1..=settings.periods {
        if k == skip + 1 {
            div_start = flow.divergence_integral();
            det_start = flow.saltation_log_det();
        }
        let mut growth = 0.0;
        for j in 1..=m {
            let t = super::section::substep_time(t0, period, k, j, m);
            flow.advance_to(t)?;
            let (q, r) = gram_schmidt(&flow.tangent());
            if k > skip {
                for (s, v) in sums.iter_mut().zip(&r) {
                    *s += v.ln();
                }
                growth += r[0].ln();
            }
            flow.set_tangent(&q);
        }
        if k > skip {
            largest.push(growth);
        }
    }
    let counted = largest.len();
    let n = counted as f64;
    let exponents: Vec<f64> = sums.iter().map(|s| s / n).collect();
    let divergence = (flow.divergence_integral() - div_start) / n;
    let mean = exponents.first().copied().unwrap_or(f64::NAN);
    let var = largest.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    Ok(Spectrum {
        states: flow.tangent_states().to_vec(),
        exponents,
        period,
        periods: counted,
        largest_standard_error: (var / n).sqrt(),
        divergence,
        saltation_log_det: (flow.saltation_log_det() - det_start) / n,
        saltations: flow.saltation_count(),
        largest_saltation_deviation: flow.largest_saltation_deviation(),
        rotor_rhs_evaluations: flow.rhs_evaluations() * (2 * d as u64 + 1),
    })
}

/// The derivative of the flow from `sim`'s point to `t1` over its tangent states, in their
/// nondimensional coordinates, by central differences of step `h` (nondimensional) of plain
/// runs with `solver`: a reference that shares nothing with the variational equations.
pub fn flow_derivative_by_differences(
    sim: &Simulation,
    solver: SolverSettings,
    t1: f64,
    h: f64,
) -> DMatrix<f64> {
    let states = tangent_states(sim);
    let d = states.len();
    let end = |y: State| {
        let mut s = Simulation::new(*sim.params(), *sim.inputs(), solver, sim.time(), y)
            .expect("a perturbed valid state is valid");
        s.advance_to(t1).map(|_| *s.state())
    };
    let mut m = DMatrix::zeros(d, d);
    for (j, &(k, sk)) in states.iter().enumerate() {
        let (mut yp, mut ym) = (*sim.state(), *sim.state());
        yp[k] += h * sk;
        ym[k] -= h * sk;
        let (ep, em) = match (end(yp), end(ym)) {
            (Ok(ep), Ok(em)) => (ep, em),
            _ => return DMatrix::from_element(d, d, f64::NAN),
        };
        for (i, &(r, sr)) in states.iter().enumerate() {
            m[(i, j)] = (ep[r] - em[r]) / sr / (2.0 * h);
        }
    }
    m
}

/// The exponents per period of a period-`n` orbit through `sim`'s point (on the section):
/// ln |μ_i| / n of the eigenvalues μ_i (Floquet multipliers) of the n-period map's derivative
/// by [`flow_derivative_by_differences`], largest first.
pub fn period_map_exponents(
    sim: &Simulation,
    solver: SolverSettings,
    n: usize,
    h: f64,
) -> Vec<f64> {
    let omega = sim.inputs().drive_speed.value;
    let t1 = sim.time() + n as f64 * std::f64::consts::TAU / omega;
    let m = flow_derivative_by_differences(sim, solver, t1, h);
    let mut out: Vec<f64> = m
        .complex_eigenvalues()
        .iter()
        .map(|mu| mu.norm().ln() / n as f64)
        .collect();
    out.sort_by(|a, b| b.total_cmp(a));
    out
}
