//! `dist/AeroPendulumLoop.ssp`: the closed loop as an SSP 1.0 system (SystemStructure.ssd at
//! the root, the FMUs under resources/), so any SSP master can run an experiment.

use std::fs;
use std::path::{Path, PathBuf};

use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;
use vtol_fmi::fmi2::model_description::write_base_unit;
use vtol_fmi::scenario::{Scenario, ScenarioId};
use vtol_fmi::units::UNITS;

use crate::package::write_zip;
use crate::run::presets::{self, Controller, Preset, RviForm};
use crate::run::STEP;

/// A component of the loop: name, FMU file, connectors (name, kind, unit).
struct Component {
    name: &'static str,
    fmu: &'static str,
    connectors: &'static [(&'static str, &'static str, &'static str)],
}

const SIGNALS: Component = Component {
    name: "signals",
    fmu: "ScenarioSignals.fmu",
    connectors: &[
        ("theta_ref", "output", "rad"),
        ("u_dist", "output", "V"),
        ("tau_d", "output", "N.m"),
        ("e_noise", "output", "rad"),
    ],
};

const CONTROLLER: Component = Component {
    name: "controller",
    fmu: "LqRviController.fmu",
    connectors: &[
        ("theta_ref", "input", "rad"),
        ("theta", "input", "rad"),
        ("thetadot", "input", "rad/s"),
        ("thetaddot", "input", "rad/s2"),
        ("e_noise", "input", "rad"),
        ("u", "output", "V"),
        ("e", "output", "rad"),
        ("eps", "output", "rad.s"),
        ("m", "output", ""),
    ],
};

/// The plant as the model; the rig's SSP differs only here.
const MODEL_PLANT: Component = Component {
    name: "plant",
    fmu: "AeroPendulum.fmu",
    connectors: &[
        ("u", "input", "V"),
        ("u_dist", "input", "V"),
        ("tau_d", "input", "N.m"),
        ("theta", "output", "rad"),
        ("thetadot", "output", "rad/s"),
        ("thetaddot", "output", "rad/s2"),
    ],
};

/// The plant as the rig: the same connectors, another FMU.
const RIG_PLANT: Component = Component { name: "plant", fmu: "RigAdapter.fmu", connectors: MODEL_PLANT.connectors };

/// startElement.startConnector -> endElement.endConnector.
const CONNECTIONS: [(&str, &str, &str, &str); 8] = [
    ("signals", "theta_ref", "controller", "theta_ref"),
    ("signals", "e_noise", "controller", "e_noise"),
    ("signals", "u_dist", "plant", "u_dist"),
    ("signals", "tau_d", "plant", "tau_d"),
    ("plant", "theta", "controller", "theta"),
    ("plant", "thetadot", "controller", "thetadot"),
    ("plant", "thetaddot", "controller", "thetaddot"),
    ("controller", "u", "plant", "u"),
];

/// The parameter values bound in the SSD: the calibrated preset, LQ-RVI, scenario A.
pub fn bound_parameters() -> Vec<(String, f64, bool)> {
    let scenario = Scenario::new(ScenarioId::A);
    let mut out = Vec::new();
    let integer = |n: &str| matches!(n, "scenario" | "controller" | "rvi_form" | "gain_source");
    for (n, v) in presets::signal_params(&scenario) {
        out.push((format!("signals.{n}"), v, integer(n)));
    }
    for (n, v) in presets::controller_params(Preset::Calibrated, Controller::LqRvi, RviForm::Recursive) {
        out.push((format!("controller.{n}"), v, integer(n)));
    }
    // The model's parameters only: the rig's own (port, filters) are the user's to bind.
    for (n, v) in presets::plant_params(Preset::Calibrated, &scenario) {
        if matches!(n, "Kt" | "m_p" | "l_p") {
            out.push((format!("plant.{n}"), v, false));
        }
    }
    out
}

fn ssd(name: &str, plant: &Component) -> String {
    let components = [&SIGNALS, &CONTROLLER, plant];
    let connections: Vec<_> = CONNECTIONS
        .iter()
        .filter(|(se, sc, ee, ec)| {
            let has =
                |e: &str, c: &str| components.iter().any(|k| k.name == e && k.connectors.iter().any(|x| x.0 == c));
            has(se, sc) && has(ee, ec)
        })
        .collect();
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
            ("version", "1.0"),
            ("name", name),
            ("generationTool", vtol_fmi::fmi2::model_description::GENERATION_TOOL),
        ])
        .write_inner_content(|w| {
            w.create_element("ssd:System")
                .with_attributes([
                    ("name", name),
                    ("description", "Scenario signals, LQI / LQ-RVI controller and aero-pendulum in a loop"),
                ])
                .write_inner_content(|w| {
                    write_bindings(w)?;
                    w.create_element("ssd:Elements").write_inner_content(|w| {
                        for c in components {
                            write_component(w, c)?;
                        }
                        Ok(())
                    })?;
                    w.create_element("ssd:Connections").write_inner_content(|w| {
                        for (se, sc, ee, ec) in &connections {
                            w.create_element("ssd:Connection")
                                .with_attributes([
                                    ("startElement", *se),
                                    ("startConnector", *sc),
                                    ("endElement", *ee),
                                    ("endConnector", *ec),
                                ])
                                .write_empty()?;
                        }
                        Ok(())
                    })?;
                    write_oms_annotation(w)
                })?;
            w.create_element("ssd:Units").write_inner_content(|w| {
                let used: Vec<&str> = components.iter().flat_map(|c| c.connectors.iter().map(|x| x.2)).collect();
                for u in UNITS.iter().filter(|u| used.contains(&u.name)) {
                    w.create_element("ssc:Unit")
                        .with_attribute(("name", u.name))
                        .write_inner_content(|w| write_base_unit(w, "ssc:BaseUnit", u))?;
                }
                Ok(())
            })?;
            w.create_element("ssd:DefaultExperiment")
                .with_attributes([("startTime", "0"), ("stopTime", "60")])
                .write_empty()?;
            Ok(())
        });
    let mut xml = String::from_utf8_lossy(&w.into_inner()).into_owned();
    xml.push('\n');
    xml
}

fn write_component(w: &mut Writer<Vec<u8>>, c: &Component) -> std::io::Result<()> {
    let source = format!("resources/{}", c.fmu);
    w.create_element("ssd:Component")
        .with_attributes([("name", c.name), ("type", "application/x-fmu-sharedlibrary"), ("source", source.as_str())])
        .write_inner_content(|w| {
            w.create_element("ssd:Connectors").write_inner_content(|w| {
                for (name, kind, unit) in c.connectors {
                    w.create_element("ssd:Connector")
                        .with_attributes([("name", *name), ("kind", *kind)])
                        .write_inner_content(|w| {
                            let real = w.create_element("ssc:Real");
                            if unit.is_empty() {
                                real.write_empty()?;
                            } else {
                                real.with_attribute(("unit", *unit)).write_empty()?;
                            }
                            Ok(())
                        })?;
                }
                Ok(())
            })?;
            Ok(())
        })?;
    Ok(())
}

/// Inline parameter values (the preset); masters that ignore bindings, like fmpy's
/// simulate_ssp, take the same set through their own argument.
fn write_bindings(w: &mut Writer<Vec<u8>>) -> std::io::Result<()> {
    w.create_element("ssd:ParameterBindings").write_inner_content(|w| {
        w.create_element("ssd:ParameterBinding").write_inner_content(|w| {
            w.create_element("ssd:ParameterValues").write_inner_content(|w| {
                w.create_element("ssv:ParameterSet")
                    .with_attributes([("version", "1.0"), ("name", "calibrated_lqrvi_A")])
                    .write_inner_content(|w| {
                        w.create_element("ssv:Parameters").write_inner_content(|w| {
                            for (name, value, integer) in bound_parameters() {
                                w.create_element("ssv:Parameter")
                                    .with_attribute(("name", name.as_str()))
                                    .write_inner_content(|w| {
                                        if integer {
                                            let v = (value as i64).to_string();
                                            w.create_element("ssv:Integer")
                                                .with_attribute(("value", v.as_str()))
                                                .write_empty()?;
                                        } else {
                                            let v = format!("{value}");
                                            w.create_element("ssv:Real")
                                                .with_attribute(("value", v.as_str()))
                                                .write_empty()?;
                                        }
                                        Ok(())
                                    })?;
                            }
                            Ok(())
                        })?;
                        Ok(())
                    })?;
                Ok(())
            })?;
            Ok(())
        })?;
        Ok(())
    })?;
    Ok(())
}

/// OMSimulator's fixed-step master settings (SSP 1.0 has no standard step size).
fn write_oms_annotation(w: &mut Writer<Vec<u8>>) -> std::io::Result<()> {
    let step = format!("{STEP}");
    w.create_element("ssd:Annotations").write_inner_content(|w| {
        w.create_element("ssc:Annotation").with_attribute(("type", "org.openmodelica")).write_inner_content(|w| {
            w.create_element("oms:Annotations").write_inner_content(|w| {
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
            })?;
            Ok(())
        })?;
        Ok(())
    })?;
    Ok(())
}

/// Packs `<dist>/AeroPendulumLoop.ssp` from the packaged FMUs.
pub fn pack_model_loop(dist: &Path) -> Result<PathBuf, String> {
    pack(dist, "AeroPendulumLoop", &MODEL_PLANT)
}

/// Packs `<dist>/AeroPendulumRigLoop.ssp`: AeroPendulumLoop with the rig as the plant.
pub fn pack_rig_loop(dist: &Path) -> Result<PathBuf, String> {
    pack(dist, "AeroPendulumRigLoop", &RIG_PLANT)
}

fn pack(dist: &Path, name: &str, plant: &Component) -> Result<PathBuf, String> {
    let xml = ssd(name, plant);
    let mut files: Vec<(String, Vec<u8>)> = vec![("SystemStructure.ssd".into(), xml.into_bytes())];
    for c in [&SIGNALS, &CONTROLLER, plant] {
        let p = dist.join(c.fmu);
        let bytes = fs::read(&p).map_err(|e| format!("{}: {e}", p.display()))?;
        files.push((format!("resources/{}", c.fmu), bytes));
    }
    let entries: Vec<(String, &[u8])> = files.iter().map(|(n, b)| (n.clone(), b.as_slice())).collect();
    let out = dist.join(format!("{name}.ssp"));
    write_zip(&out, &entries)?;
    Ok(out)
}
