//! Bifurcation sweeps: the contact-free branch end of the default model, continuation, and
//! resuming an interrupted sweep from its files.

use rotor_studies::analysis::classify::{ClassifySettings, Motion};
use rotor_studies::analysis::setup::Case;
use rotor_studies::analysis::sweep::{
    grid, point_count, read_summary, run_sweep, Branch, Direction, Protocol, SweepFiles, SweepSpec,
};

/// η where the linear steady amplitude (e/c) η² / √((1-η²)² + (2ζη)²) reaches 1 (below
/// resonance), by bisection.
fn contact_free_branch_end(case: &Case) -> f64 {
    let p = &case.params;
    let (ec, zeta) = (p.eccentricity / p.clearance, p.damping_ratio());
    let amp =
        |eta: f64| ec * eta * eta / ((1.0 - eta * eta).powi(2) + (2.0 * zeta * eta).powi(2)).sqrt();
    let (mut lo, mut hi) = (0.5, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if amp(mid) < 1.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    0.5 * (lo + hi)
}

/// The branches: the same initial state, continuation up and down.
const SAME: Branch = (Protocol::SameInitial, Direction::Up);
const UP: Branch = (Protocol::Continuation, Direction::Up);
const DOWN: Branch = (Protocol::Continuation, Direction::Down);

fn spec(branches: Vec<Branch>, from: f64, to: f64, step: f64) -> SweepSpec {
    SweepSpec {
        case: Case::default(),
        parameter: "eta".into(),
        values: grid(from, to, step),
        transient: 500,
        sampled: 50,
        classify: ClassifySettings::default(),
        branches,
    }
}

/// docs/model.md §6: for the default parameters the contact-free branch ends near η ≈ 0.958. The
/// sweep (paper's protocol, from rest) must switch from no-contact period-1 to contact
/// within one step of the formula's value.
#[test]
fn contact_free_branch_ends_where_the_linear_amplitude_reaches_the_clearance() {
    let step = 0.004;
    let s = spec(vec![SAME], 0.93, 0.99, step);
    let eta_end = contact_free_branch_end(&s.case);
    assert!((eta_end - 0.958).abs() < 1e-3, "formula: {eta_end}");
    let points = run_sweep(&s, &Default::default(), |_| {});
    assert_eq!(points.len(), s.values.len());
    let last_free = points
        .iter()
        .filter(|p| p.classification.motion == Motion::NoContactPeriod1)
        .map(|p| p.eta)
        .fold(f64::NEG_INFINITY, f64::max);
    let first_contact = points
        .iter()
        .filter(|p| p.section.contact_fraction > 0.0)
        .map(|p| p.eta)
        .fold(f64::INFINITY, f64::min);
    assert!(
        last_free < eta_end && eta_end <= first_contact,
        "{last_free} < {eta_end} ≤ {first_contact}"
    );
    assert!(first_contact - last_free <= step * 1.0001);
    // Every point below is contact-free, every point above in contact (full annular rub:
    // forward synchronous, period-1).
    for p in &points {
        if p.eta < eta_end {
            assert_eq!(
                p.classification.motion,
                Motion::NoContactPeriod1,
                "η = {}",
                p.eta
            );
        } else {
            assert_eq!(
                p.classification.motion,
                Motion::Periodic(1),
                "η = {}",
                p.eta
            );
            assert!(
                p.section.contact_fraction > 0.99,
                "full rub at η = {}",
                p.eta
            );
            assert_eq!(p.whirl_direction(), "forward");
        }
    }
}

/// Continuation up keeps the rub above η = 1.049 where the contact-free branch resumes
/// (hysteresis), while the down chain, started from rest at the top, is contact-free there.
#[test]
fn continuation_shows_the_hysteresis_of_the_rub() {
    let s = spec(vec![UP, DOWN], 0.98, 1.10, 0.04);
    let points = run_sweep(&s, &Default::default(), |_| {});
    let at = |d: Direction, eta: f64| {
        points
            .iter()
            .find(|p| p.direction == d && (p.eta - eta).abs() < 1e-9)
            .unwrap()
    };
    assert!(at(Direction::Up, 1.10).section.contact_fraction > 0.99);
    assert_eq!(
        at(Direction::Down, 1.10).classification.motion,
        Motion::NoContactPeriod1
    );
    // The up chain carried its state: its points start where the previous one ended.
    assert!(at(Direction::Up, 0.98).end_time < at(Direction::Up, 1.02).end_time);
}

/// An interrupted sweep resumes: the finished points are read back from the files, the
/// continuation chain restarts from the stored end state and the result equals the
/// uninterrupted run.
#[test]
fn interrupted_sweep_resumes_from_its_files() {
    let dir = std::env::temp_dir().join(format!("rotor-studies-resume-{}", std::process::id()));
    let prefix = dir.join("sweep");
    let s = spec(vec![SAME, UP], 0.94, 1.00, 0.02);
    let full = run_sweep(&s, &Default::default(), |_| {});

    // First run: keep only the first two points of each branch (as if interrupted).
    let (files, finished) = SweepFiles::open(&prefix, "test config", true).unwrap();
    assert!(finished.is_empty());
    let files = std::sync::Mutex::new(files);
    for r in full.iter().filter(|r| r.index < 2) {
        files.lock().unwrap().append(r).unwrap();
    }
    drop(files);
    // A stray, half-written section row of an unfinished point is cleaned away on resume.
    std::fs::OpenOptions::new()
        .append(true)
        .open(dir.join("sweep-section.csv"))
        .map(|mut f| std::io::Write::write_all(&mut f, b"same-ic,up,3,1.0,1.0,0,1,2,3,4,5,6,0\n"))
        .unwrap()
        .unwrap();

    assert!(SweepFiles::open(&prefix, "another config", false).is_err());
    let (files, finished) = SweepFiles::open(&prefix, "test config", false).unwrap();
    assert_eq!(finished.len(), 4);
    assert_eq!(point_count(&s, &finished), 4);
    let files = std::sync::Mutex::new(files);
    let rest = run_sweep(&s, &finished, |r| files.lock().unwrap().append(r).unwrap());
    assert_eq!(rest.len(), 4);
    for r in &rest {
        let same = full
            .iter()
            .find(|f| (f.protocol, f.direction, f.index) == (r.protocol, r.direction, r.index))
            .unwrap();
        assert_eq!(r.classification.motion, same.classification.motion);
        assert_eq!(
            r.end_time, same.end_time,
            "resumed chain ends at the same time"
        );
        for (a, b) in r.end_state.iter().zip(&same.end_state) {
            assert!((a - b).abs() <= 1e-12 * (1.0 + b.abs()), "{a} vs {b}");
        }
    }
    let rows = read_summary(&dir.join("sweep-points.csv"), "test config").unwrap();
    assert_eq!(rows.len(), 8);
    let sections = std::fs::read_to_string(dir.join("sweep-section.csv")).unwrap();
    assert_eq!(
        sections.lines().count(),
        1 + 8 * 50,
        "header + 50 samples per point"
    );
    std::fs::remove_dir_all(&dir).ok();
}
