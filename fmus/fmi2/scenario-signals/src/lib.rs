//! The ScenarioSignals FMU: the experiments' signal source exported through the shared FMI 2.0 layer.

vtol_fmi::export_fmu_me!(vtol_fmi::scenario::ScenarioSignals);
