//! The AeroPendulum FMU: the plant model exported through the shared FMI 2.0 layer, as
//! Co-Simulation and Model Exchange in one binary.

vtol_fmi::export_fmu_me!(vtol_fmi::plant::AeroPendulum);
