//! The Lyapunov exponents of the variational equations (`analysis::lyapunov`,
//! docs/lyapunov.md) on cases with a known answer, against finite differences of the flow,
//! and against the two-trajectory estimate of the classifier.
//!
//! Cases: the linear damped response (docs/model.md §3, AMB on, no contact: every exponent is
//! −ζω_n per second); the rolling dry whip of docs/model.md row 21 (sticking: 0, −d1/2m twice,
//! −λ of the stick's drift law); the misaligned bearing of docs/figures.md (xs = 0.8 c, linear
//! contact kc = 1e8 N/m, from rest at the centre after 500 periods): period-2 impacts at
//! η = 1.15 (`tests/analysis_classify.rs`), chaos at η = 1.28 (Fig. 6: λ = 0.475 per period,
//! K = 0.998) and 1.30, a torus at η = 1.0318 (the bifurcation grid's point where the
//! two-trajectory estimate called it chaotic); and Hertz contact at η = 1.28 (Fig. 7, period-1
//! impacts).

use nalgebra::{Complex, DMatrix, DVector};

use rotor_aux_bearing::interface::state_nominals;
use rotor_aux_bearing::model::system::{event, quadrature, state, Quadratures, State};
use rotor_aux_bearing::model::{
    BearingParameters, ContactEventKind, ContactLaw, FrictionModel, Inputs, Mount, Parameters,
    Ramp, RotorSystem,
};
use rotor_aux_bearing::simulation::Simulation;
use rotor_aux_bearing::solver::{HybridSystem, IndexSet, Integrator, SolverSettings};
use rotor_studies::analysis::classify::{
    classify, effective_method, find_period, largest_exponent, largest_lyapunov, ClassifySettings,
    LyapunovMethod, Motion,
};
use rotor_studies::analysis::lyapunov::{
    flow_derivative_by_differences, gram_schmidt, lyapunov_spectrum, period_map_exponents,
    tangent_states, Spectrum, SpectrumSettings, TangentFlow, TangentIntegration, FD_STEP,
};
use rotor_studies::analysis::section::{sample, settle};
use rotor_studies::analysis::setup;
use rotor_studies::analysis::setup::Case;

#[path = "support/cases.rs"]
mod cases;
use cases::{assert_sum_is, classified, misaligned};

/// The case after `transient` periods, standing on the section.
fn settled(case: &Case, transient: usize) -> Simulation {
    let mut sim = case.start().unwrap();
    settle(&mut sim, transient).unwrap();
    sim
}

/// The spectrum over `periods` periods of the case after `transient` periods.
fn spectrum_after(case: &Case, transient: usize, periods: usize) -> Spectrum {
    let sim = settled(case, transient);
    lyapunov_spectrum(&sim, case.settings, &SpectrumSettings::new(periods)).unwrap()
}

/// The case started from a stored state `y` (on an attractor that coexists with others, so
/// that the transient from rest, which reaches one or the other depending on the model's
/// rounding, does not decide the test), after `periods` more periods.
fn from_state(case: &Case, y: State, periods: usize) -> Simulation {
    let mut sim = Simulation::new(case.params, case.inputs, case.settings, 0.0, y).unwrap();
    settle(&mut sim, periods).unwrap();
    sim
}

#[path = "support/attractors.rs"]
mod attractors;
use attractors::{HERTZ_P2, TORUS};

fn with_rtol(settings: SolverSettings, rtol: f64) -> SolverSettings {
    SolverSettings { rtol, ..settings }
}

/// `sim`'s point with other solver settings (the mode follows from the state).
fn restarted(sim: &Simulation, settings: SolverSettings) -> Simulation {
    Simulation::new(
        *sim.params(),
        *sim.inputs(),
        settings,
        sim.time(),
        *sim.state(),
    )
    .unwrap()
}

/// The derivative of the flow by central differences of plain runs (the library's reference,
/// which shares nothing with the variational equations).
fn flow_jacobian(sim: &Simulation, settings: SolverSettings, t1: f64, h: f64) -> DMatrix<f64> {
    flow_derivative_by_differences(sim, settings, t1, h)
}

/// The tangent W = Φ from `sim`'s point to `t1` by the variational equations with `settings`.
fn variational_jacobian(sim: &Simulation, settings: SolverSettings, t1: f64) -> TangentFlow {
    let mut flow = TangentFlow::new(sim, settings, FD_STEP, 16);
    flow.advance_to(t1).unwrap();
    flow
}

fn rel_max_diff(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).amax() / b.amax()
}

/// The rotor in one contact mode: no events (every event function stays at 1), for the flows
/// of a single mode on both sides of a switching surface.
struct Frozen(RotorSystem);

impl HybridSystem<{ state::COUNT }, { quadrature::COUNT }, { event::COUNT }> for Frozen {
    fn derivatives(&self, t: f64, y: &State, dydt: &mut State, dqdt: &mut Quadratures) {
        self.0.derivatives(t, y, dydt, dqdt);
    }
    fn event_functions(
        &self,
        _t: f64,
        _y: &State,
        _dydt: &State,
        s: &mut [f64; event::COUNT],
        dsdt: &mut [f64; event::COUNT],
    ) {
        s.fill(1.0);
        dsdt.fill(0.0);
    }
    fn handle_event(&mut self, _t: f64, _y: &State, _index: usize) {}
    fn evolving_states(&self) -> IndexSet {
        self.0.evolving_states()
    }
    fn evolving_quadratures(&self) -> IndexSet {
        self.0.evolving_quadratures()
    }
}

/// The flow of `rotor`'s current mode alone from (t0, y0) to t1.
fn frozen_flow(
    rotor: &RotorSystem,
    settings: SolverSettings,
    t0: f64,
    y0: State,
    t1: f64,
) -> State {
    let p = &rotor.params;
    let nominals = state_nominals(p.clearance, p.amb_stiffness, p.mass);
    let mut nominal = [0.0; state::COUNT];
    nominal.copy_from_slice(&nominals[..state::COUNT]);
    let mut integrator = Integrator::new(settings, nominal, t0, y0, [0.0; quadrature::COUNT]);
    integrator.advance_to(&mut Frozen(*rotor), t1).unwrap();
    *integrator.state()
}

/// The derivative of the single-mode flow of `rotor` from (t0, y0) to t1 (central
/// differences, nondimensional, over `states`).
fn frozen_jacobian(
    rotor: &RotorSystem,
    states: &[(usize, f64)],
    settings: SolverSettings,
    (t0, y0): (f64, State),
    t1: f64,
    h: f64,
) -> DMatrix<f64> {
    let d = states.len();
    let mut m = DMatrix::zeros(d, d);
    for (j, &(k, sk)) in states.iter().enumerate() {
        let (mut yp, mut ym) = (y0, y0);
        yp[k] += h * sk;
        ym[k] -= h * sk;
        let ep = frozen_flow(rotor, settings, t0, yp, t1);
        let em = frozen_flow(rotor, settings, t0, ym, t1);
        for (i, &(r, sr)) in states.iter().enumerate() {
            m[(i, j)] = (ep[r] - em[r]) / sr / (2.0 * h);
        }
    }
    m
}

/// The first event of `kind` after `sim`'s time, within `horizon` seconds: the simulation
/// `before` standing `lead` seconds ahead of it, and its time.
fn before_event(
    sim: &Simulation,
    kind: ContactEventKind,
    horizon: f64,
    lead: f64,
) -> (Simulation, f64) {
    let mut probe = *sim;
    let seen = probe.system().event_total;
    probe.advance_to(sim.time() + horizon).unwrap();
    let t_event = probe
        .system()
        .events_since(seen)
        .find(|e| e.kind == kind)
        .expect("the event happens")
        .time;
    let mut before = *sim;
    before.advance_to(t_event - lead).unwrap();
    (before, t_event)
}

/// Linear damped response (docs/model.md §3: AMB on, no gravity; at η = 0.55 the orbit,
/// 0.042 c, never reaches the race): the tangent dynamics are x'' + 2ζω_n x' + ω_n² x = 0 in x
/// and in y, so every exponent is −ζω_n = −d1/(2m) per second.
///
/// Tolerance, the finite-time bound: in the coordinates (x/c, v/(c ω_n)) the flow over t is
/// e^{−ζω_n t} P R(ω_d t) P⁻¹ with P = [[1, 0], [−ζ, √(1−ζ²)]] (the real eigenbasis) and R a
/// rotation, so every singular value of the flow lies within a factor κ(P) of e^{−ζω_n t};
/// R_11⋯R_ii is an i-volume growth, within κ^i of e^{−iζω_n t}, hence
/// |λ_i + ζω_n| ≤ (2i − 1) ln κ / t (t: the averaged time), 0.0093 1/s for i = 4 over 980
/// periods (measured 3.4e-5). The sum is the volume growth itself, e^{−2 d1/m t} exactly:
/// to 1e-6 relative (the variational integration at rtol 1e-8, ~30 steps a period; measured
/// below 1e-8).
#[test]
fn linear_damped_response_has_every_exponent_at_minus_zeta_omega_n() {
    let mut case = Case::default();
    case.set_eta(0.55);
    let p = case.params;
    let sim = settled(&case, 0);
    let s = lyapunov_spectrum(&sim, case.settings, &SpectrumSettings::new(1000)).unwrap();
    assert_eq!(s.saltations, 0, "no contact");
    let rate = p.damping_ratio() * p.natural_frequency();
    assert!((rate - p.amb_damping / (2.0 * p.mass)).abs() < 1e-12 * rate);
    let zeta = p.damping_ratio();
    let basis = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, -zeta, (1.0 - zeta * zeta).sqrt()]);
    let sv = basis.singular_values();
    let kappa = sv.max() / sv.min();
    let t = s.periods as f64 * s.period;
    for (i, l) in s.per_unit_time().iter().enumerate() {
        let bound = (2 * i + 1) as f64 * kappa.ln() / t;
        eprintln!(
            "λ{} = {l:.6} 1/s, −ζω_n = {:.6}, bound {bound:.2e}",
            i + 1,
            -rate
        );
        assert!(
            (l + rate).abs() <= bound,
            "λ{} = {l} against {}",
            i + 1,
            -rate
        );
    }
    let sum = s.sum() / s.period;
    eprintln!("Σλ = {sum:.9} 1/s against −4ζω_n = {:.9}", -4.0 * rate);
    assert!((sum + 4.0 * rate).abs() <= 1e-6 * 4.0 * rate, "Σλ = {sum}");
}

/// The sum of the exponents is the mean divergence of the vector field plus the saltations'
/// ln |det S| (Liouville: ln |det Φ| = ∫ tr J dt + Σ ln |det S|, and R_11⋯R_dd = |det Φ|).
/// With the linear contact law and slip friction tr J = −2 d1/m in every mode (the contact
/// and friction forces depend on the positions alone), and S = I: the sum is −2 d1/m per
/// second exactly, on the chaotic orbit at η = 1.28 with its ~2 impacts a period. With Hertz
/// contact (η = 1.28, Fig. 7's period-1 impacts) the Hunt–Crossley damping adds
/// −(3/2) α kH δ^{3/2}/m in contact, so the divergence varies and the check is against its
/// integral, a quadrature of the tangent integration. In torque mode (Ω a fifth tangent state)
/// the linear case's divergence gains −d1 e²/I_p (below).
///
/// Tolerances: the divergence quadrature (central differences of the right-hand side, 1e-10)
/// against −2 d1/m to 1e-8 relative (measured 1.5e-9); the sum against the divergence to 1e-6
/// relative (the tangent's integration error, as in the linear response; measured 1.1e-7
/// linear, 2.7e-8 Hertz).
#[test]
fn the_sum_of_the_exponents_is_the_mean_divergence() {
    let case = misaligned(1.28);
    let p = case.params;
    let s = spectrum_after(&case, 500, 200);
    let exact = -2.0 * p.amb_damping / p.mass * s.period;
    assert!(s.saltations > 300, "impacts: {}", s.saltations);
    assert_sum_is("linear 1.28", &s, exact);

    // Torque mode (drive torque 0, the spin Ω a fifth tangent state): Ω' does not depend on Ω,
    // but through I_p Ω' = … + e (F_x sin θ − F_y cos θ) (docs/model.md 8.3) it takes the AMB
    // damping force, and x'', y'' take m e Ω' (sin θ, −cos θ): ∂x''/∂vx + ∂y''/∂vy gains
    // −d1 e²/I_p, so tr J = −2 d1/m − d1 e²/I_p (8.5e-5 1/s more); the section times stay those
    // of the initial drive speed.
    let mut torque = case;
    torque.set_torque_mode(0.0);
    let s = spectrum_after(&torque, 100, 100);
    assert_eq!(s.states.len(), 5);
    let exact = exact - p.amb_damping * p.eccentricity.powi(2) / p.polar_inertia * s.period;
    assert_sum_is("torque mode 1.28", &s, exact);

    let mut hertz = Case::default();
    hertz.params.misalignment = [0.8 * hertz.params.clearance, 0.0];
    hertz.set_eta(1.28);
    let s = spectrum_after(&hertz, 500, 200);
    let expected = s.divergence + s.saltation_log_det;
    eprintln!(
        "Hertz 1.28: Σλ = {:.9}, divergence {:.9} (−2 d1/m T = {:.9}), ln det S {:e}",
        s.sum(),
        s.divergence,
        -2.0 * p.amb_damping / p.mass * s.period,
        s.saltation_log_det
    );
    assert!(
        s.divergence < -2.0 * p.amb_damping / p.mass * s.period * 1.5,
        "contact damping"
    );
    assert!((s.sum() - expected).abs() <= 1e-6 * expected.abs());
}

/// Eigenvalues of `m` and the condition number of its eigenvector basis (each eigenvector by
/// two steps of inverse iteration at its eigenvalue, shifted by 1e-10 of it).
fn eigen(m: &DMatrix<f64>) -> (Vec<Complex<f64>>, f64) {
    let d = m.nrows();
    let mu: Vec<Complex<f64>> = m.complex_eigenvalues().iter().copied().collect();
    let mc = m.map(|v| Complex::new(v, 0.0));
    let mut basis = DMatrix::<Complex<f64>>::zeros(d, d);
    for (j, &l) in mu.iter().enumerate() {
        let shift = l * (1.0 + 1e-10) + Complex::new(1e-14, 0.0);
        let lu = (&mc - DMatrix::<Complex<f64>>::identity(d, d) * shift).lu();
        let mut v = DVector::from_element(d, Complex::new(1.0, 0.3));
        for _ in 0..2 {
            v = lu.solve(&v).expect("shifted matrix is invertible");
            let n = v.norm();
            v /= Complex::new(n, 0.0);
        }
        basis.set_column(j, &v);
    }
    let sv = basis.singular_values();
    (mu, sv.max() / sv.min())
}

/// A periodic orbit's spectrum against its period map. Reference: the derivative of the
/// n-period map by central differences of the flow (step 3e-5 of (c, c ω_n), runs at rtol
/// 1e-12) on the orbit's section point; its eigenvalues μ_i (the Floquet multipliers) give the
/// exponents ln |μ_i| / n per period.
///
/// - The variational equations over the same n periods (rtol 1e-12) give the same matrix, to
///   1e-6 of its largest entry. The differences' own error: h² truncation (the flow is smooth
///   across transversal impacts, each mode's law being continued smoothly past δ = 0), 8e-6
///   at h = 3e-4 on the linear orbit, and the runs' noise ∝ rtol/h, 4e-6 at h = 1e-6 on the
///   Hertz α = 0.2 orbit; at h = 3e-5 both are below 2e-7 (measured 8e-8, 6e-8, 1.7e-7).
/// - The spectrum over 1000 periods at the classifier's rtol 1e-8 (980 averaged, a multiple of
///   n, from the same orbit point) against ln |μ_i| / n, sorted: the finite-time bound of the
///   linear response with the condition number κ of the n-period map's eigenbasis,
///   (2i − 1) ln κ / t, t the averaged time in periods.
///
/// Returns the spectrum, the reference and the two-trajectory estimate over the same 1000
/// periods (for docs/lyapunov.md).
fn check_periodic_orbit(case: &Case, n: usize, start: Option<State>) -> (Spectrum, Vec<f64>, f64) {
    let sim = match start {
        Some(y) => from_state(case, y, 20 * n),
        None => settled(case, 500),
    };
    let section = sample(&mut sim.clone(), 48).unwrap();
    assert_eq!(
        find_period(
            &section.points,
            ClassifySettings::default().period_tolerance,
            12
        ),
        Some(n),
        "period {n}"
    );
    let tight = with_rtol(case.settings, 1e-12);
    let mut orbit = restarted(&sim, tight);
    settle(&mut orbit, 20 * n).unwrap();
    let t1 = orbit.time() + n as f64 * case.forcing_period();
    let fd = flow_jacobian(&orbit, tight, t1, 3e-5);
    let flow = variational_jacobian(&orbit, tight, t1);
    let var = flow.tangent();
    let diff = rel_max_diff(&var, &fd);
    eprintln!(
        "η = {:.4}: {n}-period map, variational against differences {diff:.2e}, {} saltations",
        case.eta(),
        flow.saltation_count()
    );
    assert!(flow.saltation_count() >= 2, "impacts in the {n} periods");
    assert!(diff <= 1e-6, "{var} against {fd}");

    let (mu, kappa) = eigen(&fd);
    let mut reference: Vec<f64> = mu.iter().map(|m| m.norm().ln() / n as f64).collect();
    reference.sort_by(|a, b| b.total_cmp(a));
    assert_eq!(reference, period_map_exponents(&orbit, tight, n, 3e-5));
    let s = lyapunov_spectrum(&sim, case.settings, &SpectrumSettings::new(1000)).unwrap();
    assert_eq!(s.periods % n, 0);
    let mut exponents = s.exponents.clone();
    exponents.sort_by(|a, b| b.total_cmp(a));
    for (i, (l, r)) in exponents.iter().zip(&reference).enumerate() {
        let bound = (2 * i + 1) as f64 * kappa.ln() / s.periods as f64;
        eprintln!(
            "  λ{} = {l:.6} per period, ln|μ|/{n} = {r:.6}, bound {bound:.2e} (κ = {kappa:.2})",
            i + 1
        );
        assert!((l - r).abs() <= bound, "λ{} = {l} against {r}", i + 1);
    }
    let two = largest_lyapunov(&sim, case.settings, 1000, 1e-6).unwrap();
    eprintln!("  two-trajectory λ = {two:.6} per period");
    (s, reference, two)
}

/// Periodic impacting orbits with a known spectrum (their period maps, above): η = 1.15 with
/// the linear law (period 2, two impacts a period, `tests/analysis_classify.rs`), and the
/// Hertz law at η = 1.28 with docs/model.md's α = 5 s/m (docs/figures.md Fig. 7: period 1, one
/// impact a period) and with α = 0.2 s/m (issue 14's lead: period 2, three impacts in two
/// periods; from a stored state on it, [`HERTZ_P2`]).
#[test]
fn periodic_impacting_orbits_have_the_exponents_of_their_period_maps() {
    check_periodic_orbit(&misaligned(1.15), 2, None);
    let mut hertz = Case::default();
    hertz.params.misalignment = [0.8 * hertz.params.clearance, 0.0];
    hertz.set_eta(1.28);
    check_periodic_orbit(&hertz, 1, None);
    hertz.params.hunt_crossley_alpha = 0.2;
    check_periodic_orbit(&hertz, 2, Some(HERTZ_P2));
}

/// The variational equations against central differences of the flow over a stretch with
/// one contact: from 0.1 ms before an impact of the period-2 orbit (η = 1.15) to 0.1 ms after
/// the rotor leaves the race (the contact lasts ~0.5 ms, its onset and loss are events of the
/// tangent integration). Both at rtol 1e-12; the differences with step 1e-5 (their error below
/// 1e-7, as for the two-period map). Tolerance 1e-6 of the largest entry (measured 3.2e-8).
#[test]
fn variational_equations_match_finite_differences_across_a_contact() {
    let case = misaligned(1.15);
    let tight = with_rtol(case.settings, 1e-12);
    let orbit = restarted(&settled(&case, 500), tight);
    let (start, t_on) = before_event(&orbit, ContactEventKind::Onset, case.forcing_period(), 1e-4);
    let (_, t_off) = before_event(&start, ContactEventKind::Loss, case.forcing_period(), 0.0);
    let t1 = t_off + 1e-4;
    let flow = variational_jacobian(&start, tight, t1);
    let kinds: Vec<usize> = flow.saltations().iter().map(|s| s.event).collect();
    assert_eq!(kinds, [event::GAP, event::GAP], "one onset and one loss");
    let fd = flow_jacobian(&start, tight, t1, 1e-5);
    let diff = rel_max_diff(&flow.tangent(), &fd);
    eprintln!(
        "contact {:.3} ms: variational against differences {diff:.2e}; |Φ| = {:.3}",
        (t_off - t_on) * 1e3,
        fd.amax()
    );
    assert!(diff <= 1e-6, "{} against {fd}", flow.tangent());
}

/// |m − I|: the largest element of a 4 × 4 saltation matrix's difference from the identity.
fn off_identity(m: &DMatrix<f64>) -> f64 {
    (m - DMatrix::<f64>::identity(4, 4)).amax()
}

/// The saltation matrix S of an event against central differences across it: with M the
/// derivative of the flow over [t_e − τ, t_e + τ] through the event and Φ∓ those of the
/// single-mode flows over [t_e − τ, t_e] and [t_e, t_e + τ] (each mode's law alone, events
/// switched off, [`Frozen`]), M = Φ⁺ S Φ⁻, so S_fd = (Φ⁺)⁻¹ M (Φ⁻)⁻¹. τ = 20 µs, step 1e-5,
/// runs at rtol 1e-12.
fn saltation_by_differences(
    before: &Simulation,
    t_event: f64,
    tau: f64,
    settings: SolverSettings,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let states = tangent_states(before);
    let h = 1e-5;
    let (t0, t1) = (before.time(), t_event + tau);
    let m = flow_jacobian(before, settings, t1, h);
    // The mode before the event, the state at it, and the mode after.
    let rotor_minus = *before.system();
    let y_event = frozen_flow(&rotor_minus, settings, t0, *before.state(), t_event);
    let mut after = *before;
    after.advance_to(t_event + 0.1 * tau).unwrap();
    let rotor_plus = *after.system();
    assert_ne!(rotor_plus.mode, rotor_minus.mode, "the mode switched");
    let phi_minus = frozen_jacobian(
        &rotor_minus,
        &states,
        settings,
        (t0, *before.state()),
        t_event,
        h,
    );
    let phi_plus = frozen_jacobian(&rotor_plus, &states, settings, (t_event, y_event), t1, h);
    let s_fd = phi_plus.try_inverse().unwrap() * m * phi_minus.try_inverse().unwrap();
    // S from the tangent integration over the same stretch.
    let flow = variational_jacobian(before, settings, t1);
    (s_fd, flow.saltations()[0].matrix.clone())
}

/// At an impact (contact onset, η = 1.15) the vector field is continuous (N = kc δ = 0 at
/// δ = 0, friction μN = 0), so S = I up to the event's location: its residual δ at the located
/// time gives f⁺ − f⁻ = kc δ/m, S − I ≈ kc Δt/(m ω_n) ≈ 4e-9 for Δt = 1e-13 s. The
/// differences find the identity too, to their error: the three matrices' differences' error
/// (1e-7 each, above) amplified by (Φ±)⁻¹, about 1 over 20 µs: tolerance 1e-6 (measured:
/// S = I exactly here, the located onset having δ = 0 to rounding; |S_fd − I| = 9e-9).
#[test]
fn saltation_at_an_impact_is_the_identity_by_finite_differences() {
    let case = misaligned(1.15);
    let tight = with_rtol(case.settings, 1e-12);
    let orbit = restarted(&settled(&case, 500), tight);
    let tau = 2e-5;
    let (before, _) = before_event(&orbit, ContactEventKind::Onset, case.forcing_period(), tau);
    let mut probe = before;
    let seen = probe.system().event_total;
    probe.advance_to(before.time() + 2.0 * tau).unwrap();
    let t_event = probe.system().events_since(seen).next().unwrap().time;
    let (s_fd, s) = saltation_by_differences(&before, t_event, tau, tight);
    let (s_off, s_fd_off) = (off_identity(&s), off_identity(&s_fd));
    eprintln!("impact: |S − I| = {s_off:.2e}, |S_fd − I| = {s_fd_off:.2e}");
    let p = case.params;
    let bound =
        p.linear_stiffness / (p.mass * p.natural_frequency()) * 10.0 * tight.event_time_tolerance;
    assert!(s_off <= bound, "S = {s}");
    assert!((&s_fd - &s).amax() <= 1e-6, "S_fd = {s_fd}");
}

/// docs/model.md row 21: the rolling dry whip (e = 0, μ = 0.1, linear kc = 1e8 N/m, fixed
/// race, stick–slip law, Ω = 50 rad/s), started 1 % faster than row 10's slipping backward
/// whip; it sticks at t ≈ 0.0258 s and rolls from then on (`tests/model_race.rs`).
fn rolling_whip(rtol: f64) -> Simulation {
    let p = Parameters {
        eccentricity: 0.0,
        bearing: BearingParameters {
            friction_coefficient: 0.1,
            contact_law: ContactLaw::PiecewiseLinear,
            linear_stiffness: 1e8,
            friction_model: FrictionModel::StickSlip,
            ..Parameters::default().bearing
        },
        ..Parameters::default()
    };
    // The dry-whip orbit of row 21: ψ'/ω_n = −W and its radius (the studies' setup).
    let wn = p.natural_frequency();
    let w = -setup::backward_whirl_ratio(&p).expect("mu > 0");
    let r = p.clearance * setup::whirl_orbit_radius(&p, w).expect("kc stiff enough");
    let inputs = Inputs {
        drive_speed: Ramp::constant(50.0),
        ..Inputs::default()
    };
    let mut y = [0.0; state::COUNT];
    y[state::X] = r;
    y[state::VY] = -1.01 * w * wn * r;
    let settings = SolverSettings {
        rtol,
        ..SolverSettings::default()
    };
    Simulation::new(p, inputs, settings, 0.0, y).unwrap()
}

/// At a stick the vector field jumps (the friction drops from μN to the f* that holds
/// v_s' = −λ v_s, λ = 1000 1/s, docs/model.md 8.2), so S ≠ I: with n = ∇(d v_s), nᵀ S =
/// (nᵀf⁺ / nᵀf⁻) nᵀ and nᵀf⁺ = −λ d v_s = 0 at the stick: S removes the slip speed's
/// perturbation (a perturbed rotor sticks a little earlier or later, but sticks). The
/// differences across the stick (row 21's whip, τ = 20 µs, rtol 1e-12) give the same matrix to
/// 1e-6 (their error, as at the impact; measured 2.2e-9), and ∇v_s S to 1e-6 of |∇v_s| |S|
/// (measured 5.6e-11 against |∇v_s| |S| = 0.23).
#[test]
fn saltation_at_a_stick_matches_finite_differences() {
    let tight = with_rtol(SolverSettings::default(), 1e-12);
    let sim = rolling_whip(1e-12);
    let tau = 2e-5;
    let (before, t_event) = before_event(&sim, ContactEventKind::Stick, 0.05, tau);
    let (s_fd, s) = saltation_by_differences(&before, t_event, tau, tight);
    let s_off = off_identity(&s);
    eprintln!(
        "stick at {t_event:.6} s: |S − I| = {s_off:.3}, |S_fd − S| = {:.2e}\nS = {s}",
        (&s_fd - &s).amax()
    );
    assert!(s_off > 0.1, "the stick is not the identity");
    assert!((&s_fd - &s).amax() <= 1e-6 * s.amax(), "S_fd = {s_fd}");
    // ∇v_s in (x/c, y/c, vx/(cω_n), vy/(cω_n)) at the stick, by differences of v_s.
    let states = tangent_states(&before);
    let mut at = before;
    at.advance_to(t_event).unwrap();
    let slip = |y: &State| {
        let mut s = Simulation::new(*at.params(), *at.inputs(), tight, at.time(), *y).unwrap();
        s.advance_to(at.time()).unwrap();
        s.outputs().slip_velocity
    };
    let grad = DMatrix::from_fn(1, 4, |_, j| {
        let (k, sk) = states[j];
        let (mut yp, mut ym) = (*at.state(), *at.state());
        yp[k] += 1e-6 * sk;
        ym[k] -= 1e-6 * sk;
        (slip(&yp) - slip(&ym)) / 2e-6
    });
    let removed = (&grad * &s).amax();
    eprintln!("∇v_s = {grad}, ∇v_s S = {:.2e}", removed);
    assert!(removed <= 1e-6 * grad.amax() * s.amax());
}

/// The rolling whip's spectrum (row 21 after its stick, rtol 1e-10 as in that row): the
/// rolling orbit is a circle (e = 0, centred race), so the whirl angle is neutral: 0; the
/// radius rings and decays at d1/(2m) (m r'' = m (RΩ)²/r − k1 r − kc (r − c) − d1 r', row 21):
/// −d1/(2m) twice; and the slip speed decays at the stick law's λ = 1000 1/s
/// (`STICK_DRIFT_RATE`: f* holds v_s' = −λ v_s): −λ. Gram–Schmidt 64 times a period
/// (2π/50 s: e^{−λT} would be 1e-55, far below rounding), 40 periods (5 s) with the first two
/// (the stick at 0.026 s and the ringing's start) left out.
///
/// Tolerances: the ringing pair's two values oscillate about −d1/(2m) with the finite time
/// (as in the linear response: 0.062 1/s after 18 periods, 0.004 after 38); their mean is the
/// radial plane's area growth, which does not: 0.01 1/s (measured 7e-4). Each of the first
/// three to 0.1 1/s (0.7 % of d1/2m); λ to 1e-6 relative (v_s is an exact linear coordinate of
/// the sticking flow; measured 1e-12).
#[test]
fn rolling_whip_spectrum_is_neutral_radial_and_the_stick_drift() {
    let sim = rolling_whip(1e-10);
    let p = *sim.params();
    let mut settings = SpectrumSettings::new(40);
    settings.discard = Some(2);
    settings.intervals_per_period = 64;
    let s =
        lyapunov_spectrum(&sim, with_rtol(SolverSettings::default(), 1e-10), &settings).unwrap();
    let l = s.per_unit_time();
    let radial = -p.amb_damping / (2.0 * p.mass);
    let drift = -rotor_aux_bearing::model::system::STICK_DRIFT_RATE;
    eprintln!("rolling whip: λ = {l:?} 1/s; expected 0, {radial}, {radial}, {drift}");
    assert_eq!(s.saltations, 1, "the stick");
    assert!(l[0].abs() <= 0.1, "neutral whirl angle: {}", l[0]);
    assert!((l[1] - radial).abs() <= 0.1 && (l[2] - radial).abs() <= 0.1);
    assert!((0.5 * (l[1] + l[2]) - radial).abs() <= 0.01);
    assert!((l[3] - drift).abs() <= 1e-6 * drift.abs());
}

/// The two estimates along one trajectory: each period, a twin started 1e-6 (nondimensional)
/// from the tangent integration's state along its first Gram–Schmidt vector, and the twin's
/// reference from that state, integrated over the period; their separation's ln growth against
/// ln R_11 of the variational equations, on the chaotic orbits at η = 1.30 and 1.28 (~2 impacts
/// a period; η = 1.30 is strongly chaotic in every window of 200 over 5000 periods, η = 1.28
/// falls into a weakly chaotic phase, λ ≈ 0.1, after a few thousand periods, earlier or later
/// with the model's rounding, so only λ > 0.02 is asserted). With the twins at rtol 1e-10 the
/// two are one quantity: per period to 1e-3, on the mean to 1e-4 (the twin's finite-difference
/// error: its noise ~rtol/d0 = 1e-4 and its nonlinearity ~d0 = 1e-6; measured worst 1.0e-5 and
/// 2.2e-5, mean 6e-7 and 1.8e-6). With the twins at the classifier's rtol 1e-8 instead their
/// noise shows (printed).
fn paired_difference(eta: f64, rtol: f64, periods: usize) -> (f64, f64, f64) {
    let case = misaligned(eta);
    let sim = settled(&case, 500);
    let period = case.forcing_period();
    let t0 = sim.time();
    let mut flow = TangentFlow::new(&sim, case.settings, FD_STEP, 0);
    let states = flow.states().to_vec();
    let twins = with_rtol(case.settings, rtol);
    let d0 = 1e-6;
    let (mut mean, mut worst, mut variational) = (0.0, 0.0_f64, 0.0);
    let skip = 20;
    for k in 1..=periods {
        let (t, y) = (flow.time(), flow.state());
        let q1 = flow.tangent().column(0).into_owned();
        let mut yt = y;
        for (i, &(idx, sc)) in states.iter().enumerate() {
            yt[idx] += d0 * sc * q1[i];
        }
        let start = |y: State| Simulation::new(*sim.params(), *sim.inputs(), twins, t, y).unwrap();
        let (mut a, mut b) = (start(y), start(yt));
        flow.advance_to(t0 + k as f64 * period).unwrap();
        a.advance_to(flow.time()).unwrap();
        b.advance_to(flow.time()).unwrap();
        let growth = states
            .iter()
            .map(|&(i, sc)| ((b.state()[i] - a.state()[i]) / sc).powi(2))
            .sum::<f64>()
            .sqrt()
            / d0;
        let (q, r) = gram_schmidt(&flow.tangent());
        flow.set_tangent(&q);
        if k > skip {
            let diff = (r[0].ln() - growth.ln()).abs();
            mean += diff;
            worst = worst.max(diff);
            variational += r[0].ln();
        }
    }
    let n = (periods - skip) as f64;
    (mean / n, worst, variational / n)
}

#[test]
fn both_estimates_are_one_quantity_along_one_trajectory() {
    for eta in [1.30, 1.28] {
        let (mean, worst, lambda) = paired_difference(eta, 1e-10, 200);
        eprintln!(
            "η = {eta}, twins at rtol 1e-10: mean |Δ ln growth| {mean:.2e}, worst {worst:.2e} (λ = {lambda:.4})"
        );
        assert!(
            lambda > ClassifySettings::default().lyapunov_threshold,
            "chaotic: {lambda}"
        );
        assert!(mean <= 1e-4 && worst <= 1e-3);
        // The classifier's twins run at rtol 1e-8: their noise dominates (for
        // docs/lyapunov.md).
        let (mean, worst, _) = paired_difference(eta, 1e-8, 200);
        eprintln!(
            "η = {eta}, twins at rtol 1e-8: mean |Δ ln growth| {mean:.2e}, worst {worst:.2e}"
        );
    }
}

/// docs/figures.md's Hertz reading of Fig. 7 (issue 14's search): Hertz contact, Hunt–Crossley
/// α = 0.08 s/m (steel on steel), bearing offset `xs` (in c), η = 1.28, rtol 1e-10, as
/// `rotor-studies poincare --bearing-xs 0.75c --alpha 0.08 --eta 1.28 --rtol 1e-10`.
fn hertz_reading(xs: f64) -> Case {
    let mut case = Case::default();
    case.params.misalignment = [xs * case.params.clearance, 0.0];
    case.params.hunt_crossley_alpha = 0.08;
    case.settings.rtol = 1e-10;
    case.set_eta(1.28);
    case
}

/// docs/figures.md's chaotic cases, classified over 1000 sampled periods with each estimate:
/// both chaotic (λ above the classifier's 0.02 per period), the 0–1 test K > 0.9.
/// - linear contact: misaligned 0.8 c, kc = 1e8 N/m, η = 1.28 (Fig. 6: λ = 0.475 per period
///   two-trajectory, K = 0.998) and 1.30, after 500 periods at rtol 1e-8;
/// - Hertz (issue 14's search, docs/figures.md "η × offset"): α = 0.08 s/m, η = 1.28, after
///   1000 periods at rtol 1e-10, at the offsets it reports chaotic by both: 0.75 c (the
///   reading that reproduces Fig. 7: λ = 0.154, K = 0.985 there) and 0.70 c (0.163, 0.994).
///   Its third, 0.85 c (0.084, 0.988 there), is left out: on this branch's model the
///   variational λ over 1000 periods lies between the threshold and five times it, and its
///   confirmation over 10 000 periods gives 0.012, quasi-periodic (K = 0.991): weak chaos or
///   a torus that 1000 periods cannot settle (docs/lyapunov.md).
///
/// For the Fig. 7 reading also the whole variational spectrum over the same 1000 periods
/// (printed, for docs/lyapunov.md), its sum against the divergence plus Σ ln |det S| to 1e-6
/// relative (as in the sum test).
#[test]
fn the_chaotic_cases_are_chaotic_by_both_estimates() {
    let mut cases = Vec::new();
    for eta in [1.28, 1.30] {
        cases.push((format!("linear 0.8 c, η = {eta}"), misaligned(eta), 500));
    }
    for xs in [0.75, 0.70] {
        cases.push((
            format!("Hertz α = 0.08, {xs} c, η = 1.28"),
            hertz_reading(xs),
            1000,
        ));
    }
    for (label, case, transient) in cases {
        let after = settled(&case, transient);
        let section = sample(&mut after.clone(), 1000).unwrap();
        for method in [LyapunovMethod::Variational, LyapunovMethod::TwoTrajectory] {
            let settings = ClassifySettings {
                lyapunov_method: method,
                ..ClassifySettings::default()
            };
            let c = classify(&section, &after, case.settings, &settings).unwrap();
            eprintln!(
                "{label}, {}: {:?} λ = {:.4} K = {:.4}",
                method.label(),
                c.motion,
                c.lyapunov,
                c.k01
            );
            assert_eq!(c.motion, Motion::Chaotic, "{label} {method:?}: {c:?}");
            assert!(c.lyapunov > settings.lyapunov_threshold && c.k01 > 0.9);
        }
        if label.contains("0.75") {
            let s = lyapunov_spectrum(&after, case.settings, &SpectrumSettings::new(1000)).unwrap();
            let expected = s.divergence + s.saltation_log_det;
            eprintln!(
                "{label}: spectrum {:?} per period ({:?} 1/s), Σ = {:.9}, divergence + ln|det S| \
                 = {expected:.9}, {} saltations",
                s.exponents,
                s.per_unit_time(),
                s.sum(),
                s.saltations
            );
            assert!((s.sum() - expected).abs() <= 1e-6 * expected.abs());
        }
    }
}

/// The two estimates on independent stretches of the chaotic orbit at η = 1.30 (strongly
/// chaotic throughout, see [`paired_difference`]; η = 1.28's windows are printed by the
/// `lyapunov` bench, `-- windows`): ten windows of 200 periods, each from the simulation's
/// state at its start (the estimates' own reference trajectories part within ~50 periods, so
/// each window is a separate sample of the attractor). Both positive in every window; their
/// mean difference within three standard errors of the windows' differences (the spread
/// between windows, ~0.05 per period, is the finite-time exponent's own; measured difference
/// −0.025 ± 0.031, the two-trajectory mean the higher, as its noise bias would have it).
/// Printed for docs/lyapunov.md: both means.
#[test]
fn both_estimates_agree_on_the_chaotic_orbit_within_their_scatter() {
    let case = misaligned(1.30);
    let mut sim = settled(&case, 500);
    let (windows, len) = (10, 200);
    let mut diffs = Vec::new();
    let (mut var_sum, mut two_sum) = (0.0, 0.0);
    for _ in 0..windows {
        let var = lyapunov_spectrum(&sim, case.settings, &SpectrumSettings::new(len))
            .unwrap()
            .largest();
        let two = largest_lyapunov(&sim, case.settings, len, 1e-6).unwrap();
        assert!(
            var > 0.02 && two > 0.02,
            "chaotic in every window: {var}, {two}"
        );
        diffs.push(var - two);
        var_sum += var;
        two_sum += two;
        settle(&mut sim, len).unwrap();
    }
    let n = windows as f64;
    let mean = diffs.iter().sum::<f64>() / n;
    let sd = (diffs.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    let se = sd / n.sqrt();
    eprintln!(
        "η = 1.30 over {windows} × {len} periods: variational {:.4}, two-trajectory {:.4}, difference {mean:.4} ± {se:.4}",
        var_sum / n,
        two_sum / n
    );
    assert!(mean.abs() <= 3.0 * se);
}

/// A torus at η = 1.0318 (the misaligned linear case, from a stored state on it, [`TORUS`]: two
/// impacts a period, K ≈ 0; a chaotic attractor coexists, which runs at rtol 1e-10 from rest
/// reach). An invariant circle of the section map has λ1 = 0 exactly; a finite-time estimate
/// of it errs by O(1/t). The variational estimate over the classifier's 100 periods stays
/// below the chaos threshold 0.02 (measured −0.014), so the default classification is
/// quasi-periodic; over 1000 periods |λ1| ≤ 0.002 (the 1/t extrapolation of the 100-period
/// value is 1.1e-3; measured −8e-4), whatever the solver's tolerance (the torus continued at
/// rtol 1e-11). The two-trajectory estimate at its default separation 1e-6 depends on the
/// solver's noise: it finds the torus with the twins at rtol 1e-11 (to 0.002; measured 4e-4);
/// printed at rtol 1e-8 for docs/lyapunov.md, where it calls the torus chaotic.
#[test]
fn a_torus_is_quasi_periodic_by_the_variational_estimate() {
    let case = misaligned(1.0318);
    let after = from_state(&case, TORUS, 0);
    let section = sample(&mut after.clone(), 100).unwrap();
    let c = classified(&case, &section, &after);
    eprintln!(
        "η = 1.0318 over 100 periods: {:?} λ = {:.5} K = {:.3}",
        c.motion, c.lyapunov, c.k01
    );
    assert_eq!(c.motion, Motion::QuasiPeriodic);
    assert!(c.lyapunov.abs() < ClassifySettings::default().lyapunov_threshold);
    assert!(c.k01.abs() < 0.2, "the 0–1 test: regular");
    let long = lyapunov_spectrum(&after, case.settings, &SpectrumSettings::new(1000)).unwrap();
    let fine = with_rtol(case.settings, 1e-11);
    let torus = restarted(&after, fine);
    let long_fine = lyapunov_spectrum(&torus, fine, &SpectrumSettings::new(1000)).unwrap();
    let two_fine = largest_lyapunov(&torus, fine, 1000, 1e-6).unwrap();
    let two = largest_lyapunov(&after, case.settings, 1000, 1e-6).unwrap();
    eprintln!(
        "over 1000 periods: variational {:.5} (rtol 1e-8), {:.5} (1e-11); two-trajectory {two_fine:.5} (1e-11), {two:.5} (1e-8)",
        long.largest(),
        long_fine.largest()
    );
    for l in [long.largest(), long_fine.largest(), two_fine] {
        assert!(l.abs() <= 0.002, "λ1 = {l}");
    }
}

/// The variational estimate is the classifier's default, in every configuration: a compliant
/// mount (8 tangent states, 11 + 64 entries) fits the solver's 128-entry index set, so it no
/// longer falls back to two trajectories.
#[test]
fn the_variational_estimate_is_the_default_everywhere() {
    assert_eq!(
        ClassifySettings::default().lyapunov_method,
        LyapunovMethod::Variational
    );
    let case = misaligned(1.28);
    let sim = settled(&case, 10);
    let (_, used) =
        largest_exponent(&sim, case.settings, 20, &ClassifySettings::default()).unwrap();
    assert_eq!(used, LyapunovMethod::Variational);
    let mut compliant = case;
    compliant.params.mount = Mount::Compliant;
    let sim = settled(&compliant, 10);
    assert_eq!(tangent_states(&sim).len(), 8);
    assert_eq!(
        effective_method(&sim, LyapunovMethod::Variational),
        LyapunovMethod::Variational
    );
    let (lambda, used) =
        largest_exponent(&sim, compliant.settings, 20, &ClassifySettings::default()).unwrap();
    assert_eq!(used, LyapunovMethod::Variational);
    assert!(lambda.is_finite());
    // The largest configuration: compliant mount, rotating race, torque mode (d = 10, 111
    // states).
    compliant.params.race_model = rotor_aux_bearing::model::RaceModel::Rotating;
    compliant.set_torque_mode(0.0);
    let sim = settled(&compliant, 2);
    assert_eq!(tangent_states(&sim).len(), 10);
    let s = lyapunov_spectrum(&sim, compliant.settings, &SpectrumSettings::new(5)).unwrap();
    assert_eq!(s.exponents.len(), 10);
    assert!(
        s.exponents.iter().all(|l| l.is_finite()),
        "{:?}",
        s.exponents
    );
}

/// A compliant mount (docs/model.md §2: the bearing a mass mb on k2, d2; d = 8 tangent
/// states) without contact (AMB on, no gravity, η = 0.55: the orbit, 0.042 c, never reaches
/// the race): the tangent dynamics are linear with the constant 8 × 8 matrix A (rotor
/// x'' = −k1/m x − d1/m x', bearing xb'' = −k2/mb xb − d2/mb xb', in x and in y), so the
/// exponents per second are the real parts of A's eigenvalues: −ζω_n = −d1/(2m) four times
/// (the rotor) and −d2/(2mb) four times (the bearing, ζ_b = 0.30, underdamped), computed here
/// from A by nalgebra's eigenvalue solver.
///
/// Tolerance, the finite-time bound of the linear response test: A is block diagonal in the
/// rotor's and the bearing's coordinates, and the rotor's exponents lie above the bearing's by
/// 48 per period, so after the discarded periods the first four Gram–Schmidt vectors span the
/// rotor's coordinates and the last four the bearing's: |λ_i − Re μ_i| ≤ (2j − 1) ln κ / t,
/// j the index within the block and κ the condition of that block's eigenbasis in the
/// tangent's coordinates (x/c, v/(c ω_n)). The sum is tr A = −2 d1/m − 2 d2/mb exactly: to
/// 1e-6 relative (integration error, as in the linear response). Gram–Schmidt 16 times a
/// period: the bearing's directions shrink by e^{−48} over one period (T = 13 ms), far below
/// the tangent entries' absolute tolerance rtol (nominal 1), which would swamp them (once a
/// period gives −1448 1/s instead of −3623 for λ5; the first four are unaffected). Measured
/// within 3.4e-5 1/s (rotor) and 1e-2 1/s (bearing), Σ to 1e-8.
#[test]
fn compliant_mount_linear_response_has_the_eigenvalues_of_its_system_matrix() {
    let mut case = Case::default();
    case.params.mount = Mount::Compliant;
    case.set_eta(0.55);
    let p = case.params;
    let sim = settled(&case, 0);
    let states = tangent_states(&sim);
    assert_eq!(states.len(), 8);
    let mut settings = SpectrumSettings::new(1000);
    settings.intervals_per_period = 16;
    let s = lyapunov_spectrum(&sim, case.settings, &settings).unwrap();
    assert_eq!(s.saltations, 0, "no contact");
    let wn = p.natural_frequency();
    // One block in (x/c, v/(c ω_n)): x' = ω_n ṽ, ṽ' = −(k/m) x̃ / ω_n − (d/m) ṽ.
    let block =
        |k: f64, d: f64, m: f64| DMatrix::from_row_slice(2, 2, &[0.0, wn, -k / m / wn, -d / m]);
    let rotor = block(p.amb_stiffness, p.amb_damping, p.mass);
    let bearing = block(p.mount_stiffness, p.mount_damping, p.bearing_mass);
    // The 8 × 8 matrix in the order of `tangent_states`: x, y, vx, vy, xb, yb, vxb, vyb.
    let mut a = DMatrix::<f64>::zeros(8, 8);
    for (b, m) in [(0, &rotor), (4, &bearing)] {
        for axis in 0..2 {
            for i in 0..2 {
                for j in 0..2 {
                    a[(b + axis + 2 * i, b + axis + 2 * j)] = m[(i, j)];
                }
            }
        }
    }
    let mut expected: Vec<f64> = a.complex_eigenvalues().iter().map(|m| m.re).collect();
    expected.sort_by(|x, y| y.total_cmp(x));
    let t = s.periods as f64 * s.period;
    let l = s.per_unit_time();
    let (_, kappa_r) = eigen(&rotor);
    let (_, kappa_b) = eigen(&bearing);
    for (i, (li, ei)) in l.iter().zip(&expected).enumerate() {
        let (j, kappa) = if i < 4 {
            (i, kappa_r)
        } else {
            (i - 4, kappa_b)
        };
        let bound = (2 * j + 1) as f64 * kappa.ln() / t;
        eprintln!(
            "compliant linear: λ{} = {li:.6} 1/s, Re μ = {ei:.6}, bound {bound:.2e}",
            i + 1
        );
        assert!((li - ei).abs() <= bound, "λ{} = {li} against {ei}", i + 1);
    }
    assert!((expected[0] + p.amb_damping / (2.0 * p.mass)).abs() < 1e-9 * expected[0].abs());
    assert!(
        (expected[7] + p.mount_damping / (2.0 * p.bearing_mass)).abs() < 1e-9 * expected[7].abs()
    );
    let trace = -2.0 * p.amb_damping / p.mass - 2.0 * p.mount_damping / p.bearing_mass;
    let sum = s.sum() / s.period;
    eprintln!("compliant linear: Σλ = {sum:.6} 1/s against tr A = {trace:.6}");
    assert!((sum - trace).abs() <= 1e-6 * trace.abs());
}

/// A compliant mount in contact (the misaligned linear case, kc = 1e8 N/m, η = 1.28, ~2
/// impacts a period): the contact force depends on the rotor's position relative to the
/// bearing's and friction on the positions alone (slip friction), so in every mode
/// tr J = −2 d1/m − 2 d2/mb (the mount's damping included), and S = I at the onsets and
/// losses (the force is continuous): the exponents' sum is (−2 d1/m − 2 d2/mb) T per period.
/// Tolerances as for the fixed mount: the divergence quadrature to 1e-8 relative, the sum to
/// 1e-6 relative (the tangent's integration error).
///
/// And the variational equations against central differences of plain runs over one forcing
/// period with its impacts (step 3e-5 of (c, c ω_n), both at rtol 1e-12; tolerance 1e-6 of
/// the largest entry: the differences' own error, as for the fixed mount's period maps).
#[test]
fn compliant_mount_in_contact_sum_is_the_divergence_with_the_mount_damping() {
    let mut case = misaligned(1.28);
    case.params.mount = Mount::Compliant;
    let p = case.params;
    let sim = settled(&case, 100);
    let s = lyapunov_spectrum(&sim, case.settings, &SpectrumSettings::new(100)).unwrap();
    let exact = (-2.0 * p.amb_damping / p.mass - 2.0 * p.mount_damping / p.bearing_mass) * s.period;
    assert!(s.saltations > 100, "impacts: {}", s.saltations);
    assert_sum_is("compliant 1.28", &s, exact);

    let tight = with_rtol(case.settings, 1e-12);
    let start = restarted(&sim, tight);
    let t1 = start.time() + case.forcing_period();
    let flow = variational_jacobian(&start, tight, t1);
    let fd = flow_jacobian(&start, tight, t1, 3e-5);
    let diff = rel_max_diff(&flow.tangent(), &fd);
    eprintln!(
        "compliant 1.28, one period: variational against differences {diff:.2e}, {} saltations",
        flow.saltation_count()
    );
    assert!(flow.saltation_count() >= 1, "an impact in the period");
    assert!(diff <= 1e-6, "{} against {fd}", flow.tangent());
}

#[path = "support/oscillator.rs"]
mod oscillator;

/// The forced piecewise-linear oscillator's period-1 orbit (support/oscillator.rs: Shaw &
/// Holmes' soft-impact oscillator, one crossing onto the spring and one off it per period)
/// through the generic variational machinery (`VariationalFlow`, `renormalised_spectrum`),
/// against its closed-form reference: the orbit point by Newton's method on the closed-form
/// period map, the monodromy M = e^{A₀(T − t₂)} S₂ e^{A₁(t₂ − t₁)} S₁ e^{A₀ t₁} from the
/// pieces' closed-form matrix exponentials, the crossing times (bisection on the closed-form
/// solution) and the saltation matrices, itself checked against central differences of the
/// closed-form period map (which know nothing of saltation matrices). Returns the spectrum
/// per period, ln |μ_i| of M's eigenvalues, and the largest |S − I| met.
///
/// Tolerances: M against its differences to 1e-6 of its largest entry (the differences' h²
/// truncation and the bisection's rounding ε/h, both below 1e-7 at h = 1e-6: measured 2e-9
/// and 8e-9); the variational tangent over one period (rtol 1e-12) against M to 1e-8 of its
/// largest entry (J of a linear field by central differences is exact but for rounding,
/// 1e-10; the event located to the integration's tolerance; measured 2e-11 and 3e-11); the
/// saltation matrices met against the closed form's to 1e-8 (measured 0 and 2e-16); the
/// exponents over 400 periods at rtol 1e-10 against ln |μ_i|, the finite-time bound of the
/// rotor's period maps (2i − 1) ln κ / n, κ the condition of M's eigenbasis, n the averaged
/// periods (measured 1.7e-5 where κ = 208, the Gram–Schmidt directions still turning by
/// e^{−0.25 k} after the 20 discarded periods, and 3e-9 where κ = 7.9); their sum against
/// ln |det M| to 1e-8 relative (the integration error; measured below 1e-10).
fn check_oscillator(osc: oscillator::Oscillator) -> (Spectrum, Vec<f64>, f64) {
    use nalgebra::Vector2;
    use oscillator::{monodromy, monodromy_by_differences, period_map, periodic_point};
    use rotor_studies::analysis::lyapunov::{renormalised_spectrum, FlowStart, VariationalFlow};
    let period = osc.period();
    let mut guess = Vector2::new(-0.1, 0.0);
    for _ in 0..300 {
        guess = period_map(&osc, 0.0, guess).end;
    }
    let z = periodic_point(&osc, 0.0, guess);
    let map = period_map(&osc, 0.0, z);
    assert!((map.end - z).amax() < 1e-12, "period-1 orbit");
    assert_eq!(map.crossings.len(), 2, "one contact a period");
    let m = monodromy(&osc, 0.0, z);
    let m_fd = monodromy_by_differences(&osc, 0.0, z, 1e-6);
    let fd_diff = (m - m_fd).amax() / m.amax();
    let mu = m.complex_eigenvalues();
    let mut reference: Vec<f64> = mu.iter().map(|c| c.norm().ln()).collect();
    reference.sort_by(|a, b| b.total_cmp(a));
    let (_, kappa) = eigen(&DMatrix::from_column_slice(2, 2, m.as_slice()));
    eprintln!(
        "oscillator ζ = {}, ζ_c = {}, β = {}, ω = {}: orbit point {:?}, crossings {:?}, μ = {:?}, \
         ln|μ| = {reference:?}, κ = {kappa:.2}; closed-form M against its differences {fd_diff:.1e}",
        osc.zeta,
        osc.zeta_contact,
        osc.beta,
        osc.omega,
        z.as_slice(),
        map.crossings,
        mu.as_slice()
    );
    assert!(fd_diff <= 1e-6);
    assert!(
        reference[0] < -0.05,
        "a stable orbit, which the integration follows"
    );

    let start = |rtol: f64| FlowStart {
        time: 0.0,
        state: [z[0], z[1]],
        quadratures: [0.0],
        state_nominal: [1.0, 1.0],
        quadrature_nominal: [1.0],
        solver: SolverSettings {
            rtol,
            ..SolverSettings::default()
        },
        fd_step: FD_STEP,
        keep: 4,
    };
    let system = oscillator::Oscillator {
        contact: z[0] > 0.0,
        ..osc
    };
    let dofs = [(0, 1.0), (1, 1.0)];
    let mut flow = VariationalFlow::<_, 2, 1, 1, 2, 6, 2>::new(system, dofs, &start(1e-12));
    flow.advance_to(period).unwrap();
    let w = flow.tangent();
    let m_dyn = DMatrix::from_column_slice(2, 2, m.as_slice());
    let var_diff = (&w - &m_dyn).amax() / m_dyn.amax();
    assert_eq!(flow.saltation_count(), 2);
    let mut salt_diff = 0.0_f64;
    let mut largest = 0.0_f64;
    for (s, (&tc, &(zc, before))) in flow
        .saltations()
        .iter()
        .zip(map.crossings.iter().zip(&map.at_crossings))
    {
        let exact = oscillator::saltation(&osc, tc, zc, before);
        let exact = DMatrix::from_column_slice(2, 2, exact.as_slice());
        salt_diff = salt_diff.max((&s.matrix - &exact).amax());
        largest = largest.max(s.deviation_from_identity());
        assert!(
            (s.time - tc).abs() < 1e-9 * period,
            "{} against {tc}",
            s.time
        );
    }
    eprintln!(
        "  variational tangent over one period against M {var_diff:.1e}; saltations against the \
         closed form {salt_diff:.1e}, largest |S − I| {largest:.3}"
    );
    assert!(var_diff <= 1e-8, "{w} against {m_dyn}");
    assert!(salt_diff <= 1e-8);

    let mut flow = VariationalFlow::<_, 2, 1, 1, 2, 6, 2>::new(system, dofs, &start(1e-10));
    let s = renormalised_spectrum(&mut flow, 0.0, period, &SpectrumSettings::new(400)).unwrap();
    for (i, (l, r)) in s.exponents.iter().zip(&reference).enumerate() {
        let bound = (2 * i + 1) as f64 * kappa.ln() / s.periods as f64;
        eprintln!(
            "  λ{} = {l:.9} per period, ln|μ| = {r:.9}, |Δ| = {:.1e}, bound {bound:.1e}",
            i + 1,
            (l - r).abs()
        );
        assert!((l - r).abs() <= bound, "λ{} = {l} against {r}", i + 1);
    }
    let log_det = m.determinant().abs().ln();
    eprintln!(
        "  Σλ = {:.10}, ln|det M| = {log_det:.10}, divergence + ln|det S| = {:.10}",
        s.sum(),
        s.divergence + s.saltation_log_det
    );
    assert!((s.sum() - log_det).abs() <= 1e-8 * log_det.abs());
    (s, reference, largest)
}

/// The continuous case (ζ_c = ζ = 0.05, β = 30, F = 1, ω = 1.12): the vector field is
/// continuous at x = 0, S = I, and the multipliers are real (−0.665, −0.858), so the two
/// exponents differ (−0.407, −0.154 per period) and the check is not the divergence alone
/// (with a complex pair both would be ln √det M = −ζT).
/// And a discontinuous one (ζ = 0.05, ζ_c = 0.2 on the spring, β = 4, ω = 0.9): the damping
/// force jumps at the crossings, S ≠ I (|S − I| = 2 |ζ_c − ζ| = 0.3), multipliers −0.374 and
/// −0.734. No published Lyapunov exponent of such an orbit was found to reproduce (docs/
/// lyapunov.md); the reference is the closed form.
#[test]
fn a_piecewise_linear_oscillator_has_the_exponents_of_its_closed_form_monodromy() {
    let continuous = oscillator::Oscillator {
        zeta: 0.05,
        zeta_contact: 0.05,
        beta: 30.0,
        force: 1.0,
        omega: 1.12,
        contact: false,
    };
    let (_, _, largest) = check_oscillator(continuous);
    assert!(
        largest < 1e-6,
        "S = I where the field is continuous: {largest}"
    );
    let jump = oscillator::Oscillator {
        zeta_contact: 0.2,
        beta: 4.0,
        omega: 0.9,
        ..continuous
    };
    let (_, _, largest) = check_oscillator(jump);
    assert!(
        (largest - 0.3).abs() < 1e-6,
        "|S − I| = 2 |ζ_c − ζ|: {largest}"
    );
}
