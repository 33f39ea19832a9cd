//! The drop study (issue 12, docs/touchdown.md section 5): the levitated start is the AMB's
//! steady state, a balanced rotor's drop gives the free-fall and Hertz-impact figures of
//! closed form, backward whirl counts only once sustained, and `rotor-studies drop` writes its
//! table, resumes an interrupted sweep to the same table and refuses a changed set-up.

use std::path::{Path, PathBuf};

mod common;
use common::*;

use rotor_aux_bearing::model::system::state;
use rotor_aux_bearing::model::{DriveMode, FrictionModel, RaceModel, BACKWARD_WHIRL_RATIO};
use rotor_studies::analysis::drop::{
    self, backward_whirl_onset, DropFigures, DropPoint, DropRun, DropSpec, FIGURE_COLUMNS,
};
use rotor_studies::analysis::history::Sample;
use rotor_studies::analysis::touchdown::Ending;
use rotor_studies::analysis::Case;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The drop's defaults of the command: gravity on, η = 1.5 (docs/touchdown.md section 5).
fn drop_case() -> Case {
    let mut case = Case::default();
    case.params.gravity = 9.81;
    case.set_eta(1.5);
    case
}

/// docs/model.md row 2: the steady unbalance response of the AMB, radius
/// e η² / √((1 − η²)² + (2ζη)²) about the static sag m g / k1. The drop starts on it, so over
/// the levitated phase (0.05 s, 10 forcing periods at η = 1.5) every sample keeps that radius
/// about the sagged centre: 1e-6 rel (the integrator's rtol is 1e-8). At η = 1 the orbit
/// would be e / (2ζ) = 2.8 c: refused, saying so.
#[test]
fn the_levitated_start_is_the_steady_unbalance_orbit() {
    let case = drop_case();
    let p = &case.params;
    let (eta, zeta) = (case.eta(), p.damping_ratio());
    let amplitude = p.eccentricity * eta * eta
        / ((1.0 - eta * eta).powi(2) + (2.0 * zeta * eta).powi(2)).sqrt();
    let sag = p.mass * p.gravity / p.amb_stiffness;
    let spec = DropSpec {
        t_fail: 0.05,
        duration: 0.001,
        speed_after: 0.001,
        ..DropSpec::default()
    };
    let run = drop::run(&case, &spec).unwrap();
    let c = p.clearance;
    let levitated: Vec<&Sample> = run
        .record
        .samples
        .iter()
        .filter(|s| s.t <= spec.t_fail)
        .collect();
    assert!(levitated.len() > 600, "{} samples", levitated.len());
    for s in levitated {
        let r = (s.x * c).hypot(s.y * c + sag);
        assert!(
            rel(r, amplitude) < 1e-6,
            "t = {}: radius {r:e} m about the sag against {amplitude:e} m",
            s.t
        );
        assert!(!s.in_contact);
    }
    let mut resonant = case;
    resonant.set_eta(1.0);
    let err = drop::run(&resonant, &spec).unwrap_err();
    assert!(
        err.contains("touches the race") && err.contains("2.8"),
        "{err}"
    );
}

/// A balanced, frictionless, undamped drop (e = 0, μ = 0, α = 0) from the levitated rest at
/// the sag s = m g / k1: free fall through c − s, so the first impact comes at
/// t_fail + √(2 (c − s) / g) with δ' = √(2 g (c − s)) (the integrator is exact on the
/// parabola; the event location to 1e-13 s: 1e-9 rel, measured 2e-14), and the Hertz contact
/// stops it where the energy m g (c − s + δ) = (2/5) kH δ^{5/2}, N = kH δ^{3/2} (rtol 1e-10:
/// 1e-7 rel, measured 1e-8). Only this impact falls in the run; no heat, the drive holds Ω,
/// the fixed race stays still and never rolls, no whirl. With t_fail = 0 and 0.01 s.
#[test]
fn a_balanced_drop_falls_through_the_gap_and_stops_on_the_hertz_spring() {
    let mut case = drop_case();
    case.params.eccentricity = 0.0;
    case.params.friction_coefficient = 0.0;
    case.params.hunt_crossley_alpha = 0.0;
    case.settings.rtol = 1e-10;
    let p = case.params;
    let (m, g, kh) = (p.mass, p.gravity, p.hertz_stiffness);
    let gap = p.clearance - m * g / p.amb_stiffness;
    let t_fall = (2.0 * gap / g).sqrt();
    let v = (2.0 * g * gap).sqrt();
    let mut delta = (m * g * gap / (0.4 * kh)).powf(0.4);
    for _ in 0..50 {
        let f = 0.4 * kh * delta.powf(2.5) - m * g * (gap + delta);
        delta -= f / (kh * delta.powf(1.5) - m * g);
    }
    let force = kh * delta.powf(1.5);
    for t_fail in [0.0, 0.01] {
        let spec = DropSpec {
            t_fail,
            duration: 0.011,
            speed_after: 0.005,
            ..DropSpec::default()
        };
        let run = drop::run(&case, &spec).unwrap();
        let f = run.figures;
        assert!(rel(f.impact_time.unwrap(), t_fall) < 1e-9, "{f:?}");
        let onset = run.record.events.first().unwrap();
        assert!(rel(onset.time, t_fail + t_fall) < 1e-9, "{onset:?}");
        assert!(rel(f.impact_velocity.unwrap(), v) < 1e-9, "{f:?}");
        assert!(
            rel(f.max_penetration, delta) < 1e-7,
            "δmax {f:?} vs {delta}"
        );
        assert!(
            rel(f.impact_force.unwrap(), force) < 1e-7,
            "{f:?} vs {force}"
        );
        assert!(rel(f.peak_force, force) < 1e-7, "{f:?} vs {force}");
        assert_eq!(f.onsets, 1);
        assert_eq!((f.heat, f.race_drag), (0.0, 0.0));
        assert_eq!((f.rolling_time, f.whirl_time), (None, None));
        assert_eq!(f.after_time, 0.005);
        assert_eq!(f.speed_after, case.inputs.drive_speed.value);
        assert_eq!(f.race_speed_after, 0.0);
        assert_eq!(f.events_lost, 0);
        // the failure is a sample, the rotor at rest at the sag there
        let at_fail = run.record.samples.iter().find(|s| s.t == t_fail).unwrap();
        assert!((at_fail.y * p.clearance + m * g / p.amb_stiffness).abs() < 1e-15);
        assert!(at_fail.vx == 0.0 && at_fail.vy.abs() < 1e-12);
    }
}

/// The drop in torque mode: the drive holds Ω until the failure, zero torque after it.
fn torque_spec(duration: f64) -> DropSpec {
    DropSpec {
        drive_mode: drop::DriveMode::Torque,
        duration,
        speed_after: duration,
        ..DropSpec::default()
    }
}

/// The balance of docs/model.md 8.3 at the end of a drop: its residual against the largest of
/// its terms (the change of E since the start, with the AMB spring's energy that left it at
/// the failure booked into the reference, the works and the dissipations; E itself holds
/// ½ I_p Ω², whose size says nothing about the balance).
fn balance_ratio(run: &DropRun) -> f64 {
    let sim = &run.record.end;
    let b = sim.energy_balance();
    let largest = b.largest_term();
    assert!(largest > 0.0);
    b.residual.abs() / largest
}

/// A balanced rotor (e = 0) dropped in torque mode on the fixed race (μ = 0.015, rtol 1e-10)
/// bounces and settles on the race, where it slips at R Ω, so that the friction μ N at the
/// radius R is the only torque: I_p Ω' = −μ N R with N = m g / √(1 + μ²) (docs/model.md row 17;
/// the rotor leans by atan μ). Ω' by a straight-line fit over the last 0.5 s of a 1 s drop, in
/// which there is no contact onset: 1e-3 rel. Until the failure the drive holds Ω (speed mode:
/// every sample before it has the drive speed), from it on Ω is the state and falls; the
/// figure "speed after 1 s" is the last sample's Ω, below the drive speed by about 4.8 rad/s.
/// The run's energy balance closes to 1e-6 of its largest term (row 20's tolerance).
#[test]
fn a_balanced_drop_in_torque_mode_spins_down_at_the_friction_rate() {
    let mut case = drop_case();
    case.params.eccentricity = 0.0;
    case.settings.rtol = 1e-10;
    let p = case.params;
    let spec = torque_spec(1.0);
    let run = drop::run(&case, &spec).unwrap();
    let f = run.figures;
    let samples = &run.record.samples;
    let omega0 = case.inputs.drive_speed.value;
    assert!(samples
        .iter()
        .filter(|s| s.t <= spec.t_fail)
        .all(|s| s.omega == omega0));
    assert_eq!(run.record.end.params().drive_mode, DriveMode::Torque);
    let tail: Vec<&Sample> = samples
        .iter()
        .filter(|s| s.t >= spec.t_fail + 0.5)
        .collect();
    assert!(tail.iter().all(|s| s.in_contact), "settled on the race");
    assert_eq!(
        tail.first().unwrap().contact_count,
        tail.last().unwrap().contact_count,
        "no onset in the window"
    );
    let n = tail.len() as f64;
    let (mt, mo) = (
        tail.iter().map(|s| s.t).sum::<f64>() / n,
        tail.iter().map(|s| s.omega).sum::<f64>() / n,
    );
    let slope = tail
        .iter()
        .map(|s| (s.t - mt) * (s.omega - mo))
        .sum::<f64>()
        / tail.iter().map(|s| (s.t - mt).powi(2)).sum::<f64>();
    let mu = p.friction_coefficient;
    let normal = p.mass * p.gravity / (1.0 + mu * mu).sqrt();
    let expected = -mu * normal * p.contact_radius / p.polar_inertia;
    assert!(
        rel(slope, expected) < 1e-3,
        "Ω' = {slope} rad/s² against −μ N R / I_p = {expected}"
    );
    let last = samples.last().unwrap();
    assert_eq!(f.speed_after, last.omega);
    assert_eq!(last.omega, run.record.end.state()[state::OMEGA]);
    assert!(
        omega0 - f.speed_after > 4.0 && omega0 - f.speed_after < 6.0,
        "{f:?}"
    );
    assert_eq!(f.ending, Ending::Resting);
    let ratio = balance_ratio(&run);
    assert!(
        ratio <= 1e-6,
        "balance residual {ratio:.3e} of the largest term"
    );
    eprintln!(
        "torque-mode balanced drop: Omega' = {slope:.6} against {expected:.6} rad/s2 (rel {:.2e}); Omega after 1 s {:.4}; balance {ratio:.2e}",
        rel(slope, expected),
        f.speed_after
    );
}

/// The default drop (e = 2.92e-5 m) in torque mode on both races, and with the drive failing
/// later than the AMB (--drive-fail): the energy balance of the run (the AMB's failure, the
/// drive's switch to torque mode, the bounces, the race's spin-up) closes to 1e-6 of its
/// largest term (docs/model.md row 20's tolerance); Ω is the drive speed until the drive
/// fails and falls after it; the friction heat differs from the speed-mode drop's. rtol 1e-10
/// as row 20's (at the default 1e-8 the ratio is 4e-7 to 1.3e-6: in speed mode the drive's
/// work is integrated without steering the step, docs/model.md 8.3).
#[test]
fn the_energy_balance_of_a_torque_mode_drop_closes() {
    for (race, drive_fail) in [
        (RaceModel::Fixed, None),
        (RaceModel::Rotating, None),
        (RaceModel::Rotating, Some(0.1)),
    ] {
        let mut case = drop_case();
        case.params.race_model = race;
        case.settings.rtol = 1e-10;
        let spec = DropSpec {
            drive_fail,
            ..torque_spec(0.3)
        };
        let run = drop::run(&case, &spec).unwrap();
        let ratio = balance_ratio(&run);
        assert!(
            ratio <= 1e-6,
            "{race:?} {drive_fail:?}: balance {ratio:.3e}"
        );
        let omega0 = case.inputs.drive_speed.value;
        let t_drive = spec.drive_fail_time();
        let samples = &run.record.samples;
        assert!(samples
            .iter()
            .filter(|s| s.t <= t_drive)
            .all(|s| s.omega == omega0));
        assert!(run.figures.speed_after < omega0, "{:?}", run.figures);
        let speed = drop::run(
            &case,
            &DropSpec {
                drive_mode: drop::DriveMode::Speed,
                drive_fail: None,
                ..spec
            },
        )
        .unwrap();
        assert_eq!(speed.figures.speed_after, omega0);
        assert_ne!(speed.figures.heat, run.figures.heat);
        eprintln!(
            "{race:?}, drive fails at {t_drive}: balance {ratio:.2e}; Omega after {} s {:.4} (speed mode {omega0:.4}); heat {:.6} J (speed mode {:.6} J)",
            spec.speed_after, run.figures.speed_after, run.figures.heat, speed.figures.heat
        );
    }
}

/// The drop refuses a case already in torque mode: its drive mode is the spec's.
#[test]
fn the_drop_case_is_in_speed_mode() {
    let mut case = drop_case();
    case.set_torque_mode(0.0);
    let err = drop::run(&case, &torque_spec(0.01)).unwrap_err();
    assert!(err.contains("speed mode"), "{err}");
}

fn sample(t: f64, in_contact: bool, whirl_ratio: f64) -> Sample {
    Sample {
        t,
        tau: 0.0,
        eta: 1.0,
        omega: 1.0,
        x: 0.0,
        y: -1.0,
        vx: 0.0,
        vy: 0.0,
        radius: 1.0,
        normal_force: 0.0,
        whirl_ratio,
        in_contact,
        contact_count: 0,
        race_omega: 0.0,
        rotor_surface_speed: 0.0,
        race_surface_speed: 0.0,
        slip: 0.0,
        sticking: false,
        friction_energy: 0.0,
        race_drag_energy: 0.0,
    }
}

/// The onset is the first sample of the first run of consecutive whirl.backward samples (in
/// contact, ψ'/Ω < −0.01) spanning the window: a shorter run, one broken by a forward sample or
/// by a lift-off, a ratio just above the threshold and anything before `from` do not count.
#[test]
fn backward_whirl_counts_once_it_has_lasted_the_window() {
    let ts = |k: usize| k as f64 * 0.1;
    let mut s: Vec<Sample> = (0..60).map(|k| sample(ts(k), true, 0.2)).collect();
    assert_eq!(backward_whirl_onset(&s, 0.0, 1.0), None, "forward only");
    // 0.0 … 0.9 backward: spans 0.9 < 1.0 — too short
    for x in &mut s[0..10] {
        x.whirl_ratio = -1.0;
    }
    assert_eq!(backward_whirl_onset(&s, 0.0, 1.0), None);
    // 1.2 … 2.4 backward but for a lift-off at 1.8, then 2.0 … 2.9 just above the threshold
    for x in &mut s[12..25] {
        x.whirl_ratio = -2.0;
    }
    s[18].in_contact = false;
    for x in &mut s[20..30] {
        x.whirl_ratio = 0.5 * BACKWARD_WHIRL_RATIO;
    }
    assert_eq!(backward_whirl_onset(&s, 0.0, 1.0), None);
    // 3.0 … 4.0 backward: exactly the window, the onset at 3.0 (index 30)
    for x in &mut s[30..41] {
        x.whirl_ratio = 1.5 * BACKWARD_WHIRL_RATIO;
    }
    assert_eq!(backward_whirl_onset(&s, 0.0, 1.0), Some(30));
    // counted from 3.5 on, the run starts there but lasts only 0.5
    assert_eq!(backward_whirl_onset(&s, 3.5, 1.0), None);
    assert_eq!(backward_whirl_onset(&s, 3.5, 0.5), Some(35));
}

/// At η = 1.5 with μ = 0.3 the rotor dropped on the fixed race goes into backward whirl
/// (docs/touchdown.md section 5): the onset is where the definition says (whirl.backward from
/// there on for a forcing period, not at the sample before), and the whirl ends rolling on the
/// race, r ψ' = −R Ω (docs/model.md row 21: v_s = 0), so ψ'/Ω = −R/r at the end (1e-6 rel).
/// On the rotating race the race spins up, rolls, and there is no backward whirl.
#[test]
fn high_friction_on_a_fixed_race_whirls_backward_a_rotating_race_rolls() {
    let mut case = drop_case();
    case.params.friction_coefficient = 0.3;
    case.params.friction_model = FrictionModel::StickSlip;
    let spec = DropSpec {
        duration: 0.1,
        speed_after: 0.1,
        ..DropSpec::default()
    };
    let run = drop::run(&case, &spec).unwrap();
    let f = run.figures;
    let onset = f.whirl_time.expect("backward whirl") + spec.t_fail;
    assert_eq!(f.whirl_speed, Some(case.inputs.drive_speed.value));
    let samples = &run.record.samples;
    let i = samples
        .iter()
        .position(|s| (s.t - onset).abs() < 1e-12)
        .unwrap();
    let backward = |s: &Sample| s.in_contact && s.whirl_ratio < BACKWARD_WHIRL_RATIO;
    assert!(!backward(&samples[i - 1]));
    let window = case.forcing_period();
    assert!(samples[i..]
        .iter()
        .take_while(|s| s.t <= onset + window)
        .all(backward));
    assert_eq!(f.ending, Ending::FullContactWhirl);
    let end = samples.last().unwrap();
    let r = end.radius * case.params.clearance;
    assert!(
        rel(end.whirl_ratio, -case.params.contact_radius / r) < 1e-6,
        "ψ'/Ω = {} against −R/r = {}",
        end.whirl_ratio,
        -case.params.contact_radius / r
    );
    assert_eq!(f.rolling_time, None, "a fixed race does not roll");

    case.params.race_model = RaceModel::Rotating;
    let run = drop::run(&case, &spec).unwrap();
    assert!(run.figures.rolling_time.is_some(), "{:?}", run.figures);
    assert_eq!(run.figures.whirl_time, None);
}

/// The figures go through their CSV fields unchanged, and so does a failed point.
#[test]
fn figures_and_sweep_rows_read_back_exactly() {
    let mut case = drop_case();
    case.params.race_model = RaceModel::Rotating;
    let spec = DropSpec {
        duration: 0.05,
        speed_after: 0.02,
        ..DropSpec::default()
    };
    let f = drop::run(&case, &spec).unwrap().figures;
    let fields = f.fields();
    assert_eq!(fields.len(), FIGURE_COLUMNS.len());
    let back = DropFigures::parse(&fields.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(back, Some(f));
    let point = DropPoint {
        index: 3,
        value: 0.075,
        eta: 1.5,
        figures: Ok(f),
    };
    assert_eq!(DropPoint::parse(&point.row()), Some(point));
    let failed = DropPoint {
        index: 4,
        value: 1.0,
        eta: 1.0,
        figures: Err("no levitated start".into()),
    };
    assert_eq!(DropPoint::parse(&failed.row()), Some(failed));
}

/// The data rows of a sweep table, sorted by index.
fn table_rows(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut rows: Vec<String> = text.lines().skip(2).map(str::to_string).collect();
    rows.sort_by_key(|l| l.split(',').next().unwrap().parse::<usize>().unwrap());
    rows
}

/// A scratch folder `name` and the output of the single drop `{base} --mu 0.075` written in
/// it as `one` (`one.csv`, `one-figures.csv`, …).
fn drop_at_mu_0075(name: &str, base: &str) -> (PathBuf, String) {
    let d = dir(name);
    let out = studies(&command(&format!("{base} --mu 0.075"), &d.join("one")));
    (d, out)
}

/// `drop` writes the history, the events, the figures (the columns of FIGURE_COLUMNS) and the
/// picture; a sweep writes one row per point with the same figures: the sweep's row at
/// μ = 0.075 equals the single drop's. An interrupted sweep (its last row gone, another cut off
/// mid-write) runs only the missing point and ends with the same table; a changed set-up is
/// refused, --fresh starts over.
#[test]
fn drop_writes_its_table_and_a_sweep_resumes_to_the_same_table() {
    let base = "drop --race-motion rotating --duration 0.03 --threads 2";
    let (d, out) = drop_at_mu_0075("cli", base);
    assert!(
        out.contains("first impact") && out.contains("levitated at Ω = 1285.30"),
        "{out}"
    );
    for f in ["one.csv", "one-events.csv", "one-figures.csv", "one.svg"] {
        assert!(d.join(f).exists(), "{f}");
    }
    let figures = std::fs::read_to_string(d.join("one-figures.csv")).unwrap();
    let lines: Vec<&str> = figures.lines().collect();
    assert_eq!(lines[0], FIGURE_COLUMNS.join(","));

    let sweep = d.join("mu");
    let sweep_line = with_out(&format!("{base} --sweep contact.mu 0.05:0.1:3"), &sweep);
    let args = words(&sweep_line);
    let out = studies(&args);
    assert!(out.contains("3 points to run on 2 threads"), "{out}");
    let points = d.join("mu-points.csv");
    let full = table_rows(&points);
    assert_eq!(full.len(), 3);
    let header = std::fs::read_to_string(&points).unwrap();
    assert_eq!(
        header.lines().nth(1).unwrap(),
        format!("index,contact.mu,eta,{},error", FIGURE_COLUMNS.join(","))
    );
    let row = full.iter().find(|r| r.starts_with("1,0.075,")).unwrap();
    assert!(
        row.contains(&format!(",{},", lines[1])),
        "{row}\n{}",
        lines[1]
    );
    for v in ["0.05", "0.075", "0.1"] {
        assert!(
            out.lines()
                .any(|l| l.trim_start().starts_with(&format!("{v}0"))),
            "{out}"
        );
    }

    // interrupt: the last row written is gone, and a row was cut off mid-write
    let text = std::fs::read_to_string(&points).unwrap();
    let mut kept: Vec<&str> = text.lines().collect();
    kept.pop();
    let cut = &full[0][..full[0].len() / 2];
    std::fs::write(&points, kept.join("\n") + "\n" + cut + "\n").unwrap();
    let out = studies(&args);
    assert!(
        out.contains("1 points to run (2 already finished, resumed)"),
        "{out}"
    );
    assert_eq!(
        table_rows(&points),
        full,
        "the resumed table is the uninterrupted one"
    );

    let mut changed = args.clone();
    changed.extend(["--t-fail", "0.02"]);
    let err = refused(&changed);
    assert!(
        err.contains("written by another sweep set-up") && err.contains("--fresh"),
        "{err}"
    );
    changed.push("--fresh");
    let out = studies(&changed);
    assert!(out.contains("3 points to run on"), "{out}");
    std::fs::remove_dir_all(&d).ok();
}

/// --drive-fail needs torque mode, and a speed at which the AMB cannot hold the rotor clear
/// has no levitated start.
#[test]
fn drop_refuses_what_it_cannot_run() {
    let err = refused(&["drop", "--drive-fail", "0.02"]);
    assert!(
        err.contains("--drive-fail") && err.contains("speed mode"),
        "{err}"
    );
    let err = refused(&["drop", "--eta", "1"]);
    assert!(err.contains("no levitated start"), "{err}");
    let err = refused(&["drop", "--amb-active", "false"]);
    assert!(err.contains("--t-fail 0"), "{err}");
    let err = refused(&["drop", "--sweep", "contact.mu", "0.05:0.3"]);
    assert!(err.contains("FROM:TO:N"), "{err}");
}

/// The drive mode is part of a drop's set-up: the single drop says it, a torque-mode sweep's
/// table names it in its fingerprint (first line), and the same sweep in speed mode is
/// refused on that table. The torque-mode row at μ = 0.075 equals the single torque-mode
/// drop's figures, whose Ω after the run is below the drive speed. `touchdown` and `simulate`
/// take --drive-mode torque with --drive-torque (refused in speed mode) and print the mode.
#[test]
fn the_drive_mode_is_in_the_table_and_the_fingerprint() {
    let base = "drop --drive-mode torque --duration 0.03 --threads 2";
    let (d, out) = drop_at_mu_0075("torque", base);
    assert!(
        out.contains("drive: torque (zero torque from t = 0.01 s)"),
        "{out}"
    );
    let figures = std::fs::read_to_string(d.join("one-figures.csv")).unwrap();
    let row = figures.lines().nth(1).unwrap().to_string();
    let f = DropFigures::parse(&row.split(',').collect::<Vec<_>>()).unwrap();
    assert!(f.speed_after < 1285.3, "{f:?}");

    let sweep = d.join("mu");
    let sweep_line = with_out(&format!("{base} --sweep contact.mu 0.05:0.1:3"), &sweep);
    let args = words(&sweep_line);
    studies(&args);
    let points = d.join("mu-points.csv");
    let text = std::fs::read_to_string(&points).unwrap();
    let fingerprint = text.lines().next().unwrap();
    assert!(fingerprint.contains("drive_mode=torque"), "{fingerprint}");
    let rows = table_rows(&points);
    let at = rows.iter().find(|r| r.starts_with("1,0.075,")).unwrap();
    assert!(at.contains(&format!(",{row},")), "{at}\n{row}");
    let speed: Vec<&str> = args
        .iter()
        .map(|&a| if a == "torque" { "speed" } else { a })
        .collect();
    let err = refused(&speed);
    assert!(err.contains("written by another sweep set-up"), "{err}");

    let td = d.join("td");
    let out = studies(&command("touchdown --amb-active false --gravity 9.81 --drive-mode torque --drive-torque 0.5 --duration 0.01", &td));
    assert!(out.contains("drive=torque T=0.5"), "{out}");
    let err = refused(&["simulate", "--drive-torque", "0.5"]);
    assert!(
        err.contains("--drive-torque") && err.contains("speed mode"),
        "{err}"
    );
    std::fs::remove_dir_all(&d).ok();
}
