//! The graph walk on a small `cargo metadata`-like document.

use std::path::Path;

use super::*;

const METADATA: &str = r#"{
  "packages": [
    {"name": "fmi2", "id": "path+file:///w/fmi/fmi2#0.1.0",
     "manifest_path": "/w/fmi/fmi2/Cargo.toml"},
    {"name": "fmi-sys", "id": "registry+x#fmi-sys@0.5.0",
     "manifest_path": "/r/fmi-sys-0.5.0/Cargo.toml"},
    {"name": "fmi-sys", "id": "registry+x#fmi-sys@0.6.0",
     "manifest_path": "/r/fmi-sys-0.6.0/Cargo.toml"}
  ],
  "resolve": {"nodes": [
    {"id": "path+file:///w/fmi/fmi2#0.1.0",
     "deps": [{"name": "fmi_sys", "pkg": "registry+x#fmi-sys@0.6.0"}]},
    {"id": "registry+x#fmi-sys@0.6.0", "deps": []}
  ]}
}"#;

#[test]
fn the_dependency_is_the_one_the_graph_names_not_the_newest_or_the_first() {
    let metadata: serde_json::Value = serde_json::from_str(METADATA).unwrap();
    let found = find_dependency(&metadata, Path::new("/w/fmi/fmi2/Cargo.toml"), "fmi_sys").unwrap();
    assert_eq!(found, Path::new("/r/fmi-sys-0.6.0"));
    assert_eq!(
        find_dependency(&metadata, Path::new("/w/fmi/fmi2/Cargo.toml"), "other").unwrap_err(),
        "the package being built has no dependency other"
    );
    assert!(find_dependency(&metadata, Path::new("/elsewhere/Cargo.toml"), "fmi_sys").is_err());
}
