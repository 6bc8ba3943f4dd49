//! Where a run's rows go. `tune` and `study` keep them in memory (a `Trace`); `fmu-build run`
//! streams them: each row goes to the CSV as it is measured (flushed every 50 ms of wall
//! time, so a kill loses at most that), into the metrics as they accumulate, and into a
//! thinned copy for the plot, so memory stays flat over a run of any length and a run cut
//! short by a fault or a signal keeps every row it measured.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use vtol_fmi::metrics::{Accumulator, Metrics};
use vtol_fmi::scenario::Event;

use super::cosim::Trace;

/// Takes the rows of a run, one at a time (t_0 first).
pub trait RowSink {
    /// One row, as many values as the loop's columns.
    fn push(&mut self, row: &[f64]) -> Result<(), String>;
}

impl RowSink for Trace {
    fn push(&mut self, row: &[f64]) -> Result<(), String> {
        Trace::push(self, row);
        Ok(())
    }
}

/// Every `stride`-th row, the stride doubling whenever `cap` rows are kept: a picture of a
/// run of any length in bounded memory (at most 2 cap rows), for its plot.
pub struct Thinned {
    /// The rows kept.
    pub trace: Trace,
    stride: usize,
    cap: usize,
    seen: usize,
}

impl Thinned {
    /// Keeps about `cap` rows of `columns`.
    pub fn new(columns: Vec<&'static str>, cap: usize) -> Thinned {
        Thinned { trace: Trace::new(columns), stride: 1, cap: cap.max(2), seen: 0 }
    }

    /// Offers a row.
    pub fn push(&mut self, row: &[f64]) {
        if self.seen.is_multiple_of(self.stride) {
            if self.trace.len() >= 2 * self.cap {
                // Keep every other row and take half as many from now on.
                let w = self.trace.columns.len();
                let kept: Vec<f64> = self.trace.data.chunks_exact(w).step_by(2).flatten().copied().collect();
                self.trace.data = kept;
                self.stride *= 2;
            }
            if self.seen.is_multiple_of(self.stride) {
                self.trace.push(row);
            }
        }
        self.seen += 1;
    }
}

/// The rows as CSV, written as they come.
pub struct CsvRows {
    path: PathBuf,
    out: BufWriter<File>,
    line: String,
    last_flush: Instant,
}

/// How often the CSV reaches the disk during a run.
pub const FLUSH_EVERY: Duration = Duration::from_millis(50);

impl CsvRows {
    /// Creates `path` (and its folder) with the header line.
    pub fn create(path: &Path, columns: &[&str]) -> Result<CsvRows, String> {
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        }
        let file = File::create(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let mut rows = CsvRows {
            path: path.to_path_buf(),
            out: BufWriter::new(file),
            line: String::new(),
            last_flush: Instant::now(),
        };
        rows.write_line(columns.join(","))?;
        rows.flush()?;
        Ok(rows)
    }

    fn write_line(&mut self, line: String) -> Result<(), String> {
        writeln!(self.out, "{line}").map_err(|e| format!("{}: {e}", self.path.display()))
    }

    /// One row; flushed when the last flush is `FLUSH_EVERY` old.
    pub fn push(&mut self, row: &[f64]) -> Result<(), String> {
        use std::fmt::Write as _;
        self.line.clear();
        for (i, v) in row.iter().enumerate() {
            if i > 0 {
                self.line.push(',');
            }
            let _ = write!(self.line, "{v}");
        }
        self.line.push('\n');
        self.out.write_all(self.line.as_bytes()).map_err(|e| format!("{}: {e}", self.path.display()))?;
        if self.last_flush.elapsed() >= FLUSH_EVERY {
            self.flush()?;
        }
        Ok(())
    }

    /// Everything written so far to the disk.
    pub fn flush(&mut self) -> Result<(), String> {
        self.last_flush = Instant::now();
        self.out.flush().map_err(|e| format!("{}: {e}", self.path.display()))
    }
}

/// max and RMS of |theta - theta_model| over a rig run (the model run of the same scenario
/// and controller, stepped beside it).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct VsModel {
    /// Rows compared.
    pub n: usize,
    /// Largest |difference|, rad.
    pub max: f64,
    sum_sq: f64,
}

impl VsModel {
    /// RMS of the difference, rad.
    pub fn rms(&self) -> f64 {
        (self.sum_sq / self.n.max(1) as f64).sqrt()
    }

    fn push(&mut self, d: f64) {
        self.n += 1;
        self.max = self.max.max(d.abs());
        self.sum_sq += d * d;
    }
}

/// What `fmu-build run` does with each row of a run (and `fmu-build report` with each row
/// of a CSV it reads back, with no CSV to write).
pub struct Recorder {
    csv: Option<CsvRows>,
    metrics: Accumulator,
    /// The thinned rows for the plot.
    pub plot: Thinned,
    /// The rig against the linear model, when models run beside the rig.
    pub vs_model: Option<VsModel>,
    /// The rig against the rig-like model.
    pub vs_rig_like: Option<VsModel>,
    index: [usize; 4],
    model_index: Option<usize>,
    rig_like_index: Option<usize>,
    /// Rows recorded.
    pub rows: usize,
    /// A copy of the latest row (the live view reads it).
    pub latest: Vec<f64>,
    /// The latest row's t, theta_ref, theta, u: a sample of the metrics once the next row
    /// comes (the last row, at the stop time, is not one).
    pending: Option<[f64; 4]>,
    /// A landing's recorder: the simulated time at which the landing ends (the views show
    /// the landing, not the experiment).
    pub landing_until: Option<f64>,
}

fn position(columns: &[&str], name: &str) -> Result<usize, String> {
    columns.iter().position(|c| *c == name).ok_or_else(|| format!("the run records no column '{name}'"))
}

impl Recorder {
    /// A recorder writing `csv` with `columns`, computing the metrics of `events`.
    pub fn create(csv: &Path, columns: &[&'static str], events: &[Event]) -> Result<Recorder, String> {
        let mut r = Recorder::tally(columns, events)?;
        r.csv = Some(CsvRows::create(csv, columns)?);
        Ok(r)
    }

    /// A recorder of rows read back (no CSV written): the same metrics, plot rows and rig
    /// comparison as the run that wrote them.
    pub fn tally(columns: &[&'static str], events: &[Event]) -> Result<Recorder, String> {
        let index = [
            position(columns, "t")?,
            position(columns, "theta_ref")?,
            position(columns, "theta")?,
            position(columns, "u")?,
        ];
        let model_index = columns.iter().position(|c| *c == "theta_model");
        let rig_like_index = columns.iter().position(|c| *c == "theta_model_rig_like");
        Ok(Recorder {
            csv: None,
            metrics: Accumulator::new(events),
            plot: Thinned::new(columns.to_vec(), 8192),
            vs_model: model_index.map(|_| VsModel::default()),
            vs_rig_like: rig_like_index.map(|_| VsModel::default()),
            index,
            model_index,
            rig_like_index,
            rows: 0,
            latest: vec![f64::NAN; columns.len()],
            pending: None,
            landing_until: None,
        })
    }

    /// The metrics of every row but the last (SPEC.md section 5: they cover t_k, k = 0..n-1;
    /// the last row, at the stop time, closes the run), however far it got.
    pub fn metrics(&self) -> Metrics {
        self.metrics.metrics()
    }

    /// Where `name` is among the rows' columns.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.plot.trace.columns.iter().position(|c| *c == name)
    }

    /// Ends the recording: the CSV reaches the disk.
    pub fn finish(&mut self) -> Result<(), String> {
        self.csv.as_mut().map_or(Ok(()), CsvRows::flush)
    }
}

impl RowSink for Recorder {
    fn push(&mut self, row: &[f64]) -> Result<(), String> {
        let r = self;
        if let Some([t, theta_ref, theta, u]) = r.pending.take() {
            r.metrics.push(t, theta_ref, theta, u);
        }
        let [it, ir, ith, iu] = r.index;
        r.pending = Some([row[it], row[ir], row[ith], row[iu]]);
        if let (Some(vs), Some(im)) = (r.vs_model.as_mut(), r.model_index) {
            vs.push(row[ith] - row[im]);
        }
        if let (Some(vs), Some(im)) = (r.vs_rig_like.as_mut(), r.rig_like_index) {
            vs.push(row[ith] - row[im]);
        }
        if let Some(csv) = r.csv.as_mut() {
            csv.push(row)?;
        }
        r.plot.push(row);
        r.latest.clear();
        r.latest.extend_from_slice(row);
        r.rows += 1;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thinning_keeps_a_bounded_evenly_spaced_picture() {
        let mut t = Thinned::new(vec!["t"], 100);
        for k in 0..100_000 {
            t.push(&[k as f64]);
        }
        let kept = t.trace.column("t");
        assert!(kept.len() <= 200 && kept.len() >= 100, "{}", kept.len());
        let step = kept[1] - kept[0];
        assert!(kept.windows(2).all(|w| w[1] - w[0] == step), "evenly spaced");
        assert_eq!(kept[0], 0.0);
    }
}
