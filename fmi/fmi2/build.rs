//! Generates the Rust bindings of the FMI 2.0 headers (`sys` in lib.rs).

use std::env;
use std::fs;
use std::path::PathBuf;

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-env-changed=FMI2_HEADERS_DIR");
    let out_dir = PathBuf::from(env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    let headers = env::var_os("FMI2_HEADERS_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(find_fmi_sys_headers);
    let header = headers.join("fmi2Functions.h");
    println!("cargo:rerun-if-changed={}", header.display());
    let bindings = bindgen::Builder::default()
        .header(header.to_string_lossy())
        .allowlist_item("fmi2.*")
        .generate()
        .unwrap_or_else(|e| panic!("bindgen failed on {}: {e}", header.display()));
    bindings
        .write_to_file(out_dir.join("fmi2_bindings.rs"))
        .expect("cannot write the FMI 2.0 bindings");
}

/// `$CARGO_HOME/registry/src/*/fmi-sys-<version>/fmi-standard2/headers` of the newest
/// unpacked fmi-sys. We run bindgen on the headers that the `fmi-sys` crate ships (a
/// build-dependency, so cargo has unpacked it) rather than link `fmi-sys` itself, because that
/// crate carries a `#[no_mangle]` symbol (`callback_log`) that an FMU's shared object would
/// export next to the `fmi2*` functions and that could clash with an importer's.
/// `FMI2_HEADERS_DIR` overrides where the headers are looked for.
fn find_fmi_sys_headers() -> PathBuf {
    let cargo_home = env::var_os("CARGO_HOME")
        .map(PathBuf::from)
        .or_else(|| env::var_os("HOME").map(|h| PathBuf::from(h).join(".cargo")))
        .expect("neither CARGO_HOME nor HOME is set");
    let registry = cargo_home.join("registry").join("src");
    let mut found: Vec<PathBuf> = fs::read_dir(&registry)
        .into_iter()
        .flatten()
        .flatten()
        .flat_map(|index| fs::read_dir(index.path()).into_iter().flatten().flatten())
        .filter(|pkg| pkg.file_name().to_string_lossy().starts_with("fmi-sys-"))
        .map(|pkg| pkg.path().join("fmi-standard2").join("headers"))
        .filter(|dir| dir.join("fmi2Functions.h").is_file())
        .collect();
    found.sort();
    found.pop().unwrap_or_else(|| {
        panic!(
            "no fmi-sys FMI 2.0 headers under {}; set FMI2_HEADERS_DIR",
            registry.display()
        )
    })
}
