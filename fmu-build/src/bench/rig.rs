//! The rig loop on the emulator at 500 Hz: LqRviController (LQI, calibrated preset) and
//! RigAdapter in closed loop through the same master, paced in real time by the adapter,
//! holding the reference at +60 deg. Per step it records the adapter's last command round
//! trip (CMD seq to the telemetry that acknowledges it) and the age of the sample used.

use std::path::Path;
use std::time::Instant;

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
    /// Wall time of the run, s.
    pub wall_s: f64,
}

fn percentiles(mut v: Vec<f64>) -> [f64; 3] {
    if v.is_empty() {
        return [f64::NAN; 3];
    }
    v.sort_by(f64::total_cmp);
    let at = |q: f64| v[((v.len() - 1) as f64 * q).round() as usize] * 1e6;
    [at(0.5), at(0.99), at(1.0)]
}

/// Runs `steps` steps of 2 ms against a fresh emulator with the given telemetry period.
pub fn rig_loop(dist: &Path, steps: u64, telemetry_period_us: u32) -> Result<RigFigures, String> {
    let emu = spawn(EmulatorConfig::default())?;
    let ra = Archive::open(&dist.join("RigAdapter.fmu"))?;
    let rig = ra.instantiate("rig")?;
    rig.initialize_with(0.0, None, &[("telemetry_period_us", f64::from(telemetry_period_us))], &[("port", &emu.path)])?;
    let ca = Archive::open(&dist.join("LqRviController.fmu"))?;
    let ctl = ca.instantiate("controller")?;
    ctl.initialize(0.0, None, &controller_params(Preset::Calibrated, Controller::Lqi, RviForm::Recursive))?;
    let rig_out: Vec<u32> =
        ["theta", "thetadot", "thetaddot", "rtt", "sample_age"].iter().map(|n| rig.vr(n)).collect::<Result<_, _>>()?;
    let ctl_in: Vec<u32> =
        ["theta_ref", "theta", "thetadot", "thetaddot"].iter().map(|n| ctl.vr(n)).collect::<Result<_, _>>()?;
    let (ctl_u, rig_u) = ([ctl.vr("u")?], [rig.vr("u")?]);
    let h = 0.002;
    let reference = 60f64.to_radians();
    let (mut y, mut u) = ([0.0; 5], [0.0]);
    let (mut rtts, mut ages) = (Vec::with_capacity(steps as usize), Vec::with_capacity(steps as usize));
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
        wall_s,
    })
}
