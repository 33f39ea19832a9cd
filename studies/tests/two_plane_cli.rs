//! `rotor-studies` on the two-plane rotor (docs/two-planes.md, "Drop statistics"): the orbit at
//! each bearing (`orbit --model two-bearings`, the alias of `simulate`), the drop's report per
//! bearing and an ensemble's whirl table, each checked against a property of the model.

use rotor_two_bearings::linear::levitated_start;
use rotor_two_bearings::state::station;
use rotor_two_bearings::Parameters;

mod common;
use common::*;

const OMEGA: f64 = 1285.3;

/// The printed phase between the stations' orbits, "… 12.3° apart …" (degrees).
fn phase(out: &str) -> f64 {
    let at = out
        .find("° apart")
        .unwrap_or_else(|| panic!("no phase in {out}"));
    let start = out[..at].rfind(' ').unwrap() + 1;
    out[start..at].parse().unwrap()
}

/// The line of bearing `name` after "bearing {name}: ".
fn bearing_line<'a>(out: &'a str, name: &str) -> &'a str {
    let tag = format!("bearing {name}: ");
    let line = out
        .lines()
        .find(|l| l.trim_start().starts_with(&tag))
        .unwrap_or_else(|| panic!("no line for bearing {name} in {out}"));
    &line.trim_start()[tag.len()..]
}

/// The orbit at each bearing of a levitated run (the AMBs on, no gravity) is the linear steady
/// orbit: the radius at each station |u(z_k)| of `levitated_start` (docs/two-planes.md section
/// 4, the unbalance response) at every sample to 1e-6 relative (the integrator's error at its
/// default tolerance, measured 1e-8), and the printed phase between the orbits the phase of
/// u(z_B) against u(z_A) to the 0.1° it is printed to. With the couple unbalance given as a
/// dotted TOML key (`rotor.chi = 2e-5`, a nested table) the orbits differ.
#[test]
fn orbit_at_each_bearing_is_the_linear_steady_orbit() {
    let d = dir("orbit");
    let scenario = d.join("chi.toml");
    std::fs::write(&scenario, "rotor.chi = 2e-5\nrotor.startLevitated = true\n").unwrap();
    let p = d.join("orbit");
    let out = studies(&words(&format!(
        "orbit --model two-bearings --scenario {} --drive-Omega {OMEGA} --periods 20 --per-period 32 --out {}",
        scenario.display(),
        p.display()
    )));
    assert!(out.contains("wrote") && out.contains("orbit.svg"), "{out}");
    let params = Parameters {
        couple_angle: 2e-5,
        ..Parameters::default()
    };
    let y = levitated_start(&params, OMEGA, 0.0).unwrap();
    let [a, b] = [-0.12, 0.12].map(|z| station(&y, z).position);
    let expected = (a.x * b.y - a.y * b.x).atan2(a.dot(&b)).to_degrees();
    assert!(
        (phase(&out) - expected).abs() <= 0.1,
        "printed {} against {expected}°: {out}",
        phase(&out)
    );
    assert!(
        (a.norm() - b.norm()).abs() > 1e-2 * a.norm(),
        "a couple unbalance: different orbits"
    );
    let csv = std::fs::read_to_string(d.join("orbit.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let cols = [
        [col("bearingA.x"), col("bearingA.y")],
        [col("bearingB.x"), col("bearingB.y")],
    ];
    let mut rows = 0;
    for line in csv.lines().skip(1) {
        let f: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        for (k, want) in [a.norm(), b.norm()].into_iter().enumerate() {
            let r = f[cols[k][0]].hypot(f[cols[k][1]]);
            assert!(
                (r - want).abs() < 1e-6 * want,
                "bearing {k}: {r} against {want} m"
            );
        }
        rows += 1;
    }
    assert!(rows > 20 * 32, "{rows} samples");
    std::fs::remove_dir_all(&d).ok();
}

/// The drop's report per bearing: first impact, peak force, friction heat, race rolling time
/// (none: the default races are fixed), whirl direction and the stations' phase. With a symmetric rotor
/// and χ = 0 the motion stays cylindrical (MODEL.md row 22's symmetry): both bearings' lines
/// are the same to the digit and the orbits 0.0° apart. With χ = 2e-5 rad the bearings' lines
/// differ and the one first to touch is the one with the earlier printed impact.
#[test]
fn drop_reports_every_figure_per_bearing() {
    let d = dir("drop");
    let line = |extra: &str, name: &str| {
        studies(&words(&format!(
            "drop --model two-bearings --drive-Omega {OMEGA} --duration 0.05{extra} --out {}",
            d.join(name).display()
        )))
    };
    let out = line("", "symmetric");
    let (a, b) = (bearing_line(&out, "A"), bearing_line(&out, "B"));
    for word in [
        "first impact",
        "peak force",
        "friction heat",
        "race: fixed (it never rolls)",
        "whirl",
    ] {
        assert!(a.contains(word), "{word}: {a}");
    }
    assert_eq!(a, b, "the symmetric rotor's bearings");
    assert!(
        out.contains("cylindrical whirl") && phase(&out).abs() < 0.05,
        "{out}"
    );
    assert!(out.contains("first to touch: both"), "{out}");

    let scenario = d.join("chi.toml");
    std::fs::write(&scenario, "\"rotor.chi\" = 2e-5\n").unwrap();
    let out = line(&format!(" --scenario {}", scenario.display()), "couple");
    let impact = |name: &str| -> f64 {
        let l = bearing_line(&out, name);
        let rest = &l[l.find("first impact ").unwrap() + 13..];
        rest[..rest.find(' ').unwrap()].parse().unwrap()
    };
    assert_ne!(bearing_line(&out, "A"), bearing_line(&out, "B"));
    let first = if impact("A") < impact("B") { "A" } else { "B" };
    assert!(
        out.contains(&format!("first to touch: {first};")),
        "{first}: {out}"
    );
    std::fs::remove_dir_all(&d).ok();
}

/// `drop --ensemble FILE --whirl`: one row per case in whirl.csv; for the symmetric rotor every
/// case whirls cylindrically with the two stations' orbits in phase (|phase| ≤ 1e-6°, the
/// rounding of equal orbits) and both bearings the same whirl.
#[test]
fn an_ensemble_whirl_table_per_case() {
    let d = dir("whirl");
    let file = d.join("drop.toml");
    std::fs::write(
        &file,
        format!(
            "model = \"RotorTwoBearings\"\ncount = 6\nseed = 3\n[run]\nstop = 0.05\nstep = 1e-4\n\
             fail = 0.01\n[base]\ngravity = 9.81\n\"drive.Omega\" = {OMEGA}\n\
             \"rotor.startLevitated\" = true\n[draw.\"rotor.theta\"]\nuniform = [0.0, 6.283185307179586]\n"
        ),
    )
    .unwrap();
    let out = studies(&words(&format!(
        "drop --ensemble {} --whirl --out {}",
        file.display(),
        d.join("e").display()
    )));
    assert!(
        out.contains("conical whirl") && out.contains("in 0 of 6 cases"),
        "{out}"
    );
    let text = std::fs::read_to_string(d.join("e").join("whirl.csv")).unwrap();
    assert_eq!(text.lines().count(), 1 + 6, "{text}");
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f[2], f[4], "the same whirl at both bearings: {line}");
        assert!(f[6].parse::<f64>().unwrap().abs() <= 1e-6, "{line}");
        assert_eq!(f[7], "cylindrical", "{line}");
    }
    std::fs::remove_dir_all(&d).ok();
}

/// `drop --ensemble FILE --whirl` on rotating races with stick–slip friction: whirl.csv holds
/// each bearing's race rolling time after the failure and its heat until then, the values of
/// the recorded case (`two_plane::record_case`, whose rolling time
/// `two_plane_drop.rs::each_bearing_rolls_at_its_first_stick` checks against the physics) to
/// the digit they are written with (Rust's shortest round-trip form: exactly), and the summary
/// says how many cases roll per bearing. The races start just below the rolling speed
/// R Ω / R_r so that they roll within the 0.1 s.
#[test]
fn an_ensemble_whirl_table_has_each_bearings_rolling_time() {
    use rotor_studies::analysis::ensemble::Ensemble;
    use rotor_studies::analysis::two_plane::record_case;
    let d = dir("rolling");
    let file = d.join("drop.toml");
    let rolling_speed = 9.7e-3 * OMEGA / (9.7e-3 + 3e-4);
    let text = format!(
        "model = \"RotorTwoBearings\"\ncount = 2\nseed = 3\n[run]\nstop = 0.1\nstep = 1e-4\n\
         fail = 0.0\ntolerance = 1e-10\n[base]\ngravity = 9.81\n\"drive.Omega\" = {OMEGA}\n\
         \"race.motion\" = \"rotating\"\n\"contact.frictionModel\" = \"stickSlip\"\n\
         \"bearingA.race.omega\" = {}\n\"bearingB.race.omega\" = {}\n\
         [draw.\"rotor.theta\"]\nuniform = [0.0, 6.283185307179586]\n",
        0.98 * rolling_speed,
        0.95 * rolling_speed
    );
    std::fs::write(&file, &text).unwrap();
    let out = studies(&words(&format!(
        "drop --ensemble {} --whirl --out {}",
        file.display(),
        d.join("e").display()
    )));
    for name in ["A", "B"] {
        assert!(
            out.contains(&format!("bearing {name}: the race rolls in 2 of 2 cases")),
            "{out}"
        );
    }
    let e = Ensemble::parse(&text).unwrap();
    let csv = std::fs::read_to_string(d.join("e").join("whirl.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    for (i, line) in csv.lines().skip(1).enumerate() {
        let f: Vec<&str> = line.split(',').collect();
        let r = record_case(e.clone(), i as u64).unwrap();
        for (k, name) in ["A", "B"].into_iter().enumerate() {
            let at = |q: &str| {
                let c = header
                    .iter()
                    .position(|h| *h == format!("bearing{name}.{q}"))
                    .unwrap();
                f[c].parse::<f64>().unwrap()
            };
            let rolling = r.rolling[k].unwrap();
            assert_eq!(at("rollingTime"), rolling.time - e.run.fail, "{line}");
            assert_eq!(at("rollingHeat"), rolling.heat, "{line}");
        }
    }
    std::fs::remove_dir_all(&d).ok();
}
