use super::*;

/// docs/interface.md is the rendering of the tables (the issue's "generated from the
/// table, or checked against it by a test": both).
#[test]
fn docs_interface_md_is_rendered_from_the_tables() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/interface.md");
    let expected = interface_markdown();
    if std::env::var_os("UPDATE_DOCS").is_some() {
        std::fs::write(&path, &expected).unwrap();
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == expected,
        "{} is not the rendering of the variable tables: run \
         `UPDATE_DOCS=1 cargo test -p fmu_packager interface_doc`",
        path.display()
    );
}

#[test]
fn every_variable_of_both_fmus_has_a_row() {
    let md = interface_markdown();
    for product in ALL {
        for v in product.interface.variables {
            let row = format!("| `{}` | {} |", v.name, v.value_reference);
            assert!(
                md.contains(&row),
                "{}: no row for {}",
                product.model_identifier(),
                v.name
            );
        }
    }
}
