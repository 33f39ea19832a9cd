//! The ensemble file, the draws and one case against docs/ensembles.md.

use super::draws::{fnv, mix, uniform01};
use super::*;

/// The ensemble of these tests (a data file, as the Python tests' fixtures are).
const FILE: &str = include_str!("tests-ensemble.toml");

/// SplitMix64 and FNV-1a known answers: mix(0) is SplitMix64's first output from seed 0
/// (0xE220A8397B1DCDAF), FNV-1a 64 of "" is its offset basis and of "a" 0xAF63DC4C8601EC8C.
#[test]
fn the_hashes_are_splitmix64_and_fnv1a() {
    assert_eq!(std::f64::consts::TAU.to_string(), "6.283185307179586");
    assert_eq!(mix(0), 0xE220_A839_7B1D_CDAF);
    assert_eq!(fnv(""), 0xCBF2_9CE4_8422_2325);
    assert_eq!(fnv("a"), 0xAF63_DC4C_8601_EC8C);
    let u = uniform01(1, 2, "contact.mu", 0);
    let h = mix(mix(mix(mix(1) ^ 2) ^ fnv("contact.mu")));
    assert_eq!(u, (h >> 11) as f64 / 9007199254740992.0);
}

#[test]
fn a_file_is_parsed_and_expanded_by_the_contract() {
    let e = Ensemble::parse(FILE).unwrap();
    assert_eq!(e.cases(), 6);
    assert_eq!(e.run.steps, 40);
    assert_eq!(e.varied(), ["contact.law", "contact.mu", "rotor.theta"]);
    // Case 4: grid point 4 / 3 = 1, the second law (hertz = 2).
    let v = e.values(4);
    assert_eq!(v["contact.law"], Value::Integer(2));
    assert_eq!(v["race.motion"], Value::Integer(2));
    assert_eq!(v["drive.Omega"], Value::Real(1285.0));
    let u0 = uniform01(7, 4, "rotor.theta", 0);
    assert_eq!(v["rotor.theta"], Value::Real(std::f64::consts::TAU * u0));
    // A case's values do not depend on the others: the same from a fresh parse.
    assert_eq!(Ensemble::parse(FILE).unwrap().values(4), v);
}

#[test]
fn bad_files_are_refused_naming_the_key() {
    // (what the file says instead, the message)
    let cases = [
        (
            ("count = 3", "count = 0"),
            "count: expected a whole number >= 1",
        ),
        (
            ("gravity = 9.81", "bogus = 1"),
            "base.bogus: \"bogus\" is no variable",
        ),
        (
            ("gravity = 9.81", "gravity = true"),
            "base.gravity: true is not a value of gravity",
        ),
        (
            (
                "\"race.motion\" = \"rotating\"",
                "\"race.motion\" = \"spinning\"",
            ),
            "base.race.motion",
        ),
        (
            ("[draw.\"contact.mu\"]", "[draw.\"contact.N\"]"),
            "draw.contact.N: contact.N is not a parameter",
        ),
        (
            ("normal = [0.015, 0.002]", "normal = [0.015, -1]"),
            "is negative",
        ),
        (
            (
                "[grid]\n\"contact.law\"",
                "[draw.\"contact.law\"]\nuniform = [0, 1]\n[grid]\n\"clearance\"",
            ),
            "draw.contact.law.uniform: contact.law is not a Real",
        ),
        (
            (
                "\"contact.law\" = [\"linear\", \"hertz\"]",
                "\"contact.mu\" = [0.01, 0.02]",
            ),
            "grid.contact.mu: contact.mu is drawn too",
        ),
        (("seed = 7", "seed = 7\nextra = 1"), "unknown key \"extra\""),
        (("step = 1e-4", "step = 3e-4"), "run: stop / step"),
        (
            ("\"rotor.x\", \"touchdown.rolled\"", "\"rotor.theta\""),
            "outputs: rotor.theta is drawn or on the grid",
        ),
        (
            ("\"contact.Nmax\",", "\"contact.Nmux\","),
            "outputs: \"contact.Nmux\" is no variable",
        ),
    ];
    for ((from, to), message) in cases {
        assert!(FILE.contains(from), "{from}");
        let err = Ensemble::parse(&FILE.replace(from, to)).unwrap_err();
        assert!(err.contains(message), "{to}: {err}");
    }
}
/// A case runs the model in-process; the same case twice gives the same row bit for bit, and
/// a value the model refuses makes a row with its error.
#[test]
fn a_case_is_reproducible_and_a_refused_value_is_its_error() {
    let e = Ensemble::parse(FILE).unwrap();
    let a = case::run(&e, 1).unwrap();
    assert_eq!(case::run(&e, 1).unwrap(), a);
    assert_eq!(a.len(), 4);
    let bad = Ensemble::parse(&format!("{FILE}\n[draw.\"rotor.m\"]\nlist = [-1.0]\n")).unwrap();
    let err = case::run(&bad, 0).unwrap_err();
    assert!(err.contains("rotor.m"), "{err}");
    let line = store::row(&bad, 0, &Err(err));
    assert!(line.ends_with('"') && line.starts_with("0,"), "{line}");
}

/// The store resumes: the cases present are skipped, a torn last line is cut off (its case
/// runs again), a row appended twice is kept once, and another ensemble file is refused.
#[test]
fn the_store_resumes_and_refuses_another_file() {
    let dir = std::env::temp_dir().join(format!("ensemble-store-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let e = Ensemble::parse(FILE).unwrap();
    let row = |i| {
        store::row(
            &e,
            i,
            &Ok(vec![
                Value::Integer(1),
                Value::Real(0.5),
                Value::Real(-1e-5),
                Value::Boolean(true),
            ]),
        )
    };
    let mut s = store::Store::open(&dir, &e).unwrap();
    s.append(0, &row(0)).unwrap();
    s.append(2, &row(2)).unwrap();
    s.append(2, &row(2)).unwrap();
    drop(s);
    let path = dir.join("cases.csv");
    let mut text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(text.lines().count(), 3, "{text}");
    assert!(
        text.lines().nth(2).unwrap().ends_with(",1,0.5,-1e-5,1,"),
        "{text}"
    );
    text.push_str("5,0.1,2.0");
    std::fs::write(&path, &text).unwrap();
    let s = store::Store::open(&dir, &e).unwrap();
    assert_eq!(s.done, [0, 2].into_iter().collect());
    assert_eq!(std::fs::read_to_string(&path).unwrap().lines().count(), 3);
    drop(s);
    // The same content in another layout resumes; other content is refused.
    let relaid = Ensemble::parse(&format!("# a comment\n{FILE}")).unwrap();
    assert_eq!(store::Store::open(&dir, &relaid).unwrap().done.len(), 2);
    let other = Ensemble::parse(&FILE.replace("seed = 7", "seed = 8")).unwrap();
    let err = store::Store::open(&dir, &other).err().unwrap();
    assert!(err.contains("another ensemble file"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
