//! The rotating race and the stick–slip law in `rotor-studies` (docs/model.md 8.1, 8.2): the
//! flags and scenario keys reach the model, bad names are refused with the names that would
//! do, every summary says which race and friction law ran, a resumed sweep refuses a changed
//! race or friction setting, and `touchdown` measures row 18's spin-up.

use std::path::Path;

mod common;
use common::*;

use rotor_aux_bearing::model::Parameters;
use rotor_studies::analysis::setup::{friction_model_name, Case};

/// The CSV as columns by header name.
fn columns(path: &Path) -> std::collections::HashMap<String, Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let mut cols: std::collections::HashMap<String, Vec<f64>> =
        header.iter().map(|h| (h.clone(), Vec::new())).collect();
    for line in lines {
        for (h, v) in header.iter().zip(line.split(',')) {
            cols.get_mut(h).unwrap().push(v.parse().unwrap_or(f64::NAN));
        }
    }
    cols
}

fn last(cols: &std::collections::HashMap<String, Vec<f64>>, name: &str) -> f64 {
    *cols
        .get(name)
        .unwrap_or_else(|| panic!("no column {name}"))
        .last()
        .unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The number after `key` in `text` (up to the next space).
fn number_after(text: &str, key: &str) -> f64 {
    let at = text
        .find(key)
        .unwrap_or_else(|| panic!("{key:?} not in:\n{text}"))
        + key.len();
    text[at..]
        .split_whitespace()
        .next()
        .unwrap()
        .trim_end_matches([',', ';'])
        .parse()
        .unwrap_or_else(|e| panic!("{key:?}: {e} in:\n{text}"))
}

/// A free race decelerates by its Coulomb drag alone: J ω_r' = -T_c while R_r ω_r > v_ε
/// (b = 0; docs/model.md 8.1), so ω_r(t) = ω_0 - (T_c/J) t exactly (the solver integrates
/// a constant rate; 1e-9 rel). The rotor starts at the centre with the AMB on at η = 0.5 and
/// never touches (its forced orbit is e η²/(1 - η²) = 0.03 c). The scenario sets every race key and the
/// friction law; a flag overrides the scenario's race.J. Both show in the printed set-up.
#[test]
fn scenario_keys_and_flags_set_the_race() {
    let d = dir("scenario");
    let scenario = d.join("race.toml");
    std::fs::write(
        &scenario,
        "race.motion = \"rotating\"\nrace.J = 3e-6\nrace.dragViscous = 0\n\
race.dragCoulomb = 1e-3\nrace.omega = 100\ncontact.frictionModel = \"stickSlip\"\n\
drive.eta = 0.5\n",
    )
    .unwrap();
    let duration = 0.02;
    for (flags, j) in [(vec![], 3e-6), (vec!["--race-J", "6e-6"], 6e-6)] {
        let p = d.join("free");
        let mut args = vec![
            "simulate",
            "--scenario",
            scenario.to_str().unwrap(),
            "--duration",
            "0.02",
            "--out",
            p.to_str().unwrap(),
        ];
        args.extend(flags);
        let out = studies(&args);
        assert!(
            out.contains("race.motion = rotating")
                && out.contains("contact.frictionModel = stickSlip"),
            "{out}"
        );
        assert!(
            out.contains(&format!("race=rotating J={j} b=0 Tc=0.001"))
                && out.contains("friction=stickSlip"),
            "describe() shows the race and the friction law: {out}"
        );
        let cols = columns(&d.join("free.csv"));
        assert_eq!(last(&cols, "contact_count"), 0.0, "no contact");
        let t = last(&cols, "t");
        assert!(
            (t - duration).abs() < 0.01 * duration,
            "ends near {duration} s: {t}"
        );
        let expected = 100.0 - 1e-3 / j * t;
        let omega = last(&cols, "race.omega");
        assert!(
            rel(omega, expected) < 1e-9,
            "race.omega {omega} against {expected} (J = {j})"
        );
        // the drag's loss: ∫ T_c ω_r dt = T_c (ω_0 t - ½ (T_c/J) t²)
        let drag = 1e-3 * (100.0 * t - 0.5 * 1e-3 / j * t * t);
        assert!(rel(last(&cols, "energy.raceDrag"), drag) < 1e-7);
    }
    std::fs::remove_dir_all(&d).ok();
}

/// While the rotor slips on the race (v_s > v_ε throughout: the race needs about 0.3 s to
/// catch up), the friction on the rotor does not depend on the race, so the rotor's motion
/// and N(t) are the same for any J, and with b = T_c = 0, J ω_r(t) = ∫ R_r μ N dt does not
/// depend on J (docs/model.md 8.1). Two drops, J = 2e-6 and 4e-6: J ω_r at 0.05 s agrees to
/// 1e-5 rel (the error control differs between the runs; rtol 1e-8). This holds only if
/// --race-J, --race-dragViscous, --race-dragCoulomb and --race-motion reach the model.
#[test]
fn race_flags_reach_the_model() {
    let d = dir("flags");
    let mut momentum = Vec::new();
    for j in ["2e-6", "4e-6"] {
        let p = d.join(format!("drop-{j}"));
        let out = studies(&words(&format!("simulate --amb-active false --gravity 9.81 --race-motion rotating --race-J {} --race-dragViscous 0 --race-dragCoulomb 0 --contact-frictionModel regularised --duration 0.05 --out {}", j, p.display())));
        assert!(out.contains("contact.frictionModel = regularised"), "{out}");
        let cols = columns(&p.with_extension("csv"));
        assert!(last(&cols, "contact_count") > 0.0, "the rotor lands");
        let slip = &cols["contact.slip"];
        let contact = &cols["contact"];
        assert!(
            slip.iter()
                .zip(contact)
                .all(|(v, c)| *c == 0.0 || *v > 1e-3),
            "slipping throughout"
        );
        momentum.push(j.parse::<f64>().unwrap() * last(&cols, "race.omega"));
    }
    assert!(momentum[0] > 0.0, "the friction spins the race up");
    assert!(rel(momentum[1], momentum[0]) < 1e-5, "J ω_r: {momentum:?}");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn bad_names_are_refused_with_the_names_that_would_do() {
    let err = refused(&["simulate", "--race-motion", "spinning", "--periods", "1"]);
    assert!(
        err.contains("race.motion \"spinning\": expected fixed or rotating"),
        "{err}"
    );
    let err = refused(&words(
        "simulate --contact-frictionModel coulomb --periods 1",
    ));
    assert!(
        err.contains("contact.frictionModel \"coulomb\": expected regularised or stickSlip"),
        "{err}"
    );
    // the short aliases are the same options
    let err = refused(&["simulate", "--friction", "stick-slip", "--periods", "1"]);
    assert!(err.contains("expected regularised or stickSlip"), "{err}");
    let err = refused(&["simulate", "--race", "turning", "--periods", "1"]);
    assert!(err.contains("expected fixed or rotating"), "{err}");
    // a spinning fixed race is a contradiction
    let err = refused(&["simulate", "--race-omega", "10", "--periods", "1"]);
    assert!(err.contains("the fixed race does not turn"), "{err}");
    // impossible values name the parameter
    let err = refused(&["simulate", "--race-J", "0", "--periods", "1"]);
    assert!(err.contains("race.J"), "{err}");
    let d = dir("badtoml");
    let scenario = d.join("bad.toml");
    std::fs::write(&scenario, "race.motion = \"spin\"\n").unwrap();
    let err = refused(&["simulate", "--scenario", scenario.to_str().unwrap()]);
    assert!(err.contains("race.motion \"spin\""), "{err}");
    std::fs::remove_dir_all(&d).ok();
}

/// Without the flags every command still says which race and friction law it runs (the
/// defaults of `Parameters`).
#[test]
fn summaries_name_the_race_and_the_friction_law() {
    let law = friction_model_name(Parameters::default().friction_model);
    let d = dir("summary");
    let p = d.join("plain");
    let out = studies(&["simulate", "--periods", "2", "--out", p.to_str().unwrap()]);
    assert!(out.contains("race.motion = fixed"), "{out}");
    assert!(
        out.contains(&format!("contact.frictionModel = {law}")),
        "{out}"
    );
    assert!(
        out.contains(&format!("fixed, {law}: energy.friction")),
        "{out}"
    );
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn the_race_parameters_are_sweepable_by_name() {
    let mut case = Case::default();
    for (name, value) in [
        ("race.J", 3e-6),
        ("race.dragViscous", 2e-7),
        ("race.dragCoulomb", 1e-3),
    ] {
        case.set(name, value).unwrap();
        assert_eq!(case.get(name), Some(value), "{name}");
        let err = case.set(name, -1.0).unwrap_err();
        assert!(err.contains(name), "{err}");
        case.set(name, value).unwrap();
    }
    assert_eq!(case.params.race_inertia, 3e-6);
    assert_eq!(case.params.race_drag_viscous, 2e-7);
    assert_eq!(case.params.race_drag_coulomb, 1e-3);
}

/// The sweep's files carry a fingerprint of the set-up; a resumed sweep with another race
/// motion, friction law or race parameter is refused instead of mixing the two.
#[test]
fn a_resumed_sweep_notices_a_changed_race_or_friction_law() {
    let d = dir("fingerprint");
    let p = d.join("sweep");
    let base = command("bifurcation --from 1.0 --to 1.0 --step 0.1 --transient 2 --sampled 2 --protocol same-ic --no-lyapunov", &p);
    studies(&base);
    let again = studies(&base);
    assert!(
        again.contains("0 points to run (1 already finished, resumed)"),
        "{again}"
    );
    let other_law = match Parameters::default().friction_model {
        rotor_aux_bearing::model::FrictionModel::Regularised => "stickSlip",
        rotor_aux_bearing::model::FrictionModel::StickSlip => "regularised",
    };
    for change in [
        vec!["--race-motion", "rotating"],
        vec!["--contact-frictionModel", other_law],
        vec!["--race-J", "3e-6"],
        vec!["--race-dragCoulomb", "1e-3"],
    ] {
        let mut args = base.to_vec();
        args.extend(&change);
        let err = refused(&args);
        assert!(
            err.contains("was written by another sweep set-up"),
            "{change:?}: {err}"
        );
    }
    std::fs::remove_dir_all(&d).ok();
}

/// docs/model.md row 18 through `touchdown`: Ω = 857 rad/s, AMB off, g = 9.81, e = 0, the
/// rotor lying on the race at the lean atan μ, the race from rest. Slipping, J ω_r' = A - b ω_r
/// with A = μ N R_r - T_c, N = m g / √(1 + μ²), until R_r ω_r = R Ω at
/// t* = -(J/b) ln(1 - b ω*/A), ω* = R Ω / R_r; the heat until then is
/// μ N ∫ (R Ω - R_r ω_r) dt = μ N (R Ω t* - R_r (A/b) (t* - (J/b)(1 - e^{-b t*/J}))).
/// Tolerances 1e-3 rel (the drag's sgn ramp moves t* by about 1e-4, docs/model.md 8.1).
/// Stick–slip: rolling is the stick event, no heat after it (exactly 0). Regularised: rolling
/// is the first sample with |v_s| ≤ v_ε, 4.5e-5 s (v_ε / (R_r ω_r')) plus at most a sample
/// (0.11 ms) from t*; after it the law creeps at v_s = f v_ε / (μ N) with
/// f ≈ (T_c + b ω*)/R_r, so the heat goes on at about f² v_ε / (μ N): within 2 % (f varies by
/// up to ±4.5 % with the rotor's swing about that value, docs/model.md row 18; its mean square
/// by about 0.1 %; measured 0.4 %).
#[test]
fn touchdown_measures_row_18_spin_up_and_heat() {
    let p = Parameters {
        gravity: 9.81,
        eccentricity: 0.0,
        ..Parameters::default()
    };
    let omega = 857.0;
    let mu = p.friction_coefficient;
    let normal = p.mass * p.gravity / (1.0 + mu * mu).sqrt();
    let delta = (normal / p.hertz_stiffness).powf(2.0 / 3.0);
    let r = p.clearance + delta;
    let (x0, y0) = (
        -r * mu / (1.0 + mu * mu).sqrt(),
        -r / (1.0 + mu * mu).sqrt(),
    );
    let rr = p.race_radius();
    let (j, b) = (p.race_inertia, p.race_drag_viscous);
    let a = mu * normal * rr - p.race_drag_coulomb;
    let omega_star = p.contact_radius * omega / rr;
    let t_star = -(j / b) * (1.0 - b * omega_star / a).ln();
    let integral = (a / b) * (t_star - (j / b) * (1.0 - (-b * t_star / j).exp()));
    let heat = mu * normal * (p.contact_radius * omega * t_star - rr * integral);
    let f = (p.race_drag_coulomb + b * omega_star) / rr;
    let creep_power = f * f * p.slip_regularisation / (mu * normal);

    let d = dir("row18");
    let (xs, ys) = (format!("{x0:e}"), format!("{y0:e}"));
    let duration = 0.6;
    let prefix = d.join("row18");
    let out = studies(&words(&format!("touchdown --rotor-e 0 --amb-active false --gravity 9.81 --drive-Omega 857 --rotor-x {} --rotor-y {} --rtol 1e-10 --race-motion rotating --contact-frictionModel stickSlip --compare friction --duration 0.6 --out {}", &xs, &ys, prefix.display())));
    let block = |name: &str| {
        let at = out
            .find(&format!("{name}:\n"))
            .unwrap_or_else(|| panic!("no {name} in:\n{out}"));
        let mut lines = out[at..].lines();
        let head = lines.next().unwrap().to_string();
        lines
            .take_while(|l| l.starts_with("  "))
            .fold(head, |acc, l| acc + "\n" + l)
    };
    let stick = block("rotating race, stickSlip");
    let t_roll = number_after(&stick, "rolling from t = ");
    assert!(stick.contains("(the first stick event)"), "{stick}");
    assert!(rel(t_roll, t_star) < 1e-3, "t* {t_roll} against {t_star}");
    let until = number_after(&stick, "friction heat ");
    assert!(rel(until, heat) < 1e-3, "heat {until} against {heat}");
    assert_eq!(number_after(&stick, "J until rolling, "), 0.0, "{stick}");

    let reg = block("rotating race, regularised");
    let t_reg = number_after(&reg, "rolling from t = ");
    assert!(rel(t_reg, t_star) < 1e-3, "t* {t_reg} against {t_star}");
    assert!(
        rel(number_after(&reg, "friction heat "), heat) < 1e-3,
        "{reg}"
    );
    let after = number_after(&reg, "J until rolling, ");
    let power = after / (duration - t_reg);
    assert!(
        rel(power, creep_power) < 0.02,
        "creep power {power:e} W against f² v_ε/(μ N) = {creep_power:e} W"
    );
    // the CSVs: after rolling the stick–slip run has v_s = 0, the regularised one creeps
    // inside the ramp
    let cols = columns(&d.join("row18-rotating-stickSlip.csv"));
    for (t, v) in cols["t"].iter().zip(&cols["contact.slip"]) {
        if *t > t_roll {
            assert!(v.abs() < 1e-9, "v_s = {v} at t = {t}");
        }
    }
    let cols = columns(&d.join("row18-rotating-regularised.csv"));
    for (t, v) in cols["t"].iter().zip(&cols["contact.slip"]) {
        if *t > t_reg + 0.01 {
            assert!(
                *v > 0.0 && *v < p.slip_regularisation,
                "v_s = {v} at t = {t}"
            );
        }
    }
    let events = std::fs::read_to_string(d.join("row18-events.csv")).unwrap();
    assert!(
        events
            .lines()
            .any(|l| l.starts_with("rotating-stickSlip,") && l.contains(",Stick,")),
        "{events}"
    );
    assert!(d.join("row18.svg").exists());
    std::fs::remove_dir_all(&d).ok();
}
