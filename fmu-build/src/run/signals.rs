//! A run's recorded signals, read back from the CSV it wrote: the report's claims are
//! predicates over these rows (every one of them, not the plot's thinned copy), so a test
//! that reads the same file recomputes them exactly.

use std::path::Path;

/// The columns of one CSV.
#[derive(Debug, Clone, Default)]
pub struct Recorded {
    names: Vec<String>,
    columns: Vec<Vec<f64>>,
}

impl Recorded {
    /// Reads `path` (a header line, then numbers; "NaN" where a value was not available).
    pub fn load(path: &Path) -> Result<Recorded, String> {
        let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
        let mut reader = csv::Reader::from_path(path).map_err(|e| err(&e))?;
        let names: Vec<String> = reader.headers().map_err(|e| err(&e))?.iter().map(str::to_string).collect();
        let mut columns = vec![Vec::new(); names.len()];
        for (row, record) in reader.records().enumerate() {
            let record = record.map_err(|e| err(&e))?;
            for (i, field) in record.iter().enumerate().take(names.len()) {
                let x = field.parse::<f64>().map_err(|e| err(&format!("row {}, {}: {e}", row + 1, names[i])))?;
                columns[i].push(x);
            }
        }
        Ok(Recorded { names, columns })
    }

    /// A column, empty if the run has none of that name.
    pub fn col(&self, name: &str) -> &[f64] {
        self.names.iter().position(|n| n == name).map_or(&[], |i| &self.columns[i])
    }

    /// Rows recorded.
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// Whether no row was recorded.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The value of `name` at the row whose t is closest to `t` (the rows are 2 ms apart).
    pub fn at(&self, name: &str, t: f64) -> Option<f64> {
        let ts = self.col("t");
        let i = ts.partition_point(|&x| x < t - 1e-9);
        self.col(name).get(i.min(ts.len().saturating_sub(1))).copied()
    }
}
