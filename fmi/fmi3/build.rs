//! Generates the Rust bindings of the FMI 3.0 headers (`sys` in lib.rs) from the headers of
//! the fmi-sys this crate build-depends on (found by `fmi_headers`, which says how and why).

fn main() {
    fmi_headers::generate(&fmi_headers::Standard {
        name: "FMI 3.0",
        env_override: "FMI3_HEADERS_DIR",
        folder: "fmi-standard3/headers",
        header: "fmi3Functions.h",
        allowlist: "fmi3.*",
        // `bool` in C; declared as a byte in lib.rs so that a value other than 0 or 1 from an
        // importer is not undefined behaviour in Rust (same size and calling convention).
        blocklist: &["fmi3Boolean", "fmi3Clock"],
        out_file: "fmi3_bindings.rs",
    });
}
