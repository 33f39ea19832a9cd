//! Generates the Rust bindings of the FMI 2.0 headers (`sys` in lib.rs) from the headers of
//! the fmi-sys this crate build-depends on (found by `fmi_headers`, which says how and why).

fn main() {
    fmi_headers::generate(&fmi_headers::Standard {
        name: "FMI 2.0",
        env_override: "FMI2_HEADERS_DIR",
        folder: "fmi-standard2/headers",
        header: "fmi2Functions.h",
        allowlist: "fmi2.*",
        blocklist: &[],
        out_file: "fmi2_bindings.rs",
    });
}
