use super::*;
use crate::product::{AMB_CONTROLLER, ROTOR_AUX_BEARING};

#[test]
fn lists_every_variable_with_its_unit_and_causality() {
    for product in [&ROTOR_AUX_BEARING, &AMB_CONTROLLER] {
        lists_every_variable(product);
    }
    let html = index_html(&ROTOR_AUX_BEARING, None, Standard::Fmi2);
    assert!(html.contains("No plot"));
    assert!(html.contains("F<sub>u</sub>"));
    let html = index_html(&AMB_CONTROLLER, None, Standard::Fmi2);
    assert!(
        html.contains("kd s/(T<sub>f</sub> s + 1)"),
        "controller equations"
    );
}

fn lists_every_variable(product: &Product) {
    let html = index_html(product, None, Standard::Fmi2);
    for v in product.interface.variables {
        let row_start = format!(
            "<tr><td><code>{}</code></td><td>{}</td>",
            v.name, v.value_reference
        );
        let row = html
            .lines()
            .find(|l| l.starts_with(&row_start))
            .unwrap_or_else(|| panic!("no row for {}", v.name));
        assert!(
            row.contains(&format!("<td>{}</td>", v.causality.as_str())),
            "{row}"
        );
        if let Some(unit) = v.unit {
            assert!(row.contains(&format!("<td>{}</td>", escape(unit))), "{row}");
        }
    }
}

#[test]
fn embeds_the_plot_when_given() {
    let html = index_html(
        &ROTOR_AUX_BEARING,
        Some("<svg id=\"p\"></svg>\n"),
        Standard::Fmi2,
    );
    assert!(html.contains("<figure>\n<svg id=\"p\"></svg>"));
    assert!(!html.contains("No plot"));
    assert!(html.contains("contact.law") && html.contains("hertz (2)"));
}
