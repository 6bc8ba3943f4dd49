//! The AeroPendulum FMU: the plant model exported through the shared FMI 2.0 layer.

vtol_fmi::export_fmu!(vtol_fmi::plant::AeroPendulum);
