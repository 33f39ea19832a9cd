//! The one routine the build scripts of `fmi2` and `fmi3` share: the FMI headers of the
//! exact `fmi-sys` package the calling crate build-depends on, and bindgen on them.
//!
//! How the headers are found: `$CARGO metadata --format-version 1 --offline --locked
//! --filter-platform $HOST` on the calling crate's manifest gives the resolved dependency
//! graph; the calling package's node names the `fmi_sys` package it depends on, and that
//! package's `manifest_path` is the unpacked crate, whose `fmi-standard2/headers` and
//! `fmi-standard3/headers` hold the standard's headers. So the headers are those of the
//! version in Cargo.lock, whatever else the registry holds. (fmi-sys has no `links` key, so
//! there is no `DEP_` metadata; its own bindings are not used because its `fmi2` feature links
//! a `#[no_mangle] callback_log` that an FMU would export, and its `fmi3Boolean` is `bool`
//! where the glue reads a byte.) `--offline` and `--locked`: cargo has already resolved and
//! unpacked everything the build needs, so nothing is fetched or rewritten; `--filter-platform`
//! keeps cargo from asking for the packages of other platforms, which it has not downloaded.
//! An environment variable (`FMI2_HEADERS_DIR`, `FMI3_HEADERS_DIR`) overrides the search.

use std::env;
use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

/// One FMI version's headers and bindings.
pub struct Standard {
    /// "FMI 2.0", for messages.
    pub name: &'static str,
    /// The environment variable that names the headers' folder instead.
    pub env_override: &'static str,
    /// The headers' folder inside the fmi-sys crate.
    pub folder: &'static str,
    /// The header bindgen reads.
    pub header: &'static str,
    /// The items kept (`fmi2.*`).
    pub allowlist: &'static str,
    /// Types the crate declares itself instead.
    pub blocklist: &'static [&'static str],
    /// The file written to `OUT_DIR`.
    pub out_file: &'static str,
}

/// Writes the bindings of `standard` into `OUT_DIR` (call from a build script).
pub fn generate(standard: &Standard) {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-env-changed={}", standard.env_override);
    let out_dir = PathBuf::from(env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    let headers = env::var_os(standard.env_override)
        .map(PathBuf::from)
        .unwrap_or_else(|| fmi_sys_dir().join(standard.folder));
    let header = headers.join(standard.header);
    println!("cargo:rerun-if-changed={}", header.display());
    let mut builder = bindgen::Builder::default()
        .header(header.to_string_lossy())
        .allowlist_item(standard.allowlist);
    for ty in standard.blocklist {
        builder = builder.blocklist_type(ty);
    }
    let bindings = builder
        .generate()
        .unwrap_or_else(|e| panic!("bindgen failed on {}: {e}", header.display()));
    bindings
        .write_to_file(out_dir.join(standard.out_file))
        .unwrap_or_else(|e| panic!("cannot write the {} bindings: {e}", standard.name));
}

/// The folder of the `fmi-sys` package that the crate being built depends on, from the
/// resolved graph of `cargo metadata`.
pub fn fmi_sys_dir() -> PathBuf {
    let manifest_dir = PathBuf::from(env::var_os("CARGO_MANIFEST_DIR").expect("set by cargo"));
    let manifest = manifest_dir.join("Cargo.toml");
    let metadata = cargo_metadata(&manifest);
    find_dependency(&metadata, &manifest, "fmi_sys").unwrap_or_else(|why| {
        panic!(
            "cannot find the fmi-sys package of {} in `cargo metadata`: {why}; set \
             FMI2_HEADERS_DIR/FMI3_HEADERS_DIR to the headers' folder",
            manifest.display()
        )
    })
}

fn cargo_metadata(manifest: &Path) -> Value {
    let cargo = env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut command = Command::new(cargo);
    command
        .args(["metadata", "--format-version", "1", "--offline", "--locked"])
        .arg("--manifest-path")
        .arg(manifest);
    // Build-dependencies are built for the host, the library for the target.
    for var in ["HOST", "TARGET"] {
        if let Some(triple) = env::var_os(var) {
            command.arg("--filter-platform").arg(triple);
        }
    }
    let output = command
        .output()
        .unwrap_or_else(|e| panic!("cannot run cargo metadata: {e}"));
    if !output.status.success() {
        panic!(
            "cargo metadata failed ({}): {}",
            output.status,
            String::from_utf8_lossy(&output.stderr)
        );
    }
    let text = String::from_utf8(output.stdout).expect("cargo metadata writes UTF-8");
    serde_json::from_str(&text)
        .unwrap_or_else(|why| panic!("cannot read cargo metadata's output: {why}"))
}

fn manifest_path(package: &Value) -> Option<&str> {
    package.get("manifest_path").and_then(Value::as_str)
}

fn id(package: &Value) -> Option<&str> {
    package.get("id").and_then(Value::as_str)
}

/// The folder of the package that the package of `manifest` depends on under `dep_name`
/// (the name as the code sees it: `fmi_sys`).
fn find_dependency(metadata: &Value, manifest: &Path, dep_name: &str) -> Result<PathBuf, String> {
    let packages = metadata.get("packages").and_then(Value::as_array);
    let packages = packages.ok_or("no packages")?;
    let same = |a: &str| Path::new(a) == manifest;
    let me = packages
        .iter()
        .find(|p| manifest_path(p).is_some_and(same))
        .and_then(id)
        .ok_or("the package being built is not in it")?;
    let nodes = metadata
        .get("resolve")
        .and_then(|r| r.get("nodes"))
        .and_then(Value::as_array)
        .ok_or("no resolve graph")?;
    let node = nodes
        .iter()
        .find(|n| n.get("id").and_then(Value::as_str) == Some(me))
        .ok_or("no node of the package being built")?;
    let dep = node
        .get("deps")
        .and_then(Value::as_array)
        .into_iter()
        .flatten()
        .find(|d| d.get("name").and_then(Value::as_str) == Some(dep_name))
        .and_then(|d| d.get("pkg").and_then(Value::as_str))
        .ok_or_else(|| format!("the package being built has no dependency {dep_name}"))?;
    let path = packages
        .iter()
        .find(|p| id(p) == Some(dep))
        .and_then(manifest_path)
        .ok_or_else(|| format!("no package {dep}"))?;
    Ok(Path::new(path)
        .parent()
        .expect("a manifest is in a folder")
        .to_path_buf())
}

#[cfg(test)]
mod tests;
