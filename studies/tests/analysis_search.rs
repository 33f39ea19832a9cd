//! What the search of issue 14 added to rotor-studies: starts on the race and in a whirl,
//! the section phase, and the two-setting map (its CSV, its agreement with single
//! `poincare` runs, resuming, a basin of attraction over start settings).

use std::collections::HashSet;
use std::f64::consts::TAU;

use rotor_aux_bearing::model::system::state;
use rotor_aux_bearing::model::ContactLaw;
use rotor_studies::analysis::map::{parse_row, Axis, MapRow};
use rotor_studies::analysis::setup::{
    backward_whirl_ratio, whirl_orbit_radius, Case, StartKind, StartSpec,
};

mod common;
use common::*;

/// The friction-driven backward whirl of docs/model.md row 10 with Table 1's ζ and μ.
fn table1_whirl_ratio() -> f64 {
    let p = Case::default().params;
    let (zeta, mu) = (p.damping_ratio(), p.friction_coefficient);
    -(zeta / mu + (1.0 + (zeta / mu).powi(2)).sqrt())
}

fn whirl_case() -> Case {
    let mut case = Case::default();
    case.set_eta(0.55);
    case.start = StartSpec {
        kind: StartKind::Whirl,
        ..StartSpec::default()
    };
    case
}

/// Distance from the bearing centre (units of c) and ψ'/ω_n of the simulation's state.
fn radius_and_whirl(sim: &rotor_aux_bearing::simulation::Simulation) -> (f64, f64) {
    let p = sim.params();
    let y = sim.state();
    let rel = [
        y[state::X] - p.misalignment[0],
        y[state::Y] - p.misalignment[1],
    ];
    let r2 = rel[0] * rel[0] + rel[1] * rel[1];
    (
        r2.sqrt() / p.clearance,
        (rel[0] * y[state::VY] - rel[1] * y[state::VX]) / r2 / p.natural_frequency(),
    )
}

#[test]
fn the_backward_whirl_start_has_the_friction_driven_ratio_and_its_orbit_radius() {
    let case = whirl_case();
    // issue 14: |ψ'|/ω_n = ζ/μ + √(1 + ζ²/μ²) = 2.688 at μ = 0.015
    let w = table1_whirl_ratio();
    assert!((w + 2.6876).abs() < 1e-4, "W = {w}");
    assert_eq!(backward_whirl_ratio(&case.params), Some(w));
    let sim = case.start().unwrap();
    let (r, ratio) = radius_and_whirl(&sim);
    assert!((ratio - w).abs() < 1e-9 * w.abs(), "ψ'/ω_n = {ratio}");
    // the model's own output agrees (whirl.speed, docs/model.md §5)
    let o = sim.outputs();
    let wn = case.params.natural_frequency();
    assert!((o.whirl_speed / wn - w).abs() < 1e-9 * w.abs());
    // the radius solves K̂ (A − 1)^{3/2} = A (W² − 1), K̂ = kH √c / k1 (docs/model.md row 8)
    let a = whirl_orbit_radius(&case.params, w).unwrap();
    assert!((r - a).abs() < 1e-12 * a, "r = {r} c, A = {a}");
    let p = &case.params;
    let k_hat = p.hertz_stiffness * p.clearance.sqrt() / p.amb_stiffness;
    assert!((k_hat - 16.850).abs() < 1e-3, "K̂ = {k_hat}");
    let residual = k_hat * (a - 1.0).powf(1.5) - a * (w * w - 1.0);
    assert!(residual.abs() < 1e-10 * a * (w * w - 1.0), "{residual}");
    assert!((a - 1.7466).abs() < 1e-4, "A = {a}");
    // in contact from the start, with the Hertz force holding the whirl
    assert!(o.contact_active);
}

/// Without unbalance the start is on an exact circular orbit: over 0.02 s (about 40 whirl
/// revolutions) r and ψ' stay on it to 1e-7, where a radius error of 1e-4 c would ring at
/// the radial frequency with that amplitude.
#[test]
fn without_unbalance_the_backward_whirl_start_stays_on_its_orbit() {
    let mut case = whirl_case();
    case.params.eccentricity = 0.0;
    case.settings.rtol = 1e-10;
    let mut sim = case.start().unwrap();
    let (a, w) = radius_and_whirl(&sim);
    let mut worst: (f64, f64) = (0.0, 0.0);
    for k in 1..=200 {
        sim.advance_to(k as f64 * 1e-4).unwrap();
        let (r, ratio) = radius_and_whirl(&sim);
        worst = (worst.0.max((r - a).abs()), worst.1.max((ratio - w).abs()));
    }
    assert!(
        worst.0 < 1e-7 * a && worst.1 < 1e-7 * w.abs(),
        "largest deviation: r {:e} c, ψ'/ω_n {:e}",
        worst.0,
        worst.1
    );
    assert_eq!(sim.outputs().contact_count, 0, "never left the race");
}

#[test]
fn the_whirl_orbit_radius_of_the_linear_law_is_row_10s() {
    // docs/model.md row 10: μ = 0.1, kc = 1e8 N/m: whirl −1.1886 ω_n, A = 1.01029
    let mut p = Case::default().params;
    p.friction_coefficient = 0.1;
    p.contact_law = ContactLaw::PiecewiseLinear;
    p.linear_stiffness = 1e8;
    let w = backward_whirl_ratio(&p).unwrap();
    assert!((w + 1.18863).abs() < 1e-5, "W = {w}");
    let a = whirl_orbit_radius(&p, w).unwrap();
    assert!((a - 1.01029).abs() < 1e-5, "A = {a}");
    // kc = 1e7 N/m is too soft for the whirl of μ = 0.015: κ = 4.05 < W² − 1 = 6.22
    p.friction_coefficient = 0.015;
    p.linear_stiffness = 1e7;
    assert_eq!(whirl_orbit_radius(&p, table1_whirl_ratio()), None);
    // below |W| = 1 the AMB alone holds any circle inside: no contact orbit
    assert_eq!(whirl_orbit_radius(&Case::default().params, -0.9), None);
}

#[test]
fn a_start_on_the_race_is_at_rest_one_micrometre_in_from_the_offset_bearing_centre() {
    let mut case = Case::default();
    case.params.misalignment = [0.8 * case.params.clearance, 0.0];
    case.start = StartSpec {
        kind: StartKind::Race,
        angle: std::f64::consts::FRAC_PI_2,
        ..StartSpec::default()
    };
    let y = case.check_start().unwrap();
    let c = case.params.clearance;
    assert!((y[state::X] - 0.8 * c).abs() < 1e-18, "x = {}", y[state::X]);
    assert!(
        (y[state::Y] - (c + 1e-6)).abs() < 1e-18,
        "y = {}",
        y[state::Y]
    );
    assert_eq!((y[state::VX], y[state::VY]), (0.0, 0.0));
    // the start moves with the offset when the offset is set afterwards
    case.set("bearing.xs", 0.0).unwrap();
    assert!(case.check_start().unwrap()[state::X].abs() < 1e-18);
    assert!((case.get("start.radius").unwrap() - (1.0 + 1e-6 / c)).abs() < 1e-12);
}

#[test]
fn the_start_flags_place_the_rotor_and_refuse_what_does_not_exist() {
    let d = dir("start");
    let p = d.join("whirl");
    // ψ'/ω_n = −2.688 at r = 1.5 c: the first sample of the history (t = 0)
    let out = studies(&command("simulate --eta 0.55 --start whirl --start-ratio -2.688 --start-radius 1.5 --start-angle 0.3 --periods 1 --per-period 8", &p));
    assert!(out.contains("start in whirl"), "{out}");
    let text = std::fs::read_to_string(d.join("whirl.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let first: Vec<f64> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    let col = |name: &str| first[header.iter().position(|h| *h == name).unwrap()];
    assert_eq!(col("t"), 0.0);
    assert!((col("radius") - 1.5).abs() < 1e-12, "r = {}", col("radius"));
    // whirl.ratio is ψ'/Ω: times η it is ψ'/ω_n
    let psi = col("whirl_ratio") * col("eta");
    assert!((psi + 2.688).abs() < 1e-9, "ψ'/ω_n = {psi}");
    assert!((col("Y").atan2(col("X")) - 0.3).abs() < 1e-12);
    // linear kc = 1e7 has no whirl orbit at the default ratio: refused, saying why
    let e = refused(&[
        "poincare",
        "--contact-law",
        "linear",
        "--start",
        "whirl",
        "--out",
        d.join("x").to_str().unwrap(),
    ]);
    assert!(e.contains("no circular whirl orbit"), "{e}");
    let e = refused(&["poincare", "--start", "whirl", "--rotor-x", "0.5c"]);
    assert!(e.contains("--rotor-x"), "{e}");
    let e = refused(&["poincare", "--start-radius", "1.2"]);
    assert!(e.contains("--start race or whirl"), "{e}");
}

/// The section θ ≡ θ0: every sample's phase η τ is θ0 (mod 2π) to 1e-7 rad (θ = Ω t from
/// θ(0) = 0; after 300 periods θ is about 2000 rad, rounding about 1e-12 of it), and a
/// periodic motion has the same period on every section.
#[test]
fn the_section_phase_sets_where_the_section_samples() {
    let d = dir("phase");
    for phase in ["0", "1.0", "-2.5"] {
        let p = d.join(format!("phase{phase}"));
        let out = studies(&words(&format!("poincare --bearing-xs 0.8c --eta 1.28 --transient 200 --sampled 100 --section-phase {} --out {}", phase, p.display())));
        // α = 5 s/m at η = 1.28: one impact per period (docs/figures.md, Fig. 7 as stated)
        assert!(out.contains(": P1 ("), "{out}");
        let theta0: f64 = phase.parse().unwrap();
        let text = std::fs::read_to_string(d.join(format!("phase{phase}.csv"))).unwrap();
        let eta = Case::default().params.drive_speed_for(1.28)
            / Case::default().params.natural_frequency();
        let mut n = 0;
        for line in text.lines().skip(1) {
            let tau: f64 = line.split(',').nth(1).unwrap().parse().unwrap();
            let off = (eta * tau - theta0).rem_euclid(TAU);
            let off = off.min(TAU - off);
            assert!(off < 1e-7, "θ − θ0 = {off} at τ = {tau}");
            n += 1;
        }
        assert_eq!(n, 100);
    }
}

#[test]
fn log_axes_are_evenly_spaced_in_log10() {
    let a = Axis::spaced("contact.alpha", 0.01, 10.0, 4, true).unwrap();
    assert_eq!(a.values, vec![0.01, 0.1, 1.0, 10.0]);
    assert_eq!(a.coordinates(), vec![-2.0, -1.0, 0.0, 1.0]);
    assert!(Axis::spaced("contact.alpha", 0.0, 1.0, 3, true).is_err());
    let b = Axis::spaced("eta", 1.2, 1.36, 17, false).unwrap();
    assert_eq!(b.values.len(), 17);
    assert!((b.values[8] - 1.28).abs() < 1e-12);
}

fn map_rows(path: &std::path::Path) -> Vec<MapRow> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter_map(parse_row)
        .collect()
}

/// The `poincare` result line's motion, λ and contact fraction.
fn poincare_line(out: &str) -> (String, f64, f64) {
    let line = out.lines().find(|l| l.starts_with("sampled")).unwrap();
    let motion = line.split(": ").nth(1).unwrap().split(" (").next().unwrap();
    let lambda = line
        .split("λ = ")
        .nth(1)
        .unwrap()
        .split(' ')
        .next()
        .unwrap();
    let fraction = line
        .split("contact fraction ")
        .nth(1)
        .unwrap()
        .split(',')
        .next()
        .unwrap();
    (
        motion.to_string(),
        lambda.parse().unwrap(),
        fraction.parse().unwrap(),
    )
}

/// A 3 × 2 map over η × α (log axis) with the 0.8 c offset: its CSV has each grid point
/// once with the grid's values; two of its points, one chaotic (η = 1.30, α = 0.001 s/m:
/// λ ≈ 0.27 in the search of docs/figures.md) and one periodic (η = 1.30, α = 5 s/m), are
/// what single `poincare` runs of the same set-up give: the same motion, λ and contact
/// fraction (the same code path, so to 1e-12); a second run resumes with nothing to do.
#[test]
fn the_map_has_every_grid_point_and_agrees_with_single_poincare_runs() {
    let d = dir("map");
    let p = d.join("map");
    let args = command("map --bearing-xs 0.8c --x eta 1.26:1.30:3 --y contact.alpha 0.001:5:2:log --transient 300 --sampled 200 --threads 2", &p);
    let out = studies(&args);
    assert!(out.contains("6 points to run"), "{out}");
    let rows = map_rows(&d.join("map.csv"));
    assert_eq!(rows.len(), 6);
    let cells: HashSet<(usize, usize)> = rows.iter().map(|r| (r.ix, r.iy)).collect();
    assert_eq!(cells.len(), 6);
    for r in &rows {
        let x = [1.26, 1.28, 1.30][r.ix];
        let y = [0.001, 5.0][r.iy];
        assert!(
            (r.x - x).abs() < 1e-12 && (r.y - y).abs() < 1e-12 * y,
            "{r:?}"
        );
        assert!((r.eta - x).abs() < 1e-12);
    }
    let svg = std::fs::read_to_string(d.join("map.svg")).unwrap();
    assert!(svg.contains("<rect") && svg.contains("log₁₀ contact.alpha"));
    for (iy, alpha) in [(0, "0.001"), (1, "5")] {
        let line = format!(
            "poincare --bearing-xs 0.8c --eta 1.3 --alpha {alpha} --transient 300 --sampled 200"
        );
        let single = studies(&command(&line, &d.join(format!("single{iy}"))));
        let (motion, lambda, fraction) = poincare_line(&single);
        let r = rows.iter().find(|r| r.ix == 2 && r.iy == iy).unwrap();
        assert_eq!(r.motion.unwrap().label(), motion, "α = {alpha}");
        if lambda.is_nan() {
            assert!(r.lyapunov.is_nan());
        } else {
            // the printed λ has 4 decimals
            assert!(
                (r.lyapunov - lambda).abs() < 5e-5 + 1e-12,
                "{} {lambda}",
                r.lyapunov
            );
        }
        assert!((r.contact_fraction - fraction).abs() < 5e-5 + 1e-12);
        if iy == 0 {
            assert_eq!(motion, "chaotic", "{single}");
        } else {
            assert_eq!(motion, "P1", "{single}");
        }
    }
    let again = studies(&args);
    assert!(
        again.contains("0 points to run (6 already finished"),
        "{again}"
    );
    assert_eq!(map_rows(&d.join("map.csv")).len(), 6);
    // The other Lyapunov estimate is another set-up: the file is refused, not mixed into.
    let mut other = args.to_vec();
    other.extend(["--lyapunov-method", "two-trajectory"]);
    let e = refused(&other);
    assert!(e.contains("lyapunov_method=TwoTrajectory"), "{e}");
    assert_eq!(map_rows(&d.join("map.csv")).len(), 6);
}

/// A basin over start settings at η = 0.55: the backward whirl's circular orbit (r = 1.7466 c
/// at ψ' = −2.688 ω_n) is a saddle; a start 0.05 c inside it falls off the race (no contact
/// after the transient), one 0.05 c outside runs away into the continuous backward whirl
/// (contact throughout, ψ'/Ω < 0), the map's regimes say so.
#[test]
fn a_basin_map_over_the_start_radius_tells_where_the_whirl_starts_end() {
    let d = dir("basin");
    let p = d.join("basin");
    studies(&command("map --eta 0.55 --start whirl --x start.radius 1.70:1.80:2 --y start.ratio -2.6876:-2.6876:1 --transient 200 --sampled 50 --no-lyapunov --threads 2", &p));
    let rows = map_rows(&d.join("basin.csv"));
    assert_eq!(rows.len(), 2);
    let inner = rows.iter().find(|r| r.ix == 0).unwrap();
    let outer = rows.iter().find(|r| r.ix == 1).unwrap();
    assert_eq!(inner.regime(), "no contact", "{inner:?}");
    assert_eq!(outer.regime(), "backward whirl", "{outer:?}");
    assert_eq!(outer.contact_fraction, 1.0);
    assert!(outer.whirl_contact < -1.0, "{outer:?}");
}

/// Fig. 7 under the reading of docs/figures.md (Hertz, α = 0.08 s/m, bearing offset 0.75 c,
/// η = 1.28, from rest, at the search's rtol 1e-10 and d0 = 1e-5 and 1e-7): chaotic by both
/// estimates, λ > 0.02 per period at both separations (measured 0.154 and 0.161) and K > 0.9
/// (0.985); and at Table 1's α = 5 s/m the same set-up is period-1.
#[test]
fn fig_7_under_the_reading_is_chaotic_by_both_estimates() {
    let d = dir("fig7");
    let run = |alpha: &str, d0: &str| {
        let line = format!("poincare --bearing-xs 0.75c --alpha {alpha} --eta 1.28 --rtol 1e-10 --separation {d0} --transient 1000 --sampled 1000");
        let out = studies(&command(&line, &d.join(format!("a{alpha}-{d0}"))));
        let (motion, lambda, _) = poincare_line(&out);
        let k: f64 = out
            .split("K = ")
            .nth(1)
            .unwrap()
            .split(')')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        (motion, lambda, k)
    };
    for d0 in ["1e-5", "1e-7"] {
        let (motion, lambda, k) = run("0.08", d0);
        assert_eq!(motion, "chaotic", "d0 = {d0}");
        assert!((0.1..0.25).contains(&lambda), "λ = {lambda} at d0 = {d0}");
        assert!(k > 0.9, "K = {k}");
    }
    let (motion, _, _) = run("5", "1e-5");
    assert_eq!(motion, "P1");
}

#[test]
fn map_help_names_its_axes_starts_and_units() {
    let help = studies(&["map", "--help"]);
    for flag in [
        "--x",
        "--y",
        "FROM:TO:N",
        "--start",
        "--start-ratio",
        "--start-radius",
        "--section-phase",
        "--no-lyapunov",
        "--fresh",
    ] {
        assert!(help.contains(flag), "map --help lacks {flag}");
    }
    assert!(help.contains("(rad)") && help.contains("(m)"), "units");
}

/// The time-mean whirl ratio of a section counts the turns about the bearing centre: the
/// linear unbalance response at η = 0.55 (a synchronous circle of 0.042 c about the origin,
/// docs/model.md row 14) turns once per period about a centred bearing (+1) and not at all
/// about one offset by 0.75 c, which the orbit does not enclose (0); to 1e-9, after 200
/// periods of transient (the free motion decays by e^{−ζ ω_n t}, 1e-10 after 120 periods).
#[test]
fn the_time_mean_whirl_ratio_counts_turns_about_the_bearing_centre() {
    use rotor_studies::analysis::section::{sample, settle};
    for (offset, turns) in [(0.0, 1.0), (0.75, 0.0)] {
        let mut case = Case::default();
        case.set_eta(0.55);
        case.params.misalignment = [offset * case.params.clearance, 0.0];
        let mut sim = case.start().unwrap();
        settle(&mut sim, 200).unwrap();
        let section = sample(&mut sim, 50).unwrap();
        assert_eq!(section.onsets, 0);
        assert!(
            (section.whirl_time_mean - turns).abs() < 1e-9,
            "offset {offset} c: {}",
            section.whirl_time_mean
        );
    }
}
