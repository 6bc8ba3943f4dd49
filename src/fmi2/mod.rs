//! The FMI 2.0 Co-Simulation export layer, written once for every FMU of the project.

pub mod api;
pub mod dependencies;
pub mod docs;
pub mod enumeration;
pub mod export;
pub mod ffi;
pub mod fmu_state;
pub mod instance;
pub mod lifecycle;
pub mod logging;
pub mod model;
pub mod model_description;
pub mod registry;
pub mod uri;
pub mod variables;

pub use lifecycle::{Call, LifeState};
pub use model::{EventUpdate, FmuModel, ModelEnv, ModelError, ModelInfo, ModelLog, Severity};
pub use variables::{Causality, EnumItem, EnumType, UnitDef, Variability, Variable};
