//! `dist/AeroPendulumLoop.ssp`: the closed loop as an SSP 1.0 system (SystemStructure.ssd at
//! the root, the FMUs under resources/), so any SSP master can run an experiment; and the same
//! system of the FMI 3.0 FMUs, `dist/fmi3/AeroPendulumLoop.ssp` (the same SSD: SSP 1.0's
//! connectors and bindings name variables, which both standards' FMUs declare alike).

use std::fs;
use std::path::{Path, PathBuf};

use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;
use rig_adapter::model::RigAdapter;
use vtol_fmi::controller::LqRviController;
use vtol_fmi::fmu::variables::Access;
use vtol_fmi::fmu::xml::write_base_unit;
use vtol_fmi::fmu::FmuModel;
use vtol_fmi::plant::AeroPendulum;
use vtol_fmi::scenario::{Scenario, ScenarioId, ScenarioSignals};
use vtol_fmi::units::UNITS;

use crate::closed_loop::{connectors, model_connectors, Connector, Role, CONNECTIONS};
use crate::package::write_zip;
use crate::run::presets::{self, Controller, Preset, RviForm};
use crate::run::STEP;

/// A component of the loop: its role, FMU file and connectors (from the loop's table and
/// the model's declaration).
struct Component {
    role: Role,
    fmu: &'static str,
    connectors: Vec<Connector>,
}

impl Component {
    fn name(&self) -> &'static str {
        self.role.name()
    }
}

/// The signals, the controller and a plant (the model, or the rig in its place).
fn components<P: FmuModel>(plant_fmu: &'static str) -> Result<[Component; 3], String> {
    Ok([
        Component { role: Role::Signals, fmu: "ScenarioSignals.fmu", connectors: model_connectors(Role::Signals)? },
        Component {
            role: Role::Controller,
            fmu: "LqRviController.fmu",
            connectors: model_connectors(Role::Controller)?,
        },
        Component { role: Role::Plant, fmu: plant_fmu, connectors: connectors::<P>(Role::Plant)? },
    ])
}

/// A bound value: "component.variable", the value, and whether it is an Integer or
/// Enumeration in the component's declaration.
fn bound<M: FmuModel>(role: Role, params: Vec<(&'static str, f64)>) -> Vec<(String, f64, bool)> {
    params
        .into_iter()
        .filter_map(|(n, v)| {
            let var = M::variable(n)?;
            let integer = matches!(var.access, Access::Integer { .. } | Access::Enumeration { .. });
            Some((format!("{}.{n}", role.name()), v, integer))
        })
        .collect()
}

/// The controller each loop binds: LQ-RVI as printed in the model loop (the article's
/// experiment), LQI in the rig loop (a user's first rig run in a third-party master is the
/// baseline that works: under a Jacobi master's one-sample delay, LQ-RVI as printed barely
/// lifts the arm; LQ-RVI is one binding away, `controller.controller`).
pub fn bound_controller<P: FmuModel>() -> Controller {
    if P::info().identifier == "RigAdapter" {
        Controller::Lqi
    } else {
        Controller::LqRvi
    }
}

/// The parameter values bound in the SSD: the calibrated preset, the loop's controller
/// (`bound_controller`), scenario A, each for a variable the component's model has (the
/// rig's loop binds none of the model's plant parameters, and its port is the user's to choose).
pub fn bound_parameters<P: FmuModel>() -> Vec<(String, f64, bool)> {
    let scenario = Scenario::new(ScenarioId::A);
    let mut out = bound::<ScenarioSignals>(Role::Signals, presets::signal_params(&scenario));
    out.extend(bound::<LqRviController>(
        Role::Controller,
        presets::controller_params(Preset::Calibrated, bound_controller::<P>(), RviForm::Recursive),
    ));
    // The plant's physical parameters only, not the runner's rig filter settings.
    let mut plant = presets::plant_params(Preset::Calibrated, &scenario);
    plant.retain(|(n, _)| matches!(*n, "Kt" | "m_p" | "l_p"));
    out.extend(bound::<P>(Role::Plant, plant));
    out
}

/// The name of the parameter set the SSD binds: what it binds ("calibrated_lqi_A" in the rig
/// loop, "calibrated_lqrvi_A" in the model loop).
pub fn parameter_set_name<P: FmuModel>() -> String {
    format!("calibrated_{}_A", bound_controller::<P>().name())
}

fn ssd<P: FmuModel>(name: &str, plant_fmu: &'static str) -> Result<String, String> {
    let components = components::<P>(plant_fmu)?;
    let bindings = bound_parameters::<P>();
    let set = parameter_set_name::<P>();
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    // Writing into a Vec<u8> cannot fail.
    let _ = w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)));
    let _ = w
        .create_element("ssd:SystemStructureDescription")
        .with_attributes([
            ("xmlns:ssd", "http://ssp-standard.org/SSP1/SystemStructureDescription"),
            ("xmlns:ssc", "http://ssp-standard.org/SSP1/SystemStructureCommon"),
            ("xmlns:ssv", "http://ssp-standard.org/SSP1/SystemStructureParameterValues"),
            ("xmlns:oms", "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd"),
            ("xmlns:osp", OSP_NAMESPACE),
            ("version", "1.0"),
            ("name", name),
            ("generationTool", vtol_fmi::fmu::xml::GENERATION_TOOL),
        ])
        .write_inner_content(|w| {
            w.create_element("ssd:System")
                .with_attributes([
                    ("name", name),
                    ("description", "Scenario signals, LQI / LQ-RVI controller and aero-pendulum in a loop"),
                ])
                .write_inner_content(|w| {
                    write_bindings(w, &set, &bindings)?;
                    w.create_element("ssd:Elements").write_inner_content(|w| {
                        for c in &components {
                            write_component(w, c, &set, &bindings)?;
                        }
                        Ok(())
                    })?;
                    w.create_element("ssd:Connections").write_inner_content(|w| {
                        for c in &CONNECTIONS {
                            w.create_element("ssd:Connection")
                                .with_attributes([
                                    ("startElement", c.from.name()),
                                    ("startConnector", c.name),
                                    ("endElement", c.to.name()),
                                    ("endConnector", c.name),
                                ])
                                .write_empty()?;
                        }
                        Ok(())
                    })?;
                    write_oms_annotation(w)
                })?;
            w.create_element("ssd:Units").write_inner_content(|w| {
                let used: Vec<&str> = components.iter().flat_map(|c| c.connectors.iter().map(|x| x.unit)).collect();
                for u in UNITS.iter().filter(|u| used.contains(&u.name)) {
                    w.create_element("ssc:Unit")
                        .with_attribute(("name", u.name))
                        .write_inner_content(|w| write_base_unit(w, "ssc:BaseUnit", u))?;
                }
                Ok(())
            })?;
            write_default_experiment(w, name)
        });
    let mut xml = String::from_utf8_lossy(&w.into_inner()).into_owned();
    xml.push('\n');
    Ok(xml)
}

/// The Open Simulation Platform's annotation namespace (libcosim reads the prefix `osp:`).
const OSP_NAMESPACE: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";

/// The experiment's time span, with the result settings OMSimulator reads there (without
/// this annotation it warns "Wrong/deprecated content detected") and the fixed step libcosim
/// reads there (`osp:FixedStepAlgorithm`; without it libcosim's from_ssp_file needs a step
/// size, and crashed without one).
fn write_default_experiment(w: &mut Writer<Vec<u8>>, name: &str) -> std::io::Result<()> {
    let (start, stop, _) = LqRviController::info().default_experiment;
    let (start, stop) = (format!("{start}"), format!("{stop}"));
    let result = format!("{name}_res.mat");
    let step = format!("{STEP}");
    w.create_element("ssd:DefaultExperiment")
        .with_attributes([("startTime", start.as_str()), ("stopTime", stop.as_str())])
        .write_inner_content(|w| {
            nested(w, &["ssd:Annotations"], &|w| {
                w.create_element("ssc:Annotation").with_attribute(("type", "org.openmodelica")).write_inner_content(
                    |w| {
                        nested(w, &["oms:Annotations"], &|w| {
                            w.create_element("oms:SimulationInformation")
                                .with_attributes([
                                    ("resultFile", result.as_str()),
                                    ("loggingInterval", "0"),
                                    ("bufferSize", "10"),
                                ])
                                .write_empty()?;
                            Ok(())
                        })
                    },
                )?;
                w.create_element("ssc:Annotation")
                    .with_attribute(("type", "com.opensimulationplatform"))
                    .write_inner_content(|w| {
                        nested(w, &["osp:Algorithm"], &|w| {
                            w.create_element("osp:FixedStepAlgorithm")
                                .with_attribute(("baseStepSize", step.as_str()))
                                .write_empty()?;
                            Ok(())
                        })
                    })?;
                Ok(())
            })
        })?;
    Ok(())
}

/// A component with its connectors and its own bindings (the system's, named relative to it:
/// libcosim applies bindings on components only, OMSimulator those on the system too).
fn write_component(
    w: &mut Writer<Vec<u8>>,
    c: &Component,
    set: &str,
    bindings: &[(String, f64, bool)],
) -> std::io::Result<()> {
    let prefix = format!("{}.", c.name());
    let own: Vec<(String, f64, bool)> = bindings
        .iter()
        .filter_map(|(n, v, i)| n.strip_prefix(prefix.as_str()).map(|n| (n.to_string(), *v, *i)))
        .collect();
    let source = format!("resources/{}", c.fmu);
    w.create_element("ssd:Component")
        .with_attributes([("name", c.name()), ("type", "application/x-fmu-sharedlibrary"), ("source", source.as_str())])
        .write_inner_content(|w| {
            w.create_element("ssd:Connectors").write_inner_content(|w| {
                for c in &c.connectors {
                    w.create_element("ssd:Connector")
                        .with_attributes([("name", c.name), ("kind", c.kind)])
                        .write_inner_content(|w| {
                            let real = w.create_element("ssc:Real");
                            if c.unit.is_empty() {
                                real.write_empty()?;
                            } else {
                                real.with_attribute(("unit", c.unit)).write_empty()?;
                            }
                            Ok(())
                        })?;
                }
                Ok(())
            })?;
            if !own.is_empty() {
                write_bindings(w, set, &own)?;
            }
            Ok(())
        })?;
    Ok(())
}

/// Writes `path`'s elements nested one in the next, `inner` inside the last (the SSD's
/// wrappers such as ParameterBindings/ParameterBinding/ParameterValues).
fn nested(
    w: &mut Writer<Vec<u8>>,
    path: &[&str],
    inner: &dyn Fn(&mut Writer<Vec<u8>>) -> std::io::Result<()>,
) -> std::io::Result<()> {
    match path.split_first() {
        None => inner(w),
        Some((first, rest)) => {
            w.create_element(*first).write_inner_content(|w| nested(w, rest, inner))?;
            Ok(())
        }
    }
}

/// Inline parameter values (the preset), in the set `set`; masters that ignore bindings, like
/// fmpy's simulate_ssp, take the same set through their own argument.
fn write_bindings(w: &mut Writer<Vec<u8>>, set: &str, bindings: &[(String, f64, bool)]) -> std::io::Result<()> {
    nested(w, &["ssd:ParameterBindings", "ssd:ParameterBinding", "ssd:ParameterValues"], &|w| {
        w.create_element("ssv:ParameterSet").with_attributes([("version", "1.0"), ("name", set)]).write_inner_content(
            |w| {
                nested(w, &["ssv:Parameters"], &|w| {
                    for (name, value, integer) in bindings {
                        let (tag, v) = if *integer {
                            ("ssv:Integer", (*value as i64).to_string())
                        } else {
                            ("ssv:Real", format!("{value}"))
                        };
                        w.create_element("ssv:Parameter").with_attribute(("name", name.as_str())).write_inner_content(
                            |w| {
                                w.create_element(tag).with_attribute(("value", v.as_str())).write_empty()?;
                                Ok(())
                            },
                        )?;
                    }
                    Ok(())
                })
            },
        )?;
        Ok(())
    })
}

/// `<ssd:Annotations><ssc:Annotation type="org.openmodelica"><oms:Annotations>` around `inner`.
fn oms_annotation(
    w: &mut Writer<Vec<u8>>,
    inner: impl Fn(&mut Writer<Vec<u8>>) -> std::io::Result<()>,
) -> std::io::Result<()> {
    nested(w, &["ssd:Annotations"], &|w| {
        w.create_element("ssc:Annotation")
            .with_attribute(("type", "org.openmodelica"))
            .write_inner_content(|w| nested(w, &["oms:Annotations"], &inner))?;
        Ok(())
    })
}

/// OMSimulator's fixed-step master settings (SSP 1.0 has no standard step size).
fn write_oms_annotation(w: &mut Writer<Vec<u8>>) -> std::io::Result<()> {
    let step = format!("{STEP}");
    oms_annotation(w, |w| {
        w.create_element("oms:SimulationInformation").write_inner_content(|w| {
            w.create_element("oms:FixedStepMaster")
                .with_attributes([
                    ("description", "oms-ma"),
                    ("stepSize", step.as_str()),
                    ("absoluteTolerance", "1e-6"),
                    ("relativeTolerance", "1e-6"),
                ])
                .write_empty()?;
            Ok(())
        })?;
        Ok(())
    })
}

/// Packs `<dir>/AeroPendulumLoop.ssp` from the FMUs packaged in `dir` (`dist/` for FMI 2.0,
/// `dist/fmi3/` for FMI 3.0).
pub fn pack_model_loop(dir: &Path) -> Result<PathBuf, String> {
    pack::<AeroPendulum>(dir, "AeroPendulumLoop", "AeroPendulum.fmu")
}

/// Packs `<dir>/AeroPendulumRigLoop.ssp`: AeroPendulumLoop with the rig as the plant.
pub fn pack_rig_loop(dir: &Path) -> Result<PathBuf, String> {
    pack::<RigAdapter>(dir, "AeroPendulumRigLoop", "RigAdapter.fmu")
}

fn pack<P: FmuModel>(dist: &Path, name: &str, plant_fmu: &'static str) -> Result<PathBuf, String> {
    let xml = ssd::<P>(name, plant_fmu)?;
    let mut files: Vec<(String, Vec<u8>)> = vec![("SystemStructure.ssd".into(), xml.into_bytes())];
    for c in components::<P>(plant_fmu)? {
        let p = dist.join(c.fmu);
        let bytes = fs::read(&p).map_err(|e| format!("{}: {e}", p.display()))?;
        files.push((format!("resources/{}", c.fmu), bytes));
    }
    let entries: Vec<(String, &[u8])> = files.iter().map(|(n, b)| (n.clone(), b.as_slice())).collect();
    let out = dist.join(format!("{name}.ssp"));
    write_zip(&out, &entries)?;
    Ok(out)
}
