//! The stress tests of the real FMU through its C ABI (the cdylib cargo builds next to this
//! test, loaded with `dlopen` by `fmi_harness`): the glue's suite of every FMU library
//! (`fmi_harness::suite::stress`: eight instances on eight threads bit for bit, also through
//! FMU states, steps past the stop time or off the communication point, NULL for every
//! pointer argument and the component, odd instance names, log categories, `%` in messages,
//! and `memcheck_workload`, what `scripts/valgrind.sh` runs under valgrind; through FMI 2.0
//! and FMI 3.0) on this library's scenario, and then this model's own:
//!
//! - a solver failure produced by the physics (a contact too stiff for the step size) is an
//!   fmi2Discard at the last successful time, and the instance can be reset and reused;
//! - the bugs the fuzz test found: finite outputs at a tiny drive speed and an overflowing
//!   start state, a hopeless step discarded quickly.
//!
//! Run with `cargo test --release --test fmi2_stress`.

mod subject;

use fmi_harness::fmi2::*;
use rotor_aux_bearing::interface::vr;
use subject::{CLEARANCE, ROTOR};

const H: f64 = 1e-4;
const LAST_SUCCESSFUL_TIME: fmi2StatusKind = fmi2StatusKind_fmi2LastSuccessfulTime;
const DO_STEP_STATUS: fmi2StatusKind = fmi2StatusKind_fmi2DoStepStatus;
const TERMINATED: fmi2StatusKind = fmi2StatusKind_fmi2Terminated;

fmi_harness::stress_suite!(subject::SUBJECT);

/// Default parameters, Ω = 857 rad/s, released at x = 0.9 c, initialized at t = 0.
fn touchdown(name: &str) -> Fmu {
    subject::SUBJECT.scenario_instance(name)
}

/// Every output (bits) after each of `n` steps of `H` from `t`.
fn run(f: &Fmu, mut t: f64, n: usize) -> Vec<Vec<u64>> {
    (0..n)
        .map(|i| {
            assert_eq!(
                f.do_step(t, H),
                OK,
                "step {i} at t = {t}: {:#?}",
                f.log.take()
            );
            t += H;
            output_bits(f, rotor_aux_bearing::interface::VARIABLES)
        })
        .collect()
}

/// The touchdown scenario with a contact so stiff (kc = 1e40 N/m, linear law, rtol 1e-12) that
/// the contact period √(m/kc) ≈ 2e-20 s lies far below the smallest step the integrator may
/// take (1e-14 · max(t, 1e-3) s): the first contact cannot be integrated.
#[test]
fn a_contact_too_stiff_to_integrate_is_a_discard_at_the_last_successful_time_and_reset_recovers() {
    let reference = run(&touchdown("reference"), 0.0, 100);

    let f = ROTOR.instantiate("stiff", false);
    assert_eq!(f.set_debug_logging(true, &["logStatusDiscard"]), OK);
    assert_eq!(
        f.set_real(
            &[
                vr::DRIVE_OMEGA,
                vr::ROTOR_X,
                vr::CONTACT_KC,
                vr::SOLVER_RTOL
            ],
            &[857.0, 0.9 * CLEARANCE, 1e40, 1e-12]
        ),
        OK,
        "{:#?}",
        f.log.take()
    );
    assert_eq!(f.set_integer(&[vr::CONTACT_LAW], &[1]), OK);
    f.initialize();
    let mut t = 0.0;
    let mut status = OK;
    let mut steps = 0;
    while status == OK && steps < 2000 {
        status = f.do_step(t, H);
        if status == OK {
            t += H;
            steps += 1;
            assert_eq!(f.integer(vr::CONTACT_COUNT), 0, "a contact was integrated");
        }
    }
    assert_eq!(status, DISCARD, "after {steps} steps: {:#?}", f.log.take());
    let (s, last) = f.real_status(LAST_SUCCESSFUL_TIME);
    assert_eq!(s, OK);
    assert!(
        t <= last && last < t + H,
        "last successful time {last} in [{t}, {})",
        t + H
    );
    let r = f.expect_one(
        DISCARD,
        &[
            "fmi2DoStep",
            &format!("last successful time {last:?}"),
            "could not be completed",
        ],
    );
    assert!(
        r.message.contains("too small") || r.message.contains("Zeno"),
        "{r:?}"
    );
    assert_eq!(f.status(DO_STEP_STATUS), (OK, DISCARD));
    assert_eq!(f.boolean_status(TERMINATED), (OK, 0));
    // The state is the one at the last successful time: at the clearance circle, finite.
    let (s, x) = f.get_real(&[vr::ROTOR_X, vr::ROTOR_Y, vr::CONTACT_PENETRATION]);
    assert_eq!(s, OK);
    assert!(x.iter().all(|v| v.is_finite()), "{x:?}");
    let r = x[0].hypot(x[1]);
    assert!((r - CLEARANCE).abs() < 1e-3 * CLEARANCE, "r = {r}");
    // Stepping on is illegal; reset and the default run is the reference, bit for bit.
    assert_eq!(f.do_step(last, H), ERROR);
    f.expect_one(ERROR, &["fmi2DoStep", "illegal call sequence"]);
    assert_eq!(f.reset(), OK);
    assert_eq!(f.set_real(&[vr::DRIVE_OMEGA], &[857.0]), OK);
    assert_eq!(f.set_real(&[vr::ROTOR_X], &[0.9 * CLEARANCE]), OK);
    f.initialize();
    let again = run(&f, 0.0, 100);
    assert!(again == reference, "after reset");
}

/// Zeno with this model, tried physically: the rotor dropped from the centre (AMB off,
/// gravity on, no spin, no friction) onto an extremely stiff linear contact (kc = 1e21 N/m,
/// contact period ~6e-11 s). It does not chatter: the linear law `N = kc δ` has no damping,
/// so every impact is elastic and the rotor bounces back to the same height (13 contacts in
/// 0.2 s). The Hertz law's Hunt–Crossley damping gives a restitution 1 − O(α v) that tends
/// to 1 as the impact velocity falls, so bounce heights shrink only algebraically; and any
/// compliant law brings the rotor to rest *in* contact (penetration m g / k) after finitely
/// many events, the shortest interval being of the order √(m/k). The solver's Zeno check (100
/// consecutive event intervals below 1e-9 s) is therefore not reachable physically with these
/// laws; the solver's own tests cover it. This test asserts only the contract: every step
/// completes or is a Discard — never a hang, an Error or a crash.
#[test]
fn a_drop_onto_an_extremely_stiff_contact_is_a_discard_or_completes() {
    let f = ROTOR.instantiate("zeno", false);
    assert_eq!(f.set_debug_logging(true, &["logStatusDiscard"]), OK);
    assert_eq!(f.set_boolean(&[vr::AMB_ACTIVE], &[false]), OK);
    assert_eq!(
        f.set_real(
            &[vr::DRIVE_OMEGA, vr::CONTACT_KC, vr::CONTACT_MU, vr::GRAVITY],
            &[0.0, 1e21, 0.0, 9.81]
        ),
        OK
    );
    assert_eq!(f.set_integer(&[vr::CONTACT_LAW], &[1]), OK);
    f.initialize();
    let mut t = 0.0;
    for _ in 0..200 {
        match f.do_step(t, 1e-3) {
            OK => t += 1e-3,
            DISCARD => {
                let r = f.expect_one(DISCARD, &["fmi2DoStep", "last successful time"]);
                eprintln!("{}", r.message);
                assert_eq!(f.reset(), OK);
                return;
            }
            s => panic!("status {s}: {:#?}", f.log.take()),
        }
    }
    eprintln!(
        "0.2 s completed with {} contacts",
        f.integer(vr::CONTACT_COUNT)
    );
}

// ----- bugs found by the fuzz test (tests/fmi2_fuzz.rs) ------------------------------------

/// An instance the glue accepted into StepComplete must report finite outputs. With a drive
/// speed that is a denormal (finite, accepted), `whirl.ratio = whirl.speed / drive.Omega`
/// overflows to inf: `src/model/outputs.rs` guards only `drive_speed != 0.0`.
#[test]
fn whirl_ratio_is_finite_for_a_tiny_drive_speed() {
    let f = ROTOR.instantiate("whirl", false);
    assert_eq!(
        f.set_real(
            &[vr::DRIVE_OMEGA, vr::ROTOR_X, vr::ROTOR_VY],
            &[5e-324, 1e-4, 1e-2]
        ),
        OK
    );
    f.initialize();
    let ratio = f.real(vr::WHIRL_RATIO);
    assert!(ratio.is_finite(), "whirl.ratio = {ratio}");
    assert_eq!(f.do_step(0.0, H), OK);
    let ratio = f.real(vr::WHIRL_RATIO);
    assert!(ratio.is_finite(), "whirl.ratio = {ratio} after a step");
}

/// `fmi2ExitInitializationMode` accepts start states whose outputs overflow (rotor.x = 1e200:
/// |p| = hypot overflows in the squared norm → contact.penetration = inf; amb.forceX = -k x =
/// -inf for x = 1e303), so the instance sits in StepComplete reporting inf. Either the
/// start state is refused (fmi2Error naming rotor.x and the value) or the outputs are finite.
#[test]
fn a_start_state_with_overflowing_outputs_is_refused_or_reports_finite_values() {
    for x in [1e200, 1e303] {
        let f = ROTOR.instantiate("overflow", false);
        assert_eq!(f.set_real(&[vr::ROTOR_X], &[x]), OK);
        assert_eq!(f.setup(None, 0.0, None), OK);
        assert_eq!(f.enter_init(), OK);
        if f.exit_init() == ERROR {
            f.expect_one(ERROR, &["fmi2ExitInitializationMode", "rotor.x"]);
            continue;
        }
        let (reals, _, _) = output_vrs(rotor_aux_bearing::interface::VARIABLES);
        let (s, values) = f.get_real(&reals);
        assert_eq!(s, OK);
        let bad: Vec<(u32, f64)> = reals
            .iter()
            .copied()
            .zip(values)
            .filter(|(_, v)| !v.is_finite())
            .collect();
        assert!(
            bad.is_empty(),
            "rotor.x = {x:e}: non-finite outputs {bad:?}"
        );
    }
}

/// Found by the fuzz test (seed 0x5EED, sequence 713): an AMB force of 1.27e13 N makes one
/// 1.9 ms step spend several seconds (5.7–9.6 s measured on 2 shared cores) before the
/// Discard. The integrator keeps stepping with ever smaller steps up to its 10^7-step cap
/// (`SolverSettings::max_steps`, src/solver/dopri5.rs:80) for a step no importer would wait
/// for. The contract holds (a Discard, then reset works); the time was the problem, so the
/// FMU now gives each step a budget of steps in proportion to its length.
#[test]
fn a_hopeless_step_is_discarded_quickly() {
    let f = ROTOR.instantiate("hopeless", false);
    assert_eq!(f.set_debug_logging(true, &["logStatusDiscard"]), OK);
    assert_eq!(f.set_real(&[vr::AMB_FY], &[1.2658754635417518e13]), OK);
    f.initialize();
    let s = f.do_step(0.0, 1.8883785848636202e-3);
    let records = f.log.take();
    assert_eq!(s, DISCARD);
    assert_eq!(f.reset(), OK);
    // The budget is in steps (a time bound would depend on the machine): 10^5 + h / 10 ns.
    let budget = (1e5 + 1.8883785848636202e-3 / 1e-8) as u64;
    assert!(
        records.iter().any(|r| r
            .message
            .contains(&format!("more than {budget} integrator steps"))),
        "the Discard names the step budget {budget}: {records:#?}"
    );
}
