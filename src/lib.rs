//! vtol-fmi: the FMI export layer (FMI 2.0 and 3.0, Co-Simulation and Model Exchange) and the
//! models of the VTOL aero-pendulum article (plant; LQI / LQ-RVI controller; signals; the three
//! in one closed loop).

pub mod arm;
pub mod closed_loop;
pub mod fmi2;
pub mod fmi3;
pub mod fmu;
pub mod plant;
pub mod prefilter;
pub mod units;

#[doc(hidden)]
pub use postcard;
pub mod controller;
pub mod metrics;
pub mod models;
pub mod project;
pub mod scenario;
pub mod time;
