//! The rig loop on the emulator at 500 Hz: LqRviController (LQI, calibrated preset) and
//! RigAdapter in closed loop through the same master, paced in real time by the adapter,
//! holding the reference at +60 deg. Per step it records the adapter's last command round
//! trip (CMD seq to the telemetry that acknowledges it) and the age of the sample used.

use std::path::Path;
use std::time::{Duration, Instant};

use rig_adapter::emulator::{spawn, EmulatorConfig};

use crate::master::Archive;
use crate::run::presets::{controller_params, Controller, Preset, RviForm};

/// What the rig loop measured.
pub struct RigFigures {
    /// Steps run.
    pub steps: u64,
    /// Telemetry period, us.
    pub telemetry_period_us: u32,
    /// Round trip percentiles p50, p99 and the max, us.
    pub rtt_us: [f64; 3],
    /// Sample age p50, p99, max, us.
    pub age_us: [f64; 3],
    /// Steps that ended more than 1 ms past their deadline (the adapter's `late_steps`).
    pub late_steps: i64,
    /// How late each step ended against t0 + (k + 1) h, p50, p99, max, us (the master's view).
    pub lateness_us: [f64; 3],
    /// Wall time of the run, s.
    pub wall_s: f64,
}

/// p50, p99 and max of seconds, in us (NaN for none).
pub(super) fn percentiles(mut v: Vec<f64>) -> [f64; 3] {
    if v.is_empty() {
        return [f64::NAN; 3];
    }
    v.sort_by(f64::total_cmp);
    let at = |q: f64| v[((v.len() - 1) as f64 * q).round() as usize] * 1e6;
    [at(0.5), at(0.99), at(1.0)]
}

/// Runs `steps` steps of 2 ms against a fresh emulator with the given telemetry period.
pub fn rig_loop(dist: &Path, steps: u64, telemetry_period_us: u32) -> Result<RigFigures, String> {
    // The controller first: the adapter's real-time clock starts at its initialisation.
    let ca = Archive::open(&dist.join("LqRviController.fmu"))?;
    let ctl = ca.instantiate("controller")?;
    ctl.initialize(0.0, None, &controller_params(Preset::Calibrated, Controller::Lqi, RviForm::Recursive))?;
    let emu = spawn(EmulatorConfig::default())?;
    let ra = Archive::open(&dist.join("RigAdapter.fmu"))?;
    let rig = ra.instantiate("rig")?;
    // A late step is counted, not fatal, so that one run gives the whole distribution: this
    // VM pauses for tens of ms now and then, past RIG.md's default 20 ms max_lateness and
    // near its 100 ms watchdog.
    let params = [
        ("telemetry_period_us", f64::from(telemetry_period_us)),
        ("max_lateness", 1.0),
        ("comm_timeout", 1.0),
        ("rig_watchdog_ms", 1000.0),
    ];
    rig.enter(0.0, None, &params, &[("port", &emu.path)])?;
    rig.exit_initialization()?;
    let rig_out: Vec<u32> =
        ["theta", "thetadot", "thetaddot", "rtt", "sample_age"].iter().map(|n| rig.vr(n)).collect::<Result<_, _>>()?;
    let ctl_in: Vec<u32> =
        ["theta_ref", "theta", "thetadot", "thetaddot"].iter().map(|n| ctl.vr(n)).collect::<Result<_, _>>()?;
    let (ctl_u, rig_u) = ([ctl.vr("u")?], [rig.vr("u")?]);
    let h = 0.002;
    let reference = 60f64.to_radians();
    let (mut y, mut u) = ([0.0; 5], [0.0]);
    let cap = steps as usize;
    let (mut rtts, mut ages, mut lateness) =
        (Vec::with_capacity(cap), Vec::with_capacity(cap), Vec::with_capacity(cap));
    let start = Instant::now();
    let mut result = Ok(());
    for k in 0..steps {
        let t = k as f64 * h;
        let step = rig
            .get(&rig_out, &mut y)
            .and_then(|_| ctl.set(&ctl_in, &[reference, y[0], y[1], y[2]]))
            .and_then(|_| ctl.get(&ctl_u, &mut u))
            .and_then(|_| rig.set(&rig_u, &u))
            .and_then(|_| ctl.step(t, h))
            .and_then(|_| rig.step(t, h));
        if let Err(e) = step {
            result = Err(format!("rig loop stopped at step {k} (t = {t:.3} s): {e}"));
            break;
        }
        let due = start + Duration::from_secs_f64((k + 1) as f64 * h);
        lateness.push(Instant::now().saturating_duration_since(due).as_secs_f64());
        if k > 0 {
            rtts.push(y[3]);
            ages.push(y[4]);
        }
    }
    let wall_s = start.elapsed().as_secs_f64();
    let late_steps = rig.get_integer("late_steps").unwrap_or(-1);
    rig.terminate();
    ctl.terminate();
    drop(rig);
    emu.stop();
    result?;
    Ok(RigFigures {
        steps,
        telemetry_period_us,
        rtt_us: percentiles(rtts),
        age_us: percentiles(ages),
        late_steps,
        lateness_us: percentiles(lateness),
        wall_s,
    })
}

/// The machine's own floor: a bare loop sleeping to the same absolute 2 ms deadlines, no
/// FMU and no port. Returns the lateness p50, p99, max (us) and the steps over 1 ms late.
pub fn pacing_floor(steps: u64) -> ([f64; 3], usize) {
    let h = Duration::from_micros(2000);
    let start = Instant::now();
    let mut lateness = Vec::with_capacity(steps as usize);
    for k in 1..=steps as u32 {
        let due = start + h * k;
        let now = Instant::now();
        if due > now {
            std::thread::sleep(due - now);
        }
        lateness.push(Instant::now().saturating_duration_since(due).as_secs_f64());
    }
    let missed = lateness.iter().filter(|&&l| l > 1e-3).count();
    (percentiles(lateness), missed)
}
