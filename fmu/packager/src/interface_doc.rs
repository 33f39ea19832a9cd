//! docs/interface.md: the interface of every FMU, rendered from their variable tables (the
//! same tables as modelDescription.xml). The test below fails when the committed file and the
//! tables disagree; `UPDATE_DOCS=1 cargo test -p fmu_packager interface_doc` rewrites it.

use std::fmt::Write;

use crate::documentation::{number, sections, start_text, type_name};
use crate::product::{Product, ALL};

/// The whole of docs/interface.md.
pub fn interface_markdown() -> String {
    let mut md = String::from(
        "# The interface\n\n\
         <!-- Generated from src/interface.rs, models/amb_controller/src/interface.rs and \
         models/rotor_two_bearings/src/interface.rs by \
         fmu/packager/src/interface_doc.rs; do not edit by hand: \
         `UPDATE_DOCS=1 cargo test -p fmu_packager interface_doc` rewrites it. -->\n\n\
         The variables of the project's FMUs, exactly as their modelDescription.xml \
         declares them. Names are structured (`component.quantity`), units are SI, and each \
         table has one value-reference space for all base types. The rotor's model and its \
         parameters' sources are in docs/model.md; how each variable is bound to the model \
         (one table row and its accessor) is in docs/architecture.md.\n",
    );
    for product in ALL {
        product_section(&mut md, product);
    }
    md
}

fn product_section(md: &mut String, product: &Product) {
    let info = &product.interface.info;
    let _ = write!(
        md,
        "\n## {}\n\n{}.\n\nGUID `{}`; default experiment {} s to {} s, step {} s, tolerance {}.\n",
        info.model_identifier,
        info.description,
        product.guid,
        number(Some(info.default_experiment.start_time)),
        number(Some(info.default_experiment.stop_time)),
        number(Some(info.default_experiment.step_size)),
        number(Some(info.default_experiment.tolerance)),
    );
    for (title, rows) in sections(product.interface.variables) {
        let _ = write!(
            md,
            "\n### {title}\n\n| name | vr | type | variability | initial | unit | start | min | max | description |\n|---|---|---|---|---|---|---|---|---|---|\n"
        );
        for v in rows {
            let _ = writeln!(
                md,
                "| `{}` | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                v.name,
                v.value_reference,
                type_name(v, product.interface.enumerations),
                v.variability.as_str(),
                v.effective_initial().and_then(|i| i.as_str()).unwrap_or(""),
                v.unit.unwrap_or(""),
                start_text(v, product.interface.enumerations),
                number(v.min),
                number(v.max),
                v.description.replace('|', "\\|"),
            );
        }
    }
}

#[cfg(test)]
mod tests;
