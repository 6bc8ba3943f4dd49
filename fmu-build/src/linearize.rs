//! `fmu-build linearize FMU`: A, B, C, D of a Model Exchange FMU that provides directional
//! derivatives, at an operating point the user gives (`--at NAME=VALUE`) and, with `--free`,
//! trimmed: Newton on the states not given and the free inputs until every state derivative
//! is zero, each Jacobian from fmi2GetDirectionalDerivative. For AeroPendulum it also gives
//! the design model the controller's Riccati design takes (Kt, J, B, K, Rm, Lm), so that
//! gains for the linearisation at, say, 60 deg with sin gravity are one `run` away.
//!
//! The FMU is driven through its C functions (dlopen), as any master would: fmi-rs's
//! importer has no Model Exchange calls nor fmi2GetDirectionalDerivative.

use std::ffi::{c_char, c_int, c_uint, c_void, CString};
use std::fmt::Write as _;
use std::path::PathBuf;

use fmi_rs::model_description::fmi2::{Causality, SimpleType, VariableType};
use serde_json::json;
use vtol_fmi::fmi2::ffi::{
    Fmi2CallbackFunctions, Fmi2Component, Fmi2EventInfo, Fmi2Status, Fmi2ValueReference as Vr, FMI2_MODEL_EXCHANGE,
};
use vtol_fmi::fmi2::functions::*;

use crate::binary::{fmi2_logger, text, Binary};
use crate::master::fmi2::Archive;

/// Prints the FMU's errors on stderr (see `binary::fmi2_logger` for its fixed arguments).
unsafe extern "C" fn to_stderr(
    _: *mut c_void,
    _: *const c_char,
    status: c_uint,
    _: *const c_char,
    _: *const c_char,
    msg: *const c_char,
) {
    if status >= Fmi2Status::Discard as c_uint && !msg.is_null() {
        eprintln!("fmu: {}", text(msg));
    }
}

/// What to linearise.
pub struct LinearizeOptions {
    /// The FMU.
    pub fmu: PathBuf,
    /// Start values, inputs and states (NAME=VALUE; "60deg" is in radians; an enumeration
    /// takes its item name).
    pub at: Vec<(String, String)>,
    /// Inputs (and states) the trim may move; empty: no trim.
    pub free: Vec<String>,
    /// Where to write the JSON.
    pub out: PathBuf,
}

struct Me {
    _binary: Binary,
    /// The callbacks outlive the instance (freed after it, in Drop order).
    _callbacks: Box<Fmi2CallbackFunctions>,
    c: Fmi2Component,
    set_real: fmi2SetReal::Type,
    get_real: fmi2GetReal::Type,
    set_integer: fmi2SetInteger::Type,
    set_x: fmi2SetContinuousStates::Type,
    get_x: fmi2GetContinuousStates::Type,
    derivatives: fmi2GetDerivatives::Type,
    directional: fmi2GetDirectionalDerivative::Type,
    setup: fmi2SetupExperiment::Type,
    enter_init: fmi2EnterInitializationMode::Type,
    exit_init: fmi2ExitInitializationMode::Type,
    enter_event: fmi2EnterEventMode::Type,
    enter_continuous: fmi2EnterContinuousTimeMode::Type,
    new_discrete: fmi2NewDiscreteStates::Type,
    free: fmi2FreeInstance::Type,
}

impl Drop for Me {
    fn drop(&mut self) {
        if !self.c.is_null() {
            // SAFETY: the instance was made by this library and is freed once.
            unsafe { (self.free)(self.c) };
        }
    }
}

fn ok(s: Fmi2Status, what: &str) -> Result<(), String> {
    match s {
        Fmi2Status::Ok | Fmi2Status::Warning => Ok(()),
        other => Err(format!("{what} returned {other:?} (see the FMU's messages above)")),
    }
}

/// The variables the linearisation needs, from the modelDescription.
struct Layout {
    states: Vec<(String, Vr)>,
    derivatives: Vec<(String, Vr)>,
    inputs: Vec<(String, Vr)>,
    outputs: Vec<(String, Vr)>,
}

fn layout(archive: &Archive) -> Result<Layout, String> {
    let md = archive.model_description();
    let vars = &md.modelVariables;
    let mut states = Vec::new();
    let mut derivatives = Vec::new();
    for d in &md.derivatives {
        let dv = vars.get(d.index as usize - 1).ok_or("a Derivatives index outside ModelVariables")?;
        let s = dv.variableType.derivative().map_err(|e| format!("{}: {e}", dv.name))?;
        let sv = vars.get(s as usize - 1).ok_or("a derivative attribute outside ModelVariables")?;
        states.push((sv.name.clone(), sv.valueReference));
        derivatives.push((dv.name.clone(), dv.valueReference));
    }
    let real = |c: Causality| -> Vec<(String, Vr)> {
        vars.iter()
            .filter(|v| v.causality == c && matches!(v.variableType, VariableType::Real { .. }))
            .map(|v| (v.name.clone(), v.valueReference))
            .collect()
    };
    Ok(Layout { states, derivatives, inputs: real(Causality::Input), outputs: real(Causality::Output) })
}

/// A value of `--at`: a number, degrees ("60deg"), or an enumeration item's name.
fn value(archive: &Archive, name: &str, text: &str) -> Result<(bool, f64), String> {
    let md = archive.model_description();
    let v = md.modelVariables.iter().find(|v| v.name == name).ok_or_else(|| format!("no variable {name}"))?;
    if let VariableType::Enumeration { declaredType, .. } = &v.variableType {
        let items = md.typeDefinitions.iter().find_map(|t| match t {
            SimpleType::Enumeration { name, items, .. } if name == declaredType => Some(items),
            _ => None,
        });
        if let Some(item) = items.and_then(|i| i.iter().find(|i| i.name == text)) {
            return Ok((true, f64::from(item.value)));
        }
    }
    let integer = matches!(v.variableType, VariableType::Integer { .. } | VariableType::Enumeration { .. });
    let x = if let Some(deg) = text.strip_suffix("deg") {
        deg.trim().parse::<f64>().map(f64::to_radians)
    } else {
        text.trim().parse::<f64>()
    }
    .map_err(|_| format!("{name} = {text}: not a number, degrees (60deg) or an item name"))?;
    Ok((integer, x))
}

impl Me {
    fn open(archive: &Archive) -> Result<Me, String> {
        let md = archive.model_description();
        let me = md.modelExchange.as_ref().ok_or("the FMU has no <ModelExchange>: linearize needs its states")?;
        if !me.providesDirectionalDerivative {
            return Err("the FMU's <ModelExchange> has providesDirectionalDerivative=\"false\"".into());
        }
        let id = me.modelIdentifier.clone();
        let inside = format!("binaries/linux64/{id}.so");
        let binary = Binary::load(&archive.dir().join(&inside), &inside, &id)?;
        let instantiate = binary.get(fmi2Instantiate::SYMBOL)?;
        let mut me = Me {
            c: std::ptr::null_mut(),
            set_real: binary.get(fmi2SetReal::SYMBOL)?,
            get_real: binary.get(fmi2GetReal::SYMBOL)?,
            set_integer: binary.get(fmi2SetInteger::SYMBOL)?,
            set_x: binary.get(fmi2SetContinuousStates::SYMBOL)?,
            get_x: binary.get(fmi2GetContinuousStates::SYMBOL)?,
            derivatives: binary.get(fmi2GetDerivatives::SYMBOL)?,
            directional: binary.get(fmi2GetDirectionalDerivative::SYMBOL)?,
            setup: binary.get(fmi2SetupExperiment::SYMBOL)?,
            enter_init: binary.get(fmi2EnterInitializationMode::SYMBOL)?,
            exit_init: binary.get(fmi2ExitInitializationMode::SYMBOL)?,
            enter_event: binary.get(fmi2EnterEventMode::SYMBOL)?,
            enter_continuous: binary.get(fmi2EnterContinuousTimeMode::SYMBOL)?,
            new_discrete: binary.get(fmi2NewDiscreteStates::SYMBOL)?,
            free: binary.get(fmi2FreeInstance::SYMBOL)?,
            _callbacks: Box::new(Fmi2CallbackFunctions {
                logger: fmi2_logger(to_stderr),
                allocate_memory: None,
                free_memory: None,
                step_finished: None,
                component_environment: std::ptr::null_mut(),
            }),
            _binary: binary,
        };
        let name = CString::new("linearize").map_err(|e| e.to_string())?;
        let guid = CString::new(archive.guid()).map_err(|e| e.to_string())?;
        // SAFETY: the binary's fmi2Instantiate, with valid strings and callbacks that outlive
        // the instance (both kept in Me, which frees it on drop).
        me.c = unsafe {
            instantiate(name.as_ptr(), FMI2_MODEL_EXCHANGE, guid.as_ptr(), std::ptr::null(), &*me._callbacks, 0, 1)
        };
        if me.c.is_null() {
            return Err(format!("{id}: fmi2Instantiate(fmi2ModelExchange) returned NULL"));
        }
        Ok(me)
    }

    /// One of the functions of the instance alone.
    fn call(&self, f: fmi2EnterEventMode::Type, what: &str) -> Result<(), String> {
        // SAFETY: a live instance of this library; f is one of its fmi2 (fmi2Component) functions.
        ok(unsafe { f(self.c) }, what)
    }

    fn set(&self, vr: Vr, integer: bool, x: f64) -> Result<(), String> {
        // SAFETY: a live instance; one element each.
        let s = unsafe {
            if integer {
                (self.set_integer)(self.c, &vr, 1, &(x as c_int))
            } else {
                (self.set_real)(self.c, &vr, 1, &x)
            }
        };
        ok(s, "fmi2SetReal/Integer")
    }

    fn get(&self, vrs: &[Vr]) -> Result<Vec<f64>, String> {
        let mut out = vec![0.0; vrs.len()];
        // SAFETY: a live instance; the arrays hold vrs.len() elements.
        ok(unsafe { (self.get_real)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) }, "fmi2GetReal")?;
        Ok(out)
    }

    /// The columns of d unknowns / d knowns, one seed per known.
    fn jacobian(&self, unknowns: &[Vr], knowns: &[Vr]) -> Result<Vec<Vec<f64>>, String> {
        let mut m = vec![vec![0.0; knowns.len()]; unknowns.len()];
        for (j, k) in knowns.iter().enumerate() {
            let mut col = vec![0.0; unknowns.len()];
            // SAFETY: a live instance; the arrays hold the counts passed.
            let s = unsafe {
                (self.directional)(self.c, unknowns.as_ptr(), unknowns.len(), k, 1, [1.0].as_ptr(), col.as_mut_ptr())
            };
            ok(s, "fmi2GetDirectionalDerivative")?;
            for (i, v) in col.into_iter().enumerate() {
                m[i][j] = v;
            }
        }
        Ok(m)
    }
}

fn matrix(name: &str, rows: &[(String, Vr)], cols: &[(String, Vr)], m: &[Vec<f64>], out: &mut String) {
    let _ = writeln!(out, "{name} (rows: {}; columns: {}):", names(rows), names(cols));
    for (r, row) in rows.iter().zip(m) {
        let cells: Vec<String> = row.iter().map(|v| format!("{v:>14.6e}")).collect();
        let _ = writeln!(out, "  {:>10} {}", r.0, cells.join(" "));
    }
}

fn names(v: &[(String, Vr)]) -> String {
    v.iter().map(|x| x.0.as_str()).collect::<Vec<_>>().join(", ")
}

/// Solves the trim's Newton step (nalgebra's LU with partial pivoting).
fn solve(a: Vec<Vec<f64>>, b: Vec<f64>) -> Result<Vec<f64>, String> {
    let n = b.len();
    let m = nalgebra::DMatrix::from_fn(n, n, |i, j| a[i][j]);
    let rhs = nalgebra::DVector::from_vec(b);
    m.lu().solve(&rhs).map(|x| x.iter().copied().collect()).ok_or_else(|| {
        "the trim's Jacobian is singular: fix other variables with --at or free others with --free".to_string()
    })
}

/// A linearisation: the matrices and where they were taken.
pub struct Linearization {
    /// States, derivatives, inputs and outputs, with their value references.
    layout: Layout,
    /// The state.
    pub x: Vec<f64>,
    /// The inputs.
    pub u: Vec<f64>,
    /// The trim's largest state derivative (NaN: no trim).
    pub residual: f64,
    /// d der(x) / d x, rows by derivative.
    pub a: Vec<Vec<f64>>,
    /// d der(x) / d u.
    pub b: Vec<Vec<f64>>,
    /// d y / d x.
    pub c: Vec<Vec<f64>>,
    /// d y / d u.
    pub d: Vec<Vec<f64>>,
    /// For AeroPendulum: the controller's design model of (A, B).
    pub design: Option<Vec<(&'static str, f64)>>,
}

impl Linearization {
    /// The index of input `name`.
    pub fn input(&self, name: &str) -> Option<usize> {
        self.layout.inputs.iter().position(|i| i.0 == name)
    }

    /// The index of output `name`.
    pub fn output(&self, name: &str) -> Option<usize> {
        self.layout.outputs.iter().position(|i| i.0 == name)
    }
}

/// Runs the command: prints the matrices and writes the JSON.
pub fn linearize(opts: &LinearizeOptions) -> Result<(), String> {
    let lin = linearization(opts)?;
    let (l, x, u_now, residual) = (&lin.layout, &lin.x, &lin.u, lin.residual);
    let (a, b, c, d) = (&lin.a, &lin.b, &lin.c, &lin.d);
    let is_state = |n: &str| l.states.iter().any(|s| s.0 == n);
    let design = lin.design.clone();
    let mut text = String::new();
    let _ = writeln!(text, "Linearisation of {} at:", opts.fmu.display());
    for (s, v) in l.states.iter().zip(x) {
        let _ = writeln!(text, "  state {} = {v:.9}", s.0);
    }
    for (s, v) in l.inputs.iter().zip(u_now) {
        let _ = writeln!(text, "  input {} = {v:.9}", s.0);
    }
    if residual.is_finite() {
        let _ = writeln!(text, "  (trimmed: largest state derivative {residual:.2e})");
    }
    matrix("A = d der(x) / d x", &l.derivatives, &l.states, a, &mut text);
    matrix("B = d der(x) / d u", &l.derivatives, &l.inputs, b, &mut text);
    matrix("C = d y / d x", &l.outputs, &l.states, c, &mut text);
    matrix("D = d y / d u", &l.outputs, &l.inputs, d, &mut text);
    if let Some(dm) = &design {
        let _ = writeln!(
            text,
            "\nThe controller's Riccati design model for this linearisation (LqRviController parameters):"
        );
        let pairs: Vec<String> = dm.iter().map(|(k, v)| format!("{k}={v:.9}")).collect();
        let _ = writeln!(text, "  {}", pairs.join(" "));
        let mut sets: Vec<String> = dm.iter().map(|(k, v)| format!("--controller-set {k}={v:.9}")).collect();
        // The plant's own options from --at (not its states or inputs) go to the loop's plant.
        for (k, v) in &opts.at {
            if !is_state(k) && !l.inputs.iter().any(|i| &i.0 == k) {
                sets.push(format!("--plant-set {k}={v}"));
            }
        }
        let _ = writeln!(
            text,
            "Gains designed for it, in the loop: fmu-build run --controller-set gain_source=riccati {}",
            sets.join(" ")
        );
    }
    print!("{text}");
    let named = |v: &[(String, Vr)]| v.iter().map(|x| x.0.clone()).collect::<Vec<_>>();
    let doc = json!({
        "fmu": opts.fmu.display().to_string(),
        "at": opts.at.iter().map(|(k, v)| json!([k, v])).collect::<Vec<_>>(),
        "free": opts.free,
        "states": named(&l.states), "derivatives": named(&l.derivatives),
        "inputs": named(&l.inputs), "outputs": named(&l.outputs),
        "x": x, "u": u_now, "trim_residual": if residual.is_finite() { json!(residual) } else { json!(null) },
        "A": a, "B": b, "C": c, "D": d,
        "design_model": design.map(|d| d.into_iter().map(|(k, v)| (k.to_string(), json!(v))).collect::<serde_json::Map<_, _>>()),
    });
    if let Some(dir) = opts.out.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    std::fs::write(&opts.out, format!("{doc:#}\n")).map_err(|e| format!("{}: {e}", opts.out.display()))?;
    println!("wrote {}", opts.out.display());
    Ok(())
}

/// The linearisation `opts` asks for (trimmed with `opts.free`), without printing.
pub fn linearization(opts: &LinearizeOptions) -> Result<Linearization, String> {
    let archive = Archive::open(&opts.fmu)?;
    let l = layout(&archive)?;
    let me = Me::open(&archive)?;
    let is_state = |n: &str| l.states.iter().any(|s| s.0 == n);
    // SAFETY: a live instance.
    ok(unsafe { (me.setup)(me.c, 0, 0.0, 0.0, 0, 0.0) }, "fmi2SetupExperiment")?;
    me.call(me.enter_init, "fmi2EnterInitializationMode")?;
    let mut given = Vec::new();
    for (name, text) in &opts.at {
        let (integer, x) = value(&archive, name, text)?;
        if is_state(name) {
            given.push((name.clone(), x));
        } else {
            let vr = archive.vr(name).ok_or_else(|| format!("no variable {name}"))?;
            me.set(vr, integer, x)?;
        }
    }
    me.call(me.exit_init, "fmi2ExitInitializationMode")?;
    event_iteration(&me)?;
    me.call(me.enter_continuous, "fmi2EnterContinuousTimeMode")?;
    let n = l.states.len();
    let mut x = vec![0.0; n];
    // SAFETY: a live instance; x holds n elements.
    ok(unsafe { (me.get_x)(me.c, x.as_mut_ptr(), n) }, "fmi2GetContinuousStates")?;
    for (name, v) in &given {
        if let Some(i) = l.states.iter().position(|s| &s.0 == name) {
            x[i] = *v;
        }
    }
    // SAFETY: as above.
    ok(unsafe { (me.set_x)(me.c, x.as_ptr(), n) }, "fmi2SetContinuousStates")?;
    // An event iteration at the new state, so that discrete modes (a friction mode) follow it.
    reevaluate(&me)?;
    let der_vrs: Vec<Vr> = l.derivatives.iter().map(|d| d.1).collect();
    let mut residual = f64::NAN;
    if !opts.free.is_empty() {
        // Unknowns: the states not given, then the free inputs.
        let mut unknowns: Vec<(String, Vr, Option<usize>)> = l
            .states
            .iter()
            .enumerate()
            .filter(|(_, s)| !given.iter().any(|g| g.0 == s.0))
            .map(|(i, s)| (s.0.clone(), s.1, Some(i)))
            .collect();
        for f in &opts.free {
            let input = l.inputs.iter().find(|i| &i.0 == f).ok_or_else(|| format!("--free {f}: not a Real input"))?;
            unknowns.push((f.clone(), input.1, None));
        }
        if unknowns.len() != n {
            return Err(format!(
                "the trim has {} unknowns ({}) for {n} state derivatives: give states with --at or inputs with --free \
                 until they match",
                unknowns.len(),
                unknowns.iter().map(|u| u.0.as_str()).collect::<Vec<_>>().join(", ")
            ));
        }
        let known_vrs: Vec<Vr> = unknowns.iter().map(|u| u.1).collect();
        let mut nudges = 0;
        for _ in 0..50 {
            let mut f = vec![0.0; n];
            // SAFETY: a live instance; f holds n elements.
            ok(unsafe { (me.derivatives)(me.c, f.as_mut_ptr(), n) }, "fmi2GetDerivatives")?;
            residual = f.iter().map(|v| v.abs()).fold(0.0, f64::max);
            if residual < 1e-12 {
                break;
            }
            let j = me.jacobian(&der_vrs, &known_vrs)?;
            let inputs_now = me.get(&known_vrs)?;
            // A singular Jacobian at a kink (a dead zone around u = 0 has slope 0): move the
            // free inputs off it by 1 and try again, a few times.
            let step = match solve(j, f.iter().map(|v| -v).collect()) {
                Ok(step) => step,
                Err(e) if nudges < 3 => {
                    nudges += 1;
                    for (k, u) in unknowns.iter().enumerate() {
                        if u.2.is_none() {
                            me.set(u.1, false, inputs_now[k] + 1.0)?;
                        }
                    }
                    let _ = e;
                    continue;
                }
                Err(e) => return Err(e),
            };
            for (k, u) in unknowns.iter().enumerate() {
                match u.2 {
                    Some(i) => x[i] += step[k],
                    None => me.set(u.1, false, inputs_now[k] + step[k])?,
                }
            }
            // SAFETY: as above.
            ok(unsafe { (me.set_x)(me.c, x.as_ptr(), n) }, "fmi2SetContinuousStates")?;
        }
        if residual >= 1e-9 {
            return Err(format!("the trim did not converge (largest derivative {residual:.3e})"));
        }
        reevaluate(&me)?;
    }
    let x_vrs: Vec<Vr> = l.states.iter().map(|s| s.1).collect();
    let u_vrs: Vec<Vr> = l.inputs.iter().map(|s| s.1).collect();
    let y_vrs: Vec<Vr> = l.outputs.iter().map(|s| s.1).collect();
    let a = me.jacobian(&der_vrs, &x_vrs)?;
    let b = me.jacobian(&der_vrs, &u_vrs)?;
    let c = me.jacobian(&y_vrs, &x_vrs)?;
    let d = me.jacobian(&y_vrs, &u_vrs)?;
    let u_now = me.get(&u_vrs)?;
    let design = plant_design(&archive, &me, &l, &a, &b)?;
    Ok(Linearization { layout: l, x, u: u_now, residual, a, b, c, d, design })
}

/// Event Mode, the event iteration, back to Continuous-Time Mode.
fn reevaluate(me: &Me) -> Result<(), String> {
    me.call(me.enter_event, "fmi2EnterEventMode")?;
    event_iteration(me)?;
    me.call(me.enter_continuous, "fmi2EnterContinuousTimeMode")
}

/// The event iteration after initialisation (FMI 2.0 section 3.2.2), at most 100 rounds.
fn event_iteration(me: &Me) -> Result<(), String> {
    for _ in 0..100 {
        let mut info = Fmi2EventInfo::default();
        // SAFETY: a live instance and a writable struct.
        ok(unsafe { (me.new_discrete)(me.c, &mut info) }, "fmi2NewDiscreteStates")?;
        if info.new_discrete_states_needed == 0 {
            return Ok(());
        }
    }
    Err("the event iteration did not end in 100 rounds".into())
}

/// For AeroPendulum: the design model (Kt, J, B, K, Rm, Lm) whose linear model has these A
/// and B. Only ratios to J are identifiable, so J is the plant's own.
fn plant_design(
    archive: &Archive,
    me: &Me,
    l: &Layout,
    a: &[Vec<f64>],
    b: &[Vec<f64>],
) -> Result<Option<Vec<(&'static str, f64)>>, String> {
    let names: Vec<&str> = l.states.iter().map(|s| s.0.as_str()).collect();
    if names != ["theta", "thetadot", "I"] || l.inputs.first().map(|i| i.0.as_str()) != Some("u") {
        return Ok(None);
    }
    let Some(j_vr) = archive.vr("J") else { return Ok(None) };
    let j = me.get(&[j_vr])?[0];
    let lm = 1.0 / b[2][0];
    Ok(Some(vec![
        ("Kt", a[1][2] * j),
        ("J", j),
        ("B", -a[1][1] * j),
        ("K", -a[1][0] * j),
        ("Rm", -a[2][2] * lm),
        ("Lm", lm),
    ]))
}

/// Where the JSON goes by default.
pub fn default_out() -> PathBuf {
    PathBuf::from("out").join("linearize.json")
}
