//! The LqRviController FMU: the LQI / LQ-RVI tracker exported through the shared FMI 2.0 layer.

vtol_fmi::export_fmu_me!(vtol_fmi::controller::LqRviController);
