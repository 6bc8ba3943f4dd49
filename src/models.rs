//! The simulation models of this crate, listed once: code that must run over every model
//! (the in-process tests of enumerations, allocation and dependencies) visits this list
//! instead of keeping its own. (The rig's model lives in the rig-adapter crate, which builds
//! on this one; fmu-build's catalogue lists all five FMUs.)

use crate::fmu::FmuModel;

/// Something done once per model type (a generic function cannot be passed as a value).
pub trait EachModel {
    /// Called once for each model of [`visit_all`].
    fn visit<M: FmuModel>(&mut self);
}

/// Visits the plant, the controller, the signal source and the loop of the three, in that order.
pub fn visit_all(v: &mut impl EachModel) {
    v.visit::<crate::plant::AeroPendulum>();
    v.visit::<crate::controller::LqRviController>();
    v.visit::<crate::scenario::ScenarioSignals>();
    v.visit::<crate::closed_loop::AeroPendulumLoop>();
}
