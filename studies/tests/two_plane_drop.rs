//! The two-plane drop (docs/two-planes.md section 9, MODEL.md row 29) through the ensemble
//! engine's case procedure: the levitated start is the linear system's steady orbit, the
//! first impacts are robust (the same at two tolerances; with a symmetric rotor the planar
//! model's), and what comes later is reported only as ensemble statistics.

use rotor_studies::analysis::ensemble::{case, Ensemble, Value};
use rotor_studies::analysis::two_plane::{record, First, Setup};
use rotor_two_bearings::linear::levitated_start;
use rotor_two_bearings::Parameters;

const OMEGA: f64 = 1285.30;

fn real(v: &Value) -> f64 {
    match v {
        Value::Real(x) => *x,
        Value::Integer(k) => f64::from(*k),
        Value::Boolean(b) => f64::from(u8::from(*b)),
    }
}

/// rotor.startLevitated starts on the AMBs' steady orbit: with both AMBs on and no contact the
/// run stays on it, the state at t being `levitated_start` at θ0 + Ω t (docs/two-planes.md
/// section 9; the unbalance response of section 4), here with gravity and a couple unbalance
/// so that sag, translation and tilt all take part. Tolerance 1e-9 m on the stations (2e-5 of
/// the orbit's radius): the integrator's error at rtol 1e-10 over 0.05 s.
#[test]
fn the_levitated_start_is_the_steady_orbit_of_the_linear_system() {
    let mut base = toml::Table::new();
    base.insert("gravity".into(), 9.81.into());
    base.insert("drive.Omega".into(), OMEGA.into());
    base.insert("rotor.chi".into(), 2e-5.into());
    base.insert("rotor.theta".into(), 0.7.into());
    base.insert("rotor.startLevitated".into(), true.into());
    let r = record(&Setup {
        base,
        stop: 0.05,
        step: 1e-4,
        fail: 1.0,
        tolerance: Some(1e-10),
    })
    .unwrap();
    let p = Parameters {
        gravity: 9.81,
        couple_angle: 2e-5,
        ..Parameters::default()
    };
    let mut worst: f64 = 0.0;
    let mut radius: f64 = 0.0;
    for s in &r.samples {
        let y = levitated_start(&p, OMEGA, 0.7 + OMEGA * s.t).unwrap();
        for z in r.z {
            let at = rotor_two_bearings::state::station(&s.state, z).position;
            let lin = rotor_two_bearings::state::station(&y, z).position;
            worst = worst.max((at - lin).norm());
            radius = radius.max(lin.norm());
        }
        assert!(
            !s.in_contact[0] && !s.in_contact[1],
            "no contact at t = {}",
            s.t
        );
    }
    assert_eq!(r.samples.len(), 501);
    assert!(radius > 5e-5, "a real orbit: {radius} m");
    assert!(worst < 1e-9, "the run leaves the linear orbit by {worst} m");
}

fn drop_file(chi: f64, count: u64, tolerance: f64) -> String {
    format!(
        r#"model = "RotorTwoBearings"
count = {count}
seed = 29
[run]
stop = 0.03
step = 1e-4
fail = 0.01
tolerance = {tolerance:e}
[base]
gravity = 9.81
"drive.Omega" = {OMEGA}
"rotor.chi" = {chi:e}
"rotor.startLevitated" = true
[draw."rotor.theta"]
uniform = [0.0, 6.283185307179586]
"#
    )
}

/// Per case: (tA, tB) of the first impacts after the failure (None: no contact).
fn first_impacts(file: &str) -> Vec<[Option<f64>; 2]> {
    let e = Ensemble::parse(file).unwrap();
    let col = |name: &str| e.outputs.iter().position(|v| v.name == name).unwrap();
    let (ta, tb, ca, cb) = (
        col("bearingA.impactTime"),
        col("bearingB.impactTime"),
        col("bearingA.count"),
        col("bearingB.count"),
    );
    (0..e.cases())
        .map(|i| {
            let row = case::run(&e, i).unwrap();
            let at = |t: usize, c: usize| (real(&row[c]) > 0.0).then(|| real(&row[t]) - 0.01);
            [at(ta, ca), at(tb, cb)]
        })
        .collect()
}

fn first(t: [Option<f64>; 2]) -> First {
    match t {
        [None, None] => First::Neither,
        [Some(_), None] => First::A,
        [None, Some(_)] => First::B,
        [Some(a), Some(b)] if (a - b).abs() <= 1e-9 => First::Both,
        [Some(a), Some(b)] if a < b => First::A,
        _ => First::B,
    }
}

/// MODEL.md row 29, the robust part: which bearing touches first and when, over 12 drop
/// phases. With a symmetric rotor and no couple unbalance the motion stays cylindrical, so
/// both bearings touch together (within 1e-9 s) exactly when the planar model's rotor does
/// (the same Ω, e, gravity, clearance and AMB k = 2 × 1.2335e6 N/m, d = 2 × 50 N s/m: row 22's
/// reduction before the first contact), to 1e-8 s. With a couple unbalance χ = 2e-5 rad the
/// first impact is a smooth function of the phase, not a chaotic one: the bearing that
/// touches first and its time agree between rtol 1e-8 and 1e-10 to 1e-8 s in every case.
#[test]
fn row_29_which_bearing_touches_first_and_when() {
    let symmetric = first_impacts(&drop_file(0.0, 12, 1e-10));
    let planar = Ensemble::parse(&format!(
        r#"model = "RotorAuxBearing"
count = 12
seed = 29
outputs = ["touchdown.impactTime", "contact.count"]
[run]
stop = 0.03
step = 1e-4
fail = 0.01
tolerance = 1e-10
[base]
gravity = 9.81
"drive.Omega" = {OMEGA}
"rotor.startLevitated" = true
[draw."rotor.theta"]
uniform = [0.0, 6.283185307179586]
"#
    ))
    .unwrap();
    for (i, t) in symmetric.iter().enumerate() {
        assert_eq!(first(*t), First::Both, "case {i}: {t:?}");
        let row = case::run(&planar, i as u64).unwrap();
        assert!(
            real(&row[1]) > 0.0,
            "the planar rotor touches down in case {i}"
        );
        let planar_t = real(&row[0]) - 0.01;
        let t = t[0].unwrap();
        assert!(
            (t - planar_t).abs() < 1e-8,
            "case {i}: two planes {t} s, planar {planar_t} s"
        );
    }
    let loose = first_impacts(&drop_file(2e-5, 12, 1e-8));
    let tight = first_impacts(&drop_file(2e-5, 12, 1e-10));
    let mut seen = [0; 2];
    for (i, (a, b)) in loose.iter().zip(&tight).enumerate() {
        let who = first(*b);
        assert_eq!(first(*a), who, "case {i}: {a:?} against {b:?}");
        let k = match who {
            First::A => 0,
            First::B => 1,
            other => panic!("case {i}: {other:?} with a couple unbalance"),
        };
        seen[k] += 1;
        let (ta, tb) = (a[k].unwrap(), b[k].unwrap());
        assert!((ta - tb).abs() < 1e-8, "case {i}: {ta} s against {tb} s");
    }
    // The couple unbalance tilts the orbit: over the phases each bearing is sometimes first.
    assert!(seen[0] > 0 && seen[1] > 0, "first A, B: {seen:?}");
}

/// The AMB failure of a RotorTwoBearings ensemble switches off both AMBs (docs/ensembles.md,
/// "One case", step 4): read back at every communication point.
#[test]
fn a_two_plane_case_fails_both_ambs() {
    let e = Ensemble::parse(&drop_file(0.0, 1, 1e-8)).unwrap();
    let vars = ["ambA.active", "ambB.active"].map(|n| e.model.variable(n, "").unwrap());
    let mut seen = Vec::new();
    case::run_sampled(&e, 0, &mut |t, read| {
        seen.push((t, vars.map(|v| read(v) == Value::Boolean(true))));
    })
    .unwrap();
    for (t, active) in seen {
        // The switch is set before the step that starts at t >= fail: read after that step.
        let expected = t < 0.01 + 1e-4 - 1e-12;
        assert_eq!(active, [expected; 2], "t = {t}");
    }
    let wrong = drop_file(0.0, 1, 1e-8).replace("rotor.chi", "amb.k");
    let err = Ensemble::parse(&wrong).unwrap_err();
    assert!(
        err.contains("base.amb.k") && err.contains("RotorTwoBearings"),
        "{err}"
    );
}

/// A drop from the bearing centre onto rotating races (both AMBs off from the start, gravity,
/// Ω = 1285.3 rad/s, stick–slip friction), each race started just below the rolling speed
/// R Ω / R_r (A at 98 %, B at 95 %) so that both catch up within 0.1 s after a few contacts.
fn rolling_setup(race: &str) -> Setup {
    let rolling_speed = 9.7e-3 * OMEGA / (9.7e-3 + 3e-4);
    let mut base = toml::Table::new();
    base.insert("gravity".into(), 9.81.into());
    base.insert("drive.Omega".into(), OMEGA.into());
    base.insert("ambA.active".into(), false.into());
    base.insert("ambB.active".into(), false.into());
    base.insert("race.motion".into(), race.into());
    base.insert("contact.frictionModel".into(), "stickSlip".into());
    if race == "rotating" {
        base.insert("bearingA.race.omega".into(), (0.98 * rolling_speed).into());
        base.insert("bearingB.race.omega".into(), (0.95 * rolling_speed).into());
    }
    Setup {
        base,
        stop: 0.1,
        step: 1e-4,
        fail: 1.0,
        tolerance: Some(1e-10),
    }
}

/// docs/two-planes.md section 9, the race rolling time per bearing: with rotating races and
/// stick–slip friction it is the planar drop's definition (docs/touchdown.md: the first
/// `Stick` event) applied to each bearing. Checked against an independent path, the physics
/// `TwoBearingSystem` run directly with the FMU's settings (its defaults, rtol 1e-10, the same
/// start): each bearing's reported rolling time is its record's first stick to 1e-9 s (the
/// event location is 1e-13 s; the two paths take the same steps), comes after its first
/// impact, and the friction heat reported with it is the bearing's heat quadrature at that
/// time to 1e-8 relative (rtol 1e-10). The recording observes every event by early-return
/// steps: its final outputs equal the store's row (`case::run`, plain steps) bit for bit.
/// With fixed races no rolling time is reported, though the rotor is in contact.
#[test]
fn each_bearing_rolls_at_its_first_stick() {
    use rotor_aux_bearing::model::{FrictionModel, RaceModel};
    use rotor_aux_bearing::solver::SolverSettings;
    use rotor_studies::analysis::touchdown::RollingBy;
    use rotor_two_bearings::contacts::quadrature::FRICTION_HEAT;
    use rotor_two_bearings::state::BEARING_STATES;
    use rotor_two_bearings::{Inputs, SpeedRamp, TwoBearingSystem};

    let setup = rolling_setup("rotating");
    let r = record(&setup).unwrap();
    assert!(r.race_rotating);

    // The independent path: the physics with the FMU's parameters, from the same start.
    let mut p = Parameters {
        gravity: 9.81,
        ..Parameters::default()
    };
    for a in &mut p.amb {
        a.active = false;
    }
    for b in &mut p.bearing {
        b.params.friction_model = FrictionModel::StickSlip;
        b.params.race_model = RaceModel::Rotating;
        b.params.slip_regularisation = 1e-3;
    }
    let mut y0 = [0.0; rotor_two_bearings::state::N];
    for (k, name) in ["bearingA.race.omega", "bearingB.race.omega"]
        .into_iter()
        .enumerate()
    {
        y0[BEARING_STATES[k].omega_r] = setup.base[name].as_float().unwrap();
    }
    let inputs = Inputs {
        drive: SpeedRamp::constant(OMEGA),
        ..Inputs::default()
    };
    let settings = SolverSettings {
        rtol: 1e-10,
        ..SolverSettings::default()
    };
    let mut system = TwoBearingSystem::new(p, inputs, &y0).unwrap();
    let mut solver = system.integrator(settings, 0.0, y0);
    solver.advance_to(&mut system, setup.stop).unwrap();

    let figures = r.drop_figures(0.0);
    for k in 0..2 {
        let rolling = r.rolling[k].unwrap_or_else(|| panic!("bearing {k} never rolls"));
        let stick = system.bearings[k]
            .first_stick
            .unwrap_or_else(|| panic!("bearing {k} never sticks in the physics"));
        let (impact, _) = system.bearings[k].first_impact.unwrap();
        assert_eq!(rolling.by, RollingBy::StickEvent);
        assert!(
            (rolling.time - stick).abs() < 1e-9,
            "bearing {k}: reported {} s, first stick {stick} s",
            rolling.time
        );
        assert!(
            rolling.time > impact,
            "bearing {k}: {rolling:?} before {impact} s"
        );
        assert!(rolling.time < setup.stop);
        // The heat at the stick, from the physics advanced to it.
        let mut to_stick = TwoBearingSystem::new(p, inputs, &y0).unwrap();
        let mut s = to_stick.integrator(settings, 0.0, y0);
        s.advance_to(&mut to_stick, stick).unwrap();
        let heat = s.quadratures()[FRICTION_HEAT + k];
        assert!(
            (rolling.heat - heat).abs() <= 1e-8 * heat,
            "bearing {k}: heat {} J, the physics' {heat} J",
            rolling.heat
        );
        assert_eq!(
            figures.bearing[k].rolling,
            Some((rolling.time, rolling.heat))
        );
    }
    // The races started differently: the bearings roll at different times.
    assert!((r.rolling[0].unwrap().time - r.rolling[1].unwrap().time).abs() > 1e-6);

    let e = Ensemble::parse(&setup.ensemble_text()).unwrap();
    let row: Vec<f64> = case::run(&e, 0).unwrap().iter().map(real).collect();
    let recorded: Vec<f64> = r.outputs.iter().map(|(_, x)| *x).collect();
    assert_eq!(
        row, recorded,
        "early-return recording against the plain steps"
    );

    let fixed = record(&rolling_setup("fixed")).unwrap();
    assert!(!fixed.race_rotating);
    assert_eq!(fixed.rolling, [None, None]);
    let f = fixed.drop_figures(0.0);
    for k in 0..2 {
        assert!(f.bearing[k].impact.is_some(), "bearing {k} touches");
        assert_eq!(f.bearing[k].rolling, None);
    }
}
