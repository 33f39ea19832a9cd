//! The whole Lyapunov spectrum on request (`classify_with_spectrum`, `poincare --spectrum`,
//! `map --spectrum`) for every motion, periodic orbits included (their exponents are the
//! Floquet exponents, not NaN), and a bifurcation sweep of a parameter other than η, which
//! needs its range.
//!
//! The case: the misaligned bearing with linear contact at η = 1.15 (docs/figures.md Fig. 3b,
//! `tests/analysis_classify.rs`): a period-2 orbit with two impacts a period. Its check is in
//! closed form (docs/lyapunov.md, table "sum of the exponents, linear contact"): tr J = −2 d1/m
//! in every contact mode (the linear contact's and the slip friction's forces depend on the
//! positions only) and det S = 1 at every impact, so by Liouville the exponents per period
//! sum to −2 d1/m T. Tolerance: 1e-6 relative, as `tests/lyapunov.rs`'s
//! `the_sum_of_the_exponents_is_the_mean_divergence` (the integration's error; measured there
//! 1e-7), and the divergence quadrature to 1e-8 relative.

mod common;
use common::*;

#[path = "support/cases.rs"]
mod cases;
use cases::{assert_sum_is, classified, misaligned};

use rotor_studies::analysis::classify::Motion;
use rotor_studies::analysis::classify::{classify_with_spectrum, ClassifySettings};
use rotor_studies::analysis::section::{sample, settle};

/// −2 d1/m T of the misaligned linear case at η = 1.15: the closed-form sum per period.
fn closed_form_sum() -> f64 {
    let case = misaligned(1.15);
    -2.0 * case.params.amb_damping / case.params.mass * case.forcing_period()
}

#[test]
fn a_periodic_orbit_has_a_finite_spectrum_summing_to_the_divergence() {
    let case = misaligned(1.15);
    let mut sim = case.start().unwrap();
    settle(&mut sim, 500).unwrap();
    let after = sim;
    let section = sample(&mut sim, 100).unwrap();
    let plain = classified(&case, &section, &after);
    assert_eq!(plain.motion, Motion::Periodic(2));
    assert!(plain.lyapunov.is_nan(), "no exponent without the spectrum");

    let settings = ClassifySettings {
        spectrum: true,
        ..ClassifySettings::default()
    };
    let (c, s) = classify_with_spectrum(&section, &after, case.settings, &settings).unwrap();
    let s = s.expect("asked for");
    assert_eq!(c.motion, plain.motion, "the same motion with the spectrum");
    assert_eq!(
        (c.best_return, c.best_period),
        (plain.best_return, plain.best_period)
    );
    assert_eq!(s.exponents.len(), 4);
    assert!(
        s.exponents.iter().all(|l| l.is_finite() && *l < 0.0),
        "{s:?}"
    );
    assert_eq!(c.lyapunov, s.largest(), "λ is the largest Floquet exponent");
    assert!(
        s.saltations >= 2 * 100,
        "two impacts a period: {}",
        s.saltations
    );
    let exact = closed_form_sum();
    assert!(
        s.saltation_log_det.abs() <= 1e-9,
        "det S = 1 at every impact"
    );
    assert_sum_is("P2 at 1.15", &s, exact);
}

/// The number after `key` in `text` (up to the next space, comma, semicolon or parenthesis).
fn number_after(text: &str, key: &str) -> f64 {
    let at = text
        .find(key)
        .unwrap_or_else(|| panic!("{key:?} in {text}"))
        + key.len();
    let s: String = text[at..]
        .trim_start()
        .chars()
        .take_while(|c| !matches!(c, ' ' | ',' | ';' | '(' | ')'))
        .collect();
    s.parse()
        .unwrap_or_else(|_| panic!("{key:?}: {s:?} in {text}"))
}

const MISALIGNED_LINEAR: [&str; 6] = [
    "--contact-law",
    "linear",
    "--kc",
    "1e8",
    "--bearing-xs",
    "0.8c",
];

#[test]
fn poincare_prints_the_spectrum_of_a_periodic_orbit() {
    let d = dir("poincare-spectrum");
    let out = d.join("sec");
    let mut args = vec!["poincare", "--eta", "1.15", "--sampled", "100"];
    args.extend(MISALIGNED_LINEAR);
    args.extend(["--spectrum", "--out", out.to_str().unwrap()]);
    let text = studies(&args);
    assert!(text.contains(": P2 "), "{text}");
    assert!(text.contains("Floquet exponents"), "{text}");
    let lambda = number_after(&text, "λ =");
    assert!(
        lambda.is_finite() && lambda < 0.0,
        "λ of the summary: {text}"
    );
    let sum = number_after(&text, "Σλ =");
    let liouville = number_after(&text, "divergence + Σ ln|det S| =");
    let exact = closed_form_sum();
    assert!(
        (sum - exact).abs() <= 1e-6 * exact.abs(),
        "{sum} against {exact}"
    );
    assert!((liouville - exact).abs() <= 1e-6 * exact.abs());
    // without the flag: the summary as before, λ not computed for a periodic orbit
    let mut args = vec!["poincare", "--eta", "1.15", "--sampled", "100"];
    args.extend(MISALIGNED_LINEAR);
    args.extend(["--out", out.to_str().unwrap()]);
    let text = studies(&args);
    assert!(
        text.contains("λ = NaN") && !text.contains("Lyapunov spectrum"),
        "{text}"
    );
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn map_fills_lambda_of_periodic_points_with_the_spectrum() {
    let d = dir("map-spectrum");
    let out = d.join("map");
    let lambdas = |spectrum: bool| -> (String, Vec<f64>) {
        let mut args = vec![
            "map",
            "--x",
            "eta",
            "1.15:1.15:1",
            "--y",
            "contact.mu",
            "0.015:0.016:2",
            "--sampled",
            "60",
            "--threads",
            "1",
            "--fresh",
        ];
        args.extend(MISALIGNED_LINEAR);
        if spectrum {
            args.push("--spectrum");
        }
        args.extend(["--out", out.to_str().unwrap()]);
        let text = studies(&args);
        let csv = std::fs::read_to_string(d.join("map.csv")).unwrap();
        let mut lines = csv.lines().skip(1);
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let col = header
            .iter()
            .position(|h| *h == "lyapunov_per_period")
            .unwrap();
        let values = lines
            .map(|l| l.split(',').nth(col).unwrap().parse().unwrap())
            .collect();
        (text, values)
    };
    let (_, plain) = lambdas(false);
    assert_eq!(plain.len(), 2);
    assert!(plain.iter().all(|l| l.is_nan()), "periodic: not computed");
    let (text, with) = lambdas(true);
    assert!(with.iter().all(|l| l.is_finite() && *l < 0.0), "{with:?}");
    assert_eq!(text.matches("Lyapunov spectrum").count(), 2, "{text}");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn bifurcation_over_another_parameter_needs_its_range() {
    for line in [
        "bifurcation --param contact.mu",
        "bifurcation --param contact.mu --from 0.1 --to 0.2",
    ] {
        let e = refused(&words(line));
        assert!(
            e.contains(
                "bifurcation --param contact.mu: give its range with --from, --to and --step"
            ),
            "{line}: {e}"
        );
    }
    let d = dir("bif-mu");
    let out = d.join("mu");
    let text = studies(&command("bifurcation --param contact.mu --from 0.1 --to 0.2 --step 0.1 --protocol same-ic --transient 10 --sampled 10", &out));
    assert!(
        text.contains("sweeping contact.mu over 2 values (0.1 … 0.2, step 0.1)"),
        "{text}"
    );
    std::fs::remove_dir_all(&d).ok();
}
