//! The `rotor-studies` program: every subcommand writes a non-empty CSV and SVG picture and
//! says where; a bifurcation sweep resumes after an interruption.

use std::path::Path;

mod common;
use common::*;

fn non_empty(path: &Path, min_lines: usize) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(
        text.lines().count() >= min_lines,
        "{} has {} lines",
        path.display(),
        text.lines().count()
    );
    if path.extension().is_some_and(|e| e == "svg") {
        assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"));
        assert!(text.contains("<text"), "labels are SVG text");
    }
}

#[test]
fn help_explains_every_option_with_its_unit() {
    for cmd in [
        "simulate",
        "poincare",
        "bifurcation",
        "run-up",
        "run-down",
        "touchdown",
        "drop",
    ] {
        let help = studies(&[cmd, "--help"]);
        for flag in [
            "--clearance",
            "--contact-law",
            "--kc",
            "--mu",
            "--rotor-x",
            "--scenario",
            "--out",
        ] {
            assert!(help.contains(flag), "{cmd} --help lacks {flag}");
        }
        assert!(
            help.contains("(m)") && help.contains("(N/m)"),
            "{cmd}: units"
        );
    }
}

#[test]
fn simulate_and_poincare_write_csv_and_svg() {
    let d = dir("sim");
    let p = d.join("sim");
    let out = studies(&command("simulate --eta 1.28 --contact-law linear --bearing-xs 0.8c --kc 1e8 --periods 20 --per-period 16", &p));
    assert!(out.contains("wrote") && out.contains("sim.svg"), "{out}");
    non_empty(&d.join("sim.csv"), 20 * 16 + 2);
    non_empty(&d.join("sim.svg"), 10);

    let scenario = d.join("case.toml");
    std::fs::write(
        &scenario,
        "contact.law = \"linear\"\ncontact.kc = 1e8\nbearing.xs = \"0.8c\"\ndrive.eta = 1.15\n",
    )
    .unwrap();
    let p = d.join("sec");
    let out = studies(&words(&format!(
        "poincare --scenario {} --transient 500 --sampled 60 --out {}",
        scenario.display(),
        p.display()
    )));
    assert!(out.contains(": P2 "), "the scenario's period-2 case: {out}");
    non_empty(&d.join("sec.csv"), 61);
    non_empty(&d.join("sec.svg"), 10);
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn bifurcation_writes_files_and_resumes() {
    let d = dir("bif");
    let p = d.join("bif");
    let args = command(
        "bifurcation --from 0.94 --to 0.98 --step 0.01 --transient 300 --sampled 30",
        &p,
    );
    let out = studies(&args);
    assert!(out.contains("15 points to run"), "{out}");
    let points = d.join("bif-points.csv");
    non_empty(&points, 2 + 15);
    non_empty(&d.join("bif-section.csv"), 1 + 15 * 30);
    non_empty(&d.join("bif.svg"), 10);
    // Interrupt: drop the last 4 point rows; the rerun does only those.
    let text = std::fs::read_to_string(&points).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    std::fs::write(&points, lines[..lines.len() - 4].join("\n") + "\n").unwrap();
    let out = studies(&args);
    assert!(
        out.contains("4 points to run (11 already finished, resumed)"),
        "{out}"
    );
    let again = std::fs::read_to_string(&points).unwrap();
    assert_eq!(again.lines().count(), 2 + 15);
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn run_up_and_down_write_csv_and_svg() {
    let d = dir("run");
    let p = d.join("up");
    let out = studies(&command(
        "run-up --from-eta 0.9 --to-eta 1.1 --duration 0.3 --settle 50 --return",
        &p,
    ));
    assert!(out.contains("contact starts"), "{out}");
    non_empty(&d.join("up.csv"), 100);
    non_empty(&d.join("up-revolutions.csv"), 20);
    non_empty(&d.join("up.svg"), 10);
    let p = d.join("down");
    let out = studies(&command("run-down --profile exponential --from-eta 1.1 --to-eta 0.9 --time-constant 1.0 --settle 50", &p));
    assert!(out.contains("Ω0 e^(-t/T)"), "{out}");
    non_empty(&d.join("down.csv"), 100);
    non_empty(&d.join("down.svg"), 10);
    std::fs::remove_dir_all(&d).ok();
}

/// `campbell` (docs/two-planes.md section 4): four modes at each of the 201 speeds, and the
/// forward synchronous critical speeds of the two-plane rotor at √(Σk/m) = 856.870 rad/s
/// (cylindrical) and √(k_θ/(I_t − I_p)) = 1241.723 rad/s (conical, MODEL row 24's bracket),
/// shifted by the AMBs' damping by less than 1e-3 relative (the damped frequencies; measured
/// 1.5e-4 and 3.0e-4); with I_t = 0.0125 kg m² the conical one moves to √(k_θ/(0.0115)).
#[test]
fn campbell_writes_the_modes_and_the_critical_speeds() {
    let d = dir("campbell");
    let critical = |name: &str, extra: &str| -> Vec<(f64, String)> {
        let p = d.join(name);
        let out = studies(&command(&format!("campbell{extra}"), &p));
        assert!(out.contains("critical speed (conical, forward)"), "{out}");
        non_empty(&d.join(format!("{name}.svg")), 10);
        let modes = std::fs::read_to_string(d.join(format!("{name}.csv"))).unwrap();
        assert_eq!(modes.lines().count(), 1 + 4 * 201, "four modes per speed");
        let text = std::fs::read_to_string(d.join(format!("{name}-critical.csv"))).unwrap();
        text.lines()
            .skip(1)
            .map(|l| {
                let f: Vec<&str> = l.split(',').collect();
                (f[0].parse().unwrap(), f[2].to_string())
            })
            .collect()
    };
    let k_theta = 2.0 * 1.2335e6 * 0.1f64.powi(2);
    let rel = |a: f64, b: f64| (a - b).abs() / b;
    let c = critical("default", "");
    assert_eq!(c.len(), 2, "{c:?}");
    assert_eq!(
        (c[0].1.as_str(), c[1].1.as_str()),
        ("cylindrical", "conical")
    );
    assert!(
        rel(c[0].0, (2.0 * 1.2335e6 / 3.36f64).sqrt()) < 1e-3,
        "{c:?}"
    );
    assert!(
        rel(c[1].0, (k_theta / (0.017 - 0.001f64)).sqrt()) < 1e-3,
        "{c:?}"
    );
    let c = critical("light", " --rotor-It 0.0125");
    assert!(
        rel(c[1].0, (k_theta / (0.0125 - 0.001f64)).sqrt()) < 1e-3,
        "{c:?}"
    );
}
