//! The FMI 3.0 FMUs (dist/fmi3/) through a third-party Rust importer, jondo2010's `fmi` crate
//! (its own modelDescription and terminalsAndIcons parsers, its own C bindings): the golden
//! plant files at their tolerance, the controller's golden ticks, Model Exchange's event
//! iteration and derivatives, the loop terminal resolved on the plant and on the rig.

mod common;

use std::path::PathBuf;

use common::{check_plant_case, Golden, PLANT_CASES};
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{schema, CoSimulation, Common, Fmi3Model, GetSet, ModelExchange};
use fmi::traits::FmiImport;
use fmi::EventFlags;

fn fmu3(name: &str) -> PathBuf {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("dist").join("fmi3").join(format!("{name}.fmu"));
    assert!(p.exists(), "{} is missing: run `cargo run --release -p fmu-build -- build` first", p.display());
    p
}

/// The FMU as the importer can read it. fmi-schema 0.8.0 spells two BaseUnit attributes in
/// lower case (`a`, `k`; fmi3Unit.xsd and FMI 3.0 section 2.4.3 have `A` for ampere and `K`
/// for kelvin) and refuses unknown attributes, so it rejects every FMU whose units involve a
/// current or a temperature: ours use amperes. The importer is handed a copy with those two
/// attribute names lowered, nothing else changed; `the_importer_refuses_our_ampere_...`
/// keeps checking that the unmodified FMU fails for exactly that reason (and will fail when
/// the importer is fixed, so this workaround gets removed).
fn import(name: &str) -> Fmi3Import {
    use std::io::{Read, Write};
    let src = std::fs::File::open(fmu3(name)).expect("open");
    let mut zin = zip::ZipArchive::new(src).expect("zip");
    // One copy per call: the tests run in parallel.
    static COPIES: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = COPIES.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let out = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("target")
        .join(format!("fmi3-importer-{name}-{}-{n}.fmu", std::process::id()));
    let mut zout = zip::ZipWriter::new(std::fs::File::create(&out).expect("create"));
    for i in 0..zin.len() {
        let mut f = zin.by_index(i).expect("entry");
        let entry = f.name().expect("entry name").to_string();
        let mut data = Vec::new();
        f.read_to_end(&mut data).expect("read");
        if entry == "modelDescription.xml" {
            let text = String::from_utf8(data).expect("utf-8");
            data = lowered_base_units(&text).into_bytes();
        }
        zout.start_file(entry, zip::write::SimpleFileOptions::default()).expect("start");
        zout.write_all(&data).expect("write");
    }
    zout.finish().expect("finish");
    let imported = fmi::import::from_path::<Fmi3Import>(&out).unwrap_or_else(|e| panic!("{name}: {e}"));
    let _ = std::fs::remove_file(&out); // the importer unzipped it
    imported
}

/// `A="` and `K="` inside `<BaseUnit .../>` elements only.
fn lowered_base_units(xml: &str) -> String {
    let mut out = String::with_capacity(xml.len());
    let mut rest = xml;
    while let Some(i) = rest.find("<BaseUnit") {
        let end = i + rest[i..].find("/>").expect("an empty BaseUnit element");
        out.push_str(&rest[..i]);
        out.push_str(&rest[i..end].replace(" A=\"", " a=\"").replace(" K=\"", " k=\""));
        rest = &rest[end..];
    }
    out.push_str(rest);
    out
}

#[test]
fn the_importer_refuses_our_ampere_base_unit_only_because_it_misspells_the_attribute() {
    let err = fmi::import::from_path::<Fmi3Import>(fmu3("AeroPendulum")).expect_err("fmi-schema 0.8.0 rejects A=");
    assert!(err.to_string().contains("unknown field \"A\" in element \"BaseUnit\""), "{err}");
    // The committed description says A, as fmi3Unit.xsd spells it.
    let xml = std::fs::read_to_string(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("modelDescription/fmi3/AeroPendulum.xml"),
    )
    .expect("committed description");
    assert!(xml.contains("<BaseUnit") && xml.contains(" A=\"1\""));
}

/// The value reference of `name` as the importer's schema read it. fmi-schema 0.8.0 has no
/// Enumeration variable type and drops those elements; an Enumeration's reference is then
/// the FMI 2.0 twin's (the first test shows both use the same references for every
/// variable the importer does read).
fn vr(imp: &Fmi3Import, name: &str) -> u32 {
    imp.model_description()
        .model_variables
        .iter_abstract()
        .find(|v| v.name() == name)
        .map(|v| v.value_reference())
        .or_else(|| {
            let id = &imp.model_description().model_name;
            let twin = fmi_rs::fmi2::builder::FMU2Builder::new(&common::dist_fmu(id)).ok()?;
            let v = twin.model_description.variable_by_name(name).ok()?;
            (v.variableType.name() == "Enumeration").then_some(v.valueReference)
        })
        .unwrap_or_else(|| panic!("no variable {name}"))
}

#[test]
fn the_importer_reads_every_fmi3_fmu_and_finds_the_fmi2_variables_under_the_same_references() {
    for (name, _) in common::catalogue() {
        let imp = import(&name);
        let md = imp.model_description();
        assert_eq!(md.fmi_version, "3.0");
        assert!(md.co_simulation.is_some(), "{name}");
        assert_eq!(md.model_exchange.is_some(), name != "RigAdapter", "{name}");
        let fmi2 = fmi_rs::fmi2::builder::FMU2Builder::new(&common::dist_fmu(&name)).expect("FMI 2.0 twin");
        let read: Vec<(String, u32)> =
            md.model_variables.iter_abstract().map(|v| (v.name().to_string(), v.value_reference())).collect();
        for v in &fmi2.model_description.modelVariables {
            match read.iter().find(|(n, _)| *n == v.name) {
                Some((_, r)) => assert_eq!(*r, v.valueReference, "{name}: {}", v.name),
                // Only the Enumerations are missing (fmi-schema 0.8.0 has no such type).
                None => assert_eq!(v.variableType.name(), "Enumeration", "{name}: {} unread", v.name),
            }
        }
        assert!(read.iter().any(|(n, _)| n == "time"), "{name}: the independent variable");
    }
}

#[test]
fn plant_golden_files_through_the_fmi_crate() {
    let imp = import("AeroPendulum");
    for case in &PLANT_CASES {
        let g = Golden::load(case.file);
        let t = g.param("T");
        let mut inst = imp.instantiate_cs("golden", false, true, false, false, &[]).expect("instantiate");
        inst.enter_initialization_mode(None, 0.0, None).expect("init");
        for (name, v) in case.reals {
            inst.set_float64(&[vr(&imp, name)], &[*v]).expect(name);
        }
        for (name, v) in case.ints {
            inst.set_int64(&[vr(&imp, name)], &[i64::from(*v)]).expect(name);
        }
        inst.exit_initialization_mode().expect("exit");
        let outs = [vr(&imp, "theta"), vr(&imp, "thetadot"), vr(&imp, case.state_columns[2])];
        let u = vr(&imp, "u");
        let mut sim = Vec::new();
        for (k, vk) in g.column("V").into_iter().enumerate() {
            let mut row = [0.0; 3];
            inst.get_float64(&outs, &mut row).expect("get");
            sim.push(row);
            inst.set_float64(&[u], &[vk]).expect("set u");
            let (mut event, mut terminate, mut early, mut last) = (true, true, true, 0.0);
            inst.do_step(k as f64 * t, t, true, &mut event, &mut terminate, &mut early, &mut last).expect("step");
            assert!(!event && !terminate && !early, "{}", case.file);
            assert!((last - (k + 1) as f64 * t).abs() < 1e-12, "lastSuccessfulTime {last}");
        }
        check_plant_case(case, &g, &sim);
        inst.terminate().expect("terminate");
    }
}

#[test]
fn controller_golden_ticks_through_the_fmi_crate() {
    let imp = import("LqRviController");
    let g = Golden::load("ctrl_lqi.csv");
    let k: Vec<f64> = g.params["K"].split_whitespace().map(|x| x.parse().unwrap()).collect();
    let t = g.param("T");
    let mut inst = imp.instantiate_cs("lqi", false, true, false, false, &[]).expect("instantiate");
    inst.enter_initialization_mode(None, 0.0, None).expect("init");
    inst.set_int64(&[vr(&imp, "controller"), vr(&imp, "gain_source")], &[1, 2]).expect("lqi, explicit");
    let names = ["k_th", "k_thd", "k_thdd", "k_eps", "u_max", "T"];
    let values = [k[0], k[1], k[2], k[3], g.param("umax"), t];
    let vrs: Vec<u32> = names.iter().map(|n| vr(&imp, n)).collect();
    inst.set_float64(&vrs, &values).expect("gains");
    let ins: Vec<u32> = ["theta", "thetadot", "thetaddot", "theta_ref"].iter().map(|n| vr(&imp, n)).collect();
    let outs: Vec<u32> = ["e", "eps", "u_raw", "u"].iter().map(|n| vr(&imp, n)).collect();
    let cols: Vec<Vec<f64>> = ["theta", "thetadot", "thetaddot", "theta_ref"].iter().map(|c| g.column(c)).collect();
    let want: Vec<Vec<f64>> = ["e", "eps", "u_raw", "u"].iter().map(|c| g.column(c)).collect();
    let mut worst: f64 = 0.0;
    for i in 0..cols[0].len() {
        let row: Vec<f64> = cols.iter().map(|c| c[i]).collect();
        inst.set_float64(&ins, &row).expect("inputs");
        if i == 0 {
            inst.exit_initialization_mode().expect("exit");
        } else {
            let (mut e, mut term, mut early, mut last) = (false, false, false, 0.0);
            inst.do_step((i - 1) as f64 * t, t, true, &mut e, &mut term, &mut early, &mut last).expect("step");
        }
        let mut got = [0.0; 4];
        inst.get_float64(&outs, &mut got).expect("outputs");
        for (j, w) in want.iter().enumerate() {
            worst = worst.max((got[j] - w[i]).abs());
        }
    }
    assert!(worst <= 1e-12, "worst error {worst:e}");
}

#[test]
fn model_exchange_through_the_fmi_crate_matches_the_derivative_variables() {
    let imp = import("AeroPendulum");
    let mut inst = imp.instantiate_me("me", false, true).expect("instantiate ME");
    inst.enter_initialization_mode(None, 0.0, None).expect("init");
    inst.set_float64(&[vr(&imp, "theta_0"), vr(&imp, "Kt")], &[0.5, 0.20706]).expect("start values");
    inst.exit_initialization_mode().expect("exit");
    let mut flags = EventFlags::default();
    inst.update_discrete_states(&mut flags).expect("event iteration");
    assert!(!flags.discrete_states_need_update && !flags.terminate_simulation);
    inst.enter_continuous_time_mode().expect("continuous-time mode");
    assert_eq!(inst.get_number_of_continuous_states().expect("nx"), 3);
    assert_eq!(inst.get_number_of_event_indicators().expect("nz"), 2);
    inst.set_float64(&[vr(&imp, "u")], &[4.0]).expect("u");
    inst.set_time(0.1).expect("time");
    let mut x = [0.0; 3];
    inst.get_continuous_states(&mut x).expect("x");
    assert_eq!(x[0], 0.5);
    let mut dx = [0.0; 3];
    inst.get_continuous_state_derivatives(&mut dx).expect("dx");
    // The derivative variables the modelDescription names carry the same values.
    let der_vrs: Vec<u32> = imp
        .model_description()
        .model_variables
        .float64()
        .into_iter()
        .filter_map(|v| v.derivative().map(|_| v.value_reference))
        .collect();
    let mut via_vars = [0.0; 3];
    inst.get_float64(&der_vrs, &mut via_vars).expect("derivative variables");
    assert_eq!(dx, via_vars);
    assert!(dx[1] != 0.0 && dx[2] != 0.0, "{dx:?}");
    let mut z = [0.0; 2];
    assert!(inst.get_event_indicators(&mut z).is_ok());
    assert!(z.iter().all(|v| *v != 0.0), "{z:?}");
    inst.terminate().expect("terminate");
}

#[test]
fn the_loop_terminal_resolves_to_the_same_members_on_the_plant_and_the_rig() {
    use hard_xml::XmlRead;
    let mut members = Vec::new();
    for name in ["AeroPendulum", "RigAdapter"] {
        let imp = import(name);
        let path = imp.archive_path().join("terminalsAndIcons").join("terminalsAndIcons.xml");
        let text = std::fs::read_to_string(&path).expect("terminalsAndIcons.xml");
        let t = schema::Fmi3TerminalsAndIcons::from_str(&text).expect("the importer's schema reads it");
        let resolved = schema::resolve_terminals(&t, imp.model_description()).expect("every member is a variable");
        assert_eq!(resolved.terminals.len(), 1);
        let names: Vec<(String, String)> = resolved.terminals[0]
            .members
            .iter()
            .map(|m| (m.member.member_name.clone().unwrap_or_default(), format!("{:?}", m.variable.causality())))
            .collect();
        members.push(names);
    }
    assert_eq!(members[0], members[1]);
    assert_eq!(members[0].len(), 6);
}

#[test]
fn the_rig_adapter_without_a_rig_fails_initialisation_cleanly() {
    let imp = import("RigAdapter");
    assert!(imp.instantiate_me("me", false, true).is_err(), "RigAdapter declares no Model Exchange");
    let mut inst = imp.instantiate_cs("rig", false, true, false, false, &[]).expect("instantiate");
    inst.enter_initialization_mode(None, 0.0, None).expect("init");
    let port = std::ffi::CString::new("/dev/no-such-rig").unwrap();
    inst.set_string(&[vr(&imp, "port")], &[port]).expect("port");
    assert!(inst.exit_initialization_mode().is_err(), "no rig on /dev/no-such-rig");
}
