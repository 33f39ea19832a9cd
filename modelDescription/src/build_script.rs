//! The one rendering routine of the FMUs' build scripts: check a variable table against the
//! FMI 2.0 rules, then write its modelDescription.xml and GUID into `OUT_DIR`, where the
//! library includes them (`include_str!`, `include!`).

use std::env;
use std::fs;
use std::path::PathBuf;

use crate::{Enumeration, ModelInfo, Unit, Variable};

/// Checks the table of `table_file` (relative to the package, for cargo's change tracking and
/// the error message), then writes `OUT_DIR/modelDescription.xml` and `OUT_DIR/guid.rs`
/// (`pub const GUID: &str`). Panics, listing every broken rule, if the table breaks one: the
/// build fails before an FMU with an illegal description exists.
pub fn render(
    table_file: &str,
    info: &ModelInfo,
    variables: &[Variable],
    enumerations: &[Enumeration],
    units: &[Unit],
) {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed={table_file}");
    println!("cargo:rerun-if-env-changed=SOURCE_DATE_EPOCH");
    if let Err(problems) = crate::check_table(info, variables, enumerations, units) {
        panic!("{table_file} violates the FMI 2.0 rules:\n{problems}");
    }
    let guid = crate::interface_guid(info, variables, enumerations, units);
    let xml = crate::model_description_xml(
        info,
        variables,
        enumerations,
        units,
        &guid,
        &crate::generation_date_and_time(),
    );
    let out_dir = PathBuf::from(env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    let write = |name: &str, contents: &str| {
        let path = out_dir.join(name);
        fs::write(&path, contents)
            .unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
    };
    write("modelDescription.xml", &xml);
    write(
        "guid.rs",
        &format!("/// GUID of the interface in modelDescription.xml.\npub const GUID: &str = \"{guid}\";\n"),
    );
}
