//! What an FMU of this project is, whatever the standard it is exported under: the model
//! trait, the one declaration of its variables, the value checks, the registry of live
//! handles, the log categories and the FMU-state bytes. `fmi2` and `fmi3` are thin front
//! ends over it (their C types, state machines and modelDescription.xml).

pub mod access;
pub mod boundary;
pub mod c_args;
pub mod c_functions;
pub mod declaration;
pub mod dependencies;
pub mod docs;
pub mod enumeration;
pub mod experiment;
pub mod logging;
pub mod model;
pub mod real_slots;
pub mod registry;
pub mod run;
pub mod scratch;
pub mod sparsity;
pub mod state_bytes;
pub mod token;
pub mod variables;
pub mod xml;

pub use model::{
    Capabilities, EventUpdate, ExactJacobian, FmuModel, ModelEnv, ModelError, ModelExchange, ModelInfo, ModelLog,
    SavedState, Severity,
};
pub use variables::{Causality, EnumItem, EnumType, F64Field, Phase, UnitDef, Variability, Variable};
