//! Between two runs on the rig: wait for the arm to come to rest before the next run's
//! initialisation captures its zero (the previous run left it swinging). The rig adapter
//! itself watches the arm: an instance that neither arms nor captures a zero, stepped with
//! u = 0 (the off pulse as heartbeat) in real time, its angle and rate shown while it waits.

use std::collections::VecDeque;
use std::time::{Duration, Instant};

use super::{stop, RunOptions, STEP};
use crate::master::Archive;

/// The arm is at rest when its angle stays within this band for `REST_WINDOW` (two counts
/// of a 2400 counts/rev encoder, about 0.3 deg).
pub const REST_BAND: f64 = 0.0053;
/// See REST_BAND.
pub const REST_WINDOW: Duration = Duration::from_secs(1);

/// What the wait shows: elapsed s, angle rad, rate rad/s.
pub type Show<'a> = &'a mut dyn FnMut(f64, f64, f64);

/// Waits until the rig's arm is at rest, up to `timeout` seconds. Err: timeout, a stop
/// request, or a rig failure, each saying so.
pub fn wait(rig: &Archive, opts: &RunOptions, timeout: f64, show: Show) -> Result<(), String> {
    let inst = rig.instantiate_with("rest_monitor", false)?;
    // The user's rig settings (timeouts, watchdog), then: no arming, no zero capture.
    let mut params: Vec<(&str, f64)> = opts.plant_extra.iter().map(|(k, v)| (k.as_str(), *v)).collect();
    params.retain(|(k, _)| !matches!(*k, "auto_arm" | "zero_capture"));
    params.extend([("auto_arm", 0.0), ("zero_capture", 0.0)]);
    let strings: Vec<(&str, &str)> = opts.plant_strings.iter().map(|(k, v)| (k.as_str(), v.as_str())).collect();
    inst.enter(0.0, None, &params, &strings)?;
    inst.exit_initialization()?;
    let vrs = [inst.vr("theta")?, inst.vr("thetadot")?];
    let u = [inst.vr("u")?];
    let started = Instant::now();
    let mut window: VecDeque<(Instant, f64)> = VecDeque::new();
    let mut shown = Instant::now() - Duration::from_secs(1);
    let result = (|| {
        for k in 0usize.. {
            if let Some(by) = stop::requested() {
                return Err(format!("stopped by {} while waiting for the arm to come to rest", by.name()));
            }
            inst.set(&u, &[0.0])?;
            inst.step(k as f64 * STEP, STEP)?;
            let mut out = [0.0; 2];
            inst.get(&vrs, &mut out)?;
            let now = Instant::now();
            window.push_back((now, out[0]));
            while window.front().is_some_and(|(at, _)| now.duration_since(*at) > REST_WINDOW) {
                window.pop_front();
            }
            let (lo, hi) =
                window.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (_, v)| (a.min(*v), b.max(*v)));
            let waited = started.elapsed().as_secs_f64();
            if now.duration_since(shown) >= Duration::from_millis(250) {
                show(waited, out[0], out[1]);
                shown = now;
            }
            let full = window
                .front()
                .is_some_and(|(at, _)| now.duration_since(*at) >= REST_WINDOW - Duration::from_millis(20));
            if full && hi - lo <= REST_BAND {
                show(waited, out[0], out[1]);
                return Ok(());
            }
            if waited > timeout {
                return Err(format!(
                    "the arm did not come to rest within --rest-timeout = {timeout} s (it moved {:.4} rad in the last \
                     second, at {:.3} rad, {:.3} rad/s): steady it and run again",
                    hi - lo,
                    out[0],
                    out[1]
                ));
            }
        }
        Ok(())
    })();
    inst.terminate();
    result
}
