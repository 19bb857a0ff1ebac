//! `modelDescription.xml` (FMI 2.0 and 3.0, co-simulation and/or model
//! exchange) generated from the engine's [`VariableTable`], and the GUID /
//! instantiation token: a hash of that XML.
//!
//! With model exchange ([`crate::Interface`]) the description adds the
//! `<ModelExchange>` element (`providesDirectionalDerivative(s)="true"`,
//! no completed-integrator-step needed), the state derivatives `der(c.q)`
//! and `der(c.qd)` with their `derivative` attribute naming the states `c.q`
//! and `c.qd`, `<Derivatives>` (FMI 2.0) / `<ContinuousStateDerivative>`
//! (FMI 3.0), the derivatives among the initial unknowns, the event
//! indicators (FMI 2.0 `numberOfEventIndicators`, FMI 3.0
//! `<EventIndicator>` of the `c.to_lower` / `c.to_upper` variables), and
//! the outputs' dependencies on the continuous states (the knowns of model
//! exchange): `c.q` and `c.qd` on themselves, every other output on every
//! state besides its inputs. `der(c.q)` depends on `c.qd`; `der(c.qd)` lists
//! no dependencies (it depends on every known).

use std::fmt::Write;

use quick_xml::escape::escape;

use crate::engine::{
    direct_dependencies, Causality, Quantity, Variability, Variable, VariableTable, UNITS,
};
use crate::fnv::{fnv1a, FNV_BASIS};
use crate::settings::{Controller, Gains, Interface, Package};

/// The model identifier: the shared library is
/// `binaries/<platform>/hand_fmu.so` in every dexhand FMU.
pub const MODEL_IDENTIFIER: &str = "hand_fmu";

/// The FMI version of an FMU.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmiVersion {
    /// FMI 2.0 co-simulation (`binaries/linux64/`).
    Fmi2,
    /// FMI 3.0 co-simulation (`binaries/x86_64-linux/`).
    Fmi3,
}

impl FmiVersion {
    /// The `modelDescription.xml` of `package` in this version.
    pub fn model_description(self, package: &Package) -> String {
        match self {
            FmiVersion::Fmi2 => fmi2_model_description(package),
            FmiVersion::Fmi3 => fmi3_model_description(package),
        }
    }

    /// The binaries folder of x86-64 Linux in this version.
    pub fn binary_dir(self) -> &'static str {
        match self {
            FmiVersion::Fmi2 => "binaries/linux64",
            FmiVersion::Fmi3 => "binaries/x86_64-linux",
        }
    }
}

/// The GUID placeholder hashed in place of the real one.
const GUID_PLACEHOLDER: &str = "{00000000-0000-0000-0000-000000000000}";

/// The `modelDescription.xml` of `package` for FMI 2.0 co-simulation, its
/// `guid` = [`guid`] of the same text with the GUID left as zeros. The
/// text is deterministic (no date): the same package gives the same bytes.
pub fn fmi2_model_description(package: &Package) -> String {
    let with_placeholder = fmi2_text(package, GUID_PLACEHOLDER);
    fmi2_text(package, &guid(&with_placeholder))
}

/// The GUID of `package`'s FMI 2.0 model description (what
/// `fmi2Instantiate` must be given).
pub fn fmi2_guid(package: &Package) -> String {
    guid(&fmi2_text(package, GUID_PLACEHOLDER))
}

/// The `modelDescription.xml` of `package` for FMI 3.0 co-simulation,
/// its `instantiationToken` = [`guid`] of the text with the token zeroed.
pub fn fmi3_model_description(package: &Package) -> String {
    let with_placeholder = fmi3_text(package, GUID_PLACEHOLDER);
    fmi3_text(package, &guid(&with_placeholder))
}

/// The instantiation token of `package`'s FMI 3.0 model description.
pub fn fmi3_token(package: &Package) -> String {
    guid(&fmi3_text(package, GUID_PLACEHOLDER))
}

/// A 128-bit hash of `text` formatted as a GUID `{8-4-4-4-12}`: two 64-bit
/// FNV-1a hashes (offset bases 0xcbf29ce484222325 and its bitwise
/// complement, prime 0x100000001b3). It identifies the text; it is not
/// cryptographic.
pub fn guid(text: &str) -> String {
    let (a, b) = (fnv1a(text, FNV_BASIS), fnv1a(text, !FNV_BASIS));
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        a >> 32,
        (a >> 16) & 0xffff,
        a & 0xffff,
        b >> 48,
        b & 0xffff_ffff_ffff
    )
}

/// The text of the `description` attribute.
fn model_summary(package: &Package) -> String {
    let controller = match package.settings.controller {
        Controller::None => "joint torques in",
        Controller::Pd => "PD controller, joint set-points in",
        Controller::ComputedTorque => "computed-torque controller, joint set-points in",
    };
    let stepping = format!(
        "{} at {} s",
        package.settings.integrator.label(),
        package.settings.step
    );
    let interface = match package.settings.interface {
        Interface::CoSimulation => stepping,
        Interface::ModelExchange => {
            "model exchange (states q, qd; joint stops as state events)".into()
        }
        Interface::Both => format!("co-simulation by {stepping}, and model exchange"),
    };
    let mut text = format!(
        "dexhand model {} ({} coordinates, {controller}), {interface}",
        package.model.name,
        package.model.nq(),
    );
    if package.settings.controller != Controller::None {
        let gains = |g: &Gains| match g {
            Gains::Uniform(v) => format!("{v}"),
            Gains::PerCoordinate(v) => {
                let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                format!("{lo:.3e}–{hi:.3e} per coordinate")
            }
        };
        text.push_str(&format!(
            "; default gains k_p {}, k_d {}",
            gains(&package.settings.kp),
            gains(&package.settings.kd)
        ));
        if let Some(origin) = &package.settings.gains_origin {
            text.push_str(&format!(": {origin}"));
        }
    }
    text
}

/// `<UnitDefinitions>`, `<LogCategories>` and `<DefaultExperiment>` (the
/// same in FMI 2.0 and 3.0).
fn units_categories_experiment(x: &mut String, package: &Package) {
    let s = &package.settings;
    let _ = writeln!(x, "  <UnitDefinitions>");
    for (name, [kg, m, sec, rad]) in UNITS {
        let mut base = String::new();
        for (symbol, exponent) in [("kg", kg), ("m", m), ("s", sec), ("rad", rad)] {
            if *exponent != 0 {
                let _ = write!(base, r#" {symbol}="{exponent}""#);
            }
        }
        let _ = writeln!(x, r#"    <Unit name="{name}"><BaseUnit{base}/></Unit>"#);
    }
    let _ = writeln!(x, "  </UnitDefinitions>");
    let _ = writeln!(x, "  <LogCategories>");
    for category in crate::log_categories::ALL {
        let _ = writeln!(
            x,
            r#"    <Category name="{}" description="{}"/>"#,
            category.name(),
            escape(category.description())
        );
    }
    let _ = writeln!(x, "  </LogCategories>");
    let _ = writeln!(
        x,
        r#"  <DefaultExperiment startTime="0.0" stopTime="{:?}" stepSize="{:?}"/>"#,
        s.stop_time, s.communication_step
    );
}

fn causality_name(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Independent => "independent",
        Causality::Local => "local",
    }
}

fn variability_name(v: Variability) -> &'static str {
    match v {
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Continuous => "continuous",
    }
}

/// The attributes `name … description` of a variable's element (the same
/// in FMI 2.0 and 3.0) and its ` start="…"` (empty without a start value).
/// A state derivative's ` derivative="…"` follows the start: the state's
/// `id(vr)` (an FMI 2.0 index or an FMI 3.0 value reference).
fn variable_attributes(
    table: &VariableTable,
    v: &Variable,
    id: impl Fn(u32) -> u32,
) -> (String, String) {
    let attributes = format!(
        r#"name="{}" valueReference="{}" causality="{}" variability="{}" description="{}""#,
        escape(&v.name),
        v.value_reference,
        causality_name(v.causality),
        variability_name(v.variability),
        escape(&v.description),
    );
    let mut start = v
        .start
        .map(|s| format!(r#" start="{s:?}""#))
        .unwrap_or_default();
    if let Some(state) = state_of(table, v) {
        let _ = write!(start, r#" derivative="{}""#, id(state));
    }
    (attributes, start)
}

/// The value reference of the state whose derivative `v` is.
fn state_of(table: &VariableTable, v: &Variable) -> Option<u32> {
    match v.quantity {
        Quantity::PositionDerivative(i) => table.value_reference_of(Quantity::Position(i)),
        Quantity::VelocityDerivative(i) => table.value_reference_of(Quantity::Velocity(i)),
        _ => None,
    }
}

/// The `dependencies="…"` attribute of state derivative `v`: `der(c.q)` on
/// `c.qd`; none (every known) for `der(c.qd)`.
fn derivative_dependencies(table: &VariableTable, v: &Variable, id: impl Fn(u32) -> u32) -> String {
    match v.quantity {
        Quantity::PositionDerivative(i) => table
            .value_reference_of(Quantity::Velocity(i))
            .map(|vr| format!(r#" dependencies="{}""#, id(vr)))
            .unwrap_or_default(),
        _ => String::new(),
    }
}

/// The initial unknowns: the outputs and the state derivatives, in
/// value-reference order.
fn initial_unknowns(table: &VariableTable) -> impl Iterator<Item = &Variable> {
    table.variables().iter().filter(|v| {
        v.causality == Causality::Output
            || matches!(
                v.quantity,
                Quantity::PositionDerivative(_) | Quantity::VelocityDerivative(_)
            )
    })
}

/// The outputs of `table`, in value-reference order.
fn outputs(table: &VariableTable) -> impl Iterator<Item = &Variable> {
    table
        .variables()
        .iter()
        .filter(|v| v.causality == Causality::Output)
}

/// The `dependencies` attribute of output `v`: the inputs it depends on
/// directly ([`direct_dependencies`]), each written as `id(vr)` (an FMI 2.0
/// index or an FMI 3.0 value reference), space-separated; empty (no direct
/// feedthrough) for the state outputs. `InitialUnknowns` keep no
/// dependencies (every known may matter at initialization).
fn dependency_list(
    package: &Package,
    table: &VariableTable,
    v: &Variable,
    id: impl Fn(u32) -> u32,
) -> String {
    let mut vrs = direct_dependencies(
        &package.model,
        table,
        package.settings.controller,
        v.value_reference,
    );
    if package.settings.interface.model_exchange() {
        match v.quantity {
            Quantity::Position(_) | Quantity::Velocity(_) => vrs.push(v.value_reference),
            _ => vrs.extend(table.states().map(|s| s.value_reference)),
        }
        vrs.sort_unstable();
    }
    let ids: Vec<String> = vrs.into_iter().map(|vr| id(vr).to_string()).collect();
    ids.join(" ")
}

fn fmi3_text(package: &Package, token: &str) -> String {
    let table = VariableTable::new(&package.model, &package.settings);
    let mut x = String::new();
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="3.0" modelName="{}" instantiationToken="{token}" description="{}" generationTool="dexhand hand-fmu {}" variableNamingConvention="flat">"#,
        escape(&package.model.name),
        escape(model_summary(package)),
        env!("CARGO_PKG_VERSION"),
    );
    let interface = package.settings.interface;
    if interface.model_exchange() {
        let _ = writeln!(
            x,
            r#"  <ModelExchange modelIdentifier="{MODEL_IDENTIFIER}" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" needsCompletedIntegratorStep="false"/>"#
        );
    }
    if interface.co_simulation() {
        let _ = writeln!(
            x,
            r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" canHandleVariableCommunicationStepSize="true" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false"/>"#
        );
    }
    units_categories_experiment(&mut x, package);
    let _ = writeln!(x, "  <ModelVariables>");
    for v in table.variables() {
        let (attributes, start) = variable_attributes(&table, v, |vr| vr);
        let _ = writeln!(x, r#"    <Float64 {attributes} unit="{}"{start}/>"#, v.unit);
    }
    let _ = writeln!(x, "  </ModelVariables>");
    let _ = writeln!(x, "  <ModelStructure>");
    for v in outputs(&table) {
        let dependencies = dependency_list(package, &table, v, |vr| vr);
        let _ = writeln!(
            x,
            r#"    <Output valueReference="{}" dependencies="{dependencies}"/>"#,
            v.value_reference
        );
    }
    for v in table.derivatives() {
        let _ = writeln!(
            x,
            r#"    <ContinuousStateDerivative valueReference="{}"{}/>"#,
            v.value_reference,
            derivative_dependencies(&table, v, |vr| vr)
        );
    }
    for v in initial_unknowns(&table) {
        let _ = writeln!(
            x,
            r#"    <InitialUnknown valueReference="{}"/>"#,
            v.value_reference
        );
    }
    for v in table.event_indicators() {
        let state = match v.quantity {
            Quantity::StopDistance { coordinate, .. } => {
                table.value_reference_of(Quantity::Position(coordinate))
            }
            _ => None,
        };
        let dependencies = state
            .map(|vr| format!(r#" dependencies="{vr}""#))
            .unwrap_or_default();
        let _ = writeln!(
            x,
            r#"    <EventIndicator valueReference="{}"{dependencies}/>"#,
            v.value_reference
        );
    }
    let _ = writeln!(x, "  </ModelStructure>");
    let _ = writeln!(x, "</fmiModelDescription>");
    x
}

fn fmi2_text(package: &Package, guid: &str) -> String {
    let table = VariableTable::new(&package.model, &package.settings);
    let mut x = String::new();
    // Writing into a String cannot fail: the results are ignored.
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="{guid}" description="{}" generationTool="dexhand hand-fmu {}" variableNamingConvention="flat" numberOfEventIndicators="{}">"#,
        escape(&package.model.name),
        escape(model_summary(package)),
        env!("CARGO_PKG_VERSION"),
        table.event_indicators().count(),
    );
    let interface = package.settings.interface;
    if interface.model_exchange() {
        let _ = writeln!(
            x,
            r#"  <ModelExchange modelIdentifier="{MODEL_IDENTIFIER}" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>"#
        );
    }
    if interface.co_simulation() {
        let _ = writeln!(
            x,
            r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" canHandleVariableCommunicationStepSize="true" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true"/>"#
        );
    }
    units_categories_experiment(&mut x, package);
    let _ = writeln!(x, "  <ModelVariables>");
    for v in table.variables() {
        let (attributes, start) = variable_attributes(&table, v, |vr| vr + 1);
        let _ = writeln!(
            x,
            r#"    <ScalarVariable {attributes}><Real unit="{}"{start}/></ScalarVariable>"#,
            v.unit
        );
    }
    let _ = writeln!(x, "  </ModelVariables>");
    let _ = writeln!(x, "  <ModelStructure>");
    // ScalarVariable indices are 1-based: index = value reference + 1.
    let _ = writeln!(x, "    <Outputs>");
    for v in outputs(&table) {
        let dependencies = dependency_list(package, &table, v, |vr| vr + 1);
        let _ = writeln!(
            x,
            r#"      <Unknown index="{}" dependencies="{dependencies}"/>"#,
            v.value_reference + 1
        );
    }
    let _ = writeln!(x, "    </Outputs>");
    if interface.model_exchange() {
        let _ = writeln!(x, "    <Derivatives>");
        for v in table.derivatives() {
            let _ = writeln!(
                x,
                r#"      <Unknown index="{}"{}/>"#,
                v.value_reference + 1,
                derivative_dependencies(&table, v, |vr| vr + 1)
            );
        }
        let _ = writeln!(x, "    </Derivatives>");
    }
    let _ = writeln!(x, "    <InitialUnknowns>");
    for v in initial_unknowns(&table) {
        let _ = writeln!(x, r#"      <Unknown index="{}"/>"#, v.value_reference + 1);
    }
    let _ = writeln!(x, "    </InitialUnknowns>");
    let _ = writeln!(x, "  </ModelStructure>");
    let _ = writeln!(x, "</fmiModelDescription>");
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::settings::Settings;

    fn package(controller: Controller) -> Package {
        let settings = Settings::for_controller(controller);
        Package::new(hand_kinematics::builtin::seed_finger().unwrap(), settings).unwrap()
    }

    #[test]
    fn description_lists_every_table_variable_and_hashes_to_its_guid() {
        let p = package(Controller::Pd);
        let xml = fmi2_model_description(&p);
        let table = VariableTable::new(&p.model, &p.settings);
        assert_eq!(xml.matches("<ScalarVariable ").count(), table.len());
        assert!(xml.contains(
            r#"name="j2.q_ref" valueReference="1" causality="input" variability="continuous""#
        ));
        assert!(xml.contains(r#"<Real unit="rad/s"/>"#));
        assert!(xml.contains(r#"name="kp""#) && xml.contains(r#"variability="tunable""#));
        let n_outputs = table
            .variables()
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .count();
        assert_eq!(xml.matches("<Unknown ").count(), 2 * n_outputs);
        let g = fmi2_guid(&p);
        assert!(xml.contains(&format!(r#"guid="{g}""#)));
        assert_eq!(guid(&xml.replace(&g, GUID_PLACEHOLDER)), g);
        // Deterministic, and different packages differ.
        assert_eq!(fmi2_model_description(&p), xml);
        assert_ne!(fmi2_guid(&package(Controller::None)), g);
        let mut other = p.clone();
        other.settings.step = 2e-4;
        assert_ne!(fmi2_guid(&other), g);
        // FMI 3: one Float64 per table variable, outputs by value reference.
        let xml3 = fmi3_model_description(&p);
        assert_eq!(xml3.matches("<Float64 ").count(), table.len());
        assert_eq!(xml3.matches("<Output ").count(), n_outputs);
        assert!(xml3.contains(r#"name="time" valueReference=""#));
        assert!(xml3.contains(&format!(r#"instantiationToken="{}""#, fmi3_token(&p))));
        assert_ne!(fmi3_token(&p), g);
    }

    #[test]
    fn computed_torque_inputs_gains_and_fingertip_forces_are_declared_with_units() {
        let p = package(Controller::ComputedTorque);
        let xml = fmi2_model_description(&p);
        for (name, unit) in [
            ("j2.q_ref", "rad"),
            ("j2.qd_ref", "rad/s"),
            ("j2.qdd_ref", "rad/s2"),
            ("finger.f_ext_x", "N"),
            ("finger.f_ref_z", "N"),
        ] {
            let line = xml
                .lines()
                .find(|l| l.contains(&format!(r#"name="{name}""#)))
                .unwrap_or_else(|| panic!("{name} missing"));
            assert!(
                line.contains(r#"causality="input" variability="continuous""#)
                    && line.contains(&format!(r#"<Real unit="{unit}" start="#)),
                "{line}"
            );
        }
        let tau_ext = xml
            .lines()
            .find(|l| l.contains(r#"name="j1.tau_ext""#))
            .unwrap();
        assert!(tau_ext.contains(r#"causality="output""#) && tau_ext.contains(r#"unit="N.m""#));
        for unit in ["1/s2", "1/s", "N", "rad/s2"] {
            assert!(xml.contains(&format!(r#"<Unit name="{unit}">"#)), "{unit}");
        }
        let kp = xml.lines().find(|l| l.contains(r#"name="kp""#)).unwrap();
        assert!(
            kp.contains(r#"variability="tunable""#) && kp.contains(r#"unit="1/s2" start="400.0""#),
            "{kp}"
        );
        assert!(xml.contains("computed-torque controller"));
        let g = fmi2_guid(&p);
        assert_eq!(guid(&xml.replace(&g, GUID_PLACEHOLDER)), g);
        assert_ne!(g, fmi2_guid(&package(Controller::Pd)));
        assert_eq!(
            fmi3_model_description(&p).matches("<Float64 ").count(),
            VariableTable::new(&p.model, &p.settings).len()
        );
    }

    /// `<ModelStructure>` declares the direct feedthrough: none for the
    /// state outputs, the own set-point (and force set-points) for
    /// `tau_applied`, the external forces for `tau_ext`; FMI 2.0 by
    /// 1-based index, FMI 3.0 by value reference.
    #[test]
    fn outputs_declare_their_dependencies() {
        let p = package(Controller::Pd);
        let table = VariableTable::new(&p.model, &p.settings);
        let vr = |name: &str| table.by_name(name).unwrap().value_reference;
        let xml2 = fmi2_model_description(&p);
        let xml3 = fmi3_model_description(&p);
        let line2 = |name: &str| {
            let index = vr(name) + 1;
            xml2.lines()
                .find(|l| l.contains(&format!(r#"<Unknown index="{index}" dependencies="#)))
                .unwrap_or_else(|| panic!("{name}"))
                .to_string()
        };
        let line3 = |name: &str| {
            xml3.lines()
                .find(|l| l.contains(&format!(r#"<Output valueReference="{}" "#, vr(name))))
                .unwrap_or_else(|| panic!("{name}"))
                .to_string()
        };
        for name in ["j1.q", "j3.qd", "finger.tip_x", "kinetic_energy"] {
            assert!(line2(name).contains(r#"dependencies="""#), "{name}");
            assert!(line3(name).contains(r#"dependencies="""#), "{name}");
        }
        // PD: τ₂ = k_p (q_ref,₂ − q₂) − k_d q̇₂ + (Jᵀ F_d)₂.
        let f_ref: Vec<u32> = ["x", "y", "z"]
            .iter()
            .map(|a| vr(&format!("finger.f_ref_{a}")))
            .collect();
        let mut want = vec![vr("j2.q_ref")];
        want.extend(&f_ref);
        want.sort();
        let list = |ids: &[u32], shift: u32| {
            ids.iter()
                .map(|v| (v + shift).to_string())
                .collect::<Vec<_>>()
                .join(" ")
        };
        assert!(line2("j2.tau_applied").contains(&format!(r#"dependencies="{}""#, list(&want, 1))));
        assert!(line3("j2.tau_applied").contains(&format!(r#"dependencies="{}""#, list(&want, 0))));
        let f_ext: Vec<u32> = ["x", "y", "z"]
            .iter()
            .map(|a| vr(&format!("finger.f_ext_{a}")))
            .collect();
        assert!(line2("j4.tau_ext").contains(&format!(r#"dependencies="{}""#, list(&f_ext, 1))));
        // Initial unknowns keep no dependency list.
        assert_eq!(
            xml2.matches("dependencies=").count(),
            xml3.matches("dependencies=").count()
        );
        assert!(xml3.contains(r#"canBeInstantiatedOnlyOncePerProcess="false""#));
    }

    /// Model exchange declares the states through the derivatives'
    /// `derivative` attributes, one event indicator per finite stop side,
    /// the derivatives among the initial unknowns; a co-simulation package
    /// writes none of it (its description and GUID stay as they were).
    #[test]
    fn model_exchange_declares_states_derivatives_and_event_indicators() {
        let mut p = package(Controller::Pd);
        let cs2 = fmi2_model_description(&p);
        let cs3 = fmi3_model_description(&p);
        for xml in [&cs2, &cs3] {
            assert!(!xml.contains("ModelExchange") && !xml.contains("der("));
            assert!(!xml.contains("<EventIndicator") && !xml.contains("derivative="));
        }
        assert!(cs2.contains(r#"numberOfEventIndicators="0""#));
        assert!(!p.to_json().unwrap().contains("interface"));
        p.settings.interface = Interface::ModelExchange;
        let table = VariableTable::new(&p.model, &p.settings);
        let n = p.model.nq();
        let vr = |name: &str| table.by_name(name).unwrap().value_reference;
        let xml2 = fmi2_model_description(&p);
        assert!(xml2.contains("<ModelExchange ") && !xml2.contains("<CoSimulation "));
        assert!(xml2.contains(r#"providesDirectionalDerivative="true""#));
        assert!(xml2.contains(&format!(r#"numberOfEventIndicators="{}""#, 2 * n)));
        let line = |xml: &str, name: &str| {
            xml.lines()
                .find(|l| l.contains(&format!(r#"name="{name}""#)))
                .unwrap()
                .to_string()
        };
        for c in ["j1", "j4"] {
            let der_q = line(&xml2, &format!("der({c}.q)"));
            assert!(der_q.contains(&format!(r#"derivative="{}""#, vr(&format!("{c}.q")) + 1)));
            assert!(der_q.contains(r#"causality="local""#));
            let der_qd = line(&xml2, &format!("der({c}.qd)"));
            assert!(der_qd.contains(&format!(r#"derivative="{}""#, vr(&format!("{c}.qd")) + 1)));
        }
        let derivatives = xml2.split("<Derivatives>").nth(1).unwrap();
        let derivatives = derivatives.split("</Derivatives>").next().unwrap();
        assert_eq!(derivatives.matches("<Unknown ").count(), 2 * n);
        let outputs = table
            .variables()
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .count();
        let initial = xml2.split("<InitialUnknowns>").nth(1).unwrap();
        assert_eq!(initial.matches("<Unknown ").count(), outputs + 2 * n);
        // The state outputs depend on themselves, the others on every state.
        let q_line = xml2
            .lines()
            .find(|l| {
                l.contains(&format!(
                    r#"<Unknown index="{}" dependencies="#,
                    vr("j2.q") + 1
                ))
            })
            .unwrap();
        assert!(q_line.contains(&format!(r#"dependencies="{}""#, vr("j2.q") + 1)));
        let xml3 = fmi3_model_description(&p);
        assert!(xml3.contains(r#"providesDirectionalDerivatives="true""#));
        assert_eq!(xml3.matches("<ContinuousStateDerivative ").count(), 2 * n);
        assert_eq!(xml3.matches("<EventIndicator ").count(), 2 * n);
        assert!(line(&xml3, "der(j3.qd)").contains(&format!(r#"derivative="{}""#, vr("j3.qd"))));
        assert!(line(&xml3, "j3.to_upper").contains(r#"causality="local""#));
        // Both: the two interface elements, and a GUID of its own.
        p.settings.interface = Interface::Both;
        let both = fmi2_model_description(&p);
        assert!(both.contains("<ModelExchange ") && both.contains("<CoSimulation "));
        assert_ne!(fmi2_guid(&p), fmi2_guid(&package(Controller::Pd)));
    }

    #[test]
    fn guid_has_the_guid_shape_and_escape_covers_xml_specials() {
        let g = guid("abc");
        assert_eq!(g.len(), 38);
        assert_eq!(g.matches('-').count(), 4);
        assert_ne!(guid("abd"), g);
        assert_eq!(escape(r#"a<b>&"c'"#), "a&lt;b&gt;&amp;&quot;c&apos;");
    }
}
