//! `modelDescription.xml` for FMI 3.0 and 2.0, generated from the variable table
//! ([`crate::variables`]) and the prepared scenario: the start values, the default experiment and
//! the fixed internal step are the scenario's. The tests validate it with FMPy against the
//! standard's XML schemas.

use std::fmt::Write;

use catenary_core::Scenario;

use crate::options::{ExportOptions, MODEL_IDENTIFIER};
use crate::variables::{carried, start_value, Causality, Kind, Variable};

/// The FMI version of an export.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FmiVersion {
    Fmi2,
    Fmi3,
}

impl FmiVersion {
    pub fn from_number(n: u32) -> Result<Self, String> {
        match n {
            2 => Ok(FmiVersion::Fmi2),
            3 => Ok(FmiVersion::Fmi3),
            _ => Err(format!("FMI version {n}: 3 (FMI 3.0) or 2 (FMI 2.0)")),
        }
    }
}

/// The SI units the table uses, as base-unit exponents (kg, m, s).
const UNITS: &[(&str, [i32; 3])] =
    &[("s", [0, 0, 1]), ("m", [0, 1, 0]), ("m/s", [0, 1, -1]), ("m/s2", [0, 1, -2]), ("N", [1, 1, -2])];

/// Text as an XML attribute value.
fn attribute(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// ` start="..."` for a variable with a start value (parameters and inputs), else nothing.
fn start_attribute(scenario: &Scenario, v: &Variable) -> String {
    let start = start_value(scenario, v.value_reference);
    if start.is_nan() {
        String::new()
    } else {
        format!(" start=\"{start}\"")
    }
}

fn unit_definitions(out: &mut String) {
    out.push_str("  <UnitDefinitions>\n");
    for (name, [kg, m, s]) in UNITS {
        let mut base = String::new();
        for (symbol, exponent) in [("kg", kg), ("m", m), ("s", s)] {
            if *exponent != 0 {
                let _ = write!(base, " {symbol}=\"{exponent}\"");
            }
        }
        let _ = writeln!(out, "    <Unit name=\"{name}\"><BaseUnit{base}/></Unit>");
    }
    out.push_str("  </UnitDefinitions>\n");
}

fn log_categories(out: &mut String) {
    out.push_str(concat!(
        "  <LogCategories>\n",
        "    <Category name=\"logStatusError\" description=\"Errors: bad input, calls out of order, blow-up\"/>\n",
        "    <Category name=\"logStatusWarning\" description=\"Warnings\"/>\n",
        "  </LogCategories>\n"
    ));
}

fn header(out: &mut String, version: FmiVersion, scenario: &Scenario, options: &ExportOptions) {
    let (fmi, token_key) = match version {
        FmiVersion::Fmi2 => ("2.0", "guid"),
        FmiVersion::Fmi3 => ("3.0", "instantiationToken"),
    };
    let description = format!("catenary-rt real-time catenary model: {}", scenario.description);
    let _ = writeln!(
        out,
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"{fmi}\" modelName=\"{}\" \
         {token_key}=\"{}\" description=\"{}\" generationTool=\"catenary-rt {}\" \
         variableNamingConvention=\"structured\">",
        attribute(&scenario.name),
        attribute(&options.instantiation_token),
        attribute(&description),
        env!("CARGO_PKG_VERSION"),
    );
}

fn default_experiment(out: &mut String, scenario: &Scenario) {
    let _ = writeln!(
        out,
        "  <DefaultExperiment startTime=\"0\" stopTime=\"{}\" stepSize=\"{}\"/>",
        scenario.integrator.duration, scenario.integrator.time_step
    );
}

/// The FMI 2.0 description of an FMU with `options` running the prepared `scenario`.
pub fn fmi2(scenario: &Scenario, options: &ExportOptions) -> String {
    let mut out = String::new();
    header(&mut out, FmiVersion::Fmi2, scenario, options);
    let _ = writeln!(
        out,
        "  <CoSimulation modelIdentifier=\"{MODEL_IDENTIFIER}\" canHandleVariableCommunicationStepSize=\"true\" \
         canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\" canNotUseMemoryManagementFunctions=\"true\"/>"
    );
    unit_definitions(&mut out);
    log_categories(&mut out);
    default_experiment(&mut out, scenario);
    out.push_str("  <ModelVariables>\n");
    // FMI 2.0 has no independent variable: time is the master's.
    let variables: Vec<&Variable> = carried(options.inputs).filter(|v| v.causality != Causality::Independent).collect();
    for v in &variables {
        let (causality, variability, initial) = match (v.causality, v.kind) {
            (Causality::Parameter, _) => ("parameter", "fixed", " initial=\"exact\""),
            (Causality::Input, _) => ("input", "continuous", ""),
            (_, Kind::Boolean) => ("output", "discrete", " initial=\"calculated\""),
            _ => ("output", "continuous", " initial=\"calculated\""),
        };
        let _ = write!(
            out,
            "    <ScalarVariable name=\"{}\" valueReference=\"{}\" description=\"{}\" causality=\"{causality}\" \
             variability=\"{variability}\"{initial}>",
            v.name,
            v.value_reference,
            attribute(v.description)
        );
        let start = start_attribute(scenario, v);
        match v.kind {
            Kind::Real => {
                let _ = write!(out, "<Real unit=\"{}\"{start}/>", v.unit);
            }
            Kind::Boolean => out.push_str("<Boolean/>"),
        }
        out.push_str("</ScalarVariable>\n");
    }
    out.push_str("  </ModelVariables>\n  <ModelStructure>\n");
    // Unknowns by their 1-based index in ModelVariables.
    let outputs: Vec<usize> =
        (0..variables.len()).filter(|&i| variables[i].causality == Causality::Output).map(|i| i + 1).collect();
    for (list, indices) in [("Outputs", &outputs), ("InitialUnknowns", &outputs)] {
        let _ = writeln!(out, "    <{list}>");
        for i in indices {
            let _ = writeln!(out, "      <Unknown index=\"{i}\"/>");
        }
        let _ = writeln!(out, "    </{list}>");
    }
    out.push_str("  </ModelStructure>\n</fmiModelDescription>\n");
    out
}

/// The FMI 3.0 description of an FMU with `options` running the prepared `scenario`.
pub fn fmi3(scenario: &Scenario, options: &ExportOptions) -> String {
    let mut out = String::new();
    header(&mut out, FmiVersion::Fmi3, scenario, options);
    let _ = writeln!(
        out,
        "  <CoSimulation modelIdentifier=\"{MODEL_IDENTIFIER}\" canHandleVariableCommunicationStepSize=\"true\" \
         fixedInternalStepSize=\"{}\" canGetAndSetFMUState=\"true\" canSerializeFMUState=\"true\" \
         hasEventMode=\"false\"/>",
        scenario.integrator.time_step
    );
    unit_definitions(&mut out);
    log_categories(&mut out);
    default_experiment(&mut out, scenario);
    out.push_str("  <ModelVariables>\n");
    let variables: Vec<&Variable> = carried(options.inputs).collect();
    for v in &variables {
        let (causality, variability) = match (v.causality, v.kind) {
            (Causality::Independent, _) => ("independent", "continuous"),
            (Causality::Parameter, _) => ("parameter", "fixed"),
            (Causality::Input, _) => ("input", "continuous"),
            (_, Kind::Boolean) => ("output", "discrete"),
            _ => ("output", "continuous"),
        };
        let (element, unit) = match v.kind {
            Kind::Real => ("Float64", format!(" unit=\"{}\"", v.unit)),
            Kind::Boolean => ("Boolean", String::new()),
        };
        let start = start_attribute(scenario, v);
        let _ = writeln!(
            out,
            "    <{element} name=\"{}\" valueReference=\"{}\" description=\"{}\" causality=\"{causality}\" \
             variability=\"{variability}\"{unit}{start}/>",
            v.name,
            v.value_reference,
            attribute(v.description)
        );
    }
    out.push_str("  </ModelVariables>\n  <ModelStructure>\n");
    let outputs: Vec<u32> =
        variables.iter().filter(|v| v.causality == Causality::Output).map(|v| v.value_reference).collect();
    for (element, list) in [("Output", &outputs), ("InitialUnknown", &outputs)] {
        for r in list {
            let _ = writeln!(out, "    <{element} valueReference=\"{r}\"/>");
        }
    }
    out.push_str("  </ModelStructure>\n</fmiModelDescription>\n");
    out
}
