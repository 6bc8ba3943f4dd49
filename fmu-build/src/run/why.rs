//! The report's explanations, as claims (../shared/CLAIMS.md): each sentence is written only
//! when its predicate holds on this run's own record (the parameters the FMUs reported, the
//! metrics, the rows of the CSVs), and quotes the numbers it rests on. Nothing here is chosen
//! by a setting's name: "the modulator held the integral back" is a statement about m and eps
//! in the CSV, a friction is named because the plant reported it.

use vtol_fmi::scenario::{Event, Scenario, ScenarioId, ScenarioSignals};

use super::config::{label, RunConfig};
use super::presets::{Controller, RviForm};
use super::readback::{model_with, Params};
use super::signals::{self, Summary};
use super::RunResult;
use crate::claims::{g4, Claim};

/// Table 1's torque constant, N m/A.
const KT_TABLE1: f64 = vtol_fmi::arm::MotorArm::TABLE1.kt;
/// Standard gravity, as the plant's added mass uses it.
const GRAVITY: f64 = 9.81;
/// Two times within this share of each other are a tie.
const TIE: f64 = 0.05;
/// The calibrated torque constant (SPEC.md section 2).
const KT_CALIBRATED: f64 = super::presets::KT_CALIBRATED;

/// `s` with its first letter upper case.
fn capitalise(s: &str) -> String {
    let mut c = s.chars();
    c.next().map_or_else(String::new, |f| f.to_uppercase().chain(c).collect())
}

fn f2(x: f64) -> String {
    format!("{x:.2}")
}

/// One run's record and the summary of its rows.
struct Run<'a> {
    result: &'a RunResult,
    rows: Summary,
}

impl Run<'_> {
    fn params(&self) -> Option<&super::readback::ReadBack> {
        self.result.read_back.as_ref()
    }

    /// eps at the first row at or after `t`, rad s.
    fn eps_at(&self, t: f64) -> Option<f64> {
        signals::value_at(self.result.csv.as_deref()?, "eps", t).ok().flatten()
    }
}

/// A scenario with the parameters its signal source reported.
fn scenario_of(signals: &Params) -> Scenario {
    model_with::<ScenarioSignals>(&signals.values::<ScenarioSignals>()).scenario
}

/// A scenario in words, from the parameters its signal source reported.
pub fn describe(id: ScenarioId, signals: &Params) -> String {
    let s = scenario_of(signals);
    let signed = |x: f64| if x >= 0.0 { format!("+{}", g4(x)) } else { g4(x) };
    let step = format!("{} deg step", signed(s.step.to_degrees()));
    match id {
        ScenarioId::A => step,
        ScenarioId::B => format!("{step} with {} kg added at {} m", g4(s.m_p), g4(s.l_p)),
        ScenarioId::C => format!("{step} with held white noise on e"),
        ScenarioId::D => format!(
            "{step}, {} V at {} s and {} V at {} s for {} s",
            signed(s.pulse),
            g4(s.t_pulses[0]),
            signed(-s.pulse),
            g4(s.t_pulses[1]),
            g4(s.pulse_width)
        ),
        ScenarioId::E => format!("{step}, payload torque from {} s", g4(s.t_payload)),
        ScenarioId::F => format!("{step}, then {} deg more at {} s", signed(s.step2.to_degrees()), g4(s.t_step2)),
    }
}

/// The events of `events` that the run of `duration` seconds did not reach, in words.
pub fn missed_events(id: ScenarioId, events: &[Event], duration: f64) -> Vec<(String, f64)> {
    let mut k = 0;
    events
        .iter()
        .filter_map(|e| {
            let what = match e {
                Event::Step { t, .. } if *t > 0.0 => Some(format!("{}'s second step", id.letter())),
                Event::Disturbance { .. } if id == ScenarioId::D => {
                    k += 1;
                    Some(format!("{}'s {} pulse", id.letter(), if k == 1 { "first" } else { "second" }))
                }
                Event::Disturbance { .. } => Some(format!("{}'s payload", id.letter())),
                Event::Step { .. } => None,
            }?;
            (e.time() >= duration).then_some((what, e.time()))
        })
        .collect()
}

/// The claims of the report's "Why rows differ" section, in order.
pub fn claims(config: &RunConfig, results: &[RunResult]) -> Result<Vec<Claim>, String> {
    let mut runs = Vec::new();
    for r in results {
        let rows = match &r.csv {
            Some(p) => signals::summarise(p)?,
            None => continue,
        };
        runs.push(Run { result: r, rows });
    }
    let mut out = Vec::new();
    plant(config, &runs, &mut out);
    for r in &runs {
        models_beside_the_rig(r, &mut out);
    }
    for r in &runs {
        if let Some(v) = &r.result.link {
            let who = format!("{}/{}", r.result.scenario.letter(), r.result.controller.name());
            let verdict = if v.degraded() {
                format!("degraded ({}); the run's cells are marked *", v.exceeded.join(", "))
            } else {
                "good: no threshold exceeded".into()
            };
            out.push(
                Claim::new(format!("link:{who}"), format!("The rig link in {who} was {verdict}: {}.", v.words()))
                    .with("lost_telemetry", v.figures.lost_telemetry)
                    .with("crc_errors", v.figures.crc_errors)
                    .with("rig_rx_errors", v.figures.rig_rx_errors)
                    .with("stale_steps", v.figures.stale_steps)
                    .with("late_steps", v.figures.late_steps)
                    .with("rtt_p99", v.figures.rtt_p99),
            );
        }
    }
    out.extend(config.master.what_it_adds().map(|w| {
        let instead = if !config.rig && config.plant_model == super::presets::PlantModel::RigLike {
            ""
        } else {
            " The default Gauss-Seidel master has none."
        };
        Claim::new("master", format!("{w}{instead}"))
    }));
    actuator(config, &runs, &mut out);
    // One sentence for the laws whose gains came about the same way.
    let mut groups: Vec<Vec<Controller>> = Vec::new();
    for c in config.controllers() {
        match groups.iter_mut().find(|g| same_gains(config, g[0], c)) {
            Some(g) => g.push(c),
            None => groups.push(vec![c]),
        }
    }
    for g in &groups {
        out.extend(gains(config, g));
    }
    grading(config, &mut out);
    if let Some(t) = &config.tuned {
        out.push(tuned(config, t));
    }
    modulator(config, &runs, &mut out);
    comparisons(config, &runs, &mut out);
    scenario_notes(config, &runs, &mut out);
    Ok(out)
}

/// A rig run against the two models stepped beside it: which one it is closer to, and where
/// its tracking (E_ss) is the model's (within 10 %).
fn models_beside_the_rig(r: &Run, out: &mut Vec<Claim>) {
    let (Some(lin), Some(rl)) = (r.result.vs_model.filter(|v| v.n > 0), r.result.vs_rig_like.filter(|v| v.n > 0))
    else {
        return;
    };
    let who = format!("{}/{}", r.result.scenario.letter(), r.result.controller.name());
    let (a, b) = (lin.rms().to_degrees(), rl.rms().to_degrees());
    let text = if ((a - b) / a.max(b)).abs() <= 0.1 {
        format!(
            "On the rig, {who} is as close to the rig-like model as to the linear one (RMS |theta_rig - theta_model| \
             {} deg and {} deg, within 10 %).",
            f2(b),
            f2(a)
        )
    } else {
        let (near, nv, far, fv) = if b < a { ("rig-like", b, "linear", a) } else { ("linear", a, "rig-like", b) };
        format!(
            "On the rig, {who} is closer to the {near} model (RMS |theta_rig - theta_model| {} deg) than to the {far} \
             one ({} deg).",
            f2(nv),
            f2(fv)
        )
    };
    out.push(Claim::new(format!("model_fit:{who}"), text).with("rms_linear_deg", a).with("rms_rig_like_deg", b));
    let [rig, ess_lin, ess_rl] = r.rows.ess;
    for (model, ess) in [("linear", ess_lin), ("rig-like", ess_rl)] {
        if ess.is_finite() && (ess - rig).abs() <= 0.1 * rig.abs() {
            out.push(
                Claim::new(
                    format!("same_on_model:{who}:{model}"),
                    format!(
                        "{who} tracks on the rig as on the {model} model: E_ss {} deg on the rig, {} deg on the model \
                         (within 10 %), so the model shows the same result.",
                        f2(rig),
                        f2(ess)
                    ),
                )
                .with("ess_rig_deg", rig)
                .with("ess_model_deg", ess),
            );
        }
    }
}

/// The plant as it reported its parameters, and how the controller reads it.
fn plant(config: &RunConfig, runs: &[Run], out: &mut Vec<Claim>) {
    let Some(rb) = runs.iter().find_map(Run::params) else { return };
    if config.rig {
        out.push(Claim::new(
            "rig",
            format!(
                "The plant is the rig through {}: the measured columns are measurements of that hardware (or of the \
                 emulator or the firmware in simavr standing in for it), as the article's are of its rig, not of the \
                 same rig: its friction, motors, encoder and timing are its own.",
                config.plant_fmu
            ),
        ));
    } else {
        let p = &rb.plant;
        let num = |n: &str| p.num(n).unwrap_or(0.0);
        let sin = p.item("gravity") == Some("sin");
        let (tc, ts, vdb) = (num("tau_c"), num("tau_s"), num("v_db"));
        let parts = [
            if sin { "sin gravity (K sin theta)".to_string() } else { "linear gravity (K theta, Eq. 10)".to_string() },
            if tc > 0.0 { format!("Coulomb friction tau_c = {} N m", g4(tc)) } else { "no Coulomb friction".into() },
            if ts > 0.0 { format!("Karnopp stiction tau_s = {} N m", g4(ts)) } else { "no stiction".into() },
            if vdb > 0.0 { format!("a motor dead zone v_db = {} V", g4(vdb)) } else { "no dead zone".into() },
        ];
        out.push(
            Claim::new(
                "plant",
                format!(
                    "The plant is the model in {} with the parameters it reported: {}; the article's numbers are \
                     hardware measurements.",
                    config.plant_fmu,
                    parts.join(", ")
                ),
            )
            .with("gravity_sin", f64::from(u8::from(sin)))
            .with("tau_c", tc)
            .with("tau_s", ts)
            .with("v_db", vdb),
        );
    }
    let c = &rb.controller;
    let cpr = c.num("encoder_cpr").unwrap_or(0.0);
    let tau = c.num("tau").unwrap_or(0.0);
    let delay = c.num("sensor_delay").unwrap_or(0.0);
    let encoder = if cpr > 0.0 {
        format!("theta through a {}-count-per-revolution encoder", g4(cpr))
    } else {
        "theta as the plant gives it (no encoder quantisation)".into()
    };
    let rates = match c.item("derivative_source") {
        Some("dirty") => {
            format!("thetadot and thetaddot by a dirty derivative of theta (tau = {} s, applied twice)", g4(tau))
        }
        Some("backward") => "thetadot and thetaddot by backward differences of theta".into(),
        _ => "thetadot and thetaddot from the plant's outputs".into(),
    };
    let delayed =
        if delay > 0.0 { format!("with {} samples of sensor delay", g4(delay)) } else { "with no sensor delay".into() };
    out.push(
        Claim::new("sensor", format!("The controller reads {encoder}, {rates}, {delayed}."))
            .with("encoder_cpr", cpr)
            .with("tau", tau)
            .with("sensor_delay", delay),
    );
}

/// What holding a run's largest reference takes on its plant.
struct Hold {
    /// The holding voltage, V.
    u: f64,
    /// The reference, rad.
    r: f64,
    /// The plant's torque constant, N m/A.
    kt: f64,
    /// The controller's saturation, V.
    u_max: f64,
}

fn hold(run: &Run) -> Option<Hold> {
    let rb = run.params()?;
    let p = &rb.plant;
    let r = run.rows.max_abs_ref;
    let stiff = p.num("K")? + p.num("m_p").unwrap_or(0.0) * GRAVITY * p.num("l_p").unwrap_or(0.0);
    let g = if p.item("gravity") == Some("sin") { r.sin() } else { r };
    let kt = p.num("Kt")?;
    Some(Hold { u: stiff * g * p.num("Rm")? / kt, r, kt, u_max: rb.controller.num("u_max")? })
}

/// What holding the reference takes, and the calibrated preset's factor (model plants).
fn actuator(config: &RunConfig, runs: &[Run], out: &mut Vec<Claim>) {
    if config.rig {
        return;
    }
    // The hardest hold of the run: the largest holding voltage over its runs (the first of
    // equal ones: the earliest scenario).
    let mut best: Option<(&Run, Hold)> = None;
    for run in runs {
        if let Some(h) = hold(run) {
            if best.as_ref().is_none_or(|b| h.u > b.1.u) {
                best = Some((run, h));
            }
        }
    }
    let Some((run, Hold { u: u_hold, r, kt, u_max })) = best else { return };
    let ratio = kt / KT_TABLE1;
    let feasible = u_hold <= u_max;
    out.push(
        Claim::new(
            "actuator",
            format!(
                "In {}, holding {} deg takes u = {} V on this plant (Kt = {} N m/A, {}x Table 1's 0.029), {} the \
                 controller's limit u_max = {} V{}.",
                run.result.scenario.letter(),
                g4(r.to_degrees()),
                g4(u_hold),
                g4(kt),
                g4(ratio),
                if feasible { "within" } else { "more than" },
                g4(u_max),
                if feasible { "" } else { ": the arm cannot reach it" }
            ),
        )
        .with("theta_ref_deg", r.to_degrees())
        .with("u_hold", u_hold)
        .with("Kt", kt)
        .with("ratio", ratio)
        .with("u_max", u_max),
    );
    if (kt - KT_CALIBRATED).abs() <= 1e-12 {
        let a = vtol_fmi::arm::MotorArm::TABLE1;
        let table1 = 60f64.to_radians() * a.k * a.rm / a.kt;
        out.push(
            Claim::new(
                "calibrated",
                format!(
                    "Kt = {} N m/A is the calibrated preset's 7.14 x Table 1's 0.029, a factor fitted to one number \
                     (the LQI's U_ms of 21.41 V^2 in test A): Table 1 as printed needs {} V to hold 60 deg, more \
                     than 12 V (SPEC.md section 2).",
                    g4(kt),
                    g4(table1)
                ),
            )
            .with("table1_hold", table1),
        );
    }
}

/// Whether two laws reported the same gains from the same source and design.
fn same_gains(config: &RunConfig, a: Controller, b: Controller) -> bool {
    let (Some(x), Some(y)) = (config.run_of(a), config.run_of(b)) else { return false };
    let keys = ["gain_source", "k_th", "k_thd", "k_thdd", "k_eps", "q_th", "q_thd", "q_thdd", "q_eps", "R", "Kt"];
    x.gains == y.gains && keys.iter().all(|k| x.read_back.controller.0.get(k) == y.read_back.controller.0.get(k))
}

/// Where a group of controllers' gains came from (the same for each), from what they reported.
fn gains(config: &RunConfig, group: &[Controller]) -> Option<Claim> {
    let c = *group.first()?;
    let run = config.run_of(c)?;
    let who = group.iter().map(|c| format!("the {}'s", label(*c))).collect::<Vec<_>>().join(" and ");
    let who = capitalise(&who);
    let p = &run.read_back.controller;
    let g = run.gains?;
    let k = g.k;
    let ks = k.map(g4).join(", ");
    let id = format!("gains:{}", group.iter().map(|c| c.name()).collect::<Vec<_>>().join(","));
    let claim = match p.item("gain_source")? {
        "explicit" => {
            let published = vtol_fmi::controller::params::K_PUBLISHED;
            let divisor = published[0] / k[0];
            let same = published.iter().zip(k).all(|(p, k)| ((p / divisor) - k).abs() <= 1e-9 * k.abs().max(1e-12));
            if same {
                let plant = &run.read_back.plant;
                let t1 = vtol_fmi::arm::MotorArm::TABLE1;
                let table1_but_kt = !config.rig
                    && [("J", t1.j), ("B", t1.b), ("K", t1.k), ("Rm", t1.rm), ("Lm", t1.lm)]
                        .iter()
                        .all(|(n, v)| plant.num(n) == Some(*v))
                    && plant.num("Kt").is_some_and(|kt| (kt - KT_TABLE1 * divisor).abs() <= 1e-9 * kt)
                    && plant.item("gravity") == Some("linear")
                    && ["tau_c", "tau_s", "v_db"].iter().all(|n| plant.num(n) == Some(0.0));
                Claim::new(
                    id,
                    format!(
                        "{who} gains are the published [9.57, 3.26, 1.08, -11.24], sign-corrected (SPEC.md section 1) \
                         and divided by {}{}; the published gains do not follow from the published Q and R (the \
                         Riccati equation forces |k_eps| = 6.67, 11.24 is printed).",
                        g4(divisor),
                        if table1_but_kt {
                            format!(
                                ", as the plant's Kt is {}x Table 1's: theta(t) is that of Table 1 with the published gains",
                                g4(divisor)
                            )
                        } else {
                            String::new()
                        }
                    ),
                )
                .with("divisor", divisor)
            } else {
                Claim::new(id, format!("{who} gains are explicit and not the published ones: k = [{ks}]."))
            }
        }
        _ => {
            let q = ["q_th", "q_thd", "q_thdd", "q_eps"].map(|n| g4(p.num(n).unwrap_or(f64::NAN))).join(", ");
            Claim::new(
                id,
                format!(
                    "{who} gains are designed by the Riccati equation from Q = diag({q}) and R = {} on the design \
                     model Kt = {} N m/A: k = [{ks}] (residual {:.1e}).",
                    g4(p.num("R").unwrap_or(f64::NAN)),
                    g4(p.num("Kt").unwrap_or(f64::NAN)),
                    g.residual
                ),
            )
        }
    };
    Some(claim.with("k_th", k[0]).with("k_thd", k[1]).with("k_thdd", k[2]).with("k_eps", k[3]))
}

/// Whether the metrics are graded against the article, and why not.
fn grading(config: &RunConfig, out: &mut Vec<Claim>) {
    let why = config.not_the_article();
    out.push(if why.is_empty() {
        Claim::new(
            "graded",
            "The metrics are graded against Table 2: the runs are the article's 60 s, on its plant model with its \
             (sign-corrected, calibrated) gains.",
        )
    } else {
        Claim::new(
            "not_graded",
            format!(
                "The metrics are shown beside Table 2 but not graded against it (no \"within 25 %\", no \"reproduces\"): \
                 {}.",
                why.join("; ")
            ),
        )
    });
}

/// What a tuned run compares.
fn tuned(config: &RunConfig, t: &super::config::TunedFrom) -> Claim {
    let on = &t.tuned_on;
    let text = |k: &str| on[k].as_str().unwrap_or("?").to_string();
    let lqi = if t.lqi_tuned {
        "the LQI's Q and R come from the same file, tuned by the same search".to_string()
    } else {
        format!(
            "the LQI keeps the {} preset's gains, not tuned: the table compares a tuned LQ-RVI with an untuned LQI",
            config.preset.name()
        )
    };
    Claim::new(
        "tuned",
        format!(
            "The LQ-RVI's {} come from {}, searched by `fmu-build {}` on the {} plant with the {} reading ({}); {lqi}.",
            t.searched.join(", "),
            t.path,
            t.by,
            text("plant_model"),
            text("reading"),
            text("trial")
        ),
    )
}

/// What the modulator and the braking term did, from m and brk in the LQ-RVI's rows.
fn modulator(config: &RunConfig, runs: &[Run], out: &mut Vec<Claim>) {
    let rvi: Vec<&Run> = runs.iter().filter(|r| r.result.controller == Controller::LqRvi && r.rows.rows > 0).collect();
    let Some(first) = rvi.first() else { return };
    let reading = config.reading();
    if let Some(reading) = reading {
        let others: Vec<String> =
            RviForm::ALL.iter().filter(|f| **f != reading).map(|f| format!("`--rvi-form {}`", f.name())).collect();
        let c = first.params().map(|p| p.controller.clone()).unwrap_or_default();
        let (thd, thdd) = (c.num("thd_max").unwrap_or(f64::NAN), c.num("thdd_max").unwrap_or(f64::NAN));
        let defaults = thd == 1.0 && thdd == 10.0;
        out.push(
            Claim::new(
                "reading",
                format!(
                    "Eq. 37 is ambiguous: the LQ-RVI ran the {} reading ({}), as LqRviController.fmu reports rvi_form; \
                     the others are {}. thd_max = {} rad/s and thdd_max = {} rad/s^2 are not in the article{}.",
                    reading.name(),
                    reading_words(reading),
                    others.join(" and "),
                    g4(thd),
                    g4(thdd),
                    if defaults { " (SPEC.md's defaults)" } else { "" }
                ),
            )
            .with("thd_max", thd)
            .with("thdd_max", thdd),
        );
        if !config.rig && first.params().and_then(|p| p.plant.num("tau_s")) == Some(0.0) {
            out.push(Claim::new(
                "stiction",
                "The article says its modulator was tuned on the rig largely against stiction (Section 3); this \
                 plant has none (tau_s = 0).",
            ));
        }
    }
    let min_m = rvi.iter().map(|r| r.rows.min_m).fold(f64::INFINITY, f64::min);
    let max_brk = rvi.iter().map(|r| r.rows.max_abs_brk).fold(0.0f64, f64::max);
    if let Some(rise) = first.rows.rise.filter(|r| r.min_m < 0.99) {
        let id = first.result.scenario;
        let window = if rise.reached {
            format!("t = 0 to {} s, until theta came within 10 % of the step", f2(rise.t))
        } else {
            format!("the whole run, {} s: theta never came within 10 % of the step", f2(rise.t))
        };
        let phrase = match reading {
            Some(RviForm::Recursive) => format!(
                "; the recursive reading multiplies the whole integral by m at every sample, and the product of m \
                 over the rise is {}",
                g4(rise.product_m)
            ),
            Some(RviForm::OutputModulation) => {
                "; the output-modulation reading scales the integral that enters u by m".into()
            }
            Some(RviForm::Increment) => {
                format!(": each increment of the integral was scaled by {:.3} on average", rise.mean_m)
            }
            None => String::new(),
        };
        let eps_rvi = rise.eps.to_degrees();
        let lqi = runs.iter().find(|r| r.result.scenario == id && r.result.controller == Controller::Lqi);
        let eps_lqi = lqi.and_then(|r| r.eps_at(rise.t)).map(f64::to_degrees);
        let eps = eps_lqi.map_or(String::new(), |l| {
            format!("; at t = {} s its integral eps was {} deg s, the LQI's {} deg s", f2(rise.t), g4(eps_rvi), g4(l))
        });
        let mut c = Claim::new(
            "modulator_rise",
            format!(
                "In {}, LQ-RVI's modulator m was below 0.99 on {:.1} % of the samples of the rise (lowest {}, mean \
                 {:.3}; {window}){phrase}{eps}.",
                id.letter(),
                100.0 * rise.below,
                f2(rise.min_m),
                rise.mean_m
            ),
        )
        .with("below_pct", 100.0 * rise.below)
        .with("product_m", rise.product_m)
        .with("mean_m", rise.mean_m)
        .with("min_m", rise.min_m)
        .with("t_rise", rise.t)
        .with("eps_lqrvi_deg", eps_rvi);
        if let Some(l) = eps_lqi {
            c = c.with("eps_lqi_deg", l);
        }
        out.push(c);
        creep(config, runs, first, eps_rvi, eps_lqi, out);
    }
    if min_m == 1.0 {
        out.push(Claim::new(
            "modulator_idle",
            "LQ-RVI's modulator never acted: m was exactly 1 on every sample of every LQ-RVI run.",
        ));
    }
    if max_brk == 0.0 {
        out.push(Claim::new("braking_idle", "LQ-RVI's braking term brk was 0 on every sample of every LQ-RVI run."));
    } else {
        out.push(
            Claim::new(
                "braking",
                format!("LQ-RVI's braking term acted: |brk| reached {} deg/s^2.", g4(max_brk.to_degrees())),
            )
            .with("max_brk_deg", max_brk.to_degrees()),
        );
    }
    if min_m == 1.0 && max_brk == 0.0 {
        let tuned = if config.tuned.is_some() { " (an LQI with retuned Q and R)" } else { "" };
        out.push(Claim::new(
            "as_lqi",
            format!(
                "With m at 1 and brk at 0 throughout, this LQ-RVI ran as an LQI with its own gains{tuned}: its rows \
                 compare two LQIs."
            ),
        ));
    }
}

/// Why a modulated LQ-RVI settles later, where the numbers say so: the integral carries
/// most of the holding voltage, and the modulator kept it below the LQI's during the rise.
fn creep(config: &RunConfig, runs: &[Run], first: &Run, eps_rvi: f64, eps_lqi: Option<f64>, out: &mut Vec<Claim>) {
    let id = first.result.scenario;
    // Only where Table 2 reports a settling time (D and E report recovery instead).
    if !matches!(id, ScenarioId::A | ScenarioId::B | ScenarioId::C | ScenarioId::F) {
        return;
    }
    let Some(lqi) = runs.iter().find(|r| r.result.scenario == id && r.result.controller == Controller::Lqi) else {
        return;
    };
    let (later, _) = settle_order(lqi.result.metrics.t_s, first.result.metrics.t_s);
    let behind = eps_lqi.is_some_and(|l| eps_rvi.abs() < l.abs());
    let (Some(rb), Some(g)) = (first.params(), first.result.gains) else { return };
    if config.rig || later != Some(true) || !behind {
        return;
    }
    let p = &rb.plant;
    let (Some(k), Some(rm), Some(kt)) = (p.num("K"), p.num("Rm"), p.num("Kt")) else { return };
    let r = first.rows.last_ref;
    let stiff = k + p.num("m_p").unwrap_or(0.0) * GRAVITY * p.num("l_p").unwrap_or(0.0);
    let u_hold = stiff * if p.item("gravity") == Some("sin") { r.sin() } else { r } * rm / kt;
    let fb = g.k[0] * r;
    let need = u_hold + fb;
    out.push(
        Claim::new(
            "creep",
            format!(
                "The integral carries the holding voltage: at rest at {} deg the LQ-RVI's integral must supply {} V \
                 ({} V to hold the arm plus the {} V its state feedback k_th theta takes away), so a modulator that \
                 held it below the LQI's during the rise of {} delays the settling (t_s {} vs {} s).",
                g4(r.to_degrees()),
                g4(need),
                g4(u_hold),
                g4(fb),
                id.letter(),
                opt(first.result.metrics.t_s),
                opt(lqi.result.metrics.t_s)
            ),
        )
        .with("need", need)
        .with("u_hold", u_hold)
        .with("feedback", fb),
    );
}

/// (LQ-RVI later than LQI beyond the tie?, the words): Some(true) later, Some(false) sooner
/// or alike, None when one of them does not settle.
fn settle_order(lqi: Option<f64>, rvi: Option<f64>) -> (Option<bool>, String) {
    match (lqi, rvi) {
        (Some(a), Some(b)) => {
            let d = (b - a) / a;
            if d.abs() <= TIE {
                (Some(false), "settle alike".into())
            } else if d > 0.0 {
                (Some(true), "LQ-RVI settles later than LQI".into())
            } else {
                (Some(false), "LQ-RVI settles sooner than LQI".into())
            }
        }
        (Some(_), None) => (Some(true), "LQ-RVI does not settle within the run, LQI does".into()),
        (None, Some(_)) => (Some(false), "LQI does not settle within the run, LQ-RVI does".into()),
        (None, None) => (None, "neither LQ-RVI nor LQI settles within the run".into()),
    }
}

fn opt(x: Option<f64>) -> String {
    x.map_or("not settled".into(), f2)
}

/// Settling and disturbance rejection, LQ-RVI against LQI, per scenario both ran.
fn comparisons(config: &RunConfig, runs: &[Run], out: &mut Vec<Claim>) {
    for id in ScenarioId::ALL {
        let find = |c| runs.iter().find(|r| r.result.scenario == *id && r.result.controller == c);
        let (Some(lqi), Some(rvi)) = (find(Controller::Lqi), find(Controller::LqRvi)) else { continue };
        // A scenario cut before its events has no such comparison (its "short" claim says so).
        if !missed_events(*id, &lqi.result.events, config.duration).is_empty() {
            continue;
        }
        let (a, b) = (&lqi.result.metrics, &rvi.result.metrics);
        match id {
            ScenarioId::D | ScenarioId::E => {
                let (Some(x), Some(y)) = (a.m_p, b.m_p) else { continue };
                let what = if *id == ScenarioId::D { "D's pulses" } else { "E's payload" };
                let d = (y - x) / x;
                let text = if d.abs() <= TIE {
                    format!(
                        "After {what}, LQ-RVI's and LQI's peak deviations are alike (M_p {} vs {} deg, within 5 %).",
                        f2(y),
                        f2(x)
                    )
                } else {
                    format!(
                        "After {what}, LQ-RVI's peak deviation is {} than LQI's (M_p {} vs {} deg).",
                        if d > 0.0 { "larger" } else { "smaller" },
                        f2(y),
                        f2(x)
                    )
                };
                out.push(
                    Claim::new(format!("disturbance:{}", id.letter()), text).with("m_p_lqi", x).with("m_p_lqrvi", y),
                );
            }
            _ => {
                let (_, words) = settle_order(a.t_s, b.t_s);
                let os = format!("; overshoot OS {} vs {} deg", opt(b.os), opt(a.os));
                let text = match (a.t_s, b.t_s) {
                    (Some(x), Some(y)) if ((y - x) / x).abs() <= TIE => {
                        format!(
                            "In {}, LQ-RVI and LQI settle alike (t_s {} vs {} s, within 5 %){os}.",
                            id.letter(),
                            f2(y),
                            f2(x)
                        )
                    }
                    (Some(x), Some(y)) => format!("In {}, {words} (t_s {} vs {} s){os}.", id.letter(), f2(y), f2(x)),
                    (None, None) => format!("In {}, {words}{os}.", id.letter()),
                    (Some(x), None) => format!("In {}, {words} (LQI's t_s {} s){os}.", id.letter(), f2(x)),
                    (None, Some(y)) => format!("In {}, {words} (LQ-RVI's t_s {} s){os}.", id.letter(), f2(y)),
                };
                let mut c = Claim::new(format!("settle:{}", id.letter()), text);
                for (n, v) in [("t_s_lqi", a.t_s), ("t_s_lqrvi", b.t_s), ("os_lqi", a.os), ("os_lqrvi", b.os)] {
                    if let Some(v) = v {
                        c = c.with(n, v);
                    }
                }
                out.push(c);
            }
        }
    }
}

/// What the scenarios that ran add, from the parameters their FMUs reported.
fn scenario_notes(config: &RunConfig, runs: &[Run], out: &mut Vec<Claim>) {
    let mut done: Vec<ScenarioId> = Vec::new();
    for run in runs {
        let id = run.result.scenario;
        let Some(rb) = run.params() else { continue };
        if done.contains(&id) {
            continue;
        }
        done.push(id);
        let missed = missed_events(id, &run.result.events, config.duration);
        if !missed.is_empty() {
            let what: Vec<String> = missed.iter().map(|(w, t)| format!("{w} at {} s", g4(*t))).collect();
            let metrics = match id {
                ScenarioId::F => "its OS and t_s (the larger of the two steps)",
                _ => "its M_p and t_rec",
            };
            out.push(
                Claim::new(
                    format!("short:{}", id.letter()),
                    format!(
                        "In {}, {} {} after the run's end at {} s: {metrics} are \"-\", not defined by this run.",
                        id.letter(),
                        what.join(" and "),
                        if what.len() == 1 { "is" } else { "are" },
                        g4(config.duration)
                    ),
                )
                .with("first_missed", missed[0].1),
            );
        }
        match id {
            ScenarioId::B if !config.rig => {
                let (m, l) = (rb.plant.num("m_p").unwrap_or(0.0), rb.plant.num("l_p").unwrap_or(0.0));
                out.push(
                    Claim::new(
                        "mass:B",
                        format!(
                            "In B the plant reports an added mass m_p = {} kg at l_p = {} m; the article does not \
                             give the lever arm.",
                            g4(m),
                            g4(l)
                        ),
                    )
                    .with("m_p", m)
                    .with("l_p", l),
                );
            }
            ScenarioId::E if missed.is_empty() => {
                let s = scenario_of(&rb.signals);
                let tau = s.m_p * GRAVITY * s.l_p * s.step.sin();
                out.push(
                    Claim::new(
                        "payload:E",
                        format!(
                            "In E the payload is a torque -m_p g l_p sin(theta_ref) (m_p = {} kg, l_p = {} m: {} N m at \
                             {} deg) from t = {} s, the static moment at the operating point.",
                            g4(s.m_p),
                            g4(s.l_p),
                            g4(-tau),
                            g4(s.step.to_degrees()),
                            g4(s.t_payload)
                        ),
                    )
                    .with("tau_d", -tau),
                );
            }
            ScenarioId::C => {
                let std = run.rows.noise_std;
                out.push(
                    Claim::new(
                        "noise:C",
                        format!(
                            "In C the noise on e is one held Gaussian sequence (golden/noise_C.csv; over this run its \
                             std is {} deg), not the rig's noise.",
                            g4(std.to_degrees())
                        ),
                    )
                    .with("std_deg", std.to_degrees()),
                );
            }
            _ => {}
        }
    }
}

/// A reading of Eq. 37 in words.
pub fn reading_words(r: RviForm) -> &'static str {
    match r {
        RviForm::Recursive => "Eq. 37 as printed: the running integral is multiplied by m every sample",
        RviForm::OutputModulation => "the integral accumulates unmodulated and m scales what enters u",
        RviForm::Increment => "m scales each increment of the integral",
    }
}
