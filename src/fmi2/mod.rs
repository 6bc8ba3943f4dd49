//! The FMI 2.0 front end (Co-Simulation and Model Exchange) over the standard-neutral
//! `fmu` module: the C types and symbols, the state machine, modelDescription.xml.

pub mod api;
pub mod export;
pub mod ffi;
pub mod fmu_state;
pub mod functions;
pub mod instance;
pub mod lifecycle;
pub mod logging;
pub mod model_description;
pub mod uri;

pub use lifecycle::{Call, LifeState};
