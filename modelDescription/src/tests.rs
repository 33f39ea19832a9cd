//! Tests of the writer, the checks and the GUID on a small table that exercises every kind
//! of variable.

use std::collections::HashMap;

use quick_xml::events::Event;
use quick_xml::Reader;

use crate::*;

const IN_U: u32 = 1;
const IN_ON: u32 = 2;
const P_K: u32 = 10;
const P_MODE: u32 = 11;
const CP_W: u32 = 12;
const X: u32 = 20;
const DER_X: u32 = 21;
const Y_ALL: u32 = 30;
const Y_U: u32 = 31;
const Y_NONE: u32 = 32;
const Y_COUNT: u32 = 33;

const UNITS: &[Unit] = &[
    Unit {
        name: "m",
        base: Some([0, 1, 0, 0, 0, 0, 0, 0]),
    },
    Unit {
        name: "m/s",
        base: Some([0, 1, -1, 0, 0, 0, 0, 0]),
    },
    Unit {
        name: "N/m1.5",
        base: None,
    },
];

const ENUMS: &[Enumeration] = &[Enumeration {
    name: "Toy.Mode",
    description: "a mode",
    items: &[("slow", 1, "the slow one"), ("fast", 2, "the fast one")],
}];

const fn var(
    name: &'static str,
    vr: u32,
    causality: Causality,
    variability: Variability,
) -> Variable {
    Variable {
        name,
        value_reference: vr,
        base_type: BaseType::Real,
        causality,
        variability,
        initial: Initial::Unset,
        start: None,
        unit: None,
        min: None,
        max: None,
        nominal: None,
        description: "a variable",
        dependencies: Dependencies::All,
    }
}

fn table() -> Vec<Variable> {
    use Causality as C;
    use Variability as V;
    let mut u = var("u", IN_U, C::Input, V::Continuous);
    u.start = Some(0.0);
    u.unit = Some("m");
    let mut on = var("sw.on", IN_ON, C::Input, V::Discrete);
    on.base_type = BaseType::Boolean;
    on.start = Some(1.0);
    let mut k = var("p.k", P_K, C::Parameter, V::Fixed);
    k.start = Some(2.4e9);
    k.min = Some(0.0);
    k.unit = Some("N/m1.5");
    k.description = "stiffness \"kH\" & <friends>";
    let mut mode = var("p.mode", P_MODE, C::Parameter, V::Fixed);
    mode.base_type = BaseType::Enumeration(0);
    mode.start = Some(2.0);
    let mut w = var("p.w", CP_W, C::CalculatedParameter, V::Fixed);
    w.initial = Initial::Calculated;
    let mut x = var("x", X, C::Output, V::Continuous);
    x.initial = Initial::Exact;
    x.start = Some(2.92e-5);
    x.unit = Some("m");
    x.dependencies = Dependencies::Only(&[]);
    let mut der_x = var("der_x", DER_X, C::Local, V::Continuous);
    der_x.unit = Some("m/s");
    let y_all = var("y.all", Y_ALL, C::Output, V::Continuous);
    let mut y_u = var("y.u", Y_U, C::Output, V::Continuous);
    y_u.dependencies = Dependencies::Only(&[IN_ON, IN_U]);
    let mut y_none = var("y.none", Y_NONE, C::Output, V::Continuous);
    y_none.initial = Initial::Calculated;
    y_none.dependencies = Dependencies::Only(&[]);
    let mut count = var("y.count", Y_COUNT, C::Output, V::Discrete);
    count.base_type = BaseType::Integer;
    count.dependencies = Dependencies::Only(&[]);
    vec![u, on, k, mode, w, x, der_x, y_all, y_u, y_none, count]
}

/// The base capabilities without FMU states.
const CS: CoSimulationCapabilities = CoSimulationCapabilities {
    can_get_and_set_fmu_state: false,
    can_serialize_fmu_state: false,
    ..CoSimulationCapabilities::BASE
};

const ME: ModelExchangeCapabilities = ModelExchangeCapabilities {
    completed_integrator_step_not_needed: true,
    can_be_instantiated_only_once_per_process: false,
    can_not_use_memory_management_functions: true,
    can_get_and_set_fmu_state: false,
    can_serialize_fmu_state: false,
    provides_directional_derivative: false,
};

fn info() -> ModelInfo {
    ModelInfo {
        model_name: "Toy",
        model_identifier: "Toy",
        description: "a toy",
        version: "1.0",
        author: "tests",
        copyright: "",
        license: "MIT OR Apache-2.0",
        generation_tool: "tests",
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 0.5,
            step_size: 1e-4,
            tolerance: 1e-8,
        },
        co_simulation: Some(CS),
        model_exchange: None,
        log_categories: STANDARD_LOG_CATEGORIES,
        number_of_event_indicators: 1,
        event_indicators: &[],
        continuous_states: &[ContinuousState {
            state: X,
            derivative: DER_X,
        }],
        real_types: &[RealType {
            name: "Length",
            quantity: "Length",
            unit: "m",
        }],
    }
}

/// One element of the written document: its name, attributes and the path of its parents.
#[derive(Debug)]
struct Element {
    path: String,
    attributes: HashMap<String, String>,
    empty: bool,
}

fn parse(xml: &str) -> Vec<Element> {
    let mut reader = Reader::from_str(xml);
    let mut stack: Vec<String> = Vec::new();
    let mut elements = Vec::new();
    loop {
        let event = reader.read_event().expect("well-formed XML");
        let (start, empty) = match &event {
            Event::Start(e) => (Some(e.clone()), false),
            Event::Empty(e) => (Some(e.clone()), true),
            Event::End(_) => {
                stack.pop();
                (None, false)
            }
            Event::Eof => break,
            _ => (None, false),
        };
        if let Some(e) = start {
            let name = e.name().into_inner().to_string();
            let attributes = e
                .attributes()
                .map(|a| {
                    let a = a.unwrap();
                    (
                        a.key.into_inner().to_string(),
                        a.normalized_value(quick_xml::XmlVersion::Implicit1_0)
                            .unwrap()
                            .into_owned(),
                    )
                })
                .collect();
            stack.push(name);
            elements.push(Element {
                path: stack.join("/"),
                attributes,
                empty,
            });
            if empty {
                stack.pop();
            }
        }
    }
    elements
}

fn render(info: &ModelInfo, variables: &[Variable]) -> Vec<Element> {
    check_table(info, variables, ENUMS, UNITS).expect("the toy table is legal");
    let xml = model_description_xml(info, variables, ENUMS, UNITS, "2024-01-02T03:04:05Z");
    parse(&xml)
}

fn find<'a>(elements: &'a [Element], path: &str) -> Vec<&'a Element> {
    elements.iter().filter(|e| e.path == path).collect()
}

fn attr<'a>(e: &'a Element, name: &str) -> Option<&'a str> {
    e.attributes.get(name).map(String::as_str)
}

const OUTPUTS: &str = "fmiModelDescription/ModelStructure/Outputs/Unknown";
const INITIAL_UNKNOWNS: &str = "fmiModelDescription/ModelStructure/InitialUnknowns/Unknown";
const SV: &str = "fmiModelDescription/ModelVariables/ScalarVariable";

#[test]
fn root_attributes_follow_fmi_md() {
    let doc = render(&info(), &table());
    let root = &doc[0];
    assert_eq!(root.path, "fmiModelDescription");
    assert_eq!(attr(root, "fmiVersion"), Some("2.0"));
    assert_eq!(attr(root, "variableNamingConvention"), Some("structured"));
    assert_eq!(
        attr(root, "generationDateAndTime"),
        Some("2024-01-02T03:04:05Z")
    );
    let guid = attr(root, "guid").unwrap();
    assert_eq!(
        guid,
        interface_guid(&info(), &table(), ENUMS, UNITS).as_str()
    );
    // Co-Simulation only: no event indicators, no ModelExchange element
    assert_eq!(attr(root, "numberOfEventIndicators"), None);
    assert!(find(&doc, "fmiModelDescription/ModelExchange").is_empty());
    let cs = find(&doc, "fmiModelDescription/CoSimulation");
    assert_eq!(cs.len(), 1);
    assert_eq!(attr(cs[0], "modelIdentifier"), Some("Toy"));
    assert_eq!(
        attr(cs[0], "canNotUseMemoryManagementFunctions"),
        Some("true")
    );
    assert_eq!(attr(cs[0], "canGetAndSetFMUstate"), Some("false"));
    let categories: Vec<_> = find(&doc, "fmiModelDescription/LogCategories/Category")
        .iter()
        .map(|c| attr(c, "name").unwrap().to_string())
        .collect();
    assert_eq!(
        categories,
        [
            "logEvents",
            "logStatusWarning",
            "logStatusDiscard",
            "logStatusError",
            "logStatusFatal",
            "logAll"
        ]
    );
    let experiment = find(&doc, "fmiModelDescription/DefaultExperiment")[0];
    assert_eq!(attr(experiment, "stopTime"), Some("0.5"));
    assert_eq!(attr(experiment, "tolerance"), Some("1e-8"));
}

#[test]
fn variables_carry_their_attributes_escaped_and_round_tripping() {
    let doc = render(&info(), &table());
    let vars = find(&doc, SV);
    assert_eq!(vars.len(), table().len());
    let k = vars
        .iter()
        .find(|v| attr(v, "name") == Some("p.k"))
        .unwrap();
    assert_eq!(attr(k, "description"), Some("stiffness \"kH\" & <friends>"));
    assert_eq!(
        attr(k, "initial"),
        None,
        "Unset writes no initial attribute"
    );
    let real = find(&doc, &format!("{SV}/Real"));
    // the p.k element is the second Real (after u)
    assert_eq!(attr(real[1], "start"), Some("2.4e9"));
    assert_eq!(
        attr(real[1], "start").unwrap().parse::<f64>().unwrap(),
        2.4e9
    );
    assert_eq!(attr(real[1], "unit"), Some("N/m1.5"));
    assert_eq!(
        attr(real[1], "declaredType"),
        None,
        "no type has unit N/m1.5"
    );
    assert_eq!(attr(real[0], "declaredType"), Some("Length"));
    let x_real = real.iter().find(|r| attr(r, "start") == Some("2.92e-5"));
    assert!(x_real.is_some(), "small starts use exponent form");
    let boolean = find(&doc, &format!("{SV}/Boolean"));
    assert_eq!(attr(boolean[0], "start"), Some("true"));
    let enumeration = find(&doc, &format!("{SV}/Enumeration"));
    assert_eq!(attr(enumeration[0], "declaredType"), Some("Toy.Mode"));
    assert_eq!(attr(enumeration[0], "start"), Some("2"));
    let items = find(
        &doc,
        "fmiModelDescription/TypeDefinitions/SimpleType/Enumeration/Item",
    );
    assert_eq!(items.len(), 2);
    assert_eq!(attr(items[1], "name"), Some("fast"));
    assert_eq!(attr(items[1], "value"), Some("2"));
    // without Model Exchange no derivative attribute is written
    assert!(real.iter().all(|r| attr(r, "derivative").is_none()));
    // a unit without base exponents has no BaseUnit
    let units = find(&doc, "fmiModelDescription/UnitDefinitions/Unit");
    assert_eq!(units.len(), 3);
    assert!(units[2].empty && attr(units[2], "name") == Some("N/m1.5"));
    assert_eq!(
        find(&doc, "fmiModelDescription/UnitDefinitions/Unit/BaseUnit").len(),
        2
    );
}

#[test]
fn outputs_list_every_output_with_dependencies_as_indices() {
    let doc = render(&info(), &table());
    let outputs = find(&doc, OUTPUTS);
    // outputs in table order: x (6), y.all (8), y.u (9), y.none (10), y.count (11)
    let got: Vec<(&str, Option<&str>)> = outputs
        .iter()
        .map(|u| (attr(u, "index").unwrap(), attr(u, "dependencies")))
        .collect();
    assert_eq!(
        got,
        [
            ("6", Some("")),
            ("8", None),        // Dependencies::All: attribute missing
            ("9", Some("1 2")), // vr 2 and 1 are the inputs at indices 2 and 1, sorted
            ("10", Some("")),
            ("11", Some("")),
        ]
    );
}

/// Model Exchange: an output lists the continuous states it depends on next to its inputs, as
/// indices, and a state that is an output lists itself; the checks accept states as knowns only
/// when the FMU has Model Exchange.
#[test]
fn outputs_list_the_states_they_depend_on_for_model_exchange() {
    let mut info = info();
    info.model_exchange = Some(ME);
    let mut variables = table();
    for v in &mut variables {
        match v.value_reference {
            X => *v = v.with_dependencies(&[X]),
            Y_U => *v = v.with_dependencies(&[X, IN_U]),
            _ => {}
        }
    }
    check_table(&info, &variables, ENUMS, UNITS).unwrap();
    let doc = render(&info, &variables);
    let got: Vec<(&str, Option<&str>)> = find(&doc, OUTPUTS)
        .iter()
        .map(|u| (attr(u, "index").unwrap(), attr(u, "dependencies")))
        .collect();
    // x is index 6, u index 1
    assert_eq!(got[0], ("6", Some("6")));
    assert_eq!(got[2], ("9", Some("1 6")));
    // without Model Exchange a state is no known of an output
    let e = check_table(&self::info(), &variables, ENUMS, UNITS).unwrap_err();
    assert!(e.contains("neither an input nor a state"), "{e}");
}

#[test]
fn initial_unknowns_are_calculated_outputs_and_calculated_parameters() {
    let doc = render(&info(), &table());
    let unknowns: Vec<&str> = find(&doc, INITIAL_UNKNOWNS)
        .iter()
        .map(|u| attr(u, "index").unwrap())
        .collect();
    // p.w (5, calculatedParameter); not x (6, initial exact); y.all, y.u (8, 9: initial
    // unset = calculated by default); y.none (10), y.count (11)
    assert_eq!(unknowns, ["5", "8", "9", "10", "11"]);
    assert!(find(&doc, "fmiModelDescription/ModelStructure/Derivatives").is_empty());
}

#[test]
fn no_empty_initial_unknowns_or_outputs_element() {
    // only inputs and an exact state: nothing is unknown at initialization
    let variables: Vec<Variable> = table()
        .into_iter()
        .filter(|v| v.causality == Causality::Input || v.value_reference == X)
        .collect();
    let mut info = info();
    info.continuous_states = &[];
    let doc = render(&info, &variables);
    assert!(find(&doc, "fmiModelDescription/ModelStructure/InitialUnknowns").is_empty());
    assert_eq!(find(&doc, OUTPUTS).len(), 1);

    let no_outputs: Vec<Variable> = table()
        .into_iter()
        .filter(|v| v.causality == Causality::Input)
        .collect();
    let doc = render(&info, &no_outputs);
    assert!(find(&doc, "fmiModelDescription/ModelStructure/Outputs").is_empty());
    assert_eq!(find(&doc, "fmiModelDescription/ModelStructure").len(), 1);
}

#[test]
fn model_exchange_writes_its_element_derivatives_and_event_indicators() {
    let mut info = info();
    info.model_exchange = Some(ME);
    let doc = render(&info, &table());
    assert_eq!(attr(&doc[0], "numberOfEventIndicators"), Some("1"));
    let me = find(&doc, "fmiModelDescription/ModelExchange");
    assert_eq!(me.len(), 1);
    assert_eq!(attr(me[0], "modelIdentifier"), Some("Toy"));
    // ModelExchange precedes CoSimulation (schema order)
    let pos = |p: &str| doc.iter().position(|e| e.path == p).unwrap();
    assert!(pos("fmiModelDescription/ModelExchange") < pos("fmiModelDescription/CoSimulation"));
    let derivatives = find(
        &doc,
        "fmiModelDescription/ModelStructure/Derivatives/Unknown",
    );
    assert_eq!(derivatives.len(), 1);
    assert_eq!(attr(derivatives[0], "index"), Some("7"));
    let der_x = find(&doc, &format!("{SV}/Real"))
        .into_iter()
        .find(|r| attr(r, "derivative").is_some())
        .unwrap();
    assert_eq!(
        attr(der_x, "derivative"),
        Some("6"),
        "der_x is the derivative of x"
    );
    // the derivative (local, initial calculated by default) is now an initial unknown
    let unknowns: Vec<&str> = find(&doc, INITIAL_UNKNOWNS)
        .iter()
        .map(|u| attr(u, "index").unwrap())
        .collect();
    assert_eq!(unknowns, ["5", "7", "8", "9", "10", "11"]);
}

#[test]
fn format_real_round_trips() {
    for x in [
        0.0, 1.0, 857.0, 3.36, 2.92e-5, 1e-8, 2.4e9, 2.467e6, -9.81, 1e-3, 9999999.0,
    ] {
        assert_eq!(xml::format_real(x).parse::<f64>().unwrap(), x);
    }
    assert_eq!(xml::format_real(2.467e6), "2467000");
    assert_eq!(xml::format_real(1e7), "1e7");
}

fn violations(variables: &[Variable]) -> String {
    check_table(&info(), variables, ENUMS, UNITS).expect_err("should be rejected")
}

fn changed(vr: u32, change: impl Fn(&mut Variable)) -> Vec<Variable> {
    let mut t = table();
    change(t.iter_mut().find(|v| v.value_reference == vr).unwrap());
    t
}

#[test]
fn check_accepts_the_toy_table() {
    assert_eq!(check_table(&info(), &table(), ENUMS, UNITS), Ok(()));
}

#[test]
fn check_rejects_illegal_causality_variability_pairs() {
    use Causality as C;
    use Variability as V;
    for (c, v) in [
        (C::Parameter, V::Constant),
        (C::Parameter, V::Continuous),
        (C::Input, V::Fixed),
        (C::Input, V::Constant),
        (C::Output, V::Tunable),
        (C::CalculatedParameter, V::Discrete),
        (C::Independent, V::Discrete),
    ] {
        let t = changed(P_K, |x| {
            x.causality = c;
            x.variability = v;
        });
        let e = violations(&t);
        assert!(
            e.contains("'p.k'") && e.contains("is not allowed"),
            "{c:?} {v:?}: {e}"
        );
    }
}

#[test]
fn check_rejects_illegal_initial_values() {
    // parameter with initial calculated (case B allows exact only)
    let e = violations(&changed(P_K, |x| x.initial = Initial::Calculated));
    assert!(e.contains("initial calculated is not allowed"), "{e}");
    // input with an initial attribute (case D allows none)
    let e = violations(&changed(IN_U, |x| x.initial = Initial::Exact));
    assert!(
        e.contains("'u'") && e.contains("initial exact is not allowed"),
        "{e}"
    );
    // calculated parameter with initial exact (case C allows approx, calculated)
    let e = violations(&changed(CP_W, |x| {
        x.initial = Initial::Exact;
        x.start = Some(1.0);
    }));
    assert!(e.contains("'p.w'"), "{e}");
}

#[test]
fn check_enforces_start_rules() {
    let e = violations(&changed(IN_U, |x| x.start = None));
    assert!(e.contains("an input needs a start value"), "{e}");
    let e = violations(&changed(Y_NONE, |x| x.start = Some(0.0)));
    assert!(
        e.contains("'y.none'") && e.contains("must not have a start"),
        "{e}"
    );
    // initial unset on an output means calculated: no start either
    let e = violations(&changed(Y_ALL, |x| x.start = Some(0.0)));
    assert!(
        e.contains("'y.all'") && e.contains("must not have a start"),
        "{e}"
    );
    let e = violations(&changed(X, |x| x.start = None));
    assert!(
        e.contains("'x'") && e.contains("needs a start value"),
        "{e}"
    );
    let e = violations(&changed(P_K, |x| x.start = Some(-1.0)));
    assert!(e.contains("outside [min, max]"), "{e}");
    let e = violations(&changed(P_K, |x| x.max = Some(-1.0)));
    assert!(e.contains("min 0 > max -1"), "{e}");
}

#[test]
fn check_enforces_names_references_types_and_units() {
    let e = violations(&changed(P_K, |x| x.name = "u"));
    assert!(e.contains("'u': name used twice"), "{e}");
    let e = violations(&changed(P_K, |x| x.value_reference = IN_U));
    assert!(e.contains("value reference 1 already used by 'u'"), "{e}");
    let e = violations(&changed(P_K, |x| x.name = "p..k"));
    assert!(e.contains("not a structured name"), "{e}");
    let e = violations(&changed(P_K, |x| x.description = " "));
    assert!(e.contains("has no description"), "{e}");
    let e = violations(&changed(Y_COUNT, |x| {
        x.variability = Variability::Continuous
    }));
    assert!(e.contains("only Real variables can be continuous"), "{e}");
    let e = violations(&changed(P_K, |x| x.unit = Some("furlong")));
    assert!(e.contains("unit 'furlong' is not in the unit table"), "{e}");
    let e = violations(&changed(Y_COUNT, |x| x.unit = Some("m")));
    assert!(e.contains("not Real"), "{e}");
    let e = violations(&changed(IN_ON, |x| x.start = Some(2.0)));
    assert!(e.contains("Boolean start must be 0 or 1"), "{e}");
    let e = violations(&changed(P_MODE, |x| x.start = Some(3.0)));
    assert!(e.contains("start 3 is no item of 'Toy.Mode'"), "{e}");
    let e = violations(&changed(P_MODE, |x| x.base_type = BaseType::Enumeration(5)));
    assert!(e.contains("enumeration type 5 does not exist"), "{e}");
    let e = violations(&changed(Y_U, |x| {
        x.dependencies = Dependencies::Only(&[P_K])
    }));
    assert!(e.contains("neither an input nor a state"), "{e}");
    let e = violations(&changed(Y_U, |x| {
        x.dependencies = Dependencies::Only(&[999])
    }));
    assert!(e.contains("no variable has"), "{e}");
}

#[test]
fn check_reports_every_violation() {
    let mut t = changed(IN_U, |x| x.start = None);
    t.push(t[0]);
    let e = violations(&t);
    assert!(e.lines().count() >= 3, "{e}");
}

#[test]
fn check_validates_model_info() {
    let mut i = info();
    i.model_identifier = "Rotor-Aux";
    i.log_categories = &STANDARD_LOG_CATEGORIES[1..];
    i.co_simulation = None;
    let e = check_table(&i, &table(), ENUMS, UNITS).unwrap_err();
    assert!(e.contains("not a C identifier"), "{e}");
    assert!(e.contains("'logEvents': missing"), "{e}");
    assert!(
        e.contains("neither Co-Simulation nor Model Exchange"),
        "{e}"
    );
}

#[test]
fn guid_is_stable_and_changes_with_the_interface() {
    let base = interface_guid(&info(), &table(), ENUMS, UNITS);
    assert_eq!(base, interface_guid(&info(), &table(), ENUMS, UNITS));
    assert_eq!(base.as_str().len(), 38);
    let mut seen = vec![base];
    let mut expect_new = |g: Guid| {
        assert!(!seen.contains(&g), "GUID did not change: {g}");
        seen.push(g);
    };
    let g = |t: &[Variable]| interface_guid(&info(), t, ENUMS, UNITS);
    expect_new(g(&changed(P_K, |x| x.start = Some(2.5e9))));
    expect_new(g(&changed(P_K, |x| x.name = "p.kk")));
    expect_new(g(&changed(P_K, |x| x.value_reference = 13)));
    expect_new(g(&changed(P_K, |x| x.min = None)));
    expect_new(g(&changed(P_K, |x| x.unit = Some("m"))));
    expect_new(g(&changed(P_K, |x| x.variability = Variability::Tunable)));
    expect_new(g(&changed(P_K, |x| x.description = "other")));
    expect_new(g(&changed(Y_U, |x| {
        x.dependencies = Dependencies::Only(&[IN_U])
    })));
    expect_new(g(&changed(Y_ALL, |x| {
        x.dependencies = Dependencies::Only(&[])
    })));
    expect_new(g(&table()[..table().len() - 1]));
    let mut i = info();
    i.co_simulation = Some(CoSimulationCapabilities {
        can_get_and_set_fmu_state: true,
        ..CS
    });
    expect_new(interface_guid(&i, &table(), ENUMS, UNITS));
    let mut i = info();
    i.model_exchange = Some(ME);
    expect_new(interface_guid(&i, &table(), ENUMS, UNITS));
    expect_new(interface_guid(&info(), &table(), &[], UNITS));
    expect_new(interface_guid(&info(), &table(), ENUMS, &UNITS[..2]));
}

/// The FMI 3.0 description of the same toy table (docs/fmi-conformance.md, "FMI 3.0"): what
/// FMI 3.0 §2.4 (variables, types, ModelStructure) and the contract in [`crate::fmi3`] require.
mod fmi3_description {
    use super::*;
    use crate::fmi3::{self, AccessType, EventIndicator};

    const INDICATORS: &[EventIndicator] = &[
        EventIndicator {
            name: "eventIndicator.a",
            description: "the first",
        },
        EventIndicator {
            name: "eventIndicator.b",
            description: "the second",
        },
    ];

    fn me_info() -> ModelInfo {
        let mut info = info();
        info.model_exchange = Some(ME);
        info.number_of_event_indicators = 2;
        info
    }

    /// `info` naming `indicators` (leaked: a ModelInfo holds a static list).
    fn naming(info: &ModelInfo, indicators: &[EventIndicator]) -> ModelInfo {
        ModelInfo {
            event_indicators: Box::leak(indicators.to_vec().into_boxed_slice()),
            ..*info
        }
    }

    fn render3(info: &ModelInfo, indicators: &[EventIndicator]) -> Vec<Element> {
        let info = &naming(info, indicators);
        check_table_fmi3(info, &table(), ENUMS, UNITS).expect("legal for FMI 3.0");
        let xml = model_description_fmi3_xml(info, &table(), ENUMS, UNITS, "2024-01-02T03:04:05Z");
        parse(&xml)
    }

    const VARS: &str = "fmiModelDescription/ModelVariables";
    const STRUCTURE: &str = "fmiModelDescription/ModelStructure";

    /// The variables in document order: (element, attributes).
    fn variables(doc: &[Element]) -> Vec<(&str, &Element)> {
        doc.iter()
            .filter_map(|e| {
                let element = e.path.strip_prefix(&format!("{VARS}/"))?;
                (!element.contains('/')).then_some((element, e))
            })
            .collect()
    }

    fn by_vr(doc: &[Element], vr: u32) -> (&str, &Element) {
        let all = variables(doc);
        let found: Vec<_> = all
            .into_iter()
            .filter(|(_, e)| attr(e, "valueReference") == Some(vr.to_string().as_str()))
            .collect();
        assert_eq!(found.len(), 1, "value reference {vr} declared once");
        found[0]
    }

    fn structure<'a>(doc: &'a [Element], element: &str) -> Vec<&'a Element> {
        find(doc, &format!("{STRUCTURE}/{element}"))
    }

    fn vrs(elements: &[&Element]) -> Vec<u32> {
        elements
            .iter()
            .map(|e| attr(e, "valueReference").unwrap().parse().unwrap())
            .collect()
    }

    #[test]
    fn root_and_interface_elements_carry_the_fmi3_attributes() {
        let info = me_info();
        let doc = render3(&info, INDICATORS);
        let root = &doc[0];
        assert_eq!(attr(root, "fmiVersion"), Some("3.0"));
        // instantiationToken is the FMI 2.0 GUID of the same table (contract in fmi3.rs)
        assert_eq!(
            attr(root, "instantiationToken"),
            Some(interface_guid(&info, &table(), ENUMS, UNITS).as_str())
        );
        // FMI 2.0 attributes FMI 3.0 dropped (schema: fmi3ModelDescription.xsd)
        assert_eq!(attr(root, "guid"), None);
        assert_eq!(attr(root, "numberOfEventIndicators"), None);
        let cs = find(&doc, "fmiModelDescription/CoSimulation");
        assert_eq!(cs.len(), 1);
        for (name, value) in [
            ("modelIdentifier", "Toy"),
            ("canHandleVariableCommunicationStepSize", "true"),
            ("hasEventMode", "true"),
            ("mightReturnEarlyFromDoStep", "true"),
            ("providesIntermediateUpdate", "false"),
            ("canGetAndSetFMUState", "false"),
            ("maxOutputDerivativeOrder", "0"),
        ] {
            assert_eq!(attr(cs[0], name), Some(value), "{name}");
        }
        // FMI 2.0's spellings and flags are gone
        for gone in [
            "canGetAndSetFMUstate",
            "canNotUseMemoryManagementFunctions",
            "canInterpolateInputs",
            "canRunAsynchronuously",
        ] {
            assert_eq!(attr(cs[0], gone), None, "{gone}");
        }
        let me = find(&doc, "fmiModelDescription/ModelExchange");
        assert_eq!(me.len(), 1);
        // completedIntegratorStepNotNeeded = true in the toy: not needed
        assert_eq!(attr(me[0], "needsCompletedIntegratorStep"), Some("false"));
        let categories = find(&doc, "fmiModelDescription/LogCategories/Category");
        let warning = categories
            .iter()
            .find(|c| attr(c, "name") == Some("logStatusWarning"))
            .unwrap();
        assert_eq!(
            attr(warning, "description"),
            Some("Calls that return fmi3Warning")
        );
        let types: Vec<&str> = doc
            .iter()
            .filter_map(|e| e.path.strip_prefix("fmiModelDescription/TypeDefinitions/"))
            .collect();
        assert_eq!(
            types,
            [
                "Float64Type",
                "EnumerationType",
                "EnumerationType/Item",
                "EnumerationType/Item"
            ]
        );
    }

    #[test]
    fn every_row_is_declared_with_its_type_element_and_value_reference() {
        let doc = render3(&me_info(), INDICATORS);
        // time + the rows + the indicators, nothing else
        assert_eq!(variables(&doc).len(), 1 + table().len() + INDICATORS.len());
        for v in table() {
            let (element, e) = by_vr(&doc, v.value_reference);
            assert_eq!(
                element,
                fmi3::access_type(v.base_type).element(),
                "{}",
                v.name
            );
            assert_eq!(attr(e, "name"), Some(v.name));
            assert_eq!(attr(e, "causality"), Some(v.causality.as_str()));
            assert_eq!(attr(e, "variability"), Some(v.variability.as_str()));
            assert_eq!(attr(e, "initial"), v.initial.as_str());
            assert!(e.empty, "{}: an FMI 3.0 variable has no child here", v.name);
        }
        let (element, mode) = by_vr(&doc, P_MODE);
        assert_eq!(element, "Enumeration");
        assert_eq!(attr(mode, "declaredType"), Some("Toy.Mode"));
        assert_eq!(attr(mode, "start"), Some("2"));
        assert_eq!(by_vr(&doc, Y_COUNT).0, "Int32");
        assert_eq!(attr(by_vr(&doc, IN_ON).1, "start"), Some("true"));
        let k = by_vr(&doc, P_K).1;
        assert_eq!(attr(k, "start"), Some("2.4e9"));
        assert_eq!(attr(k, "unit"), Some("N/m1.5"));
        // the Length type of unit m, as the FMI 2.0 RealType
        assert_eq!(attr(by_vr(&doc, IN_U).1, "declaredType"), Some("Length"));
        // derivative names the state's value reference (FMI 3.0), not its index (FMI 2.0)
        assert_eq!(attr(by_vr(&doc, DER_X).1, "derivative"), Some("20"));
        assert_eq!(
            fmi3::access_type(BaseType::Enumeration(0)),
            AccessType::Enumeration
        );
        assert_eq!(AccessType::Enumeration.function_suffix(), "Int64");
    }

    #[test]
    fn time_and_the_event_indicators_are_declared_as_the_contract_says() {
        let doc = render3(&me_info(), INDICATORS);
        let (element, time) = by_vr(&doc, fmi3::TIME_VALUE_REFERENCE);
        assert_eq!(element, "Float64");
        assert_eq!(attr(time, "name"), Some("time"));
        assert_eq!(attr(time, "causality"), Some("independent"));
        assert_eq!(attr(time, "variability"), Some("continuous"));
        // FMI 3.0 §2.4.7.5: no initial and no start on the independent variable
        assert_eq!(attr(time, "initial"), None);
        assert_eq!(attr(time, "start"), None);
        for (i, indicator) in INDICATORS.iter().enumerate() {
            let vr = fmi3::event_indicator_value_reference(i as u32);
            assert_eq!(vr, 1_000_000 + i as u32);
            let (element, e) = by_vr(&doc, vr);
            assert_eq!(element, "Float64");
            assert_eq!(attr(e, "name"), Some(indicator.name));
            assert_eq!(attr(e, "description"), Some(indicator.description));
            assert_eq!(attr(e, "causality"), Some("local"));
            assert_eq!(attr(e, "variability"), Some("continuous"));
            assert_eq!(attr(e, "start"), None);
        }
        assert_eq!(
            vrs(&structure(&doc, "EventIndicator")),
            [1_000_000, 1_000_001]
        );
        // Co-Simulation only: no indicators at all
        let doc = render3(&info(), &[]);
        assert!(structure(&doc, "EventIndicator").is_empty());
        assert!(variables(&doc)
            .iter()
            .all(|(_, e)| !attr(e, "name").unwrap().starts_with("eventIndicator")));
    }

    #[test]
    fn model_structure_lists_outputs_derivatives_and_initial_unknowns_by_value_reference() {
        let info = me_info();
        let doc = render3(&info, INDICATORS);
        let outputs = structure(&doc, "Output");
        assert_eq!(vrs(&outputs), [X, Y_ALL, Y_U, Y_NONE, Y_COUNT]);
        let deps: Vec<Option<&str>> = outputs.iter().map(|o| attr(o, "dependencies")).collect();
        // the table's knowns plus time (vr 0), ascending; Dependencies::All has no attribute
        assert_eq!(deps, [Some("0"), None, Some("0 1 2"), Some("0"), Some("0")]);
        assert_eq!(vrs(&structure(&doc, "ContinuousStateDerivative")), [DER_X]);
        // the same set as FMI 2.0's InitialUnknowns, by value reference: p.w, der_x, the
        // calculated outputs (FMI 3.0 §2.4.8: outputs approx/calculated, calculated
        // parameters, states and derivatives approx/calculated)
        let fmi2: Vec<u32> = xml::initial_unknowns(&info, &table())
            .into_iter()
            .map(|i| table()[i - 1].value_reference)
            .collect();
        assert_eq!(fmi2, [CP_W, DER_X, Y_ALL, Y_U, Y_NONE, Y_COUNT]);
        assert_eq!(vrs(&structure(&doc, "InitialUnknown")), fmi2);
        // schema order of the ModelStructure children
        let order: Vec<&str> = doc
            .iter()
            .filter_map(|e| e.path.strip_prefix(&format!("{STRUCTURE}/")))
            .collect();
        let rank = |name: &str| {
            [
                "Output",
                "ContinuousStateDerivative",
                "InitialUnknown",
                "EventIndicator",
            ]
            .iter()
            .position(|n| *n == name)
            .unwrap()
        };
        assert!(
            order.windows(2).all(|w| rank(w[0]) <= rank(w[1])),
            "{order:?}"
        );
        // without Model Exchange no derivatives are listed
        let doc = render3(&super::info(), &[]);
        assert!(structure(&doc, "ContinuousStateDerivative").is_empty());
    }

    fn violations3(info: &ModelInfo, t: &[Variable], indicators: &[EventIndicator]) -> String {
        check_table_fmi3(&naming(info, indicators), t, ENUMS, UNITS)
            .expect_err("should be rejected")
    }

    #[test]
    fn the_fmi3_check_keeps_time_and_indicator_references_and_names_free() {
        let e = violations3(&info(), &changed(P_K, |x| x.value_reference = 0), &[]);
        assert!(e.contains("'p.k' (vr 0)") && e.contains("time"), "{e}");
        let e = violations3(
            &info(),
            &changed(P_K, |x| x.value_reference = 1_000_001),
            &[],
        );
        assert!(e.contains("event indicators'"), "{e}");
        let e = violations3(&info(), &changed(P_K, |x| x.name = "time"), &[]);
        assert!(e.contains("declares a variable of that name"), "{e}");
        let e = violations3(
            &me_info(),
            &changed(P_K, |x| x.name = "eventIndicator.a"),
            INDICATORS,
        );
        assert!(e.contains("'eventIndicator.a'"), "{e}");
        let e = violations3(&info(), &changed(Y_COUNT, |x| x.max = Some(3e9)), &[]);
        assert!(e.contains("Int32"), "{e}");
        // FMI 2.0 rules still apply
        let e = violations3(&info(), &changed(IN_U, |x| x.start = None), &[]);
        assert!(e.contains("an input needs a start value"), "{e}");
    }

    #[test]
    fn the_fmi3_check_wants_one_named_indicator_per_event_indicator() {
        let e = violations3(&me_info(), &table(), &INDICATORS[..1]);
        assert!(e.contains("1 named") && e.contains("needs 2"), "{e}");
        // Co-Simulation only: none may be named
        let e = violations3(&info(), &table(), INDICATORS);
        assert!(e.contains("needs 0"), "{e}");
        let twice = [INDICATORS[0], INDICATORS[0]];
        let e = violations3(&me_info(), &table(), &twice);
        assert!(e.contains("used twice"), "{e}");
        let blank = [
            INDICATORS[0],
            EventIndicator {
                name: "eventIndicator.b",
                description: " ",
            },
        ];
        let e = violations3(&me_info(), &table(), &blank);
        assert!(e.contains("has no description"), "{e}");
    }
}
