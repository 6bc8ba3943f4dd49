//! The FMI 3.0 front end (Co-Simulation and Model Exchange) over the standard-neutral `fmu`
//! module: the C types and the 75 symbols, the state machine, modelDescription.xml and
//! terminalsAndIcons.xml.

pub mod api;
pub mod export;
pub mod ffi;
pub mod functions;
pub mod instance;
pub mod lifecycle;
pub mod logging;
pub mod model_description;

pub use lifecycle::{Call, LifeState};
