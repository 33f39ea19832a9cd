//! documentation/index.html, generated from the same variable table as modelDescription.xml.

use std::fmt::Write;

use model_description::{BaseType, Causality, Enumeration, Variable};

use crate::product::Product;

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

pub(crate) fn number(x: Option<f64>) -> String {
    x.map_or(String::new(), |x| {
        if x != 0.0 && !(1e-3..1e5).contains(&x.abs()) {
            format!("{x:e}")
        } else {
            format!("{x}")
        }
    })
}

pub(crate) fn type_name(v: &Variable, enumerations: &[Enumeration]) -> String {
    match v.base_type {
        BaseType::Real => "Real".to_string(),
        BaseType::Integer => "Integer".to_string(),
        BaseType::Boolean => "Boolean".to_string(),
        BaseType::Enumeration(i) => {
            let e = &enumerations[i];
            let items: Vec<String> = e
                .items
                .iter()
                .map(|(name, value, _)| format!("{name} = {value}"))
                .collect();
            format!("Enumeration ({})", items.join(", "))
        }
    }
}

pub(crate) fn start_text(v: &Variable, enumerations: &[Enumeration]) -> String {
    match (v.base_type, v.start) {
        (BaseType::Boolean, Some(s)) => (if s != 0.0 { "true" } else { "false" }).to_string(),
        (BaseType::Enumeration(i), Some(s)) => enumerations[i]
            .items
            .iter()
            .find(|(_, value, _)| f64::from(*value) == s)
            .map_or(number(Some(s)), |(name, value, _)| {
                format!("{name} ({value})")
            }),
        _ => number(v.start),
    }
}

/// The variables grouped as the documents list them: (heading, rows), empty groups left out.
pub(crate) fn sections(variables: &[Variable]) -> Vec<(&'static str, Vec<&Variable>)> {
    [
        ("Inputs", Causality::Input),
        ("Parameters", Causality::Parameter),
        ("Calculated parameters", Causality::CalculatedParameter),
        ("Outputs", Causality::Output),
        ("Local variables", Causality::Local),
    ]
    .into_iter()
    .map(|(title, causality)| {
        let rows: Vec<&Variable> = variables
            .iter()
            .filter(|v| v.causality == causality)
            .collect();
        (title, rows)
    })
    .filter(|(_, rows)| !rows.is_empty())
    .collect()
}

/// The equations section of RotorAuxBearing's page.
pub const ROTOR_EQUATIONS: &str = r#"
<h2>Equations</h2>
<p>Planar rigid rotor in the bearing plane (gyroscopic effect neglected). Rotor centre
(x, y), velocity (v<sub>x</sub>, v<sub>y</sub>), unbalance phase &theta; with
d&theta;/dt = &Omega;. With a compliant mount the bearing centre (x<sub>b</sub>, y<sub>b</sub>)
moves too; with a fixed mount it stays at 0.</p>

<h3>Contact geometry</h3>
<pre>
p = (x − x<sub>s</sub> − x<sub>b</sub>,  y − y<sub>s</sub> − y<sub>b</sub>),   r = |p|,   n = p / r,   t = (−n<sub>y</sub>, n<sub>x</sub>)
penetration            δ = r − c          (contact while δ &gt; 0)
relative velocity      v<sub>rel</sub> = (v<sub>x</sub> − v<sub>xb</sub>, v<sub>y</sub> − v<sub>yb</sub>),   δ' = v<sub>rel</sub>·n,   v<sub>t</sub> = v<sub>rel</sub>·t
slip velocity          v<sub>s</sub> = v<sub>t</sub> + R Ω      (the race does not rotate)
</pre>

<h3>Contact forces</h3>
<p>Normal force magnitude N &ge; 0 (never adhesive; clamped to 0):</p>
<ul>
<li>linear (<code>contact.law = linear</code>): N = k<sub>c</sub> δ</li>
<li>Hertz with Hunt–Crossley damping (<code>contact.law = hertz</code>):
    N = k<sub>H</sub> δ<sup>3/2</sup> (1 + 3/2 α δ')</li>
</ul>
<p>Coulomb friction of magnitude μN opposes the slip, F<sub>f</sub> = −μ N sgn(v<sub>s</sub>) t,
with the sign function regularised near v<sub>s</sub> = 0 so that the right-hand side stays
finite. Contact force on the rotor F<sub>c</sub> = −N n + F<sub>f</sub>; the bearing receives
−F<sub>c</sub>.</p>

<h3>Unbalance, AMB and gravity</h3>
<pre>
F<sub>u</sub>   = m e ( Ω² cos θ + Ω' sin θ ,  Ω² sin θ − Ω' cos θ )     (θ integrated, so Ω may vary)
F<sub>amb</sub> = active · ( −k<sub>1</sub> (x, y) − d<sub>1</sub> (v<sub>x</sub>, v<sub>y</sub>) ) + (F<sub>x,in</sub>, F<sub>y,in</sub>)
F<sub>g</sub>   = (0, −m g)   on the rotor,   (0, −m<sub>b</sub> g) on a compliant bearing
</pre>

<h3>Equations of motion</h3>
<pre>
m  (x'', y'')   = F<sub>amb</sub> + F<sub>u</sub> + F<sub>c</sub> + F<sub>g</sub>
m<sub>b</sub> (x<sub>b</sub>'', y<sub>b</sub>'') = −k<sub>2</sub> (x<sub>b</sub>, y<sub>b</sub>) − d<sub>2</sub> (v<sub>xb</sub>, v<sub>yb</sub>) − F<sub>c</sub> + F<sub>gb</sub>      (compliant mount only)
</pre>
<p>Nondimensional outputs: ω<sub>n</sub> = √(k<sub>1</sub>/m), τ = ω<sub>n</sub> t,
X = x/c, Y = y/c, η = Ω/ω<sub>n</sub>, N̄ = N/(k<sub>1</sub> c). Whirl speed
ψ' = (p × v<sub>rel</sub>)/r², whirl ratio ψ'/Ω (negative: backward whirl).</p>
"#;

/// The standard an archive follows, for the page's first lines.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Standard {
    Fmi2,
    Fmi3,
}

/// What the FMI 3.0 archive's page says of its interface (docs/fmi3.md).
fn fmi3_note(product: &Product) -> String {
    let me = if product.interface.info.model_exchange.is_some() {
        " and Model Exchange (event indicators as variables from value reference 1000000 on)"
    } else {
        ""
    };
    format!(
        "<p>FMI 3.0 FMU: Co-Simulation with event mode and early return{me}, model identifier \
         <code>{id}</code>, version {version}, licence {license}. SI units throughout.</p>\n\
         <p>The tables below use FMI 2.0's type names: Real variables are <code>Float64</code>, \
         Integers <code>Int32</code>, and Enumerations are read and set with \
         <code>fmi3GetInt64</code>/<code>fmi3SetInt64</code>. The FMI 3.0 description also \
         declares the independent variable <code>time</code> (value reference 0).</p>\n",
        id = escape(product.interface.info.model_identifier),
        version = escape(product.interface.info.version),
        license = escape(product.interface.info.license),
    )
}

/// The whole page of `product` in its archive of `standard`; `plot` is an `<svg>` element of
/// the default experiment, if one was rendered.
pub fn index_html(product: &Product, plot: Option<&str>, standard: Standard) -> String {
    let info = product.interface.info;
    let enumerations = product.interface.enumerations;
    let experiment = info.default_experiment;
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>{name}</title>\n<style>\n\
         body {{ font-family: sans-serif; max-width: 60em; margin: 2em auto; padding: 0 1em; line-height: 1.4; }}\n\
         table {{ border-collapse: collapse; font-size: 90%; }}\n\
         th, td {{ border: 1px solid #ccc; padding: 0.2em 0.5em; text-align: left; vertical-align: top; }}\n\
         th {{ background: #f0f0f0; }}\n pre {{ background: #f7f7f7; padding: 0.6em; overflow-x: auto; }}\n\
         </style>\n</head>\n<body>\n<h1>{name}</h1>\n<p>{description}</p>\n",
        name = escape(info.model_name),
        description = escape(info.description),
    );
    match standard {
        Standard::Fmi2 => {
            let _ = writeln!(
                h,
                "<p>FMI 2.0 Co-Simulation FMU, model identifier <code>{id}</code>, version \
                 {version}, licence {license}. SI units throughout.</p>",
                id = escape(info.model_identifier),
                version = escape(info.version),
                license = escape(info.license),
            );
        }
        Standard::Fmi3 => h.push_str(&fmi3_note(product)),
    }
    h.push_str(product.equations_html);

    h.push_str("<h2>Default experiment</h2>\n");
    let _ = writeln!(
        h,
        "<p>From t = {} s to {} s, communication step {} s, tolerance {}, {}</p>",
        number(Some(experiment.start_time)),
        number(Some(experiment.stop_time)),
        number(Some(experiment.step_size)),
        number(Some(experiment.tolerance)),
        product.experiment_note,
    );
    match plot {
        Some(svg) => {
            h.push_str("<figure>\n");
            h.push_str(svg);
            h.push_str("<figcaption>Default experiment, simulated with this FMU.</figcaption>\n</figure>\n");
        }
        None => h.push_str(
            "<p><em>No plot: this archive was packaged without a simulated default run \
             (package-fmu --plot-csv).</em></p>\n",
        ),
    }

    h.push_str("<h2>Variables</h2>\n");
    for (title, rows) in sections(product.interface.variables) {
        let _ = writeln!(h, "<h3>{title}</h3>");
        h.push_str(
            "<table>\n<tr><th>name</th><th>value ref.</th><th>type</th><th>causality</th>\
             <th>variability</th><th>initial</th><th>unit</th><th>start</th><th>min</th>\
             <th>max</th><th>description</th></tr>\n",
        );
        for v in rows {
            let _ = writeln!(
                h,
                "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>\
                 <td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                escape(v.name),
                v.value_reference,
                escape(&type_name(v, enumerations)),
                v.causality.as_str(),
                v.variability.as_str(),
                v.effective_initial().and_then(|i| i.as_str()).unwrap_or(""),
                escape(v.unit.unwrap_or("")),
                escape(&start_text(v, enumerations)),
                number(v.min),
                number(v.max),
                escape(v.description),
            );
        }
        h.push_str("</table>\n");
    }
    h.push_str("<p>Licence: see <a href=\"licenses/LICENSE.txt\">licenses/LICENSE.txt</a>.</p>\n</body>\n</html>\n");
    h
}

#[cfg(test)]
mod tests;
