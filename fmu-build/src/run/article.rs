//! Table 2 of the article (hardware), the comparison target (SPEC.md section 5).

use vtol_fmi::scenario::ScenarioId;

/// A metric reported in Table 2.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Metric {
    /// RMS error, deg.
    Ess,
    /// Overshoot, deg.
    Os,
    /// Settling time, s.
    Ts,
    /// Peak deviation after a disturbance, deg.
    Mp,
    /// Recovery time, s.
    Trec,
    /// Mean squared voltage, V^2.
    Ums,
}

impl Metric {
    /// Key in metrics.json and label in tables.
    pub fn key(self) -> &'static str {
        match self {
            Metric::Ess => "E_ss",
            Metric::Os => "OS",
            Metric::Ts => "t_s",
            Metric::Mp => "M_p",
            Metric::Trec => "t_rec",
            Metric::Ums => "U_ms",
        }
    }

    /// Unit for tables.
    pub fn unit(self) -> &'static str {
        match self {
            Metric::Ess | Metric::Os | Metric::Mp => "deg",
            Metric::Ts | Metric::Trec => "s",
            Metric::Ums => "V^2",
        }
    }
}

/// The four metrics Table 2 reports for a scenario.
pub fn metrics_of(id: ScenarioId) -> [Metric; 4] {
    match id {
        ScenarioId::D | ScenarioId::E => [Metric::Ess, Metric::Mp, Metric::Trec, Metric::Ums],
        _ => [Metric::Ess, Metric::Os, Metric::Ts, Metric::Ums],
    }
}

/// Table 2: (LQI, LQ-RVI) for each of the scenario's four metrics.
pub fn table2(id: ScenarioId) -> [(f64, f64); 4] {
    match id {
        ScenarioId::A => [(10.78, 8.85), (12.16, 2.02), (15.52, 5.96), (21.41, 19.96)],
        ScenarioId::B => [(10.97, 9.59), (8.98, 1.57), (18.75, 9.82), (22.71, 21.48)],
        ScenarioId::C => [(11.07, 8.26), (11.08, 0.48), (17.15, 7.64), (23.26, 22.19)],
        ScenarioId::D => [(10.18, 7.75), (22.29, 12.54), (4.41, 2.83), (24.66, 23.25)],
        ScenarioId::E => [(10.79, 8.48), (32.58, 19.44), (8.92, 7.33), (23.74, 22.06)],
        ScenarioId::F => [(14.28, 12.35), (10.09, 0.17), (15.28, 5.54), (25.56, 24.08)],
    }
}

/// Improvement of LQ-RVI over LQI in percent: (LQI - LQRVI) / LQI * 100 (positive is better).
pub fn improvement(lqi: f64, lqrvi: f64) -> Option<f64> {
    (lqi != 0.0 && lqi.is_finite() && lqrvi.is_finite()).then(|| (lqi - lqrvi) / lqi * 100.0)
}
