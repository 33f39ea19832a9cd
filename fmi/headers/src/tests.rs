//! The JSON reader and the graph walk on a small `cargo metadata`-like document.

use std::path::Path;

use super::*;

const METADATA: &str = r#"{
  "packages": [
    {"name": "fmi2", "id": "path+file:///w/fmi/fmi2#0.1.0",
     "manifest_path": "/w/fmi/fmi2/Cargo.toml"},
    {"name": "fmi-sys", "id": "registry+x#fmi-sys@0.5.0",
     "manifest_path": "/r/fmi-sys-0.5.0/Cargo.toml"},
    {"name": "fmi-sys", "id": "registry+x#fmi-sys@0.6.0",
     "manifest_path": "/r/fmi-sys-0.6.0/Cargo.toml", "n": -1.5e3, "ok": true, "x": null,
     "escaped": "a\"b\\c\u00e9"}
  ],
  "resolve": {"nodes": [
    {"id": "path+file:///w/fmi/fmi2#0.1.0",
     "deps": [{"name": "fmi_sys", "pkg": "registry+x#fmi-sys@0.6.0"}]},
    {"id": "registry+x#fmi-sys@0.6.0", "deps": []}
  ]}
}"#;

#[test]
fn the_dependency_is_the_one_the_graph_names_not_the_newest_or_the_first() {
    let metadata = json::parse(METADATA).unwrap();
    let found = find_dependency(&metadata, Path::new("/w/fmi/fmi2/Cargo.toml"), "fmi_sys").unwrap();
    assert_eq!(found, Path::new("/r/fmi-sys-0.6.0"));
    assert_eq!(
        find_dependency(&metadata, Path::new("/w/fmi/fmi2/Cargo.toml"), "other").unwrap_err(),
        "the package being built has no dependency other"
    );
    assert!(find_dependency(&metadata, Path::new("/elsewhere/Cargo.toml"), "fmi_sys").is_err());
}

#[test]
fn json_values_and_escapes_are_read() {
    let metadata = json::parse(METADATA).unwrap();
    let third = &metadata.get("packages").unwrap().as_array().unwrap()[2];
    assert_eq!(third.get("n"), Some(&json::Value::Number(-1500.0)));
    assert_eq!(third.get("ok"), Some(&json::Value::Bool(true)));
    assert_eq!(third.get("x"), Some(&json::Value::Null));
    assert_eq!(third.get("escaped").unwrap().as_str(), Some("a\"b\\cé"));
    assert!(json::parse("{\"a\": [1, 2,]}").is_err());
    assert!(json::parse("[1] 2").is_err());
}
