//! A run's recorded signals, read back from the CSV it wrote, row by row: the report's claims
//! are predicates over these rows (every one of them, not the plot's thinned copy), so a test
//! that reads the same file recomputes them exactly; and reading streams, so a run of any
//! length is summarised in the same memory.

use std::path::Path;

/// The rise of a run: theta's first approach to within 10 % of the first step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rise {
    /// When it ended (the run's last t if theta never came that close).
    pub t: f64,
    /// Whether theta came within 10 % of the step.
    pub reached: bool,
    /// Mean and lowest m over the rows before it.
    pub mean_m: f64,
    /// See mean_m.
    pub min_m: f64,
    /// The share of those rows with m below 0.99.
    pub below: f64,
    /// The product of m over those rows: what the recursive reading leaves of an integral
    /// present at the start.
    pub product_m: f64,
    /// eps at the row that ends the rise, rad s.
    pub eps: f64,
}

/// The rise ends when theta first comes within this share of the step.
pub const RISE_BAND: f64 = 0.1;

/// What the claims need of one run's rows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    /// Rows read.
    pub rows: usize,
    /// The largest |theta_ref|, rad.
    pub max_abs_ref: f64,
    /// The last theta_ref, rad.
    pub last_ref: f64,
    /// The lowest m (1 for a run with no m column).
    pub min_m: f64,
    /// The largest |brk|, rad/s^2.
    pub max_abs_brk: f64,
    /// The standard deviation of e_noise over the rows, rad.
    pub noise_std: f64,
    /// The rise (None for a run with no rows).
    pub rise: Option<Rise>,
    /// E_ss (RMS of theta_ref - theta over the rows but the last, as the metrics), deg, of the
    /// run and of the models beside a rig run (NaN without them).
    pub ess: [f64; 3],
}

/// Calls `f` with the values of `columns` (NaN where the CSV has no such column) for every
/// row of `path`, in order; stops early when `f` returns false.
pub fn scan(path: &Path, columns: &[&str], mut f: impl FnMut(&[f64]) -> bool) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let mut reader = csv::Reader::from_path(path).map_err(|e| err(&e))?;
    let headers = reader.headers().map_err(|e| err(&e))?.clone();
    let index: Vec<Option<usize>> = columns.iter().map(|c| headers.iter().position(|h| h == *c)).collect();
    let mut record = csv::StringRecord::new();
    let mut row = vec![f64::NAN; columns.len()];
    let mut n = 0usize;
    while reader.read_record(&mut record).map_err(|e| err(&e))? {
        n += 1;
        for (slot, i) in row.iter_mut().zip(&index) {
            *slot = match i.and_then(|i| record.get(i)) {
                Some(field) => field.parse::<f64>().map_err(|e| err(&format!("row {n}: {e}")))?,
                None => f64::NAN,
            };
        }
        if !f(&row) {
            break;
        }
    }
    Ok(())
}

/// The summary of the run recorded in `path`.
pub fn summarise(path: &Path) -> Result<Summary, String> {
    let mut s = Summary {
        rows: 0,
        max_abs_ref: 0.0,
        last_ref: f64::NAN,
        min_m: f64::INFINITY,
        max_abs_brk: 0.0,
        noise_std: 0.0,
        rise: None,
        ess: [f64::NAN; 3],
    };
    let (mut sq, mut last_sq) = ([0.0f64; 3], [0.0f64; 3]);
    let (mut step, mut rising) = (f64::NAN, true);
    let (mut m_sum, mut m_min, mut m_below, mut m_prod, mut m_n) = (0.0, f64::INFINITY, 0usize, 1.0, 0usize);
    let (mut noise_sum, mut noise_sq) = (0.0, 0.0);
    let (mut t_last, mut eps_last, mut m_first) = (f64::NAN, f64::NAN, 1.0);
    let mut rise_end: Option<(f64, f64)> = None;
    let columns = ["t", "theta_ref", "theta", "m", "brk", "e_noise", "eps", "theta_model", "theta_model_rig_like"];
    scan(path, &columns, |r| {
        let [t, theta_ref, theta, m, brk, noise, eps] = [r[0], r[1], r[2], r[3], r[4], r[5], r[6]];
        for (i, th) in [theta, r[7], r[8]].into_iter().enumerate() {
            last_sq[i] = (theta_ref - th).to_degrees().powi(2);
            sq[i] += last_sq[i];
        }
        if s.rows == 0 {
            step = theta_ref;
            m_first = m;
        }
        s.rows += 1;
        s.max_abs_ref = s.max_abs_ref.max(theta_ref.abs());
        s.last_ref = theta_ref;
        if !m.is_nan() {
            s.min_m = s.min_m.min(m);
        }
        if !brk.is_nan() {
            s.max_abs_brk = s.max_abs_brk.max(brk.abs());
        }
        let noise = if noise.is_nan() { 0.0 } else { noise };
        noise_sum += noise;
        noise_sq += noise * noise;
        if rising {
            if (theta_ref - theta).abs() <= RISE_BAND * step.abs() {
                rising = false;
                rise_end = Some((t, eps));
            } else {
                m_sum += m;
                m_min = m_min.min(m);
                m_below += usize::from(m < 0.99);
                m_prod *= m;
                m_n += 1;
            }
        }
        t_last = t;
        eps_last = eps;
        true
    })?;
    if s.rows == 0 {
        return Ok(s);
    }
    if s.min_m == f64::INFINITY {
        s.min_m = 1.0;
    }
    let n = s.rows as f64;
    // The last row (at the stop time) closes the run and is no sample of the metrics.
    let samples = (s.rows - 1).max(1) as f64;
    s.ess = [0, 1, 2].map(|i| ((sq[i] - if s.rows > 1 { last_sq[i] } else { 0.0 }) / samples).sqrt());
    s.noise_std = (noise_sq / n - (noise_sum / n).powi(2)).max(0.0).sqrt();
    let (t, eps) = rise_end.unwrap_or((t_last, eps_last));
    // A rise that ended at its first row has that row in its window, as a test reads it.
    let (count, sum, min, below, prod) = if m_n == 0 {
        (1, m_first, m_first, usize::from(m_first < 0.99), m_first)
    } else {
        (m_n, m_sum, m_min, m_below, m_prod)
    };
    s.rise = Some(Rise {
        t,
        reached: rise_end.is_some(),
        mean_m: sum / count as f64,
        min_m: min,
        below: below as f64 / count as f64,
        product_m: prod,
        eps,
    });
    Ok(s)
}

/// The value of `column` at the first row whose t is at or after `t` (the last row if none).
pub fn value_at(path: &Path, column: &str, t: f64) -> Result<Option<f64>, String> {
    let mut found = None;
    scan(path, &["t", column], |r| {
        found = Some(r[1]);
        r[0] < t - 1e-9
    })?;
    Ok(found)
}

/// The link's figures over one rig run, from its CSV's diagnostic columns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkFigures {
    /// Steps recorded.
    pub steps: usize,
    /// Telemetry frames missing from the sequence (the adapter's count at the last row).
    pub lost_telemetry: f64,
    /// Bad frames the host received.
    pub crc_errors: f64,
    /// Bad frames and lost bytes the rig received (its counter wraps at 256: summed mod 256).
    pub rig_rx_errors: f64,
    /// Steps whose sample was older than three telemetry periods.
    pub stale_steps: f64,
    /// Steps that ended after their deadline.
    pub late_steps: f64,
    /// Median and 99th percentile of the round trip, s (to 10 us; NaN without samples).
    pub rtt_p50: f64,
    /// See rtt_p50.
    pub rtt_p99: f64,
}

/// The round trip's histogram: 10 us bins up to 100 ms (and one beyond), fixed memory.
const RTT_BIN: f64 = 10e-6;
const RTT_BINS: usize = 10_001;

/// The link figures of the rig run in `path` (None for a run without the rig's columns).
pub fn link_figures(path: &Path) -> Result<Option<LinkFigures>, String> {
    let mut hist = vec![0u64; RTT_BINS];
    let (mut n, mut last, mut rx, mut prev_rx, mut any) = (0usize, [0.0; 5], 0.0, f64::NAN, false);
    scan(path, &["rtt", "lost_telemetry", "crc_errors", "rig_rx_errors", "stale_steps", "late_steps"], |r| {
        n += 1;
        if r[1].is_nan() {
            return true;
        }
        any = true;
        if r[0].is_finite() && r[0] > 0.0 {
            hist[((r[0] / RTT_BIN) as usize).min(RTT_BINS - 1)] += 1;
        }
        if !prev_rx.is_nan() {
            rx += (r[3] - prev_rx).rem_euclid(256.0);
        }
        prev_rx = r[3];
        last = [r[1], r[2], r[3], r[4], r[5]];
        true
    })?;
    if !any {
        return Ok(None);
    }
    let total: u64 = hist.iter().sum();
    let pct = |q: f64| -> f64 {
        if total == 0 {
            return f64::NAN;
        }
        let want = (q * total as f64).ceil().max(1.0) as u64;
        let mut seen = 0;
        for (i, c) in hist.iter().enumerate() {
            seen += c;
            if seen >= want {
                return (i as f64 + 0.5) * RTT_BIN;
            }
        }
        f64::NAN
    };
    Ok(Some(LinkFigures {
        steps: n.saturating_sub(1),
        lost_telemetry: last[0],
        crc_errors: last[1],
        rig_rx_errors: rx,
        stale_steps: last[3],
        late_steps: last[4],
        rtt_p50: pct(0.5),
        rtt_p99: pct(0.99),
    }))
}
