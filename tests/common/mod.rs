//! Shared helpers of the integration tests: golden CSV files and packaged FMUs.
#![allow(dead_code)]

pub mod counting;
pub mod dl;
pub mod dl3;
pub mod fsm;
pub mod fsm3;
pub mod inproc;

use std::collections::HashMap;
use std::path::PathBuf;

use vtol_fmi::plant::params::{GravityModel, Integrator};

/// Where `../shared/golden` is (override with VTOL_GOLDEN_DIR).
pub fn golden_dir() -> PathBuf {
    std::env::var_os("VTOL_GOLDEN_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/golden"))
}

/// The FMUs `fmu-build build` packed, from `dist/catalogue.json` (the catalogue in
/// fmu-build is their one list): (identifier, drives hardware).
pub fn catalogue() -> Vec<(String, bool)> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("dist").join("catalogue.json");
    let text = std::fs::read_to_string(&p)
        .unwrap_or_else(|e| panic!("{}: {e}: run `cargo run --release -p fmu-build -- build` first", p.display()));
    let entries: Vec<serde_json::Value> = serde_json::from_str(&text).expect("catalogue.json");
    entries
        .iter()
        .map(|e| (e["identifier"].as_str().unwrap_or_default().to_string(), e["rig"].as_bool().unwrap_or(false)))
        .collect()
}

/// Whether the packed FMU `name` drives hardware.
pub fn is_rig(name: &str) -> bool {
    catalogue().iter().any(|(n, rig)| n == name && *rig)
}

/// A packaged FMU in dist/ (built by `fmu-build build`, which tests/run.sh runs first).
pub fn dist_fmu(name: &str) -> PathBuf {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("dist").join(format!("{name}.fmu"));
    assert!(p.exists(), "{} is missing: run `cargo run --release -p fmu-build -- build` first", p.display());
    p
}

/// A golden CSV: `# key = value` parameters, a header, rows of doubles.
pub struct Golden {
    pub params: HashMap<String, String>,
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Golden {
    pub fn load(name: &str) -> Golden {
        let path = golden_dir().join(name);
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let mut params = HashMap::new();
        let mut columns = Vec::new();
        let mut rows = Vec::new();
        for line in text.lines() {
            if let Some(c) = line.strip_prefix('#') {
                if let Some((k, v)) = c.split_once('=') {
                    params.insert(k.trim().to_string(), v.trim().to_string());
                }
            } else if columns.is_empty() {
                columns = line.split(',').map(|s| s.trim().to_string()).collect();
            } else if !line.trim().is_empty() {
                rows.push(line.split(',').map(|s| s.trim().parse::<f64>().expect("number")).collect());
            }
        }
        Golden { params, columns, rows }
    }

    pub fn col(&self, name: &str) -> usize {
        self.columns.iter().position(|c| c == name).unwrap_or_else(|| panic!("no column {name}"))
    }

    pub fn column(&self, name: &str) -> Vec<f64> {
        let i = self.col(name);
        self.rows.iter().map(|r| r[i]).collect()
    }

    pub fn param(&self, name: &str) -> f64 {
        self.params[name].parse().expect("number")
    }

    pub fn param_vec(&self, name: &str) -> Vec<f64> {
        self.params[name].split_whitespace().map(|s| s.parse().expect("number")).collect()
    }
}

/// Largest |a - b| / scale over two sequences.
pub fn max_err(a: &[f64], b: &[f64], scale: f64) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| (x - y).abs() / scale).fold(0.0, f64::max)
}

/// Largest magnitude in a sequence (the scale of a relative tolerance), at least 1e-300.
pub fn scale_of(a: &[f64]) -> f64 {
    a.iter().map(|x| x.abs()).fold(1e-300, f64::max)
}

/// The plant golden cases: file, parameter settings (name, value), state columns, and
/// whether the tolerance is relative (ZOH files) or absolute (RK4 files), all 1e-12.
pub struct PlantCase {
    pub file: &'static str,
    pub reals: &'static [(&'static str, f64)],
    pub ints: &'static [(&'static str, i32)],
    pub state_columns: [&'static str; 3],
    pub relative: bool,
}

pub const PLANT_CASES: [PlantCase; 4] = [
    PlantCase {
        file: "plant_zoh_table1.csv",
        reals: &[],
        ints: &[],
        state_columns: ["theta", "thetadot", "thetaddot"],
        relative: true,
    },
    PlantCase {
        file: "plant_zoh_cal.csv",
        reals: &[("Kt", 0.20706)],
        ints: &[],
        state_columns: ["theta", "thetadot", "thetaddot"],
        relative: true,
    },
    PlantCase {
        file: "plant_rk4_cal.csv",
        reals: &[("Kt", 0.20706), ("rk4_max_substep", 0.0002)],
        ints: &[("integrator", Integrator::Rk4.item())],
        state_columns: ["theta", "thetadot", "thetaddot"],
        relative: false,
    },
    PlantCase {
        file: "plant_physical_sin_cal.csv",
        reals: &[("Kt", 0.20706), ("rk4_max_substep", 0.0001)],
        ints: &[("gravity", GravityModel::Sin.item())],
        state_columns: ["theta", "thetadot", "I"],
        relative: false,
    },
];

pub const TOL: f64 = 1e-12;

/// Checks a simulated trajectory (three output columns, one row per sample) against a case.
pub fn check_plant_case(case: &PlantCase, g: &Golden, sim: &[[f64; 3]]) {
    let golden_cols = match case.state_columns[2] {
        "I" => ["theta", "omega", "current"],
        _ => ["theta", "thetadot", "thetaddot"],
    };
    for (j, name) in golden_cols.iter().enumerate() {
        let want = g.column(name);
        let got: Vec<f64> = sim.iter().map(|r| r[j]).collect();
        let scale = if case.relative { scale_of(&want) } else { 1.0 };
        let err = max_err(&got, &want, scale);
        assert!(
            err <= TOL,
            "{} column {name}: max {} error {err:e} > {TOL:e}",
            case.file,
            if case.relative { "relative" } else { "absolute" }
        );
    }
}

/// This process's open file descriptors (the leak checks of the cycle tests).
pub fn fds() -> usize {
    std::fs::read_dir("/proc/self/fd").map(|d| d.count()).unwrap_or(0)
}

/// This process's resident set, KiB (the leak checks of the cycle tests).
pub fn rss_kib() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap_or_default();
    let pages: u64 = statm.split_whitespace().nth(1).and_then(|v| v.parse().ok()).unwrap_or(0);
    pages * 4
}
