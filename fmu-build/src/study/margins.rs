//! Gain, phase and delay margins of a tuned design (issue 36.6): the sampled loop of the
//! controller (the gains on theta, thetadot, thetaddot and the integral, the measured
//! derivatives of its sensor path, the loop's delay) around the plant's linearisation that
//! `fmu-build linearize` gives at the operating point, broken at the plant's input.
//!
//! Linearised about rest at the set point the three laws are one: the modulator m =
//! sech(alpha edot^2) is 1 to first order (edot enters squared), the braking term is 0 on a
//! constant reference, and an anti-windup that does not act is the LQI. So a design's margins
//! are those of its gains on its plant and sensor path.

use nalgebra::{Complex, DMatrix, DVector};
use serde_json::{json, Value};

/// The plant's linearisation: x' = A x + B u, and the three measured outputs theta,
/// thetadot, thetaddot = C x (their D for u is 0 on AeroPendulum: thetaddot depends on the
/// current, a state, not on the voltage).
#[derive(Debug, Clone, PartialEq)]
pub struct Plant {
    /// n x n.
    pub a: DMatrix<f64>,
    /// n x 1: the column of the voltage u.
    pub b: DVector<f64>,
    /// 3 x n: the rows of theta, thetadot, thetaddot.
    pub c: DMatrix<f64>,
}

/// The controller's side of the loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorPath {
    /// Sample period, s.
    pub t: f64,
    /// Samples from the measurement to the voltage reaching the plant (the Jacobi master's one,
    /// plus a sensor delay).
    pub delay: usize,
    /// None: thetadot and thetaddot measured (the plant's outputs); Some(tau): both from theta
    /// through the controller's dirty derivative s/(tau s + 1), twice (tau = 0: backward
    /// differences).
    pub dirty: Option<f64>,
}

/// The margins of one design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Margins {
    /// Largest |eigenvalue| of the closed loop (< 1: stable).
    pub spectral_radius: f64,
    /// The smallest gain increase that destabilises, dB (None: none up to the Nyquist frequency).
    pub gain_up_db: Option<f64>,
    /// The smallest gain decrease that destabilises, dB, negative (None: none).
    pub gain_down_db: Option<f64>,
    /// Phase margin at the gain crossover where it is smallest, deg.
    pub phase_deg: Option<f64>,
    /// That gain crossover, rad/s.
    pub crossover: Option<f64>,
    /// The smallest added delay that destabilises, s: over every gain crossover w_c, the phase
    /// down to the next -180 deg (mod 360) divided by w_c.
    pub delay_s: Option<f64>,
}

impl Margins {
    /// Whether the closed loop is stable.
    pub fn stable(&self) -> bool {
        self.spectral_radius < 1.0
    }

    /// As study.json records them.
    pub fn to_json(self) -> Value {
        json!({
            "stable": self.stable(), "spectral_radius": self.spectral_radius,
            "gain_up_db": self.gain_up_db, "gain_down_db": self.gain_down_db,
            "phase_deg": self.phase_deg, "crossover_rad_s": self.crossover,
            "delay_ms": self.delay_s.map(|d| 1e3 * d),
        })
    }
}

/// The loop as a discrete state-space system from the plant's input v to the voltage that
/// would reach the plant (the open loop; closing it sets v to that voltage).
struct OpenLoop {
    a: DMatrix<f64>,
    b: DVector<f64>,
    c: DVector<f64>,
    d: f64,
}

/// The zero-order-hold discretisation (Ad, Bd) of (A, B) over T: the matrix exponential of
/// [A B; 0 0] T.
fn zoh(p: &Plant, t: f64) -> (DMatrix<f64>, DVector<f64>) {
    let n = p.a.nrows();
    let mut m = DMatrix::zeros(n + 1, n + 1);
    m.view_mut((0, 0), (n, n)).copy_from(&(&p.a * t));
    m.view_mut((0, n), (n, 1)).copy_from(&(&p.b * t));
    let e = m.exp();
    (e.view((0, 0), (n, n)).into_owned(), e.view((0, n), (n, 1)).column(0).into_owned())
}

/// One tick of the loop, linear in (state, v): the state is [x, eps[k-1], (theta, d1, d2)
/// of the tick before when the derivatives are estimated, the voltages still in the delay
/// line, newest first]; returns the next state and the voltage that reaches the plant now.
fn tick(
    ad: &DMatrix<f64>,
    bd: &DVector<f64>,
    p: &Plant,
    s: &SensorPath,
    k: [f64; 4],
    x: &[f64],
    v: f64,
) -> (Vec<f64>, f64) {
    let n = ad.nrows();
    let plant = DVector::from_column_slice(&x[..n]);
    let y = &p.c * &plant;
    let e_prev = x[n];
    let est = if s.dirty.is_some() { 3 } else { 0 };
    let (theta, d1, d2) = match s.dirty {
        None => (y[0], y[1], y[2]),
        Some(tau) => {
            let (th_prev, d1_prev, d2_prev) = (x[n + 1], x[n + 2], x[n + 3]);
            let d1 = (tau * d1_prev + y[0] - th_prev) / (tau + s.t);
            (y[0], d1, (tau * d2_prev + d1 - d1_prev) / (tau + s.t))
        }
    };
    // r = 0: e = -theta.
    let eps = e_prev - s.t * theta;
    let u = -(k[0] * theta + k[1] * d1 + k[2] * d2) - k[3] * eps;
    let line = &x[n + 1 + est..];
    let reaches = if s.delay == 0 { u } else { line[s.delay - 1] };
    let mut next: Vec<f64> = (ad * &plant + bd * v).iter().copied().collect();
    next.push(eps);
    if est == 3 {
        next.extend([theta, d1, d2]);
    }
    if s.delay > 0 {
        next.push(u);
        next.extend_from_slice(&line[..s.delay - 1]);
    }
    (next, reaches)
}

fn open_loop(p: &Plant, s: &SensorPath, k: [f64; 4]) -> OpenLoop {
    let (ad, bd) = zoh(p, s.t);
    let n = ad.nrows() + 1 + if s.dirty.is_some() { 3 } else { 0 } + s.delay;
    let mut a = DMatrix::zeros(n, n);
    let mut c = DVector::zeros(n);
    for j in 0..n {
        let mut e = vec![0.0; n];
        e[j] = 1.0;
        let (next, out) = tick(&ad, &bd, p, s, k, &e, 0.0);
        a.set_column(j, &DVector::from_vec(next));
        c[j] = out;
    }
    let (next, d) = tick(&ad, &bd, p, s, k, &vec![0.0; n], 1.0);
    OpenLoop { a, b: DVector::from_vec(next), c, d }
}

/// The loop gain L(e^{j w T}) (negative feedback: the voltage reaching the plant is -L v).
fn loop_gain(o: &OpenLoop, w: f64, t: f64) -> Complex<f64> {
    let n = o.a.nrows();
    let z = Complex::from_polar(1.0, w * t);
    let m = DMatrix::from_fn(n, n, |i, j| {
        let a = Complex::new(o.a[(i, j)], 0.0);
        if i == j {
            z - a
        } else {
            -a
        }
    });
    let rhs = DVector::from_fn(n, |i, _| Complex::new(o.b[i], 0.0));
    let h = m.lu().solve(&rhs).map_or(Complex::new(f64::INFINITY, 0.0), |x| {
        x.iter().zip(o.c.iter()).map(|(xi, ci)| xi * ci).sum::<Complex<f64>>() + o.d
    });
    -h
}

/// Frequencies of the search, rad/s: log-spaced from 1e-4 rad/s to just below Nyquist.
const POINTS: usize = 4000;

/// Bisection on [lo, hi] for the root of f, which changes sign there.
fn refine(mut lo: f64, mut hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    let f_lo = f(lo);
    for _ in 0..60 {
        let mid = (lo * hi).sqrt();
        if (f(mid) < 0.0) == (f_lo < 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (lo * hi).sqrt()
}

/// The margins of gains `k` on plant `p` with the sensor path `s`.
pub fn margins(p: &Plant, s: &SensorPath, k: [f64; 4]) -> Margins {
    let o = open_loop(p, s, k);
    // Closed: v = c x + d v.
    let closed = &o.a + &o.b * o.c.transpose() / (1.0 - o.d);
    let spectral_radius = closed.complex_eigenvalues().iter().map(|l| l.norm()).fold(0.0, f64::max);
    let nyquist = std::f64::consts::PI / s.t;
    let (lo, hi) = (1e-4f64.ln(), (nyquist * (1.0 - 1e-9)).ln());
    let grid: Vec<f64> = (0..POINTS).map(|i| (lo + (hi - lo) * i as f64 / (POINTS - 1) as f64).exp()).collect();
    let l: Vec<Complex<f64>> = grid.iter().map(|&w| loop_gain(&o, w, s.t)).collect();
    // The unwrapped phase along the grid, rad.
    let mut phase = Vec::with_capacity(l.len());
    let mut last = l[0].arg();
    let mut offset = 0.0;
    for g in &l {
        let a = g.arg();
        let mut d = a - last;
        while d > std::f64::consts::PI {
            d -= std::f64::consts::TAU;
            offset -= std::f64::consts::TAU;
        }
        while d < -std::f64::consts::PI {
            d += std::f64::consts::TAU;
            offset += std::f64::consts::TAU;
        }
        last = a;
        phase.push(a + offset);
    }
    let mag = |w: f64| loop_gain(&o, w, s.t).norm().ln();
    let (mut gain_up, mut gain_down): (Option<f64>, Option<f64>) = (None, None);
    let (mut pm, mut crossover, mut delay): (Option<f64>, Option<f64>, Option<f64>) = (None, None, None);
    for i in 1..grid.len() {
        // Phase crossovers: the unwrapped phase passes an odd multiple of pi.
        let (p0, p1) = (phase[i - 1], phase[i]);
        let m0 = ((p0 / std::f64::consts::PI - 1.0) / 2.0).floor();
        let m1 = ((p1 / std::f64::consts::PI - 1.0) / 2.0).floor();
        if m0 != m1 {
            let target = (2.0 * m0.max(m1) + 1.0) * std::f64::consts::PI;
            // Linear in the grid's log-frequency between the two points.
            let f = (target - p0) / (p1 - p0);
            let w = (grid[i - 1].ln() + f * (grid[i].ln() - grid[i - 1].ln())).exp();
            let db = -20.0 * loop_gain(&o, w, s.t).norm().log10();
            if db > 0.0 {
                gain_up = Some(gain_up.map_or(db, |g: f64| g.min(db)));
            } else {
                gain_down = Some(gain_down.map_or(db, |g: f64| g.max(db)));
            }
        }
        // Gain crossovers: |L| passes 1.
        let (a0, a1) = (l[i - 1].norm().ln(), l[i].norm().ln());
        if (a0 < 0.0) != (a1 < 0.0) && a0.is_finite() && a1.is_finite() {
            let w = refine(grid[i - 1], grid[i], mag);
            let arg = loop_gain(&o, w, s.t).arg();
            // 180 deg + the phase, wrapped into (-180, 180].
            let mut margin = std::f64::consts::PI + arg;
            if margin > std::f64::consts::PI {
                margin -= std::f64::consts::TAU;
            }
            if pm.is_none_or(|m| margin.abs() < m.abs()) {
                pm = Some(margin);
                crossover = Some(w);
            }
            // Added delay only lowers the phase: the loop goes unstable when the phase at a
            // crossover has fallen to the next -180 deg (mod 360) below it.
            let d = (std::f64::consts::PI + arg).rem_euclid(std::f64::consts::TAU) / w;
            delay = Some(delay.map_or(d, |x: f64| x.min(d)));
        }
    }
    Margins {
        spectral_radius,
        gain_up_db: gain_up,
        gain_down_db: gain_down,
        phase_deg: pm.map(f64::to_degrees),
        crossover,
        delay_s: delay,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Eq. 10 with the calibrated Kt as physical states [theta, omega, I].
    fn plant() -> Plant {
        let (kt, j, b, k, rm, lm) = (0.20706, 0.058, 0.041, 0.32, 3.0, 0.06);
        let a = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, -k / j, -b / j, kt / j, 0.0, 0.0, -rm / lm]);
        let c = DMatrix::from_row_slice(3, 3, &[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, -k / j, -b / j, kt / j]);
        Plant { a, b: DVector::from_vec(vec![0.0, 0.0, 1.0 / lm]), c }
    }

    const K_CAL: [f64; 4] = [1.3403361344537816, 0.4565826330532213, 0.1512605042016807, -1.5742296918767509];

    fn scaled(k: [f64; 4], f: f64) -> [f64; 4] {
        k.map(|x| x * f)
    }

    /// The margins say where the closed loop's eigenvalues leave the unit circle: the gains
    /// scaled just inside a gain margin are stable, just outside are not, and a loop delay of
    /// whole samples below the delay margin is stable, one beyond it is not. Checked on the
    /// calibrated gains and on two high-gain designs (the anti-windup golden's, conditionally
    /// stable: too little gain destabilises it), with measured and with estimated derivatives.
    #[test]
    fn the_margins_are_where_the_closed_loop_goes_unstable() {
        let p = plant();
        let golden = [234.46367235557443, 22.886902033747578, 0.3748044483866455, -1000.0];
        for (k, dirty, delay) in
            [(K_CAL, None, 1), (K_CAL, Some(0.02), 0), ([30.0, 4.0, 0.2, -60.0], Some(0.02), 0), (golden, None, 0)]
        {
            let s = SensorPath { t: 0.002, delay, dirty };
            let m = margins(&p, &s, k);
            assert!(m.stable(), "{k:?} {dirty:?}: {m:?}");
            assert!(m.gain_up_db.is_some() || m.gain_down_db.is_some(), "{m:?}");
            for g in [m.gain_up_db, m.gain_down_db].into_iter().flatten() {
                let f = 10f64.powf(g / 20.0);
                let (inside, outside) = if g > 0.0 { (0.98, 1.02) } else { (1.02, 0.98) };
                assert!(margins(&p, &s, scaled(k, inside * f)).stable(), "{g} dB: {m:?}");
                assert!(!margins(&p, &s, scaled(k, outside * f)).stable(), "{g} dB: {m:?}");
            }
            let dm = m.delay_s.expect("a delay margin") / s.t;
            // (The calibrated gains tolerate seconds of delay: thousands of states, not checked.)
            if dm < 100.0 {
                let (inside, beyond) = (delay + dm.floor() as usize, delay + dm.ceil() as usize);
                assert!(dm - dm.floor() > 0.05 && dm.ceil() - dm > 0.05, "{dm} samples: choose another case");
                assert!(margins(&p, &SensorPath { delay: inside, ..s }, k).stable(), "{dm} samples: {m:?}");
                assert!(!margins(&p, &SensorPath { delay: beyond, ..s }, k).stable(), "{dm} samples: {m:?}");
            }
            assert!(m.phase_deg.is_some_and(|pm| pm > 0.0 && pm < 180.0), "{m:?}");
        }
        // Full state feedback without delay: no phase crossover below Nyquist (LQ's infinite
        // gain margin), so no gain margin is claimed.
        let m = margins(&p, &SensorPath { t: 0.002, delay: 0, dirty: None }, K_CAL);
        assert!(m.stable() && m.gain_up_db.is_none() && m.gain_down_db.is_none(), "{m:?}");
    }

    /// A delay of one sample takes phase w T at the crossover: the phase margin falls by that,
    /// the delay margin by T.
    #[test]
    fn one_sample_of_delay_costs_w_t_of_phase() {
        let p = plant();
        let s = SensorPath { t: 0.002, delay: 0, dirty: None };
        let (a, b) = (margins(&p, &s, K_CAL), margins(&p, &SensorPath { delay: 1, ..s }, K_CAL));
        let wc = a.crossover.expect("crossover");
        assert!((b.crossover.expect("crossover") - wc).abs() < 1e-6 * wc);
        let lost = a.phase_deg.expect("pm") - b.phase_deg.expect("pm");
        assert!((lost - (wc * 0.002).to_degrees()).abs() < 1e-6, "{lost} deg vs {}", (wc * 0.002).to_degrees());
        assert!((a.delay_s.expect("dm") - b.delay_s.expect("dm") - 0.002).abs() < 1e-9);
    }
}
